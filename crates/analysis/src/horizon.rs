//! `scenery3d horizon`: the horizon the model makes around an observer, and where the Sun and
//! the Moon rise and set over it.
//!
//! - [`horizon_profile`]: per azimuth (true, from north through east) the highest altitude at
//!   which a ray from the eye meets a shadow caster of the scene (alpha holes let rays through).
//!   Rays go down from the zenith in steps of [`COARSE_STEP_DEG`]; the first hit is refined by
//!   bisection to 0.001°. A feature thinner than the coarse step in altitude (a wire, a thin
//!   lintel seen edge-on) can be missed. No hit at all gives `None`: open space down to the
//!   astronomical horizon. Altitudes are geometric directions in the world frame, which are
//!   apparent (refracted) altitudes: the model is inside the atmosphere's refraction.
//! - [`rise_set_points`]: for the Sun at the equinoxes and solstices of a year and the Moon at
//!   the major and minor standstills (geocentric declination ±(ε + i) and ±(ε − i), ε the true
//!   obliquity of the year, i = 5.145° the mean inclination of the lunar orbit; the monthly
//!   extremes stray from these by up to ±0.15° with the 173-day wobble of the inclination),
//!   the diurnal circle at constant declination is followed in hour angle and the first
//!   moment the upper limb's apparent altitude reaches the horizon (rising) and the last
//!   moment it is above it (setting) are found. The horizon used is max(profile, 0°): the
//!   upper limb on the astronomical horizon, as [`astro::events`], where the model is lower
//!   or absent. Topocentric parallax lowers the body by π·cos h (π = asin(a⊕/Δ), Δ the
//!   distance: the Sun's at the event, the Moon's mean 385 000 km).

use crate::error::AnalysisError;
use crate::geometry::Geometry;
use astro::calendar::{Calendar, Date};
use astro::ephem::{apparent, Body, Epoch};
use astro::events::{seasons, EventKind, EventOptions};
use astro::orientation::Orientation;
use astro::time::{check_range, julian_epoch};
use astro::topocentric::{Atmosphere, Observer};
use glam::DVec3;
use rayon::prelude::*;

/// Altitude step of the downward ray scan, degrees.
pub const COARSE_STEP_DEG: f64 = 0.25;

/// Mean inclination of the Moon's orbit to the ecliptic, degrees.
pub const LUNAR_INCLINATION_DEG: f64 = 5.145;

/// Mean Earth–Moon distance used for the standstills' parallax and semidiameter, km.
const MOON_DISTANCE_KM: f64 = 385_000.0;

/// WGS 84 equatorial radius, km (horizontal parallax).
const EARTH_RADIUS_KM: f64 = 6378.137;

/// The horizon around an eye.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HorizonProfile {
    /// The eye, world frame, metres.
    pub eye_world: [f64; 3],
    /// Azimuth step, degrees.
    pub step_deg: f64,
    /// Azimuths, degrees: 0, step, 2·step, … below 360.
    pub azimuth_deg: Vec<f64>,
    /// Highest altitude of geometry at each azimuth, degrees (apparent); `None`: no geometry.
    pub altitude_deg: Vec<Option<f64>>,
    /// Distance to the geometry that makes the horizon, metres.
    pub distance_m: Vec<Option<f64>>,
    /// The lowest horizon a body rises over, degrees: 0 (the astronomical horizon) for a
    /// model's own profile, −90 for a profile that covers every azimuth (a terrain's, from a
    /// mountain top it lies below 0°).
    #[serde(skip)]
    pub floor_deg: f64,
}

impl HorizonProfile {
    /// The profile's altitude (degrees) at azimuth `az_deg`, linear between samples; −90° where
    /// there is no geometry.
    pub fn altitude_at(&self, az_deg: f64) -> f64 {
        let n = self.altitude_deg.len();
        if n == 0 || !az_deg.is_finite() {
            return -90.0;
        }
        let x = az_deg.rem_euclid(360.0) / self.step_deg;
        let i = (x.floor() as usize) % n;
        let j = (i + 1) % n;
        let f = x - x.floor();
        let v = |k: usize| self.altitude_deg[k].unwrap_or(-90.0);
        v(i) + (v(j) - v(i)) * f
    }

    /// The horizon over which a body rises, degrees: max(profile, [`HorizonProfile::floor_deg`]).
    pub fn effective_altitude_at(&self, az_deg: f64) -> f64 {
        self.altitude_at(az_deg).max(self.floor_deg)
    }

    /// The profile of a complete horizon line (every azimuth known), from `eye_world`.
    pub fn of_line(line: &scene::horizon_line::HorizonLine, eye_world: [f64; 3]) -> HorizonProfile {
        HorizonProfile {
            eye_world,
            step_deg: line.step_deg(),
            azimuth_deg: (0..line.len()).map(|k| line.azimuth_deg(k)).collect(),
            altitude_deg: line.altitude_deg.iter().map(|&a| Some(a)).collect(),
            distance_m: line.distance_m.clone(),
            floor_deg: -90.0,
        }
    }

    /// The profile as a horizon line: −90° where there is no geometry.
    pub fn to_line(&self) -> scene::horizon_line::HorizonLine {
        scene::horizon_line::HorizonLine {
            altitude_deg: self.altitude_deg.iter().map(|a| a.unwrap_or(-90.0)).collect(),
            distance_m: self.distance_m.clone(),
        }
    }

    /// The highest altitude of the profile, degrees (−90 with no geometry).
    pub fn max_altitude(&self) -> f64 {
        self.altitude_deg.iter().flatten().fold(-90.0, |m, &a| m.max(a))
    }
}

/// Unit direction, world frame, of azimuth `az` and altitude `alt` (radians).
fn dir(az: f64, alt: f64) -> DVec3 {
    DVec3::from_array(Observer::enu(az, alt))
}

/// The horizon of `geometry` seen from `eye` (world frame, metres), every `step_deg` degrees
/// of azimuth (0.1° is the command line's default), in parallel over azimuths. See the module
/// documentation for the method.
pub fn horizon_profile(geometry: &Geometry, eye: DVec3, step_deg: f64) -> Result<HorizonProfile, AnalysisError> {
    if !eye.is_finite() {
        return Err(AnalysisError::NotFinite { what: "the eye position", value: eye.to_array() });
    }
    if !(step_deg.is_finite() && (0.001..=45.0).contains(&step_deg)) {
        return Err(AnalysisError::BadSetting {
            what: "azimuth step",
            value: step_deg,
            why: "give degrees in [0.001, 45]",
        });
    }
    let n = (360.0 / step_deg).round().max(1.0) as usize;
    let step_deg = 360.0 / n as f64;
    let o = eye.as_vec3();
    let hit = |az: f64, alt: f64| geometry.blocked(o, dir(az, alt).as_vec3());
    let per_az: Vec<(Option<f64>, Option<f64>)> = (0..n)
        .into_par_iter()
        .map(|k| {
            let az = (k as f64 * step_deg).to_radians();
            let m = (180.0 / COARSE_STEP_DEG) as usize;
            let first = (1..m).find(|&i| hit(az, (90.0 - i as f64 * COARSE_STEP_DEG).to_radians()));
            let Some(i) = first else { return (None, None) };
            let (mut above, mut below) = (90.0 - (i - 1) as f64 * COARSE_STEP_DEG, 90.0 - i as f64 * COARSE_STEP_DEG);
            while above - below > 0.001 {
                let mid = 0.5 * (above + below);
                if hit(az, mid.to_radians()) {
                    below = mid;
                } else {
                    above = mid;
                }
            }
            let d = dir(az, below.to_radians()).as_vec3();
            let t = geometry.occluder().bvh().intersect(o, d, 0.0, f32::INFINITY).map(|h| h.t as f64);
            (Some(0.5 * (above + below)), t)
        })
        .collect();
    Ok(HorizonProfile {
        eye_world: eye.to_array(),
        step_deg,
        azimuth_deg: (0..n).map(|k| k as f64 * step_deg).collect(),
        altitude_deg: per_az.iter().map(|p| p.0).collect(),
        distance_m: per_az.iter().map(|p| p.1).collect(),
        floor_deg: 0.0,
    })
}

/// Where a diurnal circle meets the horizon.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HorizonCrossing {
    /// Azimuth of the body's centre, degrees.
    pub azimuth_deg: f64,
    /// Apparent altitude of the centre then, degrees.
    pub altitude_deg: f64,
    /// The horizon's altitude there (max(profile, 0)), degrees.
    pub horizon_altitude_deg: f64,
    /// Local hour angle, degrees (negative east of the meridian).
    pub hour_angle_deg: f64,
}

/// One body at one declination: its rise and set over the horizon profile.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DiurnalPath {
    /// What it is: `march_equinox`, `june_solstice`, `september_equinox`,
    /// `december_solstice` (Sun), `major_standstill_north`, `major_standstill_south`,
    /// `minor_standstill_north`, `minor_standstill_south` (Moon).
    pub label: String,
    /// `sun` or `moon`.
    pub body: String,
    /// The event's instant for the Sun (Julian date UT); `None` for the standstills.
    pub jd_ut: Option<f64>,
    /// Geocentric apparent declination held over the day, degrees.
    pub declination_deg: f64,
    /// Angular radius, degrees.
    pub semidiameter_deg: f64,
    /// Horizontal parallax, degrees.
    pub parallax_deg: f64,
    /// Rising over the model's horizon (`None`: never rises or never sets).
    pub rise: Option<HorizonCrossing>,
    /// Setting.
    pub set: Option<HorizonCrossing>,
    /// Rising over the astronomical horizon (the upper limb at apparent 0°), for comparison.
    pub rise_astronomical: Option<HorizonCrossing>,
    /// Setting over it.
    pub set_astronomical: Option<HorizonCrossing>,
    /// The path as (azimuth, apparent altitude of the centre) in degrees, every 0.25° of hour
    /// angle, where above −10° (for plots; not serialised).
    #[serde(skip)]
    pub arc: Vec<[f64; 2]>,
}

/// The rise and set azimuths of a year over a profile.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RiseSetPoints {
    /// The year (astronomical numbering).
    pub year: i64,
    /// Observer's geodetic latitude, degrees.
    pub latitude_deg: f64,
    /// True obliquity of the ecliptic at the middle of the year, degrees.
    pub obliquity_deg: f64,
    /// Sun at the four seasons (in time order), then the Moon at the four standstill extremes.
    pub paths: Vec<DiurnalPath>,
    /// Rise and set azimuth over the model's horizon for Sun declinations from −ε to +ε.
    pub sun_curve: Vec<CurvePoint>,
    /// The same for the Moon from −(ε + i) to +(ε + i).
    pub moon_curve: Vec<CurvePoint>,
}

/// Rise and set azimuths at one declination.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CurvePoint {
    /// Declination, degrees.
    pub declination_deg: f64,
    /// Rise azimuth over the model's horizon, degrees.
    pub rise_azimuth_deg: Option<f64>,
    /// Set azimuth, degrees.
    pub set_azimuth_deg: Option<f64>,
}

/// The diurnal circle of a body at declination `dec` for latitude `lat` (radians).
#[derive(Debug, Clone, Copy)]
struct Circle {
    sin_lat: f64,
    cos_lat: f64,
    dec: f64,
    semidiameter: f64,
    parallax: f64,
    atmosphere: Atmosphere,
}

impl Circle {
    /// (azimuth, topocentric airless altitude of the centre), radians, at hour angle `h`.
    fn az_alt(&self, h: f64) -> (f64, f64) {
        let (sd, cd) = self.dec.sin_cos();
        let (sh, ch) = h.sin_cos();
        let alt = (self.sin_lat * sd + self.cos_lat * cd * ch).clamp(-1.0, 1.0).asin();
        let az = (-cd * sh).atan2(sd * self.cos_lat - cd * ch * self.sin_lat).rem_euclid(std::f64::consts::TAU);
        (az, alt - (self.parallax.sin() * alt.cos()).asin())
    }

    /// Apparent altitude of the upper limb minus the horizon `hz` (degrees of azimuth in, degrees out).
    fn g(&self, h: f64, hz: &impl Fn(f64) -> f64) -> f64 {
        let (az, alt) = self.az_alt(h);
        let limb = alt + self.semidiameter;
        (limb + self.atmosphere.refraction_from_true(limb)).to_degrees() - hz(az.to_degrees())
    }

    fn crossing(&self, h: f64, hz: &impl Fn(f64) -> f64) -> HorizonCrossing {
        let (az, alt) = self.az_alt(h);
        HorizonCrossing {
            azimuth_deg: az.to_degrees(),
            altitude_deg: (alt + self.atmosphere.refraction_from_true(alt)).to_degrees(),
            horizon_altitude_deg: hz(az.to_degrees()),
            hour_angle_deg: h.to_degrees(),
        }
    }

    /// First rise (scanning the hour angle from −180° up to 0°) and last set (from +180° down
    /// to 0°) over the horizon `hz`, bisected to 1e-7 rad of hour angle.
    fn rise_set(&self, hz: &impl Fn(f64) -> f64) -> (Option<HorizonCrossing>, Option<HorizonCrossing>) {
        let n = 3600;
        let find = |sign: f64| {
            let hs = |i: usize| sign * std::f64::consts::PI * (1.0 - i as f64 / n as f64);
            let mut prev = self.g(hs(0), hz);
            for i in 1..=n {
                let cur = self.g(hs(i), hz);
                if prev < 0.0 && cur >= 0.0 {
                    let (mut lo, mut hi) = (hs(i - 1), hs(i));
                    while (hi - lo).abs() > 1e-7 {
                        let mid = 0.5 * (lo + hi);
                        if self.g(mid, hz) < 0.0 {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    return Some(self.crossing(0.5 * (lo + hi), hz));
                }
                prev = cur;
            }
            None
        };
        (find(-1.0), find(1.0))
    }

    fn arc(&self) -> Vec<[f64; 2]> {
        (0..=1440)
            .filter_map(|i| {
                let h = (-180.0 + i as f64 * 0.25).to_radians();
                let (az, alt) = self.az_alt(h);
                let app = (alt + self.atmosphere.refraction_from_true(alt)).to_degrees();
                (app > -10.0).then_some([az.to_degrees(), app])
            })
            .collect()
    }
}

/// The rise and set points of the Sun and the Moon over `profile` in `year` (astronomical
/// numbering, standard calendar) for `observer`, with the atmosphere and ΔT of `opts`. See the
/// module documentation. Errors: a year outside the astronomy engine's range.
pub fn rise_set_points(
    profile: &HorizonProfile,
    observer: &Observer,
    year: i64,
    opts: &EventOptions,
) -> Result<RiseSetPoints, AnalysisError> {
    let jd = |y: i64| {
        Calendar::Standard
            .jd(Date { year: y, month: 1, day: 1 }, 0.0)
            .map_err(|_| AnalysisError::OutOfRange { jd: f64::NAN, year: y as f64 })
    };
    let (from, to) = (jd(year)?, jd(year + 1)?);
    for j in [from, to] {
        check_range(j, "UT").map_err(|_| AnalysisError::OutOfRange { jd: j, year: julian_epoch(j) })?;
    }
    let tt = |ut: f64| ut + opts.delta_t.at_ut(ut).seconds / 86_400.0;
    let eps = Orientation::at(tt(0.5 * (from + to))).eps_true();
    let hz = |az: f64| profile.effective_altitude_at(az);
    let flat = |_: f64| 0.0;
    let circle = |dec: f64, dist_km: f64, radius_km: f64| Circle {
        sin_lat: observer.lat.sin(),
        cos_lat: observer.lat.cos(),
        dec,
        semidiameter: (radius_km / dist_km).asin(),
        parallax: (EARTH_RADIUS_KM / dist_km).asin(),
        atmosphere: opts.atmosphere,
    };
    let path = |label: &str, body: Body, jd_ut: Option<f64>, c: Circle| {
        let (rise, set) = c.rise_set(&hz);
        let (rise_astronomical, set_astronomical) = c.rise_set(&flat);
        DiurnalPath {
            label: label.to_string(),
            body: body.name().to_string(),
            jd_ut,
            declination_deg: c.dec.to_degrees(),
            semidiameter_deg: c.semidiameter.to_degrees(),
            parallax_deg: c.parallax.to_degrees(),
            rise,
            set,
            rise_astronomical,
            set_astronomical,
            arc: c.arc(),
        }
    };
    let mut paths = Vec::new();
    let mut ev: Vec<_> = seasons(observer, from, to, opts)
        .into_iter()
        .filter(|e| {
            matches!(
                e.kind,
                EventKind::MarchEquinox
                    | EventKind::JuneSolstice
                    | EventKind::SeptemberEquinox
                    | EventKind::DecemberSolstice
            )
        })
        .collect();
    ev.sort_by(|a, b| a.jd_ut.total_cmp(&b.jd_ut));
    for e in ev {
        let a = apparent(Body::Sun, &Epoch::at(tt(e.jd_ut)));
        paths.push(path(e.kind.name(), Body::Sun, Some(e.jd_ut), circle(a.dec, a.distance_km, Body::Sun.radius_km())));
    }
    let i = LUNAR_INCLINATION_DEG.to_radians();
    for (label, dec) in [
        ("major_standstill_north", eps + i),
        ("minor_standstill_north", eps - i),
        ("minor_standstill_south", -(eps - i)),
        ("major_standstill_south", -(eps + i)),
    ] {
        paths.push(path(label, Body::Moon, None, circle(dec, MOON_DISTANCE_KM, Body::Moon.radius_km())));
    }
    let curve = |limit: f64, dist: f64, radius: f64| {
        let n = 60;
        (0..=n)
            .map(|k| {
                let dec = -limit + 2.0 * limit * k as f64 / n as f64;
                let (r, s) = circle(dec, dist, radius).rise_set(&hz);
                CurvePoint {
                    declination_deg: dec.to_degrees(),
                    rise_azimuth_deg: r.map(|c| c.azimuth_deg),
                    set_azimuth_deg: s.map(|c| c.azimuth_deg),
                }
            })
            .collect::<Vec<_>>()
    };
    Ok(RiseSetPoints {
        year,
        latitude_deg: observer.lat.to_degrees(),
        obliquity_deg: eps.to_degrees(),
        paths,
        sun_curve: curve(eps, astro::topocentric::AU_KM, Body::Sun.radius_km()),
        moon_curve: curve(eps + i, MOON_DISTANCE_KM, Body::Moon.radius_km()),
    })
}
