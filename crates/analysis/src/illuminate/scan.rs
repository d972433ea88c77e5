//! The scan of one chunk of the span (at most a day): coarse samples, bisection of every
//! transition, the highest altitude of every lit run.

use super::{IlluminateOptions, Piece};
use crate::geometry::Geometry;
use crate::track::{Place, Track};
use glam::{DVec3, Vec3};

/// Points on each ring of the disc tested when its centre is hidden.
const RIM: usize = 12;

/// Seconds per day.
const DAY_S: f64 = 86_400.0;

/// What a chunk scan needs besides the track.
pub(super) struct Probe<'a> {
    pub(super) geometry: &'a Geometry,
    /// Ray origin: the target point (world metres, f32 for the BVH).
    pub(super) point: Vec3,
    /// Unit surface normal, world frame, if one was given.
    pub(super) normal: Option<DVec3>,
    /// Offset of shadow rays off the surface, metres.
    pub(super) offset: f32,
    /// Lowest apparent altitude of the upper limb, radians.
    pub(super) threshold: f64,
}

impl Probe<'_> {
    /// Is any part of the body's disc at `p` seen from the target? Cheap tests first: the
    /// upper limb above the threshold, then one shadow ray toward the apparent centre; when that
    /// ray is hidden (below the threshold, behind the surface or blocked), the upper limb and
    /// [`RIM`] points around the rim and halfway in, so a sunrise over open ground or a beam
    /// that only grazes an edge counts from its first sliver, as sunrise does in `astro`'s
    /// events (upper limb).
    pub(super) fn lit(&self, p: &Place) -> bool {
        if p.limb_altitude < self.threshold {
            return false;
        }
        let l = DVec3::from_array(p.direction);
        if self.visible(l) {
            return true;
        }
        if p.semidiameter <= 0.0 {
            return false;
        }
        // The rim and a ring halfway in, starting at the top of the disc (toward the zenith).
        let up = (DVec3::Z - l * l.z).normalize_or(l.any_orthonormal_vector());
        let side = l.cross(up);
        for ring in [0.999, 0.5] {
            let r = p.semidiameter * ring;
            for k in 0..RIM {
                let a = k as f64 * std::f64::consts::TAU / RIM as f64;
                let d = (l * r.cos() + (up * a.cos() + side * a.sin()) * r.sin()).normalize();
                if self.visible(d) {
                    return true;
                }
            }
        }
        false
    }

    /// Is the direction `d` (unit, world) of the body's disc above the threshold, in front of
    /// the surface and not blocked?
    fn visible(&self, d: DVec3) -> bool {
        if d.z.clamp(-1.0, 1.0).asin() < self.threshold {
            return false;
        }
        let origin = match self.normal {
            Some(n) if n.dot(d) <= 0.0 => return false,
            Some(n) => self.point + n.as_vec3() * self.offset,
            None => self.point + d.as_vec3() * self.offset,
        };
        !self.geometry.blocked(origin, d.as_vec3())
    }

    /// The fraction of the disc (angular radius `p.semidiameter`, radians) that reaches the
    /// target: `samples` directions spread area-uniformly over the disc (a Vogel spiral, as
    /// [`scene::light_visibility::SceneOccluder::lit_fraction`]), each counted when it is above
    /// the apparent altitude threshold, on the front of the surface and not blocked. A point
    /// body (radius 0 or `samples ≤ 1`) gives 0 or 1.
    pub(super) fn fraction(&self, p: &Place, samples: u32) -> f64 {
        let l = DVec3::from_array(p.direction);
        if samples <= 1 || p.semidiameter <= 0.0 {
            return if self.visible(l) { 1.0 } else { 0.0 };
        }
        let lit =
            scene::light_visibility::disc_directions(l, p.semidiameter, samples).filter(|d| self.visible(*d)).count();
        lit as f64 / samples as f64
    }
}

/// Scans [a, b] (UT) with the fitted `track` and returns the lit runs in it.
pub(super) fn scan_chunk(track: &Track, probe: &Probe, a: f64, b: f64, opts: &IlluminateOptions) -> (Vec<Piece>, u64) {
    let step = opts.step_s / DAY_S;
    let tol = opts.tolerance_s / DAY_S;
    let n = ((b - a) / step).ceil().max(1.0) as usize;
    let mut samples = 0u64;
    let mut eval = |t: f64| {
        samples += 1;
        let p = track.at(t);
        (probe.lit(&p), p)
    };
    let mut pieces: Vec<Piece> = Vec::new();
    let (mut lit0, p0) = eval(a);
    let mut t0 = a;
    // The open run: (start, start is the chunk start, best sample (t, altitude)).
    let mut run: Option<(f64, bool, (f64, f64))> = lit0.then_some((a, true, (a, p0.altitude)));
    for i in 1..=n {
        let t1 = if i == n { b } else { a + i as f64 * step };
        let (lit1, p1) = eval(t1);
        if lit1 != lit0 {
            // Bisect the transition to the tolerance.
            let (mut lo, mut hi) = (t0, t1);
            while hi - lo > tol {
                let mid = 0.5 * (lo + hi);
                if eval(mid).0 == lit0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let tc = 0.5 * (lo + hi);
            if lit1 {
                run = Some((tc, false, (t1, p1.altitude)));
            } else if let Some((s, open, best)) = run.take() {
                pieces.push(finish(track, s, open, tc, false, best, step));
            }
        } else if let Some(r) = run.as_mut() {
            if lit1 && p1.altitude > r.2 .1 {
                r.2 = (t1, p1.altitude);
            }
        }
        (lit0, t0) = (lit1, t1);
    }
    if let Some((s, open, best)) = run {
        pieces.push(finish(track, s, open, b, true, best, step));
    }
    (pieces, samples)
}

/// A lit run [s, e] with its highest altitude refined by golden-section search around the
/// best coarse sample (the apparent altitude is smooth; its maximum over the run is at an end
/// or at a local maximum within a step of the best sample).
fn finish(track: &Track, s: f64, start_open: bool, e: f64, end_open: bool, best: (f64, f64), step: f64) -> Piece {
    let alt = |t: f64| track.at(t).altitude;
    let (mut lo, mut hi) = ((best.0 - step).max(s), (best.0 + step).min(e));
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut fc, mut fd) = (alt(c), alt(d));
    while hi - lo > 0.1 / DAY_S {
        if fc > fd {
            hi = d;
            d = c;
            fd = fc;
            c = hi - g * (hi - lo);
            fc = alt(c);
        } else {
            lo = c;
            c = d;
            fc = fd;
            d = lo + g * (hi - lo);
            fd = alt(d);
        }
    }
    let mut best_t = 0.5 * (lo + hi);
    for t in [s, e, best.0] {
        if alt(t) > alt(best_t) {
            best_t = t;
        }
    }
    let p = track.at(best_t);
    Piece { start: s, end: e, start_open, end_open, max_t: best_t, max_alt: p.altitude, max_az: p.azimuth }
}
