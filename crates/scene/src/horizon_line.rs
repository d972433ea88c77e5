//! A horizon line: the apparent altitude of the skyline at evenly spaced true azimuths, with
//! the distance to what makes it where that is known.
//!
//! One type for every horizon scenery3d knows: a Stellarium landscape's horizon (its
//! `polygonal_horizon_list`, or the top of a photo panorama's opaque part), the horizon of a
//! terrain elevation model (curvature and terrestrial refraction applied), and the combination
//! of these with the model's own profile. Azimuths are true (from north through east), degrees;
//! altitudes are apparent (as the observer sees them, refraction included), degrees.

/// Where a horizon sample comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum HorizonSource {
    /// The scene's own model.
    Model,
    /// A terrain elevation model (DEM).
    Terrain,
    /// A Stellarium landscape.
    Landscape,
    /// No horizon given: the astronomical horizon (altitude 0°).
    None,
}

/// A horizon sampled at `n` evenly spaced azimuths: sample `k` is at `k · 360° / n`.
#[derive(Debug, Clone, PartialEq)]
pub struct HorizonLine {
    /// Apparent altitude of the horizon at each azimuth sample, degrees, in [−90, 90].
    pub altitude_deg: Vec<f64>,
    /// Distance from the observer to the point that makes the horizon, metres (`None` where
    /// unknown, as for a landscape's list or a photo panorama, or where there is nothing).
    pub distance_m: Vec<Option<f64>>,
}

impl HorizonLine {
    /// A horizon at one altitude (degrees) everywhere, `n` samples (at least 1).
    pub fn flat(n: usize, altitude_deg: f64) -> HorizonLine {
        let n = n.max(1);
        HorizonLine { altitude_deg: vec![altitude_deg; n], distance_m: vec![None; n] }
    }

    /// Number of azimuth samples.
    pub fn len(&self) -> usize {
        self.altitude_deg.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.altitude_deg.is_empty()
    }

    /// Azimuth step between samples, degrees.
    pub fn step_deg(&self) -> f64 {
        360.0 / self.len().max(1) as f64
    }

    /// Azimuth of sample `k`, degrees.
    pub fn azimuth_deg(&self, k: usize) -> f64 {
        k as f64 * self.step_deg()
    }

    /// The horizon's apparent altitude at true azimuth `az_deg` (degrees, any value; wraps at
    /// 360°), linear between samples; 0° for an empty line or a non-finite azimuth.
    pub fn altitude_at(&self, az_deg: f64) -> f64 {
        let n = self.len();
        if n == 0 || !az_deg.is_finite() {
            return 0.0;
        }
        let x = az_deg.rem_euclid(360.0) / self.step_deg();
        let i = (x.floor() as usize) % n;
        let j = (i + 1) % n;
        let f = x - x.floor();
        self.altitude_deg[i] + (self.altitude_deg[j] - self.altitude_deg[i]) * f
    }

    /// The distance (metres) of the sample nearest to azimuth `az_deg`, if known.
    pub fn distance_at(&self, az_deg: f64) -> Option<f64> {
        let n = self.len();
        if n == 0 || !az_deg.is_finite() {
            return None;
        }
        let k = (az_deg.rem_euclid(360.0) / self.step_deg()).round() as usize % n;
        self.distance_m[k]
    }

    /// This line resampled to `n` samples (linear in azimuth; distances from the nearest sample).
    pub fn resampled(&self, n: usize) -> HorizonLine {
        let n = n.max(1);
        let step = 360.0 / n as f64;
        HorizonLine {
            altitude_deg: (0..n).map(|k| self.altitude_at(k as f64 * step)).collect(),
            distance_m: (0..n).map(|k| self.distance_at(k as f64 * step)).collect(),
        }
    }

    /// The highest altitude of the line, degrees (−90 when empty).
    pub fn max_altitude(&self) -> f64 {
        self.altitude_deg.iter().fold(-90.0, |m, &a| m.max(a))
    }

    /// The lowest altitude of the line, degrees (90 when empty).
    pub fn min_altitude(&self) -> f64 {
        self.altitude_deg.iter().fold(90.0, |m, &a| m.min(a))
    }
}

/// Several horizons combined: the highest at each azimuth, with where it comes from.
#[derive(Debug, Clone, PartialEq)]
pub struct CombinedHorizon {
    /// The highest altitude and its distance at each sample.
    pub line: HorizonLine,
    /// Which horizon is highest at each sample.
    pub source: Vec<HorizonSource>,
}

impl CombinedHorizon {
    /// The highest of `parts` at each of `n` azimuth samples (each part resampled); where
    /// there are no parts, the astronomical horizon (0°, [`HorizonSource::None`]).
    pub fn of(parts: &[(HorizonSource, &HorizonLine)], n: usize) -> CombinedHorizon {
        let n = n.max(1);
        let step = 360.0 / n as f64;
        let mut line = HorizonLine { altitude_deg: vec![f64::NEG_INFINITY; n], distance_m: vec![None; n] };
        let mut source = vec![HorizonSource::None; n];
        for (k, src_k) in source.iter_mut().enumerate() {
            let az = k as f64 * step;
            for (src, part) in parts {
                if part.is_empty() {
                    continue;
                }
                let a = part.altitude_at(az);
                if a > line.altitude_deg[k] {
                    line.altitude_deg[k] = a;
                    line.distance_m[k] = part.distance_at(az);
                    *src_k = *src;
                }
            }
            if *src_k == HorizonSource::None {
                line.altitude_deg[k] = 0.0;
            }
        }
        CombinedHorizon { line, source }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn altitude_wraps_and_interpolates() {
        let line = HorizonLine { altitude_deg: vec![0.0, 1.0, 2.0, 3.0], distance_m: vec![None; 4] };
        assert_eq!(line.step_deg(), 90.0);
        assert_eq!(line.altitude_at(45.0), 0.5);
        // Between the last sample (270°, 3°) and the first (360° = 0°, 0°).
        assert_eq!(line.altitude_at(315.0), 1.5);
        assert_eq!(line.altitude_at(-45.0), 1.5);
        assert_eq!(line.altitude_at(720.0 + 90.0), 1.0);
    }

    #[test]
    fn combined_takes_the_highest_and_names_it() {
        let terrain = HorizonLine { altitude_deg: vec![2.0, 0.5], distance_m: vec![Some(9000.0), Some(1.0)] };
        let model = HorizonLine { altitude_deg: vec![1.0, 4.0], distance_m: vec![Some(5.0), Some(6.0)] };
        let c = CombinedHorizon::of(&[(HorizonSource::Model, &model), (HorizonSource::Terrain, &terrain)], 2);
        assert_eq!(c.line.altitude_deg, vec![2.0, 4.0]);
        assert_eq!(c.source, vec![HorizonSource::Terrain, HorizonSource::Model]);
        assert_eq!(c.line.distance_m, vec![Some(9000.0), Some(6.0)]);
        let none = CombinedHorizon::of(&[], 3);
        assert_eq!(none.line.altitude_deg, vec![0.0; 3]);
    }
}
