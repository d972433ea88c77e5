//! Issue 15: an alpha-tested texture whose coordinates stay inside [0, 1] must not show a sliver
//! of its opposite edge (repeat addressing blends the last texel column into the first). The
//! reference: the texture itself — only its rightmost column is opaque, so the quad's left
//! edge must show the background. Without an adapter this test fails.

use glam::DVec3;
use render::camera::Camera;
use render::gpu_scene::GpuScene;
use render::offscreen::Renderer;

mod common;
use common::{base_settings, encode, gpu, grey_light, load_model};

#[test]
fn an_alpha_tested_leaf_shows_no_sliver_of_its_other_edge() {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    // 8×8 RGBA: green, opaque only in the last column.
    let mut rgba = vec![0u8; 8 * 8 * 4];
    for y in 0..8 {
        let i = (y * 8 + 7) * 4;
        rgba[i..i + 4].copy_from_slice(&[0, 200, 0, 255]);
    }
    encode(&d.path().join("leaf.png"), &render::offscreen::Image { width: 8, height: 8, rgba });
    std::fs::write(
        d.path().join("q.mtl"),
        "newmtl leaf\nKa 1 1 1\nKd 1 1 1\nmap_Kd leaf.png\nbAlphatest 1\nfAlphaThreshold 0.3\nbBackface 1\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    // A 2 m quad facing south (toward −y) at y = 5, u from 0 at x = −1 to 1 at x = +1.
    std::fs::write(
        d.path().join("q.obj"),
        "mtllib q.mtl\nv -1 5 0\nv 1 5 0\nv 1 5 2\nv -1 5 2\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl leaf\nf 1/1 2/2 3/3 4/4\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let sc = load_model(d.path(), "q.obj");
    let g = gpu();
    let gs = GpuScene::upload(&g, &sc, 2_451_545.0);
    let mut r = Renderer::new(&g, &gs, 1);
    let cam = Camera {
        eye: DVec3::new(0.0, 0.0, 1.0),
        azimuth_deg: 0.0,
        altitude_deg: 0.0,
        fov_deg: 30.0,
        near: 0.1,
        far: 100.0,
    };
    let mut s = base_settings(cam, (200, 200), grey_light([0.0, -1.0, 0.3], 0.0, 1.0, 0.0));
    s.shadows.enabled = false;
    s.background = [0.0, 0.0, 1.0];
    let f = r.render(&g, &gs, &sc, &s).unwrap_or_else(|e| panic!("{e}"));
    let img = &f.image;
    // The quad spans x = −1 … 1 at 5 m: ±11.3° of the 30° view, columns 25 … 175 of 200.
    let at = |x: u32, y: u32| {
        let i = ((y * img.width + x) * 4) as usize;
        [img.rgba[i], img.rgba[i + 1], img.rgba[i + 2]]
    };
    let right = at(172, 100);
    assert!(right[1] > 100 && right[2] < 50, "the opaque right column is drawn: {right:?}");
    for x in 24..40 {
        let p = at(x, 100);
        assert!(p[1] < 30 && p[2] > 100, "a sliver at the left edge, column {x}: {p:?}");
    }
}

/// Issue 15: a texture repeated across a lawn must not repeat exactly: seen from above, a row of
/// pixels shifted by one tile matches itself (correlation 1) when the tile is simply repeated.
/// The texture is noise (so any copy of the tile correlates and nothing else does).
#[test]
fn a_lawn_does_not_repeat_its_tile() {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let mut rgba = Vec::with_capacity(16 * 16 * 4);
    let mut x: u32 = 12345;
    for _ in 0..16 * 16 {
        x = x.wrapping_mul(1_103_515_245).wrapping_add(12_345);
        let v = 60 + ((x >> 16) % 140) as u8;
        rgba.extend_from_slice(&[v / 2, v, v / 3, 255]);
    }
    encode(&d.path().join("grass.png"), &render::offscreen::Image { width: 16, height: 16, rgba });
    std::fs::write(d.path().join("l.mtl"), "newmtl grass\nKa 1 1 1\nKd 1 1 1\nmap_Kd grass.png\n")
        .unwrap_or_else(|e| panic!("{e}"));
    // A 64 m square with the tile repeated every metre (64 times).
    std::fs::write(
        d.path().join("l.obj"),
        "mtllib l.mtl\nv -32 -32 0\nv 32 -32 0\nv 32 32 0\nv -32 32 0\nvt 0 0\nvt 64 0\nvt 64 64\nvt 0 64\nvn 0 0 1\nusemtl grass\nf 1/1/1 2/2/1 3/3/1 4/4/1\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let sc = load_model(d.path(), "l.obj");
    let g = gpu();
    let gs = GpuScene::upload(&g, &sc, 2_451_545.0);
    let mut r = Renderer::new(&g, &gs, 1);
    // From 20 m straight down (almost) with 2·atan(16/20) of view: 32 m across 512 pixels, 16 px
    // per tile, one texel per pixel.
    let fov = 2.0 * (16.0f64 / 20.0).atan().to_degrees();
    let cam = Camera {
        eye: DVec3::new(0.0, 0.0, 20.0),
        azimuth_deg: 0.0,
        altitude_deg: -89.99,
        fov_deg: fov,
        near: 0.1,
        far: 100.0,
    };
    let mut s = base_settings(cam, (512, 512), grey_light([0.0, 0.0, 1.0], 0.5, 0.5, 0.0));
    s.shadows.enabled = false;
    let f = r.render(&g, &gs, &sc, &s).unwrap_or_else(|e| panic!("{e}"));
    let img = &f.image;
    let lum = |x: usize, y: usize| {
        let i = (y * img.width as usize + x) * 4;
        img.rgba[i + 1] as f64
    };
    // Correlation of each row with itself shifted by one tile (16 px), over the middle rows.
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    let (mut mean_a, mut n) = (0.0, 0.0);
    for y in (64..448).step_by(8) {
        for x in 32..464 {
            mean_a += lum(x, y) + lum(x + 16, y);
            n += 2.0;
        }
    }
    let m = mean_a / n;
    for y in (64..448).step_by(8) {
        for x in 32..464 {
            let (a, b) = (lum(x, y) - m, lum(x + 16, y) - m);
            sab += a * b;
            saa += a * a;
            sbb += b * b;
        }
    }
    let corr = sab / (saa * sbb).sqrt();
    assert!(saa / n > 20.0, "the texture is drawn (variance {})", saa / n);
    assert!(corr < 0.5, "one tile along, the lawn matches itself with correlation {corr:.2}");
}
