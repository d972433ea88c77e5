//! Everything `scenery3d sky` reports for one place and instant: the bodies' topocentric and
//! geocentric positions, their brightness, and the scene's light.

use crate::delta_t::{DeltaT, DeltaTModel};
use crate::ephem::{apparent, Apparent, Body, Epoch};
use crate::light::{light, Light, LightInput};
use crate::photometry::{illumination, Illumination};
use crate::time::{check_range, julian_epoch, TimeError};
use crate::topocentric::{Atmosphere, Observer};

/// Options of a sky computation.
#[derive(Debug, Clone, Copy, Default)]
pub struct SkyOptions {
    /// Refraction conditions (CONVENTIONS.md: 1010 hPa, 10 °C).
    pub atmosphere: Atmosphere,
    /// ΔT model or a user value.
    pub delta_t: DeltaTModel,
}

/// One body as the observer sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodySky {
    /// Geocentric apparent place.
    pub apparent: Apparent,
    /// Brightness and illumination.
    pub illumination: Illumination,
    /// Topocentric azimuth, radians from north through east.
    pub azimuth: f64,
    /// Topocentric altitude with refraction, radians.
    pub altitude: f64,
    /// Topocentric altitude without refraction, radians.
    pub altitude_airless: f64,
    /// Topocentric distance, km.
    pub distance_km: f64,
}

impl BodySky {
    /// Unit vector toward the body (refracted), world frame (east, north, up).
    pub fn direction_enu(&self) -> [f64; 3] {
        Observer::enu(self.azimuth, self.altitude)
    }
}

/// The sky at one place and instant.
#[derive(Debug, Clone)]
pub struct Sky {
    /// Julian date, UT (UT1).
    pub jd_ut: f64,
    /// Julian date, TT.
    pub jd_tt: f64,
    /// ΔT used.
    pub delta_t: DeltaT,
    /// The observer.
    pub observer: Observer,
    /// Every body of [`Body::ALL`], in that order (read one with [`Sky::body`]).
    pub bodies: [BodySky; Body::ALL.len()],
    /// The scene's light.
    pub light: Light,
}

impl Sky {
    /// The topocentric place and brightness of `body` (azimuth and altitude in radians, world
    /// frame east, north, up; CONVENTIONS.md). [`Sky::bodies`] holds every body in the order
    /// of [`Body::ALL`], which is the order of the enum's variants, so this never fails.
    pub fn body(&self, body: Body) -> &BodySky {
        &self.bodies[body as usize]
    }
}

/// Topocentric position of `body` for `observer` at the epoch `e` and UT1 `jd_ut`:
/// (geocentric place, azimuth, airless altitude, topocentric distance in km).
pub fn topocentric(body: Body, e: &Epoch, observer: &Observer, jd_ut: f64) -> (Apparent, f64, f64, f64) {
    let a = apparent(body, e);
    let gast = e.orientation.gast(jd_ut);
    let obs = observer.true_of_date_km(gast);
    let v = [0, 1, 2].map(|k| a.direction_tod[k] * a.distance_km - obs[k]);
    let (az, alt) = observer.az_alt(v, gast);
    (a, az, alt, (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
}

/// Computes the sky for `observer` at UT Julian date `jd_ut`.
pub fn sky_at(observer: &Observer, jd_ut: f64, opts: &SkyOptions) -> Result<Sky, TimeError> {
    check_range(jd_ut, "UT")?;
    let delta_t = opts.delta_t.at_ut(jd_ut);
    let jd_tt = jd_ut + delta_t.seconds / 86_400.0;
    let e = Epoch::at(jd_tt);
    let year = julian_epoch(jd_tt);
    let bodies: [BodySky; Body::ALL.len()] = Body::ALL.map(|b| {
        let (a, az, alt0, dist) = topocentric(b, &e, observer, jd_ut);
        let alt = alt0 + opts.atmosphere.refraction_from_true(alt0);
        BodySky {
            apparent: a,
            illumination: illumination(&a, year),
            azimuth: az,
            altitude: alt,
            altitude_airless: alt0,
            distance_km: dist,
        }
    });
    let (sun, moon, venus) = (bodies[Body::Sun as usize], bodies[Body::Moon as usize], bodies[Body::Venus as usize]);
    let light = light(&LightInput {
        sun_enu: sun.direction_enu(),
        moon_enu: moon.direction_enu(),
        venus_enu: venus.direction_enu(),
        moon_phase_angle: moon.illumination.phase_angle,
        venus_phase_angle: venus.illumination.phase_angle,
    });
    Ok(Sky { jd_ut, jd_tt, delta_t, observer: *observer, bodies, light })
}

/// The equation of time at UT `jd_ut`, seconds: local apparent solar time minus local mean
/// solar time (the same at every longitude), from the Sun's apparent right ascension and the
/// Greenwich apparent sidereal time: EoT = GAST − α☉ + 12 h − UT, wrapped to ±12 h.
pub fn equation_of_time_s(jd_ut: f64, delta_t: DeltaTModel) -> f64 {
    let tt = jd_ut + delta_t.at_ut(jd_ut).seconds / 86_400.0;
    let e = Epoch::at(tt);
    let sun = apparent(Body::Sun, &e);
    let ut_frac = (jd_ut + 0.5).rem_euclid(1.0) * std::f64::consts::TAU;
    let x = e.orientation.gast(jd_ut) - sun.ra + std::f64::consts::PI - ut_frac;
    let x = (x + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    x / std::f64::consts::TAU * 86_400.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equation_of_time_published_values() {
        // Meeus, Astronomical Algorithms, example 28.b: 1992 October 13.0 TD: E = +13m42.6s.
        let jd_tt = 2_448_908.5;
        let e = equation_of_time_s(jd_tt - 59.0 / 86_400.0, DeltaTModel::Fixed(59.0));
        assert!((e - (13.0 * 60.0 + 42.6)).abs() < 1.0, "{e}");
        // Around 3 November the equation of time peaks near +16.4 min; mid-February near −14.2.
        let nov = equation_of_time_s(2_460_617.5, DeltaTModel::Smh2016);
        let feb = equation_of_time_s(2_460_356.5, DeltaTModel::Smh2016);
        assert!((nov / 60.0 - 16.4).abs() < 0.2 && (feb / 60.0 + 14.2).abs() < 0.2, "{nov} {feb}");
    }

    #[test]
    fn body_finds_each_body_in_the_order_of_all() {
        let o = Observer::from_degrees(51.198, 11.865, 160.0).expect("site");
        let s = sky_at(&o, 2_451_545.0, &SkyOptions::default()).expect("in range");
        for (k, b) in Body::ALL.into_iter().enumerate() {
            assert_eq!(b as usize, k, "{b:?} is variant {k} of Body::ALL");
            assert_eq!(s.body(b).apparent.body, b);
        }
        // Body::ALL is CONVENTIONS.md's order: the Sun, the Moon, then the planets outward.
        assert_eq!(s.body(Body::Sun).apparent.body.name(), "sun");
        assert_eq!(s.body(Body::Venus).apparent.body.name(), "venus");
        assert_eq!(s.body(Body::Neptune).apparent.body.name(), "neptune");
    }

    #[test]
    fn sky_is_finite_everywhere() {
        let o = Observer::from_degrees(51.198, 11.865, 160.0).expect("site");
        for jd in [2_451_545.0 - 365.25 * 6999.0, 2_451_545.0, 2_451_545.0 + 365.25 * 2999.0] {
            let s = sky_at(&o, jd, &SkyOptions::default()).expect("in range");
            for b in &s.bodies {
                let v = [b.azimuth, b.altitude, b.apparent.ra, b.apparent.dec, b.illumination.magnitude, b.distance_km];
                assert!(v.iter().all(|x| x.is_finite()), "{b:?}");
            }
            assert!(s.light.direction_enu.iter().all(|x| x.is_finite()));
        }
        assert!(sky_at(&o, 2_451_545.0 + 365.25 * 3002.0, &SkyOptions::default()).is_err());
    }
}
