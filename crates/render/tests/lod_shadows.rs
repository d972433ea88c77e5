//! Issue 17: no shadow acne with levels of detail on. Open, sun-lit, gently undulating terrain
//! (a 300 × 300 grid of 2 m cells, three clusters with coarser levels) seen from 150 m at a
//! frame as small as the viewer draws while walking, so that the camera draws coarse levels
//! whose error (up to a pixel) exceeds the shadow maps' texels and bias. Nothing on it is in
//! shadow, analytically: its slope in any direction is at most
//! |∇z| ≤ √((6/40 + 2/15 + 0.4/6)² + (6/50 + 2/20 + 0.4/7)²) < 0.45 (0.338 on a 0.2 m grid),
//! below tan 40° = 0.84 of a Sun 40° high, so a ray toward the Sun from any point of it rises
//! faster than the ground can and never meets it (and every surface faces the Sun at
//! 40° − atan 0.45 > 15° or more). The shadow AOV must then be ≥ 0.99 on ≥ 99.5 % of the
//! terrain's pixels. With the shadow maps drawn from level 0 while the camera drew a coarser
//! level (before this issue), the coarse surface lay partly under the finer one it cast from
//! and shadowed itself in dark speckles: 99.24 % with the positions-only levels, 97.75 % with
//! the attribute-aware ones; this test failed. The renders are written to
//! `$CARGO_TARGET_TMPDIR/lod_shadows/` to be looked at.

use glam::DVec3;
use render::camera::Camera;
use render::gpu_scene::GpuScene;
use render::offscreen::{FrameSettings, Image, Renderer};
use render::shadow::ShadowSettings;

mod common;
use common::{base_settings, encode, gpu, grey_light};

/// Height of the terrain at (x, y), metres, and its gradient.
fn height(x: f64, y: f64) -> (f64, f64, f64) {
    let z = 6.0 * (x / 40.0).sin() * (y / 50.0).cos()
        + 2.0 * (x / 15.0).cos() * (y / 20.0).sin()
        + 0.4 * (x / 6.0).sin() * (y / 7.0).cos();
    let dx = 6.0 / 40.0 * (x / 40.0).cos() * (y / 50.0).cos() - 2.0 / 15.0 * (x / 15.0).sin() * (y / 20.0).sin()
        + 0.4 / 6.0 * (x / 6.0).cos() * (y / 7.0).cos();
    let dy = -6.0 / 50.0 * (x / 40.0).sin() * (y / 50.0).sin() + 2.0 / 20.0 * (x / 15.0).cos() * (y / 20.0).cos()
        - 0.4 / 7.0 * (x / 6.0).sin() * (y / 7.0).sin();
    (z, dx, dy)
}

/// Toward the Sun at azimuth `az_deg`, altitude `alt_deg` (world frame: x east, y north, z up).
fn sun(az_deg: f64, alt_deg: f64) -> [f32; 3] {
    let (a, h) = (az_deg.to_radians(), alt_deg.to_radians());
    [(h.cos() * a.sin()) as f32, (h.cos() * a.cos()) as f32, h.sin() as f32]
}

/// The shadow AOV of every terrain pixel as a grey image (white = lit), and the share of terrain
/// pixels at ≥ 0.99 with their count.
fn lit_share(f: &render::offscreen::Frame) -> (f64, usize, Image) {
    let a = f.aovs.as_ref().unwrap_or_else(|| panic!("no AOVs"));
    let (mut lit, mut n) = (0usize, 0usize);
    let mut rgba = Vec::with_capacity(a.surface.len() * 4);
    for (p, ns) in a.surface.iter().zip(&a.normal_shadow) {
        let g = if p.is_some() {
            n += 1;
            lit += (ns[3] >= 0.99) as usize;
            (ns[3].clamp(0.0, 1.0) * 255.0) as u8
        } else {
            40
        };
        rgba.extend_from_slice(&[g, g, if p.is_some() { g } else { 90 }, 255]);
    }
    (lit as f64 / n.max(1) as f64, n, Image { width: a.width, height: a.height, rgba })
}

#[test]
fn lit_terrain_drawn_at_coarse_levels_does_not_shadow_itself() {
    let (_dir, sc) = common::heightfield_scene(height);
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    assert!(gs.mesh.clusters.iter().all(|c| c.levels.len() >= 3), "levels: {:?}", gs.mesh.clusters[0].levels);
    let levels: Vec<Vec<(u32, f32)>> =
        gs.mesh.clusters.iter().map(|c| c.levels.iter().map(|l| (l.triangles, l.error_m)).collect()).collect();
    println!("levels (triangles, error m): {levels:?}");
    let mut r = Renderer::new(&gpu, &gs, 1);
    // 150 m south of the centre, 60 m up, looking north across the terrain, in a frame as small
    // as the viewer draws while walking (dynamic resolution): the levels of detail are coarse.
    let cam = Camera {
        eye: DVec3::new(0.0, -150.0, 60.0),
        azimuth_deg: 0.0,
        altitude_deg: -25.0,
        fov_deg: 60.0,
        near: 0.5,
        far: 5000.0,
    };
    // The Sun in the south-east, 40° high, with its disc's radius.
    let light = grey_light(sun(135.0, 40.0), 0.8, 0.25, 0.00465);
    let s = FrameSettings {
        aovs: true,
        shadows: ShadowSettings::default(),
        background: [0.5, 0.5, 0.55],
        ..base_settings(cam, (160, 90), light)
    };
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("lod_shadows");
    let _ = std::fs::create_dir_all(&out);
    let mut report = Vec::new();
    let mut shares = Vec::new();
    let mut shadow_full = 0;
    for lod in [false, true] {
        r.set_lod(lod);
        let f = r.render(&gpu, &gs, &sc, &s).unwrap_or_else(|e| panic!("{e}"));
        let (share, n, img) = lit_share(&f);
        let tag = if lod { "lod_on" } else { "lod_off" };
        encode(&out.join(format!("{tag}.png")), &f.image);
        encode(&out.join(format!("{tag}.shadow.png")), &img);
        report.push(format!(
            "LOD {tag}: {} triangles drawn, {} in the shadow maps; {:.3} % of {n} terrain pixels lit ≥ 0.99",
            f.stats.triangles,
            f.stats.shadow.triangles,
            100.0 * share
        ));
        assert!(n > 4000, "{tag}: {n} terrain pixels");
        if lod {
            // The camera draws coarse levels: far fewer triangles than the 180 000 of level 0;
            // the maps are drawn again for them (not reused from the frame without levels:
            // the same plan) with the casters at those levels.
            assert!(f.stats.triangles * 4 < 180_000, "{} triangles with LOD", f.stats.triangles);
            assert_eq!(f.stats.shadow_maps_reused, 0);
            assert!(f.stats.shadow.triangles * 4 < shadow_full, "{} shadow triangles", f.stats.shadow.triangles);
        } else {
            shadow_full = f.stats.shadow.triangles;
        }
        shares.push(share);
    }
    println!("{}", report.join("\n"));
    assert!(shares.iter().all(|&s| s >= 0.995), "self-shadowing on lit terrain:\n{}", report.join("\n"));
}
