//! Frame time of the main pass on the machine's adapter for generated scenes of 1, 4 and 16
//! million triangles at 1280×720, with frustum culling on and off, the camera looking at half
//! of the scene.
//!
//! `cargo bench -p scenery3d-render --bench frame_time [-- --max-mtris 16 --frames 3 --colour-mtris 4
//! --big-mtris 30]`
//!
//! The scene is a terrain of 32×32 tiles (one material group each, 1024 groups) of gently
//! undulating quads, lit by a low sun. The camera stands at the west edge looking east along
//! the middle row, so about half the tiles are behind it or outside the view. Each figure is
//! the median of the frames, each including the read-back of the image (so a software
//! adapter's full cost is counted).
//!
//! Then the cost of the vertex-colour stream (`--colour-mtris`, 0 skips it): the 4 M terrain
//! without colours and with all-white ones, frames alternating.
//!
//! Then one displaced terrain of `--big-mtris` million triangles (default 30; 0 skips it) in a
//! single material group with vertex colours, as a scan arrives: one group, so only its
//! clusters ([`render::lod`]) can be culled and simplified. It is drawn from a near view (at
//! the west edge looking east, as above) and a far view (4 km off, the whole terrain in view),
//! with levels of detail off and on ([`Renderer::set_lod`]) and culling on and off, reporting
//! the frame time and the triangles drawn.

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

/// A `2 km` square terrain of about `target_tris` triangles in one group, displaced by a few
/// octaves of sines (±40 m), with a vertex colour from its height.
fn big_terrain(target_tris: usize) -> scene::Scene {
    let n = ((target_tris / 2) as f64).sqrt().ceil() as usize; // quads a side
    let size = 2000.0f32;
    let step = size / n as f32;
    let mut sc = terrain(0);
    let mesh = &mut sc.mesh;
    *mesh = Mesh::default();
    let row = n + 1;
    mesh.vertices.reserve(row * row);
    sc.vertex_colors.reserve(row * row);
    let mut b = Aabb::EMPTY;
    for j in 0..row {
        for i in 0..row {
            let (x, y) = (i as f32 * step - size / 2.0, j as f32 * step - size / 2.0);
            let z = 25.0 * (x * 0.004).sin() * (y * 0.003).cos()
                + 10.0 * (x * 0.021 + 1.0).sin() * (y * 0.017).sin()
                + 3.0 * (x * 0.11).cos() * (y * 0.13 + 0.5).sin()
                + 0.5 * (x * 0.9).sin() * (y * 1.1).cos();
            let p = [x, y, z];
            b.add(p);
            mesh.vertices.push(Vertex { position: p, normal: [0.0, 0.0, 1.0], uv: [0.0; 2] });
            let t = ((z + 40.0) / 80.0).clamp(0.0, 1.0);
            sc.vertex_colors.push([(90.0 + 120.0 * t) as u8, (140.0 - 40.0 * t) as u8, 60, 255]);
        }
    }
    mesh.indices.reserve(6 * n * n);
    let r = row as u32;
    for j in 0..n as u32 {
        for i in 0..n as u32 {
            let a = j * r + i;
            mesh.indices.extend_from_slice(&[a, a + 1, a + r + 1, a, a + r + 1, a + r]);
        }
    }
    let triangles = (mesh.indices.len() / 3) as u32;
    mesh.groups.push(MeshGroup { object: 0, material: 0, first_index: 0, triangles, bounds: b });
    mesh.objects.push(MeshObject { name: "scan".into(), bounds: b });
    mesh.bounds = b;
    sc
}

/// The bench's frame: 1280×720 from `camera`, low sun, no shadows, no sky.
fn settings(camera: Camera, culling: bool) -> FrameSettings {
    let light = FrameLight { direction: [0.6, 0.0, 0.8], directional: [0.7; 3], ambient: [0.3; 3], ..FrameLight::DARK };
    FrameSettings {
        background: [0.3, 0.5, 0.85],
        normal_maps: false,
        culling,
        shadows: ShadowSettings { enabled: false, ..Default::default() },
        ..FrameSettings::new(camera, (1280, 720), light)
    }
}

/// Median milliseconds of `frames` frames (after one untimed) and the last frame's statistics.
fn time_frames(
    gpu: &Gpu,
    r: &mut Renderer,
    gs: &GpuScene,
    sc: &scene::Scene,
    s: &FrameSettings,
    frames: usize,
) -> (f64, render::offscreen::FrameStats) {
    let _ = r.render(gpu, gs, sc, s).unwrap_or_else(|e| panic!("{e}"));
    let mut times = Vec::new();
    let mut stats = Default::default();
    for _ in 0..frames {
        let t = Instant::now();
        r.forget_shadow_maps();
        let f = r.render(gpu, gs, sc, s).unwrap_or_else(|e| panic!("{e}"));
        times.push(t.elapsed().as_secs_f64() * 1000.0);
        stats = f.stats;
    }
    (median(times), stats)
}

/// The median of `v` (the upper one of an even count).
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// The tiled terrain's camera: at the west edge, 20 m up, looking east along the middle row.
fn tile_camera() -> Camera {
    Camera {
        eye: DVec3::new(-450.0, 0.0, 20.0),
        azimuth_deg: 90.0,
        altitude_deg: -5.0,
        fov_deg: 70.0,
        near: 0.3,
        far: 3000.0,
    }
}

/// The cost of the vertex-colour stream: the `mtris` terrain without colours (the colour-less
/// pipelines, no colour buffer) and with an all-white colour list (the stream and its varying,
/// as every scene drew before the colour-less variant), frames alternating in one process so
/// both see the same machine load; medians of `frames` each.
fn colour_case(gpu: &Gpu, mtris: usize, frames: usize) {
    let plain = terrain(mtris * 1_000_000);
    let mut white = terrain(mtris * 1_000_000);
    white.vertex_colors = vec![[255; 4]; white.mesh.vertices.len()];
    let (gp, gw) = (GpuScene::upload(gpu, &plain, 2_451_545.0), GpuScene::upload(gpu, &white, 2_451_545.0));
    let (mut rp, mut rw) = (Renderer::new(gpu, &gp, 1), Renderer::new(gpu, &gw, 1));
    let cam = tile_camera();
    println!("\ncolour stream, {:.1} M triangles, frames alternating:", plain.mesh.triangle_count() as f64 / 1e6);
    println!("{:>8} {:>16} {:>16} {:>8}", "culling", "none ms", "white ms", "ratio");
    for culling in [true, false] {
        let s = settings(cam, culling);
        let (mut tp, mut tw) = (Vec::new(), Vec::new());
        for _ in 0..frames {
            tp.push(time_frames(gpu, &mut rp, &gp, &plain, &s, 1).0);
            tw.push(time_frames(gpu, &mut rw, &gw, &white, &s, 1).0);
        }
        let (mp, mw) = (median(tp), median(tw));
        println!("{:>8} {:>16.1} {:>16.1} {:>8.3}", if culling { "on" } else { "off" }, mp, mw, mw / mp);
    }
}

/// The single-group scan with levels of detail off and on.
fn big_case(gpu: &Gpu, mtris: usize, frames: usize) {
    let t = Instant::now();
    let sc = big_terrain(mtris * 1_000_000);
    let made = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let gs = GpuScene::upload(gpu, &sc, 2_451_545.0);
    let upload = t.elapsed().as_secs_f64();
    let clusters = gs.mesh.clusters.len();
    let levels: usize = gs.mesh.clusters.iter().map(|c| c.levels.len()).max().unwrap_or(0);
    println!(
        "\nscan: {:.1} M triangles in one group, {} clusters of up to {} levels; generated in {:.1} s, \
         clustered, simplified and uploaded in {:.1} s",
        sc.mesh.triangle_count() as f64 / 1e6,
        clusters,
        levels,
        made,
        upload
    );
    println!("{:>6} {:>5} {:>8} {:>12} {:>16}", "view", "lod", "culling", "ms/frame", "Mtris drawn");
    let mut r = Renderer::new(gpu, &gs, 1);
    let near = Camera {
        eye: DVec3::new(-950.0, 0.0, 40.0),
        azimuth_deg: 90.0,
        altitude_deg: -5.0,
        fov_deg: 70.0,
        near: 0.3,
        far: 6000.0,
    };
    let far = Camera {
        eye: DVec3::new(-4000.0, 0.0, 800.0),
        altitude_deg: -11.0,
        fov_deg: 40.0,
        near: 1.0,
        far: 10000.0,
        ..near
    };
    for (name, cam) in [("near", near), ("far", far)] {
        for lod in [false, true] {
            r.set_lod(lod);
            for culling in [true, false] {
                let (ms, st) = time_frames(gpu, &mut r, &gs, &sc, &settings(cam, culling), frames);
                println!(
                    "{:>6} {:>5} {:>8} {:>12.1} {:>16.2}",
                    name,
                    if lod { "on" } else { "off" },
                    if culling { "on" } else { "off" },
                    ms,
                    st.triangles as f64 / 1e6
                );
            }
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let get = |flag: &str, def: usize| {
        args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).and_then(|v| v.parse().ok()).unwrap_or(def)
    };
    let max = get("--max-mtris", 16);
    let big = get("--big-mtris", 30);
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
            let settings = settings(tile_camera(), culling);
            let (ms, st) = time_frames(&gpu, &mut r, &gs, &sc, &settings, frames);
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
    let colour = get("--colour-mtris", 4);
    if colour > 0 {
        colour_case(&gpu, colour, frames.max(5));
    }
    if big > 0 {
        big_case(&gpu, big, frames);
    }
}
