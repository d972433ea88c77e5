//! A body's geocentric apparent place over a span of time, as Chebyshev segments, for searches
//! that ask for the same body's altitude tens of thousands of times (rise, set, transit,
//! twilight, standstills).
//!
//! Each segment holds w(t) = Rz(−EO) · r(t): the geocentric apparent position r (km, true
//! equator and equinox of date; light time and annual aberration as [`apparent`]) turned by the
//! equation of the origins EO into the frame whose x axis is the CIO (the celestial
//! intermediate reference system). The Earth-fixed direction then needs only the Earth rotation
//! angle, Rz(ERA) · w = Rz(GAST) · r (GAST = ERA − EO), exactly as [`crate::sky::topocentric`]
//! computes it. Segments are fitted at UT1 nodes (TT = UT1 + ΔT of the model) with
//! [`Segment`] (12 nodes over 8 days for the Moon, 16 days for the other bodies): the
//! interpolation error is below 0.001″ (the test measures it), far below the 0.1 s tolerance of
//! the event searches (the Moon's altitude changes by about 15″ per second of time).

use crate::chebyshev::Segment;
use crate::delta_t::DeltaTModel;
use crate::ephem::{apparent, Body, Epoch};
use crate::orientation::{mxv, rz};
use crate::topocentric::Observer;

/// Chebyshev nodes per segment.
const NODES: usize = 12;

/// Segment width, days, for `body`: 8 days for the Moon (its fastest terms of more than 10 km,
/// 4D with 0.85 rad/day, leave 2·10⁻⁴ km with 12 nodes), 16 days for the others (the 13.66-day
/// nutation term, 0.23″, is then followed to 10⁻⁵″).
fn segment_days(body: Body) -> f64 {
    match body {
        Body::Moon => 8.0,
        _ => 16.0,
    }
}

/// An observer prepared for many [`Track::topocentric_at`] calls: the Earth-fixed position and
/// the trigonometry of the geodetic latitude and longitude, computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Site {
    itrs_km: [f64; 3],
    sin_lat: f64,
    cos_lat: f64,
    sin_lon: f64,
    cos_lon: f64,
}

impl Site {
    /// Prepares `observer`.
    pub fn new(observer: &Observer) -> Site {
        let (sin_lat, cos_lat) = observer.lat.sin_cos();
        let (sin_lon, cos_lon) = observer.lon.sin_cos();
        Site { itrs_km: observer.itrs_km(), sin_lat, cos_lat, sin_lon, cos_lon }
    }

    /// The body at the Earth-fixed geocentric position `g` (km; x toward Greenwich on the
    /// equator, z to the pole) as seen from here: the vector from the observer in the local
    /// east, north, up frame (polar motion neglected, as in [`Observer::az_alt`]).
    #[inline]
    pub fn local(&self, g: [f64; 3]) -> TrackPoint {
        let o = self.itrs_km;
        let v = [g[0] - o[0], g[1] - o[1], g[2] - o[2]];
        let (sp, cp, sl, cl) = (self.sin_lat, self.cos_lat, self.sin_lon, self.cos_lon);
        let e = -sl * v[0] + cl * v[1];
        let n = -sp * cl * v[0] - sp * sl * v[1] + cp * v[2];
        let u = cp * cl * v[0] + cp * sl * v[1] + sp * v[2];
        TrackPoint { east_km: e, north_km: n, up_km: u, distance_km: (e * e + n * n + u * u).sqrt() }
    }
}

/// A topocentric position from a [`Track`]: the vector from the observer to the body in the
/// local east, north, up frame (km) and its length; angles on demand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackPoint {
    /// East component, km.
    pub east_km: f64,
    /// North component, km.
    pub north_km: f64,
    /// Up component (along the ellipsoid normal), km.
    pub up_km: f64,
    /// Topocentric distance, km.
    pub distance_km: f64,
}

impl TrackPoint {
    /// Airless topocentric altitude, radians (atan2 of the up and horizontal components: exact
    /// to the last bits at the zenith too, where an arcsine is not).
    #[inline]
    pub fn altitude(&self) -> f64 {
        self.up_km.atan2(self.east_km.hypot(self.north_km))
    }

    /// Azimuth, radians from north through east, [0, 2π).
    pub fn azimuth(&self) -> f64 {
        self.east_km.atan2(self.north_km).rem_euclid(std::f64::consts::TAU)
    }

    /// East component of the unit vector toward the body (positive before the upper transit).
    #[inline]
    pub fn east(&self) -> f64 {
        self.east_km / self.distance_km
    }
}

/// A kept coarse scan: the site, (t0, t1, step), and the points.
type Scan = (Site, [f64; 3], std::sync::Arc<[TrackPoint]>);

/// A body's geocentric apparent place over a UT1 span (see the module documentation).
#[derive(Debug)]
pub struct Track {
    body: Body,
    /// UT1 of the first segment's start.
    t0: f64,
    /// Segment width, days.
    width: f64,
    segments: Vec<Segment<NODES>>,
    /// The last coarse scan ([`Track::scan`]): its site, t0, t1, step, and the points.
    scan: std::sync::Mutex<Option<Scan>>,
}

impl Track {
    /// Fits the track of `body` from `from` to `to` (UT1 Julian dates), ΔT from `delta_t`.
    /// An empty or non-finite span gives a track of one segment at `from` (or J2000).
    pub fn new(body: Body, from: f64, to: f64, delta_t: DeltaTModel) -> Track {
        let width = segment_days(body);
        let from = if from.is_finite() { from } else { 2_451_545.0 };
        let to = if to.is_finite() && to > from { to } else { from };
        let n = ((to - from) / width).floor() as usize + 1;
        let place = |t: f64| {
            // The orientation exactly at the node (one evaluation, where the quarter-day cache
            // would compute two); the Earth from its per-thread Chebyshev cache.
            let e = Epoch::at_exact_orientation(t + delta_t.at_ut(t).seconds / 86_400.0);
            let a = apparent(body, &e);
            let r = a.direction_tod.map(|x| x * a.distance_km);
            mxv(&rz(-e.orientation.eo), r)
        };
        let segments = (0..n).map(|i| from + i as f64 * width).map(|a| Segment::fit(a, a + width, place)).collect();
        Track { body, t0: from, width, segments, scan: Default::default() }
    }

    /// The body.
    pub fn body(&self) -> Body {
        self.body
    }

    /// w(t) (km, see the module documentation) at UT1 `jd_ut`; outside the span the nearest
    /// segment is extrapolated.
    pub fn cirs_km(&self, jd_ut: f64) -> [f64; 3] {
        let k = ((jd_ut - self.t0) / self.width).floor();
        let k = if k.is_finite() { k.clamp(0.0, (self.segments.len() - 1) as f64) as usize } else { 0 };
        self.segments[k].value(jd_ut)
    }

    /// Geocentric apparent declination (radians, true equator of date) at UT1 `jd_ut`.
    pub fn declination(&self, jd_ut: f64) -> f64 {
        let w = self.cirs_km(jd_ut);
        w[2].atan2((w[0] * w[0] + w[1] * w[1]).sqrt())
    }

    /// The fitted track of `body` over `from` … `to` (UT1), ΔT from `delta_t`, shared with the
    /// last few searches of this thread that asked for the same (rise and set, then twilights,
    /// of one span share the Sun's).
    pub fn cached(body: Body, from: f64, to: f64, delta_t: DeltaTModel) -> std::sync::Arc<Track> {
        use std::cell::RefCell;
        use std::sync::Arc;
        type Key = (Body, u64, u64, DeltaTModel);
        thread_local! {
            static CACHE: RefCell<Vec<(Key, Arc<Track>)>> = const { RefCell::new(Vec::new()) };
        }
        let key: Key = (body, from.to_bits(), to.to_bits(), delta_t);
        CACHE.with(|c| {
            if let Some((_, t)) = c.borrow().iter().find(|(k, _)| *k == key) {
                return t.clone();
            }
            let t = Arc::new(Track::new(body, from, to, delta_t));
            let mut c = c.borrow_mut();
            if c.len() >= 4 {
                c.remove(0);
            }
            c.push((key, t.clone()));
            t
        })
    }

    /// The body from `site` at the instants of [`crate::search::grid`]`(t0, t1, step)`, kept for
    /// the next call with the same arguments (the rise, set, transit and twilight searches of
    /// one span share it).
    pub fn scan(&self, site: &Site, t0: f64, t1: f64, step: f64) -> std::sync::Arc<[TrackPoint]> {
        let span = [t0, t1, step];
        if let Ok(kept) = self.scan.lock() {
            if let Some((s, k, points)) = kept.as_ref() {
                if s == site && *k == span {
                    return points.clone();
                }
            }
        }
        let points: std::sync::Arc<[TrackPoint]> =
            crate::search::grid(t0, t1, step).map(|t| self.topocentric_at(site, t)).collect();
        if let Ok(mut kept) = self.scan.lock() {
            *kept = Some((*site, span, points.clone()));
        }
        points
    }

    /// The body as `observer` sees it at UT1 `jd_ut`, without refraction.
    pub fn topocentric(&self, observer: &Observer, jd_ut: f64) -> TrackPoint {
        self.topocentric_at(&Site::new(observer), jd_ut)
    }

    /// The body as seen from `site` at UT1 `jd_ut`, without refraction.
    pub fn topocentric_at(&self, site: &Site, jd_ut: f64) -> TrackPoint {
        let w = self.cirs_km(jd_ut);
        let (se, ce) = crate::orientation::earth_rotation_angle(jd_ut).sin_cos();
        // Rz(ERA) · w (SOFA's frame rotation): Earth-fixed.
        site.local([ce * w[0] + se * w[1], -se * w[0] + ce * w[1], w[2]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::orientation::ARCSEC;

    #[test]
    fn track_matches_the_direct_computation() {
        // Against sky::topocentric (the path every other command uses), at instants that are
        // not nodes, for the Sun, the Moon and Venus, modern and ancient.
        let obs = Observer::from_degrees(51.198, 11.865, 160.0).expect("site");
        let dt = DeltaTModel::Smh2016;
        for (body, start) in
            [(Body::Sun, 2_461_041.5), (Body::Moon, 2_461_041.5), (Body::Moon, -30_000.0), (Body::Venus, 2_000_000.0)]
        {
            let track = Track::new(body, start, start + 40.0, dt);
            let mut worst: f64 = 0.0;
            for i in 0..400 {
                let t = start + i as f64 * 0.1003;
                let p = track.topocentric(&obs, t);
                let e = Epoch::at(t + dt.at_ut(t).seconds / 86_400.0);
                let (_, az, alt, dist) = crate::sky::topocentric(body, &e, &obs, t);
                let daz = ((p.azimuth() - az + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI)
                    * alt.cos();
                worst = worst.max(daz.abs()).max((p.altitude() - alt).abs());
                // 10⁻⁸ of the distance: 1.5 km for the Sun, 4 m for the Moon.
                assert!((p.distance_km - dist).abs() < 1e-8 * dist, "{body:?} {t}: {} vs {dist}", p.distance_km);
            }
            assert!(worst / ARCSEC < 1e-3, "{body:?} from {start}: {}″", worst / ARCSEC);
        }
    }
}
