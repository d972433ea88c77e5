//! Picking a point of the scene with the mouse: the ray from the eye through a window pixel,
//! cast against the scene's BVH, gives the surface point and its normal; and the way back,
//! a world point to the window pixel it is drawn at (for the marker).
//!
//! Frames: world (x = East, y = North, z = Up, metres); window pixels with x to the right and y
//! down from the top-left corner, in physical pixels, as winit reports the cursor. The camera is
//! the renderer's perspective ([`Camera::view_proj`]): FOV across the width, image up toward
//! the zenith.

use glam::{DVec3, Vec3};
use render::camera::Camera;
use scene::bvh::Bvh;
use scene::mesh::Mesh;

/// What a pick found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Picked {
    /// The surface point, world frame, metres.
    pub world: DVec3,
    /// The unit geometric normal of the triangle hit, world frame, turned toward the eye (the
    /// face the user clicked on).
    pub normal: DVec3,
    /// Distance from the eye, metres.
    pub distance: f64,
    /// The triangle (index into the mesh's triangle list).
    pub triangle: u32,
}

/// The unit direction (world frame) of the ray from the eye through the centre of window pixel
/// (`px`, `py`) (physical pixels from the top-left corner; fractions allowed) of a window
/// `width` × `height` pixels. `None` for an empty window or non-finite input.
pub fn pixel_ray(cam: &Camera, px: f64, py: f64, width: u32, height: u32) -> Option<DVec3> {
    if width == 0 || height == 0 || !(px.is_finite() && py.is_finite()) {
        return None;
    }
    let (w, h) = (width as f64, height as f64);
    let tan_x = (cam.fov_deg.clamp(0.1, 179.0).to_radians() / 2.0).tan();
    let tan_y = tan_x * h / w;
    let nx = 2.0 * px / w - 1.0;
    let ny = 1.0 - 2.0 * py / h;
    let (r, u, f) = cam.basis();
    (f + r * (nx * tan_x) + u * (ny * tan_y)).try_normalize()
}

/// Where the world point `p` (metres) is drawn in a window `width` × `height` pixels (physical
/// pixels from the top-left corner), or `None` when it is behind the eye or outside the near
/// and far planes.
pub fn project(cam: &Camera, p: DVec3, width: u32, height: u32) -> Option<(f64, f64)> {
    if width == 0 || height == 0 {
        return None;
    }
    // About the eye in f64, as the renderer does.
    let (r, u, f) = cam.basis();
    let d = p - cam.eye;
    let z = d.dot(f);
    if !(z > cam.near.max(1e-4) && z < cam.far) {
        return None;
    }
    let (w, h) = (width as f64, height as f64);
    let tan_x = (cam.fov_deg.clamp(0.1, 179.0).to_radians() / 2.0).tan();
    let tan_y = tan_x * h / w;
    let nx = d.dot(r) / (z * tan_x);
    let ny = d.dot(u) / (z * tan_y);
    Some(((nx + 1.0) * 0.5 * w, (1.0 - ny) * 0.5 * h))
}

/// Casts the ray through window pixel (`px`, `py`) against `bvh` (built over `mesh`'s triangle
/// list, world frame) from the camera's near plane to its far plane; the closest surface.
pub fn pick(cam: &Camera, px: f64, py: f64, width: u32, height: u32, bvh: &Bvh, mesh: &Mesh) -> Option<Picked> {
    let dir = pixel_ray(cam, px, py, width, height)?;
    let hit = bvh.intersect(cam.eye.as_vec3(), dir.as_vec3(), 0.0, cam.far as f32)?;
    let world = cam.eye + dir * hit.t as f64;
    let normal = face_normal(mesh, hit.triangle).map(|n| if n.dot(dir) > 0.0 { -n } else { n }).unwrap_or(-dir);
    Some(Picked { world, normal, distance: hit.t as f64, triangle: hit.triangle })
}

/// The unit geometric normal of triangle `t` of `mesh` from its winding, world frame.
pub fn face_normal(mesh: &Mesh, t: u32) -> Option<DVec3> {
    let i = 3 * t as usize;
    let v = |k: usize| {
        mesh.indices.get(i + k).and_then(|&j| mesh.vertices.get(j as usize)).map(|v| Vec3::from(v.position).as_dvec3())
    };
    let (a, b, c) = (v(0)?, v(1)?, v(2)?);
    (b - a).cross(c - a).try_normalize()
}

#[cfg(test)]
mod tests {
    use super::*;
    use scene::mesh::Vertex;

    /// A wall 10 m east of the origin, 20 m wide (y −10 … 10) and 8 m high (z −4 … 4), facing
    /// west (toward the origin).
    fn wall() -> Mesh {
        let p = [[10.0, -10.0, -4.0], [10.0, 10.0, -4.0], [10.0, 10.0, 4.0], [10.0, -10.0, 4.0]];
        Mesh {
            vertices: p.iter().map(|&position| Vertex { position, ..Default::default() }).collect(),
            indices: vec![0, 1, 2, 0, 2, 3],
            ..Default::default()
        }
    }

    fn camera() -> Camera {
        Camera { eye: DVec3::ZERO, azimuth_deg: 90.0, altitude_deg: 0.0, fov_deg: 90.0, near: 0.1, far: 1000.0 }
    }

    fn near(a: DVec3, b: DVec3, eps: f64) -> bool {
        (a - b).length() < eps
    }

    #[test]
    fn picking_a_known_wall_gives_its_coordinates_and_normal() {
        let m = wall();
        let positions: Vec<[f32; 3]> = m.vertices.iter().map(|v| v.position).collect();
        let bvh = Bvh::build(&positions, &m.indices);
        let c = camera();
        // The window's centre looks due east onto (10, 0, 0).
        let p = pick(&c, 200.0, 100.0, 400, 200, &bvh, &m).unwrap_or_else(|| panic!("the centre misses"));
        assert!(near(p.world, DVec3::new(10.0, 0.0, 0.0), 1e-4), "{:?}", p.world);
        assert!(near(p.normal, DVec3::NEG_X, 1e-9), "the face seen from the eye: {:?}", p.normal);
        assert!((p.distance - 10.0).abs() < 1e-4);
        // FOV 90° across 400 px: the pixel column 300 is half-way to the right edge, tan 45° / 2;
        // facing east, right is south. Row 50 is half-way up: the window is 2:1, so tan_y = 0.5.
        let p = pick(&c, 300.0, 50.0, 400, 200, &bvh, &m).unwrap_or_else(|| panic!("misses"));
        assert!(near(p.world, DVec3::new(10.0, -5.0, 2.5), 1e-4), "{:?}", p.world);
        // Row 1 looks up at tan_y · 0.99 ≈ 0.495: z = 4.95 m at 10 m, above the wall's top edge.
        assert!(pick(&c, 200.0, 1.0, 400, 200, &bvh, &m).is_none(), "the sky above the wall");
        // Looking the other way: nothing.
        let back = Camera { azimuth_deg: 270.0, ..c };
        assert!(pick(&back, 200.0, 100.0, 400, 200, &bvh, &m).is_none());
    }

    #[test]
    fn the_picked_point_projects_back_onto_its_pixel_as_the_renderer_draws_it() {
        let c = Camera {
            eye: DVec3::new(3.0, -2.0, 1.6),
            azimuth_deg: 70.0,
            altitude_deg: -12.0,
            fov_deg: 65.0,
            near: 0.3,
            far: 500.0,
        };
        let (w, h) = (640u32, 360u32);
        let m = c.view_proj(w as f64 / h as f64);
        for (px, py) in [(10.5, 20.5), (320.0, 180.0), (600.25, 350.75)] {
            let d = pixel_ray(&c, px, py, w, h).unwrap_or_else(|| panic!("no ray"));
            let p = c.eye + d * 37.0;
            let (qx, qy) = project(&c, p, w, h).unwrap_or_else(|| panic!("not drawn"));
            assert!((qx - px).abs() < 1e-6 && (qy - py).abs() < 1e-6, "({px}, {py}) → ({qx}, {qy})");
            // The renderer's own matrix puts it at the same pixel.
            let v = m * p.as_vec3().extend(1.0);
            let (sx, sy) = ((v.x / v.w + 1.0) as f64 * 0.5 * w as f64, (1.0 - v.y / v.w) as f64 * 0.5 * h as f64);
            assert!((sx - px).abs() < 0.02 && (sy - py).abs() < 0.02, "renderer: ({sx}, {sy}) for ({px}, {py})");
        }
        assert!(project(&c, c.eye - c.direction() * 5.0, w, h).is_none(), "behind the eye");
        assert!(pixel_ray(&c, f64::NAN, 0.0, w, h).is_none() && pixel_ray(&c, 0.0, 0.0, 0, h).is_none());
    }
}
