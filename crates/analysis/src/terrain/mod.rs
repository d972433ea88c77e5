//! The horizon of a terrain elevation model ([`scene::dem::Dem`]) around an observer, with
//! the Earth's curvature on the WGS 84 ellipsoid and terrestrial refraction.
//!
//! **Geometry.** For each azimuth α the terrain is sampled along the ellipsoid's normal
//! section from the observer's foot point ([`geodesy::NormalSection`]; it differs from the
//! geodesic by far less than a metre within 150 km). Distances `d` are arc lengths along it
//! (sums of 2.5-km chords, error < 1 mm). Refraction bends the line of sight with curvature
//! k/R; as usual in geodesy this is the same as a straight line over a sphere of effective
//! radius R' = R_α/(1−k) (W. Torge, J. Müller, *Geodesy*, 4th ed. 2012, §5.1.1; k = 0.13 after
//! C. F. Gauss, the common value for daytime land), with R_α the radius of curvature of the
//! normal section in α at the observer (Euler). The apparent altitude of a terrain point at
//! height h, seen from eye height h₀ (both metres above sea level), is then exactly
//!
//! ```text
//! alt = atan2((R'+h)·cos θ − (R'+h₀), (R'+h)·sin θ),   θ = d / R'
//! ```
//!
//! which to first order is atan((h − h₀ − d²(1−k)/(2R_α)) / d). Errors of the model: the
//! curvature of the section changes by < 3·10⁻⁴ of itself within 150 km (≤ 0.5 m of drop,
//! < 0.0002° at 150 km); heights above the geoid are used as heights above the ellipsoid, so
//! a change of the geoid undulation ΔN between observer and point adds ΔN/d (1 m over 10 km is
//! 0.006°); refraction itself varies (k from −1 to +1 near the ground at night and day).
//!
//! **Sampling.** Along each azimuth the samples start at `s` = `along_step_pixels` × the DEM's
//! finest pixel size and the step grows as max(s, d·Δα) (Δα the azimuth step in radians):
//! near the observer every cell is visited (no near cell is missed), far away the spacing
//! along the ray matches the spacing between rays (far cells are not oversampled). Heights
//! are bilinear ([`scene::dem::Raster::bilinear`]). Around the highest sample the interval
//! between its neighbours is resampled 32 times finer. A coarse pass (every 8th step) first
//! finds a real terrain point as a lower bound; then blocks of 32 × 32 cells whose highest
//! sample cannot rise above the altitude found so far are skipped whole (exact: no point of the
//! block could change the result). A ray stops at `radius_m`, where it
//! leaves every raster for good, or as soon as even the DEM's highest sample could no longer
//! rise above the altitude found (exact pruning). A feature narrower than the azimuth step
//! can fall between two rays (Δα·d: 131 m at 150 km for 0.05°); a sharp crest between two
//! samples is underestimated by at most its slope × half a step before the refinement. A ray
//! also stops after 20 km without data once it has seen terrain (it has left the DEM).
//!
//! **Measured accuracy** (tests/terrain.rs against tools/terrain-reference/exact_horizon.py,
//! 3″ tiles, 60 km): worst altitude error 0.0015° with the default step of 1 pixel, 0.0004°
//! with 0.25 pixel; the plane's dip agrees with the closed form acos(R'/(R'+h₀)) to < 0.002°.

pub mod geodesy;

use geodesy::{chord, radius_in_azimuth, NormalSection};
use rayon::prelude::*;
use scene::dem::Dem;
use scene::horizon_line::HorizonLine;

/// Settings of [`terrain_horizon`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerrainOptions {
    /// How far the terrain is searched, metres along the surface (default 150 km).
    pub radius_m: f64,
    /// Azimuth step, degrees (default 0.05°: 7200 samples); 360/step is rounded to a whole
    /// number of samples.
    pub step_deg: f64,
    /// Coefficient of terrestrial refraction k (default 0.13; 0 = no refraction).
    pub refraction_k: f64,
    /// Smallest step along a ray, in pixels of the DEM's finest raster (its smaller side;
    /// default 1).
    pub along_step_pixels: f64,
}

impl Default for TerrainOptions {
    fn default() -> Self {
        TerrainOptions { radius_m: 150_000.0, step_deg: 0.05, refraction_k: 0.13, along_step_pixels: 1.0 }
    }
}

/// Eye height above the ground assumed when none is given, metres.
pub const DEFAULT_EYE_HEIGHT_M: f64 = 1.7;

/// Why a terrain horizon cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TerrainError {
    /// A setting or coordinate outside its meaningful range.
    #[error("{what} = {value} is not allowed: {why}")]
    BadSetting {
        /// Which setting.
        what: &'static str,
        /// What was given.
        value: f64,
        /// What is allowed.
        why: &'static str,
    },
    /// The observer stands where the DEM has no data (needed for a height above the ground).
    #[error("the elevation model has no data at latitude {lat_deg}°, longitude {lon_deg}°: give the eye's elevation above sea level instead")]
    NoGround {
        /// Latitude, degrees.
        lat_deg: f64,
        /// Longitude, degrees.
        lon_deg: f64,
    },
}

/// Height of the ground (metres above sea level, as the DEM gives) at geodetic latitude and
/// longitude (degrees), bilinear; `None` outside the DEM or over voids.
pub fn ground_elevation(dem: &Dem, lat_deg: f64, lon_deg: f64) -> Option<f64> {
    dem.elevation_at(lat_deg, lon_deg)
}

/// [`terrain_horizon`] for an eye `height_above_ground_m` metres above the DEM's ground at the
/// observer ([`DEFAULT_EYE_HEIGHT_M`] is the usual value); an error where the DEM has no data.
pub fn terrain_horizon_above_ground(
    dem: &Dem,
    lat_deg: f64,
    lon_deg: f64,
    height_above_ground_m: f64,
    opts: &TerrainOptions,
) -> Result<HorizonLine, TerrainError> {
    let ground = ground_elevation(dem, lat_deg, lon_deg).ok_or(TerrainError::NoGround { lat_deg, lon_deg })?;
    terrain_horizon(dem, lat_deg, lon_deg, ground + height_above_ground_m, opts)
}

fn check(what: &'static str, value: f64, ok: bool, why: &'static str) -> Result<(), TerrainError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(TerrainError::BadSetting { what, value, why })
    }
}

/// The horizon of `dem` seen from geodetic latitude/longitude (degrees, WGS 84) with the eye
/// at `eye_elevation_m` metres above sea level: sample k at true azimuth k·360°/n (n =
/// round(360/step_deg)) holds the highest apparent altitude (degrees) of the terrain in that
/// azimuth and the distance (metres along the surface) of the point that makes it. Where a
/// ray meets no data at all the altitude is −90° and the distance `None`. See the module
/// documentation for the geometry and the sampling.
pub fn terrain_horizon(
    dem: &Dem,
    lat_deg: f64,
    lon_deg: f64,
    eye_elevation_m: f64,
    opts: &TerrainOptions,
) -> Result<HorizonLine, TerrainError> {
    check("latitude", lat_deg, lat_deg.abs() < 90.0, "between −90° and 90° (exclusive)")?;
    check("longitude", lon_deg, true, "a finite number of degrees")?;
    check("eye elevation", eye_elevation_m, eye_elevation_m.abs() < 1e5, "metres above sea level, |h| < 100 km")?;
    check("radius", opts.radius_m, opts.radius_m > 0.0 && opts.radius_m <= 2.0e6, "between 0 and 2000 km")?;
    check("azimuth step", opts.step_deg, opts.step_deg >= 0.001 && opts.step_deg <= 45.0, "between 0.001° and 45°")?;
    check(
        "refraction coefficient",
        opts.refraction_k,
        opts.refraction_k > -1.0 && opts.refraction_k < 1.0,
        "between −1 and 1",
    )?;
    check(
        "along-ray step",
        opts.along_step_pixels,
        opts.along_step_pixels >= 0.01 && opts.along_step_pixels <= 100.0,
        "between 0.01 and 100 pixels",
    )?;
    let n = ((360.0 / opts.step_deg).round() as usize).max(8);
    let ctx = Ray {
        dem,
        lat: lat_deg.to_radians(),
        lon: lon_deg.to_radians(),
        h0: eye_elevation_m,
        radius: opts.radius_m,
        k: opts.refraction_k,
        s_min: (opts.along_step_pixels * dem.resolution_m()).max(0.01),
        daz: std::f64::consts::TAU / n as f64,
        h_max: dem.max_elevation(),
    };
    let rows: Vec<(f64, Option<f64>)> = (0..n).into_par_iter().map(|k| ctx.trace(k as f64 * ctx.daz)).collect();
    Ok(HorizonLine { altitude_deg: rows.iter().map(|r| r.0).collect(), distance_m: rows.iter().map(|r| r.1).collect() })
}

/// The coarse pass of [`Ray::trace`] takes every this many steps.
const COARSE: f64 = 8.0;

/// Spacing of the exact section points along a ray (tangent-plane metres).
const NODE_SPACING_M: f64 = 2_500.0;

struct Ray<'a> {
    dem: &'a Dem,
    lat: f64,
    lon: f64,
    h0: f64,
    radius: f64,
    k: f64,
    s_min: f64,
    daz: f64,
    h_max: f64,
}

/// Exact section points of one ray: arc length, latitude, longitude (degrees).
struct Nodes {
    s: Vec<f64>,
    lat: Vec<f64>,
    lon: Vec<f64>,
}

/// Where the current segment lies in each raster: the pixel coordinates of its two ends.
struct SegmentCache {
    seg: usize,
    px: Vec<Option<[(f64, f64); 2]>>,
    last: usize,
}

impl Ray<'_> {
    fn nodes(&self, az: f64) -> Nodes {
        let sec = NormalSection::new(self.lat, self.lon, az);
        let (mut s, mut lat, mut lon) = (vec![0.0], vec![self.lat.to_degrees()], vec![self.lon.to_degrees()]);
        let mut prev = sec.point(0.0).2;
        let mut j = 1;
        while s[s.len() - 1] < self.radius + NODE_SPACING_M {
            let (la, lo, p) = sec.point(j as f64 * NODE_SPACING_M);
            s.push(s[s.len() - 1] + chord(prev, p));
            lat.push(la.to_degrees());
            lon.push(lo.to_degrees());
            prev = p;
            j += 1;
        }
        Nodes { s, lat, lon }
    }

    /// Where arc length `d` along the ray falls: the raster (index) whose bilinear cells
    /// cover it first and its fractional (column, row); `None` outside every raster.
    #[inline]
    fn locate(&self, nodes: &Nodes, cache: &mut SegmentCache, d: f64) -> Option<(usize, f64, f64)> {
        let mut j = cache.seg;
        while j + 2 < nodes.s.len() && nodes.s[j + 1] < d {
            j += 1;
        }
        while j > 0 && nodes.s[j] > d {
            j -= 1;
        }
        if j != cache.seg {
            cache.seg = j;
            cache.px.iter_mut().for_each(|p| *p = None);
        }
        let u = (d - nodes.s[j]) / (nodes.s[j + 1] - nodes.s[j]);
        let rasters = self.dem.rasters();
        // Fast path: the raster of the last hit, its segment ends already projected.
        if let Some([a, b]) = cache.px[cache.last] {
            let (c, rr) = (a.0 + u * (b.0 - a.0), a.1 + u * (b.1 - a.1));
            if rasters[cache.last].covers(c, rr) {
                return Some((cache.last, c, rr));
            }
        }
        for (i, r) in rasters.iter().enumerate() {
            let [a, b] = *cache.px[i].get_or_insert_with(|| {
                [r.pixel_of(nodes.lat[j], nodes.lon[j]), r.pixel_of(nodes.lat[j + 1], nodes.lon[j + 1])]
            });
            let (c, rr) = (a.0 + u * (b.0 - a.0), a.1 + u * (b.1 - a.1));
            if r.covers(c, rr) {
                cache.last = i;
                return Some((i, c, rr));
            }
        }
        None
    }

    /// Terrain height (metres) at arc length `d` along the ray, `None` where no raster has data.
    fn height(&self, nodes: &Nodes, cache: &mut SegmentCache, d: f64) -> Option<f64> {
        let (i, c, rr) = self.locate(nodes, cache, d)?;
        self.dem.rasters()[i].bilinear(c, rr).map(f64::from)
    }

    /// The arc length where the ray leaves block (`bc`, `br`) of raster `i` (or the current
    /// segment, whichever comes first), from the segment ends [`Ray::locate`] projected.
    fn block_exit(&self, nodes: &Nodes, cache: &SegmentCache, i: usize, bc: usize, br: usize) -> f64 {
        let j = cache.seg;
        let Some([a, b]) = cache.px[i] else {
            return nodes.s[j + 1];
        };
        let bs = scene::dem::Raster::BLOCK as f64;
        let exit = |p0: f64, p1: f64, k: usize| {
            let dp = p1 - p0;
            if dp > 0.0 {
                ((k as f64 + 1.0) * bs - p0) / dp
            } else if dp < 0.0 {
                (k as f64 * bs - p0) / dp
            } else {
                f64::INFINITY
            }
        };
        let u = exit(a.0, b.0, bc).min(exit(a.1, b.1, br)).min(1.0);
        nodes.s[j] + u * (nodes.s[j + 1] - nodes.s[j])
    }

    /// The highest tan(altitude) any point of height ≤ `h` can have between arc lengths `d0`
    /// and `d1`: t(d) falls with d where h ≥ h₀ and peaks near √(2R'(h₀ − h)) otherwise.
    fn bound(&self, rp: f64, h: f64, d0: f64, d1: f64) -> f64 {
        let d = if h >= self.h0 { d0 } else { (2.0 * rp * (self.h0 - h)).sqrt().clamp(d0, d1) };
        self.tan_alt(rp, d, h)
    }

    /// tan(apparent altitude) of height `h` at arc length `d` over the effective sphere `rp`.
    #[inline]
    fn tan_alt(&self, rp: f64, d: f64, h: f64) -> f64 {
        let (num, den) = self.tan_alt_parts(rp, d, h);
        num / den
    }

    /// Numerator and (positive) denominator of [`Ray::tan_alt`]: (R'+h)·cos θ − (R'+h₀) and
    /// (R'+h)·sin θ, with 1 − cos θ and sin θ by their series to θ⁶ and θ⁵ (θ ≤ 0.3 rad
    /// within 2000 km: relative error < 10⁻⁷ of the drop there, < 10⁻¹² within 150 km).
    #[inline]
    fn tan_alt_parts(&self, rp: f64, d: f64, h: f64) -> (f64, f64) {
        let th = d / rp;
        let t2 = th * th;
        let one_minus_cos = t2 * (0.5 - t2 * (1.0 / 24.0 - t2 / 720.0));
        let sin = th * (1.0 - t2 * (1.0 / 6.0 - t2 / 120.0));
        ((h - self.h0) - (rp + h) * one_minus_cos, (rp + h) * sin)
    }

    /// (altitude degrees, distance metres) of the horizon in azimuth `az` (radians).
    fn trace(&self, az: f64) -> (f64, Option<f64>) {
        let rp = radius_in_azimuth(self.lat, az) / (1.0 - self.k);
        let nodes = self.nodes(az);
        let mut cache = SegmentCache { seg: 0, px: vec![None; self.dem.rasters().len()], last: 0 };
        // Beyond this distance the bound for the DEM's highest point only falls.
        let d_peak = (2.0 * rp * (self.h0 - self.h_max).max(0.0)).sqrt() * 1.05;
        let (mut best_t, mut best) = (f64::NEG_INFINITY, None::<(f64, f64, f64)>);
        // A coarse pass (every COARSE-th step) first: its best is a real terrain point, so
        // the fine pass can skip every block that cannot rise above it from the start.
        let mut d = self.s_min;
        while d <= self.radius {
            let step = self.s_min.max(d * self.daz);
            if let Some((ri, c, rr)) = self.locate(&nodes, &mut cache, d) {
                // Read the sample only when its block's highest point could beat the best.
                let b = scene::dem::Raster::BLOCK;
                let r = &self.dem.rasters()[ri];
                let h_blk = f64::from(r.block_max(c as usize / b, rr as usize / b));
                if h_blk > f64::NEG_INFINITY && self.tan_alt(rp, d, h_blk) > best_t {
                    if let Some(h) = r.bilinear(c, rr) {
                        let (num, den) = self.tan_alt_parts(rp, d, f64::from(h));
                        if num > best_t * den {
                            best_t = num / den;
                            best = Some((d, d - step, d + step));
                        }
                    }
                }
            }
            if d > d_peak && self.h_max.is_finite() && self.tan_alt(rp, d, self.h_max) < best_t {
                break;
            }
            d += COARSE * step;
        }
        let (mut prev_d, mut d, mut i, mut misses) = (0.0, self.s_min, 0u32, 0u32);
        let mut block = (usize::MAX, 0, 0);
        let rasters = self.dem.rasters();
        while d <= self.radius {
            let step = self.s_min.max(d * self.daz);
            match self.locate(&nodes, &mut cache, d) {
                Some((ri, c, rr)) => {
                    misses = 0;
                    let b = scene::dem::Raster::BLOCK;
                    let here = (ri, c as usize / b, rr as usize / b);
                    if here != block {
                        // Entering a block: skip it when even its highest sample stays below.
                        block = here;
                        let h_blk = f64::from(rasters[ri].block_max(here.1, here.2));
                        let exit = self.block_exit(&nodes, &cache, ri, here.1, here.2);
                        if h_blk == f64::NEG_INFINITY || self.bound(rp, h_blk, d, exit) < best_t - 1e-12 {
                            prev_d = d;
                            d = exit.max(d) + 1e-3;
                            continue;
                        }
                    }
                    if let Some(h) = rasters[ri].bilinear(c, rr) {
                        // t > best_t without the division: numerator > best_t · denominator.
                        let (num, den) = self.tan_alt_parts(rp, d, f64::from(h));
                        if num > best_t * den {
                            best_t = num / den;
                            best = Some((d, prev_d, d + step));
                        }
                    }
                }
                None => misses += 1,
            }
            i += 1;
            if i % 32 == 0 && d > d_peak && self.h_max.is_finite() && self.tan_alt(rp, d, self.h_max) < best_t {
                break;
            }
            // Off every raster for 20 km after data: nothing further along (rasters are blocks
            // of the sphere around the observer, a ray leaves their union once).
            if misses > 0 && best.is_some() && misses as f64 * step > 20_000.0 {
                break;
            }
            prev_d = d;
            d += step;
        }
        let Some((mut bd, lo, hi)) = best else {
            return (-90.0, None);
        };
        for q in 1..32 {
            let dq = lo + (hi - lo) * q as f64 / 32.0;
            if dq <= 0.0 || dq > self.radius {
                continue;
            }
            if let Some(h) = self.height(&nodes, &mut cache, dq) {
                let t = self.tan_alt(rp, dq, h);
                if t > best_t {
                    best_t = t;
                    bd = dq;
                }
            }
        }
        (best_t.atan().to_degrees(), Some(bd))
    }
}
