//! Helpers shared by the render tests.

use render::camera::Camera;
use render::device::Gpu;
use render::offscreen::{FrameLight, FrameSettings, Image, PARALLAX_SCALE};
use render::shadow::ShadowSettings;
use scene::{load_scene, LoadOptions, Scene, SceneSource};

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
pub fn base_settings(camera: Camera, (width, height): (u32, u32), light: FrameLight) -> FrameSettings {
    FrameSettings {
        camera,
        width,
        height,
        light,
        background: [0.0; 3],
        normal_maps: true,
        culling: true,
        shadows: ShadowSettings::default(),
        aovs: false,
        torch: None,
        parallax_scale: PARALLAX_SCALE,
        sky: false,
        tone_map: false,
    }
}

/// A white light toward the unit vector `direction` (world) with grey `directional` and
/// `ambient` intensities, no specular or emission, of angular radius `angular_radius` (radians).
#[allow(dead_code)]
pub fn grey_light(direction: [f32; 3], directional: f32, ambient: f32, angular_radius: f32) -> FrameLight {
    FrameLight {
        direction,
        directional: [directional; 3],
        ambient: [ambient; 3],
        specular: 0.0,
        emissive: 0.0,
        angular_radius,
    }
}
