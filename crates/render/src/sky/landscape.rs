//! The landscape layer of the sky pass: what stands between the model and the sky, drawn per
//! pixel from the view direction behind the model and in front of the sky and its discs.
//!
//! Two kinds, after Stellarium's landscapes (`Landscape.cpp`):
//! - a **horizon line** (a polygonal landscape, a terrain's profile, or the plain ground to the
//!   astronomical horizon): below the line a ground of one colour, lit as a horizontal
//!   Lambertian surface by the frame's light, fading into the sky's own colour at the horizon
//!   with its distance (aerial perspective: the fraction 1 − exp(−d / d_haze) of the airlight,
//!   Koschmieder's law), with an optional line drawn along it;
//! - a **panorama** (a photo landscape, resampled on the CPU to one equirectangular image in
//!   true azimuths): its colour lit the same way, its alpha letting the sky through.
//!
//! The render crate reads no files: the caller gives the samples and the image.

/// A panorama: equirectangular RGBA8 sRGB, `width` × `height` (height = width / 2 is usual).
/// Column x covers true azimuth (x + 0.5) / width · 360° (north at x = 0, east at width / 4);
/// row y covers altitude 90° − (y + 0.5) / height · 180°; alpha 0 lets the sky through.
#[derive(Debug, Clone, PartialEq)]
pub struct Panorama {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// `width · height · 4` bytes, rows from the top (the zenith).
    pub rgba: Vec<u8>,
}

/// What the landscape layer draws (static between frames; the light comes with each frame).
#[derive(Debug, Clone, PartialEq)]
pub struct LandscapeLayer {
    /// Apparent altitude of the horizon, radians, at `n` evenly spaced true azimuths (sample k at
    /// k · 2π / n, from north through east).
    pub horizon_alt_rad: Vec<f32>,
    /// Distance to what makes the horizon at each sample, metres (0 = unknown).
    pub horizon_dist_m: Vec<f32>,
    /// A photo panorama (drawn instead of the ground below the line), if any.
    pub panorama: Option<Panorama>,
    /// Albedo of the ground below the line (linear RGB).
    pub ground_color: [f32; 3],
    /// Colour of a line drawn along the horizon (linear RGB, not lit), if any.
    pub line_color: Option<[f32; 3]>,
    /// The least the landscape's lit colour falls to, as a fraction of its albedo in display
    /// units (Stellarium's `minimal_brightness`, so the ground stays visible at night).
    pub minimal_brightness: f32,
    /// The eye's height above the ground the fill lies on, metres: the distance of a ground point
    /// seen at altitude h < 0 is height / sin(−h).
    pub eye_height_m: f32,
    /// The e-folding distance of the aerial perspective, metres (the meteorological visual range
    /// divided by 3.912, Koschmieder 1924).
    pub haze_distance_m: f32,
    /// Distance assumed where the horizon's is unknown (a landscape's list), metres; 0: no
    /// haze there, as Stellarium draws a polygonal landscape (below altitude 0 the flat
    /// ground's distance still hazes it).
    pub default_distance_m: f32,
}

impl LandscapeLayer {
    /// Flat ground out to the horizon seen from `eye_height_m` above it: the horizon line at
    /// minus the dip, −acos(R / (R + h)) with R = 6 371 km, and the ground of `ground_color`.
    /// What the scene stands on when it names no landscape.
    pub fn flat_ground(eye_height_m: f32, ground_color: [f32; 3]) -> LandscapeLayer {
        let r = 6_371_000.0f64;
        let dip = (r / (r + eye_height_m.max(0.0) as f64)).acos() as f32;
        LandscapeLayer {
            horizon_alt_rad: vec![-dip; 4],
            horizon_dist_m: vec![0.0; 4],
            panorama: None,
            ground_color,
            line_color: None,
            minimal_brightness: 0.0,
            eye_height_m: eye_height_m.max(0.1),
            haze_distance_m: DEFAULT_HAZE_DISTANCE_M,
            default_distance_m: 0.0,
        }
    }
}

/// The aerial perspective's e-folding distance by default, metres: a visual range of about
/// 40 km (3.912 × 10 km), a clear day in the lowlands.
pub const DEFAULT_HAZE_DISTANCE_M: f32 = 10_000.0;

/// The most horizon samples the layer keeps (a texture row); longer lines are resampled.
pub const MAX_HORIZON_SAMPLES: usize = 8192;

/// The horizon samples as texels (altitude, distance), resampled to at most
/// [`MAX_HORIZON_SAMPLES`] (linear in azimuth).
pub(crate) fn horizon_texels(layer: &LandscapeLayer) -> Vec<[f32; 2]> {
    let n = layer.horizon_alt_rad.len();
    if n == 0 {
        return vec![[-std::f32::consts::FRAC_PI_2, 0.0]];
    }
    let dist = |k: usize| layer.horizon_dist_m.get(k).copied().unwrap_or(0.0);
    if n <= MAX_HORIZON_SAMPLES {
        return (0..n).map(|k| [layer.horizon_alt_rad[k], dist(k)]).collect();
    }
    let m = MAX_HORIZON_SAMPLES;
    (0..m)
        .map(|k| {
            let x = k as f64 * n as f64 / m as f64;
            let i = x.floor() as usize % n;
            let j = (i + 1) % n;
            let f = (x - x.floor()) as f32;
            let a = layer.horizon_alt_rad[i] + (layer.horizon_alt_rad[j] - layer.horizon_alt_rad[i]) * f;
            [a, dist(if f < 0.5 { i } else { j })]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_ground_lies_at_the_dip() {
        // From 1.7 m the sea horizon dips 2.5′ (0.0418°): acos(R/(R+h)) ≈ √(2h/R).
        let l = LandscapeLayer::flat_ground(1.7, [0.2; 3]);
        let dip = (2.0 * 1.7 / 6_371_000.0f64).sqrt() as f32;
        assert!((l.horizon_alt_rad[0] + dip).abs() < 1e-6, "{}", l.horizon_alt_rad[0]);
    }

    #[test]
    fn long_lines_are_resampled() {
        let n = 3 * MAX_HORIZON_SAMPLES;
        let layer = LandscapeLayer {
            horizon_alt_rad: (0..n).map(|k| k as f32 / n as f32).collect(),
            horizon_dist_m: vec![5.0; n],
            ..LandscapeLayer::flat_ground(1.7, [0.2; 3])
        };
        let t = horizon_texels(&layer);
        assert_eq!(t.len(), MAX_HORIZON_SAMPLES);
        assert!((t[MAX_HORIZON_SAMPLES / 2][0] - 0.5).abs() < 1e-6);
        assert_eq!(t[7][1], 5.0);
    }
}
