//! The sky pass of a frame: the bind group of [`crate::sky::pass::SkyPass`] for the camera's
//! rotation (the sky is at infinity), drawn by the colour pass where nothing opaque was drawn.

use super::tile::Tile;
use super::{FrameSettings, Renderer};
use crate::camera::Camera;
use crate::device::Gpu;
use crate::sky::pass::SkyView;
use glam::{DVec3, Mat4};

impl Renderer {
    /// The sky's bind group for frame `s` (`aspect` = width / height of the whole image), of
    /// `tile` when tiled and `(tw, th)` pixels drawn; `None` without [`FrameSettings::sky`] or
    /// without an uploaded sky.
    pub(super) fn sky_bind_group(
        &self,
        gpu: &Gpu,
        s: &FrameSettings,
        aspect: f64,
        tile: Option<Tile>,
        (tw, th): (u32, u32),
    ) -> Option<wgpu::BindGroup> {
        if !s.sky {
            return None;
        }
        let rot = camera_rotation_vp(&s.camera, aspect);
        let rot_vp = match tile {
            Some(t) => t.clip_matrix(s.width, s.height) * rot,
            None => rot,
        };
        let px = 2.0 * (s.camera.fov_deg.clamp(0.1, 179.0).to_radians() / 2.0).tan() / s.width as f64;
        let light = (s.light.direction, s.light.directional, s.light.ambient);
        let view = SkyView {
            rot_vp,
            size: (tw, th),
            pixel_solid_angle: (px * px) as f32,
            light,
            night_vision: s.night_vision.clamp(0.0, 1.0),
            tone_map: s.tone_map,
        };
        self.sky.bind_group(gpu, &view)
    }
}

/// The camera's world-direction → clip matrix: its view and projection about the eye, without
/// the translation.
fn camera_rotation_vp(cam: &Camera, aspect: f64) -> Mat4 {
    Camera { eye: DVec3::ZERO, ..*cam }.view_proj(aspect)
}
