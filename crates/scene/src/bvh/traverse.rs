//! Stack traversal and the ray/triangle test.
//!
//! The triangle test is the watertight one of Woop, Benthin & Wald 2013, "Watertight
//! ray/triangle intersection" (JCGT 2(1)): the vertices are translated to the ray origin,
//! permuted so that the ray's largest direction component is z, and sheared so that the ray
//! becomes the +z axis; the 2D edge functions then decide inside/outside, with a double
//! precision recomputation when one is exactly zero. Unlike Möller–Trumbore, whose edge tests
//! are computed per triangle from different rounded quantities, the edge function of a shared
//! edge is computed from the same two sheared vertices for both triangles, so a ray through an
//! edge or vertex of a closed mesh hits at least one of its triangles: no light leaks through
//! the cracks of a wall made of many triangles, which matters for a shadow reference that is
//! evaluated at millions of points. Both faces are hit (a shadow is cast by either face).
//!
//! Node boxes are tested with slabs against a precomputed inverse direction; the far distance
//! is widened by `1 + 2γ₃` (Ize 2013, "Robust BVH ray traversal", JCGT 2(2)) so that rounding
//! cannot skip a box that the triangle test would hit, and zero direction components are
//! replaced by ±1e-30 so that no `0 · ∞` NaN appears. Both children of an interior node (one
//! cache line) are tested together; the nearer by entry distance is entered first (for
//! children split along an axis this is the one on the side the ray comes from), the other
//! pushed with its entry distance and skipped on popping when the closest hit so far is
//! nearer.

use super::build::MAX_DEPTH;
use super::{Bvh, Node};
use glam::Vec3;

/// What the traversal does after a triangle hit.
pub(super) enum Visit {
    /// Ignore it (a rejected alpha hole) and go on.
    Continue,
    /// Keep looking only for hits nearer than this `t`.
    Shrink(f32),
    /// Stop: the walk returns true.
    Stop,
}

/// A ray prepared for traversal.
pub(super) struct RayPre {
    o: [f32; 3],
    inv: [f32; 3],
    /// Shear constants `d[kx]/d[kz]`, `d[ky]/d[kz]`, `1/d[kz]`.
    s: [f32; 3],
    /// The axis of the largest direction component.
    pub(super) kz: usize,
    /// Whether kx and ky are swapped (the direction is negative along kz), keeping the
    /// winding so that the edge functions' signs agree.
    pub(super) swapped: bool,
}

/// `1 + 2γ₃` with `γₙ = n·u / (1 − n·u)`, `u = 2⁻²⁴` (Ize 2013).
const FAR_WIDEN: f32 = 1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);

impl RayPre {
    /// `None` for a ray that cannot hit anything: non-finite or zero direction, non-finite
    /// origin, NaN bounds or an empty interval.
    pub(super) fn new(origin: Vec3, dir: Vec3, t_min: f32, t_max: f32) -> Option<RayPre> {
        // NaN bounds compare as neither less nor greater.
        let ordered = t_min.partial_cmp(&t_max) == Some(std::cmp::Ordering::Less);
        if !origin.is_finite() || !dir.is_finite() || dir == Vec3::ZERO || !ordered {
            return None;
        }
        let a = dir.abs();
        let kz = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
        let swapped = dir[kz] < 0.0;
        if swapped {
            std::mem::swap(&mut kx, &mut ky);
        }
        let d = dir.to_array();
        let inv = d.map(|c| 1.0 / if c == 0.0 { 1e-30f32.copysign(c) } else { c });
        Some(RayPre { o: origin.to_array(), inv, s: [d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]], kz, swapped })
    }

    /// Slab test: the entry distance of the ray into the box within `[t_min, t_max]`, or
    /// infinity when it misses.
    #[inline(always)]
    fn enter(&self, n: &Node, t_min: f32, t_max: f32) -> f32 {
        let mut near = t_min;
        let mut far = t_max;
        for k in 0..3 {
            let t0 = (n.min[k] - self.o[k]) * self.inv[k];
            let t1 = (n.max[k] - self.o[k]) * self.inv[k];
            let (lo, hi) = if t0 < t1 { (t0, t1) } else { (t1, t0) };
            near = if lo > near { lo } else { near };
            far = if hi < far { hi } else { far };
        }
        // Widened away from the origin whatever the sign of `far` (t_min may be negative).
        if near <= far + far.abs() * (FAR_WIDEN - 1.0) {
            near
        } else {
            f32::INFINITY
        }
    }

    /// The watertight test; `Some((t, u, v))` for a hit with `t_min < t < t_max`, `u`, `v`
    /// the weights of the second and third vertex.
    #[inline(always)]
    fn hit_triangle<const KX: usize, const KY: usize, const KZ: usize>(
        &self,
        p: &[[f32; 3]; 3],
        t_min: f32,
        t_max: f32,
    ) -> Option<(f32, f32, f32)> {
        let o = &self.o;
        let rel = |q: &[f32; 3]| [q[0] - o[0], q[1] - o[1], q[2] - o[2]];
        let (a, b, c) = (rel(&p[0]), rel(&p[1]), rel(&p[2]));
        let [sx, sy, sz] = self.s;
        let (ax, ay) = (a[KX] - sx * a[KZ], a[KY] - sy * a[KZ]);
        let (bx, by) = (b[KX] - sx * b[KZ], b[KY] - sy * b[KZ]);
        let (cx, cy) = (c[KX] - sx * c[KZ], c[KY] - sy * c[KZ]);
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            let d = |p: f32, q: f32, r: f32, s: f32| (p as f64 * q as f64 - r as f64 * s as f64) as f32;
            u = d(cx, by, cy, bx);
            v = d(ax, cy, ay, cx);
            w = d(bx, ay, by, ax);
        }
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let t_scaled = u * (sz * a[KZ]) + v * (sz * b[KZ]) + w * (sz * c[KZ]);
        let inv_det = 1.0 / det;
        let t = t_scaled * inv_det;
        // Written so that NaN fails.
        if t > t_min && t < t_max {
            Some((t, v * inv_det, w * inv_det))
        } else {
            None
        }
    }
}

/// Walks the tree; `visit(slot, t, u, v)` is called for each triangle hit within the current
/// interval. Returns true when a visit said [`Visit::Stop`].
#[inline(always)]
pub(super) fn walk<const KX: usize, const KY: usize, const KZ: usize>(
    bvh: &Bvh,
    r: &RayPre,
    t_min: f32,
    mut t_max: f32,
    mut visit: impl FnMut(usize, f32, f32, f32) -> Visit,
) -> bool {
    let Some(root) = bvh.nodes.first().map(|p| &p.0[0]) else { return false };
    if r.enter(root, t_min, t_max) == f32::INFINITY {
        return false;
    }
    // Pushed nodes with their entry distances.
    let mut stack = [(root, 0.0f32); MAX_DEPTH + 1];
    let mut sp = 0usize;
    let mut n = root;
    loop {
        if n.count == 0 {
            let [a, b] = &bvh.nodes[n.offset as usize].0;
            let (ta, tb) = (r.enter(a, t_min, t_max), r.enter(b, t_min, t_max));
            let ((near, tn), (far, tf)) = if tb < ta { ((b, tb), (a, ta)) } else { ((a, ta), (b, tb)) };
            if tn != f32::INFINITY {
                if tf != f32::INFINITY {
                    stack[sp] = (far, tf);
                    sp += 1;
                }
                n = near;
                continue;
            }
        } else {
            let first = n.offset as usize;
            for (k, tri) in bvh.tris[first..first + n.count as usize].iter().enumerate() {
                if let Some((t, u, v)) = r.hit_triangle::<KX, KY, KZ>(tri, t_min, t_max) {
                    match visit(first + k, t, u, v) {
                        Visit::Continue => {}
                        Visit::Shrink(t) => t_max = t,
                        Visit::Stop => return true,
                    }
                }
            }
        }
        // Pop the next node that still starts before the closest hit.
        loop {
            if sp == 0 {
                return false;
            }
            sp -= 1;
            let (m, t) = stack[sp];
            if t <= t_max {
                n = m;
                break;
            }
        }
    }
}
