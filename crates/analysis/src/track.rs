//! A body's topocentric place, fast, for millions of instants, with what the light analysis
//! needs of it (refraction, the upper limb, the world-frame direction): the geocentric place
//! comes from [`astro::track::Track`] (Chebyshev segments of the apparent position turned by
//! the equation of the origins, < 0.001″ from the direct computation), so each instant costs
//! the Earth rotation angle, one rotation and the observer's east/north/up basis.
//!
//! The chain is that of [`astro::sky::topocentric`]: TT = UT1 + ΔT(UT1), the apparent place of
//! [`astro::ephem::apparent`] at TT, GAST = ERA(UT1) − EO(TT) (IERS 2003), the observer's
//! WGS 84 position subtracted in the Earth-fixed frame (polar motion neglected). Errors against
//! the direct computation are below 0.1″ (the test of this module compares both at three
//! epochs, −4899 to +4900).

use astro::delta_t::DeltaTModel;
use astro::ephem::{apparent, Body, Epoch};
pub use astro::orientation::earth_rotation_angle;
use astro::topocentric::{Atmosphere, Observer};
use astro::track::Site;

/// Longest span of one fit (and one parallel chunk of a scan), days.
pub(crate) const MAX_SEGMENT_DAYS: f64 = 1.0;

/// Where a body stands for the observer at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Place {
    /// Azimuth, radians from north through east, [0, 2π).
    pub azimuth: f64,
    /// Topocentric airless altitude of the centre, radians.
    pub altitude_airless: f64,
    /// Apparent (refracted) altitude of the centre, radians.
    pub altitude: f64,
    /// Apparent (refracted) altitude of the upper limb (the centre for a planet), radians:
    /// (h + s) + R(h + s) as in [`astro::events`].
    pub limb_altitude: f64,
    /// Topocentric angular radius, radians (0 for a planet).
    pub semidiameter: f64,
    /// Unit vector toward the apparent centre, world frame (x = East, y = North, z = Up).
    pub direction: [f64; 3],
}

/// The observer's fixed quantities: the site (Earth-fixed position and local frame,
/// [`astro::track::Site`]) and the air.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Station {
    site: Site,
    atmosphere: Atmosphere,
}

impl Station {
    pub(crate) fn new(obs: &Observer, atmosphere: Atmosphere) -> Station {
        Station { site: Site::new(obs), atmosphere }
    }

    /// The place of a body whose geocentric position (true of date, km) is `r`, at GAST
    /// `gast` (radians), with limb = whether the disc's upper limb counts (Sun, Moon). The
    /// same holds for the position turned by −EO (the CIO-based frame) with the Earth rotation
    /// angle in place of GAST.
    pub(crate) fn place(&self, r: [f64; 3], gast: f64, radius_km: f64, limb: bool) -> Place {
        let (s, c) = gast.sin_cos();
        // True of date → Earth-fixed: Rz(GAST) (SOFA frame rotation), then seen from the site.
        let p = self.site.local([c * r[0] + s * r[1], -s * r[0] + c * r[1], r[2]]);
        let (alt0, azimuth, dist) = (p.altitude(), p.azimuth(), p.distance_km);
        let semidiameter = if limb && dist > radius_km { (radius_km / dist).asin() } else { 0.0 };
        let altitude = alt0 + self.atmosphere.refraction_from_true(alt0);
        let h_limb = alt0 + semidiameter;
        let limb_altitude = h_limb + self.atmosphere.refraction_from_true(h_limb);
        Place {
            azimuth,
            altitude_airless: alt0,
            altitude,
            limb_altitude,
            semidiameter,
            direction: Observer::enu(azimuth, altitude),
        }
    }
}

/// Geocentric apparent position of `body` (true of date, km) and the equation of the origins
/// (radians) at UT1 `jd_ut`, computed directly.
pub(crate) fn geocentric(body: Body, jd_ut: f64, delta_t: DeltaTModel) -> ([f64; 3], f64) {
    let tt = jd_ut + delta_t.at_ut(jd_ut).seconds / 86_400.0;
    let ep = Epoch::at(tt);
    let a = apparent(body, &ep);
    (a.direction_tod.map(|x| x * a.distance_km), ep.orientation.eo)
}

/// A body's track over one span of UT (at most [`MAX_SEGMENT_DAYS`]).
#[derive(Debug)]
pub(crate) struct Track {
    geocentric: astro::track::Track,
    a: f64,
    b: f64,
    radius_km: f64,
    limb: bool,
    station: Station,
}

impl Track {
    /// Fits `body` over [a, b] (UT Julian dates).
    pub(crate) fn new(body: Body, a: f64, b: f64, station: Station, delta_t: DeltaTModel) -> Track {
        Track {
            geocentric: astro::track::Track::new(body, a, b, delta_t),
            a,
            b,
            radius_km: body.radius_km(),
            limb: matches!(body, Body::Sun | Body::Moon),
            station,
        }
    }

    /// The place at UT `t` (clamped into the fitted span).
    #[inline]
    pub(crate) fn at(&self, t: f64) -> Place {
        let t = t.clamp(self.a, self.b);
        // Rz(ERA) · (Rz(−EO) · r) = Rz(GAST) · r: the track holds the place turned by −EO.
        let w = self.geocentric.cirs_km(t);
        self.station.place(w, earth_rotation_angle(t), self.radius_km, self.limb)
    }
}

/// The place of `body` at UT `jd_ut` computed directly (no fit): for the few instants whose
/// values are reported.
pub(crate) fn place_exact(body: Body, station: &Station, jd_ut: f64, delta_t: DeltaTModel) -> Place {
    let (r, eo) = geocentric(body, jd_ut, delta_t);
    let gast = earth_rotation_angle(jd_ut) - eo;
    station.place(r, gast, body.radius_km(), matches!(body, Body::Sun | Body::Moon))
}

#[cfg(test)]
mod tests {
    use super::*;
    use astro::sky::topocentric;

    #[test]
    fn fast_track_matches_the_direct_computation() {
        let obs = Observer::from_degrees(51.198, 11.865, 160.0).expect("site");
        let st = Station::new(&obs, Atmosphere::NONE);
        let dt = DeltaTModel::Smh2016;
        let mut worst: f64 = 0.0;
        for body in [Body::Sun, Body::Moon, Body::Venus] {
            for day in [2_451_545.0 - 365.25 * 6899.0 + 0.3, 2_460_000.2, 2_451_545.0 + 365.25 * 2900.0] {
                let tr = Track::new(body, day, day + 1.0, st, dt);
                for k in 0..=40 {
                    let t = day + k as f64 / 40.0;
                    let p = tr.at(t);
                    let e = Epoch::at(t + dt.at_ut(t).seconds / 86_400.0);
                    let (_, az, alt, _) = topocentric(body, &e, &obs, t);
                    let d = ((p.azimuth - az) * alt.cos()).abs().max((p.altitude_airless - alt).abs());
                    worst = worst.max(d);
                }
            }
        }
        let arcsec = worst.to_degrees() * 3600.0;
        assert!(arcsec < 0.1, "{arcsec}″");
    }

    #[test]
    fn era_matches_sofa() {
        // SOFA t_sofa_c.c: iauEra00(2400000.5, 54388.0) = 0.4022837240028158102.
        let era = earth_rotation_angle(2_400_000.5 + 54_388.0);
        assert!((era - 0.402_283_724_002_815_8).abs() < 1e-9, "{era}");
    }
}
