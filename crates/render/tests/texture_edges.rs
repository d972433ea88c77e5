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
