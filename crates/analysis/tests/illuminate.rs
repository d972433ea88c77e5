//! `lit_intervals` against cases with a known answer: the open plane (the almanac's sunrise and
//! sunset), a wall (the Sun's altitude curve of the sky engine), a west-facing surface (the
//! transit), and bad input.

mod common;

use analysis::{each_day, lit_intervals, AnalysisError, IlluminateOptions, Target};
use astro::ephem::Body;
use astro::events::{rise_set_transit, EventKind, EventOptions};
use astro::sky::{sky_at, SkyOptions};
use astro::topocentric::Observer;
use common::{jd, Soup};
use glam::DVec3;

fn obs(lat: f64, lon: f64) -> Observer {
    Observer::from_degrees(lat, lon, 100.0).unwrap_or_else(|e| panic!("{e}"))
}

fn events(o: &Observer, from: f64, to: f64, kind: EventKind) -> Vec<f64> {
    rise_set_transit(Body::Sun, o, from, to, &EventOptions::default())
        .into_iter()
        .filter(|e| e.kind == kind)
        .map(|e| e.jd_ut)
        .collect()
}

#[test]
fn open_plane_is_lit_from_sunrise_to_sunset() {
    let mut s = Soup::default();
    s.plane(10.0, 0.0);
    let g = s.build();
    // 1 m above a small plane: the ray toward the centre (0.3° below the horizon at sunrise)
    // meets the plane only 200 m away, so only the upper-limb rule decides.
    let target = Target { world: DVec3::new(0.0, 0.0, 1.0), normal: None };
    let mut worst: f64 = 0.0;
    for (lat, lon, y, m, d) in [
        (51.2, 11.9, 2024, 6, 19),
        (51.2, 11.9, 2024, 12, 19),
        (0.0, 30.0, 2024, 3, 19),
        (-33.9, 18.4, 2024, 9, 1),
        (65.0, 25.0, 2024, 3, 10),
        (40.0, -100.0, -2000, 5, 5),
    ] {
        let o = obs(lat, lon);
        let (from, to) = (jd(y, m, d, 0.0) - lon / 360.0, jd(y, m, d, 0.0) - lon / 360.0 + 3.0);
        let r = lit_intervals(&g, &o, &target, from, to, &IlluminateOptions::default(), None).expect("valid");
        let rises = events(&o, from, to, EventKind::Rise);
        let sets = events(&o, from, to, EventKind::Set);
        assert_eq!(r.intervals.len(), 3, "{lat} {y}-{m}-{d}: {:?}", r.intervals);
        assert_eq!(rises.len(), 3);
        for (iv, (rise, set)) in r.intervals.iter().zip(rises.iter().zip(&sets)) {
            let (e0, e1) = ((iv.start_jd_ut - rise) * 86_400.0, (iv.end_jd_ut - set) * 86_400.0);
            worst = worst.max(e0.abs()).max(e1.abs());
            assert!(e0.abs() <= 1.0 && e1.abs() <= 1.0, "{lat} {y}-{m}-{d}: start {e0:+.2} s, end {e1:+.2} s");
            assert!(iv.start_lit_fraction < 0.2 && iv.end_lit_fraction < 0.2, "only the limb is up: {iv:?}");
            assert!(iv.max_altitude_deg > 5.0 && iv.duration_s > 3.0 * 3600.0);
        }
    }
    println!("open plane: worst |Δ| against rise/set {worst:.3} s");
    // The calendar view: one day per local day, first = sunrise, last = sunset.
    let o = obs(51.2, 11.9);
    let from = jd(2024, 6, 19, 0.0);
    let r = lit_intervals(&g, &o, &target, from, from + 5.0, &IlluminateOptions::default(), None).expect("valid");
    let days = each_day(&r, 3600.0);
    assert_eq!(days.len(), 6, "from local midnight (23:00 UT the day before) to the last midnight before the end");
    let rises = events(&o, from, from + 5.0, EventKind::Rise);
    assert_eq!(rises.len(), 5);
    for (d, rise) in days.iter().zip(&rises) {
        assert!((d.first_light_jd_ut.expect("lit") - rise).abs() * 86_400.0 < 1.0);
        assert!(d.lit_s > 15.0 * 3600.0 && d.intervals == 1);
    }
    assert!(days[5].first_light_jd_ut.is_none(), "the last day's one hour within the span is dark");
}

#[test]
fn a_wall_to_the_east_delays_sunrise_until_the_sun_clears_it() {
    // A wall 3 m high (above the target), 10 m east, 1 km long, facing west.
    let (hgt, dist) = (3.0f64, 10.0f64);
    let mut s = Soup::default();
    s.quad(
        [dist as f32, 500.0, -1.0],
        [dist as f32, -500.0, -1.0],
        [dist as f32, -500.0, hgt as f32],
        [dist as f32, 500.0, hgt as f32],
    );
    let g = s.build();
    let target = Target { world: DVec3::ZERO, normal: None };
    let o = obs(30.0, 0.0);
    let mut worst: f64 = 0.0;
    for (m, d) in [(3, 20), (5, 1), (10, 15)] {
        let from = jd(2024, m, d, 0.0);
        let r = lit_intervals(&g, &o, &target, from, from + 1.0, &IlluminateOptions::default(), None).expect("ok");
        assert_eq!(r.intervals.len(), 1, "{:?}", r.intervals);
        let iv = r.intervals[0];
        // The reference: light begins with the first sliver of the disc, its top (altitude
        // h + s for the centre's apparent altitude h and the semidiameter s, azimuth A). The ray
        // there meets the plane x = D at height D·tan(h + s) / sin A; the wall stops it while
        // that is below H. Bisect sky_at's curve (the engine's direct computation) in the
        // morning.
        let f = |t: f64| {
            let sky = sky_at(&o, t, &SkyOptions::default()).expect("in range");
            let sun = *sky.body(Body::Sun);
            let s = 0.5 * sun.illumination.angular_diameter;
            (sun.altitude + s).tan() - hgt * sun.azimuth.sin() / dist
        };
        let (mut lo, mut hi) = (from + 0.1, from + 0.5);
        assert!(f(lo) < 0.0 && f(hi) > 0.0);
        while hi - lo > 0.01 / 86_400.0 {
            let mid = 0.5 * (lo + hi);
            if f(mid) < 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let e = (iv.start_jd_ut - lo) * 86_400.0;
        worst = worst.max(e.abs());
        assert!(e.abs() < 1.0, "{m}-{d}: start {e:+.2} s from the wall's edge");
        // Only a sliver of the disc is over the wall's top edge at the start.
        assert!(iv.start_lit_fraction < 0.05, "{}", iv.start_lit_fraction);
        // Nothing in the west: the end is the sunset.
        let set = events(&o, from, from + 1.0, EventKind::Set)[0];
        assert!((iv.end_jd_ut - set).abs() * 86_400.0 < 1.0);
    }
    println!("wall: worst |Δ| against the hand-computed edge {worst:.3} s");
}

#[test]
fn a_west_facing_surface_is_lit_from_just_before_the_transit_on() {
    let mut s = Soup::default();
    s.plane(10.0, 0.0);
    let g = s.build();
    let target = Target { world: DVec3::new(0.0, 0.0, 1.0), normal: Some(DVec3::new(-2.0, 0.0, 0.0)) };
    let o = obs(48.0, 16.0);
    let from = jd(2025, 8, 1, 0.0);
    let r = lit_intervals(&g, &o, &target, from, from + 2.0, &IlluminateOptions::default(), None).expect("ok");
    let transits = events(&o, from, from + 2.0, EventKind::Transit);
    assert_eq!(r.intervals.len(), 2);
    for (iv, tr) in r.intervals.iter().zip(&transits) {
        // The disc's western limb crosses the meridian plane first: when the centre's east
        // component (enu x) has fallen to sin s (s the semidiameter, the limb's direction being
        // perpendicular to the line of sight there). Bisect sky_at before the transit.
        let f = |t: f64| {
            let sky = sky_at(&o, t, &SkyOptions::default()).expect("in range");
            let sun = *sky.body(Body::Sun);
            sun.direction_enu()[0] - (0.5 * sun.illumination.angular_diameter).sin()
        };
        let (mut lo, mut hi) = (tr - 0.01, *tr);
        assert!(f(lo) > 0.0 && f(hi) < 0.0);
        while hi - lo > 0.01 / 86_400.0 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let e = (iv.start_jd_ut - lo) * 86_400.0;
        assert!(e.abs() < 1.5, "start {e:+.2} s from the western limb's meridian crossing");
        // The centre is then s / cos h (about 0.5° at h ≈ 60°) east of south.
        assert!((iv.start_azimuth_deg - 180.0).abs() < 1.0, "{}", iv.start_azimuth_deg);
        // The highest coarse sample of the run (the step is 60 s).
        assert!(iv.max_altitude_deg > 50.0 && (iv.max_altitude_jd_ut - tr).abs() * 86_400.0 < 61.0, "{iv:?}");
    }
}

#[test]
fn bad_input_gives_clear_errors_or_empty_results() {
    let mut s = Soup::default();
    s.plane(50.0, 0.0);
    s.cube([5.0, 5.0, 0.0], [7.0, 7.0, 2.0]);
    let g = s.build();
    let o = obs(51.2, 11.9);
    let ok = Target { world: DVec3::new(0.0, 0.0, 1.0), normal: None };
    let from = jd(2024, 1, 1, 0.0);
    let run = |t: &Target, a: f64, b: f64| lit_intervals(&g, &o, t, a, b, &IlluminateOptions::default(), None);
    let msg = |r: Result<analysis::Illumination, AnalysisError>| r.expect_err("must fail").to_string();
    assert!(msg(run(&ok, from, from)).contains("empty or reversed"));
    assert!(msg(run(&ok, from + 1.0, from)).contains("empty or reversed"));
    assert!(msg(run(&ok, from, f64::NAN)).contains("empty or reversed"));
    assert!(msg(run(&ok, jd(4999, 12, 1, 0.0), jd(5002, 1, 1, 0.0))).contains("outside the years"));
    let nan = Target { world: DVec3::new(f64::NAN, 0.0, 0.0), normal: None };
    assert!(msg(run(&nan, from, from + 1.0)).contains("must be finite"));
    let zero_n = Target { world: ok.world, normal: Some(DVec3::ZERO) };
    assert!(msg(run(&zero_n, from, from + 1.0)).contains("normal"));
    let inside = Target { world: DVec3::new(6.0, 6.0, 1.0), normal: None };
    let e = msg(run(&inside, from, from + 1.0));
    assert!(e.contains("inside solid geometry"), "{e}");
    let under = Target { world: DVec3::new(-20.0, 3.0, -0.5), normal: None };
    assert!(msg(run(&under, from, from + 1.0)).contains("inside solid geometry"));
    let mut opts = IlluminateOptions { step_s: 0.0, ..Default::default() };
    assert!(lit_intervals(&g, &o, &ok, from, from + 1.0, &opts, None).is_err());
    opts.step_s = 60.0;
    opts.refuse_inside = false;
    let r = lit_intervals(&g, &o, &inside, from, from + 1.0, &opts, None).expect("allowed");
    assert!(r.intervals.is_empty() && r.warnings.iter().any(|w| w.contains("inside")));
    // Outside the bounds: allowed, with a warning.
    let far = Target { world: DVec3::new(500.0, 0.0, 1.0), normal: None };
    let r = run(&far, from, from + 1.0).expect("allowed");
    assert!(r.warnings.iter().any(|w| w.contains("outside the scene's bounds")) && r.intervals.len() == 1);
    // A body that never rises there: the polar night, an empty list, quickly.
    let polar = obs(80.0, 0.0);
    let t = std::time::Instant::now();
    let r = lit_intervals(&g, &polar, &ok, from, from + 20.0, &IlluminateOptions::default(), None).expect("ok");
    assert!(r.intervals.is_empty());
    assert!(t.elapsed().as_secs_f64() < 5.0);
    // The JSON of the result has the fields the CLI maps to CONVENTIONS.md.
    let r = run(&ok, from, from + 1.0).expect("ok");
    let j = serde_json::to_value(&r).expect("serialises");
    for k in ["start_jd_ut", "end_jd_ut", "duration_s", "start_lit_fraction", "max_altitude_deg", "start_azimuth_deg"] {
        assert!(j["intervals"][0].get(k).is_some(), "{k}");
    }
    assert!(j["time_uncertainty_s"].is_number());
}
