//! `scenery3d sky`: where the Sun, the Moon and the planets are, how bright, and what light
//! they give the scene.

use crate::place::{observer_and_scene, InstantArgs, ModelArgs, PlaceArgs};
use anyhow::Result;
use astro::sky::{sky_at, SkyOptions};
use astro::time::format_utc;
use serde_json::json;

/// Arguments of `sky`.
#[derive(Debug, clap::Args)]
pub struct SkyArgs {
    #[command(flatten)]
    pub place: PlaceArgs,
    #[command(flatten)]
    pub time: InstantArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Print JSON (the format of CONVENTIONS.md) instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: SkyArgs) -> Result<()> {
    let (obs, id) = observer_and_scene(&a.place)?;
    let jd_ut = a.time.jd_ut_or_start(&obs, &a.model, id.as_deref())?;
    let s = sky_at(&obs, jd_ut, &SkyOptions { atmosphere: a.model.atmosphere(), delta_t: a.model.delta_t() })?;
    let cal = a.model.calendar();
    if a.json {
        let bodies: Vec<serde_json::Value> = s
            .bodies
            .iter()
            .map(|b| {
                json!({
                    "name": b.apparent.body.name(),
                    "azimuth_deg": b.azimuth.to_degrees(),
                    "altitude_deg": b.altitude.to_degrees(),
                    "altitude_airless_deg": b.altitude_airless.to_degrees(),
                    "ra_deg": b.apparent.ra.to_degrees(),
                    "dec_deg": b.apparent.dec.to_degrees(),
                    "ecliptic_lon_deg": b.apparent.ecl_lon.to_degrees(),
                    "ecliptic_lat_deg": b.apparent.ecl_lat.to_degrees(),
                    "distance_km": b.apparent.distance_km,
                    "magnitude": b.illumination.magnitude,
                    "illuminated_fraction": b.illumination.illuminated_fraction,
                    "angular_diameter_deg": b.illumination.angular_diameter.to_degrees(),
                })
            })
            .collect();
        let v = json!({
            "time": {"utc": format_utc(s.jd_ut, cal), "scale": astro::utc::scale_of(s.jd_ut).name(), "jd_ut": s.jd_ut, "jd_tt": s.jd_tt,
                     "delta_t_s": s.delta_t.seconds, "delta_t_sigma_s": s.delta_t.sigma_s},
            "observer": {"lat_deg": obs.lat.to_degrees(), "lon_deg": obs.lon.to_degrees(), "height_m": obs.height_m},
            "bodies": bodies,
            "light": {"source": s.light.source.name(), "direction_enu": s.light.direction_enu,
                      "directional": s.light.directional, "ambient": s.light.ambient},
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!(
        "{}  (JD {:.6} UT1, {:.6} TT; ΔT {:.1} s ± {:.1} s)",
        astro::time::format_readable(s.jd_ut, cal),
        s.jd_ut,
        s.jd_tt,
        s.delta_t.seconds,
        s.delta_t.sigma_s
    );
    println!(
        "Observer {:.5}° {}, {:.5}° {}, {:.0} m",
        obs.lat.to_degrees().abs(),
        if obs.lat >= 0.0 { 'N' } else { 'S' },
        obs.lon.to_degrees().abs(),
        if obs.lon >= 0.0 { 'E' } else { 'W' },
        obs.height_m
    );
    println!(
        "{:<8} {:>9} {:>9} {:>9} {:>10} {:>10} {:>7} {:>6} {:>9} {:>14}",
        "body", "az °", "alt °", "airless °", "RA °", "Dec °", "mag", "lit", "diam °", "distance km"
    );
    for b in &s.bodies {
        println!(
            "{:<8} {:>9.4} {:>9.4} {:>9.4} {:>10.5} {:>+10.5} {:>7.2} {:>6.3} {:>9.5} {:>14.0}",
            b.apparent.body.name(),
            b.azimuth.to_degrees(),
            b.altitude.to_degrees(),
            b.altitude_airless.to_degrees(),
            b.apparent.ra.to_degrees(),
            b.apparent.dec.to_degrees(),
            b.illumination.magnitude,
            b.illumination.illuminated_fraction,
            b.illumination.angular_diameter.to_degrees(),
            b.apparent.distance_km
        );
    }
    let l = &s.light;
    let (az, alt) = crate::frame::light_az_alt_deg(l);
    println!(
        "Light    {} from az {:.2}°, alt {:.2}°: directional {:.3}, ambient {:.3}, colour ({:.2}, {:.2}, {:.2})",
        l.source.name(),
        az,
        alt,
        l.directional,
        l.ambient,
        l.color[0],
        l.color[1],
        l.color[2]
    );
    if s.delta_t.sigma_s > 60.0 {
        println!(
            "Note     ΔT is uncertain by ±{:.0} min here: clock times are that uncertain; the sky at a given TT is not.",
            s.delta_t.sigma_s / 60.0
        );
    }
    Ok(())
}
