//! The cost of the sky, on the machine's adapter: composing it on the CPU (the atmosphere
//! tables around the Sun and the Moon, the discs, the planets and the 8 846 stars' apparent
//! places), and drawing it, as frames of the built-in scene from its start view looking 20°
//! up (most of the frame is sky) with the sky pass against the plain background colour.
//!
//! `cargo bench -p scenery3d-render --bench sky [-- --frames 5 --width 1280 --height 720]`
//!
//! Medians over the frames; a frame includes its shadow maps and the read-back.

use astro::sky::{sky_at, SkyOptions};
use astro::topocentric::{Atmosphere, Observer};
use glam::DVec3;
use render::camera::Camera;
use render::device::Gpu;
use render::gpu_scene::GpuScene;
use render::offscreen::{FrameSettings, Renderer};
use render::shadow::ShadowSettings;
use render::sky::compose::compose;
use std::time::Instant;

fn median(mut t: Vec<f64>) -> f64 {
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let get = |flag: &str| {
        args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).and_then(|v| v.parse::<u32>().ok())
    };
    let frames = get("--frames").unwrap_or(5).max(1) as usize;
    let (w, h) = (get("--width").unwrap_or(1280), get("--height").unwrap_or(720));
    let gpu = Gpu::open(None).unwrap_or_else(|e| panic!("{e}"));
    println!("adapter: {}", gpu.summary);
    let src = scene::discover::resolve_scene_arg(None).unwrap_or_else(|e| panic!("{e}"));
    let sc = scene::load_scene(src, &scene::LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let obs = Observer::from_degrees(51.198, 11.863, 150.0).unwrap_or_else(|e| panic!("{e}"));
    let atm = Atmosphere::default();
    // 2024-01-15: 20:00 UT (night, stars) and 11:00 UT (day).
    let night = sky_at(&obs, 2460325.3333333335, &SkyOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let day = sky_at(&obs, 2460324.9583333335, &SkyOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let _ = compose(&night, &atm, true); // builds the atmosphere's tables once
    let cpu = |stars: bool| {
        median(
            (0..frames)
                .map(|_| {
                    let t0 = Instant::now();
                    let _ = compose(&night, &atm, stars);
                    t0.elapsed().as_secs_f64() * 1000.0
                })
                .collect(),
        )
    };
    println!(
        "compose on the CPU: {:.1} ms with the stars, {:.1} ms without (median of {frames})",
        cpu(true),
        cpu(false)
    );

    let gs = GpuScene::upload(&gpu, &sc, night.jd_ut);
    let mut r = Renderer::new(&gpu, &gs, 1);
    let eye = DVec3::from_array(sc.start.feet_world) + DVec3::Z * sc.start.eye_height;
    let camera = Camera {
        eye,
        azimuth_deg: sc.start.az_alt_fov[0],
        altitude_deg: 20.0,
        fov_deg: 90.0,
        near: sc.info.cam_near_z,
        far: sc.info.cam_far_z,
    };
    println!("\n{w}×{h}, median of {frames} frames, built-in scene, start view 20° up, 90° FOV\n");
    println!(
        "{:<8} {:>16} {:>16} {:>8} {:>22} {:>8}",
        "sky", "background ms", "sky pass ms", "ratio", "+ ground layer ms", "ratio"
    );
    let ground = render::sky::landscape::LandscapeLayer::flat_ground(1.7, [0.17, 0.19, 0.12]);
    for (name, sky) in [("night", &night), ("day", &day)] {
        let c = compose(sky, &atm, true);
        r.set_sky(&gpu, Some(&c.sky));
        let base = FrameSettings {
            background: [0.3, 0.5, 0.85],
            shadows: ShadowSettings { distance: sc.info.shadow_distance, ..Default::default() },
            tone_map: true,
            ..FrameSettings::new(camera, (w, h), c.light)
        };
        let time = |s: &FrameSettings, r: &mut Renderer| {
            let _ = r.render(&gpu, &gs, &sc, s).unwrap_or_else(|e| panic!("{e}"));
            median(
                (0..frames)
                    .map(|_| {
                        let t0 = Instant::now();
                        r.forget_shadow_maps();
                        let _ = r.render(&gpu, &gs, &sc, s).unwrap_or_else(|e| panic!("{e}"));
                        t0.elapsed().as_secs_f64() * 1000.0
                    })
                    .collect(),
            )
        };
        let plain = time(&base, &mut r);
        let with = time(&FrameSettings { sky: true, ..base }, &mut r);
        // The landscape layer of the sky pass: the scene's ground continued to the horizon.
        r.set_landscape(&gpu, Some(&ground)).unwrap_or_else(|e| panic!("{e}"));
        let layered = time(&FrameSettings { sky: true, ..base }, &mut r);
        r.set_landscape(&gpu, None).unwrap_or_else(|e| panic!("{e}"));
        println!("{name:<8} {plain:>16.1} {with:>16.1} {:>8.2} {layered:>22.1} {:>8.2}", with / plain, layered / plain);
    }
}
