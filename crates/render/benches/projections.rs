//! The cost of the cube-map projections against plain perspective at the same output size, on
//! the machine's adapter: the built-in scene from its start view at 1024×1024, default shadows.
//!
//! `cargo bench -p scenery3d-render --bench projections [-- --frames 3 --size 1024]`
//!
//! Medians over the frames, each including all six faces (with their shadow maps), the remap
//! and the read-back.

use glam::DVec3;
use render::camera::Camera;
use render::device::Gpu;
use render::gpu_scene::GpuScene;
use render::offscreen::{FrameLight, FrameSettings, Renderer, PARALLAX_SCALE};
use render::projection::{face_size, Projection};
use render::shadow::ShadowSettings;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let get = |flag: &str| {
        args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).and_then(|v| v.parse::<u32>().ok())
    };
    let frames = get("--frames").unwrap_or(3).max(1) as usize;
    let n = get("--size").unwrap_or(1024);
    let gpu = Gpu::open(None).unwrap_or_else(|e| panic!("{e}"));
    println!("adapter: {}", gpu.summary);
    let src = scene::discover::resolve_scene_arg(None).unwrap_or_else(|e| panic!("{e}"));
    let sc = scene::load_scene(src, &scene::LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    let eye = DVec3::from_array(sc.start.feet_world) + DVec3::Z * sc.start.eye_height;
    println!("{n}×{n}, median of {frames} frames, built-in scene from its start view\n");
    println!("{:<16} {:>8} {:>10} {:>10}", "projection", "FOV °", "face px", "ms/frame");
    let mut base = 0.0;
    for (p, fov) in [
        (Projection::Perspective, 90.0),
        (Projection::Fisheye, 180.0),
        (Projection::Stereographic, 180.0),
        (Projection::Equirect, 360.0),
        (Projection::Cylindrical, 180.0),
        (Projection::Domemaster, 180.0),
    ] {
        let s = FrameSettings {
            camera: Camera {
                eye,
                azimuth_deg: sc.start.az_alt_fov[0],
                altitude_deg: 0.0,
                fov_deg: fov,
                near: sc.info.cam_near_z,
                far: sc.info.cam_far_z,
            },
            width: n,
            height: n,
            light: FrameLight {
                direction: [0.5, -0.5, 0.707],
                directional: [0.7; 3],
                ambient: [0.3; 3],
                ground_albedo: None,
                specular: 0.2,
                emissive: 0.0,
                angular_radius: 0.2666f32.to_radians(),
            },
            background: [0.3, 0.5, 0.85],
            normal_maps: true,
            culling: true,
            shadows: ShadowSettings { distance: sc.info.shadow_distance, ..Default::default() },
            aovs: false,
            torch: None,
            parallax_scale: PARALLAX_SCALE,
            sky: false,
            tone_map: false,
            night_vision: 0.0,
        };
        let _ = r.render_projected(&gpu, &gs, &sc, &s, p, None).unwrap_or_else(|e| panic!("{e}"));
        let mut t: Vec<f64> = (0..frames)
            .map(|_| {
                let t0 = Instant::now();
                r.forget_shadow_maps();
                let _ = r.render_projected(&gpu, &gs, &sc, &s, p, None).unwrap_or_else(|e| panic!("{e}"));
                t0.elapsed().as_secs_f64() * 1000.0
            })
            .collect();
        t.sort_by(|a, b| a.total_cmp(b));
        let ms = t[t.len() / 2];
        if p == Projection::Perspective {
            base = ms;
        }
        let face =
            if p == Projection::Perspective { "—".to_string() } else { face_size(p, n, fov, 8192).to_string() };
        println!("{:<16} {:>8} {:>10} {:>10.0}  ({:.1}× perspective)", p.name(), fov, face, ms, ms / base.max(1e-9));
    }
}
