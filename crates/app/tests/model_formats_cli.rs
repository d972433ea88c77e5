//! glTF and PLY models through the command line, as a user runs it: `info --json` on a bare
//! GLB and PLY (counts and bounds from tools/model-reference/make_models.py), the text report's
//! vertex-colour line, a clear error for a point cloud, and `render` of a PLY with vertex
//! colours.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_scenery3d"))
}

fn models(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/data/models").join(rel)
}

fn expected() -> serde_json::Value {
    let text = std::fs::read_to_string(models("expected.json")).unwrap_or_else(|e| panic!("{e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn info_json_on_bare_glb_and_ply() {
    let exp = expected();
    for name in ["quantized.glb", "scan_trimesh.ply.gz", "khronos/Box.gltf"] {
        let out = bin().arg("info").arg(models(name)).arg("--json").output().unwrap_or_else(|e| panic!("{e}"));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{name}: {err}");
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{e}"));
        let e = &exp[name];
        assert_eq!(v["triangles"], e["triangles"], "{name}");
        for k in ["min", "max"] {
            for i in 0..3 {
                let (got, want) = (v["bounds_world"][k][i].as_f64(), e["bounds"][k][i].as_f64());
                assert!(
                    matches!((got, want), (Some(g), Some(w)) if (g - w).abs() < 1e-4),
                    "{name} {k}: {got:?} {want:?}"
                );
            }
        }
        let stem = name.rsplit('/').next().unwrap_or(name);
        let stem = stem.split('.').next().unwrap_or(stem);
        assert_eq!(v["name"], stem, "{name}");
    }
}

#[test]
fn info_text_says_the_model_has_vertex_colours() {
    let out = bin().arg("info").arg(models("colored_be.ply")).output().unwrap_or_else(|e| panic!("{e}"));
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("Colours     per vertex") && text.contains("5 vertices"), "{text}");
}

#[test]
fn a_point_cloud_is_a_clear_error() {
    let out = bin().arg("info").arg(models("pointcloud.ply")).output().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("error: ") && err.contains("pointcloud.ply") && err.contains("point cloud"), "{err}");
}

#[test]
fn render_a_coloured_ply() {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let out = d.path().join("scan.png");
    let r = bin()
        .args(["render"])
        .arg(models("scan_trimesh.ply"))
        .args(["--at", "2026-06-21T10:00:00Z", "--size", "48x27", "--camera", "10,-8,6,0,-30,70", "--out"])
        .arg(&out)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let f = std::fs::File::open(&out).unwrap_or_else(|e| panic!("{e}"));
    let mut dec = png::Decoder::new(std::io::BufReader::new(f)).read_info().unwrap_or_else(|e| panic!("{e}"));
    let mut buf = vec![0; dec.output_buffer_size().unwrap_or(0)];
    let info = dec.next_frame(&mut buf).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((info.width, info.height), (48, 27));
    // The scan's colours have blue fixed at 77 and red and green varying: the middle of the
    // frame (the terrain, 10 m ahead and 6 m below the eye) is not grey.
    let ch = info.color_type.samples();
    let px = &buf[(13 * 48 + 24) * ch..(13 * 48 + 24) * ch + 3];
    let spread = px.iter().max().copied().unwrap_or(0) - px.iter().min().copied().unwrap_or(0);
    assert!(spread > 10, "pixel {px:?} looks grey");
}
