//! Stellarium's landscape brightness: how bright it draws the landscape (a factor on the
//! texture or `ground_color`, 0…0.95) and its illumination layer (0…1), from the Sun's and the
//! Moon's altitudes, the light pollution and `minimal_brightness`.
//!
//! This is `LandscapeMgr::update` of Stellarium (`src/core/modules/LandscapeMgr.cpp`, the
//! version with the ShowMySky atmosphere, 23.x–24.x; the block after "compute global ground
//! brightness in a simplistic way, directly in RGB" up to `landscape->setBrightness(...)`):
//!
//! ```text
//! b  = minimal brightness (see `minimal_brightness`)
//! atmosphere on:  s = sin(min(90°, asin(sin h☉) + 8°));  if s > −0.1/1.5: b += 1.5 (s + 0.1/1.5)
//! atmosphere off: s = sin(min(90°, asin(clamp(sin h☉ − sin h_min, −1, 1)) + 0.25°));
//!                 if s > 0: b += (1 − opacity toward the Sun) · s
//! pollution = (15.5 − 2 NELM) · 0.025      (older Stellarium: (Bortle − 1) · 0.025)
//! lunar     = max(−0.2/12 · V☾, 0) · sin h☾   if on Earth and sin h☾ > −0.1/1.5, else 0
//! b += max(lunar, pollution)
//! atmosphere fully on: b *= (intensity factor + 0.1)      (the factor is < 1 in a solar eclipse)
//! b = min(b, 0.95)
//! lightscape: atmosphere on: 1 for sin h☉ < −0.14, 1 − (sin h☉ + 0.14)/0.09 below −0.05, else 0;
//!             atmosphere off: the landscape's opacity toward the Sun
//! ```
//! Altitudes are the apparent ones Stellarium uses (`getAltAzPosAuto`).

/// The light pollution as Stellarium takes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightPollution {
    /// Naked-eye limiting magnitude at the zenith (current Stellarium): addon `(15.5 − 2 m)·0.025`.
    Nelm(f64),
    /// Bortle class 1…9 (Stellarium 0.13–0.22, `landscape.ini [location] light_pollution`):
    /// addon `(B − 1)·0.025`.
    Bortle(u8),
}

impl LightPollution {
    /// The brightness this light pollution adds at night.
    pub fn addon(self) -> f64 {
        match self {
            LightPollution::Nelm(m) => (15.5 - 2.0 * m) * 0.025,
            LightPollution::Bortle(b) => (b.clamp(1, 9) as f64 - 1.0) * 0.025,
        }
    }
}

/// What the brightness depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrightnessInput {
    /// The Sun's apparent altitude, degrees.
    pub sun_altitude_deg: f64,
    /// The Moon's apparent altitude, degrees.
    pub moon_altitude_deg: f64,
    /// The Moon's visual magnitude (Stellarium uses it with extinction).
    pub moon_magnitude: f64,
    /// The observer is on Earth (the Moon's term applies only there).
    pub on_earth: bool,
    /// The minimal brightness, 0…1 ([`minimal_brightness`]).
    pub minimal: f64,
    /// The light pollution.
    pub light_pollution: LightPollution,
    /// `Some(factor)` with the atmosphere drawn (Stellarium's `getRealDisplayIntensityFactor`,
    /// 1 without an eclipse), `None` without an atmosphere.
    pub atmosphere: Option<f64>,
    /// Without an atmosphere: the landscape's opacity toward the Sun (0 = clear), and
    /// `minimal_altitude` in degrees.
    pub sun_opacity: f64,
    /// `minimal_altitude` of the landscape, degrees (used without an atmosphere).
    pub minimal_altitude_deg: f64,
}

/// The two brightness factors Stellarium passes to `Landscape::setBrightness`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Brightness {
    /// The landscape's colour factor, 0…0.95.
    pub landscape: f64,
    /// The illumination layer's factor, 0…1.
    pub lightscape: f64,
}

/// Stellarium's choice of the minimal brightness: with `flag_minimal_brightness` (`use_minimal`)
/// the landscape's `minimal_brightness` when `flag_landscape_sets_minimal_brightness`
/// (`landscape_sets`) is on and it gives one, else the configured default (Stellarium's default
/// 0.01); without the flag 0.
pub fn minimal_brightness(landscape: Option<f32>, use_minimal: bool, landscape_sets: bool, default: f64) -> f64 {
    match (use_minimal, landscape_sets, landscape) {
        (false, _, _) => 0.0,
        (true, true, Some(m)) if m >= 0.0 => m as f64,
        (true, _, _) => default,
    }
}

/// The landscape brightness (see the module documentation for the formula and its source).
pub fn landscape_brightness(i: &BrightnessInput) -> Brightness {
    let sin_sun = i.sun_altitude_deg.to_radians().sin();
    let sin_moon = i.moon_altitude_deg.to_radians().sin();
    let mut b = i.minimal;
    match i.atmosphere {
        Some(_) => {
            let s = (sin_sun.asin() + 8f64.to_radians()).min(std::f64::consts::FRAC_PI_2).sin();
            if s > -0.1 / 1.5 {
                b += 1.5 * (s + 0.1 / 1.5);
            }
        }
        None => {
            let sin_min = i.minimal_altitude_deg.to_radians().sin();
            let s = ((sin_sun - sin_min).clamp(-1.0, 1.0).asin() + 0.25f64.to_radians())
                .min(std::f64::consts::FRAC_PI_2)
                .sin();
            if s > 0.0 {
                b += (1.0 - i.sun_opacity) * s;
            }
        }
    }
    let lunar =
        if i.on_earth && sin_moon > -0.1 / 1.5 { (0.2 / -12.0 * i.moon_magnitude).max(0.0) * sin_moon } else { 0.0 };
    b += lunar.max(i.light_pollution.addon());
    if let Some(f) = i.atmosphere {
        b *= f + 0.1;
    }
    let landscape = b.min(0.95);
    let lightscape = match i.atmosphere {
        Some(_) if sin_sun < -0.14 => 1.0,
        Some(_) if sin_sun < -0.05 => 1.0 - (sin_sun + 0.14) / (-0.05 + 0.14),
        Some(_) => 0.0,
        None => i.sun_opacity,
    };
    Brightness { landscape, lightscape }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(sun: f64) -> BrightnessInput {
        BrightnessInput {
            sun_altitude_deg: sun,
            moon_altitude_deg: -30.0,
            moon_magnitude: -12.0,
            on_earth: true,
            minimal: 0.0,
            light_pollution: LightPollution::Bortle(1),
            atmosphere: Some(1.0),
            sun_opacity: 0.0,
            minimal_altitude_deg: -2.0,
        }
    }

    #[test]
    fn values_worked_by_hand() {
        // Noon: capped at 0.95.
        assert_eq!(landscape_brightness(&input(60.0)).landscape, 0.95);
        // Sun at −8°: s = sin 0 = 0 → 1.5·(0.1/1.5) = 0.1, × 1.1 = 0.11.
        let b = landscape_brightness(&input(-8.0));
        assert!((b.landscape - 0.11).abs() < 1e-12, "{b:?}");
        // sin(−8°) = −0.139 > −0.14: lightscape 1 − (−0.13917 + 0.14)/0.09 = 0.9906.
        assert!((b.lightscape - (1.0 - ((-8f64).to_radians().sin() + 0.14) / 0.09)).abs() < 1e-12);
        // Deep night, Bortle 7 → 0.15 · 1.1 = 0.165; full Moon (−12.7) at 30°: 0.2/12·12.7·0.5.
        let mut n = input(-40.0);
        n.light_pollution = LightPollution::Bortle(7);
        assert!((landscape_brightness(&n).landscape - 0.165).abs() < 1e-12);
        assert_eq!(landscape_brightness(&n).lightscape, 1.0);
        n.moon_altitude_deg = 30.0;
        n.moon_magnitude = -12.7;
        let lunar: f64 = 0.2 / 12.0 * 12.7 * 0.5;
        assert!((landscape_brightness(&n).landscape - lunar.max(0.15) * 1.1).abs() < 1e-12);
        // minimal brightness 0.15 added before the factor.
        n.minimal = 0.15;
        assert!((landscape_brightness(&n).landscape - (0.15 + lunar.max(0.15)) * 1.1).abs() < 1e-12);
        assert_eq!(LightPollution::Nelm(6.0).addon(), (15.5 - 12.0) * 0.025);
    }

    #[test]
    fn without_atmosphere_the_sun_shows_through_the_opacity() {
        let mut i = input(10.0);
        i.atmosphere = None;
        let s = ((10f64.to_radians().sin() - (-2f64).to_radians().sin()).asin() + 0.25f64.to_radians()).sin();
        assert!((landscape_brightness(&i).landscape - s).abs() < 1e-12);
        i.sun_opacity = 1.0;
        assert_eq!(landscape_brightness(&i).landscape, 0.0);
        assert_eq!(landscape_brightness(&i).lightscape, 1.0);
        assert_eq!(minimal_brightness(Some(0.15), true, true, 0.01), 0.15f32 as f64);
        assert_eq!(minimal_brightness(Some(0.15), true, false, 0.01), 0.01);
        assert_eq!(minimal_brightness(None, false, true, 0.01), 0.0);
    }
}
