//! The camera: an eye in the world frame (x east, y north, z up, metres) looking at an azimuth
//! and altitude, with a reversed-Z perspective (depth 1 at the near plane, 0 at the far one) so
//! that large outdoor scenes keep depth precision at distance.

use glam::{DMat4, DVec3, Mat4};

/// A perspective camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position, world frame, metres.
    pub eye: DVec3,
    /// View azimuth, degrees from north through east.
    pub azimuth_deg: f64,
    /// View altitude, degrees.
    pub altitude_deg: f64,
    /// Field of view across the image width, degrees (CONVENTIONS.md `--camera … FOV`).
    pub fov_deg: f64,
    /// Near plane, metres (camNearZ).
    pub near: f64,
    /// Far plane, metres (camFarZ).
    pub far: f64,
}

impl Camera {
    /// Unit view direction, world frame.
    pub fn direction(&self) -> DVec3 {
        let (a, h) = (self.azimuth_deg.to_radians(), self.altitude_deg.clamp(-89.999, 89.999).to_radians());
        DVec3::new(h.cos() * a.sin(), h.cos() * a.cos(), h.sin())
    }

    /// The camera's image axes in the world frame: (right, up, forward), as the view matrix
    /// uses them (up toward the zenith side; looking straight up or down, right is east).
    pub fn basis(&self) -> (DVec3, DVec3, DVec3) {
        let f = self.direction().normalize();
        let side = f.cross(DVec3::Z);
        let r = if side.length_squared() < 1e-24 { DVec3::X } else { side.normalize() };
        (r, r.cross(f), f)
    }

    /// World → clip matrix for an image of `aspect` = width / height. Computed in f64 about the
    /// eye, so positions far from the origin lose no precision before the f32 matrix.
    pub fn view_proj(&self, aspect: f64) -> Mat4 {
        let fov_x = self.fov_deg.clamp(0.1, 179.0).to_radians();
        let fov_y = 2.0 * ((fov_x / 2.0).tan() / aspect).atan();
        let view = look_to(self.eye, self.direction(), DVec3::Z);
        // Reversed Z: the near and far planes swapped in a right-handed [0, 1] projection.
        let proj = perspective(fov_y, aspect, self.far.max(self.near * 2.0), self.near.max(1e-4));
        (proj * view).as_mat4()
    }
}

/// Right-handed view matrix looking along `dir` with `up` up.
fn look_to(eye: DVec3, dir: DVec3, up: DVec3) -> DMat4 {
    let f = dir.normalize();
    let side = f.cross(up);
    // Straight up or down: any side vector will do.
    let s = if side.length_squared() < 1e-24 { DVec3::X } else { side.normalize() };
    let u = s.cross(f);
    DMat4::from_cols(
        glam::DVec4::new(s.x, u.x, -f.x, 0.0),
        glam::DVec4::new(s.y, u.y, -f.y, 0.0),
        glam::DVec4::new(s.z, u.z, -f.z, 0.0),
        glam::DVec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

/// Right-handed perspective with depth in [0, 1]: `z_near` maps to 0 and `z_far` to 1 (pass
/// them swapped for reversed Z).
fn perspective(fov_y: f64, aspect: f64, z_near: f64, z_far: f64) -> DMat4 {
    let f = 1.0 / (fov_y / 2.0).tan();
    let r = z_far / (z_near - z_far);
    DMat4::from_cols(
        glam::DVec4::new(f / aspect, 0.0, 0.0, 0.0),
        glam::DVec4::new(0.0, f, 0.0, 0.0),
        glam::DVec4::new(0.0, 0.0, r, -1.0),
        glam::DVec4::new(0.0, 0.0, r * z_near, 0.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reversed_depth_and_orientation() {
        let c =
            Camera { eye: DVec3::ZERO, azimuth_deg: 90.0, altitude_deg: 0.0, fov_deg: 90.0, near: 0.5, far: 1000.0 };
        let m = c.view_proj(1.0);
        let project = |p: [f32; 3]| {
            let v = m * glam::Vec4::new(p[0], p[1], p[2], 1.0);
            glam::Vec3::new(v.x / v.w, v.y / v.w, v.z / v.w)
        };
        // Looking east: a point 10 m east is in the centre, one north of it to the left (x < 0).
        let c0 = project([10.0, 0.0, 0.0]);
        assert!(c0.x.abs() < 1e-6 && c0.y.abs() < 1e-6);
        assert!(project([10.0, 5.0, 0.0]).x < 0.0, "north is on the left when facing east");
        assert!(project([10.0, 0.0, 5.0]).y > 0.0, "up is up");
        // Reversed Z: near plane at depth 1, far plane at 0, nearer is larger.
        assert!((project([0.5, 0.0, 0.0]).z - 1.0).abs() < 1e-5);
        assert!(project([1000.0, 0.0, 0.0]).z.abs() < 1e-5);
        assert!(project([5.0, 0.0, 0.0]).z > project([50.0, 0.0, 0.0]).z);
        // 45° off the axis at FOV 90° lands on the image edge.
        assert!((project([10.0, -10.0, 0.0]).x - 1.0).abs() < 1e-5);
    }
}
