//! glTF primitives without normals are flat-shaded (glTF 2.0 §3.7.2.1) from the screen
//! derivatives of the position (scene::model_file MissingNormals::Derived: shared vertices with a
//! zero normal): a tilted quad without NORMAL draws the same pixels as the same quad with its
//! face normal written out, and its back face (a double-sided material) is lit from its own side.

use glam::DVec3;
use render::camera::Camera;
use render::gpu_scene::GpuScene;
use render::offscreen::Renderer;

mod common;
use common::{base64_encode, base_settings, gpu, grey_light, load_model};

/// A 10 m quad 5 m north (glTF: y up, −z north), tilted 30° about its horizontal axis, facing
/// south-ish; with or without its face normal; `double` makes the material double-sided.
fn quad_gltf(with_normal: bool, double: bool) -> String {
    let (s, c) = 30f32.to_radians().sin_cos();
    // Corners in glTF (x, y, z): bottom edge at z = −5 + 5s, top at z = −5 − 5s.
    let pos: [[f32; 3]; 4] = [
        [-5.0, -5.0 * c, -5.0 + 5.0 * s],
        [5.0, -5.0 * c, -5.0 + 5.0 * s],
        [5.0, 5.0 * c, -5.0 - 5.0 * s],
        [-5.0, 5.0 * c, -5.0 - 5.0 * s],
    ];
    // Front face: counter-clockwise seen from the south (+z in glTF); normal (0, s, c).
    let nrm = [[0.0f32, s, c]; 4];
    let idx: [u16; 6] = [0, 1, 2, 0, 2, 3];
    let mut bin = Vec::new();
    for p in pos.iter().flatten() {
        bin.extend_from_slice(&p.to_le_bytes());
    }
    for i in idx {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    for p in nrm.iter().flatten() {
        bin.extend_from_slice(&p.to_le_bytes());
    }
    let attrs = if with_normal { r#""POSITION":0,"NORMAL":2"# } else { r#""POSITION":0"# };
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"materials":[{{"doubleSided":{double},"pbrMetallicRoughness":{{"metallicFactor":0.0}}}}],
"meshes":[{{"primitives":[{{"attributes":{{{attrs}}},"indices":1,"material":0}}]}}],
"buffers":[{{"byteLength":{len},"uri":"data:application/octet-stream;base64,{b64}"}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":12}},
{{"buffer":0,"byteOffset":60,"byteLength":48}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[-5,-5,-8],"max":[5,5,-2]}},
{{"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}},{{"bufferView":2,"componentType":5126,"count":4,"type":"VEC3"}}]}}"#,
        len = bin.len(),
        b64 = base64_encode(&bin)
    )
}

/// A 48 × 32 frame of `gltf` from `eye` looking north (or south), lit from the south-east above.
fn frame(gltf: &str, eye: [f64; 3], azimuth: f64) -> Vec<u8> {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(d.path().join("q.gltf"), gltf).unwrap_or_else(|e| panic!("{e}"));
    let sc = load_model(d.path(), "q.gltf");
    let gpu = gpu();
    let gs = GpuScene::upload(&gpu, &sc, 2_451_545.0);
    let mut r = Renderer::new(&gpu, &gs, 1);
    let cam = Camera {
        eye: DVec3::from_array(eye),
        azimuth_deg: azimuth,
        altitude_deg: 0.0,
        fov_deg: 40.0,
        near: 0.3,
        far: 100.0,
    };
    let mut s = base_settings(cam, (48, 32), grey_light([0.4, -0.6, 0.7], 0.8, 0.15, 0.0));
    s.shadows.enabled = false;
    r.render(&gpu, &gs, &sc, &s).unwrap_or_else(|e| panic!("{e}")).image.rgba
}

#[test]
fn a_quad_without_normals_is_shaded_by_its_face_normal() {
    let sc = {
        let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        std::fs::write(d.path().join("q.gltf"), quad_gltf(false, false)).unwrap_or_else(|e| panic!("{e}"));
        load_model(d.path(), "q.gltf")
    };
    // Shared vertices with zero normals, not three of their own a triangle.
    assert_eq!(sc.mesh.vertices.len(), 4);
    assert!(sc.mesh.vertices.iter().all(|v| v.normal == [0.0; 3]));
    let want = frame(&quad_gltf(true, false), [0.0, 0.0, 0.0], 0.0);
    let got = frame(&quad_gltf(false, false), [0.0, 0.0, 0.0], 0.0);
    let centre = (16 * 48 + 24) * 4;
    assert!(want[centre] > 40, "the quad is lit: {:?}", &want[centre..centre + 4]);
    for (k, (a, b)) in want.iter().zip(&got).enumerate() {
        assert!(a.abs_diff(*b) <= 2, "byte {k}: {a} with the normal, {b} derived");
    }
    // Its back, seen from the north (double-sided): lit from its own side as a stored normal is.
    let want = frame(&quad_gltf(true, true), [0.0, 20.0, 0.0], 180.0);
    let got = frame(&quad_gltf(false, true), [0.0, 20.0, 0.0], 180.0);
    for (k, (a, b)) in want.iter().zip(&got).enumerate() {
        assert!(a.abs_diff(*b) <= 2, "back, byte {k}: {a} with the normal, {b} derived");
    }
}
