//! From the astronomy engine's sky to what the renderer draws, in physical units: the
//! illuminance of the Sun, the Moon and Venus from their magnitudes
//! ([`astro::photometry::illuminance_lux`]), through the atmosphere of
//! [`astro::atmosphere::SkyModel`] (transmittance for the direct light and the discs, scattered
//! light for the sky and its illuminance), the night sky's glow, and the stars of the catalogue
//! with their colours. An exposure follows the scene's illuminance so that noon and a moonlit
//! night both land in the display's range; [`Composed::light`] is the scene's light in the same
//! display units, so the sky lights the scene's ambient term with what it shows.

use super::{Disc, SkyFrame, SkyPoint, VIEW_HEIGHT, VIEW_WIDTH};
use crate::offscreen::FrameLight;
use astro::atmosphere::{luminance, night_sky_luminance, SkyModel};
use astro::ephem::{Body, Epoch};
use astro::light::LightSource;
use astro::photometry::{colour_of_bv, illuminance_lux};
use astro::sky::{BodySky, Sky};
use astro::topocentric::{Atmosphere, Observer};
use rayon::prelude::*;
use std::f64::consts::PI;

/// The sky of one instant in display units, and the scene's light to match.
#[derive(Debug, Clone, PartialEq)]
pub struct Composed {
    /// What the sky pass draws.
    pub sky: SkyFrame,
    /// The scene's light: the brightest direct light (Sun, Moon or Venus) with its
    /// illuminance/π × exposure, the sky's illuminance/π × exposure as the ambient term from
    /// above, the sky model's ground albedo for the light the ground reflects from below
    /// ([`FrameLight::ground_albedo`]; the app puts the scene's own there), and emission at
    /// [`EMISSION_CD_M2`] × exposure.
    pub light: FrameLight,
    /// The body whose direct light casts the shadows (`None` when none is above the horizon).
    pub source: LightSource,
    /// Exposure: display value per cd/m².
    pub exposure: f64,
    /// Illuminance of a horizontal surface, lux (direct + sky + night sky).
    pub horizontal_lux: f64,
    /// The eye's adaptation to the dark, 0 … 1 ([`night_vision`] of `horizontal_lux`).
    pub night_vision: f64,
}

/// The eye's adaptation to the dark, 0 (cones only) … 1 (rods only), for a scene whose
/// horizontal illuminance is `lux`: the adapting luminance is taken as a fifth of a white
/// diffuser's, L = 0.2 · E/π cd/m², and the mesopic range as 0.001 … 3 cd/m² (CIE 191:2010),
/// linear in log L between them. Sunset (400 lx) gives 0, a full Moon (0.25 lx) 0.65, a
/// moonless night 1.
pub fn night_vision(lux: f64) -> f64 {
    let l = (0.2 * lux.max(0.0) / PI).max(1e-9);
    ((3f64.log10() - l.log10()) / (3f64.log10() - 0.001f64.log10())).clamp(0.0, 1.0)
}

/// Linear limb-darkening coefficients of the Sun at 680, 550 and 440 nm, I(μ)/I(1) = 1 − u(1 −
/// μ): interpolated from Allen's Astrophysical Quantities (4th ed., Cox 2000, table 14.17).
pub const SUN_LIMB_DARKENING: [f64; 3] = [0.48, 0.60, 0.73];

/// Surface brightness of earthshine relative to the full Moon's, at new Moon (the Earth full as
/// seen from the Moon): about 4 × 10⁻⁴ (earthshine near 12 mag/arcsec² against the full Moon's
/// 3.5; Goode et al. 2001, GRL 28, 1671, measure the Earth's albedo behind it).
pub const EARTHSHINE_AT_NEW_MOON: f64 = 4e-4;

/// Luminance of a material's emission `Ke` = 1, cd/m² (a lit window or a lamp's shade; a
/// candle's flame is about 10⁴): the physically lit frame shows emission at this luminance ×
/// the exposure, so a fire glows at night, shows at dusk and vanishes by day, as it does to the
/// eye, instead of Stellarium's switch (emission on below a solar altitude of −8°, off by day)
/// at a display value that ignored the exposure. glTF's emissive factor × strength maps to
/// `Ke` unchanged (as real-time engines read 1 as a bright surface; the strength extension's
/// text names cd/m², which would show it ten times dimmer).
pub const EMISSION_CD_M2: f64 = 10.0;

/// Display value of the largest channel at the centre of the Sun's disc when the scene's
/// exposure would make it brighter (6 stops over the display's white): the eye adapts to the
/// disc when it looks at it, so a Sun low enough to look at shows the colour of its light (red
/// at the horizon, orange and yellow above, white once its light is; the tone map's path to
/// white does the rest), and stays brighter than the aureole around it (at most about 4 stops
/// over at a 2° Sun). Unbounded, the disc is 10 to 20 stops over and white at every altitude.
pub const SUN_DISC_DISPLAY: f64 = 64.0;

/// Display value of the full Moon's surface when the scene's exposure would make it brighter
/// (the eye adapted to the disc, [`super::Disc::adaptation`]): near white after the tone map;
/// the face's albedo ([`super::moon_map`]) is then applied after the tone map, so the maria
/// keep their contrast on the curve's shoulder.
pub const MOON_DISC_DISPLAY: f64 = 2.0;

/// The largest display value of the earthshine (at new Moon; less as the lit part grows).
pub const EARTHSHINE_DISPLAY: f64 = 0.12;

/// Mean B − V of the planets (Mallama 2017 and the Astronomical Almanac), for their colour.
fn planet_bv(b: Body) -> f64 {
    match b {
        Body::Mercury => 0.93,
        Body::Venus => 0.82,
        Body::Mars => 1.36,
        Body::Jupiter => 0.83,
        Body::Saturn => 1.04,
        Body::Uranus => 0.56,
        Body::Neptune => 0.41,
        Body::Sun | Body::Moon => 0.65,
    }
}

/// The display value (before the tone map) that a white diffuser lit by `l_white` cd/m² gets:
/// 0.9 in full daylight (10⁴ cd/m², 31 klx), falling with the logarithm of the luminance to
/// 0.07 at 0.04 cd/m² and below, so sunset, dusk and moonlight look darker than noon, as they do
/// to the eye, and a moonless night is near black with its stars bright (after Krawczyk, Myszkowski & Seidel 2005, "Lightness perception in
/// tone reproduction for high dynamic range images", whose key value also falls with the log
/// luminance).
pub fn key_value(l_white: f64) -> f64 {
    0.9 * ((l_white.max(1e-9).log10() + 2.5) / 6.5).clamp(0.08, 1.0)
}

/// Exposure (display value per cd/m²) for a scene whose horizontal illuminance is `lux`, of
/// which the fraction `direct` comes straight from the Sun, the Moon or Venus. A scene lit by
/// the sky alone (dusk, dawn) is exposed one stop darker than [`key_value`] says, as a
/// photographer exposes a scene whose sky is the brightest thing in it: otherwise the sky,
/// whose mean radiance then equals the white diffuser's, would show as white.
pub fn exposure_for(lux: f64, direct: f64) -> f64 {
    let l_white = lux.max(1e-6) / PI;
    key_value(l_white) * (0.5 + 0.5 * direct.clamp(0.0, 1.0)) / l_white
}

/// The Moon's rotation axis in the observer's frame (east, north, up) at epoch `e` (sidereal time
/// `gast`, radians): the pole of the true
/// ecliptic of date, (0, −sin ε, cos ε) in the true equator and equinox, to within the 1.54° of
/// the Moon's equator to the ecliptic (Cassini's laws; see [`super::moon_map`]).
fn moon_axis(sky: &Sky, e: &Epoch, gast: f64) -> [f32; 3] {
    let eps = e.orientation.eps_true();
    let (az, alt) = sky.observer.az_alt([0.0, -eps.sin(), eps.cos()], gast);
    to_f32(Observer::enu(az, alt))
}

fn scale3(v: [f64; 3], s: f64) -> [f32; 3] {
    v.map(|x| (x * s) as f32)
}

fn to_f32(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

/// The airless direction of a body (east, north, up).
fn geometric(b: &BodySky) -> [f64; 3] {
    Observer::enu(b.azimuth, b.altitude_airless)
}

/// Mean over the disc of the Lommel–Seeliger shading 2 cos i /(cos i + cos e) that the sky
/// shader applies, for the Sun at phase angle `phase` (radians): the lit disc's mean radiance
/// relative to the full Moon's.
fn mean_lunar_shading(phase: f64) -> f64 {
    // Disc coordinates (x right, y up), the Sun toward (sin phase, 0, cos phase) from the
    // observer's side (z toward the observer).
    let (sp, cp) = phase.sin_cos();
    let n = 48;
    let (mut sum, mut count) = (0.0, 0usize);
    for a in 0..n {
        for b in 0..n {
            let x = -1.0 + (a as f64 + 0.5) * 2.0 / n as f64;
            let y = -1.0 + (b as f64 + 0.5) * 2.0 / n as f64;
            let q = x * x + y * y;
            if q >= 1.0 {
                continue;
            }
            let z = (1.0 - q).sqrt();
            let cos_i = x * sp + z * cp;
            if cos_i > 0.0 {
                sum += 2.0 * cos_i / (cos_i + z);
            }
            count += 1;
        }
    }
    sum / count.max(1) as f64
}

/// How the exposure of a composed sky is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Exposure {
    /// A fixed exposure value at ISO 100 instead of the automatic one: exposure =
    /// 1 / (1.2 · 2^EV100) per cd/m² (Lagarde & de Rousiers 2014, "Moving Frostbite to
    /// Physically Based Rendering", eq. 12), e.g. 15 for a sunny day, 0 for a candle-lit room,
    /// −4 under a full Moon; the same for every frame of a series.
    pub ev100: Option<f64>,
    /// Compensation in stops added to the automatic or fixed exposure (+1 = twice as bright).
    pub compensation_ev: f64,
}

impl Exposure {
    /// The exposure (display value per cd/m²) given the automatic one.
    pub fn apply(&self, auto: f64) -> f64 {
        let base = match self.ev100 {
            Some(ev) if ev.is_finite() => 1.0 / (1.2 * 2f64.powf(ev)),
            _ => auto,
        };
        let c = if self.compensation_ev.is_finite() { self.compensation_ev.clamp(-20.0, 20.0) } else { 0.0 };
        base * 2f64.powf(c)
    }
}

/// Composes the sky of `sky` for an observer whose refraction is `refraction`, with the stars
/// when `stars` is set, at the automatic exposure. The model's observer height is the
/// observer's height above the ellipsoid (0 … 10 km).
pub fn compose(sky: &Sky, refraction: &Atmosphere, stars: bool) -> Composed {
    compose_with(sky, refraction, stars, &Exposure::default())
}

/// [`compose`] with the exposure chosen by `exposure`.
pub fn compose_with(sky: &Sky, refraction: &Atmosphere, stars: bool, exposure: &Exposure) -> Composed {
    let exposure_choice = exposure;
    let model = SkyModel::earth();
    let h = sky.observer.height_m.clamp(0.0, 10_000.0);
    let (sun, moon, venus) = (sky.body(Body::Sun), sky.body(Body::Moon), sky.body(Body::Venus));
    let lux = |b: &BodySky| illuminance_lux(b.illumination.magnitude);
    let (e_sun, e_moon) = (lux(sun), lux(moon));

    // Direct light on a surface facing each body, and the sky's illuminance it makes.
    let direct = |b: &BodySky| model.direct(h, b.altitude).map(|t| t * lux(b));
    let (d_sun, d_moon, d_venus) = (direct(sun), direct(moon), direct(venus));
    let sky_sun = model.diffuse_irradiance(h, geometric(sun)).map(|x| x * e_sun);
    let sky_moon = model.diffuse_irradiance(h, geometric(moon)).map(|x| x * e_moon);
    // The night sky's glow through the atmosphere: E = ∫ L T sin(h) dΩ over the hemisphere.
    let night_lux = {
        let n = 24;
        (0..n)
            .map(|k| {
                let alt = (k as f64 + 0.5) / n as f64 * PI / 2.0;
                let t = luminance(model.transmittance(h, alt));
                night_sky_luminance(alt) * t * alt.sin() * alt.cos() * 2.0 * PI * (PI / 2.0 / n as f64)
            })
            .sum::<f64>()
    };
    let horizontal = |d: [f64; 3], b: &BodySky| luminance(d) * b.altitude.sin().max(0.0);
    let horizontal_lux = horizontal(d_sun, sun)
        + horizontal(d_moon, moon)
        + horizontal(d_venus, venus)
        + luminance(sky_sun)
        + luminance(sky_moon)
        + night_lux;
    let direct_lux = horizontal(d_sun, sun) + horizontal(d_moon, moon) + horizontal(d_venus, venus);
    let exposure = exposure_choice.apply(exposure_for(horizontal_lux, direct_lux / horizontal_lux.max(1e-12)));

    // The light that casts shadows: the brightest direct light above the horizon.
    let candidates =
        [(LightSource::Sun, sun, d_sun), (LightSource::Moon, moon, d_moon), (LightSource::Venus, venus, d_venus)];
    let best = candidates
        .iter()
        .filter(|(_, b, d)| b.altitude > 0.0 && luminance(*d) > 0.0)
        .max_by(|a, b| luminance(a.2).total_cmp(&luminance(b.2)));
    let ambient = [0, 1, 2].map(|c| ((sky_sun[c] + sky_moon[c] + night_lux) * exposure / PI) as f32);
    let (source, light) = match best {
        Some(&(source, b, d)) => (
            source,
            FrameLight {
                direction: to_f32(b.direction_enu()),
                directional: scale3(d, exposure / PI),
                ambient,
                ground_albedo: Some(model.medium.ground_albedo.map(|a| a as f32)),
                specular: sky.light.specular as f32,
                emissive: (EMISSION_CD_M2 * exposure) as f32,
                angular_radius: if source == LightSource::Venus {
                    0.0
                } else {
                    (b.illumination.angular_diameter / 2.0) as f32
                },
            },
        ),
        None => (
            LightSource::None,
            FrameLight {
                direction: to_f32(sun.direction_enu()),
                directional: [0.0; 3],
                ambient,
                ground_albedo: Some(model.medium.ground_albedo.map(|a| a as f32)),
                specular: 0.0,
                emissive: (EMISSION_CD_M2 * exposure) as f32,
                angular_radius: 0.0,
            },
        ),
    };

    // The sky-view tables (in parallel), with the night sky's glow (azimuth-independent) in
    // the Sun's.
    let (mut sun_view, moon_view) = rayon::join(
        || model.sky_view(h, sun.altitude_airless, e_sun * exposure, VIEW_WIDTH, VIEW_HEIGHT).texels,
        || model.sky_view(h, moon.altitude_airless, e_moon * exposure, VIEW_WIDTH, VIEW_HEIGHT).texels,
    );
    for (j, row) in sun_view.chunks_mut(VIEW_WIDTH).enumerate() {
        let (_, alt) = astro::atmosphere::sky_view::sky_view_direction(0.0, (j as f64 + 0.5) / VIEW_HEIGHT as f64);
        if model.meets_ground(h, alt.sin()) {
            continue;
        }
        let t = model.transmittance(h, alt);
        let glow = night_sky_luminance(alt) * exposure;
        for px in row.iter_mut() {
            for c in 0..3 {
                px[c] += (glow * t[c]) as f32;
            }
        }
    }

    // The discs: radiance = transmitted illuminance / (solid angle × mean profile).
    let disc_solid_angle = |b: &BodySky| {
        let r = b.illumination.angular_diameter / 2.0;
        2.0 * PI * (1.0 - r.cos())
    };
    let sun_omega = disc_solid_angle(sun).max(1e-12);
    let sun_radiance = [0, 1, 2].map(|c| d_sun[c] * exposure / (sun_omega * (1.0 - SUN_LIMB_DARKENING[c] / 3.0)));
    let sun_brightest = sun_radiance.iter().copied().fold(0.0, f64::max);
    let sun_adapted = if sun_brightest > SUN_DISC_DISPLAY { SUN_DISC_DISPLAY / sun_brightest } else { 1.0 };
    let sun_disc = Disc {
        direction: to_f32(sun.direction_enu()),
        angular_radius: (sun.illumination.angular_diameter / 2.0) as f32,
        radiance: sun_radiance.map(|x| (x * sun_adapted) as f32),
        extra: to_f32(SUN_LIMB_DARKENING),
        sun_from_body: [0.0; 3],
        adaptation: sun_adapted as f32,
        axis: [0.0; 3],
    };
    // The epoch's orientation, once: the Moon's axis and the stars' places.
    let epoch = Epoch::at(sky.jd_tt);
    let gast = epoch.orientation.gast(sky.jd_ut);
    let moon_omega = disc_solid_angle(moon).max(1e-12);
    let phase = moon.illumination.phase_angle;
    let mean = mean_lunar_shading(phase).max(1e-6);
    // Toward the Sun from the Moon: the topocentric vectors' difference.
    let sun_v = sun.direction_enu().map(|x| x * sun.distance_km);
    let moon_v = moon.direction_enu().map(|x| x * moon.distance_km);
    let d = [0, 1, 2].map(|k| sun_v[k] - moon_v[k]);
    let dn = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt().max(1e-9);
    let t_moon = model.direct(h, moon.altitude);
    let full = illuminance_lux(-12.73) / moon_omega;
    let earthshine = EARTHSHINE_AT_NEW_MOON * full * (1.0 - phase.cos()) / 2.0;
    // The eye adapts to the Moon's disc when it looks at it: its exposure is capped so the full
    // Moon's surface reaches MOON_DISC_DISPLAY (details, phase and terminator stay visible
    // against a landscape exposed for moonlight), and the earthshine is shown with the scene's
    // exposure up to EARTHSHINE_DISPLAY × (1 − k)², k the lit fraction (the ashen light of a
    // crescent in twilight; beside a quarter's bright half the eye hardly sees it).
    let disc_exposure = exposure.min(MOON_DISC_DISPLAY / full);
    let lit_fraction = (1.0 + phase.cos()) / 2.0;
    let earthshine_cap = EARTHSHINE_DISPLAY * (1.0 - lit_fraction).powi(2);
    let moon_disc = Disc {
        direction: to_f32(moon.direction_enu()),
        angular_radius: (moon.illumination.angular_diameter / 2.0) as f32,
        radiance: [0, 1, 2].map(|c| (d_moon[c] * disc_exposure / (moon_omega * mean)) as f32),
        extra: [0, 1, 2].map(|c| (earthshine * t_moon[c] * exposure).min(earthshine_cap) as f32),
        sun_from_body: to_f32(d.map(|x| x / dn)),
        adaptation: (disc_exposure / exposure.max(1e-30)).min(1.0) as f32,
        axis: moon_axis(sky, &epoch, gast),
    };

    // Planets and stars (those above the horizon).
    let point = |dir: [f64; 3], alt: f64, v_mag: f64, bv: f64| {
        if alt < -0.02 {
            return None;
        }
        let t = model.direct(h, alt.max(0.0));
        let e = illuminance_lux(v_mag) * exposure;
        let c = colour_of_bv(bv);
        Some(SkyPoint { direction: to_f32(dir), flux: [0, 1, 2].map(|k| (e * c[k] * t[k]) as f32) })
    };
    let mut points: Vec<SkyPoint> = sky
        .bodies
        .iter()
        .filter(|b| !matches!(b.apparent.body, Body::Sun | Body::Moon))
        .filter_map(|b| point(b.direction_enu(), b.altitude, b.illumination.magnitude, planet_bv(b.apparent.body)))
        .collect();
    if stars {
        let star_points: Vec<SkyPoint> = astro::stars::catalogue()
            .par_iter()
            .filter_map(|s| {
                let (az, alt0) = sky.observer.az_alt(s.apparent_direction(&epoch), gast);
                let alt = alt0 + refraction.refraction_from_true(alt0);
                point(Observer::enu(az, alt), alt, s.v_mag as f64, s.b_v as f64)
            })
            .collect();
        points.extend(star_points);
    }
    let r = model.medium.ground_radius;
    Composed {
        sky: SkyFrame {
            sun_view,
            moon_view,
            sun_azimuth: sun.azimuth as f32,
            moon_azimuth: moon.azimuth as f32,
            sun: sun_disc,
            moon: moon_disc,
            points,
            horizon_dip: (r / (r + h)).clamp(-1.0, 1.0).acos() as f32,
        },
        light,
        source,
        exposure,
        horizontal_lux,
        night_vision: night_vision(horizontal_lux),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lunar_shading_is_one_at_full_and_falls_with_phase() {
        assert!((mean_lunar_shading(0.0) - 1.0).abs() < 0.01);
        let q = mean_lunar_shading(PI / 2.0);
        assert!(q > 0.2 && q < 0.6, "{q}");
        assert!(mean_lunar_shading(3.0) < 0.05);
    }

    #[test]
    fn fixed_exposure_and_compensation() {
        // EV100 15 (sunny 16): 1/(1.2 · 2^15) per cd/m².
        let e = Exposure { ev100: Some(15.0), compensation_ev: 0.0 }.apply(1.0);
        assert!((e - 1.0 / (1.2 * 32768.0)).abs() < 1e-15);
        assert_eq!(Exposure { ev100: None, compensation_ev: 1.0 }.apply(0.25), 0.5);
        assert_eq!(Exposure { ev100: Some(f64::NAN), compensation_ev: f64::NAN }.apply(0.25), 0.25);
    }

    #[test]
    fn exposure_darkens_the_night() {
        // A white diffuser: 0.9 at noon (100 klx), dimmer at full moonlight (0.25 lx).
        let day = exposure_for(100_000.0, 1.0) * 100_000.0 / PI;
        let moon = exposure_for(0.25, 1.0) * 0.25 / PI;
        assert!((day - 0.9).abs() < 1e-9);
        assert!(moon < 0.3 && moon > 0.1, "{moon}");
    }
}
