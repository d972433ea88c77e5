//! Renders on the machine's adapter (a software one in CI: Mesa's llvmpipe or lavapipe),
//! compared with a committed reference image that was looked at, and with values worked out by
//! hand. Without an adapter these tests fail: they never pass silently.

use glam::DVec3;
use render::camera::Camera;
use render::gpu_scene::GpuScene;
use render::offscreen::{FrameLight, FrameSettings, Image, Renderer};
use render::shadow::ShadowSettings;
use scene::{load_scene, LoadOptions};

mod common;
use common::{base_settings, check, encode, gpu, grey_light, load_model};

#[test]
fn goseck_overview_matches_the_reference() {
    let gpu = gpu();
    let src = scene::discover::resolve_scene_arg(None).unwrap_or_else(|e| panic!("{e}"));
    let sc = load_scene(src, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    // From 80 m south-south-west, 35 m up, looking at the circle; a low Sun in the south-east.
    let sun_dir = {
        let (az, alt) = (135f64.to_radians(), 20f64.to_radians());
        [(alt.cos() * az.sin()) as f32, (alt.cos() * az.cos()) as f32, alt.sin() as f32]
    };
    let settings = FrameSettings {
        background: [0.3, 0.5, 0.85],
        ..base_settings(
            Camera {
                eye: DVec3::new(-26.0, -76.0, 35.0),
                azimuth_deg: 20.0,
                altitude_deg: -23.6,
                fov_deg: 70.0,
                near: 0.3,
                far: 3000.0,
            },
            (192, 108),
            FrameLight {
                direction: sun_dir,
                directional: [0.6, 0.55, 0.45],
                ambient: [0.3; 3],
                ground_albedo: None,
                specular: 0.5,
                emissive: 0.0,
                angular_radius: 0.2666f32.to_radians(),
            },
        )
    };
    let f = r.render(&gpu, &gs, &sc, &settings).unwrap_or_else(|e| panic!("{e}"));
    let (img, stats) = (f.image, f.stats);
    assert_eq!(stats.groups_drawn, 4);
    check("goseck_overview", &img);
}

fn srgb(c: f32) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let s = if c <= 0.0031308 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0).round() as u8
}

/// A 10 m quad facing −y (south) 5 m north of the origin, Kd = Ka = (0.8, 0.4, 0.2), in a
/// temporary folder that lives as long as the returned guard.
fn south_wall() -> (tempfile::TempDir, scene::Scene) {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(d.path().join("q.mtl"), "newmtl m\nKd 0.8 0.4 0.2\nKa 0.8 0.4 0.2\n")
        .unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        d.path().join("q.obj"),
        "mtllib q.mtl\nv -5 5 -5\nv 5 5 -5\nv 5 5 5\nv -5 5 5\nvn 0 -1 0\nusemtl m\nf 1//1 2//1 3//1 4//1\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let sc = load_model(d.path(), "q.obj");
    (d, sc)
}

#[test]
fn lit_quad_has_the_colour_worked_out_by_hand() {
    // A 10 m white-ish quad facing −y (south) 5 m north of the eye, lit from 60° off its normal:
    // colour = Ka·ambient + Kd·light·cos 60° in linear light, stored as sRGB. With Kd = Ka =
    // (0.8, 0.4, 0.2), ambient 0.1 and light 1.0: (0.48, 0.24, 0.12) → sRGB (184, 134, 97).
    let (_d, sc) = south_wall();
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    let (s, c) = 60f32.to_radians().sin_cos();
    let settings = base_settings(
        Camera { eye: DVec3::ZERO, azimuth_deg: 0.0, altitude_deg: 0.0, fov_deg: 60.0, near: 0.3, far: 100.0 },
        (32, 32),
        grey_light([s, -c, 0.0], 1.0, 0.1, 0.0),
    );
    let f = r.render(&gpu, &gs, &sc, &settings).unwrap_or_else(|e| panic!("{e}"));
    let (img, _) = (f.image, f.stats);
    let px = &img.rgba[(16 * 32 + 16) * 4..(16 * 32 + 16) * 4 + 4];
    let want = [0.8f32, 0.4, 0.2].map(|k| srgb(k * 0.1 + k * 0.5));
    for ch in 0..3 {
        assert!(px[ch].abs_diff(want[ch]) <= 1, "pixel {px:?}, expected {want:?}");
    }
    // Back-face culling: from behind (looking south at the quad's back) nothing is drawn.
    let behind = FrameSettings {
        camera: Camera {
            eye: DVec3::new(0.0, 10.0, 0.0),
            azimuth_deg: 180.0,
            altitude_deg: 0.0,
            fov_deg: 60.0,
            near: 0.3,
            far: 100.0,
        },
        ..settings
    };
    let f = r.render(&gpu, &gs, &sc, &behind).unwrap_or_else(|e| panic!("{e}"));
    let (img, _) = (f.image, f.stats);
    assert_eq!(&img.rgba[(16 * 32 + 16) * 4..(16 * 32 + 16) * 4 + 3], &[0, 0, 0], "the back face is culled");
}

#[test]
fn a_wall_in_the_shade_gets_half_the_sky_and_half_the_sunlit_ground() {
    // The same quad, a wall facing south, now with the light behind it (from the north, 30° up:
    // its face is in the shade) and the hemisphere ambient of the physical sky on: sky ambient
    // 0.2, ground albedo 0.3, directional 1.0. By the view factors of a vertical surface, it
    // receives half the sky, 0.1, and half the light the ground reflects, 0.3 × (0.2 + 1.0 ×
    // sin 30°) / 2 = 0.105: Ka × 0.205, with Ka = (0.8, 0.4, 0.2): (0.164, 0.082, 0.041) → sRGB
    // (112, 80, 57). Stellarium's uniform ambient (no ground albedo) gives Ka × 0.2.
    let (_d, sc) = south_wall();
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    let (s, c) = 30f32.to_radians().sin_cos();
    let light = FrameLight { ground_albedo: Some([0.3; 3]), ..grey_light([0.0, c, s], 1.0, 0.2, 0.0) };
    let cam = Camera { eye: DVec3::ZERO, azimuth_deg: 0.0, altitude_deg: 0.0, fov_deg: 60.0, near: 0.3, far: 100.0 };
    let mut px = |light: FrameLight| {
        let f = r.render(&gpu, &gs, &sc, &base_settings(cam, (32, 32), light)).unwrap_or_else(|e| panic!("{e}"));
        let i = (16 * 32 + 16) * 4;
        [f.image.rgba[i], f.image.rgba[i + 1], f.image.rgba[i + 2]]
    };
    let got = px(light);
    let want = [0.8f32, 0.4, 0.2].map(|k| srgb(k * 0.205));
    for ch in 0..3 {
        assert!(got[ch].abs_diff(want[ch]) <= 1, "hemisphere: pixel {got:?}, expected {want:?}");
    }
    let got = px(FrameLight { ground_albedo: None, ..light });
    let want = [0.8f32, 0.4, 0.2].map(|k| srgb(k * 0.2));
    for ch in 0..3 {
        assert!(got[ch].abs_diff(want[ch]) <= 1, "uniform: pixel {got:?}, expected {want:?}");
    }
}

#[test]
fn alpha_tested_fence_and_transparent_pane() {
    // A red wall 10 m north; in front of it, on the left, a fence whose texture is opaque white
    // bars and fully transparent gaps (alpha-tested, bAlphatest), and on the right a blue pane
    // with d = 0.5 (blended). Expected by hand: through the fence gaps the red wall; on the bars
    // white; through the pane an even mix of blue and red.
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let mut bars = Vec::new();
    for _y in 0..8 {
        for x in 0..8 {
            bars.extend_from_slice(if x % 4 < 2 { &[255, 255, 255, 255] } else { &[0, 0, 0, 0] });
        }
    }
    encode(&d.path().join("bars.png"), &Image { width: 8, height: 8, rgba: bars });
    std::fs::write(
        d.path().join("s.mtl"),
        "newmtl wall\nKd 1 0 0\nKa 1 0 0\nnewmtl fence\nKd 1 1 1\nKa 1 1 1\nmap_Kd bars.png\nbAlphatest 1\nbBackface 1\nnewmtl pane\nKd 0 0 1\nKa 0 0 1\nd 0.5\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        d.path().join("s.obj"),
        "mtllib s.mtl\nvn 0 -1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
         v -8 10 -5\nv 8 10 -5\nv 8 10 5\nv -8 10 5\nusemtl wall\nf 1/1/1 2/2/1 3/3/1 4/4/1\n\
         v -4 6 -2\nv 0 6 -2\nv 0 6 2\nv -4 6 2\nusemtl fence\nf 5/1/1 6/2/1 7/3/1 8/4/1\n\
         v 0.5 6 -2\nv 4.5 6 -2\nv 4.5 6 2\nv 0.5 6 2\nusemtl pane\nf 9/1/1 10/2/1 11/3/1 12/4/1\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let sc = load_model(d.path(), "s.obj");
    assert!(sc.warnings.is_empty(), "{:?}", sc.warnings.to_strings());
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    // Ambient only: every surface shows exactly its Ka (no shading to reason about).
    let camera = Camera { eye: DVec3::ZERO, azimuth_deg: 0.0, altitude_deg: 0.0, fov_deg: 90.0, near: 0.3, far: 100.0 };
    let settings = FrameSettings::new(camera, (128, 64), FrameLight { ambient: [1.0; 3], ..FrameLight::DARK });
    let f = r.render(&gpu, &gs, &sc, &settings).unwrap_or_else(|e| panic!("{e}"));
    let (img, _) = (f.image, f.stats);
    let at = |x: u32, y: u32| {
        let i = ((y * img.width + x) * 4) as usize;
        [img.rgba[i], img.rgba[i + 1], img.rgba[i + 2]]
    };
    // The fence spans x = −4…0 m at 6 m: image columns 64 + (−4/6)·64 ≈ 21 … 64. Its texture
    // repeats once: bars at u ∈ [0, 0.25) ∪ [0.5, 0.75).
    let col = |u: f64| (64.0 + (-4.0 + 4.0 * u) / 6.0 * 64.0) as u32;
    assert_eq!(at(col(0.12), 32), [255, 255, 255], "a bar");
    assert_eq!(at(col(0.37), 32), [255, 0, 0], "the wall through a gap");
    assert_eq!(at(col(0.62), 32), [255, 255, 255], "a bar");
    // The pane spans x = 0.5…4.5 m: half blue over red, blended in linear light: sRGB
    // (0.5 → 188) for both channels.
    let p = at((64.0 + 2.5 / 6.0 * 64.0) as u32, 32);
    assert!(p[0].abs_diff(188) <= 2 && p[1] == 0 && p[2].abs_diff(188) <= 2, "pane {p:?}");
    // Above the pane and the fence, the wall; beside the wall, the background.
    assert_eq!(at(64, 5), [255, 0, 0], "the wall above the fence and the pane");
    assert_eq!(at(2, 32), [0, 0, 0], "the background beside the wall");
    check("fence_and_pane", &img);
    // The AOVs see the first surface, the pane too (issue 15: blended surfaces had none): the
    // pane's plane at y = 6 m with its opacity 0.5, the wall at 10 m through a fence gap, a bar
    // at 6 m, opaque.
    let f = r.render(&gpu, &gs, &sc, &FrameSettings { aovs: true, ..settings }).unwrap_or_else(|e| panic!("{e}"));
    let a = f.aovs.unwrap_or_else(|| panic!("no AOVs"));
    let aov = |x: u32, y: u32| {
        let i = (y * a.width + x) as usize;
        (a.surface[i].unwrap_or_else(|| panic!("sky at ({x}, {y})")), a.albedo[i])
    };
    let (p, alb) = aov((64.0 + 2.5 / 6.0 * 64.0) as u32, 32);
    assert!((p[1] - 6.0).abs() < 1e-3 && (alb[3] - 0.5).abs() < 0.01, "pane: position {p:?}, albedo {alb:?}");
    let (p, _) = aov(col(0.37), 32);
    assert!((p[1] - 10.0).abs() < 1e-3, "the wall through a gap: {p:?}");
    let (p, alb) = aov(col(0.12), 32);
    assert!((p[1] - 6.0).abs() < 1e-3 && alb[3] > 0.99, "a bar: {p:?} {alb:?}");
}

#[test]
fn torch_lights_by_stellarium_attenuation() {
    // The quad of the lit-quad test 2 m in front of the eye, no Sun and no ambient, the torch at
    // Stellarium's defaults (brightness 0.5, range 5 m): at the centre d = 2 m, facing the eye, so
    // colour = Kd · 0.5 · (1 − 4/25)² = Kd · 0.3528 in linear light.
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(d.path().join("q.mtl"), "newmtl m\nKd 0.8 0.4 0.2\nKa 0.8 0.4 0.2\n")
        .unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        d.path().join("q.obj"),
        "mtllib q.mtl\nv -5 2 -5\nv 5 2 -5\nv 5 2 5\nv -5 2 5\nvn 0 -1 0\nusemtl m\nf 1//1 2//1 3//1 4//1\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let sc = load_model(d.path(), "q.obj");
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    let settings = FrameSettings {
        torch: Some(render::offscreen::Torch::default()),
        parallax_scale: 0.0,
        sky: false,
        tone_map: false,
        ..base_settings(
            Camera { eye: DVec3::ZERO, azimuth_deg: 0.0, altitude_deg: 0.0, fov_deg: 60.0, near: 0.3, far: 100.0 },
            (32, 32),
            grey_light([0.0, 0.0, 1.0], 0.0, 0.0, 0.0),
        )
    };
    let img = r.render(&gpu, &gs, &sc, &settings).unwrap_or_else(|e| panic!("{e}")).image;
    let px = &img.rgba[(16 * 32 + 16) * 4..(16 * 32 + 16) * 4 + 3];
    let want = [0.8f32, 0.4, 0.2].map(|k| srgb(k * 0.5 * 0.84 * 0.84));
    for ch in 0..3 {
        assert!(px[ch].abs_diff(want[ch]) <= 2, "pixel {px:?}, expected {want:?}");
    }
    // Out of range (the quad at 6 m): black.
    let far = FrameSettings { camera: Camera { eye: DVec3::new(0.0, -4.0, 0.0), ..settings.camera }, ..settings };
    let img = r.render(&gpu, &gs, &sc, &far).unwrap_or_else(|e| panic!("{e}")).image;
    assert_eq!(&img.rgba[(16 * 32 + 16) * 4..(16 * 32 + 16) * 4 + 3], &[0, 0, 0]);
}

#[test]
fn parallax_mapping_shifts_a_sunken_texture_along_the_view() {
    // A 4 m floor with one texture over it: red for u < 0.5, blue beyond, and a height map that
    // is black everywhere (the whole surface sunk by the parallax scale s, in texture units).
    // Seen from the west at 45°, the view ray enters the sunken surface s·(v.x/v.z) = s further
    // east in u, so the red–blue boundary appears s·4 m = 0.2 m west of x = 0 (s = 0.05).
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let mut tex = Vec::new();
    for _y in 0..64 {
        for x in 0..64 {
            tex.extend_from_slice(if x < 32 { &[255, 0, 0, 255] } else { &[0, 0, 255, 255] });
        }
    }
    encode(&d.path().join("rb.png"), &Image { width: 64, height: 64, rgba: tex });
    encode(&d.path().join("low.png"), &Image { width: 4, height: 4, rgba: [0, 0, 0, 255].repeat(16) });
    std::fs::write(d.path().join("p.mtl"), "newmtl m\nKd 1 1 1\nKa 1 1 1\nmap_Kd rb.png\nmap_height low.png\n")
        .unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        d.path().join("p.obj"),
        "mtllib p.mtl\nv -2 -2 0\nv 2 -2 0\nv 2 2 0\nv -2 2 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nusemtl m\nf 1/1/1 2/2/1 3/3/1 4/4/1\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let sc = load_model(d.path(), "p.obj");
    assert!(sc.warnings.is_empty(), "{:?}", sc.warnings.to_strings());
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    let boundary = |scale: f32, r: &mut Renderer| {
        let settings = FrameSettings {
            shadows: ShadowSettings { enabled: false, ..Default::default() },
            aovs: true,
            parallax_scale: scale,
            sky: false,
            tone_map: false,
            ..base_settings(
                Camera {
                    eye: DVec3::new(-20.0 * 0.5f64.sqrt(), 0.0, 20.0 * 0.5f64.sqrt()),
                    azimuth_deg: 90.0,
                    altitude_deg: -45.0,
                    fov_deg: 10.0,
                    near: 0.3,
                    far: 100.0,
                },
                (64, 256),
                grey_light([0.0, 0.0, 1.0], 0.0, 1.0, 0.0),
            )
        };
        let f = r.render(&gpu, &gs, &sc, &settings).unwrap_or_else(|e| panic!("{e}"));
        let a = f.aovs.unwrap_or_else(|| panic!("no AOVs"));
        // Looking east, the image's columns run west–east: the world x where the albedo turns
        // from red to blue along the middle column.
        let x = a.width / 2;
        let mut row: Vec<(f32, bool)> = (0..a.height)
            .filter_map(|y| {
                let i = (y * a.width + x) as usize;
                a.surface[i].map(|p| (p[0], a.albedo[i][0] > a.albedo[i][2]))
            })
            .collect();
        row.sort_by(|a, b| a.0.total_cmp(&b.0));
        row.windows(2).find(|w| w[0].1 && !w[1].1).map(|w| 0.5 * (w[0].0 + w[1].0)).unwrap_or(f32::NAN)
    };
    let flat = boundary(0.0, &mut r);
    let sunk = boundary(0.05, &mut r);
    assert!(flat.abs() < 0.03, "without parallax the boundary is at x = 0: {flat}");
    assert!((sunk - flat + 0.2).abs() < 0.04, "with parallax it moves 0.2 m west: {flat} → {sunk}");
}

#[test]
fn tiled_renders_match_one_piece() {
    // Images larger than the device's limit are drawn in tiles of an off-axis projection; here
    // tiling is forced (64-pixel tiles, the last ones partial) and the stitched image and AOVs
    // must equal the one-piece render (PCF shadows: no per-pixel noise that depends on tiles).
    let gpu = gpu();
    let src = scene::discover::resolve_scene_arg(None).unwrap_or_else(|e| panic!("{e}"));
    let sc = load_scene(src, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    let settings = FrameSettings {
        background: [0.3, 0.5, 0.85],
        shadows: ShadowSettings { filter: render::shadow::ShadowFilter::Pcf, ..Default::default() },
        aovs: true,
        ..base_settings(
            Camera {
                eye: DVec3::new(-26.0, -76.0, 35.0),
                azimuth_deg: 20.0,
                altitude_deg: -23.6,
                fov_deg: 70.0,
                near: 0.3,
                far: 3000.0,
            },
            (200, 120),
            FrameLight {
                direction: [0.5, -0.5, 0.707],
                directional: [0.7; 3],
                ambient: [0.3; 3],
                ground_albedo: None,
                specular: 0.5,
                emissive: 0.0,
                angular_radius: 0.0,
            },
        )
    };
    let whole = r.render(&gpu, &gs, &sc, &settings).unwrap_or_else(|e| panic!("{e}"));
    r.set_max_tile(64);
    let tiled = r.render(&gpu, &gs, &sc, &settings).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((tiled.image.width, tiled.image.height), (200, 120));
    let bad = whole.image.rgba.iter().zip(&tiled.image.rgba).filter(|(a, b)| a.abs_diff(**b) > 3).count();
    if bad * 1000 >= whole.image.rgba.len() {
        let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/golden-diff");
        let _ = std::fs::create_dir_all(&out);
        encode(&out.join("tiled_whole.png"), &whole.image);
        encode(&out.join("tiled_tiles.png"), &tiled.image);
    }
    assert!(bad * 1000 < whole.image.rgba.len(), "{bad} channel values differ by more than 3 levels");
    let (a, b) = (whole.aovs.unwrap_or_else(|| panic!()), tiled.aovs.unwrap_or_else(|| panic!()));
    let (pa, pb) = (a.channel("position").unwrap_or_default().1, b.channel("position").unwrap_or_default().1);
    let far = pa.iter().zip(&pb).filter(|(x, y)| !(x.is_nan() && y.is_nan()) && (*x - *y).abs() > 0.05).count();
    assert!(far * 1000 < pa.len(), "{far} position values differ by more than 5 cm");
}

#[test]
fn a_known_normal_map_turns_the_lit_normal() {
    // The quad of the lit-quad test (facing −y, u along +x, v along +z) with a constant
    // tangent-space normal map tilted 60° toward +u: pixel (0.5 + 0.5 sin 60°, 0.5,
    // 0.5 + 0.5 cos 60°) = (238, 128, 191). MikkTSpace gives tangent +x, so the shading normal
    // is (sin 60°, −cos 60°, 0). Lit along that normal, diffuse is 1 (0.5 without the map):
    // colour = Kd · (ambient 0.1 + 1) = (0.88, 0.44, 0.22) → sRGB (241, 176, 130).
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    encode(&d.path().join("n.png"), &Image { width: 4, height: 4, rgba: [238, 128, 191, 255].repeat(16) });
    std::fs::write(d.path().join("q.mtl"), "newmtl m\nKd 0.8 0.4 0.2\nKa 0.8 0.4 0.2\nmap_bump n.png\n")
        .unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        d.path().join("q.obj"),
        "mtllib q.mtl\nv -5 5 -5\nv 5 5 -5\nv 5 5 5\nv -5 5 5\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 -1 0\nusemtl m\nf 1/1/1 2/2/1 3/3/1 4/4/1\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let sc = load_model(d.path(), "q.obj");
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    let (s, c) = 60f32.to_radians().sin_cos();
    let settings = FrameSettings {
        parallax_scale: 0.0,
        sky: false,
        tone_map: false,
        ..base_settings(
            Camera { eye: DVec3::ZERO, azimuth_deg: 0.0, altitude_deg: 0.0, fov_deg: 60.0, near: 0.3, far: 100.0 },
            (32, 32),
            grey_light([s, -c, 0.0], 1.0, 0.1, 0.0),
        )
    };
    let centre = |img: &Image| img.rgba[(16 * 32 + 16) * 4..(16 * 32 + 16) * 4 + 3].to_vec();
    let mapped = centre(&r.render(&gpu, &gs, &sc, &settings).unwrap_or_else(|e| panic!("{e}")).image);
    let want = [0.8f32, 0.4, 0.2].map(|k| srgb(k * 1.1));
    for ch in 0..3 {
        assert!(mapped[ch].abs_diff(want[ch]) <= 3, "pixel {mapped:?}, expected {want:?}");
    }
    let plain = centre(
        &r.render(&gpu, &gs, &sc, &FrameSettings { normal_maps: false, ..settings })
            .unwrap_or_else(|e| panic!("{e}"))
            .image,
    );
    let want = [0.8f32, 0.4, 0.2].map(|k| srgb(k * 0.6));
    for ch in 0..3 {
        assert!(plain[ch].abs_diff(want[ch]) <= 2, "without the map {plain:?}, expected {want:?}");
    }
}
