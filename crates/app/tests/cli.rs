//! The `scenery3d` command line, run as a user runs it.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_scenery3d"))
}

fn data(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/data").join(rel)
}

#[test]
fn info_json_on_the_builtin_scene_has_the_conventions_fields() {
    let out = bin().args(["info", "--json"]).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let obj = v.as_object().expect("object");
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "bounds_world",
            "convergence_angle_deg",
            "location",
            "material_groups",
            "materials",
            "name",
            "objects",
            "path",
            "textures",
            "timings_ms",
            "triangles",
            "vertices",
            "warnings"
        ]
    );
    assert_eq!(v["name"], "Goseck circle (reconstruction)");
    assert_eq!(v["path"], "builtin:goseck");
    assert_eq!(v["textures"]["loaded"], 3);
    assert!(v["triangles"].as_u64().unwrap_or(0) > 20_000);
    assert!((v["location"]["lat_deg"].as_f64().unwrap_or(0.0) - 51.198).abs() < 0.01);
    assert!((v["convergence_angle_deg"].as_f64().unwrap_or(0.0) - 2.2332).abs() < 0.001);
    for k in ["parse", "textures", "total"] {
        assert!(v["timings_ms"][k].is_f64(), "{k}");
    }
    let b = &v["bounds_world"];
    assert!(b["min"][0].as_f64().unwrap_or(0.0) < -100.0 && b["max"][0].as_f64().unwrap_or(0.0) > 100.0);
}

#[test]
fn info_text_names_the_scene() {
    let out = bin().arg("info").output().expect("runs");
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(s.contains("Goseck circle (reconstruction)") && s.contains("convergence +2.2332° (from_utm)"), "{s}");
}

#[test]
fn bad_input_exits_1_with_a_located_error() {
    let f = data("bad/number_word.obj");
    let out = bin().args(["info"]).arg(&f).output().expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(e.trim(), format!("error: {}:2:5: vertex `v`: `zero` is not a number", f.display()));
    let out = bin().args(["info", "/no/such/place"]).output().expect("runs");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).starts_with("error: /no/such/place: no such file, folder or scene id"));
}

#[test]
fn bad_usage_exits_2() {
    let out = bin().args(["info", "--no-such-flag"]).output().expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let out = bin().arg("--frobnicate").output().expect("runs");
    assert_eq!(out.status.code(), Some(2));
    // `scenery3d [view] [SCENE]` (CONVENTIONS.md): a word that is no subcommand is a scene for
    // the viewer, and an unknown scene is bad input (exit 1), found before any window opens.
    let out = bin().arg("frobnicate").env("SCENERY3D_PATH", "/nonexistent").output().expect("runs");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("frobnicate"));
}

#[test]
fn list_finds_scenes_on_the_search_path() {
    let out =
        bin().arg("list").env("SCENERY3D_PATH", data("scenes")).env("HOME", "/nonexistent").output().expect("runs");
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    let lines: Vec<&str> = s.lines().collect();
    assert!(lines[0].starts_with("ID"), "{s}");
    assert!(lines[1].starts_with("mini") && lines[1].contains("Mini test scene"), "{s}");
    assert!(lines[2].starts_with("goseck") && lines[2].contains("builtin:goseck"), "{s}");
    // `list DIR` lists DIR and then the built-in scenes, as its help says; --no-builtin not.
    let out = bin().arg("list").arg(data("scenes")).output().expect("runs");
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("mini") && s.contains("builtin:goseck"), "{s}");
    let out = bin().args(["list", "--no-builtin"]).arg(data("scenes")).output().expect("runs");
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(s.contains("mini") && !s.contains("builtin:goseck"), "{s}");
    // A scene id on the search path opens with `info ID`.
    let out = bin().args(["info", "mini", "--json"]).env("SCENERY3D_PATH", data("scenes")).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["name"], "Mini test scene");
    assert_eq!(v["objects"], 2);
}

#[test]
fn info_loading_options_reach_the_loader() {
    // Issue 14: paths outside the scene folder are refused unless --allow-outside-paths; the
    // texture budget and what was downscaled are reported.
    let scene = data("bad/escape_scene");
    let json = |extra: &[&str]| -> serde_json::Value {
        let out = bin().arg("info").arg(&scene).args(["--json"]).args(extra).output().expect("runs");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).expect("JSON")
    };
    let v = json(&["--texture-budget", "64M"]);
    assert_eq!(v["textures"]["loaded"], 1);
    assert_eq!(v["textures"]["budget_bytes"], 64u64 << 20);
    assert!(v["textures"]["downscaled"].as_array().is_some_and(|a| a.is_empty()));
    let w = v["warnings"].to_string();
    assert!(w.contains("is outside the scene folder"), "{w}");
    let v = json(&["--allow-outside-paths"]);
    assert_eq!(v["textures"]["loaded"], 2);
    let out = bin().arg("info").arg(&scene).args(["--texture-budget", "lots"]).output().expect("runs");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--texture-budget lots"));
    // The same options on the other commands that load a model: the budget is read (a bad one
    // is refused) and the outside-path warning goes away with --allow-outside-paths.
    for cmd in [
        vec!["illuminate", "--target", "0,0,1", "--from", "2026-06-21T00:00Z", "--to", "2026-06-21T06:00Z"],
        vec!["horizon", "--at-position", "0,0,1", "--year", "2026"],
    ] {
        let run = |extra: &[&str]| bin().arg(cmd[0]).arg(&scene).args(&cmd[1..]).args(extra).output().expect("runs");
        let bad = run(&["--texture-budget", "lots"]);
        assert_eq!(bad.status.code(), Some(1), "{cmd:?}");
        assert!(String::from_utf8_lossy(&bad.stderr).contains("--texture-budget lots"), "{cmd:?}");
        let warned = run(&[]);
        assert!(String::from_utf8_lossy(&warned.stderr).contains("is outside the scene folder"), "{cmd:?}");
        let allowed = run(&["--allow-outside-paths"]);
        let err = String::from_utf8_lossy(&allowed.stderr);
        assert!(allowed.status.success() && !err.contains("is outside the scene folder"), "{cmd:?}: {err}");
    }
}
