//! Shadows on the machine's adapter (llvmpipe or lavapipe in CI), measured through the
//! `shadow` and `position` AOVs against answers worked out by hand from the geometry. Without
//! an adapter these tests fail.

use glam::DVec3;
use render::camera::Camera;
use render::gpu_scene::GpuScene;
use render::offscreen::{Frame, FrameLight, FrameSettings, Renderer};
use render::shadow::{ShadowFilter, ShadowSettings};
use scene::Scene;

mod common;
use common::{base_settings, gpu, load_model};

/// The Sun's mean angular radius, radians (959.6″; Meeus, Astronomical Algorithms, ch. 55).
const SUN_RADIUS: f32 = 959.63 / 3600.0 * std::f32::consts::PI / 180.0;

fn light(direction: [f32; 3], angular_radius: f32) -> FrameLight {
    FrameLight {
        direction,
        directional: [0.7; 3],
        ambient: [0.2; 3],
        ground_albedo: None,
        specular: 0.0,
        emissive: 0.0,
        angular_radius,
    }
}

fn render(sc: &Scene, camera: Camera, size: (u32, u32), light: FrameLight, shadows: ShadowSettings) -> Frame {
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    let s = FrameSettings {
        camera,
        width: size.0,
        height: size.1,
        light,
        background: [0.3, 0.5, 0.85],
        normal_maps: true,
        culling: true,
        shadows,
        aovs: true,
        torch: None,
        parallax_scale: render::offscreen::PARALLAX_SCALE,
        sky: false,
        tone_map: false,
        night_vision: 0.0,
    };
    r.render(&gpu, &gs, sc, &s).unwrap_or_else(|e| panic!("{e}"))
}

/// Writes an OBJ into a temporary folder and loads it.
fn scene_of(obj: &str) -> Scene {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(d.path().join("s.mtl"), "newmtl m\nKd 0.8 0.8 0.8\nKa 0.8 0.8 0.8\nbBackface 1\n")
        .unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(d.path().join("s.obj"), format!("mtllib s.mtl\nusemtl m\n{obj}")).unwrap_or_else(|e| panic!("{e}"));
    load_model(d.path(), "s.obj")
}

/// The visible share of a uniform disc cut by a straight edge at signed distance `c` from its
/// centre (in units of its radius, the hidden side beyond `c`... here: the part with t > c
/// visible): the circular-segment area (acos c − c·√(1 − c²)) / π.
fn segment_fraction(c: f64) -> f64 {
    let c = c.clamp(-1.0, 1.0);
    (c.acos() - c * (1.0 - c * c).sqrt()) / std::f64::consts::PI
}

/// The cut `c` at which the visible share is `f`, by bisection.
fn cut_for(f: f64) -> f64 {
    let (mut lo, mut hi) = (-1.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if segment_fraction(mid) > f {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// (world x, shadow) along the middle row of a frame, sorted by x.
fn profile(f: &Frame) -> Vec<(f32, f32)> {
    let a = f.aovs.as_ref().unwrap_or_else(|| panic!("no AOVs"));
    let y = a.height / 2;
    let mut v: Vec<(f32, f32)> = (0..a.width)
        .filter_map(|x| {
            let i = (y * a.width + x) as usize;
            a.surface[i].map(|p| (p[0], a.normal_shadow[i][3]))
        })
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// The first x (metres) where the profile reaches `level`.
fn crossing(p: &[(f32, f32)], level: f32) -> f32 {
    p.windows(2)
        .find(|w| w[0].1 < level && w[1].1 >= level)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * (level - w[0].1) / (w[1].1 - w[0].1).max(1e-6))
        .unwrap_or_else(|| panic!("the profile never reaches {level}: {p:?}"))
}

#[test]
fn penumbra_widens_by_the_suns_diameter_per_metre() {
    // A roof at height h covers x < 0 over open ground; the Sun is at the zenith. Under the
    // edge the ground sees a disc of angular radius r cut by a straight line, so the lit share
    // at x is the segment fraction with c = −x / (h·tan r): 10 % → 90 % over 2·c₁₀·h·tan r, and
    // 0 → 100 % over 2·h·tan r = 9.3 mm per metre of h. A camera 0.5 m above the ground looks
    // straight down at the edge.
    let c10 = cut_for(0.1);
    let mut widths = Vec::new();
    for h in [1.5f64, 6.0] {
        let sc = scene_of(&format!(
            "v -10 -10 0\nv 10 -10 0\nv 10 10 0\nv -10 10 0\nf 1 2 3 4\n\
             v -10 -10 {h}\nv 0 -10 {h}\nv 0 10 {h}\nv -10 10 {h}\nf 5 8 7 6\n"
        ));
        let cam = Camera {
            eye: DVec3::new(0.0, 0.0, 0.5),
            azimuth_deg: 0.0,
            altitude_deg: -89.999,
            fov_deg: 22.6,
            near: 0.05,
            far: 100.0,
        };
        let settings = ShadowSettings { filter: ShadowFilter::Pcss, ..Default::default() };
        let f = render(&sc, cam, (256, 64), light([0.0, 0.0, 1.0], SUN_RADIUS), settings);
        let p = profile(&f);
        assert!(p.first().is_some_and(|q| q.1 < 0.02), "deep under the roof is dark: {:?}", p.first());
        assert!(p.last().is_some_and(|q| q.1 > 0.98), "beyond the edge is lit: {:?}", p.last());
        let measured = (crossing(&p, 0.9) - crossing(&p, 0.1)) as f64;
        let expected = 2.0 * c10 * h * (SUN_RADIUS as f64).tan();
        assert!(
            (measured / expected - 1.0).abs() < 0.15,
            "h = {h} m: 10–90 % penumbra {:.1} mm, expected {:.1} mm",
            measured * 1e3,
            expected * 1e3
        );
        // The middle of the penumbra lies under the edge.
        assert!(crossing(&p, 0.5).abs() < 0.15 * expected as f32, "50 % at x = {}", crossing(&p, 0.5));
        eprintln!("h = {h} m: 10–90 % penumbra {:.2} mm (expected {:.2} mm)", measured * 1e3, expected * 1e3);
        widths.push((h, measured / c10));
    }
    // Per metre of distance from the edge: the Sun's angular diameter, 9.3 mm.
    let per_metre = (widths[1].1 - widths[0].1) / (widths[1].0 - widths[0].0);
    assert!((per_metre * 1e3 - 9.305).abs() < 1.2, "{:.2} mm per metre", per_metre * 1e3);
}

#[test]
fn venus_and_hard_filters_keep_shadows_sharp() {
    // The same roof at 6 m lit by a point (Venus) through PCSS, and by the Sun through the
    // nearest-texel filter: the 10–90 % edge stays within a few texels (≪ the Sun's 38 mm).
    let sc = scene_of("v -10 -10 0\nv 10 -10 0\nv 10 10 0\nv -10 10 0\nf 1 2 3 4\nv -10 -10 6\nv 0 -10 6\nv 0 10 6\nv -10 10 6\nf 5 8 7 6\n");
    let cam = Camera {
        eye: DVec3::new(0.0, 0.0, 0.5),
        azimuth_deg: 0.0,
        altitude_deg: -89.999,
        fov_deg: 22.6,
        near: 0.05,
        far: 100.0,
    };
    for (radius, filter) in [(0.0, ShadowFilter::Pcss), (SUN_RADIUS, ShadowFilter::Hard)] {
        let f = render(
            &sc,
            cam,
            (256, 64),
            light([0.0, 0.0, 1.0], radius),
            ShadowSettings { filter, ..Default::default() },
        );
        let p = profile(&f);
        let w = crossing(&p, 0.9) - crossing(&p, 0.1);
        eprintln!("{filter:?} radius {radius}: edge {:.2} mm", w * 1e3);
        assert!(w < 0.004, "{filter:?}: edge {:.1} mm wide", w * 1e3);
    }
}

/// Checks that a frame has finite AOVs with shadow in [0, 1] and is not black.
fn sane(what: &str, f: &Frame) {
    let a = f.aovs.as_ref().unwrap_or_else(|| panic!("no AOVs"));
    for (s, ns) in a.surface.iter().zip(&a.normal_shadow) {
        if let Some(p) = s {
            assert!(p.iter().all(|x| x.is_finite()), "{what}: position {p:?}");
            assert!((0.0..=1.0).contains(&ns[3]), "{what}: shadow {}", ns[3]);
        }
    }
    let brightest = f.image.rgba.chunks(4).map(|p| p[0].max(p[1]).max(p[2])).max().unwrap_or(0);
    assert!(brightest > 20, "{what}: a black frame");
}

#[test]
fn awkward_lights_scenes_and_cameras_render_cleanly() {
    let ground_and_post = "v -20 -20 0\nv 20 -20 0\nv 20 20 0\nv -20 20 0\nf 1 2 3 4\n\
        v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\nv -0.5 -0.5 3\nv 0.5 -0.5 3\nv 0.5 0.5 3\nv -0.5 0.5 3\n\
        f 5 6 10 9\nf 6 7 11 10\nf 7 8 12 11\nf 8 5 9 12\nf 9 10 11 12\n";
    let cam = Camera {
        eye: DVec3::new(-8.0, -8.0, 4.0),
        azimuth_deg: 45.0,
        altitude_deg: -20.0,
        fov_deg: 60.0,
        near: 0.3,
        far: 500.0,
    };
    let sc = scene_of(ground_and_post);
    let s = ShadowSettings::default();
    for (what, dir) in [("horizon", [0.0, 1.0, 0.0]), ("zenith", [0.0, 0.0, 1.0]), ("below", [0.3, 0.0, -0.95])] {
        sane(what, &render(&sc, cam, (64, 48), light(dir, SUN_RADIUS), s));
    }
    let l = light([0.5, -0.5, 0.707], SUN_RADIUS);
    sane("zero shadow distance", &render(&sc, cam, (64, 48), l, ShadowSettings { distance: 0.0, ..s }));
    let outside = Camera { eye: DVec3::new(-300.0, -300.0, 50.0), ..cam };
    sane("camera outside the box", &render(&sc, outside, (64, 48), l, s));
    let away = Camera { eye: DVec3::new(-300.0, -300.0, 50.0), azimuth_deg: 225.0, altitude_deg: 0.0, ..cam };
    let f = render(&sc, away, (64, 48), l, s);
    assert!(f.aovs.as_ref().is_some_and(|a| a.surface.iter().all(|p| p.is_none())), "looking away sees only sky");
    let plane = scene_of("v -20 -20 0\nv 20 -20 0\nv 20 20 0\nv -20 20 0\nf 1 2 3 4\n");
    sane("a single plane", &render(&plane, cam, (64, 48), l, s));
    let degenerate = scene_of(&format!("{ground_and_post}v 1 1 1\nv 1 1 1\nv 2 2 2\nf 13 14 15\nf 13 13 13\n"));
    sane("degenerate triangles", &render(&degenerate, cam, (64, 48), l, s));
    // With shadows, the post's shadow darkens the ground behind it (away from the light).
    let f = render(&sc, cam, (64, 48), l, s);
    let a = f.aovs.as_ref().unwrap_or_else(|| panic!());
    let dark =
        a.surface.iter().zip(&a.normal_shadow).filter(|(p, ns)| p.is_some_and(|p| p[2] < 0.01) && ns[3] < 0.5).count();
    assert!(dark > 10, "the post casts a shadow ({dark} pixels)");
}

/// The shadow-map configurations of the thesis' steps, each with hardware PCF and Poisson 16.
fn configurations() -> Vec<(&'static str, ShadowSettings)> {
    let base = ShadowSettings { map_size: 2048, ..Default::default() };
    let mut v = Vec::new();
    for (fname, filter) in [("pcf", ShadowFilter::Pcf), ("poisson16", ShadowFilter::Poisson16)] {
        v.push((fname, ShadowSettings { focus: false, splits: 1, filter, ..base }));
        v.push((fname, ShadowSettings { focus: true, splits: 1, filter, ..base }));
        v.push((fname, ShadowSettings { focus: true, splits: 4, filter, ..base }));
    }
    v
}

fn direction(az_deg: f64, alt_deg: f64) -> [f32; 3] {
    let (a, h) = (az_deg.to_radians(), alt_deg.to_radians());
    [(h.cos() * a.sin()) as f32, (h.cos() * a.cos()) as f32, h.sin() as f32]
}

#[test]
fn shadow_maps_agree_with_ray_casting() {
    use render::shadow::accuracy::compare;
    use scene::light_visibility::SceneOccluder;
    let pole = common::load_data_scene("pole_fence");
    let src = scene::discover::resolve_scene_arg(None).unwrap_or_else(|e| panic!("{e}"));
    let goseck = scene::load_scene(src, &scene::LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let views = [
        // Near sunrise (Sun at azimuth 61°, altitude 7.4°), from the south-west, 12 m up.
        (
            "pole_fence",
            &pole,
            Camera {
                eye: DVec3::new(-25.0, -12.0, 12.0),
                azimuth_deg: 60.0,
                altitude_deg: -25.0,
                fov_deg: 70.0,
                near: 0.3,
                far: 2000.0,
            },
            direction(61.3, 7.4),
        ),
        // The overview viewpoint, the Sun low in the south-east.
        (
            "goseck",
            &goseck,
            Camera {
                eye: DVec3::new(-26.0, -76.0, 35.0),
                azimuth_deg: 20.0,
                altitude_deg: -23.6,
                fov_deg: 70.0,
                near: 0.3,
                far: 3000.0,
            },
            direction(135.0, 12.0),
        ),
    ];
    for (name, sc, cam, dir) in views {
        let occ = SceneOccluder::from_scene(sc, 2_451_545.0);
        let to_light = glam::Vec3::from_array(dir);
        let mut table = Vec::new();
        for (fname, s) in configurations() {
            let gpu = gpu();
            let gs = GpuScene::upload(&gpu, sc, 2_451_545.0);
            let mut r = Renderer::new(&gpu, &gs, 1);
            let settings = FrameSettings {
                background: [0.3, 0.5, 0.85],
                normal_maps: false,
                shadows: ShadowSettings { distance: sc.info.shadow_distance, ..s },
                aovs: true,
                ..base_settings(cam, (256, 192), light(dir, 0.0))
            };
            let f = r.render(&gpu, &gs, sc, &settings).unwrap_or_else(|e| panic!("{e}"));
            let aovs = f.aovs.as_ref().unwrap_or_else(|| panic!());
            let a = compare(aovs, &occ, to_light);
            if std::env::var_os("SCENERY3D_SHADOW_DEBUG").is_some() {
                let v = render::shadow::accuracy::verdicts(aovs, &occ, to_light);
                let img = render::offscreen::Image {
                    width: 256,
                    height: 192,
                    rgba: render::shadow::accuracy::verdict_image(&v),
                };
                let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/shadow-debug");
                let _ = std::fs::create_dir_all(&out);
                common::encode(&out.join(format!("{name}_{}_{}_{fname}.png", s.focus, s.splits)), &img);
            }
            let label = format!(
                "{} {}",
                if !s.focus {
                    "unfocused"
                } else if s.splits == 1 {
                    "focused"
                } else {
                    "4 cascades"
                },
                fname
            );
            eprintln!(
                "{name:>10} {label:<22} {:>6.3} % wrong of {} ({} false shadow, {} false light)",
                a.percent_wrong(),
                a.compared,
                a.false_shadow,
                a.false_light
            );
            assert!(a.compared > 10_000, "{name}: only {} pixels compared", a.compared);
            table.push(a.percent_wrong());
        }
        for k in [0, 3] {
            let (unfocused, focused, cascades) = (table[k], table[k + 1], table[k + 2]);
            // The Poisson disc compares against the receiver's plane less the plane's depth
            // change over one texel (so open ground at a low Sun is lit, tests/open_ground.rs):
            // the price is false light within one map texel's ground footprint of a post's foot
            // (0.2 % more of Goseck's overview at a 12° Sun).
            let target = if k == 0 { 0.5 } else { 0.8 };
            assert!(
                cascades < target,
                "{name}: 4 cascades at 2048²: {cascades:.3} % misclassified (target < {target} %)"
            );
            assert!(
                focused < unfocused && cascades <= focused,
                "{name}: each step must improve: {unfocused:.3} → {focused:.3} → {cascades:.3} %"
            );
        }
    }
}

#[test]
fn alpha_tested_fences_cast_shadows_with_their_holes() {
    // A 2 m fence of vertical bars (an alpha-tested texture: opaque bars, transparent gaps of the
    // same width) along the x axis; the Sun in the south at 30°. Its shadow on the ground to the
    // north must be striped like the texture, and agree with the ray caster, which reads the
    // same texture's alpha.
    use render::shadow::accuracy::compare;
    use scene::light_visibility::SceneOccluder;
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let mut bars = Vec::new();
    for _y in 0..8 {
        for x in 0..8 {
            bars.extend_from_slice(if x % 4 < 2 { &[255, 255, 255, 255] } else { &[0, 0, 0, 0] });
        }
    }
    common::encode(&d.path().join("bars.png"), &render::offscreen::Image { width: 8, height: 8, rgba: bars });
    std::fs::write(
        d.path().join("f.mtl"),
        "newmtl ground\nKd 0.8 0.8 0.8\nKa 0.8 0.8 0.8\nnewmtl fence\nKd 1 1 1\nKa 1 1 1\nmap_Kd bars.png\nbAlphatest 1\nbBackface 1\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    // The texture repeats 4 times along the 8 m fence: bars 0.5 m wide, gaps 0.5 m.
    std::fs::write(
        d.path().join("f.obj"),
        "mtllib f.mtl\nv -10 -10 0\nv 10 -10 0\nv 10 10 0\nv -10 10 0\nusemtl ground\nf 1 2 3 4\n\
         vt 0 0\nvt 4 0\nvt 4 1\nvt 0 1\nv -4 0 0\nv 4 0 0\nv 4 0 2\nv -4 0 2\nusemtl fence\nf 5/1 6/2 7/3 8/4\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let sc = load_model(d.path(), "f.obj");
    let cam = Camera {
        eye: DVec3::new(0.0, 2.0, 12.0),
        azimuth_deg: 0.0,
        altitude_deg: -89.999,
        fov_deg: 60.0,
        near: 0.3,
        far: 100.0,
    };
    let dir = direction(180.0, 30.0);
    let settings = ShadowSettings { filter: ShadowFilter::Pcf, ..Default::default() };
    let f = render(&sc, cam, (256, 256), light(dir, 0.0), settings);
    let aovs = f.aovs.as_ref().unwrap_or_else(|| panic!());
    let occ = SceneOccluder::from_scene(&sc, 2_451_545.0);
    let a = compare(aovs, &occ, glam::Vec3::from_array(dir));
    assert!(a.percent_wrong() < 1.0, "{:.3} % wrong ({a:?})", a.percent_wrong());
    // Along y = 2 m (inside the shadow, which reaches 2/tan 30° = 3.46 m north), x from −4 to
    // 4 m: half the ground in shadow, in stripes.
    let mut lit = 0;
    let mut dark = 0;
    let mut changes = 0;
    let mut last = None;
    let row: Vec<(f32, f32)> = (0..aovs.width)
        .filter_map(|x| {
            let y = (0..aovs.height).min_by_key(|&y| {
                let i = (y * aovs.width + x) as usize;
                aovs.surface[i].map_or(u32::MAX, |p| ((p[1] - 2.0).abs() * 1e4) as u32)
            })?;
            let i = (y * aovs.width + x) as usize;
            aovs.surface[i].filter(|p| p[0].abs() < 3.9).map(|p| (p[0], aovs.normal_shadow[i][3]))
        })
        .collect();
    for (_, s) in &row {
        let l = *s >= 0.5;
        if l {
            lit += 1;
        } else {
            dark += 1;
        }
        if last.is_some_and(|p| p != l) {
            changes += 1;
        }
        last = Some(l);
    }
    assert!(lit > row.len() / 3 && dark > row.len() / 3, "stripes: {lit} lit, {dark} dark of {}", row.len());
    assert!((12..=18).contains(&changes), "8 bars and 8 gaps make about 15 edges, found {changes}");
}

#[test]
fn shadow_maps_are_reused_only_while_nothing_they_hold_changes() {
    // A post on a ground plane, lit from the south-east.
    let sc = scene_of(
        "v -20 -20 0\nv 20 -20 0\nv 20 20 0\nv -20 20 0\nv -0.2 -0.2 0\nv 0.2 -0.2 0\nv 0.2 0.2 0\nv -0.2 0.2 0\n\
         v -0.2 -0.2 3\nv 0.2 -0.2 3\nv 0.2 0.2 3\nv -0.2 0.2 3\n\
         f 1 2 3\nf 1 3 4\nf 5 6 10\nf 5 10 9\nf 6 7 11\nf 6 11 10\nf 7 8 12\nf 7 12 11\nf 8 5 9\nf 8 9 12\n",
    );
    let g = gpu();
    let mut gs = GpuScene::upload(&g, &sc, 2_451_545.0);
    let mut r = Renderer::new(&g, &gs, 1);
    let cam = Camera {
        eye: DVec3::new(0.0, -12.0, 6.0),
        azimuth_deg: 0.0,
        altitude_deg: -25.0,
        fov_deg: 60.0,
        near: 0.3,
        far: 200.0,
    };
    let s = base_settings(cam, (96, 96), light(direction(135.0, 40.0), 0.0));
    let first = r.render(&g, &gs, &sc, &s).unwrap_or_else(|e| panic!("{e}"));
    let again = r.render(&g, &gs, &sc, &s).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((first.stats.shadow_maps_reused, again.stats.shadow_maps_reused), (0, 1));
    assert_eq!(first.image, again.image, "the reused maps give the same picture");
    // The light moved: drawn again, and the shadow moved with it.
    let moved = r
        .render(&g, &gs, &sc, &FrameSettings { light: light(direction(225.0, 40.0), 0.0), ..s })
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(moved.stats.shadow_maps_reused, 0);
    assert_ne!(moved.image, first.image);
    // The scene's time changed, but no material fades: the maps stay.
    gs.set_time(&g, &sc, 2_451_546.0);
    let later = r
        .render(&g, &gs, &sc, &FrameSettings { light: light(direction(225.0, 40.0), 0.0), ..s })
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(later.stats.shadow_maps_reused, 1);
    // A post that fades in (vis_fadeIn) starts to cast: the maps are drawn again.
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        d.path().join("f.mtl"),
        "newmtl ground\nKd 0.8 0.8 0.8\nnewmtl post\nKd 0.8 0.8 0.8\nvis_fadeIn 2451545.5 2451546.5\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        d.path().join("f.obj"),
        "mtllib f.mtl\nv -20 -20 0\nv 20 -20 0\nv 20 20 0\nv -20 20 0\nv -0.2 -0.2 0\nv 0.2 -0.2 0\nv 0.2 0.2 0\n\
         v -0.2 0.2 0\nv -0.2 -0.2 3\nv 0.2 -0.2 3\nv 0.2 0.2 3\nv -0.2 0.2 3\nusemtl ground\nf 1 2 3\nf 1 3 4\n\
         usemtl post\nf 5 6 10\nf 5 10 9\nf 6 7 11\nf 6 11 10\nf 7 8 12\nf 7 12 11\nf 8 5 9\nf 8 9 12\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let fading = load_model(d.path(), "f.obj");
    let mut gf = GpuScene::upload(&g, &fading, 2_451_545.0);
    let before = r.render(&g, &gf, &fading, &s).unwrap_or_else(|e| panic!("{e}"));
    gf.set_time(&g, &fading, 2_451_545.1); // still invisible: nothing changed
    assert_eq!(r.render(&g, &gf, &fading, &s).unwrap_or_else(|e| panic!("{e}")).stats.shadow_maps_reused, 1);
    gf.set_time(&g, &fading, 2_451_547.0); // fully in: it casts
    let after = r.render(&g, &gf, &fading, &s).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(after.stats.shadow_maps_reused, 0);
    assert_ne!(before.image, after.image, "the post and its shadow appear");
    // An unfocused map is the same for the six cube faces: drawn once, reused five times.
    let unfocused = FrameSettings { shadows: ShadowSettings { focus: false, ..ShadowSettings::default() }, ..s };
    let cube = r
        .render_projected(&g, &gs, &sc, &unfocused, render::projection::Projection::Equirect, Some(64))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(cube.stats.shadow_maps_reused, 5);
    // Focused maps follow each face: none reused.
    let focused = r
        .render_projected(&g, &gs, &sc, &s, render::projection::Projection::Equirect, Some(64))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(focused.stats.shadow_maps_reused, 0);
}
