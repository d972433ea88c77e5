//! A bounding volume hierarchy over a triangle soup for exact CPU ray casting: closest hit,
//! any hit ("is this segment blocked?") and any hit a caller accepts (alpha holes).
//!
//! It is the reference the GPU shadow maps are measured against, so it answers on the exact
//! triangles, both faces, with a watertight triangle test:
//!
//! - construction: binned surface area heuristic (SAH; MacDonald & Booth 1990, "Heuristics for
//!   ray tracing using space subdivision") with 16 centroid bins per axis as in Wald 2007, "On
//!   fast construction of SAH-based bounding volume hierarchies", top levels in parallel with
//!   `rayon::join` ([`build`]);
//! - layout: one flat array of 32-byte nodes, siblings side by side in one 64-byte cache line
//!   (an interior node stores the index of its children's pair), pairs in depth-first order;
//!   leaves of at most 8 triangles whose vertices are copied, in leaf order, into one compact
//!   array;
//! - traversal: a stack; at an interior node both children's boxes are tested (slabs against
//!   a precomputed inverse direction, widened as Ize 2013, "Robust BVH ray traversal",
//!   prescribes so that no box a triangle touches is skipped), the nearer entered first and
//!   the other pushed with its entry distance, so that closest-hit rays skip what lies beyond
//!   the best hit so far ([`traverse`]);
//! - triangle test: Woop, Benthin & Wald 2013, "Watertight ray/triangle intersection"
//!   ([`traverse`] says why).
//!
//! Units are those of the positions (scenery3d: world frame, x = East, y = North, z = Up,
//! metres); a ray's parameter `t` is in units of its direction's length (metres for a unit
//! direction).

mod build;
mod traverse;

use crate::aabb::Aabb;
use crate::mesh::Mesh;
use glam::Vec3;
use traverse::{RayPre, Visit};

/// The closest intersection of a ray with a triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit: the point is `origin + t · dir` (units of `dir`'s length).
    pub t: f32,
    /// The triangle: index into the triangle list the BVH was built from (its vertices are
    /// `indices[3·triangle .. 3·triangle + 3]`).
    pub triangle: u32,
    /// Barycentric weight of the triangle's second vertex (`indices[3·triangle + 1]`).
    pub u: f32,
    /// Barycentric weight of the triangle's third vertex (`indices[3·triangle + 2]`); the
    /// first vertex has `1 − u − v`.
    pub v: f32,
}

/// One 32-byte node of the flattened tree. Interior: `count == 0`, its two children are the
/// pair [`Bvh::nodes`]`[offset]`, `axis` is the split axis (0 = x, 1 = y, 2 = z). Leaf: `count`
/// triangles from `offset` in [`Bvh::tris`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C)]
pub(crate) struct Node {
    pub(crate) min: [f32; 3],
    pub(crate) offset: u32,
    pub(crate) max: [f32; 3],
    pub(crate) count: u16,
    pub(crate) axis: u16,
}

/// Two sibling nodes in one 64-byte cache line: the traversal tests both boxes at once.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct NodePair(pub(crate) [Node; 2]);

const _: () = assert!(std::mem::size_of::<Node>() == 32 && std::mem::size_of::<NodePair>() == 64);

/// A BVH over triangles (see the module documentation for the algorithms and the frame).
#[derive(Debug, Clone, Default)]
pub struct Bvh {
    /// Sibling pairs; pair 0 holds the root (twice), the rest in depth-first order.
    nodes: Vec<NodePair>,
    /// Vertex positions of the kept triangles in leaf order.
    tris: Vec<[[f32; 3]; 3]>,
    /// For each entry of `tris`, its index in the input triangle list.
    ids: Vec<u32>,
    bounds: Aabb,
    depth: u32,
}

impl Bvh {
    /// Builds a BVH over the triangle list `indices` (triples into `positions`, any frame and
    /// unit; scenery3d: world metres). Triangles with an index past `positions`, a non-finite
    /// coordinate or zero area are left out; nothing panics. Built in parallel (rayon).
    pub fn build(positions: &[[f32; 3]], indices: &[u32]) -> Bvh {
        build::build(positions, indices, |_| true)
    }

    /// As [`Bvh::build`], keeping only the triangles `t` (index into the triangle list) for
    /// which `keep(t)` is true, e.g. those whose material casts shadows. [`Hit::triangle`]
    /// still indexes the full list.
    pub fn build_filtered(positions: &[[f32; 3]], indices: &[u32], keep: impl Fn(u32) -> bool + Sync) -> Bvh {
        build::build(positions, indices, keep)
    }

    /// A BVH over all triangles of a mesh (world frame, metres).
    pub fn from_mesh(mesh: &Mesh) -> Bvh {
        let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position).collect();
        Bvh::build(&positions, &mesh.indices)
    }

    /// True when no triangle was kept: every ray misses.
    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    /// Number of triangles kept.
    pub fn triangle_count(&self) -> usize {
        self.tris.len()
    }

    /// Number of nodes (interior and leaves).
    pub fn node_count(&self) -> usize {
        (2 * self.nodes.len()).saturating_sub(1)
    }

    /// Number of node levels (1 for a single leaf, 0 when empty).
    pub fn depth(&self) -> u32 {
        self.depth
    }

    /// Bounds of the kept triangles (units of the positions); empty when no triangle was kept.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Bytes held by the nodes and the triangle arrays.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<NodePair>() + self.tris.len() * (36 + 4)
    }

    /// The closest hit with `t_min < t < t_max` of the ray `origin + t · dir` (`dir` need not
    /// be unit; `t` is in units of its length), front or back face. `None` when there is none,
    /// or when the ray is invalid: a zero-length or non-finite `dir`, a non-finite origin, a NaN
    /// bound or `t_max ≤ t_min`.
    pub fn intersect(&self, origin: Vec3, dir: Vec3, t_min: f32, t_max: f32) -> Option<Hit> {
        let r = RayPre::new(origin, dir, t_min, t_max)?;
        if self.nodes.is_empty() {
            return None;
        }
        let mut best: Option<(usize, f32, f32, f32)> = None;
        self.walk(&r, t_min, t_max, |slot, t, u, v| {
            best = Some((slot, t, u, v));
            Visit::Shrink(t)
        });
        best.map(|(slot, t, u, v)| Hit { t, triangle: self.ids[slot], u, v })
    }

    /// True when some triangle (either face) is hit with `t_min < t < t_max`: the shadow-ray
    /// query, ending at the first hit found. `false` for an invalid ray (as [`Bvh::intersect`]).
    pub fn occluded(&self, origin: Vec3, dir: Vec3, t_min: f32, t_max: f32) -> bool {
        let Some(r) = RayPre::new(origin, dir, t_min, t_max) else { return false };
        !self.nodes.is_empty() && self.walk(&r, t_min, t_max, |_, _, _, _| Visit::Stop)
    }

    /// True when some hit with `t_min < t < t_max` is accepted by `accept(triangle, u, v)`
    /// (arguments as in [`Hit`]); hits are offered in no particular order and the walk ends at
    /// the first accepted one. Used for alpha-tested materials, whose texture holes let light
    /// through. `false` for an invalid ray.
    pub fn occluded_by(
        &self,
        origin: Vec3,
        dir: Vec3,
        t_min: f32,
        t_max: f32,
        mut accept: impl FnMut(u32, f32, f32) -> bool,
    ) -> bool {
        let Some(r) = RayPre::new(origin, dir, t_min, t_max) else { return false };
        !self.nodes.is_empty()
            && self.walk(
                &r,
                t_min,
                t_max,
                |slot, _, u, v| {
                    if accept(self.ids[slot], u, v) {
                        Visit::Stop
                    } else {
                        Visit::Continue
                    }
                },
            )
    }

    /// Runs the traversal specialised for the ray's axis permutation (the watertight test
    /// indexes coordinates by it; constants let the compiler drop the indexing).
    #[inline]
    fn walk(&self, r: &RayPre, t_min: f32, t_max: f32, visit: impl FnMut(usize, f32, f32, f32) -> Visit) -> bool {
        match (r.kz, r.swapped) {
            (0, false) => traverse::walk::<1, 2, 0>(self, r, t_min, t_max, visit),
            (0, true) => traverse::walk::<2, 1, 0>(self, r, t_min, t_max, visit),
            (1, false) => traverse::walk::<2, 0, 1>(self, r, t_min, t_max, visit),
            (1, true) => traverse::walk::<0, 2, 1>(self, r, t_min, t_max, visit),
            (_, false) => traverse::walk::<0, 1, 2>(self, r, t_min, t_max, visit),
            (_, true) => traverse::walk::<1, 0, 2>(self, r, t_min, t_max, visit),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad_at_z1() -> (Vec<[f32; 3]>, Vec<u32>) {
        (vec![[-0.5, -0.5, 1.0], [0.5, -0.5, 1.0], [0.5, 0.5, 1.0], [-0.5, 0.5, 1.0]], vec![0, 1, 2, 0, 2, 3])
    }

    #[test]
    fn node_layout_and_single_leaf() {
        let (p, i) = quad_at_z1();
        let b = Bvh::build(&p, &i);
        assert_eq!((b.node_count(), b.triangle_count(), b.depth()), (1, 2, 1));
        assert_eq!(b.bounds(), Aabb { min: [-0.5, -0.5, 1.0], max: [0.5, 0.5, 1.0] });
    }

    #[test]
    fn barycentrics_name_the_second_and_third_vertex() {
        let (p, i) = quad_at_z1();
        // Straight down onto (0.3, -0.2): in triangle 0 (v0 (-.5,-.5), v1 (.5,-.5), v2 (.5,.5)).
        let h = Bvh::build(&p, &i).intersect(Vec3::new(0.3, -0.2, 3.0), Vec3::NEG_Z, 0.0, f32::INFINITY).unwrap();
        assert_eq!(h.triangle, 0);
        assert!((h.t - 2.0).abs() < 1e-6);
        // p = v0 + u (v1 − v0) + v (v2 − v0): x = −.5 + u + v = .3, y = −.5 + v = −.2.
        assert!((h.v - 0.3).abs() < 1e-6 && (h.u - 0.5).abs() < 1e-6, "{h:?}");
    }
}
