//! Vertex colours (scene::Scene::vertex_colors) multiply the diffuse colour: a PLY quad with
//! per-vertex colours against the colour worked out by hand (IEC 61966-2-1 decoding), the same
//! quad as an OBJ whose Kd is that colour, and a glTF with COLOR_0. Renders on the machine's
//! adapter (lavapipe in CI).

use glam::DVec3;
use render::camera::Camera;
use render::gpu_scene::GpuScene;
use render::offscreen::Renderer;

mod common;
use common::{base64_encode, base_settings, gpu, grey_light, load_model};

fn srgb_decode(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn srgb_encode(c: f32) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let s = if c <= 0.0031308 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0).round() as u8
}

/// The centre pixel of a 32 × 32 frame looking north at a quad 5 m away, lit from 60° off its
/// normal with light 1.0 and ambient 0.1.
fn centre_pixel(dir: &std::path::Path, name: &str) -> [u8; 3] {
    let sc = load_model(dir, name);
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
    let px = &f.image.rgba[(16 * 32 + 16) * 4..(16 * 32 + 16) * 4 + 3];
    [px[0], px[1], px[2]]
}

#[test]
fn vertex_colours_multiply_the_diffuse_colour() {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let rgb = [200u8, 100, 50];
    // PLY: white material (no Kd in the file), the colour on every vertex.
    let mut ply = String::from(
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\n\
         property uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
    );
    for (x, z) in [(-5, -5), (5, -5), (5, 5), (-5, 5)] {
        ply += &format!("{x} 5 {z} 0 -1 0 {} {} {}\n", rgb[0], rgb[1], rgb[2]);
    }
    ply += "4 0 1 2 3\n";
    std::fs::write(d.path().join("q.ply"), ply).unwrap_or_else(|e| panic!("{e}"));
    let lin = rgb.map(srgb_decode);
    // Ka·ambient + Kd·light·cos 60° with Ka = Kd = white × vertex colour.
    let want = lin.map(|k| srgb_encode(k * 0.1 + k * 0.5));
    let got = centre_pixel(d.path(), "q.ply");
    for ch in 0..3 {
        assert!(got[ch].abs_diff(want[ch]) <= 1, "PLY pixel {got:?}, expected {want:?}");
    }

    // The same quad as OBJ with Kd = Ka = the colour, no vertex colours: the same pixel.
    std::fs::write(
        d.path().join("q.mtl"),
        format!("newmtl m\nKd {} {} {}\nKa {} {} {}\n", lin[0], lin[1], lin[2], lin[0], lin[1], lin[2]),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        d.path().join("q.obj"),
        "mtllib q.mtl\nv -5 5 -5\nv 5 5 -5\nv 5 5 5\nv -5 5 5\nvn 0 -1 0\nusemtl m\nf 1//1 2//1 3//1 4//1\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let obj = centre_pixel(d.path(), "q.obj");
    for ch in 0..3 {
        assert!(obj[ch].abs_diff(got[ch]) <= 1, "OBJ {obj:?} vs PLY {got:?}");
    }
}

#[test]
fn gltf_colour_0_is_linear() {
    // tests/data/models/hierarchy.gltf of the scene crate carries COLOR_0 (1, 0, 0) on one
    // corner; here a whole quad with linear (0.5, 0.25, 0.125) through a data-URI buffer.
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    // glTF: y up, −z north: a quad at z = −5 (5 m north), facing +z (south), in y from −5 to 5.
    let pos: [[f32; 3]; 4] = [[-5.0, -5.0, -5.0], [5.0, -5.0, -5.0], [5.0, 5.0, -5.0], [-5.0, 5.0, -5.0]];
    let col = [[0.5f32, 0.25, 0.125, 1.0]; 4];
    let nrm = [[0.0f32, 0.0, 1.0]; 4];
    let idx: [u16; 6] = [0, 1, 2, 0, 2, 3];
    let mut bin = Vec::new();
    for p in pos.iter().flatten().chain(nrm.iter().flatten()).chain(col.iter().flatten()) {
        bin.extend_from_slice(&p.to_le_bytes());
    }
    for i in idx {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    let b64 = base64_encode(&bin);
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1,"COLOR_0":2}},"indices":3}}]}}],
"buffers":[{{"byteLength":{len},"uri":"data:application/octet-stream;base64,{b64}"}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":48}},
{{"buffer":0,"byteOffset":96,"byteLength":64}},{{"buffer":0,"byteOffset":160,"byteLength":12}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[-5,-5,-5],"max":[5,5,-5]}},
{{"bufferView":1,"componentType":5126,"count":4,"type":"VEC3"}},{{"bufferView":2,"componentType":5126,"count":4,"type":"VEC4"}},
{{"bufferView":3,"componentType":5123,"count":6,"type":"SCALAR"}}]}}"#,
        len = bin.len()
    );
    std::fs::write(d.path().join("q.gltf"), json).unwrap_or_else(|e| panic!("{e}"));
    // The default glTF material has a white base colour, metallic 1, roughness 1 (no highlight).
    let want = [0.5f32, 0.25, 0.125].map(|k| srgb_encode(k * 0.1 + k * 0.5));
    let got = centre_pixel(d.path(), "q.gltf");
    for ch in 0..3 {
        // The colour went through 8-bit sRGB storage: one step of slack more.
        assert!(got[ch].abs_diff(want[ch]) <= 2, "glTF pixel {got:?}, expected {want:?}");
    }
}
