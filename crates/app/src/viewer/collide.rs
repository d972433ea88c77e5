//! Walls that stop the walker (an option): the motion of one frame is cast as rays against the
//! scene's geometry; the eye stops [`BODY_RADIUS`] before a wall along its motion and the rest
//! of the motion slides along the wall. Walking, the rays go out at eye and knee height and
//! surfaces that could be walked on (normals within 45° of up: the ground, steps, ramps) do not
//! stop; flying, every surface stops.
//!
//! Frame: world (x = East, y = North, z = Up), metres.

use super::pick::face_normal;
use glam::DVec3;
use scene::bvh::Bvh;
use scene::mesh::Mesh;

/// How far the eye keeps from a wall along its motion, metres.
pub const BODY_RADIUS: f64 = 0.3;
/// Height of the lower ray above the feet while walking, metres (low walls, benches).
pub const KNEE_HEIGHT: f64 = 0.5;
/// Surfaces whose unit normal has |z| above this can be walked on (45°).
pub const WALKABLE_NORMAL_Z: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// What rays can hit.
pub trait Walls {
    /// The nearest surface along the ray from `origin` in the unit direction `dir` within
    /// `max` metres: its distance and unit normal (either side).
    fn cast(&self, origin: DVec3, dir: DVec3, max: f64) -> Option<(f64, DVec3)>;
}

/// A scene's triangles as walls.
pub struct BvhWalls<'a> {
    /// The BVH (over `mesh`'s triangle list, or a filtered part of it).
    pub bvh: &'a Bvh,
    /// The mesh, for the normals.
    pub mesh: &'a Mesh,
}

impl Walls for BvhWalls<'_> {
    fn cast(&self, origin: DVec3, dir: DVec3, max: f64) -> Option<(f64, DVec3)> {
        let h = self.bvh.intersect(origin.as_vec3(), dir.as_vec3(), 0.0, max as f32)?;
        Some((h.t as f64, face_normal(self.mesh, h.triangle).unwrap_or(-dir)))
    }
}

/// The part of the motion `d` (metres) the eye at `eye` may make, sliding along walls.
/// `knee` is the height of the lower ray below the eye (walking), or `None` (flying: one ray,
/// and every surface counts).
pub fn allowed_motion(walls: &dyn Walls, eye: DVec3, d: DVec3, knee: Option<f64>) -> DVec3 {
    let mut pos = eye;
    let mut rem = d;
    // A wall, then at most two more (a corner).
    for _ in 0..3 {
        let len = rem.length();
        if len.is_nan() || len <= 1e-9 {
            break;
        }
        let dir = rem / len;
        let origins: &[DVec3] = &match knee {
            Some(k) => [pos, pos - DVec3::Z * k],
            None => [pos, pos],
        };
        let hit = origins
            .iter()
            .filter_map(|&o| walls.cast(o, dir, len + BODY_RADIUS))
            .filter(|(_, n)| knee.is_none() || n.z.abs() < WALKABLE_NORMAL_Z)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let Some((t, n)) = hit else {
            pos += rem;
            break;
        };
        let advance = (t - BODY_RADIUS).clamp(0.0, len);
        pos += dir * advance;
        let left = dir * (len - advance);
        // Slide: drop the part of the rest that goes into the wall (walking: the wall's
        // horizontal normal, so that the slide stays level).
        let n = if knee.is_some() { DVec3::new(n.x, n.y, 0.0).try_normalize().unwrap_or(n) } else { n };
        let n = if n.dot(dir) > 0.0 { -n } else { n };
        rem = left - n * left.dot(n);
    }
    pos - eye
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::viewer::walk::{Held, Walker, WALK_SPEED};
    use scene::mesh::Vertex;

    /// A wall at x = 2 (y −10 … 10, z −1 … 5) and a floor at z = 0.
    fn room() -> (Mesh, Bvh) {
        let p: [[f32; 3]; 8] = [
            [2.0, -10.0, -1.0],
            [2.0, 10.0, -1.0],
            [2.0, 10.0, 5.0],
            [2.0, -10.0, 5.0],
            [-10.0, -10.0, 0.0],
            [10.0, -10.0, 0.0],
            [10.0, 10.0, 0.0],
            [-10.0, 10.0, 0.0],
        ];
        let mesh = Mesh {
            vertices: p.iter().map(|&position| Vertex { position, ..Default::default() }).collect(),
            indices: vec![0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7],
            ..Default::default()
        };
        let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position).collect();
        let bvh = Bvh::build(&positions, &mesh.indices);
        (mesh, bvh)
    }

    fn flat(_: f64, _: f64) -> f64 {
        0.0
    }

    #[test]
    fn a_wall_in_front_stops_the_eye_before_it() {
        let (mesh, bvh) = room();
        let walls = BvhWalls { bvh: &bvh, mesh: &mesh };
        let mut w = Walker::new(DVec3::ZERO, 1.65, [90.0, 0.0, 60.0], flat);
        let held = Held { forward: true, shift: true, ..Held::default() };
        // 14 m/s for 2 s toward a wall 2 m away.
        for _ in 0..40 {
            w.step_colliding(&held, 0.05, flat, Some(&walls));
        }
        assert!(w.eye.x < 2.0 - BODY_RADIUS + 1e-6, "the eye passed the wall: {}", w.eye.x);
        assert!(w.eye.x > 2.0 - BODY_RADIUS - 0.05, "it stopped too early: {}", w.eye.x);
        assert!((w.eye.z - 1.65).abs() < 1e-12 && w.eye.y.abs() < 1e-9, "{:?}", w.eye);
        // Without collision the same walk goes through.
        let mut free = Walker::new(DVec3::ZERO, 1.65, [90.0, 0.0, 60.0], flat);
        for _ in 0..40 {
            free.step_colliding(&held, 0.05, flat, None);
        }
        assert!(free.eye.x > 20.0);
    }

    #[test]
    fn walking_at_a_slant_slides_along_the_wall_and_the_floor_does_not_stop() {
        let (mesh, bvh) = room();
        let walls = BvhWalls { bvh: &bvh, mesh: &mesh };
        // North-east at 45°: once at the wall, the northward part goes on.
        let mut w = Walker::new(DVec3::ZERO, 1.65, [45.0, 0.0, 60.0], flat);
        let held = Held { forward: true, ..Held::default() };
        for _ in 0..100 {
            w.step_colliding(&held, 0.05, flat, Some(&walls));
        }
        assert!(w.eye.x < 2.0 && w.eye.x > 2.0 - BODY_RADIUS - 0.05, "{:?}", w.eye);
        // 5 s at 1.4 m/s: 4.95 m north before the wall, then sliding at 1.4·cos 45° m/s.
        let north = w.eye.y;
        assert!(north > 4.0 && north < WALK_SPEED * 5.0, "slid north to {north}");
        // Flying down onto the floor stops above it (every surface counts).
        let mut f = Walker::new(DVec3::new(0.0, 0.0, 0.0), 1.65, [0.0, -89.0, 60.0], flat);
        f.set_fly(true, flat);
        for _ in 0..40 {
            f.step_colliding(&Held { forward: true, shift: true, ..Held::default() }, 0.05, flat, Some(&walls));
        }
        assert!(f.eye.z > BODY_RADIUS * 0.5 && f.eye.z < 1.65, "flying stops above the floor: {:?}", f.eye);
    }
}
