//! The sky-view table (Hillaire 2020, §5.3): the sky's radiance over the whole sphere of
//! directions for one light altitude, indexed by the azimuth from the light and the altitude,
//! which a renderer samples per pixel. Altitudes are spaced as the square root so the
//! horizon, where the sky changes fastest, is resolved (Hillaire's non-linear latitude).
//!
//! Texel (i, j) of a `width` × `height` table is centred at u = (i + ½)/width,
//! v = (j + ½)/height, with u = |Δazimuth|/π (0 toward the light) and
//! v = ½ + ½·sign(h)·√(|h|/(π/2)) for the altitude h (v = 0 the nadir, 1 the zenith): see
//! [`sky_view_uv`] (the WGSL of the renderer repeats it).

use super::scattering::SkyModel;
use std::f64::consts::{FRAC_PI_2, PI};

/// A table of sky radiance, rows from the nadir (row 0) to the zenith, linear sRGB.
#[derive(Debug, Clone, PartialEq)]
pub struct SkyView {
    /// Columns (azimuth from the light, 0 … π).
    pub width: usize,
    /// Rows (altitude, −90° … +90°).
    pub height: usize,
    /// `width · height` radiances, row-major from row 0, in the units the table was made with.
    pub texels: Vec<[f32; 3]>,
}

/// Table coordinates (u, v) in [0, 1]² of the direction `rel_az` radians in azimuth from the
/// light (any sign) and altitude `alt` radians.
pub fn sky_view_uv(rel_az: f64, alt: f64) -> (f64, f64) {
    let a = rel_az.rem_euclid(2.0 * PI);
    let a = if a > PI { 2.0 * PI - a } else { a };
    let s = (alt.abs() / FRAC_PI_2).min(1.0).sqrt();
    (a / PI, 0.5 + 0.5 * alt.signum() * s)
}

/// The direction (azimuth from the light, altitude), radians, at table coordinates (u, v).
pub fn sky_view_direction(u: f64, v: f64) -> (f64, f64) {
    let s = 2.0 * v - 1.0;
    (u * PI, s.signum() * s * s * FRAC_PI_2)
}

impl SkyModel {
    /// The sky-view table seen from `height` metres above the ground with the light at
    /// geometric altitude `light_alt` (radians), every radiance multiplied by `scale` (e.g. the
    /// light's illuminance in lux times an exposure).
    pub fn sky_view(&self, height: f64, light_alt: f64, scale: f64, width: usize, rows: usize) -> SkyView {
        let light = [0.0, light_alt.cos(), light_alt.sin()];
        let mut texels = Vec::with_capacity(width * rows);
        for j in 0..rows {
            for i in 0..width {
                let (a, h) = sky_view_direction((i as f64 + 0.5) / width as f64, (j as f64 + 0.5) / rows as f64);
                let view = [h.cos() * a.sin(), h.cos() * a.cos(), h.sin()];
                let l = self.radiance(height, view, light);
                texels.push(l.map(|x| (x * scale) as f32));
            }
        }
        SkyView { width, height: rows, texels }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinates_round_trip() {
        for (a, h) in [(0.3, 0.2), (2.9, -0.7), (1.0, 1.5), (0.0, -1.5)] {
            let (u, v) = sky_view_uv(a, h);
            let (a2, h2) = sky_view_direction(u, v);
            assert!((a - a2).abs() < 1e-12 && (h - h2).abs() < 1e-12, "{a} {h} → {a2} {h2}");
        }
        // Negative azimuths mirror.
        assert_eq!(sky_view_uv(-0.5, 0.1), sky_view_uv(0.5, 0.1));
        assert!((sky_view_uv(0.0, 0.0).1 - 0.5).abs() < 1e-12);
    }
}
