//! The projections of CONVENTIONS.md against their formulas, written out here in f64: a ring
//! of twelve small coloured cubes every 30° of azimuth at 20° altitude, 20 m from the eye,
//! must appear (centroid of each cube's pixels) where the projection puts its centre, within a
//! pixel. On the machine's adapter; fails without one.

use glam::DVec3;
use render::camera::Camera;
use render::gpu_scene::GpuScene;
use render::offscreen::{FrameSettings, Renderer};
use render::projection::Projection;
use render::shadow::ShadowSettings;
use std::f64::consts::PI;

mod common;
use common::{base_settings, gpu, grey_light, load_model};

const ALT: f64 = 20.0;

/// The marker's centre direction (east, north, up) for azimuth `az` degrees.
fn dir(az: f64, alt: f64) -> DVec3 {
    let (a, h) = (az.to_radians(), alt.to_radians());
    DVec3::new(h.cos() * a.sin(), h.cos() * a.cos(), h.sin())
}

fn ring() -> scene::Scene {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let mut mtl = String::new();
    let mut obj = String::from("mtllib r.mtl\n");
    for k in 0..12 {
        // Red channel identifies the marker: (k + 1) / 13 in linear light.
        let r = (k + 1) as f64 / 13.0;
        mtl += &format!("newmtl m{k}\nKa {r} 0 1\nKd 0 0 0\n");
        let c = dir(30.0 * k as f64, ALT) * 20.0;
        let h = 1.0;
        obj += &format!("o marker{k}\nusemtl m{k}\n");
        for i in 0..8 {
            let p = c + DVec3::new(
                if i & 1 == 0 { -h } else { h },
                if i & 2 == 0 { -h } else { h },
                if i & 4 == 0 { -h } else { h },
            );
            obj += &format!("v {} {} {}\n", p.x, p.y, p.z);
        }
        let b = 8 * k + 1;
        for f in [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
            obj += &format!("f {} {} {} {}\n", b + f[0], b + f[1], b + f[2], b + f[3]);
        }
    }
    std::fs::write(d.path().join("r.mtl"), mtl).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(d.path().join("r.obj"), obj).unwrap_or_else(|e| panic!("{e}"));
    load_model(d.path(), "r.obj")
}

/// Centroids (x, y in pixels, from the top left) of each marker's pixels.
fn centroids(img: &render::offscreen::Image) -> [Option<(f64, f64)>; 12] {
    let mut sums = [(0.0, 0.0, 0.0f64); 12];
    for y in 0..img.height {
        for x in 0..img.width {
            let i = ((y * img.width + x) * 4) as usize;
            let (r, g, b) = (img.rgba[i], img.rgba[i + 1], img.rgba[i + 2]);
            let lin = |v: u8| {
                let c = v as f64 / 255.0;
                if c <= 0.04045 {
                    c / 12.92
                } else {
                    ((c + 0.055) / 1.055).powf(2.4)
                }
            };
            // Edge pixels are the marker's colour mixed with the black background (in linear
            // light): the red-to-blue ratio still names the marker, the blue is its coverage.
            let (rl, bl) = (lin(r), lin(b));
            if bl < 0.05 || g > 40 {
                continue;
            }
            let k = (rl / bl * 13.0 - 1.0).round();
            if (0.0..12.0).contains(&k) {
                let s = &mut sums[k as usize];
                s.0 += (x as f64 + 0.5) * bl;
                s.1 += (y as f64 + 0.5) * bl;
                s.2 += bl;
            }
        }
    }
    sums.map(|(x, y, n)| (n >= 3.0).then(|| (x / n, y / n)))
}

/// Where the projection puts direction `d` for a camera looking north at the horizon (view
/// azimuth 0, altitude 0), image `w`×`h`, FOV `fov` degrees across the width.
fn expected(p: Projection, d: DVec3, w: f64, h: f64, fov: f64) -> Option<(f64, f64)> {
    let (f, r, u) = (DVec3::Y, DVec3::X, DVec3::Z);
    let az = d.x.atan2(d.y);
    let alt = d.z.asin();
    let half = fov.to_radians() / 2.0;
    let polar = |rho: f64| {
        let phi = d.dot(u).atan2(d.dot(r));
        (w / 2.0 + rho * w / 2.0 * phi.cos(), h / 2.0 - rho * w / 2.0 * phi.sin())
    };
    let theta = d.dot(f).clamp(-1.0, 1.0).acos();
    let xy = match p {
        Projection::Fisheye => polar(theta / half),
        Projection::Stereographic => polar((theta / 2.0).tan() / (half / 2.0).tan()),
        Projection::Equirect => (((az / (2.0 * PI) + 0.5).rem_euclid(1.0)) * w, (0.5 - alt / PI) * h),
        Projection::Cylindrical => {
            let daz = (az + PI).rem_euclid(2.0 * PI) - PI;
            (w / 2.0 + daz / half * w / 2.0, h / 2.0 - alt.tan() / half * w / 2.0)
        }
        Projection::Domemaster => {
            let rho = (PI / 2.0 - alt) / (PI / 2.0) * w / 2.0;
            // The view azimuth (0) at the bottom, mirrored: φ = az − A − 90°.
            let phi = az - PI / 2.0;
            (w / 2.0 + rho * phi.cos(), h / 2.0 - rho * phi.sin())
        }
        Projection::Perspective => return None,
    };
    (xy.0 > 4.0 && xy.0 < w - 4.0 && xy.1 > 4.0 && xy.1 < h - 4.0).then_some(xy)
}

/// Flat, unshadowed, untone-mapped settings from the origin looking north with `fov`, at `size`.
fn flat_settings(fov: f64, size: (u32, u32)) -> FrameSettings {
    FrameSettings {
        normal_maps: false,
        shadows: ShadowSettings { enabled: false, ..Default::default() },
        parallax_scale: 0.0,
        sky: false,
        tone_map: false,
        ..base_settings(
            Camera { eye: DVec3::ZERO, azimuth_deg: 0.0, altitude_deg: 0.0, fov_deg: fov, near: 0.3, far: 100.0 },
            size,
            grey_light([0.0, 0.0, 1.0], 0.0, 1.0, 0.0),
        )
    }
}

#[test]
fn projections_put_the_ring_where_their_formulas_do() {
    let sc = ring();
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    for (p, w, h, fov) in [
        (Projection::Fisheye, 384, 384, 360.0),
        (Projection::Stereographic, 256, 256, 200.0),
        (Projection::Equirect, 384, 192, 0.0),
        (Projection::Cylindrical, 384, 192, 200.0),
        (Projection::Domemaster, 384, 384, 0.0),
    ] {
        let settings = flat_settings(fov, (w, h));
        let f = r.render_projected(&gpu, &gs, &sc, &settings, p, None).unwrap_or_else(|e| panic!("{e}"));
        let got = centroids(&f.image);
        if std::env::var_os("SCENERY3D_PROJ_DEBUG").is_some() {
            let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/golden-diff");
            let _ = std::fs::create_dir_all(&out);
            common::encode(&out.join(format!("proj_{}.png", p.name())), &f.image);
        }
        let mut checked = 0;
        for (k, g) in got.iter().enumerate() {
            let want = expected(p, dir(30.0 * k as f64, ALT), w as f64, h as f64, fov);
            match (want, g) {
                (Some(e), Some(c)) => {
                    let err = ((c.0 - e.0).powi(2) + (c.1 - e.1).powi(2)).sqrt();
                    assert!(
                        err < 1.0,
                        "{}: marker at {}° lands at {c:?}, the formula says {e:?} ({err:.2} px)",
                        p.name(),
                        30 * k
                    );
                    checked += 1;
                }
                (Some(e), None) => panic!("{}: marker at {}° missing (expected at {e:?})", p.name(), 30 * k),
                (None, _) => {}
            }
        }
        assert!(checked >= 5, "{}: only {checked} markers checked", p.name());
    }
}

/// Issue 15: outside the projection's image (the corners of the domemaster's square, and of a
/// 360° fisheye, beyond the antipode) a planetarium wants black, not the sky's background
/// colour (it was light blue). A fisheye of less than 360° fills its frame by design.
#[test]
fn outside_the_projections_circle_is_black() {
    let sc = ring();
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    for (p, fov) in [(Projection::Fisheye, 360.0), (Projection::Domemaster, 0.0)] {
        let settings = FrameSettings { background: [0.4, 0.6, 0.9], ..flat_settings(fov, (64, 64)) };
        let f = r.render_projected(&gpu, &gs, &sc, &settings, p, None).unwrap_or_else(|e| panic!("{e}"));
        let px = |x: u32, y: u32| {
            let i = ((y * f.image.width + x) * 4) as usize;
            [f.image.rgba[i], f.image.rgba[i + 1], f.image.rgba[i + 2]]
        };
        for (x, y) in [(0, 0), (63, 0), (0, 63), (63, 63), (2, 5)] {
            assert_eq!(px(x, y), [0, 0, 0], "{}: corner ({x}, {y})", p.name());
        }
        // Inside, the background is drawn where nothing is (the sky pass is off here).
        let c = px(32, 20);
        assert!(c[2] > 100, "{}: inside the circle {c:?}", p.name());
    }
}

/// Issue 15: the cube projections had no AOVs. At the pixel where each projection's formula
/// puts a marker's centre, the position AOV lies on that marker (a 2 m cube: within √3 m of
/// its centre), the depth is the distance from the eye along the ray, and outside the
/// domemaster's circle there is no surface.
#[test]
fn cube_projections_write_aovs_where_their_formulas_put_the_ring() {
    let sc = ring();
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    for (p, w, h, fov) in [
        (Projection::Equirect, 256, 128, 0.0),
        (Projection::Domemaster, 192, 192, 0.0),
        (Projection::Fisheye, 192, 192, 360.0),
    ] {
        let settings = FrameSettings { aovs: true, ..flat_settings(fov, (w, h)) };
        let f = r.render_projected(&gpu, &gs, &sc, &settings, p, None).unwrap_or_else(|e| panic!("{e}"));
        let a = f.aovs.unwrap_or_else(|| panic!("{}: no AOVs", p.name()));
        assert_eq!((a.width, a.height), (w, h));
        let mut checked = 0;
        for k in 0..12 {
            let centre = dir(30.0 * k as f64, ALT) * 20.0;
            let Some((x, y)) = expected(p, dir(30.0 * k as f64, ALT), w as f64, h as f64, fov) else { continue };
            let i = (y as u32 * w + x as u32) as usize;
            let s = a.surface[i].unwrap_or_else(|| panic!("{}: marker {k} at ({x:.1}, {y:.1}) is sky", p.name()));
            let pos = DVec3::new(s[0] as f64, s[1] as f64, s[2] as f64);
            assert!(
                (pos - centre).length() < 3f64.sqrt() + 0.05,
                "{}: marker {k}: position {pos} off {centre}",
                p.name()
            );
            assert!(
                (s[3] as f64 - pos.length()).abs() < 1e-3,
                "{}: marker {k}: depth {} at distance {}",
                p.name(),
                s[3],
                pos.length()
            );
            checked += 1;
        }
        assert!(checked >= 5, "{}: only {checked} markers checked", p.name());
        if p == Projection::Domemaster {
            assert!(a.surface[0].is_none(), "the domemaster's corner has no surface");
        }
    }
}
