//! The scene as the analysis sees it: its shadow casters (a [`SceneOccluder`] over the exact
//! triangles, alpha holes included) and the whole triangle list (for telling the inside of a
//! solid from the outside).
//!
//! Frame: the world frame of CONVENTIONS.md (x = East, y = North, z = Up, metres).

use glam::{DVec3, Vec3};
use scene::aabb::Aabb;
use scene::light_visibility::SceneOccluder;
use scene::mesh::{Mesh, Vertex};
use scene::Scene;

/// Number of probe rays of [`Geometry::check_target`].
const PROBE_RAYS: u32 = 128;

/// The casters of a scene and its triangles, world frame, metres.
#[derive(Debug, Clone)]
pub struct Geometry {
    occluder: SceneOccluder,
    positions: Vec<[f32; 3]>,
    indices: Vec<u32>,
    bounds: Aabb,
    /// A horizon beyond the model (a terrain's or a landscape's, seen from the point asked
    /// about) that blocks every direction below it.
    distant: Option<scene::horizon_line::HorizonLine>,
}

/// What [`Geometry::check_target`] found about a point.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TargetCheck {
    /// Probe rays (spread evenly over the sphere) that hit a surface.
    pub hits: u32,
    /// Of those, the rays whose first hit is a back face (the inside of a closed surface; OBJ
    /// front faces are counter-clockwise, CONVENTIONS.md).
    pub back_face_hits: u32,
    /// True when the point lies outside the bounds of the scene's triangles (allowed: the
    /// result then says so in a warning).
    pub outside_bounds: bool,
    /// True when at least 8 probe rays hit and more than three quarters of them hit a back
    /// face first: the point is inside a solid (a post, a wall) or under the ground sheet.
    pub inside_geometry: bool,
}

impl Geometry {
    /// The casters of a loaded scene at Julian date `jd_ut` (UT; only time-faded materials
    /// depend on it, see [`SceneOccluder::from_scene`]).
    pub fn from_scene(scene: &Scene, jd_ut: f64) -> Geometry {
        Geometry {
            occluder: SceneOccluder::from_scene(scene, jd_ut),
            positions: scene.mesh.vertices.iter().map(|v| v.position).collect(),
            indices: scene.mesh.indices.clone(),
            bounds: scene.mesh.bounds,
            distant: None,
        }
    }

    /// This geometry with `horizon` (apparent altitudes per true azimuth, degrees) beyond it:
    /// a direction below that horizon is blocked (the Sun behind a ridge 20 km away), whatever
    /// the model does. The horizon is seen from one point (the target), so it is meant for
    /// rays from there.
    pub fn with_distant_horizon(mut self, horizon: scene::horizon_line::HorizonLine) -> Geometry {
        self.distant = Some(horizon);
        self
    }

    /// Geometry from a bare triangle list (world frame, metres; `indices` are triples into
    /// `positions`, counter-clockwise seen from the front), every triangle opaque. For tests
    /// and generated scenes.
    pub fn from_triangles(positions: Vec<[f32; 3]>, indices: Vec<u32>) -> Geometry {
        let mut mesh = Mesh {
            vertices: positions.iter().map(|&p| Vertex { position: p, ..Default::default() }).collect(),
            indices,
            ..Default::default()
        };
        mesh.bounds = Aabb::of_points(mesh.indices.iter().filter_map(|&i| positions.get(i as usize)));
        let occluder = SceneOccluder::new(&mesh, &[], &[], 0.0);
        Geometry { occluder, positions, bounds: mesh.bounds, indices: std::mem::take(&mut mesh.indices), distant: None }
    }

    /// The shadow casters (for rays of your own).
    pub fn occluder(&self) -> &SceneOccluder {
        &self.occluder
    }

    /// Bounds of the scene's triangles, world metres (empty for an empty scene).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Whether the ray from `origin` along the unit `dir` (world frame) is blocked by a caster
    /// beyond the surface offset, or lies below the distant horizon
    /// ([`Geometry::with_distant_horizon`]).
    #[inline]
    pub fn blocked(&self, origin: Vec3, dir: Vec3) -> bool {
        if let Some(h) = &self.distant {
            let az = (dir.x as f64).atan2(dir.y as f64).to_degrees();
            if ((dir.z as f64).clamp(-1.0, 1.0)).asin().to_degrees() < h.altitude_at(az) {
                return true;
            }
        }
        self.occluder.blocked(origin, dir, 0.0, f32::INFINITY)
    }

    /// Looks at a target point `p` (world metres): is it outside the scene's bounds, is it
    /// inside solid geometry? [`PROBE_RAYS`] closest-hit rays go out in directions spread evenly
    /// over the sphere (a Fibonacci lattice) and the face each first meets is classified by
    /// its winding. A sheet seen from below (under the terrain) counts as inside, since the
    /// upward rays all meet its back face and the downward ones meet nothing.
    pub fn check_target(&self, p: DVec3) -> TargetCheck {
        let b = self.bounds;
        let pf = p.as_vec3();
        let outside_bounds = b.is_empty() || (0..3).any(|k| pf[k] < b.min[k] || pf[k] > b.max[k]);
        let (mut hits, mut back) = (0u32, 0u32);
        let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
        for i in 0..PROBE_RAYS {
            let z = 1.0 - 2.0 * (i as f32 + 0.5) / PROBE_RAYS as f32;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let phi = i as f32 * golden;
            let d = Vec3::new(r * phi.cos(), r * phi.sin(), z);
            let Some(h) = self.occluder.bvh().intersect(pf, d, 0.0, f32::INFINITY) else { continue };
            hits += 1;
            if let Some(n) = self.face_normal(h.triangle) {
                if n.dot(d) > 0.0 {
                    back += 1;
                }
            }
        }
        TargetCheck { hits, back_face_hits: back, outside_bounds, inside_geometry: hits >= 8 && 4 * back > 3 * hits }
    }

    /// Geometric normal of triangle `t` from its winding (not normalised).
    fn face_normal(&self, t: u32) -> Option<Vec3> {
        let i = 3 * t as usize;
        let v =
            |k: usize| self.indices.get(i + k).and_then(|&j| self.positions.get(j as usize)).map(|&p| Vec3::from(p));
        let (a, b, c) = (v(0)?, v(1)?, v(2)?);
        Some((b - a).cross(c - a))
    }
}
