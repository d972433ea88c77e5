//! `horizon_profile` and `rise_set_points` against geometry and the event search.

mod common;

use analysis::{horizon_profile, rise_set_points, AnalysisError};
use astro::ephem::Body;
use astro::events::{rise_set_transit, seasons, EventKind, EventOptions};
use astro::topocentric::Observer;
use common::{jd, Soup};
use glam::DVec3;

#[test]
fn open_plane_dips_to_its_edge() {
    let mut s = Soup::default();
    s.plane(500.0, 0.0);
    let g = s.build();
    let eye = 1.6;
    let p = horizon_profile(&g, DVec3::new(0.0, 0.0, eye), 0.1).expect("valid");
    assert_eq!(p.azimuth_deg.len(), 3600);
    let mut worst: f64 = 0.0;
    for (az, alt) in p.azimuth_deg.iter().zip(&p.altitude_deg) {
        let a = az.to_radians();
        let d = 500.0 / a.sin().abs().max(a.cos().abs());
        let want = (-eye / d).atan().to_degrees();
        worst = worst.max((alt.expect("the plane is everywhere") - want).abs());
    }
    println!("open plane: worst |Δ| {worst:.4}°");
    assert!(worst < 0.005, "{worst}");
    assert_eq!(p.effective_altitude_at(45.0), 0.0);
    // Nothing at all: no horizon.
    let empty = Soup::default().build();
    let p = horizon_profile(&empty, DVec3::ZERO, 1.0).expect("valid");
    assert!(p.altitude_deg.iter().all(Option::is_none));
}

#[test]
fn ring_wall_makes_a_level_horizon() {
    let (r, h, eye) = (20.0f64, 3.0f64, 1.6f64);
    let mut s = Soup::default();
    s.ring(r as f32, h as f32, 1440);
    let g = s.build();
    let p = horizon_profile(&g, DVec3::new(0.0, 0.0, eye), 0.1).expect("valid");
    let want = ((h - eye) / r).atan().to_degrees();
    let worst = p.altitude_deg.iter().map(|a| (a.expect("wall all round") - want).abs()).fold(0.0, f64::max);
    println!("ring wall: {want:.4}°, worst |Δ| {worst:.4}°");
    assert!(worst < 0.02, "{worst}");
    assert!(p.distance_m.iter().all(|d| d.is_some_and(|d| (d - r / want.to_radians().cos()).abs() < 0.05)));
    // Bad input.
    assert!(matches!(horizon_profile(&g, DVec3::new(f64::NAN, 0.0, 0.0), 0.1), Err(AnalysisError::NotFinite { .. })));
    assert!(horizon_profile(&g, DVec3::ZERO, 0.0).is_err());
    // The Sun at the June solstice rises over the wall later and further south than over the
    // astronomical horizon.
    let o = Observer::from_degrees(51.2, 11.9, 100.0).expect("valid");
    let pts = rise_set_points(&p, &o, 2024, &EventOptions::default()).expect("in range");
    let june = pts.paths.iter().find(|q| q.label == "june_solstice").expect("solstice");
    let (over, flat) = (june.rise.expect("rises"), june.rise_astronomical.expect("rises"));
    assert!(over.azimuth_deg > flat.azimuth_deg + 3.0 && (over.horizon_altitude_deg - want).abs() < 0.02);
}

#[test]
fn rise_azimuths_over_a_flat_horizon_match_the_event_search() {
    let mut s = Soup::default();
    s.plane(500.0, 0.0);
    let g = s.build();
    let p = horizon_profile(&g, DVec3::new(0.0, 0.0, 1.6), 0.1).expect("valid");
    let opts = EventOptions::default();
    let mut worst: f64 = 0.0;
    for (lat, lon, year) in [(51.2, 11.9, 2024), (30.0, 35.0, -1500), (-35.0, 150.0, 2100)] {
        let o = Observer::from_degrees(lat, lon, 100.0).expect("valid");
        let pts = rise_set_points(&p, &o, year, &opts).expect("in range");
        let ev = seasons(&o, jd(year, 1, 1, 0.0), jd(year + 1, 1, 1, 0.0), &opts);
        for kind in [EventKind::JuneSolstice, EventKind::DecemberSolstice] {
            let t = ev.iter().find(|e| e.kind == kind).expect("season").jd_ut;
            let path = pts.paths.iter().find(|q| q.label == kind.name()).expect("path");
            // The engine's sunrise and sunset nearest the solstice (the Sun's declination
            // changes by < 0.001° within half a day of it).
            let rs = rise_set_transit(Body::Sun, &o, t - 0.75, t + 0.75, &opts);
            let near = |k: EventKind| {
                rs.iter().filter(|e| e.kind == k).min_by(|a, b| (a.jd_ut - t).abs().total_cmp(&(b.jd_ut - t).abs()))
            };
            let (rise, set) = (near(EventKind::Rise).expect("rise"), near(EventKind::Set).expect("set"));
            let d_rise = path.rise.expect("rises").azimuth_deg - rise.azimuth.to_degrees();
            let d_set = path.set.expect("sets").azimuth_deg - set.azimuth.to_degrees();
            worst = worst.max(d_rise.abs()).max(d_set.abs());
            assert!(d_rise.abs() < 0.05 && d_set.abs() < 0.05, "{lat} {year} {kind:?}: {d_rise:+.4}° {d_set:+.4}°");
        }
        assert_eq!(pts.paths.len(), 8);
        // Moon: the major standstill's north extreme rises further north than the Sun ever does.
        let moon = pts.paths.iter().find(|q| q.label == "major_standstill_north").expect("moon");
        let sun = pts.paths.iter().find(|q| q.label == "june_solstice").expect("sun");
        assert!(moon.rise.expect("rises").azimuth_deg < sun.rise.expect("rises").azimuth_deg - 5.0);
        assert!(pts.sun_curve.len() > 10 && pts.moon_curve.iter().all(|c| c.rise_azimuth_deg.is_some()));
    }
    println!("flat horizon: worst rise/set azimuth |Δ| against the event search {worst:.4}°");
    let o = Observer::from_degrees(51.2, 11.9, 100.0).expect("valid");
    assert!(matches!(rise_set_points(&p, &o, 6000, &opts), Err(AnalysisError::OutOfRange { .. })));
}
