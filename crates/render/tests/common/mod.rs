//! Helpers shared by the render tests.

use render::device::Gpu;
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
