//! Issue 15: night vision. Under moonlight the eye sees with its rods: colours fade and the
//! scene turns bluish (the Purkinje shift; Jensen et al. 2000, CIE 191:2010 for the mesopic
//! range). A green lawn lit by the full Moon must come out nearly grey with blue over red, the
//! same lawn in daylight green. Without an adapter these tests fail.

use astro::sky::{sky_at, SkyOptions};
use astro::topocentric::{Atmosphere, Observer};
use glam::DVec3;
use render::camera::Camera;
use render::gpu_scene::GpuScene;
use render::offscreen::{FrameSettings, Renderer};
use render::shadow::ShadowSettings;
use render::sky::compose::{compose, night_vision};

mod common;
use common::{base_settings, gpu, load_model};

#[test]
fn the_adaptation_follows_the_illuminance() {
    assert_eq!(night_vision(400.0), 0.0, "sunset: cones");
    assert_eq!(night_vision(1e-4), 1.0, "a moonless night: rods");
    let moon = night_vision(0.25);
    assert!(moon > 0.5 && moon < 0.8, "full Moon: mesopic, {moon}");
    assert!(night_vision(1.0) < night_vision(0.1), "darker is more scotopic");
}

/// Saturation (max − min)/max and blue − red of the mean colour at the image centre.
fn look(jd_ut: f64) -> (f64, f64, f32) {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(d.path().join("g.mtl"), "newmtl green\nKa 0.1 0.3 0.05\nKd 0.1 0.3 0.05\n")
        .unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        d.path().join("g.obj"),
        "mtllib g.mtl\nv -50 -50 0\nv 50 -50 0\nv 50 50 0\nv -50 50 0\nvn 0 0 1\nusemtl green\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let sc = load_model(d.path(), "g.obj");
    let obs = Observer::from_degrees(51.198, 11.863, 150.0).unwrap_or_else(|e| panic!("{e}"));
    let sky = sky_at(&obs, jd_ut, &SkyOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let c = compose(&sky, &Atmosphere::default(), false);
    let g = gpu();
    let gs = GpuScene::upload(&g, &sc, jd_ut);
    let mut r = Renderer::new(&g, &gs, 1);
    r.set_sky(&g, Some(&c.sky));
    let cam = Camera {
        eye: DVec3::new(0.0, 0.0, 1.7),
        azimuth_deg: 0.0,
        altitude_deg: -60.0,
        fov_deg: 30.0,
        near: 0.1,
        far: 500.0,
    };
    let s = FrameSettings {
        sky: true,
        tone_map: true,
        night_vision: c.night_vision as f32,
        shadows: ShadowSettings { enabled: false, ..ShadowSettings::default() },
        ..base_settings(cam, (64, 64), c.light)
    };
    let f = r.render(&g, &gs, &sc, &s).unwrap_or_else(|e| panic!("{e}"));
    let mut sum = [0.0f64; 3];
    for y in 24..40 {
        for x in 24..40 {
            let i = ((y * 64 + x) * 4) as usize;
            for (k, v) in sum.iter_mut().enumerate() {
                *v += f.image.rgba[i + k] as f64;
            }
        }
    }
    let max = sum.iter().fold(0.0f64, |m, &v| m.max(v));
    let min = sum.iter().fold(f64::INFINITY, |m, &v| m.min(v));
    ((max - min) / max.max(1e-9), (sum[2] - sum[0]) / 256.0, c.night_vision as f32)
}

#[test]
fn a_moonlit_lawn_is_grey_blue_and_a_sunlit_one_green() {
    // 2024-06-21 11:10 UT: the Sun at 62°. 2026-01-03 23:00 UT: the full Moon high in the south.
    let (day_sat, _, day_nv) = look(2460482.965277778);
    let (night_sat, night_blue, night_nv) = look(2461044.458333333);
    assert_eq!(day_nv, 0.0);
    assert!(night_nv > 0.5, "moonlight is mesopic: {night_nv}");
    assert!(day_sat > 0.5, "daylight keeps the lawn green: saturation {day_sat:.2}");
    assert!(night_sat < 0.35, "moonlight takes the colour: saturation {night_sat:.2}");
    assert!(night_blue > 0.0, "and shifts it toward blue: blue − red {night_blue:.1}");
}
