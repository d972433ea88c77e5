//! Focusing a shadow map (the thesis' §3.2.3.1, after Wimmer, Scherzer & Purgathofer 2004):
//! the convex body B of the points that can receive a visible shadow — the view frustum slice
//! of a split clipped to the scene's bounding box — is projected into the light's view, and the
//! orthographic shadow projection is cropped to its bounds (the crop matrix F of eq. 3.2).
//! Extruding B toward the light until it leaves the scene's box moves only its near plane in
//! an orthographic light view, so the near plane is taken at the box's side toward the light:
//! casters outside the view still cast into it.
//!
//! Everything is in the world frame (x east, y north, z up, metres), in f64.

use glam::{DMat4, DVec3, DVec4};

/// A convex hexahedron given by its eight corners, indexed by three bits (bit 0: −/+ along the
/// first axis, bit 1: the second, bit 2: the third): an axis-aligned box or a frustum slice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hexahedron {
    /// Corners, world metres.
    pub corners: [DVec3; 8],
}

/// A perspective view: eye (world metres), unit axis, right and up vectors, and the tangents
/// of the half angles across and up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewFrustum {
    /// Eye position.
    pub eye: DVec3,
    /// Unit view direction.
    pub dir: DVec3,
    /// Unit vector to the image's right.
    pub right: DVec3,
    /// Unit vector to the image's top.
    pub up: DVec3,
    /// tan(half the horizontal field of view).
    pub tan_x: f64,
    /// tan(half the vertical field of view).
    pub tan_y: f64,
}

/// The twelve edges of a [`Hexahedron`], as corner pairs.
const EDGES: [(usize, usize); 12] =
    [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)];

impl Hexahedron {
    /// The box `[min, max]`.
    pub fn from_box(min: DVec3, max: DVec3) -> Hexahedron {
        let corners = std::array::from_fn(|i| {
            DVec3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            )
        });
        Hexahedron { corners }
    }

    /// The slice of the perspective frustum `v` between view distances `d0` and `d1` (metres
    /// along its axis).
    pub fn frustum_slice(v: &ViewFrustum, d0: f64, d1: f64) -> Hexahedron {
        let corners = std::array::from_fn(|i| {
            let d = if i & 4 == 0 { d0 } else { d1 };
            let sx = if i & 1 == 0 { -1.0 } else { 1.0 };
            let sy = if i & 2 == 0 { -1.0 } else { 1.0 };
            v.eye + v.dir * d + v.right * (sx * d * v.tan_x) + v.up * (sy * d * v.tan_y)
        });
        Hexahedron { corners }
    }

    fn centroid(&self) -> DVec3 {
        self.corners.iter().copied().sum::<DVec3>() / 8.0
    }

    /// The six face planes as (unit outward normal n, offset w) with n·p + w ≤ 0 inside.
    fn planes(&self) -> Vec<(DVec3, f64)> {
        let c = self.centroid();
        let mut out = Vec::with_capacity(6);
        for axis in 0..3 {
            for side in 0..2 {
                let face: Vec<DVec3> = (0..8).filter(|i| (i >> axis) & 1 == side).map(|i| self.corners[i]).collect();
                // The largest of the normals of the face's corner triples, for degenerate faces.
                let mut n = DVec3::ZERO;
                for a in 0..4 {
                    for b in 0..4 {
                        for d in 0..4 {
                            let m = (face[b] - face[a]).cross(face[d] - face[a]);
                            if m.length_squared() > n.length_squared() {
                                n = m;
                            }
                        }
                    }
                }
                if n.length_squared() == 0.0 {
                    continue;
                }
                let mut n = n.normalize();
                let fc = face.iter().copied().sum::<DVec3>() / 4.0;
                if n.dot(fc - c) < 0.0 {
                    n = -n;
                }
                out.push((n, -n.dot(fc)));
            }
        }
        out
    }

    /// The largest extent of the corners, metres (for tolerances).
    fn scale(&self) -> f64 {
        let c = self.centroid();
        self.corners.iter().map(|p| (*p - c).length()).fold(0.0, f64::max).max(1e-6)
    }
}

/// The corners of the convex intersection of `a` and `b` (world metres): the corners of each
/// inside the other and the points where the edges of each cross the faces of the other. Empty
/// when they do not meet.
pub fn intersection_points(a: &Hexahedron, b: &Hexahedron) -> Vec<DVec3> {
    let (pa, pb) = (a.planes(), b.planes());
    let tol = 1e-9 * a.scale().max(b.scale());
    let inside = |p: DVec3, planes: &[(DVec3, f64)]| planes.iter().all(|(n, w)| n.dot(p) + w <= tol * 1e3);
    let mut pts = Vec::new();
    for (h, other, planes) in [(a, &pb, &pa), (b, &pa, &pb)] {
        for &c in &h.corners {
            if inside(c, other) {
                pts.push(c);
            }
        }
        for (i, j) in EDGES {
            let (p, q) = (h.corners[i], h.corners[j]);
            for (n, w) in other.iter() {
                let (dp, dq) = (n.dot(p) + w, n.dot(q) + w);
                if (dp < 0.0) != (dq < 0.0) && (dp - dq).abs() > 0.0 {
                    let x = p + (q - p) * (dp / (dp - dq));
                    if inside(x, other) && inside(x, planes) {
                        pts.push(x);
                    }
                }
            }
        }
    }
    pts
}

/// An orthonormal light view: `forward` points from the light into the scene (−L).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightBasis {
    /// Image x in the shadow map.
    pub right: DVec3,
    /// Image y in the shadow map.
    pub up: DVec3,
    /// Depth direction (away from the light).
    pub forward: DVec3,
}

impl LightBasis {
    /// The basis for a unit vector `to_light` toward the light (world frame). It depends on the
    /// light direction only, so a moving camera does not rotate the map (no shimmer).
    pub fn new(to_light: DVec3) -> LightBasis {
        let forward = -to_light.normalize_or(DVec3::Z);
        // North as the map's up, unless the light is near the zenith or nadir... then east.
        let helper = if forward.cross(DVec3::Y).length_squared() > 1e-6 { DVec3::Y } else { DVec3::X };
        let right = forward.cross(helper).normalize();
        let up = right.cross(forward);
        LightBasis { right, up, forward }
    }

    /// (x, y, depth) of a world point in the light's view.
    pub fn to_light(&self, p: DVec3) -> DVec3 {
        DVec3::new(p.dot(self.right), p.dot(self.up), p.dot(self.forward))
    }
}

/// The light-space crop of one shadow map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crop {
    /// World → shadow clip matrix: x, y in [−1, 1] across the map, depth in [0, 1] from the
    /// light's near plane (0) to its far plane (1).
    pub matrix: DMat4,
    /// Width of one texel, metres (the larger of the two axes).
    pub texel_m: f64,
    /// Metres of depth per unit of the map's depth.
    pub depth_range_m: f64,
    /// Extents (x0, x1, y0, y1, near, far) in the light basis, metres.
    pub bounds: [f64; 6],
}

/// Rounds an extent up to a step of 2^(1/8) so the texel size stays the same while the camera
/// moves a little, which lets [`crop`] snap the map to whole texels.
fn quantize_extent(e: f64) -> f64 {
    let e = e.max(1e-3);
    2f64.powf((e.log2() * 8.0).ceil() / 8.0)
}

/// The crop of a `size`² map looking along `basis.forward` that covers the receivers
/// `receivers` (world points) and every caster of `scene_box` between them and the light.
/// With `snap`, the extents are quantised and the origin moved to whole texels, so a moving
/// camera does not make shadow edges shimmer. `None` for no receivers.
pub fn crop(basis: &LightBasis, receivers: &[DVec3], scene_box: &Hexahedron, size: u32, snap: bool) -> Option<Crop> {
    if receivers.is_empty() {
        return None;
    }
    let mut b = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
    for p in receivers {
        let q = basis.to_light(*p);
        b[0] = b[0].min(q.x);
        b[1] = b[1].max(q.x);
        b[2] = b[2].min(q.y);
        b[3] = b[3].max(q.y);
        b[5] = b[5].max(q.z);
    }
    // Extrusion toward the light: the near plane at the scene box's side toward the light.
    for c in &scene_box.corners {
        b[4] = b[4].min(basis.to_light(*c).z);
    }
    let depth_pad = 1e-3 * (b[5] - b[4]).abs().max(1.0);
    b[4] = b[4].min(b[5]) - depth_pad;
    b[5] += depth_pad;
    let size = size.max(1) as f64;
    for axis in 0..2 {
        let (lo, hi) = (b[2 * axis], b[2 * axis + 1]);
        let ext = (hi - lo).max(1e-3);
        if snap {
            let q = quantize_extent(ext * (1.0 + 2.0 / size));
            let texel = q / size;
            let lo_s = (lo / texel).floor() * texel;
            b[2 * axis] = lo_s;
            b[2 * axis + 1] = lo_s + q;
        } else {
            let pad = ext / size;
            b[2 * axis] = lo - pad;
            b[2 * axis + 1] = hi + pad;
        }
    }
    let (x0, x1, y0, y1, n, f) = (b[0], b[1], b[2], b[3], b[4], b[5]);
    let view = DMat4::from_cols(
        DVec4::new(basis.right.x, basis.up.x, basis.forward.x, 0.0),
        DVec4::new(basis.right.y, basis.up.y, basis.forward.y, 0.0),
        DVec4::new(basis.right.z, basis.up.z, basis.forward.z, 0.0),
        DVec4::new(0.0, 0.0, 0.0, 1.0),
    );
    // Orthographic projection of the light-space box onto [−1, 1]² × [0, 1].
    let proj = DMat4::from_cols(
        DVec4::new(2.0 / (x1 - x0), 0.0, 0.0, 0.0),
        DVec4::new(0.0, 2.0 / (y1 - y0), 0.0, 0.0),
        DVec4::new(0.0, 0.0, 1.0 / (f - n), 0.0),
        DVec4::new(-(x1 + x0) / (x1 - x0), -(y1 + y0) / (y1 - y0), -n / (f - n), 1.0),
    );
    Some(Crop {
        matrix: proj * view,
        texel_m: ((x1 - x0) / size).max((y1 - y0) / size),
        depth_range_m: f - n,
        bounds: b,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frustum_inside_a_box_is_itself() {
        let f = Hexahedron::frustum_slice(
            &ViewFrustum { eye: DVec3::ZERO, dir: DVec3::X, right: -DVec3::Y, up: DVec3::Z, tan_x: 0.5, tan_y: 0.5 },
            1.0,
            2.0,
        );
        let b = Hexahedron::from_box(DVec3::splat(-10.0), DVec3::splat(10.0));
        let pts = intersection_points(&f, &b);
        assert_eq!(pts.len(), 8, "{pts:?}");
    }

    #[test]
    fn clipping_a_frustum_by_a_flat_box() {
        // Looking north along the ground at eye height 1.6 m: the slice 0…100 m of a 90° frustum
        // cut by a box 2 m thick around the ground; worked by hand: no point is above z = 1,
        // and the far corners on the ground reach y = 100.
        let f = Hexahedron::frustum_slice(
            &ViewFrustum {
                eye: DVec3::new(0.0, 0.0, 1.6),
                dir: DVec3::Y,
                right: DVec3::X,
                up: DVec3::Z,
                tan_x: 1.0,
                tan_y: 1.0,
            },
            0.5,
            100.0,
        );
        let b = Hexahedron::from_box(DVec3::new(-500.0, -500.0, -1.0), DVec3::new(500.0, 500.0, 1.0));
        let pts = intersection_points(&f, &b);
        assert!(!pts.is_empty());
        let zmax = pts.iter().map(|p| p.z).fold(f64::MIN, f64::max);
        let ymax = pts.iter().map(|p| p.y).fold(f64::MIN, f64::max);
        assert!((zmax - 1.0).abs() < 1e-9, "{zmax}");
        assert!((ymax - 100.0).abs() < 1e-9, "{ymax}");
        // Disjoint: looking up into the sky above the box.
        let sky = Hexahedron::frustum_slice(
            &ViewFrustum {
                eye: DVec3::new(0.0, 0.0, 5.0),
                dir: DVec3::Z,
                right: DVec3::X,
                up: DVec3::Y,
                tan_x: 0.5,
                tan_y: 0.5,
            },
            1.0,
            50.0,
        );
        assert!(intersection_points(&sky, &b).is_empty());
    }

    #[test]
    fn crop_covers_receivers_and_casters_toward_the_light() {
        let basis = LightBasis::new(DVec3::new(0.0, -0.6, 0.8));
        let scene = Hexahedron::from_box(DVec3::new(-50.0, -50.0, 0.0), DVec3::new(50.0, 50.0, 20.0));
        let receivers = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 0.0)];
        for snap in [false, true] {
            let c = crop(&basis, &receivers, &scene, 1024, snap).unwrap_or_else(|| panic!("no crop"));
            for r in receivers {
                let p = c.matrix * r.extend(1.0);
                assert!(p.x.abs() <= 1.0 && p.y.abs() <= 1.0 && (0.0..=1.0).contains(&p.z), "{p:?}");
            }
            // The top corner of the box toward the light is in front of the receivers.
            let top = c.matrix * DVec4::new(0.0, -50.0, 20.0, 1.0);
            assert!(top.z >= 0.0 && top.z < (c.matrix * receivers[0].extend(1.0)).z);
            assert!(c.texel_m < 3.5 / 1024.0 * 1.2, "{}", c.texel_m);
        }
    }

    #[test]
    fn snapping_keeps_texels_on_a_fixed_grid() {
        let basis = LightBasis::new(DVec3::new(0.3, -0.5, 0.8).normalize());
        let scene = Hexahedron::from_box(DVec3::splat(-100.0), DVec3::splat(100.0));
        let a = [DVec3::new(0.0, 0.0, 0.0), DVec3::new(10.0, 10.0, 0.0)];
        let b = [DVec3::new(0.013, 0.0, 0.0), DVec3::new(10.013, 10.0, 0.0)];
        let ca = crop(&basis, &a, &scene, 2048, true).unwrap_or_else(|| panic!());
        let cb = crop(&basis, &b, &scene, 2048, true).unwrap_or_else(|| panic!());
        assert_eq!(ca.texel_m, cb.texel_m);
        let texel_x = (ca.bounds[1] - ca.bounds[0]) / 2048.0;
        assert_eq!(texel_x, (cb.bounds[1] - cb.bounds[0]) / 2048.0);
        let shift = (cb.bounds[0] - ca.bounds[0]) / texel_x;
        assert!((shift - shift.round()).abs() < 1e-6, "{shift}");
    }

    #[test]
    fn light_at_the_zenith_has_a_basis() {
        let b = LightBasis::new(DVec3::Z);
        assert!((b.forward + DVec3::Z).length() < 1e-12);
        assert!(b.right.is_finite() && (b.right.length() - 1.0).abs() < 1e-12);
    }
}
