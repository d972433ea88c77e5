//! Geocentric apparent places of the Sun, the Moon and the planets.
//!
//! Pipeline (the classical one, e.g. *Explanatory Supplement* 3rd ed. §7.2):
//! 1. Heliocentric J2000-ecliptic positions from VSOP87B (planets, the Earth) and the
//!    geocentric Moon from ELP/MPP02 ([`crate::series`]), TDB ≈ TT; Jupiter … Neptune with
//!    their DE406-fitted corrections over −3100 … +3100 ([`crate::vsop_correction`]).
//! 2. Light time: the planet at t − τ with τ = |P(t − τ) − E(t)|/c (iterated); the Moon at
//!    t − 1.282 s (its mean light time; the error this leaves is < 0.05″), less the Earth's
//!    motion in that time; the Sun stays at the heliocentric origin, so its geometric direction
//!    is −E(t).
//! 3. Annual aberration with the Earth's heliocentric velocity (the analytic derivative of
//!    VSOP87), to first order in v/c (the second-order term is < 0.002″). Gravitational
//!    deflection by the Sun is neglected (< 0.01″ beyond 10° from the Sun; up to 0.4″ for a
//!    planet passing within a few degrees of it).
//! 4. J2000 ecliptic → J2000 equator (ε0 = 84381.406″) → true equator and equinox of date with
//!    the long-term precession and IAU 2000B nutation ([`crate::orientation`]); the true
//!    ecliptic of date with the true obliquity.

use crate::orientation::{ecliptic_j2000_to_equatorial, equatorial_to_ecliptic, mxv, Orientation};
use crate::series::{Elp, Planet, Vsop87};
use crate::topocentric::AU_KM;

/// The Moon's mean light time, seconds (384 400 km / c). Using it for every instant leaves
/// an error below 0.05″ (the distance varies by ±5.5 %).
const MOON_LIGHT_TIME_S: f64 = 1.2822;

/// Speed of light, AU per day.
pub const C_AU_PER_DAY: f64 = 173.144_632_674_240_3;

/// A body of the solar system that scenery3d shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Body {
    /// The Sun.
    Sun,
    /// The Moon.
    Moon,
    /// Mercury.
    Mercury,
    /// Venus.
    Venus,
    /// Mars.
    Mars,
    /// Jupiter.
    Jupiter,
    /// Saturn.
    Saturn,
    /// Uranus.
    Uranus,
    /// Neptune.
    Neptune,
}

/// A body name that is not one of ours.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown body `{0}`; expected one of sun, moon, mercury, venus, mars, jupiter, saturn, uranus, neptune")]
pub struct UnknownBody(pub String);

impl Body {
    /// All bodies in the order of CONVENTIONS.md.
    pub const ALL: [Body; 9] = [
        Body::Sun,
        Body::Moon,
        Body::Mercury,
        Body::Venus,
        Body::Mars,
        Body::Jupiter,
        Body::Saturn,
        Body::Uranus,
        Body::Neptune,
    ];

    /// The CONVENTIONS.md name.
    pub fn name(self) -> &'static str {
        match self {
            Body::Sun => "sun",
            Body::Moon => "moon",
            Body::Mercury => "mercury",
            Body::Venus => "venus",
            Body::Mars => "mars",
            Body::Jupiter => "jupiter",
            Body::Saturn => "saturn",
            Body::Uranus => "uranus",
            Body::Neptune => "neptune",
        }
    }

    /// Parses a name (case-insensitive).
    pub fn parse(s: &str) -> Result<Body, UnknownBody> {
        Body::ALL
            .into_iter()
            .find(|b| b.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| UnknownBody(s.to_string()))
    }

    fn planet(self) -> Option<Planet> {
        Some(match self {
            Body::Mercury => Planet::Mercury,
            Body::Venus => Planet::Venus,
            Body::Mars => Planet::Mars,
            Body::Jupiter => Planet::Jupiter,
            Body::Saturn => Planet::Saturn,
            Body::Uranus => Planet::Uranus,
            Body::Neptune => Planet::Neptune,
            Body::Sun | Body::Moon => return None,
        })
    }

    /// Mean radius in km (IAU WGCCRE 2015: equatorial radii of the planets; Sun 695 700 km,
    /// IAU 2015 B3; Moon 1737.4 km).
    pub fn radius_km(self) -> f64 {
        match self {
            Body::Sun => 695_700.0,
            Body::Moon => 1_737.4,
            Body::Mercury => 2_440.53,
            Body::Venus => 6_051.8,
            Body::Mars => 3_396.19,
            Body::Jupiter => 71_492.0,
            Body::Saturn => 60_268.0,
            Body::Uranus => 25_559.0,
            Body::Neptune => 24_764.0,
        }
    }
}

/// Quantities shared by every body at one instant: Earth orientation and the Earth's
/// heliocentric state. Compute once per instant and reuse for all bodies.
#[derive(Debug, Clone, Copy)]
pub struct Epoch {
    /// Julian date, TT.
    pub jd_tt: f64,
    /// Earth orientation.
    pub orientation: Orientation,
    /// Earth, heliocentric, AU, J2000 ecliptic.
    pub earth: [f64; 3],
    /// Earth velocity, AU/day, J2000 ecliptic.
    pub earth_velocity: [f64; 3],
}

impl Epoch {
    /// Evaluates the Earth's state at `jd_tt` from the per-thread Chebyshev cache
    /// ([`Vsop87::earth_cached`], < 10⁻¹⁰ AU), with the orientation interpolated from the
    /// per-thread quarter-day cache ([`Orientation::interpolated`], < 0.001″).
    pub fn at(jd_tt: f64) -> Epoch {
        let (earth, earth_velocity) = Vsop87::get().earth_cached(jd_tt);
        Epoch { jd_tt, orientation: Orientation::interpolated(jd_tt), earth, earth_velocity }
    }

    /// The orientation computed exactly at `jd_tt` (one evaluation, where the quarter-day cache
    /// of [`Epoch::at`] computes two nodes), the Earth from the per-thread Chebyshev cache: for
    /// callers that visit each instant once (the nodes of a [`crate::track::Track`]).
    pub fn at_exact_orientation(jd_tt: f64) -> Epoch {
        let (earth, earth_velocity) = Vsop87::get().earth_cached(jd_tt);
        Epoch { jd_tt, orientation: Orientation::at(jd_tt), earth, earth_velocity }
    }

    /// As [`Epoch::at`] but with everything computed from the series and models directly.
    pub fn exact(jd_tt: f64) -> Epoch {
        let (earth, earth_velocity) = Vsop87::get().xyz_and_velocity(Planet::Earth, jd_tt);
        Epoch { jd_tt, orientation: Orientation::at(jd_tt), earth, earth_velocity }
    }
}

/// A geocentric apparent place.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Apparent {
    /// The body.
    pub body: Body,
    /// Unit vector of the apparent direction, true equator and equinox of date.
    pub direction_tod: [f64; 3],
    /// Apparent right ascension, radians [0, 2π), true equator and equinox of date.
    pub ra: f64,
    /// Apparent declination, radians.
    pub dec: f64,
    /// Apparent ecliptic longitude, radians [0, 2π), true ecliptic and equinox of date.
    pub ecl_lon: f64,
    /// Apparent ecliptic latitude, radians.
    pub ecl_lat: f64,
    /// Distance from the Earth's centre, km (light-time corrected geometric distance).
    pub distance_km: f64,
    /// Heliocentric position of the body at the time the light left it, AU, J2000 ecliptic
    /// (zero for the Sun).
    pub helio_au: [f64; 3],
    /// Geocentric position of the body at the light's departure, AU, J2000 ecliptic.
    pub geo_au: [f64; 3],
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Spherical angles (longitude in [0, 2π), latitude) of a vector.
pub fn spherical(v: [f64; 3]) -> (f64, f64) {
    (v[1].atan2(v[0]).rem_euclid(std::f64::consts::TAU), v[2].atan2((v[0] * v[0] + v[1] * v[1]).sqrt()))
}

/// The apparent direction (unit vector, true equator and equinox of date) of a geometric
/// geocentric position `geo` (J2000 ecliptic, any unit): annual aberration with the Earth's
/// velocity (first order in v/c), then J2000 ecliptic → equator → true of date.
pub(crate) fn apparent_direction_tod(geo: [f64; 3], e: &Epoch) -> [f64; 3] {
    let d = norm(geo);
    let u = [geo[0] / d, geo[1] / d, geo[2] / d];
    let b = e.earth_velocity.map(|x| x / C_AU_PER_DAY);
    let ub = u[0] * b[0] + u[1] * b[1] + u[2] * b[2];
    let a = [u[0] + b[0] - ub * u[0], u[1] + b[1] - ub * u[1], u[2] + b[2] - ub * u[2]];
    let an = norm(a);
    let a = [a[0] / an, a[1] / an, a[2] / an];
    mxv(&e.orientation.true_of_date, ecliptic_j2000_to_equatorial(a))
}

/// The geocentric apparent place of `body` at the epoch `e`.
pub fn apparent(body: Body, e: &Epoch) -> Apparent {
    let (geo, helio) = match body {
        Body::Sun => ([-e.earth[0], -e.earth[1], -e.earth[2]], [0.0; 3]),
        Body::Moon => {
            // The Moon where the light left it, seen from where the Earth is now: its
            // geocentric position at t − τ minus the Earth's own motion during τ (38 km, 20″,
            // which the annual aberration then nearly cancels).
            let tau = MOON_LIGHT_TIME_S / 86_400.0;
            let m = Elp::get().xyz(e.jd_tt - tau);
            let g = [0, 1, 2].map(|k| m[k] / AU_KM - e.earth_velocity[k] * tau);
            (g, [g[0] + e.earth[0], g[1] + e.earth[1], g[2] + e.earth[2]])
        }
        _ => {
            let p = body.planet().unwrap_or(Planet::Mars);
            let v = Vsop87::get();
            let mut tau = 0.0;
            let mut hp = v.xyz_corrected(p, e.jd_tt);
            for _ in 0..3 {
                let g = sub(hp, e.earth);
                tau = norm(g) / C_AU_PER_DAY;
                hp = v.xyz_corrected(p, e.jd_tt - tau);
            }
            let _ = tau;
            (sub(hp, e.earth), hp)
        }
    };
    let d = norm(geo);
    let tod = apparent_direction_tod(geo, e);
    let (ra, dec) = spherical(tod);
    let (ecl_lon, ecl_lat) = spherical(equatorial_to_ecliptic(tod, e.orientation.eps_true()));
    Apparent {
        body,
        direction_tod: tod,
        ra,
        dec,
        ecl_lon,
        ecl_lat,
        distance_km: d * AU_KM,
        helio_au: helio,
        geo_au: geo,
    }
}

#[cfg(test)]
mod tests;
