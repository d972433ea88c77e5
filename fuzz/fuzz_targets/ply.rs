//! The PLY loader on arbitrary bytes: it must return a model or an error, never panic, and the
//! model must keep its invariants (scene::model_file::FormatModel::check).
#![no_main]

use libfuzzer_sys::fuzz_target;
use scene::coords::ModelTransform;
use scene::ply::{load_ply, PlyOptions};
use scene::source::{Resolver, SceneRoot};

fuzz_target!(|data: &[u8]| {
    let resolver = Resolver::new(SceneRoot::Dir("/nonexistent-scenery3d-fuzz".into()));
    let opts = PlyOptions { transform: ModelTransform::identity(), generate_normals: false };
    let mut w = scene::Warnings::default();
    if let Ok(m) = load_ply("fuzz.ply", data, &resolver, "", &opts, &mut w) {
        if let Err(e) = m.check() {
            panic!("{e}");
        }
    }
});
