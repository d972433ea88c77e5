//! The cost and the accuracy of the shadow configurations of the thesis' steps on the
//! machine's adapter, at 1280×720: the frame without shadows, one unfocused 2048² map, one
//! focused map, 4 focused cascades, each with hardware PCF and Poisson 16 (and the cascades
//! also with Poisson 64 and PCSS, the default), for two standard views: the `pole_fence` test
//! scene near sunrise and the built-in Goseck scene's overview with a low Sun. Accuracy is the
//! share of lit surface pixels shown shadowed or the reverse, against the BVH ray caster at
//! the `position` AOV (surfaces turned away from the light are left out).
//!
//! `cargo bench -p scenery3d-render --bench shadows [-- --frames 5 --size 1280x720]`
//!
//! Times are medians over the frames, each including the shadow pass, the main pass and the
//! read-back of the image; the shadow pass's cost is the difference to the frame without
//! shadows. Accuracy needs the AOV pass, which is rendered once per configuration apart from
//! the timed frames.

use glam::{DVec3, Vec3};
use render::camera::Camera;
use render::device::Gpu;
use render::gpu_scene::GpuScene;
use render::offscreen::{FrameLight, FrameSettings, Renderer};
use render::shadow::accuracy::compare;
use render::shadow::{ShadowFilter, ShadowSettings};
use scene::light_visibility::SceneOccluder;
use scene::{load_scene, LoadOptions, Scene, SceneSource};
use std::time::Instant;

fn direction(az_deg: f64, alt_deg: f64) -> [f32; 3] {
    let (a, h) = (az_deg.to_radians(), alt_deg.to_radians());
    [(h.cos() * a.sin()) as f32, (h.cos() * a.cos()) as f32, h.sin() as f32]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let get = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).cloned();
    let frames: usize = get("--frames").and_then(|v| v.parse().ok()).unwrap_or(5).max(1);
    let (w, h) = get("--size")
        .and_then(|s| s.split_once('x').and_then(|(a, b)| Some((a.parse().ok()?, b.parse().ok()?))))
        .unwrap_or((1280u32, 720u32));
    let gpu = Gpu::open(None).unwrap_or_else(|e| panic!("{e}"));
    println!("adapter: {}", gpu.summary);
    println!("{w}×{h}, median of {frames} frames; shadow maps 2048²\n");
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pole_fence");
    let pole = load_scene(SceneSource::Folder(scene::source::SceneRoot::Dir(data)), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let src = scene::discover::resolve_scene_arg(None).unwrap_or_else(|e| panic!("{e}"));
    let goseck = load_scene(src, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let views: [(&str, &Scene, Camera, [f32; 3]); 3] = [
        (
            "pole_fence, sunrise",
            &pole,
            Camera {
                eye: DVec3::new(-25.0, -12.0, 12.0),
                azimuth_deg: 60.0,
                altitude_deg: -25.0,
                fov_deg: 70.0,
                near: 0.3,
                far: 2000.0,
            },
            direction(61.3, 7.4),
        ),
        (
            "goseck, overview",
            &goseck,
            Camera {
                eye: DVec3::new(-26.0, -76.0, 35.0),
                azimuth_deg: 20.0,
                altitude_deg: -23.6,
                fov_deg: 70.0,
                near: 0.3,
                far: 3000.0,
            },
            direction(135.0, 12.0),
        ),
        (
            "goseck, start view",
            &goseck,
            Camera {
                eye: DVec3::from_array(goseck.start.feet_world) + DVec3::Z * goseck.start.eye_height,
                azimuth_deg: goseck.start.az_alt_fov[0],
                altitude_deg: goseck.start.az_alt_fov[1],
                fov_deg: goseck.start.az_alt_fov[2],
                near: goseck.info.cam_near_z,
                far: goseck.info.cam_far_z,
            },
            direction(135.0, 12.0),
        ),
    ];
    let base = ShadowSettings { map_size: 2048, ..Default::default() };
    let configs: Vec<(&str, ShadowSettings)> = vec![
        ("no shadows", ShadowSettings { enabled: false, ..base }),
        ("unfocused, PCF", ShadowSettings { focus: false, filter: ShadowFilter::Pcf, ..base }),
        ("unfocused, Poisson 16", ShadowSettings { focus: false, filter: ShadowFilter::Poisson16, ..base }),
        ("focused, PCF", ShadowSettings { splits: 1, filter: ShadowFilter::Pcf, ..base }),
        ("focused, Poisson 16", ShadowSettings { splits: 1, filter: ShadowFilter::Poisson16, ..base }),
        ("4 cascades, PCF", ShadowSettings { splits: 4, filter: ShadowFilter::Pcf, ..base }),
        ("4 cascades, Poisson 16", ShadowSettings { splits: 4, filter: ShadowFilter::Poisson16, ..base }),
        ("4 cascades, Poisson 64", ShadowSettings { splits: 4, filter: ShadowFilter::Poisson64, ..base }),
        ("4 cascades, PCSS (default)", ShadowSettings { splits: 4, filter: ShadowFilter::Pcss, ..base }),
    ];
    for (name, sc, cam, dir) in views {
        let occ = SceneOccluder::from_scene(sc, 2_451_545.0);
        let gs = GpuScene::upload(&gpu, sc, 2_451_545.0);
        let mut r = Renderer::new(&gpu, &gs, 1);
        println!("{name} ({} triangles)", sc.mesh.triangle_count());
        println!(
            "{:<28} {:>10} {:>12} {:>10} {:>12} {:>12}",
            "configuration", "ms/frame", "shadow ms", "% wrong", "false shadow", "false light"
        );
        let mut no_shadow_ms = 0.0;
        for (label, s) in &configs {
            let mut settings = FrameSettings {
                camera: cam,
                width: w,
                height: h,
                light: FrameLight {
                    direction: dir,
                    directional: [0.7; 3],
                    ambient: [0.25; 3],
                    ground_albedo: None,
                    specular: 0.0,
                    emissive: 0.0,
                    angular_radius: 0.2666f32.to_radians(),
                },
                background: [0.3, 0.5, 0.85],
                normal_maps: false,
                culling: true,
                shadows: ShadowSettings { distance: sc.info.shadow_distance, ..*s },
                aovs: false,
                torch: None,
                parallax_scale: render::offscreen::PARALLAX_SCALE,
                sky: false,
                tone_map: false,
                night_vision: 0.0,
            };
            let _ = r.render(&gpu, &gs, sc, &settings).unwrap_or_else(|e| panic!("{e}"));
            let mut times: Vec<f64> = (0..frames)
                .map(|_| {
                    let t = Instant::now();
                    r.forget_shadow_maps();
                    let _ = r.render(&gpu, &gs, sc, &settings).unwrap_or_else(|e| panic!("{e}"));
                    t.elapsed().as_secs_f64() * 1000.0
                })
                .collect();
            times.sort_by(|a, b| a.total_cmp(b));
            let ms = times[times.len() / 2];
            if !s.enabled {
                no_shadow_ms = ms;
                println!("{label:<28} {ms:>10.1} {:>12} {:>10} {:>12} {:>12}", "—", "—", "—", "—");
                continue;
            }
            settings.aovs = true;
            let f = r.render(&gpu, &gs, sc, &settings).unwrap_or_else(|e| panic!("{e}"));
            let a = compare(f.aovs.as_ref().unwrap_or_else(|| panic!("no AOVs")), &occ, Vec3::from_array(dir));
            println!(
                "{label:<28} {ms:>10.1} {:>12.1} {:>10.3} {:>12} {:>12}",
                ms - no_shadow_ms,
                a.percent_wrong(),
                a.false_shadow,
                a.false_light
            );
        }
        println!();
    }
}
