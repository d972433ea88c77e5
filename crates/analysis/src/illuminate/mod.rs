//! `scenery3d illuminate`: when does a body light a point of the scene?
//!
//! "Lit" at an instant (UT) means all of:
//! 1. the body's **upper limb** (the centre for a planet) has an apparent (refracted)
//!    topocentric altitude of at least max(`min_altitude_deg`, 0°): the rise/set rule of
//!    [`astro::events`], (h + s) + R(h + s) ≥ 0 with Sæmundsson's refraction;
//! 2. with a surface normal, the surface faces the body: n · l > 0, l the unit vector toward
//!    the apparent centre (world frame);
//! 3. a shadow ray from the target toward the **apparent centre** meets no caster of the scene
//!    (exact ray casting against the BVH, alpha holes let light through; the ray starts
//!    [`scene::light_visibility::SceneOccluder::offset`] off the surface, along the normal
//!    or, without one, along the ray).
//!
//! So the astronomical horizon uses the upper limb (an open plane is lit exactly from sunrise
//! to sunset as the almanacs define them) while the model's own horizon uses the centre (a
//! beam through a gate starts when the centre of the disc clears its edge; the lit fraction of
//! the disc at both ends tells a grazing beam from a full one). Near the astronomical horizon
//! the centre ray points up to ~0.3° below it: terrain that reaches to the model's edge can
//! then delay the first light by the time the centre needs to rise above that terrain.
//!
//! Search: the span is cut into chunks of one day (processed in parallel with rayon); in each
//! the body's place is fitted ([`crate::track`]) and sampled every `step_s` (so no lit interval
//! longer than the step is missed), and every change between lit and unlit is bisected to
//! `tolerance_s`. Below the threshold, or with the surface facing away, no ray is cast.
//!
//! Times are UT1 Julian dates (CONVENTIONS.md); angles in the results are degrees, azimuth
//! from true north through east, altitude apparent (refracted), of the disc's centre.

mod scan;

use crate::error::AnalysisError;
use crate::geometry::{Geometry, TargetCheck};
use crate::track::{place_exact, Station, Track, MAX_SEGMENT_DAYS};
use astro::delta_t::DeltaTModel;
use astro::ephem::Body;
use astro::time::{check_range, julian_epoch};
use astro::topocentric::{Atmosphere, Observer};
use glam::DVec3;
use rayon::prelude::*;
use scan::{scan_chunk, Probe};
use std::sync::atomic::{AtomicU64, Ordering};

/// Settings of [`lit_intervals`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IlluminateOptions {
    /// The light: Sun, Moon, Venus (any body works; only the Sun and the Moon have a disc).
    pub body: Body,
    /// Lowest apparent altitude of the upper limb that counts, degrees; values below 0 are
    /// taken as 0 (the astronomical horizon).
    pub min_altitude_deg: f64,
    /// Coarse step, seconds (default 60): no lit interval longer than this is missed.
    pub step_s: f64,
    /// Bisection tolerance of every start and end, seconds (default 0.25).
    pub tolerance_s: f64,
    /// Rays over the disc for the lit fraction at the ends of an interval (default 256).
    pub disc_samples: u32,
    /// Refraction conditions (default 1010 hPa, 10 °C).
    pub atmosphere: Atmosphere,
    /// ΔT model.
    pub delta_t: DeltaTModel,
    /// Refuse a target inside solid geometry ([`AnalysisError::TargetInsideGeometry`]);
    /// when false, such a target is only warned about.
    pub refuse_inside: bool,
}

impl Default for IlluminateOptions {
    fn default() -> Self {
        IlluminateOptions {
            body: Body::Sun,
            min_altitude_deg: 0.0,
            step_s: 60.0,
            tolerance_s: 0.25,
            disc_samples: 256,
            atmosphere: Atmosphere::default(),
            delta_t: DeltaTModel::Smh2016,
            refuse_inside: true,
        }
    }
}

/// The point whose light is asked about.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// Position, world frame (x = East, y = North, z = Up), metres. From grid E, N, H with
    /// `scene.info.grid_frame().grid_to_world`.
    pub world: DVec3,
    /// Outward surface normal, world frame (any length), or `None` for a point that takes
    /// light from every direction (an eye, a free-standing marker).
    pub normal: Option<DVec3>,
}

/// One interval of light.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LitInterval {
    /// Start, Julian date UT (to `tolerance_s`); the span's start when `starts_at_span_start`.
    pub start_jd_ut: f64,
    /// End, Julian date UT; the span's end when `ends_at_span_end`.
    pub end_jd_ut: f64,
    /// Length, seconds.
    pub duration_s: f64,
    /// True when the target was already lit at the span's start (the real start is earlier).
    pub starts_at_span_start: bool,
    /// True when the target is still lit at the span's end.
    pub ends_at_span_end: bool,
    /// Fraction of the disc reaching the target at the start, [0, 1] (0 or 1 for a planet).
    pub start_lit_fraction: f64,
    /// The same at the end.
    pub end_lit_fraction: f64,
    /// Azimuth of the body at the start, degrees.
    pub start_azimuth_deg: f64,
    /// Apparent altitude of the centre at the start, degrees.
    pub start_altitude_deg: f64,
    /// Azimuth at the end, degrees.
    pub end_azimuth_deg: f64,
    /// Apparent altitude at the end, degrees.
    pub end_altitude_deg: f64,
    /// Highest apparent altitude of the centre within the interval, degrees.
    pub max_altitude_deg: f64,
    /// When it is reached, Julian date UT.
    pub max_altitude_jd_ut: f64,
    /// Azimuth then, degrees.
    pub max_altitude_azimuth_deg: f64,
    /// 1-σ uncertainty of the start and end in UT from ΔT's uncertainty at the start, seconds
    /// (see [`Illumination::time_uncertainty_s`]).
    pub time_uncertainty_s: f64,
}

/// The result of [`lit_intervals`] (the CLI formats the Julian dates as UT strings).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Illumination {
    /// CONVENTIONS.md name of the body.
    pub body: String,
    /// The target, world frame, metres.
    pub target_world: [f64; 3],
    /// The unit normal used, world frame.
    pub normal_world: Option<[f64; 3]>,
    /// The span, Julian dates UT.
    pub from_jd_ut: f64,
    /// End of the span.
    pub to_jd_ut: f64,
    /// Coarse step used, seconds.
    pub step_s: f64,
    /// The intervals, in time order.
    pub intervals: Vec<LitInterval>,
    /// ΔT (TT − UT1) at the middle of the span, seconds.
    pub delta_t_s: f64,
    /// Its 1-σ uncertainty, seconds.
    pub delta_t_sigma_s: f64,
    /// 1-σ uncertainty of every reported UT instant, seconds: the larger of ΔT's σ at the
    /// span's two ends. A given sky geometry (the body's place relative to the horizon) happens
    /// at a given Earth rotation angle, which is a function of UT1 = TT − ΔT, while the body
    /// moves in TT: an error δ in ΔT moves the Earth's rotation against the sky by δ, so the
    /// UT instant of every beam shifts by δ (the body's own motion in that time, 0.3 % of
    /// the rotation for the Sun and 3.7 % for the Moon, is neglected). Shifts in the times of
    /// the intervals, not in their days or azimuths, as long as the shift is small compared
    /// to a day; for 4900 BCE σ ≈ 0.9 h.
    pub time_uncertainty_s: f64,
    /// What the probe rays found about the target.
    pub target_check: TargetCheck,
    /// Things worth telling (a target outside the scene's bounds, ...).
    pub warnings: Vec<String>,
    /// Instants evaluated (coarse samples and bisection steps).
    pub samples: u64,
}

/// A lit run within one chunk (internal).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Piece {
    start: f64,
    end: f64,
    start_open: bool,
    end_open: bool,
    max_t: f64,
    max_alt: f64,
    max_az: f64,
}

/// A progress callback: (chunks done, chunks in all). Called from worker threads.
pub type Progress<'a> = &'a (dyn Fn(u64, u64) + Sync);

fn check_span(from: f64, to: f64) -> Result<(), AnalysisError> {
    if !(from.is_finite() && to.is_finite() && to > from) {
        return Err(AnalysisError::EmptySpan { from, to });
    }
    for jd in [from, to] {
        check_range(jd, "UT").map_err(|_| AnalysisError::OutOfRange { jd, year: julian_epoch(jd) })?;
    }
    Ok(())
}

fn check_options(o: &IlluminateOptions) -> Result<(), AnalysisError> {
    let bad = |what, value, why| Err(AnalysisError::BadSetting { what, value, why });
    if !(o.step_s.is_finite() && o.step_s > 0.0 && o.step_s <= 3600.0) {
        return bad("step", o.step_s, "give seconds in (0, 3600]");
    }
    if !(o.tolerance_s.is_finite() && o.tolerance_s >= 1e-3 && o.tolerance_s <= o.step_s) {
        return bad("tolerance", o.tolerance_s, "give seconds between 0.001 and the step");
    }
    if !(o.min_altitude_deg.is_finite() && o.min_altitude_deg <= 90.0) {
        return bad("min-altitude", o.min_altitude_deg, "give degrees up to 90");
    }
    if o.disc_samples > 65_536 {
        return bad("disc samples", o.disc_samples as f64, "give at most 65536");
    }
    Ok(())
}

/// Every interval between `from_jd_ut` and `to_jd_ut` (UT Julian dates) during which
/// `opts.body` lights `target` in `geometry`, for an observer at `observer` (the scene's
/// location: the geodetic place of the world origin; the target's few metres or hundreds of
/// metres of offset from it change the sky by well under an arcsecond per 30 m and are
/// neglected). See the module documentation for the definition of "lit" and the search.
///
/// `progress`, if given, is called with (chunks done, chunks in all) as the days are done.
///
/// Errors: an empty or reversed span, a span outside −5000 … +5000, non-finite target or
/// normal (or a zero normal), settings out of range, and (with `opts.refuse_inside`) a target
/// inside solid geometry. A body that never lights the target gives an empty list.
pub fn lit_intervals(
    geometry: &Geometry,
    observer: &Observer,
    target: &Target,
    from_jd_ut: f64,
    to_jd_ut: f64,
    opts: &IlluminateOptions,
    progress: Option<Progress>,
) -> Result<Illumination, AnalysisError> {
    check_span(from_jd_ut, to_jd_ut)?;
    check_options(opts)?;
    if !target.world.is_finite() {
        return Err(AnalysisError::NotFinite { what: "the target", value: target.world.to_array() });
    }
    let normal = match target.normal {
        None => None,
        Some(n) => match n.try_normalize() {
            Some(u) => Some(u),
            None => return Err(AnalysisError::NotFinite { what: "the normal (non-zero)", value: n.to_array() }),
        },
    };
    let check = geometry.check_target(target.world);
    let mut warnings = Vec::new();
    if check.inside_geometry {
        let w = target.world;
        let e = AnalysisError::TargetInsideGeometry {
            x: w.x,
            y: w.y,
            z: w.z,
            back: check.back_face_hits,
            hits: check.hits,
        };
        if opts.refuse_inside {
            return Err(e);
        }
        warnings.push(e.to_string());
    }
    if check.outside_bounds {
        let b = geometry.bounds();
        warnings.push(format!(
            "the target (world {:.2}, {:.2}, {:.2} m) lies outside the scene's bounds ({:.1} … {:.1}, {:.1} … {:.1}, \
             {:.1} … {:.1} m): only the model's geometry can shadow it",
            target.world.x, target.world.y, target.world.z, b.min[0], b.max[0], b.min[1], b.max[1], b.min[2], b.max[2]
        ));
    }
    let station = Station::new(observer, opts.atmosphere);
    let probe = Probe {
        geometry,
        point: target.world.as_vec3(),
        normal,
        offset: geometry.occluder().offset(),
        threshold: opts.min_altitude_deg.max(0.0).to_radians(),
    };
    let n_chunks = ((to_jd_ut - from_jd_ut) / MAX_SEGMENT_DAYS).ceil().max(1.0) as u64;
    let done = AtomicU64::new(0);
    let per_chunk: Vec<(Vec<Piece>, u64)> = (0..n_chunks)
        .into_par_iter()
        .map(|k| {
            let a = from_jd_ut + k as f64 * MAX_SEGMENT_DAYS;
            let b = (a + MAX_SEGMENT_DAYS).min(to_jd_ut);
            let track = Track::new(opts.body, a, b, station, opts.delta_t);
            let r = scan_chunk(&track, &probe, a, b, opts);
            let d = done.fetch_add(1, Ordering::Relaxed) + 1;
            if let Some(p) = progress {
                p(d, n_chunks);
            }
            r
        })
        .collect();
    let samples = per_chunk.iter().map(|c| c.1).sum();
    let merged = merge(per_chunk.into_iter().flat_map(|c| c.0));
    let (dt0, dt1) = (opts.delta_t.at_ut(from_jd_ut), opts.delta_t.at_ut(to_jd_ut));
    let mid = opts.delta_t.at_ut(0.5 * (from_jd_ut + to_jd_ut));
    let disc = if matches!(opts.body, Body::Sun | Body::Moon) { opts.disc_samples } else { 1 };
    let intervals = merged
        .iter()
        .map(|p| {
            let ps = place_exact(opts.body, &station, p.start, opts.delta_t);
            let pe = place_exact(opts.body, &station, p.end, opts.delta_t);
            LitInterval {
                start_jd_ut: p.start,
                end_jd_ut: p.end,
                duration_s: (p.end - p.start) * 86_400.0,
                starts_at_span_start: p.start_open && p.start <= from_jd_ut,
                ends_at_span_end: p.end_open && p.end >= to_jd_ut,
                start_lit_fraction: probe.fraction(&ps, disc),
                end_lit_fraction: probe.fraction(&pe, disc),
                start_azimuth_deg: ps.azimuth.to_degrees(),
                start_altitude_deg: ps.altitude.to_degrees(),
                end_azimuth_deg: pe.azimuth.to_degrees(),
                end_altitude_deg: pe.altitude.to_degrees(),
                max_altitude_deg: p.max_alt.to_degrees(),
                max_altitude_jd_ut: p.max_t,
                max_altitude_azimuth_deg: p.max_az.to_degrees(),
                time_uncertainty_s: opts.delta_t.at_ut(p.start).sigma_s,
            }
        })
        .collect();
    Ok(Illumination {
        body: opts.body.name().to_string(),
        target_world: target.world.to_array(),
        normal_world: normal.map(|n| n.to_array()),
        from_jd_ut,
        to_jd_ut,
        step_s: opts.step_s,
        intervals,
        delta_t_s: mid.seconds,
        delta_t_sigma_s: mid.sigma_s,
        time_uncertainty_s: dt0.sigma_s.max(dt1.sigma_s),
        target_check: check,
        warnings,
        samples,
    })
}

/// Joins the runs of consecutive chunks that meet at a chunk boundary (lit on both sides).
fn merge(pieces: impl Iterator<Item = Piece>) -> Vec<Piece> {
    let mut out: Vec<Piece> = Vec::new();
    for p in pieces {
        if let Some(last) = out.last_mut() {
            if last.end_open && p.start_open && (p.start - last.end).abs() < 1e-9 {
                last.end = p.end;
                last.end_open = p.end_open;
                if p.max_alt > last.max_alt {
                    (last.max_t, last.max_alt, last.max_az) = (p.max_t, p.max_alt, p.max_az);
                }
                continue;
            }
        }
        out.push(p);
    }
    out
}

/// The light of one civil day on the target (`scenery3d illuminate --each-day`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DayLight {
    /// The day's start (local midnight), Julian date UT.
    pub day_start_jd_ut: f64,
    /// First moment of light within the day (and the span), Julian date UT.
    pub first_light_jd_ut: Option<f64>,
    /// Last moment of light within the day.
    pub last_light_jd_ut: Option<f64>,
    /// Total time lit within the day, seconds.
    pub lit_s: f64,
    /// Number of intervals that touch the day.
    pub intervals: u32,
    /// The part of the day inside the searched span, seconds (86 400 for a whole day; less for
    /// the first and last day when the span starts or ends within them: "no light" then only
    /// holds for that part).
    pub covered_s: f64,
}

impl DayLight {
    /// Whether the searched span covers the whole day (to within a second).
    pub fn whole_day(&self) -> bool {
        self.covered_s >= 86_399.0
    }
}

/// Splits an [`Illumination`] into civil days: the days start at local midnight, local time
/// being UT + `utc_offset_s` (seconds; e.g. 3600 for CET, or the scene's local mean time
/// `longitude / 15° · 3600 s`), from the midnight at or before the span's start to the last
/// one before its end. Every day of the span is listed, lit or not.
pub fn each_day(illum: &Illumination, utc_offset_s: f64) -> Vec<DayLight> {
    let off = if utc_offset_s.is_finite() { utc_offset_s / 86_400.0 } else { 0.0 };
    // JD of local 0h: JD + 0.5 is an integer at 0h UT.
    let first = (illum.from_jd_ut + off + 0.5).floor() - 0.5 - off;
    let n = ((illum.to_jd_ut - first).ceil().max(1.0)) as usize;
    let mut out = Vec::with_capacity(n);
    let mut k0 = 0usize;
    for d in 0..n {
        let (a, b) = (first + d as f64, first + d as f64 + 1.0);
        let covered_s = ((b.min(illum.to_jd_ut) - a.max(illum.from_jd_ut)) * 86_400.0).clamp(0.0, 86_400.0);
        let mut day = DayLight {
            day_start_jd_ut: a,
            first_light_jd_ut: None,
            last_light_jd_ut: None,
            lit_s: 0.0,
            intervals: 0,
            covered_s,
        };
        while k0 < illum.intervals.len() && illum.intervals[k0].end_jd_ut <= a {
            k0 += 1;
        }
        for iv in illum.intervals[k0..].iter().take_while(|iv| iv.start_jd_ut < b) {
            let (s, e) = (iv.start_jd_ut.max(a), iv.end_jd_ut.min(b));
            if e <= s {
                continue;
            }
            day.first_light_jd_ut.get_or_insert(s);
            day.last_light_jd_ut = Some(e);
            day.lit_s += (e - s) * 86_400.0;
            day.intervals += 1;
        }
        out.push(day);
    }
    out
}
