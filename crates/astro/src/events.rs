//! Events: rising, setting and transit of any body, twilights, solstices and equinoxes, and
//! lunar standstills.
//!
//! - Rise and set: the upper limb of the Sun and the Moon (the centre of the planets) on the
//!   astronomical horizon with refraction: (h + s) + R(h + s) = 0, with h the topocentric airless
//!   altitude of the centre, s the topocentric semidiameter and R Sæmundsson's refraction at the
//!   limb's altitude ([`crate::topocentric::Atmosphere`]). With the default atmosphere this puts
//!   the Sun's centre at h = −0.84°, the almanacs' −50′ to within 0.01°.
//! - Transit: the upper culmination, when the body crosses the meridian moving west (the east
//!   component of its topocentric direction goes from positive to negative).
//! - Twilights: the Sun's centre, airless, at −6°, −12°, −18° (civil, nautical, astronomical).
//! - Equinoxes and solstices: the Sun's geocentric apparent ecliptic longitude (true ecliptic
//!   and equinox of date) at 0°, 90°, 180°, 270°.
//! - Lunar standstills: the peak (major) and trough (minor) of the 18.6-year envelope of the
//!   Moon's monthly extremes of geocentric apparent declination, smoothed over one eclipse year
//!   to remove the 173-day wobble ([`lunar_standstills`]).
//!
//! Search: coarse steps (30 minutes for rise, set, transit and twilights; 5 days for seasons;
//! 1 day for the Moon's declination) that cannot miss an event separated from the next by more
//! than the step, then Brent's method to 0.1 s (golden section for extremes). Times are computed in
//! UT with ΔT from the chosen model. Rise, set, transit, twilights and standstills read the
//! body's place from a [`Track`] fitted once over the span (Chebyshev segments of the
//! geocentric apparent place, < 0.001″ from the direct computation), so each of the ~100 000
//! evaluations of a year costs tens of nanoseconds instead of a series evaluation.

use crate::delta_t::DeltaTModel;
use crate::ephem::{apparent, Body, Epoch};
use crate::search::{crossings, crossings_sampled, maxima};
use crate::sky::topocentric;
use crate::topocentric::{Atmosphere, Observer};
use crate::track::{Site, Track, TrackPoint};

/// The kind of an event (CONVENTIONS.md names via [`EventKind::name`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// The upper limb (centre for planets) appears.
    Rise,
    /// The upper limb disappears.
    Set,
    /// Upper culmination.
    Transit,
    /// Sun at −6° in the morning.
    CivilDawn,
    /// Sun at −6° in the evening.
    CivilDusk,
    /// Sun at −12° in the morning.
    NauticalDawn,
    /// Sun at −12° in the evening.
    NauticalDusk,
    /// Sun at −18° in the morning.
    AstronomicalDawn,
    /// Sun at −18° in the evening.
    AstronomicalDusk,
    /// Sun's apparent longitude 0°.
    MarchEquinox,
    /// 90°.
    JuneSolstice,
    /// 180°.
    SeptemberEquinox,
    /// 270°.
    DecemberSolstice,
    /// Peak of the Moon's 18.6-year declination envelope.
    MajorStandstill,
    /// Trough of it.
    MinorStandstill,
    /// The upper limb's first gleam over a real horizon (a landscape, a terrain, the model).
    HorizonRise,
    /// The upper limb's last gleam over a real horizon.
    HorizonSet,
}

impl EventKind {
    /// The CONVENTIONS.md name.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Rise => "rise",
            EventKind::Set => "set",
            EventKind::Transit => "transit",
            EventKind::CivilDawn => "civil_dawn",
            EventKind::CivilDusk => "civil_dusk",
            EventKind::NauticalDawn => "nautical_dawn",
            EventKind::NauticalDusk => "nautical_dusk",
            EventKind::AstronomicalDawn => "astronomical_dawn",
            EventKind::AstronomicalDusk => "astronomical_dusk",
            EventKind::MarchEquinox => "march_equinox",
            EventKind::JuneSolstice => "june_solstice",
            EventKind::SeptemberEquinox => "september_equinox",
            EventKind::DecemberSolstice => "december_solstice",
            EventKind::MajorStandstill => "major_standstill",
            EventKind::MinorStandstill => "minor_standstill",
            EventKind::HorizonRise => "horizon_rise",
            EventKind::HorizonSet => "horizon_set",
        }
    }
}

/// One event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event {
    /// Julian date, UT.
    pub jd_ut: f64,
    /// The body.
    pub body: Body,
    /// What happens.
    pub kind: EventKind,
    /// Topocentric azimuth of the body at the event, radians (for seasons and standstills:
    /// where the observer sees it then).
    pub azimuth: f64,
    /// Topocentric refracted altitude of the body at the event, radians.
    pub altitude: f64,
    /// For standstills, the envelope's |declination| reached, radians.
    pub value: Option<f64>,
}

/// Settings of an event search.
#[derive(Debug, Clone, Copy)]
pub struct EventOptions {
    /// Refraction conditions.
    pub atmosphere: Atmosphere,
    /// ΔT.
    pub delta_t: DeltaTModel,
}

impl Default for EventOptions {
    fn default() -> Self {
        EventOptions { atmosphere: Atmosphere::default(), delta_t: DeltaTModel::Smh2016 }
    }
}

const TOL: f64 = 0.1 / 86_400.0;

struct Ctx<'a> {
    obs: &'a Observer,
    opts: &'a EventOptions,
}

impl Ctx<'_> {
    fn tt(&self, jd_ut: f64) -> f64 {
        jd_ut + self.opts.delta_t.at_ut(jd_ut).seconds / 86_400.0
    }

    /// (azimuth, airless altitude, topocentric distance, east component) at UT, computed
    /// directly (no track): the tests' reference for the tracked searches.
    #[cfg(test)]
    fn topo(&self, body: Body, jd_ut: f64) -> (f64, f64, f64, f64) {
        let e = Epoch::at(self.tt(jd_ut));
        let (_, az, alt, dist) = topocentric(body, &e, self.obs, jd_ut);
        (az, alt, dist, az.sin() * alt.cos())
    }

    /// An event at `jd_ut` with the place of the direct computation ([`topocentric`]).
    fn event(&self, body: Body, kind: EventKind, jd_ut: f64) -> Event {
        let e = Epoch::at(self.tt(jd_ut));
        let (_, az, alt, _) = topocentric(body, &e, self.obs, jd_ut);
        Event {
            jd_ut,
            body,
            kind,
            azimuth: az,
            altitude: alt + self.opts.atmosphere.refraction_from_true(alt),
            value: None,
        }
    }

    /// An event at `jd_ut` with the place from `track` seen from `site` (this observer's).
    fn event_on(&self, track: &Track, site: &Site, kind: EventKind, jd_ut: f64) -> Event {
        let p = track.topocentric_at(site, jd_ut);
        Event {
            jd_ut,
            body: track.body(),
            kind,
            azimuth: p.azimuth(),
            altitude: p.altitude() + self.opts.atmosphere.refraction_from_true(p.altitude()),
            value: None,
        }
    }
}

/// Margin of a search's track beyond its span, days (the last coarse step may reach past it).
const TRACK_MARGIN: f64 = 1.0;

/// The coarse step of rise, set, transit and twilight searches, days (30 minutes).
const STEP: f64 = 1.0 / 48.0;

/// The track of `body` for a search over `from` … `to`, shared by the searches of one span.
fn track_for(body: Body, from: f64, to: f64, opts: &EventOptions) -> std::sync::Arc<Track> {
    Track::cached(body, from - TRACK_MARGIN, to + TRACK_MARGIN, opts.delta_t)
}

/// Rise, set and transit of `body` between `from` and `to` (UT Julian dates).
pub fn rise_set_transit(body: Body, obs: &Observer, from: f64, to: f64, opts: &EventOptions) -> Vec<Event> {
    let mut out = rise_set(body, obs, from, to, opts);
    out.extend(transits(body, obs, from, to, opts));
    out
}

/// The apparent altitude (radians) of the upper limb of `body` at the topocentric place `p`
/// (the centre for planets): the airless altitude plus the semidiameter asin(R/Δ), refracted at
/// the limb's own altitude.
fn upper_limb_altitude(body: Body, p: TrackPoint, atmosphere: &Atmosphere) -> f64 {
    let s = if matches!(body, Body::Sun | Body::Moon) { (body.radius_km() / p.distance_km).asin() } else { 0.0 };
    let limb_alt = p.altitude() + s;
    limb_alt + atmosphere.refraction_from_true(limb_alt)
}

/// Rise and set of `body` between `from` and `to` (UT Julian dates).
pub fn rise_set(body: Body, obs: &Observer, from: f64, to: f64, opts: &EventOptions) -> Vec<Event> {
    let track = track_for(body, from, to, opts);
    let c = Ctx { obs, opts };
    let site = Site::new(obs);
    let limb_alt = |p: TrackPoint| upper_limb_altitude(body, p, &opts.atmosphere);
    let samples: Vec<f64> = track.scan(&site, from, to, STEP).iter().map(|&p| limb_alt(p)).collect();
    crossings_sampled(&samples, |t| limb_alt(track.topocentric_at(&site, t)), from, to, STEP, TOL)
        .into_iter()
        .map(|x| c.event_on(&track, &site, if x.rising { EventKind::Rise } else { EventKind::Set }, x.t))
        .collect()
}

/// The fine step of [`rise_set_over`] near the horizon, days (20 seconds: the Sun moves 0.08°,
/// so a notch in the horizon narrower than that can be missed).
const HORIZON_STEP: f64 = 20.0 / 86_400.0;

/// Every moment between `from` and `to` (UT Julian dates) when the upper limb of `body` (the
/// centre for planets) appears over or disappears behind a real horizon: its apparent altitude
/// (topocentric, refracted at the limb's own altitude, so the refraction is that of the
/// horizon's altitude and not of 0°) equals `horizon(azimuth)`, the horizon's apparent altitude
/// (radians) toward the body's true azimuth (radians from north through east). A ridge with
/// notches gives several gleams a day. The search: the coarse 30-minute scan, then 20-second
/// steps in every interval where the limb is within the horizon's altitude range (`range`:
/// the lowest and highest altitude of the horizon, radians), then Brent's method to 0.1 s.
pub fn rise_set_over(
    body: Body,
    obs: &Observer,
    from: f64,
    to: f64,
    opts: &EventOptions,
    horizon: &dyn Fn(f64) -> f64,
    range: (f64, f64),
) -> Vec<Event> {
    let track = track_for(body, from, to, opts);
    let c = Ctx { obs, opts };
    let site = Site::new(obs);
    let limb_alt = |p: TrackPoint| upper_limb_altitude(body, p, &opts.atmosphere);
    let over = |p: TrackPoint| limb_alt(p) - horizon(p.azimuth());
    let g = |t: f64| over(track.topocentric_at(&site, t));
    let (lo, hi) = (range.0 - 0.02, range.1 + 0.02);
    let coarse: Vec<f64> = track.scan(&site, from, to, STEP).iter().map(|&p| limb_alt(p)).collect();
    let mut out = Vec::new();
    let ts: Vec<f64> = crate::search::grid(from, to, STEP).collect();
    for (i, w) in coarse.windows(2).enumerate().take(ts.len().saturating_sub(1)) {
        // Both ends above the highest horizon, or both below the lowest: no crossing between
        // (the limb's altitude is monotonic within 30 minutes away from the meridian, and a
        // body culminating inside the band is caught by the fine scan of that interval).
        if (w[0] > hi && w[1] > hi) || (w[0] < lo && w[1] < lo) {
            continue;
        }
        let (a, b) = (ts[i], ts[i + 1]);
        let n = ((b - a) / HORIZON_STEP).ceil().max(1.0) as usize;
        let mut t_prev = a;
        let mut g_prev = g(a);
        for k in 1..=n {
            let t = if k == n { b } else { a + k as f64 * (b - a) / n as f64 };
            let gt = g(t);
            if g_prev.is_finite() && gt.is_finite() && (g_prev < 0.0) != (gt < 0.0) {
                let x = crate::search::refine(g, t_prev, g_prev, t, gt, TOL);
                let kind = if g_prev < 0.0 { EventKind::HorizonRise } else { EventKind::HorizonSet };
                out.push(c.event_on(&track, &site, kind, x));
            }
            t_prev = t;
            g_prev = gt;
        }
    }
    out
}

/// Upper transits of `body` between `from` and `to` (UT Julian dates).
pub fn transits(body: Body, obs: &Observer, from: f64, to: f64, opts: &EventOptions) -> Vec<Event> {
    let track = track_for(body, from, to, opts);
    let c = Ctx { obs, opts };
    let site = Site::new(obs);
    let east = |t: f64| track.topocentric_at(&site, t).east();
    let samples: Vec<f64> = track.scan(&site, from, to, STEP).iter().map(|p| p.east()).collect();
    crossings_sampled(&samples, east, from, to, STEP, TOL)
        .into_iter()
        .filter(|x| !x.rising)
        .map(|x| c.event_on(&track, &site, EventKind::Transit, x.t))
        .collect()
}

/// Civil, nautical and astronomical dawn and dusk between `from` and `to` (UT).
pub fn twilights(obs: &Observer, from: f64, to: f64, opts: &EventOptions) -> Vec<Event> {
    let track = track_for(Body::Sun, from, to, opts);
    let site = Site::new(obs);
    let mut out = Vec::new();
    for (deg, dawn, dusk) in [
        (-6.0f64, EventKind::CivilDawn, EventKind::CivilDusk),
        (-12.0, EventKind::NauticalDawn, EventKind::NauticalDusk),
        (-18.0, EventKind::AstronomicalDawn, EventKind::AstronomicalDusk),
    ] {
        let f = |t: f64| track.topocentric_at(&site, t).altitude() - deg.to_radians();
        let samples: Vec<f64> =
            track.scan(&site, from, to, STEP).iter().map(|p| p.altitude() - deg.to_radians()).collect();
        for x in crossings_sampled(&samples, f, from, to, STEP, TOL) {
            let p = track.topocentric_at(&site, x.t);
            out.push(Event {
                jd_ut: x.t,
                body: Body::Sun,
                kind: if x.rising { dawn } else { dusk },
                azimuth: p.azimuth(),
                altitude: p.altitude(),
                value: None,
            });
        }
    }
    out
}

/// Equinoxes and solstices between `from` and `to` (UT).
pub fn seasons(obs: &Observer, from: f64, to: f64, opts: &EventOptions) -> Vec<Event> {
    let c = Ctx { obs, opts };
    let mut out = Vec::new();
    let kinds =
        [EventKind::MarchEquinox, EventKind::JuneSolstice, EventKind::SeptemberEquinox, EventKind::DecemberSolstice];
    for (k, kind) in kinds.into_iter().enumerate() {
        let target = k as f64 * std::f64::consts::FRAC_PI_2;
        let f = |t: f64| {
            let lon = apparent(Body::Sun, &Epoch::at(c.tt(t))).ecl_lon;
            (lon - target + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
        };
        for x in crossings(f, from, to, 5.0, TOL) {
            if x.rising {
                out.push(c.event(Body::Sun, kind, x.t));
            }
        }
    }
    out
}

/// Half an eclipse year, days: the period of the wobble of the Moon's monthly declination
/// extremes (the Sun's perturbation of the lunar orbit's inclination).
const HALF_ECLIPSE_YEAR: f64 = 173.310038;

/// Major and minor lunar standstills between `from` and `to` (UT): the peak and trough of the
/// envelope of the Moon's monthly declination extremes. The |declination| of every monthly
/// extreme (north and south) is averaged over one eclipse year centred on it (which removes the
/// 173-day wobble); the envelope's maxima (major) and minima (minor) within ±3 years are refined
/// by a least-squares parabola through the smoothed points within ±1 year. The event's
/// `value` is the envelope's |declination| at the vertex.
pub fn lunar_standstills(obs: &Observer, from: f64, to: f64, opts: &EventOptions) -> Vec<Event> {
    if !node_at_an_equinox_near(from, to) {
        return Vec::new();
    }
    let c = Ctx { obs, opts };
    let year = 365.25;
    let pad = 3.0 * year + HALF_ECLIPSE_YEAR + 30.0;
    let track = Track::new(Body::Moon, from - pad - TRACK_MARGIN, to + pad + TRACK_MARGIN, opts.delta_t);
    let dec = |t: f64| track.declination(t);
    // Monthly extremes: (instant, |declination|).
    let mut ext: Vec<(f64, f64)> = maxima(dec, from - pad, to + pad, 1.0, 1.0 / 1440.0)
        .into_iter()
        .chain(maxima(|t| -dec(t), from - pad, to + pad, 1.0, 1.0 / 1440.0))
        .map(|(t, v)| (t, v.abs()))
        .collect();
    ext.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (lo_t, hi_t) = (from - pad, to + pad);
    // Smoothed envelope at each extreme whose window lies inside the searched range.
    let smooth: Vec<(f64, f64)> = ext
        .iter()
        .filter(|(t, _)| *t - HALF_ECLIPSE_YEAR >= lo_t && *t + HALF_ECLIPSE_YEAR <= hi_t)
        .map(|&(t, _)| {
            let w: Vec<f64> = ext.iter().filter(|(u, _)| (u - t).abs() <= HALF_ECLIPSE_YEAR).map(|e| e.1).collect();
            (t, w.iter().sum::<f64>() / w.len() as f64)
        })
        .collect();
    let mut out = Vec::new();
    for &(t, v) in &smooth {
        let window: Vec<&(f64, f64)> = smooth.iter().filter(|(u, _)| (u - t).abs() <= 3.0 * year).collect();
        let kind = if window.iter().all(|(_, w)| *w <= v) {
            EventKind::MajorStandstill
        } else if window.iter().all(|(_, w)| *w >= v) {
            EventKind::MinorStandstill
        } else {
            continue;
        };
        // Parabola s = a + b x + c x², x = u − t, through the points within ±1 year.
        let pts: Vec<(f64, f64)> =
            smooth.iter().filter(|(u, _)| (u - t).abs() <= year).map(|(u, w)| (u - t, *w)).collect();
        let (vertex_t, vertex_v) = fit_vertex(&pts).map_or((t, v), |(x, y)| (t + x, y));
        if vertex_t < from || vertex_t > to {
            continue;
        }
        let mut e = c.event(Body::Moon, kind, vertex_t);
        e.value = Some(vertex_v);
        out.push(e);
    }
    out
}

/// Whether the mean ascending node of the Moon's orbit passes the March (major standstill) or the
/// September equinox (minor) within a quarter of a year (plus 0.01 year per century from
/// J2000, for the polynomial's growing error) of `from` … `to` (UT Julian dates). The envelope
/// of the declination extremes peaks within days of those passages (2006-06-22 major:
/// Ω = 0 at 2006-06-21; 2015-10-09 minor: Ω = 180° on 10-12; 2025-01-25 major: Ω = 0 on 01-30),
/// so a span far from them holds no standstill and the search (the costliest of the events,
/// as it needs three years of the Moon either side) is skipped. Ω from Meeus, *Astronomical
/// Algorithms*, 2nd ed., eq. 47.7.
fn node_at_an_equinox_near(from: f64, to: f64) -> bool {
    let omega_deg = |jd: f64| {
        let t = (jd - 2_451_545.0) / 36_525.0;
        125.044_547_9 - 1_934.136_289_1 * t + 0.002_075_4 * t * t + t * t * t / 467_441.0 - t * t * t * t / 60_616_000.0
    };
    if !(from.is_finite() && to.is_finite()) {
        return false;
    }
    let centuries = ((0.5 * (from + to) - 2_451_545.0) / 36_525.0).abs();
    let margin = (0.25 + 0.01 * centuries) * 365.25;
    // Ω decreases monotonically (by 19.3° a year): a multiple of 180° between the two ends.
    let (hi, lo) = (omega_deg(from - margin), omega_deg(to + margin));
    (lo / 180.0).ceil() <= (hi / 180.0).floor()
}

/// Vertex (x, y) of the least-squares parabola through `pts`, if it is one and lies within them.
fn fit_vertex(pts: &[(f64, f64)]) -> Option<(f64, f64)> {
    if pts.len() < 3 {
        return None;
    }
    // Normal equations for y = a + b x + c x².
    let mut m = [[0.0f64; 4]; 3];
    for &(x, y) in pts {
        let p = [1.0, x, x * x];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += p[i] * p[j];
            }
            m[i][3] += p[i] * y;
        }
    }
    for col in 0..3 {
        let piv = (col..3).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))?;
        m.swap(col, piv);
        if m[col][col].abs() < 1e-300 {
            return None;
        }
        let pivot_row = m[col];
        for (r, row) in m.iter_mut().enumerate() {
            if r != col {
                let f = row[col] / pivot_row[col];
                for (x, p) in row.iter_mut().zip(pivot_row.iter()).skip(col) {
                    *x -= f * p;
                }
            }
        }
    }
    let (a, b, cc) = (m[0][3] / m[0][0], m[1][3] / m[1][1], m[2][3] / m[2][2]);
    if cc == 0.0 {
        return None;
    }
    let x = -b / (2.0 * cc);
    let (xmin, xmax) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.0), hi.max(p.0)));
    (x >= xmin && x <= xmax).then_some((x, a + b * x + cc * x * x))
}

#[cfg(test)]
mod tests;
