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
