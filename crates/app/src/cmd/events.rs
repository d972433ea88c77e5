//! `scenery3d events`: rises, sets, transits, twilights, equinoxes, solstices and lunar
//! standstills in a span.

use crate::place::{instant_at, observer, ModelArgs, PlaceArgs};
use anyhow::{bail, Result};
use astro::ephem::Body;
use astro::events::{
    lunar_standstills, rise_set, rise_set_transit, seasons, transits, twilights, EventKind, EventOptions,
};
use astro::time::format_utc;
use serde_json::json;

/// Arguments of `events`.
#[derive(Debug, clap::Args)]
pub struct EventsArgs {
    #[command(flatten)]
    pub place: PlaceArgs,
    /// Start of the span (ISO 8601; no offset = UT).
    #[arg(long, allow_hyphen_values = true)]
    pub from: String,
    /// End of the span.
    #[arg(long, allow_hyphen_values = true)]
    pub to: String,
    /// Bodies whose rise, set and transit are listed (comma list, or `all`).
    #[arg(long, default_value = "sun,moon")]
    pub body: String,
    /// What is searched (comma list): rise, set, transit, twilight (civil, nautical and
    /// astronomical dawn and dusk), season (equinoxes and solstices), standstill (lunar, spans
    /// of a month or more), or `all`. Fewer kinds are faster: `--kinds rise` for sunrises only.
    #[arg(long, default_value = "all", value_delimiter = ',', value_enum)]
    pub kinds: Vec<Kind>,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub site: crate::site::SiteArgs,
    /// With a --dem: the eye's height above its ground, metres, when --height (above sea level)
    /// is not given.
    #[arg(long, default_value_t = analysis::terrain::DEFAULT_EYE_HEIGHT_M)]
    pub eye_height: f64,
    /// Print JSON (the format of CONVENTIONS.md) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// A kind of event to search (`--kinds`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Kind {
    /// Every kind below.
    All,
    /// Rise of the upper limb (the centre for planets).
    Rise,
    /// Set of the upper limb.
    Set,
    /// Upper culmination.
    Transit,
    /// Civil, nautical and astronomical dawn and dusk.
    Twilight,
    /// Equinoxes and solstices.
    Season,
    /// Major and minor lunar standstills.
    Standstill,
}

/// Longest span listed at once, days (100 years).
const MAX_SPAN_DAYS: f64 = 36_525.0;

pub fn run(a: EventsArgs) -> Result<()> {
    let obs = observer(&a.place)?;
    let from = instant_at(&a.from, &obs, &a.model)?;
    let to = instant_at(&a.to, &obs, &a.model)?;
    if to <= from {
        bail!("--to ({}) must be after --from ({})", a.to, a.from);
    }
    if to - from > MAX_SPAN_DAYS {
        bail!("the span is {:.0} years; list at most 100 years at once", (to - from) / 365.25);
    }
    let bodies: Vec<Body> = if a.body.trim() == "all" {
        Body::ALL.to_vec()
    } else {
        a.body.split(',').map(Body::parse).collect::<Result<_, _>>()?
    };
    let opts = EventOptions { atmosphere: a.model.atmosphere(), delta_t: a.model.delta_t() };
    let wants = |k: Kind| a.kinds.contains(&Kind::All) || a.kinds.contains(&k);
    let mut ev = Vec::new();
    let real = real_horizon(&a, &obs)?;
    let horizon = wants(Kind::Rise) || wants(Kind::Set);
    for &b in &bodies {
        // One track of the body serves both searches when both are wanted.
        let found = match (horizon, wants(Kind::Transit)) {
            (true, true) => rise_set_transit(b, &obs, from, to, &opts),
            (true, false) => rise_set(b, &obs, from, to, &opts),
            (false, true) => transits(b, &obs, from, to, &opts),
            (false, false) => Vec::new(),
        };
        ev.extend(found.into_iter().filter(|e| match e.kind {
            EventKind::Rise => wants(Kind::Rise),
            EventKind::Set => wants(Kind::Set),
            _ => true,
        }));
        if let (Some(line), true) = (&real, horizon) {
            let over = crate::site::rise_set_over_line(b, &obs, (from, to), &opts, line);
            ev.extend(over.into_iter().filter(|e| match e.kind {
                EventKind::HorizonRise => wants(Kind::Rise),
                _ => wants(Kind::Set),
            }));
        }
    }
    if wants(Kind::Twilight) {
        ev.extend(twilights(&obs, from, to, &opts));
    }
    if wants(Kind::Season) {
        ev.extend(seasons(&obs, from, to, &opts));
    }
    // A standstill is a property of a month's declination extreme: spans shorter than a
    // month are not searched.
    if wants(Kind::Standstill) && to - from >= 27.3 {
        ev.extend(lunar_standstills(&obs, from, to, &opts));
    }
    ev.sort_by(|x, y| x.jd_ut.total_cmp(&y.jd_ut));
    let dt = opts.delta_t.at_ut(0.5 * (from + to));
    let cal = a.model.calendar();
    if a.json {
        let list: Vec<serde_json::Value> = ev
            .iter()
            .map(|e| {
                json!({"time": format_utc(e.jd_ut, cal), "scale": astro::utc::scale_of(e.jd_ut).name(), "jd_ut": e.jd_ut, "body": e.body.name(), "kind": e.kind.name(),
                       "azimuth_deg": e.azimuth.to_degrees(), "altitude_deg": e.altitude.to_degrees()})
            })
            .collect();
        let v = json!({"events": list, "delta_t_s": dt.seconds, "delta_t_sigma_s": dt.sigma_s});
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!("time: {}; {}", astro::utc::civil_scale_label(from, to), crate::start::dates_note(from, to, cal));
    println!("{:<22} {:<8} {:<18} {:>9} {:>9}", "time", "body", "event", "az °", "alt °");
    for e in &ev {
        let extra = e.value.map(|v| format!("   |dec| {:.4}° (envelope)", v.to_degrees())).unwrap_or_default();
        println!(
            "{:<22} {:<8} {:<18} {:>9.3} {:>9.3}{extra}",
            format_utc(e.jd_ut, cal),
            e.body.name(),
            e.kind.name(),
            e.azimuth.to_degrees(),
            e.altitude.to_degrees()
        );
    }
    println!("ΔT {:.1} s ± {:.1} s (1σ) at the middle of the span", dt.seconds, dt.sigma_s);
    Ok(())
}

/// The real horizon of the place: a landscape's and a terrain's (the scene's `[model]
/// landscape` and `[location] dem`, or --landscape and --dem), seen from the observer; `None`
/// without either.
fn real_horizon(
    a: &EventsArgs,
    obs: &astro::topocentric::Observer,
) -> Result<Option<scene::horizon_line::HorizonLine>> {
    let (info, dir) = match &a.place.scene {
        Some(s) => {
            let (info, _) = scene::load_info(scene::discover::resolve_scene_arg(Some(s))?, &Default::default())?;
            let dir = crate::site::folder_of(&info.ini_file);
            (Some(info), dir)
        }
        None => (None, None),
    };
    let site = crate::site::Site::load_for(&a.site, info.as_ref(), dir)?;
    let (lat, lon) = (obs.lat.to_degrees(), obs.lon.to_degrees());
    let terrain = match &site.dem {
        Some(dem) => {
            if !(a.eye_height.is_finite() && (0.0..=100_000.0).contains(&a.eye_height)) {
                bail!("--eye-height {}: expected metres above the ground, 0 … 100 000", a.eye_height);
            }
            let elev = match (a.place.height, dem.elevation_at(lat, lon)) {
                (Some(h), _) => h,
                (None, Some(g)) => g + a.eye_height,
                (None, None) => obs.height_m,
            };
            site.terrain_horizon(lat, lon, elev, 0.0)?
        }
        None => None,
    };
    Ok(site.combined(terrain.as_ref()))
}
