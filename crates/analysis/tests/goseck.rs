//! The Goseck circle: from the centre, the Sun's first light through the south-east gate in
//! 4900 BCE comes only on days around the winter solstice, and those days' declinations are
//! the ones the gate's azimuth extent admits (the rise-azimuth formula, independent of the
//! ray casting).

mod common;

use analysis::{each_day, horizon_profile, lit_intervals, rise_set_points, Geometry, IlluminateOptions, Target};
use astro::ephem::{apparent, Body, Epoch};
use astro::events::{seasons, EventKind, EventOptions};
use astro::topocentric::{Atmosphere, Observer};
use glam::DVec3;

struct Site {
    geometry: Geometry,
    observer: Observer,
    centre_ground: DVec3,
}

fn site() -> Site {
    let src = scene::discover::resolve_scene_arg(None).unwrap_or_else(|e| panic!("{e}"));
    let sc = scene::load_scene(src, &scene::LoadOptions { skip_textures: true, ..Default::default() })
        .unwrap_or_else(|e| panic!("{e}"));
    let vp = &sc.viewpoints[0];
    let g = vp.grid_position;
    let centre_ground = sc.info.grid_frame().grid_to_world(DVec3::new(g[0], g[1], g[2]));
    let loc = sc.info.location.clone().unwrap_or_else(|| panic!("Goseck has a location"));
    let observer = Observer::from_degrees(loc.lat_deg, loc.lon_deg, 160.0).unwrap_or_else(|e| panic!("{e}"));
    Site { geometry: Geometry::from_scene(&sc, 0.0), observer, centre_ground }
}

#[test]
fn se_gate_admits_the_sunrise_only_around_the_winter_solstice_of_4900_bce() {
    let s = site();
    let o = &s.observer;
    let opts = EventOptions::default();
    // The December solstice of −4899 from the engine's seasons.
    let (a, b) = (common::jd(-4899, 10, 1, 0.0), common::jd(-4898, 3, 1, 0.0));
    let solstice = seasons(o, a, b, &opts)
        .into_iter()
        .find(|e| e.kind == EventKind::DecemberSolstice)
        .expect("a December solstice")
        .jd_ut;
    // 0.5 m above the ground at the centre: the palisade tops (2.5 m at 24.5 m) stand 4.7°
    // high, so light before the Sun reaches ~4.5° comes through a gate.
    let target = Target { world: s.centre_ground + DVec3::Z * 0.5, normal: None };
    let io = IlluminateOptions { step_s: 60.0, ..Default::default() };
    let t = std::time::Instant::now();
    let r = lit_intervals(&s.geometry, o, &target, solstice - 60.0, solstice + 60.0, &io, None).expect("valid");
    println!("120 days at 60 s: {:.2} s, {} samples", t.elapsed().as_secs_f64(), r.samples);
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    // The gate's narrowest part, the inner palisade's 1.5 m opening at r = 24.5 m on the axis
    // 129.4225°, spans ±atan(0.75/24.5) = ±1.75° in azimuth.
    let (axis, half) = (129.4225f64, (0.75f64 / 24.5).atan().to_degrees());
    // The model's horizon in the gate, seen from the target (rays only, no astronomy): the
    // light begins when the centre of the disc clears it.
    let prof = horizon_profile(&s.geometry, target.world, 0.1).expect("valid");
    let h_gate = prof.altitude_at(axis).max(-0.27);
    println!("horizon in the gate: {h_gate:.3}° (apparent)");
    // Sunrise seen in the gate: light that starts with the Sun's centre on that horizon
    // (within 0.1°) inside that window and lasts more than a minute (flashes of a few seconds through
    // the 3 cm slits between posts, which the model also has, are left out).
    let sunrise: Vec<_> = r
        .intervals
        .iter()
        .filter(|iv| {
            iv.start_altitude_deg < h_gate + 0.1
                && (iv.start_azimuth_deg - axis).abs() < half + 0.2
                && iv.duration_s > 60.0
        })
        .collect();
    let days: Vec<i64> = sunrise.iter().map(|iv| (iv.start_jd_ut - solstice).round() as i64).collect();
    for iv in &sunrise {
        println!(
            "  {:+6.2} d  az {:.2}° alt {:.2}°  {:.0} s  fraction {:.2}",
            iv.start_jd_ut - solstice,
            iv.start_azimuth_deg,
            iv.start_altitude_deg,
            iv.duration_s,
            iv.start_lit_fraction
        );
    }
    println!("sunrise in the SE gate on days {days:?} from the solstice");
    assert!(days.len() >= 10, "the gate must let the solstice sunrise in: {days:?}");
    assert!(days.contains(&0), "on the solstice itself");
    assert!(days.windows(2).all(|w| w[1] == w[0] + 1), "one run of consecutive days: {days:?}");
    // Independent prediction: the azimuth where the Sun's centre reaches that horizon, from the
    // Sun's declination on each day, cos A = (sin δ − sin φ sin h0)/(cos φ cos h0) with h0 the
    // true (airless) altitude of the gate's horizon (Bennett's refraction), inside the window.
    let phi = o.lat;
    let hr = h_gate.to_radians();
    let h0 = hr - Atmosphere::default().refraction_from_apparent(hr);
    let predicted: Vec<i64> = (-60..60)
        .filter(|&k| {
            let t = solstice + k as f64 - 0.2; // the morning of that day (sunrise ~05:00 UT)
            let d = apparent(Body::Sun, &Epoch::at(t + r.delta_t_s / 86_400.0)).dec;
            let a = ((d.sin() - phi.sin() * h0.sin()) / (phi.cos() * h0.cos())).acos().to_degrees();
            (a - axis).abs() < half
        })
        .collect();
    println!("predicted from the declination: days {:?} … {:?}", predicted.first(), predicted.last());
    let first_diff = (days[0] - predicted[0]).abs();
    let last_diff = (days[days.len() - 1] - predicted[predicted.len() - 1]).abs();
    assert!(first_diff <= 2 && last_diff <= 2, "ray casting {days:?} vs declination {predicted:?}");
    // And every such day's declination lies where the window admits sunrise: within the
    // δ of the window's two edges at h0.
    let dec_at = |a: f64| (phi.sin() * h0.sin() + phi.cos() * h0.cos() * a.to_radians().cos()).asin();
    let (lo, hi) = (dec_at(axis + half + 0.2), dec_at(axis - half - 0.2));
    for iv in &sunrise {
        let d = apparent(Body::Sun, &Epoch::at(iv.start_jd_ut + r.delta_t_s / 86_400.0)).dec;
        assert!(
            d >= lo && d <= hi,
            "δ {:.3}° outside {:.3}° … {:.3}°",
            d.to_degrees(),
            lo.to_degrees(),
            hi.to_degrees()
        );
    }
    // The calendar view has a day for every day and first light on each.
    let days = each_day(&r, 3600.0);
    assert!((120..=122).contains(&days.len()));
    assert!(days[1..days.len() - 1].iter().all(|d| d.first_light_jd_ut.is_some()), "whole days are lit");
}

#[test]
fn horizon_from_the_centre_and_the_solstice_sunrise_in_the_gate() {
    let s = site();
    let eye = s.centre_ground + DVec3::Z * 1.65;
    let p = horizon_profile(&s.geometry, eye, 0.5).expect("valid");
    // The palisade tops: 0.85 m over the eye at 24.5 m (about 2°) outside the gates.
    let at = |az: f64| p.altitude_at(az);
    assert!((1.5..3.2).contains(&at(60.0)), "{}", at(60.0));
    assert!(at(129.4) < 0.5, "the SE gate is open to the horizon: {}", at(129.4));
    let opts = EventOptions { atmosphere: Atmosphere::default(), ..Default::default() };
    let pts = rise_set_points(&p, &s.observer, -4899, &opts).expect("in range");
    let dec = pts.paths.iter().find(|q| q.label == "december_solstice").expect("winter solstice");
    let rise = dec.rise.expect("rises");
    println!(
        "Goseck −4899 winter solstice sunrise over the model: az {:.3}° (flat {:.3}°)",
        rise.azimuth_deg,
        dec.rise_astronomical.map_or(f64::NAN, |c| c.azimuth_deg)
    );
    assert!((rise.azimuth_deg - 129.42).abs() < 1.5, "{rise:?}");
    let png = analysis::plot_horizon_png(&p, &pts, 1440, 400).expect("encodes");
    assert!(png.starts_with(b"\x89PNG"));
    // The legend: a pale panel in the top left holding a swatch of every path's colour, and
    // dark text.
    let img = analysis::plot_horizon(&p, &pts, 1440, 400);
    let panel = |x: u32, y: u32| img.get_pixel(x, y).0;
    let region: Vec<[u8; 4]> =
        (0..120).flat_map(|y| (20..260).map(move |x| (x, y))).map(|(x, y)| panel(x, y)).collect();
    for swatch in [[200, 30, 30, 255], [230, 120, 0, 255], [60, 60, 220, 255]] {
        assert!(region.contains(&swatch), "legend swatch {swatch:?}");
    }
    assert!(region.iter().filter(|c| **c == [20, 20, 40, 255]).count() > 200, "legend text");
    if let Ok(dir) = std::env::var("ANALYSIS_PLOT_DIR") {
        std::fs::write(format!("{dir}/goseck_horizon.png"), &png).expect("write");
    }
}
