//! `scenery3d horizon`: the horizon around an observer — the model's own (the highest altitude
//! of geometry per azimuth), a terrain's from its elevation model (curvature and terrestrial
//! refraction applied) and a Stellarium landscape's, the highest of them at each azimuth — and
//! where the Sun and the Moon rise and set over it at the solstices, equinoxes and lunar
//! standstills of a year, as a table, JSON, CSV, a panorama PNG or a Stellarium landscape.

use crate::output::write_png;
use crate::place::{find_viewpoint, latitude, longitude, parse_triple, scene_observer, ModelArgs};
use crate::site::{geographic, Site, SiteArgs};
use anyhow::{anyhow, bail, Result};
use astro::events::EventOptions;
use astro::topocentric::Observer;
use glam::DVec3;
use render::offscreen::Image;
use scene::discover::resolve_scene_arg;
use scene::horizon_line::{CombinedHorizon, HorizonLine, HorizonSource};
use scene::load_scene;
use std::path::PathBuf;

/// Arguments of `horizon`.
#[derive(Debug, clap::Args)]
pub struct HorizonArgs {
    /// Scene folder, scenery3d.ini, model file or scene id; without one, give --lat, --lon and a
    /// --dem or --landscape.
    pub scene: Option<String>,
    /// Stand at a viewpoint (label or 1-based number); default: the scene's start view.
    #[arg(long, conflicts_with = "at_position")]
    pub viewpoint: Option<String>,
    /// Eye position in grid coordinates E,N,H (H absolute).
    #[arg(long, allow_hyphen_values = true)]
    pub at_position: Option<String>,
    /// Without a scene: the observer's latitude, degrees north.
    #[arg(long, allow_negative_numbers = true, value_parser = latitude, conflicts_with = "scene")]
    pub lat: Option<f64>,
    /// Without a scene: the observer's longitude, degrees east.
    #[arg(long, allow_negative_numbers = true, value_parser = longitude, conflicts_with = "scene")]
    pub lon: Option<f64>,
    /// Without a scene: the eye's height above the terrain's ground there, metres.
    #[arg(long, default_value_t = analysis::terrain::DEFAULT_EYE_HEIGHT_M, conflicts_with = "elevation")]
    pub height: f64,
    /// Without a scene: the eye's elevation above sea level, metres (instead of --height).
    #[arg(long, allow_negative_numbers = true)]
    pub elevation: Option<f64>,
    /// Azimuth step, degrees (0.05: the terrain's rays are 131 m apart at 150 km).
    #[arg(long, default_value_t = 0.05)]
    pub step: f64,
    /// The year (astronomical numbering: −4899 = 4900 BCE) of the solstices, equinoxes and
    /// lunar standstills.
    #[arg(long, default_value_t = 2026, allow_hyphen_values = true)]
    pub year: i64,
    /// Print JSON instead of a table (the profile's rows as a list under "profile").
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print the profile as CSV (azimuth, altitude, distance, source).
    #[arg(long)]
    pub csv: bool,
    /// Write a panorama of the horizon and the Sun's and Moon's paths as PNG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the horizon as a polygonal Stellarium landscape into this folder (landscape.ini
    /// with its [location], horizon.txt in azDeg_altDeg): copy it into Stellarium's
    /// landscapes folder.
    #[arg(long, value_name = "DIR")]
    pub export_stellarium: Option<PathBuf>,
    #[command(flatten)]
    pub site: SiteArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub load: crate::load_args::LoadArgs,
}

/// Where the horizon is seen from and what makes it.
struct Seen {
    name: String,
    place: String,
    eye_world: [f64; 3],
    observer: Observer,
    geo: Option<(f64, f64, f64)>,
    parts: Vec<(HorizonSource, HorizonLine)>,
}

/// The model's profile and the site's horizons from the scene's eye.
fn from_scene(a: &HorizonArgs, scene_arg: &str) -> Result<Seen> {
    let sc = load_scene(resolve_scene_arg(Some(scene_arg))?, &a.load.options()?)?;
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
    let geometry = analysis::Geometry::from_scene(&sc, 2_451_545.0);
    let profile = analysis::horizon_profile(&geometry, eye, a.step)?;
    let mut parts = vec![(HorizonSource::Model, profile.to_line())];
    let site = Site::load(&a.site, Some(&sc))?;
    let mut geo = None;
    if site.dem.is_some() || site.landscape.is_some() {
        geo = geographic(&sc, eye).ok();
    }
    let terrain = site.terrain_at(&sc, eye, crate::site::eye_height_over_ground(&sc, eye) as f64)?;
    parts.extend(site.horizons(terrain.as_ref()).into_iter().map(|(s, l)| (s, l.clone())));
    Ok(Seen { name: sc.info.name.clone(), place, eye_world: eye.to_array(), observer: obs, geo, parts })
}

/// The site's horizons from a place given by latitude and longitude.
fn from_place(a: &HorizonArgs) -> Result<Seen> {
    let (Some(lat), Some(lon)) = (a.lat, a.lon) else {
        bail!("give a scene, or --lat and --lon with a --dem or a --landscape");
    };
    let site = Site::load(&a.site, None)?;
    if site.dem.is_none() && site.landscape.is_none() {
        bail!("without a scene, give a --dem FILE... or a --landscape to make a horizon");
    }
    if !(a.height.is_finite() && (0.0..=100_000.0).contains(&a.height)) {
        bail!("--height {}: expected metres above the ground, 0 … 100 000", a.height);
    }
    let elev = match (a.elevation, &site.dem) {
        (Some(e), _) if e.is_finite() && e.abs() < 100_000.0 => e,
        (Some(e), _) => bail!("--elevation {e}: expected metres above sea level, |h| < 100 000"),
        (None, Some(dem)) => {
            let g = dem.elevation_at(lat, lon).ok_or_else(|| {
                anyhow!(
                    "the elevation model has no data at {lat}° N, {lon}° E: give --elevation (metres above sea level)"
                )
            })?;
            g + a.height
        }
        (None, None) => a.height,
    };
    let terrain = match &site.dem {
        Some(dem) => Some(analysis::terrain::terrain_horizon(
            dem,
            lat,
            lon,
            elev,
            &analysis::terrain::TerrainOptions { step_deg: a.step, ..site.terrain },
        )?),
        None => None,
    };
    let parts = site.horizons(terrain.as_ref()).into_iter().map(|(s, l)| (s, l.clone())).collect();
    let name = site.landscape.as_ref().map_or_else(|| "Terrain horizon".to_string(), |l| l.name.clone());
    Ok(Seen {
        name,
        place: format!("{lat:.5}° N, {lon:.5}° E, eye {elev:.1} m above sea level"),
        eye_world: [0.0, 0.0, 0.0],
        observer: Observer::from_degrees(lat, lon, elev)?,
        geo: Some((lat, lon, elev)),
        parts,
    })
}

pub fn run(a: HorizonArgs) -> Result<()> {
    if !(a.step.is_finite() && a.step >= 0.01 && a.step <= 10.0) {
        bail!("--step {}: expected 0.01 to 10 degrees", a.step);
    }
    let seen = match &a.scene {
        Some(s) => from_scene(&a, s)?,
        None => from_place(&a)?,
    };
    let n = (360.0 / a.step).round() as usize;
    let refs: Vec<(HorizonSource, &HorizonLine)> = seen.parts.iter().map(|(s, l)| (*s, l)).collect();
    let combined = CombinedHorizon::of(&refs, n);
    let only_model = seen.parts.iter().all(|(s, _)| *s == HorizonSource::Model);
    let mut profile = analysis::horizon::HorizonProfile::of_line(&combined.line, seen.eye_world);
    if only_model {
        // The model alone: open azimuths are open down to the astronomical horizon.
        profile = analysis::horizon::HorizonProfile {
            altitude_deg: combined
                .line
                .altitude_deg
                .iter()
                .zip(&combined.source)
                .map(|(a, s)| (*s != HorizonSource::None && *a > -90.0).then_some(*a))
                .collect(),
            floor_deg: 0.0,
            ..profile
        };
    }
    let opts = EventOptions { atmosphere: a.model.atmosphere(), delta_t: a.model.delta_t() };
    let points = analysis::rise_set_points(&profile, &seen.observer, a.year, &opts)?;
    if let Some(out) = &a.plot {
        let img = analysis::plot_horizon(&profile, &points, 1800, 600);
        let image = Image { width: img.width(), height: img.height(), rgba: img.into_raw() };
        let e = seen.eye_world;
        let text = [
            ("Software", format!("scenery3d {}", env!("CARGO_PKG_VERSION"))),
            ("scenery3d:scene", seen.name.clone()),
            (
                "scenery3d:horizon",
                format!(
                    "{}; eye world ({:.3}, {:.3}, {:.3}) m; step {}°; year {}",
                    seen.place, e[0], e[1], e[2], a.step, a.year
                ),
            ),
        ];
        write_png(out, &image, &text)?;
        eprintln!("wrote {}", out.display());
    }
    if let Some(dir) = &a.export_stellarium {
        let desc =
            format!("Horizon of {} from {}, made by scenery3d {}.", seen.name, seen.place, env!("CARGO_PKG_VERSION"));
        let spec = scene::landscape::export::ExportSpec {
            name: &format!("{} horizon", seen.name),
            author: "scenery3d",
            description: &desc,
            horizon: &combined.line,
            ground_color: [0.25, 0.3, 0.2],
            minimal_brightness: 0.15,
            location: seen.geo,
        };
        for f in scene::landscape::export::export_polygonal(dir, &spec)? {
            eprintln!("wrote {}", f.display());
        }
    }
    let rows = || {
        (0..n).map(|k| {
            let az = k as f64 * 360.0 / n as f64;
            let src = combined.source[k];
            let alt = profile.altitude_deg[k];
            (az, alt, combined.line.distance_m[k], src)
        })
    };
    let src_name = |s: HorizonSource| match s {
        HorizonSource::Model => "model",
        HorizonSource::Terrain => "terrain",
        HorizonSource::Landscape => "landscape",
        HorizonSource::None => "none",
    };
    if a.json {
        let list: Vec<serde_json::Value> = rows()
            .map(|(az, alt, d, s)| {
                serde_json::json!({"azimuth_deg": az, "altitude_deg": alt, "distance_m": d, "source": src_name(s)})
            })
            .collect();
        let v = serde_json::json!({"place": seen.place, "eye_world": seen.eye_world, "step_deg": 360.0 / n as f64,
            "profile": list, "rise_set": points});
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    if a.csv {
        println!("azimuth_deg,altitude_deg,distance_m,source");
        for (az, alt, d, s) in rows() {
            let f = |x: Option<f64>| x.map(|v| format!("{v:.4}")).unwrap_or_default();
            println!("{az:.2},{},{},{}", f(alt), f(d), src_name(s));
        }
        return Ok(());
    }
    let e = seen.eye_world;
    println!("Horizon of {} from {} (eye world {:.2}, {:.2}, {:.2} m)", seen.name, seen.place, e[0], e[1], e[2]);
    println!("{:>8} {:>10} {:>11}  source", "az °", "alt °", "distance m");
    let every = (10.0 / a.step).round().max(1.0) as usize;
    for (az, alt, d, s) in rows().step_by(every) {
        let f = |x: Option<f64>, p: usize| x.map(|v| format!("{v:.p$}")).unwrap_or_else(|| "open".into());
        let dist = d.map_or_else(|| "-".to_string(), |v| format!("{v:.1}"));
        println!("{az:>8.1} {:>10} {:>11}  {}", f(alt, 3), dist, src_name(s));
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
