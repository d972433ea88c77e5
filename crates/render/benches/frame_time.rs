//! Frame time of the main pass on the machine's adapter for generated scenes of 1, 4 and 16
//! million triangles at 1280×720, with frustum culling on and off, the camera looking at half
//! of the scene.
//!
//! `cargo bench -p scenery3d-render --bench frame_time [-- --max-mtris 16 --frames 3]`
//!
//! The scene is a terrain of 32×32 tiles (one material group each, 1024 groups) of gently
//! undulating quads, lit by a low sun. The camera stands at the west edge looking east along
//! the middle row, so about half the tiles are behind it or outside the view. Each figure is
//! the median of the frames, each including the read-back of the image (so a software
//! adapter's full cost is counted).

use glam::DVec3;
use render::camera::Camera;
use render::device::Gpu;
use render::gpu_scene::GpuScene;
use render::offscreen::{FrameLight, FrameSettings, Renderer};
use render::shadow::ShadowSettings;
use scene::aabb::Aabb;
use scene::material::Material;
use scene::mesh::{Mesh, MeshGroup, MeshObject, Vertex};
use std::time::Instant;

fn terrain(target_tris: usize) -> scene::Scene {
    let tiles = 32usize;
    let per_tile = ((target_tris / (tiles * tiles) / 2) as f64).sqrt().ceil() as usize; // quads a side
    let size = 1000.0f32;
    let step = size / (tiles * per_tile) as f32;
    let mut mesh = Mesh::default();
    for ty in 0..tiles {
        for tx in 0..tiles {
            let first_index = mesh.indices.len() as u32;
            let base = mesh.vertices.len() as u32;
            let mut b = Aabb::EMPTY;
            for j in 0..=per_tile {
                for i in 0..=per_tile {
                    let x = (tx * per_tile + i) as f32 * step - size / 2.0;
                    let y = (ty * per_tile + j) as f32 * step - size / 2.0;
                    let z = 3.0 * (x * 0.02).sin() * (y * 0.017).cos();
                    let p = [x, y, z];
                    b.add(p);
                    mesh.vertices.push(Vertex { position: p, normal: [0.0, 0.0, 1.0], uv: [x * 0.1, y * 0.1] });
                }
            }
            let row = per_tile as u32 + 1;
            for j in 0..per_tile as u32 {
                for i in 0..per_tile as u32 {
                    let a = base + j * row + i;
                    mesh.indices.extend_from_slice(&[a, a + 1, a + row + 1, a, a + row + 1, a + row]);
                }
            }
            let triangles = (mesh.indices.len() as u32 - first_index) / 3;
            mesh.groups.push(MeshGroup { object: 0, material: (tx + ty) % 2, first_index, triangles, bounds: b });
            mesh.bounds = mesh.bounds.union(&b);
        }
    }
    mesh.objects.push(MeshObject { name: "terrain".into(), bounds: mesh.bounds });
    let info = scene::scene_info::SceneInfo::for_model_file("bench.obj");
    scene::Scene {
        id: "bench".into(),
        path: "generated".into(),
        description_html: String::new(),
        materials: vec![Material::default_named("a", 0.5), Material::default_named("b", 0.5)],
        textures: Vec::new(),
        missing_textures: Vec::new(),
        heightmap: scene::heightmap::Heightmap::flat(0.0),
        viewpoints: Vec::new(),
        start: scene::scene::StartView { feet_world: [0.0; 3], eye_height: 1.65, az_alt_fov: [90.0, 0.0, 60.0] },
        altitude_m: None,
        counts: Default::default(),
        warnings: Default::default(),
        timings: Default::default(),
        mesh,
        vertex_colors: Vec::new(),
        info,
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let get = |flag: &str, def: usize| {
        args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).and_then(|v| v.parse().ok()).unwrap_or(def)
    };
    let max = get("--max-mtris", 16);
    let frames = get("--frames", 3).max(1);
    let gpu = Gpu::open(None).unwrap_or_else(|e| panic!("{e}"));
    println!("adapter: {}", gpu.summary);
    println!(
        "{:>8} {:>10} {:>12} {:>12} {:>14} {:>10}",
        "Mtris", "culling", "ms/frame", "Mtris/s", "groups drawn", "culled"
    );
    for m in [1usize, 4, 16].into_iter().filter(|m| *m <= max) {
        let sc = terrain(m * 1_000_000);
        let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
        let mut r = Renderer::new(&gpu, &gs, 1);
        for culling in [true, false] {
            let settings = FrameSettings {
                camera: Camera {
                    eye: DVec3::new(-450.0, 0.0, 20.0),
                    azimuth_deg: 90.0,
                    altitude_deg: -5.0,
                    fov_deg: 70.0,
                    near: 0.3,
                    far: 3000.0,
                },
                width: 1280,
                height: 720,
                light: FrameLight {
                    direction: [0.6, 0.0, 0.8],
                    directional: [0.7; 3],
                    ambient: [0.3; 3],
                    ground_albedo: None,
                    specular: 0.0,
                    emissive: 0.0,
                    angular_radius: 0.0,
                },
                background: [0.3, 0.5, 0.85],
                normal_maps: false,
                culling,
                shadows: ShadowSettings { enabled: false, ..Default::default() },
                aovs: false,
                torch: None,
                parallax_scale: render::offscreen::PARALLAX_SCALE,
                sky: false,
                tone_map: false,
                night_vision: 0.0,
            };
            let _ = r.render(&gpu, &gs, &sc, &settings).unwrap_or_else(|e| panic!("{e}"));
            let mut times = Vec::new();
            let mut stats = Default::default();
            for _ in 0..frames {
                let t = Instant::now();
                r.forget_shadow_maps();
                let f = r.render(&gpu, &gs, &sc, &settings).unwrap_or_else(|e| panic!("{e}"));
                let (_, s) = (f.image, f.stats);
                times.push(t.elapsed().as_secs_f64() * 1000.0);
                stats = s;
            }
            times.sort_by(|a, b| a.total_cmp(b));
            let ms = times[times.len() / 2];
            let st: render::offscreen::FrameStats = stats;
            println!(
                "{:>8} {:>10} {:>12.1} {:>12.1} {:>14} {:>10}",
                sc.mesh.triangle_count() as f64 / 1e6,
                if culling { "on" } else { "off" },
                ms,
                st.triangles as f64 / 1e6 / (ms / 1000.0),
                st.groups_drawn,
                st.groups_culled
            );
        }
    }
}
