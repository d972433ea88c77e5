//! `scenery3d horizon`: the horizon the model makes around an observer (the highest altitude of
//! geometry per azimuth) and where the Sun and the Moon rise and set over it at the solstices,
//! equinoxes and lunar standstills of a year, as a table, JSON, CSV or a panorama PNG.

use super::output::write_png;
use super::place::{find_viewpoint, parse_triple, scene_observer, ModelArgs};
use anyhow::{bail, Result};
use astro::events::EventOptions;
use glam::DVec3;
use render::offscreen::Image;
use scene::discover::resolve_scene_arg;
use scene::load_scene;
use std::path::PathBuf;

/// Arguments of `horizon`.
#[derive(Debug, clap::Args)]
pub struct HorizonArgs {
    /// Scene folder, scenery3d.ini, .obj file or scene id.
    pub scene: String,
    /// Stand at a viewpoint (label or 1-based number); default: the scene's start view.
    #[arg(long, conflicts_with = "at_position")]
    pub viewpoint: Option<String>,
    /// Eye position in grid coordinates E,N,H (H absolute).
    #[arg(long, allow_hyphen_values = true)]
    pub at_position: Option<String>,
    /// Azimuth step, degrees.
    #[arg(long, default_value_t = 0.1)]
    pub step: f64,
    /// The year (astronomical numbering: −4899 = 4900 BCE) of the solstices, equinoxes and
    /// lunar standstills.
    #[arg(long, default_value_t = 2026, allow_hyphen_values = true)]
    pub year: i64,
    /// Print JSON instead of a table.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print the profile as CSV (azimuth, altitude, distance).
    #[arg(long)]
    pub csv: bool,
    /// Write a panorama of the horizon and the Sun's and Moon's paths as PNG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub load: crate::cmd::load_args::LoadArgs,
}

pub fn run(a: HorizonArgs) -> Result<()> {
    let sc = load_scene(resolve_scene_arg(Some(&a.scene))?, &a.load.options()?)?;
    for w in sc.warnings.to_strings() {
        eprintln!("warning: {w}");
    }
    let obs = scene_observer(&sc)?;
    let frame = sc.info.grid_frame();
    let (eye, place) = if let Some(p) = &a.at_position {
        let g = parse_triple(p, "--at-position", "E,N,H")?;
        (frame.grid_to_world(DVec3::from_array(g)), format!("grid E {:.3} N {:.3} H {:.3}", g[0], g[1], g[2]))
    } else if let Some(v) = &a.viewpoint {
        let vp = find_viewpoint(&sc, v)?;
        let feet = frame.grid_to_world(DVec3::from_array(vp.grid_position));
        (feet + DVec3::Z * vp.eye_height, format!("viewpoint {}", vp.label))
    } else {
        (DVec3::from_array(sc.start.feet_world) + DVec3::Z * sc.start.eye_height, "start view".into())
    };
    if !(a.step.is_finite() && a.step >= 0.01 && a.step <= 10.0) {
        bail!("--step {}: expected 0.01 to 10 degrees", a.step);
    }
    let geometry = analysis::Geometry::from_scene(&sc, 2_451_545.0);
    let profile = analysis::horizon_profile(&geometry, eye, a.step)?;
    let opts = EventOptions { atmosphere: a.model.atmosphere(), delta_t: a.model.delta_t() };
    let points = analysis::rise_set_points(&profile, &obs, a.year, &opts)?;
    if let Some(out) = &a.plot {
        let img = analysis::plot_horizon(&profile, &points, 1800, 600);
        let image = Image { width: img.width(), height: img.height(), rgba: img.into_raw() };
        let text = [
            ("Software", format!("scenery3d {}", env!("CARGO_PKG_VERSION"))),
            ("scenery3d:scene", format!("{} ({})", sc.info.name, sc.path)),
            (
                "scenery3d:horizon",
                format!(
                    "{place}; eye world ({:.3}, {:.3}, {:.3}) m; step {}°; year {}",
                    eye.x, eye.y, eye.z, a.step, a.year
                ),
            ),
        ];
        write_png(out, &image, &text)?;
        eprintln!("wrote {}", out.display());
    }
    if a.json {
        let v = serde_json::json!({"place": place, "profile": profile, "rise_set": points});
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    if a.csv {
        println!("azimuth_deg,altitude_deg,distance_m");
        for ((az, alt), d) in profile.azimuth_deg.iter().zip(&profile.altitude_deg).zip(&profile.distance_m) {
            let f = |x: &Option<f64>| x.map(|v| format!("{v:.4}")).unwrap_or_default();
            println!("{az:.2},{},{}", f(alt), f(d));
        }
        return Ok(());
    }
    println!("Horizon of {} from {place} (eye world {:.2}, {:.2}, {:.2} m)", sc.info.name, eye.x, eye.y, eye.z);
    println!("{:>8} {:>10} {:>11}", "az °", "alt °", "distance m");
    let every = (10.0 / a.step).round().max(1.0) as usize;
    for ((az, alt), d) in profile.azimuth_deg.iter().zip(&profile.altitude_deg).zip(&profile.distance_m).step_by(every)
    {
        let f = |x: &Option<f64>, p: usize| x.map(|v| format!("{v:.p$}")).unwrap_or_else(|| "open".into());
        println!("{az:>8.1} {:>10} {:>11}", f(alt, 3), f(d, 1));
    }
    println!("\nRise and set over this horizon in {} (upper limb, refracted):", a.year);
    println!(
        "{:<34} {:>9} {:>11} {:>11} {:>11} {:>11}",
        "", "dec °", "rise az °", "rise alt °", "set az °", "set alt °"
    );
    for p in &points.paths {
        let c = |x: &Option<analysis::horizon::HorizonCrossing>| {
            x.as_ref().map_or(("-".to_string(), "-".to_string()), |h| {
                (format!("{:.2}", h.azimuth_deg), format!("{:.2}", h.altitude_deg))
            })
        };
        let (ra, rh) = c(&p.rise);
        let (sa, sh) = c(&p.set);
        println!("{:<34} {:>9.3} {:>11} {:>11} {:>11} {:>11}", p.label, p.declination_deg, ra, rh, sa, sh);
    }
    Ok(())
}
