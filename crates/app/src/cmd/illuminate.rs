//! `scenery3d illuminate`: every interval in a span during which the Sun, the Moon or Venus
//! lights a point of the scene (above the horizon, facing the surface, not blocked by the
//! model), from `analysis::illuminate`; or, with `--each-day`, the first and last light of
//! every day.

use crate::place::{find_viewpoint, instant_at, parse_triple, scene_observer, ModelArgs};
use anyhow::{bail, Context, Result};
use astro::ephem::Body;
use astro::time::format_utc;
use glam::DVec3;
use scene::discover::resolve_scene_arg;
use scene::load_scene;
use serde_json::json;

/// Arguments of `illuminate`.
#[derive(Debug, clap::Args)]
pub struct IlluminateArgs {
    /// Scene folder, scenery3d.ini, .obj file or scene id.
    pub scene: String,
    /// The target point in grid coordinates E,N,H (metres; H absolute).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "viewpoint")]
    pub target: Option<String>,
    /// Use a viewpoint's eye position (label or 1-based number) as the target.
    #[arg(long)]
    pub viewpoint: Option<String>,
    /// The target surface's outward normal X,Y,Z in the world frame (east, north, up): light
    /// from behind the surface does not count.
    #[arg(long, allow_hyphen_values = true)]
    pub normal: Option<String>,
    /// Start of the span (ISO 8601; no offset = UT; LMST/LAST accepted).
    #[arg(long, allow_hyphen_values = true)]
    pub from: String,
    /// End of the span.
    #[arg(long, allow_hyphen_values = true)]
    pub to: String,
    /// The light: sun, moon or venus.
    #[arg(long, value_enum, default_value_t = LightBody::Sun)]
    pub body: LightBody,
    /// Light counts only with the body's upper limb at least this high (degrees, refracted).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub min_altitude: f64,
    /// Coarse step in seconds: no lit interval longer than this is missed (every transition is
    /// then bisected to a fraction of a second).
    #[arg(long, default_value_t = 60.0)]
    pub step: f64,
    /// For every day of the span, the first and last moment of light (days from local mean
    /// midnight).
    #[arg(long)]
    pub each_day: bool,
    /// Print JSON (CONVENTIONS.md) instead of a table.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV instead of a table.
    #[arg(long)]
    pub csv: bool,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub load: crate::load_args::LoadArgs,
    #[command(flatten)]
    pub site: crate::site::SiteArgs,
}

/// `--body`: the bodies whose light `illuminate` follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LightBody {
    /// The Sun.
    Sun,
    /// The Moon.
    Moon,
    /// Venus.
    Venus,
}

impl LightBody {
    /// The body of the ephemeris.
    pub fn body(self) -> Body {
        match self {
            LightBody::Sun => Body::Sun,
            LightBody::Moon => Body::Moon,
            LightBody::Venus => Body::Venus,
        }
    }
}

/// Longest span analysed at once, days (100 years).
const MAX_SPAN_DAYS: f64 = 36_525.0;

pub fn run(a: IlluminateArgs) -> Result<()> {
    let sc = load_scene(resolve_scene_arg(Some(&a.scene))?, &a.load.options()?)?;
    for w in sc.warnings.to_strings() {
        eprintln!("warning: {w}");
    }
    let obs = scene_observer(&sc)?;
    let frame = sc.info.grid_frame();
    let (grid, world) = match (&a.target, &a.viewpoint) {
        (Some(t), _) => {
            let g = parse_triple(t, "--target", "E,N,H")?;
            (g, frame.grid_to_world(DVec3::from_array(g)))
        }
        (None, Some(v)) => {
            let vp = find_viewpoint(&sc, v)?;
            let g = vp.grid_position;
            let feet = frame.grid_to_world(DVec3::from_array(g));
            ([g[0], g[1], g[2] + vp.eye_height], feet + DVec3::Z * vp.eye_height)
        }
        (None, None) => bail!(
            "give the point to light: --target E,N,H (grid metres) or --viewpoint NAME|INDEX (a viewpoint of the scene's viewpoints.ini: its position at eye height)"
        ),
    };
    let normal = a.normal.as_deref().map(|n| parse_triple(n, "--normal", "X,Y,Z")).transpose()?.map(DVec3::from_array);
    if normal.is_some_and(|n| n.length() < 1e-12) {
        bail!("--normal must not be zero");
    }
    let from = instant_at(&a.from, &obs, &a.model)?;
    let to = instant_at(&a.to, &obs, &a.model)?;
    if to <= from {
        bail!("--to ({}) must be after --from ({})", a.to, a.from);
    }
    if to - from > MAX_SPAN_DAYS {
        bail!("the span is {:.0} years; analyse at most 100 years at once", (to - from) / 365.25);
    }
    if !(a.step.is_finite() && a.step > 0.0 && a.step <= 3600.0) {
        bail!("--step {}: expected 0 < step ≤ 3600 seconds", a.step);
    }
    let body = a.body.body();
    let opts = analysis::IlluminateOptions {
        body,
        min_altitude_deg: a.min_altitude,
        step_s: a.step,
        atmosphere: a.model.atmosphere(),
        delta_t: a.model.delta_t(),
        ..Default::default()
    };
    let mut geometry = analysis::Geometry::from_scene(&sc, from);
    // The landscape's and the terrain's horizon, seen from the target, hide the light too.
    let site = crate::site::Site::load(&a.site, Some(&sc))?;
    if site.dem.is_some() || site.landscape.is_some() {
        let terrain = site.terrain_at(&sc, world, 0.0)?;
        if let Some(h) = site.combined(terrain.as_ref()) {
            geometry = geometry.with_distant_horizon(h);
        }
    }
    let bar = (to - from > 30.0).then(|| crate::progress::Progress::new("illuminate", 100));
    let progress = |done: u64, total: u64| {
        if let Some(b) = &bar {
            b.set(done, total, "");
        }
    };
    let target = analysis::Target { world, normal };
    let r = analysis::lit_intervals(&geometry, &obs, &target, from, to, &opts, Some(&progress))
        .with_context(|| format!("{}: target {:?}", sc.path, grid))?;
    if let Some(b) = bar {
        b.finish();
    }
    for w in &r.warnings {
        eprintln!("warning: {w}");
    }
    let cal = a.model.calendar();
    // Local mean time from the longitude: the scene's civil time zone is not known for the past.
    let lmt_offset_s = obs.lon.to_degrees() / 15.0 * 3600.0;
    let lmt = |jd: f64| {
        let t = astro::time::format_clock(jd + lmt_offset_s / 86_400.0, cal);
        t.trim_end_matches('Z').to_string()
    };
    if a.each_day {
        let days = analysis::each_day(&r, lmt_offset_s);
        if a.json {
            let list: Vec<_> = days
                .iter()
                .map(|d| {
                    json!({"day_lmt": lmt(d.day_start_jd_ut).split('T').next().unwrap_or("").to_string(),
                           "first_light": d.first_light_jd_ut.map(|j| format_utc(j, cal)),
                           "last_light": d.last_light_jd_ut.map(|j| format_utc(j, cal)),
                           "lit_s": d.lit_s, "intervals": d.intervals,
                           "covered_s": d.covered_s, "whole_day": d.whole_day()})
                })
                .collect();
            let v = json!({"target": {"grid": grid, "world": world.to_array()}, "body": r.body, "days": list,
                           "time_uncertainty_s": r.time_uncertainty_s, "delta_t_s": r.delta_t_s, "delta_t_sigma_s": r.delta_t_sigma_s});
            println!("{}", serde_json::to_string_pretty(&v)?);
            return Ok(());
        }
        let sep = if a.csv { "," } else { "  " };
        if !a.csv {
            println!(
                "{} lighting grid E {:.3} N {:.3} H {:.3}: first and last light per day (local mean time)",
                r.body, grid[0], grid[1], grid[2]
            );
            println!("dates: {}", crate::start::dates_note(r.from_jd_ut, r.to_jd_ut, cal));
        }
        println!(
            "{}",
            ["day (LMT)", "first light (LMT)", "last light (LMT)", "lit (s)", "intervals", "searched"].join(sep)
        );
        for d in &days {
            // A day the span only touches says which part of it was searched, so that "-" is
            // not read as "never lit".
            let searched = if d.whole_day() {
                "whole day".to_string()
            } else {
                let from = d.day_start_jd_ut.max(r.from_jd_ut);
                let to = (d.day_start_jd_ut + 1.0).min(r.to_jd_ut);
                let hm = |j: f64| lmt(j).split('T').nth(1).unwrap_or("").chars().take(5).collect::<String>();
                format!("{}–{} only", hm(from), if to >= d.day_start_jd_ut + 1.0 { "24:00".into() } else { hm(to) })
            };
            let day = lmt(d.day_start_jd_ut);
            let day = day.split('T').next().unwrap_or("").to_string();
            let f = |j: Option<f64>| {
                j.map(|j| lmt(j).split('T').nth(1).unwrap_or("").to_string()).unwrap_or_else(|| "-".into())
            };
            println!(
                "{}",
                [
                    day,
                    f(d.first_light_jd_ut),
                    f(d.last_light_jd_ut),
                    format!("{:.0}", d.lit_s),
                    d.intervals.to_string(),
                    searched,
                ]
                .join(sep)
            );
        }
        if !a.csv {
            println!("times ± {:.0} s (ΔT {:.0} s ± {:.0} s)", r.time_uncertainty_s, r.delta_t_s, r.delta_t_sigma_s);
        }
        return Ok(());
    }
    if a.json {
        let list: Vec<_> = r
            .intervals
            .iter()
            .map(|i| {
                json!({"start": format_utc(i.start_jd_ut, cal), "end": format_utc(i.end_jd_ut, cal),
                       "scale": astro::utc::scale_of(i.start_jd_ut).name(),
                       "start_lmt": lmt(i.start_jd_ut), "end_lmt": lmt(i.end_jd_ut),
                       "duration_s": i.duration_s, "start_lit_fraction": i.start_lit_fraction, "end_lit_fraction": i.end_lit_fraction,
                       "max_altitude_deg": i.max_altitude_deg, "max_altitude_time": format_utc(i.max_altitude_jd_ut, cal),
                       "max_altitude_azimuth_deg": i.max_altitude_azimuth_deg,
                       "start_azimuth_deg": i.start_azimuth_deg, "end_azimuth_deg": i.end_azimuth_deg,
                       "start_altitude_deg": i.start_altitude_deg, "end_altitude_deg": i.end_altitude_deg,
                       "starts_at_span_start": i.starts_at_span_start, "ends_at_span_end": i.ends_at_span_end,
                       "time_uncertainty_s": i.time_uncertainty_s})
            })
            .collect();
        let v = json!({"target": {"grid": grid, "world": world.to_array()}, "body": r.body, "intervals": list,
                       "time_uncertainty_s": r.time_uncertainty_s, "delta_t_s": r.delta_t_s, "delta_t_sigma_s": r.delta_t_sigma_s,
                       "warnings": r.warnings});
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    let head = [
        "start (UT)",
        "end (UT)",
        "start (LMT)",
        "duration",
        "lit at start",
        "lit at end",
        "az start",
        "az end",
        "max alt",
    ];
    if a.csv {
        println!("{}", head.join(","));
    } else {
        println!(
            "{} lighting grid E {:.3} N {:.3} H {:.3}: {} intervals",
            r.body,
            grid[0],
            grid[1],
            grid[2],
            r.intervals.len()
        );
        println!(
            "time: {}; {}",
            astro::utc::civil_scale_label(r.from_jd_ut, r.to_jd_ut),
            crate::start::dates_note(r.from_jd_ut, r.to_jd_ut, cal)
        );
        println!(
            "{:<22} {:<22} {:<20} {:>9} {:>6} {:>6} {:>8} {:>8} {:>8}",
            head[0], head[1], head[2], "dur (s)", "f0", "f1", "az0 °", "az1 °", "alt° max"
        );
    }
    for i in &r.intervals {
        let cells = [
            format_utc(i.start_jd_ut, cal),
            format_utc(i.end_jd_ut, cal),
            lmt(i.start_jd_ut),
            format!("{:.1}", i.duration_s),
            format!("{:.2}", i.start_lit_fraction),
            format!("{:.2}", i.end_lit_fraction),
            format!("{:.3}", i.start_azimuth_deg),
            format!("{:.3}", i.end_azimuth_deg),
            format!("{:.3}", i.max_altitude_deg),
        ];
        if a.csv {
            println!("{}", cells.join(","));
        } else {
            println!(
                "{:<22} {:<22} {:<20} {:>9} {:>6} {:>6} {:>8} {:>8} {:>8}",
                cells[0], cells[1], cells[2], cells[3], cells[4], cells[5], cells[6], cells[7], cells[8]
            );
        }
    }
    if !a.csv {
        println!("times ± {:.0} s (1σ of ΔT {:.0} s ± {:.0} s)", r.time_uncertainty_s, r.delta_t_s, r.delta_t_sigma_s);
    }
    Ok(())
}

#[cfg(test)]
mod body_tests {
    use super::*;
    use clap::ValueEnum;

    #[test]
    fn light_bodies_keep_their_names_and_map_to_the_ephemeris() {
        for v in LightBody::value_variants() {
            let name = v.to_possible_value().map(|p| p.get_name().to_string()).unwrap_or_default();
            assert_eq!(v.body().name(), name, "--body {name}");
        }
        assert_eq!(LightBody::value_variants().len(), 3, "sun, moon, venus");
        assert!(LightBody::from_str("mars", false).is_err(), "mars gives no light of its own here");
    }
}
