//! Issue 15: sunlit open ground at a low Sun. Flat ground with one post far from where it is
//! measured is fully lit (the reference: nothing stands between the ground and the Sun; a ray
//! caster agrees trivially), so the shadow AOV there must be 1 for every filter, every cascade
//! and every solar altitude down to 3°: a lower value darkens the sunrise ground the program is
//! for, and differs per cascade into visible seams. Without an adapter these tests fail.

use glam::DVec3;
use render::camera::Camera;
use render::gpu_scene::GpuScene;
use render::offscreen::{FrameLight, FrameSettings, Renderer};
use render::shadow::{ShadowFilter, ShadowSettings};

mod common;
use common::{base_settings, gpu, load_model};

/// A 600 m ground square at z = 0 and a 0.3 m × 3 m post 150 m to the north-west.
fn ground_and_post() -> (tempfile::TempDir, scene::Scene) {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(d.path().join("g.mtl"), "newmtl grey\nKa 0.3 0.3 0.3\nKd 0.3 0.3 0.3\n")
        .unwrap_or_else(|e| panic!("{e}"));
    let mut obj = String::from(
        "mtllib g.mtl\nusemtl grey\nv -300 -300 0\nv 300 -300 0\nv 300 300 0\nv -300 300 0\nf 1 2 3\nf 1 3 4\n",
    );
    let (x0, y0, s, h) = (-106.0f32, 106.0f32, 0.15f32, 3.0f32);
    for z in [0.0, h] {
        for (dx, dy) in [(-s, -s), (s, -s), (s, s), (-s, s)] {
            obj.push_str(&format!("v {} {} {z}\n", x0 + dx, y0 + dy));
        }
    }
    // Vertices 5–8 at the foot, 9–12 at the top: four sides and the top.
    obj.push_str("f 5 6 10 9\nf 6 7 11 10\nf 7 8 12 11\nf 8 5 9 12\nf 9 10 11 12\n");
    std::fs::write(d.path().join("g.obj"), obj).unwrap_or_else(|e| panic!("{e}"));
    let s = load_model(d.path(), "g.obj");
    (d, s)
}

fn sun(az_deg: f64, alt_deg: f64) -> [f32; 3] {
    let (a, h) = (az_deg.to_radians(), alt_deg.to_radians());
    [(h.cos() * a.sin()) as f32, (h.cos() * a.cos()) as f32, h.sin() as f32]
}

/// The Sun's light at azimuth 120° and altitude `alt_deg`, with the solar disc's radius for
/// PCSS.
fn sun_light(alt_deg: f64) -> FrameLight {
    FrameLight {
        direction: sun(120.0, alt_deg),
        directional: [0.7; 3],
        ambient: [0.2; 3],
        ground_albedo: None,
        specular: 0.0,
        emissive: 0.0,
        angular_radius: 0.00465,
    }
}

#[test]
fn open_ground_is_fully_lit_at_a_low_sun_for_every_filter_and_cascade() {
    let g = gpu();
    let (_d, sc) = ground_and_post();
    let gs = GpuScene::upload(&g, &sc, 2_451_545.0);
    let mut r = Renderer::new(&g, &gs, 1);
    let mut worst: Vec<String> = Vec::new();
    let mut failed = false;
    for alt in [3.0, 7.0, 16.0, 25.0] {
        for (name, filter) in ShadowFilter::ALL {
            // Looking along the ground toward the Sun's side and across it: the near cascades
            // under the eye, the far ones toward the horizon.
            for view_az in [90.0, 180.0] {
                let cam = Camera {
                    eye: DVec3::new(0.0, 0.0, 1.7),
                    azimuth_deg: view_az,
                    altitude_deg: -12.0,
                    fov_deg: 70.0,
                    near: 0.3,
                    far: 1000.0,
                };
                let light = sun_light(alt);
                let shadows = ShadowSettings { filter, splits: 4, map_size: 2048, ..ShadowSettings::default() };
                let s = FrameSettings { aovs: true, shadows, ..base_settings(cam, (192, 108), light) };
                let f = r.render(&g, &gs, &sc, &s).unwrap_or_else(|e| panic!("{e}"));
                let a = f.aovs.as_ref().unwrap_or_else(|| panic!("no AOVs"));
                let mut v: Vec<f32> = Vec::new();
                for (i, p) in a.surface.iter().enumerate() {
                    // Ground points 2 m or more from the eye and 40 m or more from the post.
                    let Some(p) = p else { continue };
                    let (dx, dy) = (p[0] + 106.0, p[1] - 106.0);
                    if p[2].abs() > 0.01
                        || (dx * dx + dy * dy).sqrt() < 40.0
                        || (p[0] * p[0] + p[1] * p[1]).sqrt() < 2.0
                    {
                        continue;
                    }
                    v.push(a.normal_shadow[i][3]);
                }
                assert!(v.len() > 1000, "{name} {alt}°: {} ground pixels", v.len());
                let mean = v.iter().map(|&x| x as f64).sum::<f64>() / v.len() as f64;
                let min = v.iter().fold(1.0f32, |m, &x| m.min(x));
                worst.push(format!("{name} alt {alt}° view {view_az}°: mean {mean:.4} min {min:.3}"));
                // The bar: ≥ 0.99 everywhere; above 5° nearly exact.
                let (mean_min, min_min) = if alt < 5.0 { (0.99, 0.85) } else { (0.998, 0.93) };
                if mean < mean_min || min < min_min {
                    failed = true;
                }
            }
        }
    }
    eprintln!("{}", worst.join("\n"));
    assert!(!failed, "open ground is not fully lit:\n{}", worst.join("\n"));
}

/// The same ground through the cube faces of an equirectangular image at a 7° Sun: no step in
/// brightness where one face meets the next (each face has its own cascades).
#[test]
fn an_equirect_of_open_ground_has_no_step_at_the_face_edges() {
    let g = gpu();
    let (_d, sc) = ground_and_post();
    let gs = GpuScene::upload(&g, &sc, 2_451_545.0);
    let mut r = Renderer::new(&g, &gs, 1);
    let cam = Camera {
        eye: DVec3::new(0.0, 0.0, 1.7),
        azimuth_deg: 0.0,
        altitude_deg: 0.0,
        fov_deg: 90.0,
        near: 0.3,
        far: 1000.0,
    };
    let light = sun_light(7.0);
    let s = FrameSettings { shadows: ShadowSettings::default(), ..base_settings(cam, (512, 256), light) };
    let f = r
        .render_projected(&g, &gs, &sc, &s, render::projection::Projection::Equirect, Some(256))
        .unwrap_or_else(|e| panic!("{e}"));
    let img = &f.image;
    let lum = |x: u32, y: u32| {
        let i = ((y * img.width + x) * 4) as usize;
        0.2126 * img.rgba[i] as f64 + 0.7152 * img.rgba[i + 1] as f64 + 0.0722 * img.rgba[i + 2] as f64
    };
    // Face edges at view azimuths ±45° and ±135°: columns 64, 192, 320, 448 of 512 (the left
    // edge at azimuth −180°). Rows below the horizon (altitude −10° … −60°), away from the post.
    let mut worst = 0.0f64;
    for y in (142..=213).step_by(7) {
        for x in [64u32, 192, 320, 448] {
            let step = (lum(x + 2, y) - lum(x - 3, y)).abs();
            worst = worst.max(step);
        }
    }
    assert!(worst <= 2.0, "a step of {worst:.1} grey levels at a cube face edge");
}
