//! The fuzz targets' seed corpora (fuzz/corpus/<target>/seed-*, made by fuzz/make_corpus.sh)
//! run through the same checks as the targets in fuzz/fuzz_targets, so that `cargo test` covers
//! them without cargo-fuzz: no panic, indices in range, the heightmap bounded, hits on the ray.

use scene::bvh::Bvh;
use scene::heightmap::Heightmap;
use scene::ini::Ini;
use scene::material::{LoadedMaps, Material};
use scene::obj::{load_obj, ObjOptions};
use scene::source::Bytes;
use scene::Warnings;
use std::path::PathBuf;

fn seeds(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus").join(target);
    let rd = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let mut v: Vec<(String, Vec<u8>)> = rd
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("seed-")))
        .map(|p| {
            let b = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (p.display().to_string(), b)
        })
        .collect();
    v.sort();
    assert!(v.len() >= 5, "{target}: only {} seeds in {}", v.len(), dir.display());
    v
}

#[test]
fn obj_seeds() {
    for (name, data) in seeds("obj") {
        let (chunk, body) = match data.split_first() {
            Some((c, rest)) => (1 + (*c as usize) * 4, rest),
            None => (0, &data[..]),
        };
        let opts = ObjOptions { chunk_bytes: chunk, ..Default::default() };
        let mut w = Warnings::default();
        if let Ok(m) = load_obj("fuzz.obj", &Bytes::Owned(body.to_vec()), &opts, &mut w) {
            let n = m.mesh.vertices.len() as u32;
            assert!(m.mesh.indices.iter().all(|&i| i < n), "{name}");
            assert_eq!(m.mesh.indices.len() % 3, 0, "{name}");
        }
    }
}

#[test]
fn ground_seeds() {
    let mut loaded = 0;
    for (name, data) in seeds("ground") {
        let mut w = Warnings::default();
        let Ok(m) = load_obj("fuzz.obj", &Bytes::Owned(data), &ObjOptions::default(), &mut w) else { continue };
        loaded += 1;
        let positions: Vec<[f32; 3]> = m.mesh.vertices.iter().map(|v| v.position).collect();
        let hm = Heightmap::new(positions.clone(), &m.mesh.indices, -7.0);
        assert!(hm.cell_entries() <= 4 * hm.triangle_count(), "{name}");
        let bvh = Bvh::build(&positions, &m.mesh.indices);
        let b = m.mesh.bounds;
        if b.is_empty() {
            continue;
        }
        for p in positions.iter().take(64) {
            let h = hm.height(p[0], p[1]);
            assert!(h == -7.0 || (h >= b.min[2] - 1e-3 && h <= b.max[2] + 1e-3), "{name}: {h}");
            let o = glam::Vec3::new(p[0], p[1], b.max[2] + 1.0);
            if let Some(hit) = bvh.intersect(o, glam::Vec3::NEG_Z, 0.0, f32::INFINITY) {
                assert!(hit.t >= 0.0, "{name}");
            }
        }
    }
    assert!(loaded >= 5, "{loaded}");
}

#[test]
fn mtl_and_ini_seeds() {
    for (_, data) in seeds("mtl") {
        let mut w = Warnings::default();
        for def in scene::mtl::parse_mtl("fuzz.mtl", &data, &mut w) {
            let (m, _) = Material::fix_up(&def, LoadedMaps::default(), 0.5);
            assert!((0.0..=1.0).contains(&m.d));
        }
    }
    for (_, data) in seeds("ini") {
        let mut w = Warnings::default();
        let ini = Ini::parse("fuzz.ini", &data, &mut w);
        if let Ok(info) = scene::scene_info::SceneInfo::from_ini(&ini, &mut w) {
            assert!(info.grid_frame().convergence_rad.is_finite());
        }
        let _ = scene::viewpoints::parse_viewpoints(&ini, &mut w);
    }
}

/// The glTF and PLY seeds, and for each a few dozen truncations and byte flips (a cheap,
/// deterministic mutation pass): a model or an error, never a panic, and the model's invariants
/// (`FormatModel::check`) hold.
#[test]
fn gltf_and_ply_seeds_and_mutations() {
    use scene::coords::ModelTransform;
    use scene::gltf_model::{load_gltf, GltfOptions};
    use scene::ply::{load_ply, PlyOptions};
    use scene::source::{ReadLimits, Resolver, SceneRoot};
    let resolver = Resolver::new(SceneRoot::Dir("/nonexistent-scenery3d-fuzz".into()));
    let gopts = GltfOptions {
        transform: ModelTransform::identity(),
        generate_normals: false,
        read_limits: ReadLimits::default(),
    };
    let popts = PlyOptions { transform: ModelTransform::identity(), generate_normals: false };
    for target in ["gltf", "ply"] {
        let mut loaded = 0;
        for (name, data) in seeds(target) {
            let mut variants = vec![data.clone()];
            let step = (data.len() / 32).max(1);
            for cut in (0..data.len()).step_by(step) {
                variants.push(data[..cut].to_vec());
                let mut flipped = data.clone();
                flipped[cut] ^= 0xA5;
                variants.push(flipped);
            }
            for (k, v) in variants.iter().enumerate() {
                let mut w = Warnings::default();
                let r = if target == "gltf" {
                    load_gltf("fuzz.glb", v, &resolver, "", &gopts, &mut w)
                } else {
                    load_ply("fuzz.ply", v, &resolver, "", &popts, &mut w)
                };
                if let Ok(m) = r {
                    loaded += 1;
                    if let Err(e) = m.check() {
                        panic!("{name} variant {k}: {e}");
                    }
                }
            }
        }
        assert!(loaded >= 5, "{target}: {loaded}");
    }
}
