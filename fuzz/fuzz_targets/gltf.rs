//! The glTF/GLB loader on arbitrary bytes: it must return a model or an error, never panic, and
//! the model must keep its invariants (scene::model_file::FormatModel::check). External buffers
//! and images are looked up in a folder that does not exist (so they are missing).
#![no_main]

use libfuzzer_sys::fuzz_target;
use scene::coords::ModelTransform;
use scene::gltf_model::{load_gltf, GltfOptions};
use scene::source::{ReadLimits, Resolver, SceneRoot};

fuzz_target!(|data: &[u8]| {
    let resolver = Resolver::new(SceneRoot::Dir("/nonexistent-scenery3d-fuzz".into()));
    let opts = GltfOptions {
        transform: ModelTransform::identity(),
        generate_normals: false,
        read_limits: ReadLimits::default(),
    };
    let mut w = scene::Warnings::default();
    if let Ok(m) = load_gltf("fuzz.glb", data, &resolver, "", &opts, &mut w) {
        if let Err(e) = m.check() {
            panic!("{e}");
        }
    }
});
