//! The place and time arguments shared by the commands and the viewer.

use anyhow::{anyhow, bail, Context, Result};
use astro::calendar::Calendar;
use astro::delta_t::DeltaTModel;
use astro::time::{check_range, parse_time};
use astro::topocentric::{Atmosphere, Observer};
use scene::discover::resolve_scene_arg;
use scene::scene_info::Altitude;

/// Where the observer stands: a scene's location, or coordinates.
#[derive(Debug, Clone, clap::Args)]
pub struct PlaceArgs {
    /// Take the location from this scene's scenery3d.ini (folder, ini, or scene id).
    #[arg(long, conflicts_with_all = ["lat", "lon"])]
    pub scene: Option<String>,
    /// Geodetic latitude in degrees, north positive (−90 … 90).
    #[arg(long, allow_negative_numbers = true, requires = "lon", value_parser = latitude)]
    pub lat: Option<f64>,
    /// Longitude in degrees, east positive (−180 … 360; 180 … 360 are west longitudes
    /// counted eastward).
    #[arg(long, allow_negative_numbers = true, requires = "lat", value_parser = longitude)]
    pub lon: Option<f64>,
    /// Height above sea level (the WGS 84 ellipsoid), metres (−500 … 100 000).
    #[arg(long, allow_negative_numbers = true, value_parser = height)]
    pub height: Option<f64>,
}

/// Settings of the time scale and the atmosphere.
#[derive(Debug, Clone, clap::Args)]
pub struct ModelArgs {
    /// Calendar of dates: `standard` (Julian before 1582-10-15, Gregorian after), `gregorian`
    /// (proleptic) or `julian`.
    #[arg(long, value_enum, default_value_t = CalendarArg::Standard)]
    pub calendar: CalendarArg,
    /// Use this ΔT (TT − UT1) in seconds instead of the model (−10⁶ … 10⁶ s; the model
    /// gives about 150 000 s at 5000 BCE).
    #[arg(long, allow_negative_numbers = true, value_parser = delta_t)]
    pub delta_t: Option<f64>,
    /// Air pressure for refraction, hPa (0 … 1200; 0 switches refraction off).
    #[arg(long, default_value_t = 1010.0, allow_negative_numbers = true, value_parser = pressure)]
    pub pressure: f64,
    /// Air temperature for refraction, °C (−100 … 60).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true, value_parser = temperature)]
    pub temperature: f64,
    /// Switch atmospheric refraction off.
    #[arg(long)]
    pub no_refraction: bool,
}

/// `--calendar`: the calendar of civil dates, [`astro::calendar::Calendar`] by its
/// command-line name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum CalendarArg {
    /// Julian before 1582-10-15, Gregorian from then on.
    #[default]
    Standard,
    /// The Gregorian calendar for all dates (proleptic before 1582).
    Gregorian,
    /// The Julian calendar for all dates.
    Julian,
}

impl ModelArgs {
    /// The calendar of dates.
    pub fn calendar(&self) -> Calendar {
        match self.calendar {
            CalendarArg::Standard => Calendar::Standard,
            CalendarArg::Gregorian => Calendar::Gregorian,
            CalendarArg::Julian => Calendar::Julian,
        }
    }

    pub fn delta_t(&self) -> DeltaTModel {
        self.delta_t.map_or(DeltaTModel::Smh2016, DeltaTModel::Fixed)
    }

    pub fn atmosphere(&self) -> Atmosphere {
        if self.no_refraction {
            Atmosphere::NONE
        } else {
            Atmosphere { pressure_hpa: self.pressure, temperature_c: self.temperature }
        }
    }
}

/// A number within `lo ..= hi` for a clap value parser: the error names the value and the
/// range (clap adds the option).
fn number_in(s: &str, lo: f64, hi: f64, what: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|_| format!("`{s}` is not a number ({what}: {lo} … {hi})"))?;
    if !v.is_finite() || v < lo || v > hi {
        return Err(format!("{s} is outside the valid range of the {what}, {lo} … {hi}"));
    }
    Ok(v)
}

/// `--lat`: degrees, −90 … 90.
pub fn latitude(s: &str) -> Result<f64, String> {
    number_in(s, -90.0, 90.0, "latitude in degrees")
}

/// `--lon`: degrees east, −180 … 360.
pub fn longitude(s: &str) -> Result<f64, String> {
    number_in(s, -180.0, 360.0, "longitude in degrees east")
}

/// `--height`: metres above the ellipsoid, −500 … 100 000.
pub fn height(s: &str) -> Result<f64, String> {
    number_in(s, -500.0, 100_000.0, "height in metres")
}

/// `--pressure`: hPa, 0 … 1200.
fn pressure(s: &str) -> Result<f64, String> {
    number_in(s, 0.0, 1200.0, "air pressure in hPa")
}

/// `--temperature`: °C, −100 … 60.
fn temperature(s: &str) -> Result<f64, String> {
    number_in(s, -100.0, 60.0, "air temperature in °C")
}

/// `--delta-t`: seconds, ±10⁶.
fn delta_t(s: &str) -> Result<f64, String> {
    number_in(s, -1.0e6, 1.0e6, "ΔT in seconds")
}

/// `--jd`, `--jd-tt`: the supported span (astro::time::SUPPORTED_YEARS) as Julian dates.
fn julian_date(s: &str) -> Result<f64, String> {
    number_in(s, -105_205.0, 3_547_660.0, "Julian date (5001 BCE … 5000 CE)")
}

/// The observer of the arguments.
pub fn observer(p: &PlaceArgs) -> Result<Observer> {
    Ok(observer_and_scene(p)?.0)
}

/// The observer of the arguments and, with `--scene`, the id of that scene.
pub fn observer_and_scene(p: &PlaceArgs) -> Result<(Observer, Option<String>)> {
    let mut id = None;
    let (lat, lon, height) = match (&p.scene, p.lat, p.lon) {
        (Some(s), _, _) => {
            let source = resolve_scene_arg(Some(s))?;
            id = Some(source.id());
            let (info, _) = scene::load_info(source, &Default::default())?;
            let loc = info.location.ok_or_else(|| {
                anyhow!("{}: the scene has no [location] section; give --lat and --lon", info.ini_file)
            })?;
            let h = match loc.altitude {
                Some(Altitude::Metres(m)) => m,
                _ => info.coord.origin[2],
            };
            (loc.lat_deg, loc.lon_deg, p.height.unwrap_or(h))
        }
        (None, Some(lat), Some(lon)) => (lat, lon, p.height.unwrap_or(0.0)),
        _ => bail!("give a place: --scene SCENE, or --lat DEG --lon DEG [--height M]"),
    };
    Ok((Observer::from_degrees(lat, lon, height)?, id))
}

/// The instant of a command: exactly one of `--at`, `--jd` and `--jd-tt`.
#[derive(Debug, clap::Args)]
pub struct InstantArgs {
    /// The instant: ISO 8601 (`-4799-12-21T07:45:00Z`, `2026-06-21T04:30+02:00`; no offset = UT;
    /// ` LMST`/` LAST` for local mean/apparent solar time at the observer's longitude).
    #[arg(long, allow_hyphen_values = true)]
    pub at: Option<String>,
    /// The instant as a Julian date in UT1 (−105 205 … 3 547 660: 5001 BCE … 5000 CE).
    #[arg(long, allow_negative_numbers = true, value_parser = julian_date)]
    pub jd: Option<f64>,
    /// The instant as a Julian date in TT (the same span).
    #[arg(long, allow_negative_numbers = true, value_parser = julian_date)]
    pub jd_tt: Option<f64>,
}

impl InstantArgs {
    /// As [`InstantArgs::jd_ut`], but without any of the three options the moment the viewer
    /// opens at ([`crate::start::start_moment`]: the built-in Goseck scene's solstice sunrise,
    /// else now), said on standard error.
    pub fn jd_ut_or_start(&self, obs: &Observer, m: &ModelArgs, scene_id: Option<&str>) -> Result<f64> {
        if self.at.is_some() || self.jd.is_some() || self.jd_tt.is_some() {
            return self.jd_ut(obs, m);
        }
        let opts = astro::events::EventOptions { atmosphere: m.atmosphere(), delta_t: m.delta_t() };
        let jd = crate::start::start_moment(scene_id.unwrap_or(""), obs, &opts);
        let why = if scene_id == Some("goseck") { "the scene's start: its winter-solstice sunrise" } else { "now" };
        crate::start::say_default_moment(jd, why, m.calendar());
        Ok(jd)
    }

    /// The UT Julian date: `--at TIME` (civil time unless LMST or LAST at the observer's
    /// longitude), `--jd` (UT1) or `--jd-tt` (TT, converted with the model's ΔT).
    pub fn jd_ut(&self, obs: &Observer, m: &ModelArgs) -> Result<f64> {
        let jd_ut = match (self.at.as_deref(), self.jd, self.jd_tt) {
            (Some(s), None, None) => return instant_at(s, obs, m),
            (None, Some(j), None) => j,
            (None, None, Some(tt)) => {
                check_range(tt, "TT")?;
                // UT1 = TT − ΔT(TT).
                tt - m.delta_t().at_tt(tt).seconds / 86_400.0
            }
            (None, None, None) => bail!("give a time: --at TIME, --jd N (UT) or --jd-tt N (TT)"),
            _ => bail!("give only one of --at, --jd and --jd-tt"),
        };
        check_range(jd_ut, "UT").context("time")?;
        Ok(jd_ut)
    }
}

/// The UT Julian date of a time string (`--at`, `--from`, `--to`): ISO 8601, UT unless it
/// carries an offset, or ` LMST`/` LAST` at the observer's longitude.
pub fn instant_at(s: &str, obs: &Observer, m: &ModelArgs) -> Result<f64> {
    let t = parse_time(s, m.calendar())?;
    let dt = m.delta_t();
    let jd_ut = t.to_jd_ut(m.calendar(), s, Some(obs.lon.to_degrees()), |ut| astro::sky::equation_of_time_s(ut, dt))?;
    check_range(jd_ut, "UT").context("time")?;
    Ok(jd_ut)
}

/// The observer at a scene's location (its `[location]` and model altitude); a scene without a
/// location gets 0° N 0° E with a warning on stderr.
pub fn scene_observer(sc: &scene::Scene) -> Result<Observer> {
    let loc = sc.info.location.as_ref();
    if loc.is_none() {
        eprintln!("warning: {}: the scene has no [location]; the sky of 0° N 0° E is used", sc.info.ini_file);
    }
    Ok(Observer::from_degrees(
        loc.map_or(0.0, |l| l.lat_deg),
        loc.map_or(0.0, |l| l.lon_deg),
        sc.altitude_m.unwrap_or(sc.info.coord.origin[2]),
    )?)
}

/// A viewpoint of the scene's viewpoints.ini by label (any case) or 1-based number; the error
/// lists the ones there are.
pub fn find_viewpoint<'a>(sc: &'a scene::Scene, name: &str) -> Result<&'a scene::viewpoints::Viewpoint> {
    match name.parse::<usize>() {
        Ok(i) if i >= 1 => sc.viewpoints.get(i - 1),
        _ => sc.viewpoints.iter().find(|v| v.label.eq_ignore_ascii_case(name)),
    }
    .ok_or_else(|| {
        let labels: Vec<String> =
            sc.viewpoints.iter().enumerate().map(|(i, v)| format!("{} {}", i + 1, v.label)).collect();
        anyhow::anyhow!(
            "no viewpoint `{name}` in this scene (it has: {})",
            if labels.is_empty() { "none".into() } else { labels.join("; ") }
        )
    })
}

/// Three comma-separated finite numbers (`E,N,H`, `X,Y,Z`) of the option `flag`.
pub fn parse_triple(s: &str, flag: &str, what: &str) -> Result<[f64; 3]> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| anyhow::anyhow!("{flag} `{s}`: expected three numbers {what}"))?;
    match v.as_slice() {
        [a, b, c] if v.iter().all(|x| x.is_finite()) => Ok([*a, *b, *c]),
        _ => anyhow::bail!("{flag} `{s}`: expected three numbers {what}"),
    }
}

#[cfg(test)]
mod calendar_tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        model: ModelArgs,
    }

    #[test]
    fn calendar_names_parse_to_the_calendars() {
        let cal = |args: &[&str]| Cli::try_parse_from([&["x"], args].concat()).map(|c| c.model.calendar());
        assert_eq!(cal(&[]).ok(), Some(Calendar::Standard), "the default");
        assert_eq!(cal(&["--calendar", "standard"]).ok(), Some(Calendar::Standard));
        assert_eq!(cal(&["--calendar", "gregorian"]).ok(), Some(Calendar::Gregorian));
        assert_eq!(cal(&["--calendar", "julian"]).ok(), Some(Calendar::Julian));
        let e = cal(&["--calendar", "hebrew"]).map(|_| ()).expect_err("an unknown calendar is refused");
        assert!(e.to_string().contains("hebrew") && e.to_string().contains("julian"), "{e}");
    }
}
