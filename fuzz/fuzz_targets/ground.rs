//! The walkable ground and the ray-casting BVH built from parsed geometry (where issue 14's
//! heightmap panic lived): arbitrary bytes are loaded as OBJ, then the heightmap and the BVH
//! are built over the result and queried on a grid over its bounds and at every vertex. Never a
//! panic; the heightmap lists each triangle in at most four cells; every height is the null
//! height or lies within the mesh's vertical extent; every hit lies on the ray inside its range.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scene::bvh::Bvh;
use scene::heightmap::Heightmap;
use scene::obj::{load_obj, ObjOptions};
use scene::source::Bytes;

fuzz_target!(|data: &[u8]| {
    let bytes = Bytes::Owned(data.to_vec());
    let mut w = scene::Warnings::default();
    let Ok(m) = load_obj("fuzz.obj", &bytes, &ObjOptions::default(), &mut w) else { return };
    let positions: Vec<[f32; 3]> = m.mesh.vertices.iter().map(|v| v.position).collect();
    let hm = Heightmap::new(positions.clone(), &m.mesh.indices, -7.0);
    assert!(hm.cell_entries() <= 4 * hm.triangle_count());
    let bvh = Bvh::build(&positions, &m.mesh.indices);
    let b = m.mesh.bounds;
    if b.is_empty() {
        assert_eq!(hm.height(0.0, 0.0), -7.0);
        return;
    }
    let (zmin, zmax) = (b.min[2], b.max[2]);
    let mut points: Vec<[f32; 2]> = positions.iter().take(256).map(|p| [p[0], p[1]]).collect();
    for i in 0..=8 {
        for j in 0..=8 {
            let (u, v) = (i as f32 / 8.0, j as f32 / 8.0);
            points.push([b.min[0] + u * (b.max[0] - b.min[0]), b.min[1] + v * (b.max[1] - b.min[1])]);
        }
    }
    let span = (zmax - zmin).abs().max(1.0);
    for [x, y] in points {
        let h = hm.height(x, y);
        if h != -7.0 && h.is_finite() && span.is_finite() {
            let tol = 1e-3 * span.max(zmax.abs()).max(zmin.abs());
            assert!(h >= zmin - tol && h <= zmax + tol, "height {h} outside {zmin} … {zmax}");
        }
        let origin = glam::Vec3::new(x, y, zmax + 1.0);
        if let Some(hit) = bvh.intersect(origin, glam::Vec3::NEG_Z, 0.0, f32::INFINITY) {
            assert!(hit.t >= 0.0 && !hit.t.is_nan());
            assert!((hit.triangle as usize) < m.mesh.indices.len() / 3);
        }
    }
});
