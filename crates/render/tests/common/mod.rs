//! Helpers shared by the render tests.

use render::camera::Camera;
use render::device::Gpu;
use render::offscreen::{FrameLight, FrameSettings, Image};
use scene::{load_scene, LoadOptions, Scene, SceneSource};
use std::path::PathBuf;

/// The machine's adapter; without one the test fails (it never passes silently).
pub fn gpu() -> Gpu {
    match Gpu::open(None) {
        Ok(g) => g,
        Err(e) => panic!("no graphics adapter for the render tests ({e}); install Mesa (llvmpipe/lavapipe)"),
    }
}

/// Loads a bare OBJ that a test wrote into `dir`.
pub fn load_model(dir: &std::path::Path, name: &str) -> Scene {
    let root = scene::source::SceneRoot::Dir(dir.to_path_buf());
    load_scene(SceneSource::ModelFile(root, name.into()), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// Loads a scene folder of `tests/data`.
#[allow(dead_code)]
pub fn load_data_scene(name: &str) -> Scene {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name);
    let root = scene::source::SceneRoot::Dir(dir);
    load_scene(SceneSource::Folder(root), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// Writes an RGBA image as PNG.
#[allow(dead_code)]
pub fn encode(path: &std::path::Path, img: &Image) {
    let f = std::fs::File::create(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut e = png::Encoder::new(std::io::BufWriter::new(f), img.width, img.height);
    e.set_color(png::ColorType::Rgba);
    e.set_depth(png::BitDepth::Eight);
    let mut w = e.write_header().unwrap_or_else(|e| panic!("{e}"));
    w.write_image_data(&img.rgba).unwrap_or_else(|e| panic!("{e}"));
}

/// The frame the tests start from: `camera`, `size`, `light`, a black background, normal maps
/// and culling on, default shadows, no AOVs, no torch, Stellarium's parallax scale.
#[allow(dead_code)]
pub fn base_settings(camera: Camera, size: (u32, u32), light: FrameLight) -> FrameSettings {
    FrameSettings::new(camera, size, light)
}

/// A white light toward the unit vector `direction` (world) with grey `directional` and
/// `ambient` intensities, no specular or emission, of angular radius `angular_radius` (radians).
#[allow(dead_code)]
pub fn grey_light(direction: [f32; 3], directional: f32, ambient: f32, angular_radius: f32) -> FrameLight {
    FrameLight {
        direction,
        directional: [directional; 3],
        ambient: [ambient; 3],
        ground_albedo: None,
        specular: 0.0,
        emissive: 0.0,
        angular_radius,
    }
}

/// Reads an RGBA PNG.
#[allow(dead_code)]
pub fn decode(path: &std::path::Path) -> Image {
    let f = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut r = png::Decoder::new(std::io::BufReader::new(f)).read_info().unwrap_or_else(|e| panic!("{e}"));
    let mut buf = vec![0; r.output_buffer_size().unwrap_or(0)];
    let info = r.next_frame(&mut buf).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(info.color_type, png::ColorType::Rgba);
    buf.truncate(info.buffer_size());
    Image { width: info.width, height: info.height, rgba: buf }
}

#[allow(dead_code)]
/// Compares with the reference `tests/golden/NAME.png` (SCENERY3D_BLESS=1 writes it); on failure writes the image and a difference image under
/// target/golden-diff/. The tolerance lets rasteriser rounding through (a few levels on edges)
/// but not a moved shadow, a lost texture or a wrong colour space.
pub fn check(name: &str, img: &Image) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let reference = dir.join("tests/golden").join(format!("{name}.png"));
    if std::env::var_os("SCENERY3D_BLESS").is_some() {
        encode(&reference, img);
    }
    let want = decode(&reference);
    assert_eq!((want.width, want.height), (img.width, img.height), "{name}: size");
    let mut bad = 0usize;
    let mut sum = 0u64;
    let mut diff = vec![0u8; img.rgba.len()];
    for (i, (a, b)) in img.rgba.iter().zip(&want.rgba).enumerate() {
        let d = a.abs_diff(*b);
        sum += d as u64;
        diff[i] = if i % 4 == 3 { 255 } else { d.saturating_mul(8) };
    }
    for (pa, pb) in img.rgba.chunks(4).zip(want.rgba.chunks(4)) {
        if pa.iter().zip(pb).take(3).any(|(a, b)| a.abs_diff(*b) > 24) {
            bad += 1;
        }
    }
    let pixels = (img.width * img.height) as usize;
    let mean = sum as f64 / img.rgba.len() as f64;
    if bad * 200 > pixels || mean > 2.0 {
        let out = dir.join("../../target/golden-diff");
        let _ = std::fs::create_dir_all(&out);
        encode(&out.join(format!("{name}.png")), img);
        encode(&out.join(format!("{name}.diff.png")), &Image { width: img.width, height: img.height, rgba: diff });
        panic!("{name}: {bad} of {pixels} pixels differ by more than 24 levels, mean difference {mean:.2}; see target/golden-diff/");
    }
}

/// A grey (albedo 0.3) ground square of `half` metres either side of the origin at z = 0, in a
/// temporary folder that lives as long as the returned guard.
#[allow(dead_code)]
pub fn grey_ground(half: f64) -> (tempfile::TempDir, Scene) {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(d.path().join("g.mtl"), "newmtl grey\nKa 0.3 0.3 0.3\nKd 0.3 0.3 0.3\n")
        .unwrap_or_else(|e| panic!("{e}"));
    let h = half;
    std::fs::write(
        d.path().join("g.obj"),
        format!(
            "mtllib g.mtl\nv -{h} -{h} 0\nv {h} -{h} 0\nv {h} {h} 0\nv -{h} {h} 0\nvn 0 0 1\nusemtl grey\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n"
        ),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let s = load_model(d.path(), "g.obj");
    (d, s)
}

/// Standard base64 (RFC 4648 §4), for the tests' data URIs.
#[allow(dead_code)]
pub fn base64_encode(b: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in b.chunks(3) {
        let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// A 600 m square heightfield of 300 × 300 quads (2 m cells, 180 000 triangles, one material
/// `ground` from `t.mtl`) as OBJ text in the scene frame (x east, y north, z up), with smooth
/// normals from `height(x, y) = (z, ∂z/∂x, ∂z/∂y)`, metres.
fn heightfield_obj(height: impl Fn(f64, f64) -> (f64, f64, f64)) -> String {
    use std::fmt::Write;
    let (n, step) = (300, 2.0);
    let mut s = String::from("mtllib t.mtl\nusemtl ground\n");
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64 * step - 300.0, j as f64 * step - 300.0);
            let (z, dx, dy) = height(x, y);
            let l = (dx * dx + dy * dy + 1.0).sqrt();
            let _ = writeln!(s, "v {x} {y} {z:.4}\nvn {:.5} {:.5} {:.5}", -dx / l, -dy / l, 1.0 / l);
        }
    }
    let r = n + 1;
    for j in 0..n {
        for i in 0..n {
            let a = j * r + i + 1;
            let (b, c, d) = (a + 1, a + r + 1, a + r);
            let _ = writeln!(s, "f {a}//{a} {b}//{b} {c}//{c}\nf {a}//{a} {c}//{c} {d}//{d}");
        }
    }
    s
}

/// [`heightfield_obj`] written with its brownish ground material into a temporary folder and
/// loaded (the folder lives as long as the returned guard).
#[allow(dead_code)]
pub fn heightfield_scene(height: impl Fn(f64, f64) -> (f64, f64, f64)) -> (tempfile::TempDir, Scene) {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(d.path().join("t.mtl"), "newmtl ground\nKa 0.35 0.3 0.2\nKd 0.35 0.3 0.2\n")
        .unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(d.path().join("t.obj"), heightfield_obj(height)).unwrap_or_else(|e| panic!("{e}"));
    let sc = load_model(d.path(), "t.obj");
    assert_eq!(sc.mesh.triangle_count(), 180_000);
    (d, sc)
}
