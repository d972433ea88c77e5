//! `scenery3d render` as a user runs it (needs a graphics adapter: Mesa's llvmpipe in CI).

use std::process::Command;

mod common;
use common::read_exr;

fn run(args: &[&str]) -> (i32, String) {
    let out = match Command::new(env!("CARGO_BIN_EXE_scenery3d")).args(args).output() {
        Ok(o) => o,
        Err(e) => panic!("cannot run scenery3d: {e}"),
    };
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn render_writes_a_png_with_its_parameters() {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let out = d.path().join("g.png");
    let out_s = out.display().to_string();
    let (code, err) = run(&["render", "--at", "2026-06-21T06:00:00Z", "--size", "64x36", "--out", &out_s]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("adapter: "), "says which adapter: {err}");
    let f = std::fs::File::open(&out).unwrap_or_else(|e| panic!("{e}"));
    let r = png::Decoder::new(std::io::BufReader::new(f)).read_info().unwrap_or_else(|e| panic!("{e}"));
    let info = r.info();
    assert_eq!((info.width, info.height), (64, 36));
    let keys: Vec<&str> = info.utf8_text.iter().map(|t| t.keyword.as_str()).collect();
    for k in [
        "scenery3d:scene",
        "scenery3d:time",
        "scenery3d:camera",
        "scenery3d:light",
        "scenery3d:options",
        "scenery3d:adapter",
    ] {
        assert!(keys.contains(&k), "{k} in {keys:?}");
    }
    let time = info
        .utf8_text
        .iter()
        .find(|t| t.keyword == "scenery3d:time")
        .and_then(|t| t.get_text().ok())
        .unwrap_or_default();
    assert!(time.starts_with("2026-06-21T06:00:00Z UTC, Gregorian calendar"), "{time}");
    // A series: three frames an hour apart.
    let (code, err) = run(&[
        "render",
        "--from",
        "2026-06-21T03:00Z",
        "--to",
        "2026-06-21T05:00Z",
        "--step",
        "1h",
        "--size",
        "32x18",
        "--out",
        &out_s,
    ]);
    assert_eq!(code, 0, "{err}");
    for k in 0..3 {
        assert!(d.path().join(format!("g_{k:04}.png")).is_file(), "frame {k}");
    }
    assert!(!d.path().join("g_0003.png").exists());
}

/// Issue 15: `info` and `render` disagreed on a scene's shadow split weight (0.5 against 0.60
/// for Stellarium's Testscene): without `shadowSplitWeight` in the ini both take Stellarium's
/// heuristic from max(bbox.max.x, bbox.max.y). A 120 m quad centred on the origin: max 60 m,
/// λ 0.5 (its extent, 120 m, would give 0.6).
#[test]
fn info_and_render_agree_on_the_split_weight() {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let scene = d.path().join("quad");
    std::fs::create_dir(&scene).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        scene.join("scenery3d.ini"),
        "[model]\nname=Quad\nscenery=quad.obj\nground=NULL\n[location]\nlatitude=51\nlongitude=11\naltitude=0\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        scene.join("quad.obj"),
        "v -60 -60 0\nv 60 -60 0\nv 60 60 0\nv -60 60 0\nv 0 0 0\nv 1 0 0\nv 0 0 3\nf 1 2 3 4\nf 5 6 7\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let s = scene.display().to_string();
    let info =
        Command::new(env!("CARGO_BIN_EXE_scenery3d")).args(["info", &s]).output().unwrap_or_else(|e| panic!("{e}"));
    let text = String::from_utf8_lossy(&info.stdout);
    assert!(info.status.success(), "{}", String::from_utf8_lossy(&info.stderr));
    assert!(text.contains("split weight 0.5"), "{text}");
    let out = d.path().join("q.png");
    let (code, err) =
        run(&["render", &s, "--at", "2026-06-21T10:00:00Z", "--size", "32x18", "--out", &out.display().to_string()]);
    assert_eq!(code, 0, "{err}");
    let (_, options) = mean_level(&out);
    assert!(options.contains("λ 0.50"), "{options}");
}

#[test]
fn render_rejects_bad_arguments_clearly() {
    for (args, needle) in [
        (vec!["render", "--at", "2026-06-21T06:00:00Z", "--size", "64by36"], "--size `64by36`: expected WxH"),
        (vec!["render", "--at", "2026-06-21T06:00:00Z", "--viewpoint", "Nowhere"], "no viewpoint `Nowhere`"),
        (vec!["render", "--at", "2026-06-21T06:00:00Z", "--camera", "1,2,3"], "expected six numbers"),
        (
            vec!["render", "--at", "2026-06-21T06:00:00Z", "--adapter", "no-such-gpu"],
            "no adapter named like `no-such-gpu`",
        ),
        (vec!["render", "--at", "2026-06-21T06:00:00Z", "--ev100", "99"], "--ev100 must be a number from -40 to 40"),
    ] {
        let (code, err) = run(&args);
        assert_eq!(code, 1, "{args:?}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn aovs_are_float_exr_with_world_positions_and_nan_sky() {
    // The pole_fence scene (flat ground at z = 0, grid = world): from 10 m up at (0, −10), looking
    // north 10° down, the image centre meets the ground 10 / tan 10° = 56.71 m ahead, at world
    // (0, 46.71, 0), at a view depth of 56.71 / cos 10° = 57.59 m; the top rows see sky.
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let out = d.path().join("a.png");
    let scene = format!("{}/../render/tests/data/pole_fence", env!("CARGO_MANIFEST_DIR"));
    let (code, err) = run(&[
        "render",
        &scene,
        "--at",
        "2026-06-21T10:00:00Z",
        "--camera",
        "0,-10,10,0,-10,60",
        "--size",
        "65x37",
        "--aov",
        "depth,position,normal,shadow",
        "--out",
        &out.display().to_string(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (w, h, pos) = read_exr(&d.path().join("a.position.exr"));
    assert_eq!((w, h), (65, 37));
    let c = &pos[18 * 65 + 32];
    assert!(c[0].abs() < 0.05 && (c[1] - 46.71).abs() < 0.8 && c[2].abs() < 1e-3, "centre at {c:?}");
    assert!(pos[0].iter().all(|v| v.is_nan()), "sky has NaN positions: {:?}", pos[0]);
    let (_, _, depth) = read_exr(&d.path().join("a.depth.exr"));
    assert!((depth[18 * 65 + 32][0] - 57.59).abs() < 0.8, "depth {:?}", depth[18 * 65 + 32]);
    assert!(depth[0][0].is_infinite());
    let (_, _, normal) = read_exr(&d.path().join("a.normal.exr"));
    let n = &normal[18 * 65 + 32];
    assert!(n[0].abs() < 0.01 && n[1].abs() < 0.01 && (n[2] - 1.0).abs() < 0.01, "ground normal {n:?}");
    let (_, _, shadow) = read_exr(&d.path().join("a.shadow.exr"));
    assert!((0.99..=1.0).contains(&shadow[18 * 65 + 32][0]), "open ground at 10 UT is lit: {:?}", shadow[18 * 65 + 32]);
    // The cube projections write AOVs too (issue 15): an equirect of 65×33 from the same eye,
    // its pixel (32, 31) looking north (azimuth 0) at altitude (½ − 31.5/33)·180° = −81.82°,
    // meets the ground 10 / tan 81.82° = 1.44 m ahead, at world (0, −8.56, 0), 10 / sin 81.82°
    // = 10.10 m along the ray (a panorama's depth); the top row is sky.
    let (code, err) = run(&[
        "render",
        &scene,
        "--at",
        "2026-06-21T10:00:00Z",
        "--camera",
        "0,-10,10,0,-10,60",
        "--projection",
        "equirect",
        "--size",
        "65x33",
        "--aov",
        "depth,position",
        "--out",
        &out.display().to_string(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (w, h, pos) = read_exr(&d.path().join("a.position.exr"));
    assert_eq!((w, h), (65, 33));
    let c = &pos[31 * 65 + 32];
    assert!(c[0].abs() < 0.2 && (c[1] + 8.56).abs() < 0.3 && c[2].abs() < 1e-3, "equirect ground at {c:?}");
    assert!(pos[0].iter().all(|v| v.is_nan()), "sky has NaN positions: {:?}", pos[0]);
    let (_, _, depth) = read_exr(&d.path().join("a.depth.exr"));
    assert!((depth[31 * 65 + 32][0] - 10.10).abs() < 0.2, "depth along the ray {:?}", depth[31 * 65 + 32]);
}

/// Mean sRGB level of a PNG's colour channels, and its options text.
fn mean_level(path: &std::path::Path) -> (f64, String) {
    let f = std::fs::File::open(path).unwrap_or_else(|e| panic!("{e}"));
    let mut r = png::Decoder::new(std::io::BufReader::new(f)).read_info().unwrap_or_else(|e| panic!("{e}"));
    let options = r
        .info()
        .utf8_text
        .iter()
        .find(|t| t.keyword == "scenery3d:options")
        .and_then(|t| t.get_text().ok())
        .unwrap_or_default();
    let mut buf = vec![0; r.output_buffer_size().unwrap_or(0)];
    let info = r.next_frame(&mut buf).unwrap_or_else(|e| panic!("{e}"));
    buf.truncate(info.buffer_size());
    let px: Vec<f64> = buf.chunks(4).flat_map(|p| p[..3].iter().map(|&c| c as f64)).collect();
    (px.iter().sum::<f64>() / px.len().max(1) as f64, options)
}

#[test]
fn a_fixed_exposure_holds_across_a_series_and_compensation_brightens() {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let at = |name: &str, extra: &[&str]| {
        let out = d.path().join(name);
        let out_s = out.display().to_string();
        let mut args = vec!["render", "--at", "2026-06-21T10:00:00Z", "--size", "48x27", "--out", &out_s];
        args.extend_from_slice(extra);
        let (code, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        mean_level(&out)
    };
    let (auto, auto_text) = at("auto.png", &[]);
    assert!(auto_text.contains("sky atmosphere") && auto_text.contains("automatic"), "{auto_text}");
    let (brighter, _) = at("plus.png", &["--exposure-compensation", "2"]);
    assert!(brighter > auto + 10.0, "two stops brighter: {brighter} vs {auto}");
    // A fixed EV100: an hour later the Sun is higher and the same exposure gives a brighter
    // picture, where the automatic one keeps the picture's level.
    let (ev_10h, text) = at("ev10.png", &["--ev100", "14"]);
    assert!(text.contains("EV100 14.00 fixed"), "{text}");
    let d2 = d.path().join("ev12.png");
    let d2s = d2.display().to_string();
    let (code, err) =
        run(&["render", "--at", "2026-06-21T05:00:00Z", "--size", "48x27", "--out", &d2s, "--ev100", "14"]);
    assert_eq!(code, 0, "{err}");
    let (ev_5h, _) = mean_level(&d2);
    assert!(ev_10h > ev_5h + 5.0, "fixed exposure: noon {ev_10h} brighter than 05:00 UT {ev_5h}");
    // Stellarium's light model stays available.
    let (_, stellarium) = at("st.png", &["--sky", "stellarium"]);
    assert!(stellarium.contains("sky stellarium"), "{stellarium}");
}
