//! Frustum culling of bounding boxes (the thesis' `Frustum` and `Plane`): the planes of a
//! world → clip matrix and the box-outside-plane test, for the camera and for the light volumes
//! of the shadow splits.

use glam::{Mat4, Vec4};

/// The six planes (a, b, c, d with a·x + b·y + c·z + d ≥ 0 inside) of a clip space with depth
/// in [0, 1], from its world → clip matrix (Gribb & Hartmann 2001). Reversed depth gives the
/// same two depth planes.
pub fn frustum_planes(m: &Mat4) -> [Vec4; 6] {
    let r = [m.row(0), m.row(1), m.row(2), m.row(3)];
    [r[3] + r[0], r[3] - r[0], r[3] + r[1], r[3] - r[1], r[2], r[3] - r[2]]
}

/// True when the box `[min, max]` (world metres) lies entirely outside one of the planes.
pub fn outside(planes: &[Vec4; 6], min: [f32; 3], max: [f32; 3]) -> bool {
    planes.iter().any(|p| {
        // The box corner farthest along the plane normal.
        let x = if p.x >= 0.0 { max[0] } else { min[0] };
        let y = if p.y >= 0.0 { max[1] } else { min[1] };
        let z = if p.z >= 0.0 { max[2] } else { min[2] };
        p.x * x + p.y * y + p.z * z + p.w < 0.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;
    use glam::{DVec3, Vec3};
    use scene::aabb::Aabb;
    use scene::cluster::cluster_mesh;
    use scene::mesh::{Mesh, MeshGroup, Vertex};

    /// A 96 × 96 m grid of 1 m quads over hills, as one group of scrambled triangles.
    fn hills() -> Mesh {
        let n = 96u32;
        let mut m = Mesh::default();
        for j in 0..=n {
            for i in 0..=n {
                let (x, y) = (i as f32 - 48.0, j as f32 - 48.0);
                m.vertices
                    .push(Vertex { position: [x, y, 4.0 * (x * 0.1).sin() * (y * 0.13).cos()], ..Default::default() });
            }
        }
        let mut tris = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let a = j * (n + 1) + i;
                tris.push([a, a + 1, a + n + 2]);
                tris.push([a, a + n + 2, a + n + 1]);
            }
        }
        let t = tris.len();
        for k in 0..t {
            m.indices.extend_from_slice(&tris[(k * 7) % t]);
        }
        m.groups.push(MeshGroup { object: 0, material: 0, first_index: 0, triangles: t as u32, bounds: Aabb::EMPTY });
        m
    }

    /// True when a point of triangle `t` (its corners, edge midpoints, centroid and a grid of
    /// barycentric samples) lands inside the clip volume of `vp` (−w ≤ x, y ≤ w, 0 ≤ z ≤ w).
    fn triangle_seen(vp: &Mat4, t: [Vec3; 3]) -> bool {
        let steps = 8;
        (0..=steps).any(|i| {
            (0..=steps - i).any(|j| {
                let (a, b) = (i as f32 / steps as f32, j as f32 / steps as f32);
                let p = t[0] * (1.0 - a - b) + t[1] * a + t[2] * b;
                let c = *vp * p.extend(1.0);
                c.w > 0.0 && c.x.abs() <= c.w && c.y.abs() <= c.w && c.z >= 0.0 && c.z <= c.w
            })
        })
    }

    #[test]
    fn culling_keeps_every_cluster_with_a_triangle_in_view() {
        let m = hills();
        let c = cluster_mesh(&m, 500);
        assert!(c.clusters.len() > 30);
        let mut culled = 0;
        let mut checked = 0;
        // Views from the middle and from outside, in several directions, narrow and wide.
        for (eye, az, alt, fov) in [
            ([0.0, 0.0, 2.0], 0.0, -10.0, 60.0),
            ([0.0, 0.0, 2.0], 135.0, 0.0, 30.0),
            ([-80.0, -10.0, 20.0], 80.0, -15.0, 40.0),
            ([30.0, 60.0, 5.0], 200.0, -5.0, 90.0),
            ([0.0, 0.0, 120.0], 10.0, -89.0, 20.0),
        ] {
            let cam = Camera {
                eye: DVec3::from_array(eye),
                azimuth_deg: az,
                altitude_deg: alt,
                fov_deg: fov,
                near: 0.3,
                far: 500.0,
            };
            let vp = cam.view_proj(16.0 / 9.0);
            let planes = frustum_planes(&vp);
            for cl in &c.clusters {
                let seen = c.indices[cl.index_range()].chunks_exact(3).any(|t| {
                    triangle_seen(&vp, [0, 1, 2].map(|k| Vec3::from_array(m.vertices[t[k] as usize].position)))
                });
                let out = outside(&planes, cl.bounds.min, cl.bounds.max);
                assert!(!(seen && out), "a cluster with a triangle in view was culled (eye {eye:?}, az {az})");
                culled += out as usize;
                checked += 1;
            }
        }
        // The test is not vacuous: many clusters are culled, and many kept.
        assert!(culled > checked / 4 && culled < checked, "{culled} of {checked} culled");
    }
}
