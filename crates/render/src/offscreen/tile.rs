//! The tiles of an image larger than the device's textures: each drawn with an off-axis
//! projection of the same camera and stitched by [`super::Renderer::render`].

use glam::Mat4;

/// A rectangle of the full image drawn on its own (pixels from the top left).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Tile {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Width, pixels.
    pub w: u32,
    /// Height, pixels.
    pub h: u32,
}

impl Tile {
    /// The clip-space transform that makes this tile of a `width`×`height` image fill the
    /// viewport: NDC x from [2x/W − 1, 2(x + w)/W − 1] and y (up) from [1 − 2(y + h)/H, 1 − 2y/H]
    /// to [−1, 1]; depth untouched.
    pub(super) fn clip_matrix(&self, width: u32, height: u32) -> Mat4 {
        let (fw, fh) = (width as f32, height as f32);
        let (x0, x1) = (2.0 * self.x as f32 / fw - 1.0, 2.0 * (self.x + self.w) as f32 / fw - 1.0);
        let (y0, y1) = (1.0 - 2.0 * (self.y + self.h) as f32 / fh, 1.0 - 2.0 * self.y as f32 / fh);
        let (sx, sy) = (2.0 / (x1 - x0), 2.0 / (y1 - y0));
        Mat4::from_cols(
            glam::Vec4::new(sx, 0.0, 0.0, 0.0),
            glam::Vec4::new(0.0, sy, 0.0, 0.0),
            glam::Vec4::new(0.0, 0.0, 1.0, 0.0),
            glam::Vec4::new(-(x0 + x1) / (x1 - x0), -(y0 + y1) / (y1 - y0), 0.0, 1.0),
        )
    }
}
