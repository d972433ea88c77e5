//! The wgpu renderer of scenery3d: a scene uploaded once ([`gpu_scene`]), drawn from a
//! [`camera`] by the main pass ([`main_pass`]) with the shadows of the directional light
//! ([`shadow`]) into offscreen images and AOVs ([`offscreen`], [`aov`]). It never reads files.

pub mod aov;
pub mod camera;
pub mod culling;
pub mod device;
pub mod fullscreen;
pub mod gpu_scene;
pub mod lod;
pub mod main_pass;
pub mod mesh_buffers;
pub mod offscreen;
pub mod projection;
pub mod readback;
pub mod shadow;
pub mod sky;

/// The tone map and the dither of the lit passes (WGSL functions `tone_map(c)` and
/// `dither(c, pixel)`), for passes of one's own (and the tests) that must map light the same way.
pub const TONEMAP_WGSL: &str = include_str!("shaders/tonemap.wgsl");

/// Errors of the renderer.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No usable adapter.
    #[error("{0}")]
    NoAdapter(String),
    /// The device could not be opened, was lost, or ran out of memory.
    #[error("graphics device: {0}")]
    Device(String),
    /// An image size the device cannot render.
    #[error("image size {0}")]
    Size(String),
}
