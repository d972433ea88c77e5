//! Binned SAH construction (Wald 2007, "On fast construction of SAH-based bounding volume
//! hierarchies"; the cost model of MacDonald & Booth 1990).
//!
//! Each node's triangles are sorted by centroid into [`BINS`] equal bins per axis; the split
//! between two bins that minimises
//! `C_trav + C_tri · (A_left · N_left + A_right · N_right) / A_node` (A: surface area) is taken,
//! unless a leaf is cheaper (`C_tri · N`) and small enough ([`MAX_LEAF`]). Where all centroids
//! coincide, or the tree is already [`SAH_DEPTH`] deep (adversarial input), the node is halved
//! at the centroid median instead, which bounds the depth and so the traversal stack. Subtrees
//! of at least [`PAR_MIN`] triangles are built in parallel with `rayon::join` into their own
//! node arrays and appended in depth-first order; binning is parallel for large nodes too.

use super::{Bvh, Node, NodePair};
use crate::aabb::Aabb;
use glam::{Vec3, Vec3A};
use rayon::prelude::*;

/// Centroid bins per axis.
pub(super) const BINS: usize = 16;
/// Most triangles in a leaf.
pub(super) const MAX_LEAF: usize = 8;
/// Depth below which splits are by SAH; deeper nodes are halved at the median.
pub(super) const SAH_DEPTH: u32 = 48;
/// Depth bound: SAH levels plus median halvings of at most 2³² triangles.
pub(super) const MAX_DEPTH: usize = SAH_DEPTH as usize + 33;
/// Subtrees at least this large are built in parallel.
const PAR_MIN: usize = 8 * 1024;
/// Nodes at least this large are binned in parallel.
const PAR_BIN_MIN: usize = 64 * 1024;
/// SAH cost of visiting a node, relative to one triangle test.
const C_TRAV: f32 = 1.0;
/// SAH cost of one triangle test.
const C_TRI: f32 = 1.0;

/// A triangle's reference during the build: its bounds and index.
#[derive(Clone, Copy)]
struct PrimRef {
    min: Vec3A,
    max: Vec3A,
    id: u32,
}

impl PrimRef {
    #[inline]
    fn centroid(&self) -> Vec3A {
        (self.min + self.max) * 0.5
    }
}

#[derive(Clone, Copy)]
struct Bounds {
    min: Vec3A,
    max: Vec3A,
}

impl Bounds {
    const EMPTY: Bounds = Bounds { min: Vec3A::splat(f32::INFINITY), max: Vec3A::splat(f32::NEG_INFINITY) };

    #[inline]
    fn grow(&mut self, min: Vec3A, max: Vec3A) {
        self.min = self.min.min(min);
        self.max = self.max.max(max);
    }

    #[inline]
    fn union(self, o: Bounds) -> Bounds {
        Bounds { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    /// Half the surface area (the SAH only uses ratios); 0 when empty.
    #[inline]
    fn half_area(&self) -> f32 {
        let e = (self.max - self.min).max(Vec3A::ZERO);
        e.x * e.y + e.y * e.z + e.z * e.x
    }
}

/// Bounds of the triangles and of their centroids.
#[derive(Clone, Copy)]
struct NodeBounds {
    tri: Bounds,
    centroid: Bounds,
}

impl NodeBounds {
    const EMPTY: NodeBounds = NodeBounds { tri: Bounds::EMPTY, centroid: Bounds::EMPTY };

    #[inline]
    fn add(&mut self, r: &PrimRef) {
        self.tri.grow(r.min, r.max);
        let c = r.centroid();
        self.centroid.grow(c, c);
    }

    fn union(self, o: NodeBounds) -> NodeBounds {
        NodeBounds { tri: self.tri.union(o.tri), centroid: self.centroid.union(o.centroid) }
    }
}

fn bounds_of(refs: &[PrimRef]) -> NodeBounds {
    let seq = |refs: &[PrimRef]| {
        let mut b = NodeBounds::EMPTY;
        for r in refs {
            b.add(r);
        }
        b
    };
    if refs.len() >= PAR_BIN_MIN {
        refs.par_chunks(PAR_BIN_MIN / 4).map(seq).reduce(|| NodeBounds::EMPTY, NodeBounds::union)
    } else {
        seq(refs)
    }
}

/// The vertex positions of triangle `t`, or `None` when an index is out of range.
#[inline]
pub(super) fn triangle(positions: &[[f32; 3]], indices: &[u32], t: usize) -> Option<[[f32; 3]; 3]> {
    let i = indices.get(3 * t..3 * t + 3)?;
    Some([*positions.get(i[0] as usize)?, *positions.get(i[1] as usize)?, *positions.get(i[2] as usize)?])
}

/// The triangle's reference, or `None` when it is left out (bad index, non-finite, zero area).
fn prim_ref(positions: &[[f32; 3]], indices: &[u32], t: u32) -> Option<PrimRef> {
    let p = triangle(positions, indices, t as usize)?;
    if !p.iter().flatten().all(|c| c.is_finite()) {
        return None;
    }
    let [a, b, c] = p.map(Vec3::from);
    let n = (b - a).cross(c - a);
    if n == Vec3::ZERO || !n.is_finite() {
        return None;
    }
    let (a, b, c) = (Vec3A::from(a), Vec3A::from(b), Vec3A::from(c));
    Some(PrimRef { min: a.min(b).min(c), max: a.max(b).max(c), id: t })
}

pub(super) fn build(positions: &[[f32; 3]], indices: &[u32], keep: impl Fn(u32) -> bool + Sync) -> Bvh {
    let n = (indices.len() / 3).min(u32::MAX as usize) as u32;
    let mut refs: Vec<PrimRef> =
        (0..n).into_par_iter().filter_map(|t| if keep(t) { prim_ref(positions, indices, t) } else { None }).collect();
    if refs.is_empty() {
        return Bvh::default();
    }
    let mut nodes = Vec::with_capacity(refs.len() / 3 + 1);
    // Pair 0 holds the root (both slots: the second is never visited).
    nodes.push(NodePair([EMPTY_NODE; 2]));
    let (root, depth) = build_node(&mut refs, 0, 0, &mut nodes);
    nodes[0] = NodePair([root; 2]);
    let tris: Vec<[[f32; 3]; 3]> =
        refs.par_iter().map(|r| triangle(positions, indices, r.id as usize).unwrap_or_default()).collect();
    let ids: Vec<u32> = refs.iter().map(|r| r.id).collect();
    Bvh { nodes, tris, ids, bounds: Aabb { min: root.min, max: root.max }, depth }
}

const EMPTY_NODE: Node = Node { min: [0.0; 3], offset: 0, max: [0.0; 3], count: 0, axis: 0 };

/// Builds the subtree of `refs` (whose first element is at `offset` in the final triangle
/// order), appending the pairs of its interior nodes' children to `out` depth-first; returns
/// the subtree's root node and its depth in levels.
fn build_node(refs: &mut [PrimRef], offset: u32, depth: u32, out: &mut Vec<NodePair>) -> (Node, u32) {
    let nb = bounds_of(refs);
    let mut node = Node { min: nb.tri.min.into(), offset, max: nb.tri.max.into(), count: refs.len() as u16, axis: 0 };
    let Some((axis, mid)) = split(refs, &nb, depth) else { return (node, 1) };
    let pair = out.len();
    out.push(NodePair([EMPTY_NODE; 2]));
    let (left, right) = refs.split_at_mut(mid);
    let right_offset = offset + mid as u32;
    let ((mut l, dl), (mut r, dr));
    if left.len() + right.len() >= PAR_MIN {
        let sub = |refs: &mut [PrimRef], o: u32| {
            let mut v = Vec::with_capacity(refs.len() / 3);
            let (n, d) = build_node(refs, o, depth + 1, &mut v);
            (n, d, v)
        };
        let ((ln, ld, lv), (rn, rd, rv)) = rayon::join(|| sub(left, offset), || sub(right, right_offset));
        (l, dl) = (ln, ld);
        (r, dr) = (rn, rd);
        shift(&mut l, out.len());
        append(out, lv);
        shift(&mut r, out.len());
        append(out, rv);
    } else {
        (l, dl) = build_node(left, offset, depth + 1, out);
        (r, dr) = build_node(right, right_offset, depth + 1, out);
    }
    out[pair] = NodePair([l, r]);
    node.count = 0;
    node.offset = pair as u32;
    node.axis = axis as u16;
    (node, 1 + dl.max(dr))
}

/// Moves an interior node's child link by `base` pairs.
#[inline]
fn shift(n: &mut Node, base: usize) {
    if n.count == 0 {
        n.offset += base as u32;
    }
}

/// Appends pairs built in their own array, moving their child links.
fn append(out: &mut Vec<NodePair>, sub: Vec<NodePair>) {
    let base = out.len();
    out.extend(sub.into_iter().map(|mut p| {
        p.0.iter_mut().for_each(|n| shift(n, base));
        p
    }));
}

#[derive(Clone, Copy)]
struct Bin {
    b: Bounds,
    n: u32,
}

type Bins = [[Bin; BINS]; 3];
const EMPTY_BINS: Bins = [[Bin { b: Bounds::EMPTY, n: 0 }; BINS]; 3];

/// Maps a centroid to its bin on one axis (the same arithmetic for binning and partition).
#[inline]
fn bin_of(c: f32, cmin: f32, scale: f32) -> usize {
    (((c - cmin) * scale) as usize).min(BINS - 1)
}

/// Decides how to split a node: `None` for a leaf, else the split axis and the number of
/// triangles moved to the front of `refs` (the left child).
fn split(refs: &mut [PrimRef], nb: &NodeBounds, depth: u32) -> Option<(usize, usize)> {
    let n = refs.len();
    if n <= 1 {
        return None;
    }
    let cmin = nb.centroid.min;
    let extent = nb.centroid.max - cmin;
    if depth < SAH_DEPTH && extent.max_element() > 0.0 {
        let scale: [f32; 3] =
            std::array::from_fn(|a| if extent[a] > 0.0 { BINS as f32 * (1.0 - 1e-5) / extent[a] } else { 0.0 });
        let add = |bins: &mut Bins, r: &PrimRef| {
            let c = r.centroid();
            for a in 0..3 {
                let bin = &mut bins[a][bin_of(c[a], cmin[a], scale[a])];
                bin.b.grow(r.min, r.max);
                bin.n += 1;
            }
        };
        let bin_all = |refs: &[PrimRef]| {
            let mut bins = EMPTY_BINS;
            for r in refs {
                add(&mut bins, r);
            }
            bins
        };
        let bins = if n >= PAR_BIN_MIN {
            refs.par_chunks(PAR_BIN_MIN / 4).map(bin_all).reduce(
                || EMPTY_BINS,
                |mut a, b| {
                    for (x, y) in a.iter_mut().flatten().zip(b.iter().flatten()) {
                        x.b = x.b.union(y.b);
                        x.n += y.n;
                    }
                    a
                },
            )
        } else {
            bin_all(refs)
        };
        // The best split over all axes: (cost, axis, first bin on the right).
        let mut best = (f32::INFINITY, 0usize, 0usize);
        for (a, bins) in bins.iter().enumerate() {
            if extent[a] <= 0.0 {
                continue;
            }
            let mut right_cost = [0.0f32; BINS];
            let (mut b, mut k) = (Bounds::EMPTY, 0u32);
            for i in (1..BINS).rev() {
                b = b.union(bins[i].b);
                k += bins[i].n;
                right_cost[i] = if k > 0 { b.half_area() * k as f32 } else { f32::NAN };
            }
            let (mut b, mut k) = (Bounds::EMPTY, 0u32);
            for i in 1..BINS {
                b = b.union(bins[i - 1].b);
                k += bins[i - 1].n;
                let c = b.half_area() * k as f32 + right_cost[i];
                // NaN (an empty side) never compares less.
                if k > 0 && c < best.0 {
                    best = (c, a, i);
                }
            }
        }
        if best.0.is_finite() {
            let cost = C_TRAV + C_TRI * best.0 / nb.tri.half_area().max(f32::MIN_POSITIVE);
            if n <= MAX_LEAF && cost >= C_TRI * n as f32 {
                return None;
            }
            let (a, first_right) = (best.1, best.2);
            let mid = partition(refs, |r| bin_of(r.centroid()[a], cmin[a], scale[a]) < first_right);
            if mid > 0 && mid < n {
                return Some((a, mid));
            }
        }
    }
    if n <= MAX_LEAF {
        return None;
    }
    // Median split on the widest centroid axis.
    let a = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let mid = n / 2;
    refs.select_nth_unstable_by(mid, |p, q| p.centroid()[a].total_cmp(&q.centroid()[a]));
    Some((a, mid))
}

/// Moves the elements for which `left` holds to the front; returns their number.
fn partition(refs: &mut [PrimRef], left: impl Fn(&PrimRef) -> bool) -> usize {
    let (mut i, mut j) = (0, refs.len());
    while i < j {
        if left(&refs[i]) {
            i += 1;
        } else {
            j -= 1;
            refs.swap(i, j);
        }
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every node's box contains its subtree; leaves cover every kept triangle exactly once.
    fn check(b: &Bvh) {
        let mut seen = vec![false; b.tris.len()];
        let mut stack = vec![(b.nodes[0].0[0], 1u32)];
        while let Some((n, d)) = stack.pop() {
            assert!(d <= b.depth && (d as usize) <= MAX_DEPTH);
            let inside = |p: [f32; 3]| (0..3).all(|k| n.min[k] <= p[k] && p[k] <= n.max[k]);
            if n.count > 0 {
                assert!(n.count as usize <= MAX_LEAF);
                let range = n.offset as usize..(n.offset + n.count as u32) as usize;
                for (s, tri) in seen[range.clone()].iter_mut().zip(&b.tris[range]) {
                    assert!(!*s);
                    *s = true;
                    assert!(tri.iter().all(|&p| inside(p)));
                }
            } else {
                for m in b.nodes[n.offset as usize].0 {
                    assert!(inside(m.min) && inside(m.max));
                    stack.push((m, d + 1));
                }
            }
        }
        assert!(seen.iter().all(|&s| s));
    }

    #[test]
    fn structure_of_random_and_degenerate_soups() {
        let mut x: u32 = 12345;
        let mut rnd = move || {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            x as f32 / u32::MAX as f32
        };
        let pts: Vec<[f32; 3]> = (0..30_000).map(|_| [rnd() * 100.0, rnd() * 100.0, rnd() * 10.0]).collect();
        let idx: Vec<u32> = (0..30_000).collect();
        let b = Bvh::build(&pts, &idx);
        assert_eq!(b.triangle_count(), 10_000);
        check(&b);
        // 5000 copies of one triangle: all centroids coincide, median splits.
        let same: Vec<u32> = (0..5000).flat_map(|_| [0, 1, 2]).collect();
        let b = Bvh::build(&pts, &same);
        assert_eq!(b.triangle_count(), 5000);
        check(&b);
        assert!(b.depth() as usize <= MAX_DEPTH);
    }
}
