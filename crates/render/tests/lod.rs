//! Levels of detail (render::lod): a far view of a 180 000-triangle hilly terrain in one group
//! (three clusters, each with coarser levels) drawn with the levels on stays within a stated
//! per-pixel bound of the same view with every triangle, while drawing far fewer triangles;
//! the full view is a golden image (looked at: a lit brown range of hills under a grey sky, the LOD view indistinguishable by eye).
//! The terrain is an OBJ written here (smooth per-vertex normals from the analytic surface).

use glam::DVec3;
use render::camera::Camera;
use render::gpu_scene::GpuScene;
use render::offscreen::Renderer;

mod common;
use common::{base_settings, check, gpu, grey_light};

/// Height of the terrain at (x, y), metres, and its gradient.
fn height(x: f64, y: f64) -> (f64, f64, f64) {
    let (a, b) = (x * 0.02, y * 0.017);
    let z = 30.0 * a.sin() * b.cos() + 8.0 * (x * 0.07).cos() * (y * 0.05).sin();
    let dx = 30.0 * 0.02 * a.cos() * b.cos() - 8.0 * 0.07 * (x * 0.07).sin() * (y * 0.05).sin();
    let dy = -30.0 * 0.017 * a.sin() * b.sin() + 8.0 * 0.05 * (x * 0.07).cos() * (y * 0.05).cos();
    (z, dx, dy)
}

#[test]
fn a_far_view_with_levels_of_detail_matches_the_full_mesh() {
    let (_dir, sc) = common::heightfield_scene(height);
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    assert_eq!(gs.mesh.clusters.len(), 3);
    assert!(gs.mesh.clusters.iter().all(|c| c.levels.len() >= 3), "levels: {:?}", gs.mesh.clusters[0].levels);
    let mut r = Renderer::new(&gpu, &gs, 1);
    // 1.5 km south-west of the centre, 300 m up, looking at it across the terrain.
    let cam = Camera {
        eye: DVec3::new(-1100.0, -1100.0, 300.0),
        azimuth_deg: 45.0,
        altitude_deg: -10.5,
        fov_deg: 30.0,
        near: 1.0,
        far: 5000.0,
    };
    let mut s = base_settings(cam, (160, 90), grey_light([0.5, -0.3, 0.81], 0.8, 0.25, 0.0));
    s.background = [0.5, 0.5, 0.55];
    r.set_lod(false);
    let full = r.render(&gpu, &gs, &sc, &s).unwrap_or_else(|e| panic!("{e}"));
    check("lod_far_full", &full.image);
    r.set_lod(true);
    let lod = r.render(&gpu, &gs, &sc, &s).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(full.stats.triangles, 180_000);
    assert!(lod.stats.triangles * 8 < full.stats.triangles, "{} triangles with LOD", lod.stats.triangles);
    // The bound: no channel of any pixel more than 24 levels off in more than 1 % of the
    // pixels, and a mean difference under 1 level (the error is under a pixel by construction:
    // differences are shading along the coarser triangles and silhouette pixels).
    let (mut bad, mut sum) = (0usize, 0u64);
    for (a, b) in full.image.rgba.chunks(4).zip(lod.image.rgba.chunks(4)) {
        let dmax = (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0);
        bad += (dmax > 24) as usize;
        sum += (0..3).map(|k| a[k].abs_diff(b[k]) as u64).sum::<u64>();
    }
    let px = (160 * 90) as usize;
    let mean = sum as f64 / (3 * px) as f64;
    println!(
        "LOD: {} of {} triangles; {bad} of {px} pixels off by more than 24, mean {mean:.3}",
        lod.stats.triangles, full.stats.triangles
    );
    if std::env::var_os("SCENERY3D_BLESS").is_some() {
        let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/golden-diff");
        let _ = std::fs::create_dir_all(&out);
        common::encode(&out.join("lod_far_lod_on.png"), &lod.image);
    }
    assert!(bad * 100 <= px && mean < 1.0, "{bad} of {px} pixels off by more than 24, mean {mean:.2}");
}
