//! `scenery3d render` of the KhronosGroup sample models made to test renderers (issue 17),
//! asserting what each asset was designed to show (its README), at pixels computed from the
//! files alone by tools/model-reference/khronos_render_reference.py (json, numpy, PIL, trimesh;
//! a pinhole camera and a ray caster of its own), kept in tests/data/khronos_render.json:
//!
//! - TextureTransformTest: each of the six quads (offset U, V, UV; rotation; scale; all) and
//!   the markers, the albedo AOV against the texel the KHR_texture_transform and the clamping
//!   sampler give (a yellow top row = offset not applied; the arrows pointing at the green
//!   markers = rotation and scale right; the texture repeated past [0, 1] = the sampler's
//!   CLAMP_TO_EDGE ignored).
//! - AlphaBlendModeTest: where MASK cuts at 0.25, 0.5 (the default) and 0.75, where BLEND lets
//!   the bed show through, and that OPAQUE ignores alpha: the bed (white: its textures are not
//!   brought in) where the reference composites down to it, the texture's saturated colours
//!   where a quad decides; and, seen head-on, the green ticks of the OPAQUE and BLEND labels
//!   (a red cross where a mode is wrong).
//! - Duck: its yellow over the silhouette the projected triangles fill, nothing yellow outside.
//!
//! Lit by the Sun of 2026-12-21 09:00 UT over 0° N 0° E (the bare files have no location),
//! without shadows or landscape (the flat ground would take the scene's albedo: the duck's
//! yellow).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

fn models(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/data/models/khronos").join(rel)
}

fn reference() -> Value {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/khronos_render.json");
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Renders the reference's model with its camera and size into `dir/name.png` (and the albedo
/// AOV when `albedo`).
fn render(r: &Value, dir: &Path, name: &str, albedo: bool) -> PathBuf {
    let out = dir.join(format!("{name}.png"));
    let field = |k: &str| r[k].as_str().unwrap_or_else(|| panic!("{name}: no `{k}` in the reference"));
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_scenery3d"));
    cmd.arg("render").arg(models(field("model")));
    // `--camera=…`: the value may start with a minus sign.
    cmd.args(["--at", "2026-12-21T09:00:00Z", &format!("--camera={}", field("camera")), "--size", field("size")]);
    cmd.args(["--no-shadows", "--no-landscape", "--out"]).arg(&out);
    if albedo {
        cmd.args(["--aov", "albedo"]);
    }
    let o = cmd.output().unwrap_or_else(|e| panic!("cannot run scenery3d: {e}"));
    assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
    if let Ok(keep) = std::env::var("SCENERY3D_KEEP_RENDERS") {
        let _ = std::fs::copy(&out, Path::new(&keep).join(format!("{name}.png")));
    }
    out
}

/// An 8-bit RGBA PNG as (width, pixels).
fn read_png(path: &Path) -> (usize, Vec<[u8; 4]>) {
    let f = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut r = png::Decoder::new(std::io::BufReader::new(f)).read_info().unwrap_or_else(|e| panic!("{e}"));
    let mut buf = vec![0; r.output_buffer_size().unwrap_or(0)];
    let info = r.next_frame(&mut buf).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(info.color_type, png::ColorType::Rgba, "{}", path.display());
    let px = buf[..info.buffer_size()].chunks(4).map(|p| [p[0], p[1], p[2], p[3]]).collect();
    (info.width as usize, px)
}

/// A float EXR's R, G, B as (width, pixels).
fn read_exr_rgb(path: &Path) -> (usize, Vec<[f32; 3]>) {
    let (w, _, px) = common::read_exr(path);
    assert!(px.first().is_some_and(|p| p.len() >= 3), "{}: no R, G, B", path.display());
    (w, px.iter().map(|p| [p[0], p[1], p[2]]).collect())
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

fn index(v: &Value) -> usize {
    v.as_u64().unwrap_or(u64::MAX) as usize
}

/// Largest minus smallest of the colour channels (0 for greys, ≥ 100 for the textures' colours).
fn saturation(p: [u8; 4]) -> i32 {
    let c = [p[0] as i32, p[1] as i32, p[2] as i32];
    c.iter().max().unwrap_or(&0) - c.iter().min().unwrap_or(&0)
}

/// Correlation of two colours about their own means: 1 for the same hue, whatever the light.
fn hue_agreement(a: [f64; 3], b: [f64; 3]) -> f64 {
    let (ma, mb) = (a.iter().sum::<f64>() / 3.0, b.iter().sum::<f64>() / 3.0);
    let (da, db) = (a.map(|x| x - ma), b.map(|x| x - mb));
    let dot = (0..3).map(|i| da[i] * db[i]).sum::<f64>();
    let n = |d: [f64; 3]| d.iter().map(|x| x * x).sum::<f64>().sqrt();
    dot / (n(da) * n(db)).max(1e-9)
}

#[test]
fn texture_transform_test_shows_every_square_right() {
    let r = &reference()["TextureTransformTest"];
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let png = render(r, d.path(), "TextureTransformTest", true);
    let (w, albedo) = read_exr_rgb(&png.with_extension("albedo.exr"));
    let squares = r["samples"].as_object().unwrap_or_else(|| panic!("no samples"));
    for name in ["Offset U", "Offset V", "Offset UV", "Rotation", "Scale", "All"] {
        assert!(squares.get(name).and_then(Value::as_array).is_some_and(|s| s.len() > 100), "{name}: few samples");
    }
    let mut failures = Vec::new();
    for (name, samples) in squares {
        let samples = samples.as_array().map(Vec::as_slice).unwrap_or_default();
        let wrong: Vec<String> = samples
            .iter()
            .filter_map(|s| {
                let (i, j) = (index(&s[0]), index(&s[1]));
                let want = [num(&s[2][0]), num(&s[2][1]), num(&s[2][2])];
                let got = albedo.get(j * w + i).copied().unwrap_or([f32::NAN; 3]).map(|c| c as f64);
                let off = (0..3).map(|k| got[k] - want[k]).fold(0.0, |m: f64, d| if d.abs() > m.abs() { d } else { m });
                // Past [0, 1] the clamp repeats the edge texel, the thin grey border. The renderer
                // mip-maps although the sampler's minFilter (LINEAR) asks for no mip-mapping, so
                // there the edge texel of the level drawn is the border averaged with the white
                // inside (measured 0.81–0.88 for the border's 0.745): lighter, never the inside's
                // 1.0 that a repeating sampler would give, and grey.
                let clamped = s[3].as_bool().unwrap_or(false);
                let grey = (got[0] - got[1]).abs() < 0.01 && (got[1] - got[2]).abs() < 0.01;
                let ok = got.iter().all(|c| c.is_finite())
                    && if clamped { grey && (-0.05..0.2).contains(&off) } else { off.abs() <= 0.05 };
                (!ok).then(|| format!("({i}, {j}) {got:?} for {want:?}{}", if clamped { " (clamped)" } else { "" }))
            })
            .collect();
        if !wrong.is_empty() {
            failures.push(format!(
                "{name}: {} of {} pixels, e.g. {:?}",
                wrong.len(),
                samples.len(),
                &wrong[..3.min(wrong.len())]
            ));
        }
    }
    assert!(failures.is_empty(), "albedo against the transformed, clamped texture:\n{}", failures.join("\n"));
}

/// Renders the reference `key` of AlphaBlendModeTest and checks every sample: the plain bed
/// (grey under the light) where the reference composites down to it, else the texel's colour
/// (saturated, the same hue). `seen` are (surface, surface passed through, at least) that must
/// be among the samples.
fn check_alpha_modes(key: &str, seen: &[(&str, &str, usize)]) {
    let r = &reference()[key];
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let (w, px) = read_png(&render(r, d.path(), key, false));
    let samples = r["samples"].as_array().map(Vec::as_slice).unwrap_or_default();
    for &(on, through, least) in seen {
        let n = samples.iter().filter(|s| s[2] == on && s[3] == through).count();
        assert!(n >= least, "{key}: {on} through {through:?}: {n} samples");
    }
    let mut failures = Vec::new();
    for s in samples {
        let (i, j) = (index(&s[0]), index(&s[1]));
        let p = px.get(j * w + i).copied().unwrap_or([0; 4]);
        let what = format!("({i}, {j}) on {} through {:?}: {p:?}", s[2], s[3]);
        if s[4] == "bed" {
            // The white bed, behind a cut-out or a blended-away texel: grey under the light.
            if saturation(p) > 20 {
                failures.push(format!("{what}, the bed expected"));
            }
        } else {
            let want = [num(&s[4][0]), num(&s[4][1]), num(&s[4][2])];
            let got = [p[0] as f64, p[1] as f64, p[2] as f64];
            if saturation(p) < 60 || hue_agreement(want, got) < 0.9 {
                failures.push(format!("{what}, the texel {want:?} expected"));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{key}: {} of {} pixels wrong:\n{}",
        failures.len(),
        samples.len(),
        failures[..failures.len().min(12)].join("\n")
    );
}

#[test]
fn alpha_blend_mode_test_cuts_blends_and_ignores_alpha_where_designed() {
    // Every test quad is seen deciding somewhere, and the bed through every cut-out and blend.
    check_alpha_modes(
        "AlphaBlendModeTest",
        &[
            ("TestOpaque", "", 10),
            ("TestCutoff25", "", 10),
            ("TestCutoffDefault", "", 10),
            ("TestCutoff75", "", 10),
            ("Bed", "TestBlend", 10),
            ("Bed", "TestCutoff25", 10),
            ("Bed", "TestCutoffDefault", 10),
            ("Bed", "TestCutoff75", 10),
        ],
    );
}

#[test]
fn alpha_blend_mode_test_labels_show_green_ticks() {
    // README: under OPAQUE a tick whose alpha is 0 must show (a red cross appears where alpha is
    // used); under BLEND a cross whose alpha is 0 must blend away, showing the tick behind it.
    check_alpha_modes("AlphaBlendModeTestLabels", &[("DecalOpaque", "", 4), ("DecalOpaque", "DecalBlend", 4)]);
}

#[test]
fn duck_is_yellow_inside_its_silhouette_only() {
    let r = &reference()["Duck"];
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let (w, px) = read_png(&render(r, d.path(), "Duck", false));
    let yellow = |p: [u8; 4]| p[0] as i32 - p[2] as i32 > 60;
    let count = |key: &str| {
        let rows = r[key].as_array().map(Vec::as_slice).unwrap_or_default();
        assert_eq!(rows.len() * w, px.len(), "{key}: one row of runs per image row");
        let (mut n, mut y) = (0usize, 0usize);
        for (j, runs) in rows.iter().enumerate() {
            for run in runs.as_array().map(Vec::as_slice).unwrap_or_default() {
                for i in index(&run[0])..index(&run[1]).min(w) {
                    n += 1;
                    y += yellow(px[j * w + i]) as usize;
                }
            }
        }
        (n, y)
    };
    let (n_in, y_in) = count("inside_runs");
    let (n_out, y_out) = count("outside_runs");
    assert!(n_in > 15_000 && n_out > 30_000, "{n_in} inside, {n_out} outside");
    // The eye is black and the beak orange (still yellow by this test): ≥ 99 % inside.
    assert!(y_in as f64 >= 0.99 * n_in as f64, "{y_in} of {n_in} pixels inside the silhouette yellow");
    assert_eq!(y_out, 0, "yellow pixels outside the silhouette ({n_out} pixels)");
}
