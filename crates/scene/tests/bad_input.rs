//! The bad-input corpus (tests/data/bad): every file loads or fails with a message that names
//! the file, the line and the value, and nothing panics. The expected places were read off the
//! files by hand.

use scene::diag::Warnings;
use scene::ini::Ini;
use scene::scene_info::SceneInfo;
use scene::source::{ReadLimits, SceneRoot};
use scene::{load_scene, LoadOptions, Scene, SceneSource};
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad")
}

fn load(name: &str) -> Result<Scene, String> {
    load_with(name, LoadOptions::default())
}

fn load_with(name: &str, opts: LoadOptions) -> Result<Scene, String> {
    load_scene(SceneSource::ModelFile(SceneRoot::Dir(dir()), name.to_string()), &opts).map_err(|e| e.to_string())
}

/// Loads a file that must load, returning its warnings as strings.
fn warnings(name: &str) -> (Scene, Vec<String>) {
    let s = load(name).unwrap_or_else(|e| panic!("{name} should load: {e}"));
    let w = s.warnings.to_strings();
    (s, w)
}

fn has(w: &[String], needle: &str) {
    assert!(w.iter().any(|x| x.contains(needle)), "no warning containing {needle:?} in {w:#?}");
}

#[test]
fn bad_indices_skip_the_face_and_keep_the_rest() {
    for (file, needle, tris) in [
        ("index_zero.obj", "index_zero.obj:5:3: vertex index `0` is 0", 1),
        ("index_before_first.obj", "index_before_first.obj:5: face refers to a vertex before the first one", 1),
        ("index_past_last.obj", "index_past_last.obj:5: face refers to vertex 5 but the file has 4", 1),
        ("index_huge.obj", "index_huge.obj:5:7: vertex index `98765432109876543210` is too large", 1),
        ("face_too_small.obj", "face_too_small.obj:7:1: face with 2 vertices (needs at least 3)", 1),
        ("face_too_many_slashes.obj", "face_too_many_slashes.obj:5:3: face corner `1/1/1/1` has too many `/` parts", 1),
    ] {
        let (s, w) = warnings(file);
        has(&w, needle);
        assert_eq!(s.mesh.triangle_count(), tris, "{file}");
    }
    let (_, w) = warnings("index_huge.obj");
    has(&w, "index_huge.obj:6:7: vertex index `4294967297` is too large");
    let (_, w) = warnings("face_too_small.obj");
    has(&w, "face_too_small.obj:5:1: face with 0 vertices");
    has(&w, "face_too_small.obj:6:1: face with 1 vertices");
}

#[test]
fn bad_normal_or_texture_references_drop_the_attribute_not_the_face() {
    let (s, w) = warnings("normal_index_missing.obj");
    assert_eq!(s.mesh.triangle_count(), 4);
    assert_eq!(
        w.iter().filter(|x| x.contains("normal")).collect::<Vec<_>>(),
        [&format!(
            "{}:12: face refers to normal 1 but the file has 0; the face is kept with computed normals (3 faces like \
             this in all)",
            dir().join("normal_index_missing.obj").display()
        )]
    );
    for v in &s.mesh.vertices {
        let n = v.normal;
        assert!(((n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt() - 1.0).abs() < 1e-5, "{n:?}");
    }
    let (s, w) = warnings("texcoord_index_past_last.obj");
    assert_eq!(s.mesh.triangle_count(), 3);
    has(
        &w,
        "texcoord_index_past_last.obj:8: face refers to texture coordinate 3 but the file has 2; the face is kept \
         without texture coordinates (UV 0) (2 faces like this in all)",
    );
    assert!(s.mesh.vertices.iter().any(|v| v.uv == [1.0, 0.0]), "the good UVs stay");
}

#[test]
fn non_finite_numbers_are_warnings_and_skip_only_what_uses_them() {
    // (file, warning, triangles kept): a non-finite vertex is left out with the faces that use
    // it; a non-finite normal is computed; a non-finite texture coordinate reads as 0.
    for (file, want, tris) in [
        ("vertex_nan.obj", "vertex_nan.obj:2:3: vertex `v`: `nan` is not a finite number", 1),
        ("vertex_inf.obj", "vertex_inf.obj:2:5: vertex `v`: `-inf` is not a finite number", 1),
        ("number_exponent_overflow.obj", "number_exponent_overflow.obj:2:7: vertex `v`: `1e400` is not a finite", 1),
        ("number_msvc_nan.obj", "number_msvc_nan.obj:2:8: texture coordinate `vt`: `-1.#IND` is not a finite", 1),
    ] {
        let (s, w) = warnings(file);
        has(&w, want);
        assert_eq!(s.mesh.triangle_count(), tris, "{file}");
    }
    let (_, w) = warnings("vertex_nan.obj");
    has(&w, "vertex_nan.obj:6: face uses vertex 2, whose coordinates are not finite; face skipped");
}

#[test]
fn number_forms_peers_read_are_read() {
    // assimp's `3.1+e2` reads 3.1 (the characters after the number ignored, as assimp and
    // tinyobjloader do), with one warning; `1.2.3` likewise.
    let (s, w) = warnings("number_formats.obj");
    assert_eq!(s.mesh.triangle_count(), 2);
    assert_eq!(s.counts.positions, 10);
    has(&w, "number_formats.obj:8:14: vertex `v`: `3.1+e2` read as 3.1");
    assert_eq!(w.len(), 1, "{w:#?}");
    let (s, w) = warnings("number_malformed.obj");
    has(&w, "number_malformed.obj:2:8: normal `vn`: `1.2.3` read as 1.2");
    assert_eq!(s.mesh.triangle_count(), 1);
    let e = load("number_word.obj").expect_err("not a number");
    assert!(e.contains("number_word.obj:2:5: vertex `v`: `zero` is not a number"), "{e}");
}

#[test]
fn utf16_files_are_named_as_such() {
    for (file, kind) in [
        ("utf16_le_bom.obj", "UTF-16 little-endian text (with a byte-order mark)"),
        ("utf16_be.obj", "UTF-16 big-endian text (without a byte-order mark)"),
    ] {
        let e = load(file).expect_err(file);
        assert!(e.contains(&format!("{file}: the file is {kind}; scene files must be ASCII or UTF-8")), "{e}");
    }
}

#[test]
fn huge_polygon_long_lines_and_no_final_newline() {
    let (s, w) = warnings("face_thousands.obj");
    assert!(w.is_empty(), "{w:?}");
    assert_eq!(s.mesh.triangle_count(), 4998);
    let (s, _) = warnings("no_final_newline.obj");
    assert_eq!(s.mesh.triangle_count(), 1);
}

#[test]
fn missing_material_library_and_textures_are_warnings() {
    let (s, w) = warnings("missing_mtllib.obj");
    has(&w, "missing_mtllib.obj:1: material library `does_not_exist.mtl` not found");
    has(&w, "material `ghost` is used but not defined");
    assert_eq!(s.materials[0].kd, [0.8; 3], "Stellarium's default grey");
    let (s, w) = warnings("missing_texture.obj");
    has(
        &w,
        "missing_texture.mtl:3: texture `textures/nowhere.png` not found; material `stone` falls back to its colours",
    );
    has(&w, "missing_texture.mtl:4: texture `textures/nothing_here.png` not found");
    assert_eq!(s.missing_textures, ["textures/nowhere.png", "textures/nothing_here.png"]);
    assert_eq!(s.materials[0].kd, [0.5; 3]);
    assert!(s.materials[0].map_kd.is_none() && !s.materials[0].traits.needs_tangents);
}

#[test]
fn paths_outside_the_scene_folder_are_refused_unless_allowed() {
    let root = dir().join("escape_scene");
    let load = |allow: bool| {
        let opts = LoadOptions { allow_outside_paths: allow, ..Default::default() };
        load_scene(SceneSource::Folder(SceneRoot::Dir(root.clone())), &opts).unwrap_or_else(|e| panic!("{e}"))
    };
    let s = load(false);
    let w = s.warnings.to_strings();
    let obj = root.join("model.obj").display().to_string();
    has(&w, &format!("{obj}:1: material library `../properties_before_newmtl.mtl` is outside the scene folder"));
    has(&w, &format!("{obj}:2: material library `/nonexistent/scenery3d-test.mtl` is outside the scene folder"));
    has(&w, "inner.mtl:3: texture `../../../scenes/mini/textures/stone.PNG` is outside the scene folder");
    assert!(!w.iter().any(|x| x.contains("before any `newmtl`")), "the outside file was read: {w:#?}");
    // The texture in a sibling subfolder (sub/../tex) is inside: read.
    assert_eq!(s.textures.len(), 1);
    assert!(s.textures[0].path.ends_with("tex/glow.png"), "{}", s.textures[0].path);
    let s = load(true);
    let w = s.warnings.to_strings();
    has(&w, "properties_before_newmtl.mtl:1:1: `Kd` before any `newmtl`");
    has(&w, &format!("{obj}:2: material library `/nonexistent/scenery3d-test.mtl` not found"));
    assert_eq!(s.textures.len(), 2, "{w:#?}");
}

#[test]
fn broken_gzip_files_are_errors() {
    let e = load("truncated.obj.gz").expect_err("truncated");
    assert!(e.contains("truncated.obj.gz: corrupt or truncated gzip data"), "{e}");
    let e = load("corrupt.obj.gz").expect_err("corrupt");
    assert!(e.contains("corrupt.obj.gz: corrupt or truncated gzip data"), "{e}");
    // 300 MiB of spaces in 0.3 MiB: refused by the ratio limit before it is all inflated.
    let small =
        LoadOptions { read_limits: ReadLimits { ratio_floor: 16 << 20, ..Default::default() }, ..Default::default() };
    let e = load_with("bomb.obj.gz", small).expect_err("bomb");
    assert!(e.contains("bomb.obj.gz: inflates beyond 29 MiB"), "{e}");
    let e = load("bomb.obj.gz").expect_err("bomb with default limits");
    assert!(e.contains("bomb.obj.gz: inflates beyond 256 MiB"), "{e}");
}

#[test]
fn binary_garbage_does_not_panic() {
    // Whatever the bytes say, the result is a scene or an error with a place.
    match load("garbage_binary.obj") {
        Ok(s) => assert!(s.mesh.triangle_count() >= 1),
        Err(e) => assert!(e.starts_with(&dir().join("garbage_binary.obj").display().to_string()), "{e}"),
    }
}

#[test]
fn broken_mtl_gives_warnings_with_places() {
    let file = dir().join("properties_before_newmtl.mtl");
    let bytes = std::fs::read(&file).expect("read");
    let mut w = Warnings::default();
    let defs = scene::mtl::parse_mtl("p.mtl", &bytes, &mut w);
    assert_eq!(defs.len(), 1);
    assert_eq!(defs[0].kd, None, "the bad Kd is ignored");
    let s = w.to_strings();
    has(&s, "p.mtl:1:1: `Kd` before any `newmtl`");
    has(&s, "p.mtl:4:4: Kd: `zz` is not a number");
    has(&s, "p.mtl:5:3: d: `1e999` is not a finite number");
    has(&s, "p.mtl:6:7: illum: `42` is not a model number 0–10");
    has(&s, "p.mtl:7:8: texture option `-clamp`: expects on or off");
}

#[test]
fn broken_ini_gives_warnings_with_places() {
    let bytes = std::fs::read(dir().join("broken.ini")).expect("read");
    let mut w = Warnings::default();
    let ini = Ini::parse("broken.ini", &bytes, &mut w);
    let info = SceneInfo::from_ini(&ini, &mut w);
    // `[model` is not a header, so scenery= lands in the nameless section: no scenery key.
    let e = info.expect_err("no [model] scenery");
    assert!(e.to_string().contains("`[model] scenery` is missing"), "{e}");
    let s = w.to_strings();
    has(&s, "broken.ini:1:1: section header `[model` has no closing `]`");
    has(&s, "broken.ini:3:1: line `this line has no equals sign` is not `key = value`");
    has(&s, "broken.ini:4:1: entry without a key");
    has(&s, "broken.ini:9:6: quoted value `\"unterminated` has no closing quote");
    has(&s, "broken.ini:9:1: unknown key `[coord] name` ignored");
    has(&s, "broken.ini:2:1: key in an unknown section `[] scenery` ignored");
}
