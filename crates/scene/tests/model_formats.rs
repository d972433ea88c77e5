//! glTF/GLB and PLY models against tools/model-reference/make_models.py: files written by
//! pygltflib, trimesh and a hand-written PLY writer, with the expected triangle counts,
//! world-frame bounds, colours and texture coordinates computed there with numpy
//! (tests/data/models/expected.json). Then hostile files: clear errors, no panic.

use scene::source::SceneRoot;
use scene::{load_scene, LoadOptions, Scene, SceneSource};
use serde_json::Value;
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/models")
}

fn expected() -> Value {
    let text = std::fs::read_to_string(dir().join("expected.json")).unwrap_or_else(|e| panic!("{e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}"))
}

fn load_in(folder: PathBuf, name: &str) -> scene::Result<Scene> {
    load_scene(SceneSource::ModelFile(SceneRoot::Dir(folder), name.to_string()), &LoadOptions::default())
}

fn load(name: &str) -> Scene {
    load_in(dir(), name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

fn vec3(v: &Value) -> [f64; 3] {
    [f(&v[0]), f(&v[1]), f(&v[2])]
}

fn check_bounds(name: &str, s: &Scene, e: &Value) {
    let (min, max) = (vec3(&e["bounds"]["min"]), vec3(&e["bounds"]["max"]));
    for i in 0..3 {
        assert!((s.mesh.bounds.min[i] as f64 - min[i]).abs() < 1e-4, "{name}: min {:?} vs {min:?}", s.mesh.bounds.min);
        assert!((s.mesh.bounds.max[i] as f64 - max[i]).abs() < 1e-4, "{name}: max {:?} vs {max:?}", s.mesh.bounds.max);
    }
}

fn colours(e: &Value) -> Vec<[u8; 4]> {
    e.as_array()
        .map(|a| {
            a.iter().map(|c| std::array::from_fn(|i| c[i].as_u64().unwrap_or(999) as u8)).collect::<Vec<[u8; 4]>>()
        })
        .unwrap_or_default()
}

#[test]
fn ply_files_in_every_encoding() {
    let exp = expected();
    for name in ["colored_ascii.ply", "colored_le.ply", "colored_be.ply"] {
        let s = load(name);
        let e = &exp[name];
        assert!(s.warnings.is_empty(), "{name}: {:?}", s.warnings.to_strings());
        assert_eq!(s.mesh.triangle_count() as u64, e["triangles"].as_u64().unwrap_or(0), "{name}");
        assert_eq!(s.mesh.vertices.len() as u64, e["vertices"].as_u64().unwrap_or(0), "{name}");
        check_bounds(name, &s, e);
        assert_eq!(s.vertex_colors, colours(&e["colors"]), "{name}");
        for (v, uv) in s.mesh.vertices.iter().zip(e["uvs"].as_array().into_iter().flatten()) {
            assert_eq!(v.uv, [f(&uv[0]) as f32, f(&uv[1]) as f32], "{name}");
        }
        // The file's normals: the quad faces +z, the triangle −y.
        assert_eq!(s.mesh.vertices[0].normal, [0.0, 0.0, 1.0], "{name}");
        assert_eq!(s.mesh.vertices[4].normal, [0.0, -1.0, 0.0], "{name}");
        assert_eq!(s.materials.len(), 1);
        assert_eq!(s.materials[0].kd, [1.0; 3], "white under vertex colours");
        assert_eq!(s.id, name.trim_end_matches(".ply"));
    }
}

#[test]
fn trimesh_scan_and_its_gzip() {
    let exp = expected();
    for name in ["scan_trimesh.ply", "scan_trimesh.ply.gz"] {
        let s = load(name);
        let e = &exp[name];
        assert_eq!(s.mesh.triangle_count() as u64, e["triangles"].as_u64().unwrap_or(0), "{name}");
        assert_eq!(s.mesh.vertices.len() as u64, e["vertices"].as_u64().unwrap_or(0), "{name}");
        check_bounds(name, &s, e);
        let fl = colours(&e["colors_first_last"]);
        assert_eq!([s.vertex_colors[0], s.vertex_colors[199]], [fl[0], fl[1]], "{name}");
        // No normals in the file: computed, pointing up on this gentle terrain.
        assert!(s.mesh.vertices.iter().all(|v| v.normal[2] > 0.5), "{name}");
        assert_eq!(s.id, "scan_trimesh");
        // The ground is the model itself: walking works on it.
        let h = s.heightmap.height(10.0, 5.0);
        assert!(h.is_finite() && h.abs() <= 0.5, "{h}");
    }
}

#[test]
fn meshlab_corner_texcoords_and_texture_file() {
    let e = &expected()["meshlab_textured.ply"];
    let s = load("meshlab_textured.ply");
    assert_eq!(s.mesh.triangle_count(), 2);
    assert_eq!(s.mesh.vertices.len() as u64, e["vertices"].as_u64().unwrap_or(0));
    let uvs: Vec<[f32; 2]> = s.mesh.vertices.iter().map(|v| v.uv).collect();
    let want: Vec<[f32; 2]> =
        e["uvs"].as_array().into_iter().flatten().map(|u| [f(&u[0]) as f32, f(&u[1]) as f32]).collect();
    assert_eq!(uvs, want);
    assert_eq!(s.textures.len(), 1);
    assert!(s.materials[0].map_kd.is_some());
    assert!(s.vertex_colors.is_empty());
}

#[test]
fn gltf_hierarchy_colours_strips_quantization() {
    let exp = expected();
    let s = load("hierarchy.gltf");
    let e = &exp["hierarchy.gltf"];
    assert_eq!(s.mesh.triangle_count(), 1);
    check_bounds("hierarchy.gltf", &s, e);
    assert_eq!(s.vertex_colors, colours(&e["colors"]));
    assert_eq!(s.id, "hierarchy");
    assert_eq!(s.mesh.objects[0].name, "child");

    let s = load("strip_fan.glb");
    let e = &exp["strip_fan.glb"];
    assert_eq!(s.mesh.triangle_count(), 7);
    check_bounds("strip_fan.glb", &s, e);
    assert!(s.warnings.to_strings().iter().any(|w| w.contains("POINTS")), "{:?}", s.warnings.to_strings());
    // The strip is a floor in glTF's xz plane: every one of its triangles faces up (+z).
    for t in s.mesh.indices[..12].chunks(3) {
        let p = |i: u32| s.mesh.vertices[i as usize].position;
        let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
        let nz = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        assert!(nz > 0.0, "strip triangle {t:?} faces down");
    }

    let s = load("quantized.glb");
    let e = &exp["quantized.glb"];
    assert_eq!(s.mesh.triangle_count(), 2);
    check_bounds("quantized.glb", &s, e);
    let mut seen = s.vertex_colors.clone();
    seen.dedup();
    assert_eq!(seen, colours(&e["colors"]));
    let n = vec3(&e["normal_world"]);
    assert!(s.mesh.vertices.iter().all(|v| (0..3).all(|i| (v.normal[i] as f64 - n[i]).abs() < 1e-6)));
}

#[test]
fn gltf_texture_transform_and_material() {
    let e = &expected()["textured.gltf"];
    let s = load("textured.gltf");
    assert!(s.warnings.is_empty(), "{:?}", s.warnings.to_strings());
    check_bounds("textured.gltf", &s, e);
    let want: Vec<[f32; 2]> =
        e["uvs"].as_array().into_iter().flatten().map(|u| [f(&u[0]) as f32, f(&u[1]) as f32]).collect();
    // Without normals the triangle is flat-shaded (its own three vertices, in order).
    for (v, w) in s.mesh.vertices.iter().zip(&want) {
        assert!((v.uv[0] - w[0]).abs() < 1e-5 && (v.uv[1] - w[1]).abs() < 1e-5, "{:?} vs {w:?}", v.uv);
    }
    let m = &s.materials[0];
    assert_eq!(m.kd, [0.5, 0.25, 1.0]);
    assert_eq!(m.ke, [4.0, 2.0, 0.0]);
    assert!(m.alpha_test && m.backface && !m.traits.has_transparency);
    assert_eq!(m.alpha_threshold, 0.3);
    assert_eq!(s.textures.len(), 1);
    assert!(m.map_kd.is_some());
}

#[test]
fn unsupported_required_extension_is_named() {
    let err = load_in(dir(), "draco_required.gltf").err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err.contains("KHR_draco_mesh_compression") && err.contains("draco_required.gltf"), "{err}");
}

#[test]
fn hostile_files_give_clear_errors() {
    let exp = expected();
    let cases = exp["hostile"].as_object().cloned().unwrap_or_default();
    assert!(cases.len() >= 10);
    for (name, want) in cases {
        let folder = if name == "pointcloud.ply" { dir() } else { dir().join("hostile") };
        let r = load_in(folder, &name);
        let msg = match r {
            Ok(_) => panic!("{name} loaded"),
            Err(e) => e.to_string(),
        };
        let want = want.as_str().unwrap_or("?");
        assert!(msg.contains(want) && msg.contains(&name), "{name}: {msg}");
        assert!(msg.len() < 600, "{name}: a long message: {msg}");
    }
}

#[test]
fn gltf_buffers_outside_the_folder_are_refused() {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let inner = d.path().join("scene");
    std::fs::create_dir(&inner).unwrap_or_else(|e| panic!("{e}"));
    std::fs::copy(dir().join("textured.bin"), d.path().join("secret.bin")).unwrap_or_else(|e| panic!("{e}"));
    let text = std::fs::read_to_string(dir().join("textured.gltf")).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(inner.join("m.gltf"), text.replace("\"textured.bin\"", "\"../secret.bin\""))
        .unwrap_or_else(|e| panic!("{e}"));
    let err = load_in(inner, "m.gltf").err().map(|e| e.to_string()).unwrap_or_default();
    assert!(err.contains("outside the scene folder") && err.contains("secret.bin"), "{err}");
}

#[test]
fn khronos_sample_models() {
    let exp = expected();
    let cases: Vec<(String, Value)> = exp
        .as_object()
        .into_iter()
        .flatten()
        .filter(|(k, _)| k.starts_with("khronos/"))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    assert_eq!(cases.len(), 9);
    for (key, e) in cases {
        let name = key.trim_start_matches("khronos/");
        let r = load_in(dir().join("khronos"), name);
        if let Some(want) = e["error_contains"].as_str() {
            let msg = r.err().map(|e| e.to_string()).unwrap_or_default();
            assert!(msg.contains(want) && msg.contains(name), "{name}: {msg}");
            continue;
        }
        let s = r.unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.mesh.triangle_count() as u64, e["triangles"].as_u64().unwrap_or(0), "{name}");
        check_bounds(name, &s, &e);
        if let Some(w) = e["warning_contains"].as_str() {
            assert!(s.warnings.to_strings().iter().any(|m| m.contains(w)), "{name}: {:?}", s.warnings.to_strings());
        }
        // BoxTextured: its data-URI PNG decoded at the size its header gives, on material 0.
        if let Some(t) = e["textures"].as_array() {
            let sizes: Vec<(u64, u64)> =
                t.iter().map(|wh| (wh[0].as_u64().unwrap_or(0), wh[1].as_u64().unwrap_or(0))).collect();
            let got: Vec<(u64, u64)> = s.textures.iter().map(|x| (x.width as u64, x.height as u64)).collect();
            assert_eq!(got, sizes, "{name}: textures");
            assert!(s.materials[0].map_kd.is_some(), "{name}: base colour texture");
            assert!(
                s.textures[0].rgba.chunks(4).any(|p| p != s.textures[0].rgba[..4].as_ref()),
                "{name}: a blank texture"
            );
        }
        if e["kd"].is_array() {
            let kd = vec3(&e["kd"]);
            assert_eq!(s.materials[0].kd.map(|c| c as f64), kd.map(|c| c as f32 as f64), "{name}");
        }
        if let Some(modes) = e["alpha_modes"].as_object() {
            alpha_modes(name, &s, modes);
        }
        if let Some(t) = e["texture_transforms"].as_object() {
            texture_transforms(name, &s, t);
        }
        // Box's normals point out of the cube (its faces are wound counter-clockwise).
        if name == "Box.gltf" {
            for t in s.mesh.indices.chunks(3) {
                let v = |i: u32| s.mesh.vertices[i as usize];
                let c: Vec<f32> = (0..3).map(|k| (0..3).map(|j| v(t[j]).position[k]).sum::<f32>() / 3.0).collect();
                let n = v(t[0]).normal;
                assert!(n[0] * c[0] + n[1] * c[1] + n[2] * c[2] > 0.0, "{name}: inward normal {n:?} at {c:?}");
                // The winding agrees with the normal (front faces outside).
                let [a, b, cc] = [0, 1, 2].map(|j| v(t[j]).position);
                let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                let w = [cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]];
                let x = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
                assert!(x[0] * n[0] + x[1] * n[1] + x[2] * n[2] > 0.0, "{name}: a back face outside");
            }
        }
    }
}

/// AlphaBlendModeTest: each material's alphaMode as the glTF JSON gives it (khronos_samples.py):
/// MASK → alpha test at alphaCutoff (0.5 when not written), BLEND → blended, OPAQUE → neither
/// (its texture's alpha ignored), doubleSided → no culling.
fn alpha_modes(name: &str, s: &Scene, modes: &serde_json::Map<String, Value>) {
    assert_eq!(s.materials.len(), modes.len(), "{name}");
    for (mat, want) in modes {
        let m = s.materials.iter().find(|m| &m.name == mat).unwrap_or_else(|| panic!("{name}: no material {mat}"));
        assert_eq!(m.alpha_test, want["alpha_test"].as_bool().unwrap_or(true), "{name} {mat}: alpha test");
        if m.alpha_test {
            assert_eq!(m.alpha_threshold as f64, f(&want["alpha_threshold"]), "{name} {mat}: cutoff");
        }
        assert_eq!(m.traits.has_transparency, want["blend"].as_bool().unwrap_or(true), "{name} {mat}: blended");
        assert_eq!(m.backface, want["double_sided"].as_bool().unwrap_or(false), "{name} {mat}: two-sided");
    }
}

/// TextureTransformTest: every material's vertices carry TEXCOORD_0 through its
/// KHR_texture_transform, v flipped (khronos_samples.py), and a base colour texture that clamps
/// where its sampler says CLAMP_TO_EDGE.
fn texture_transforms(name: &str, s: &Scene, t: &serde_json::Map<String, Value>) {
    for (mat, want) in t {
        let mi = s.materials.iter().position(|m| &m.name == mat).unwrap_or_else(|| panic!("{name}: no material {mat}"));
        let clamp = s.materials[mi].refs.map_kd.as_ref().and_then(|r| r.options.clamp);
        assert_eq!(clamp, want["clamp"].as_bool().unwrap_or(false).then_some(true), "{name} {mat}: clamp");
        let mut got: Vec<[f64; 2]> = s
            .mesh
            .groups
            .iter()
            .filter(|g| g.material == mi)
            .flat_map(|g| s.mesh.indices[g.index_range()].iter())
            .map(|&i| s.mesh.vertices[i as usize].uv.map(|c| c as f64))
            .collect();
        got.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        got.dedup();
        let uvs = want["uvs"].as_array().map(Vec::as_slice).unwrap_or_default();
        let mut want_uvs: Vec<[f64; 2]> = uvs.iter().map(|u| [f(&u[0]), f(&u[1])]).collect();
        want_uvs.dedup();
        assert_eq!(got.len(), want_uvs.len(), "{name} {mat}: {got:?} vs {want_uvs:?}");
        for (g, w) in got.iter().zip(&want_uvs) {
            assert!((g[0] - w[0]).abs() < 1e-5 && (g[1] - w[1]).abs() < 1e-5, "{name} {mat}: {got:?} vs {want_uvs:?}");
        }
    }
}

#[test]
fn ply_ground_and_gltf_scenery_in_a_scene_folder() {
    // scenery = a glTF, ground = the gzipped trimesh scan, both in a subfolder named with
    // backslashes, lifted 2 m by obj2grid_trafo.
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let sub = d.path().join("geo");
    std::fs::create_dir(&sub).unwrap_or_else(|e| panic!("{e}"));
    for f in ["strip_fan.glb", "scan_trimesh.ply.gz"] {
        std::fs::copy(dir().join(f), sub.join(f)).unwrap_or_else(|e| panic!("{e}"));
    }
    std::fs::write(
        d.path().join("scenery3d.ini"),
        "[model]\nname = formats\nscenery = geo\\strip_fan.glb\nground = geo\\scan_trimesh.ply.gz\n\
         obj2grid_trafo = 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,2,1\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let s = load_scene(SceneSource::Folder(SceneRoot::Dir(d.path().to_path_buf())), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.mesh.triangle_count(), 7);
    assert_eq!(s.heightmap.triangle_count(), 342, "the ground is the scan's 342 triangles");
    // At a vertex of the scan's grid the height is the scan's own formula (make_models.py),
    // lifted by the transform: z = 0.5 sin(x / 3) cos(y / 2) + 2.
    for (x, y) in [(10.0f64, 5.0f64), (3.0, 2.0), (17.0, 8.0)] {
        let want = 0.5 * (x / 3.0).sin() * (y / 2.0).cos() + 2.0;
        let h = s.heightmap.height(x as f32, y as f32) as f64;
        assert!((h - want).abs() < 1e-5, "({x}, {y}): {h} vs {want}");
    }
    // The glTF scenery is lifted too (its floor strip at glTF y = 0 → z = 2).
    assert!((s.mesh.bounds.min[2] - 2.0).abs() < 1e-6, "{:?}", s.mesh.bounds);
}

#[test]
fn mirroring_transforms_keep_front_faces_front() {
    // obj_order = YXZ swaps x and y (a mirror): windings must turn with it, so that every
    // triangle's winding still agrees with its (transformed) normal.
    for name in ["colored_ascii.ply", "textured.gltf", "quantized.glb"] {
        let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        std::fs::copy(dir().join(name), d.path().join(name)).unwrap_or_else(|e| panic!("{e}"));
        for f in ["textured.bin", "checker.png"] {
            std::fs::copy(dir().join(f), d.path().join(f)).unwrap_or_else(|e| panic!("{e}"));
        }
        std::fs::write(d.path().join("scenery3d.ini"), format!("[model]\nscenery = {name}\nobj_order = YXZ\n"))
            .unwrap_or_else(|e| panic!("{e}"));
        let s = load_scene(SceneSource::Folder(SceneRoot::Dir(d.path().to_path_buf())), &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(s.mesh.triangle_count() > 0);
        for t in s.mesh.indices.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|j| s.mesh.vertices[t[j] as usize].position);
            // The sum of the corners' normals (a corner shared with a face at right angles, as
            // in colored_ascii.ply, has the other face's normal).
            let n: [f32; 3] = std::array::from_fn(|k| t.iter().map(|&i| s.mesh.vertices[i as usize].normal[k]).sum());
            if n == [0.0; 3] {
                // A glTF primitive without normals: flat, its normal derived by the renderer
                // (MissingNormals::Derived); nothing stored to check the winding against.
                continue;
            }
            let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
            let x = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
            assert!(x[0] * n[0] + x[1] * n[1] + x[2] * n[2] > 0.0, "{name}: triangle {t:?} wound against {n:?}");
        }
    }
}
