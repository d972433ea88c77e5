//! Events against skyfield's almanac (tests/data/events_reference.csv, seasons_reference.csv;
//! made by tools/astro-reference/photometry_events).

use super::*;
use crate::calendar::{Calendar, Date};

fn kind_of(name: &str) -> Option<EventKind> {
    [
        EventKind::Rise,
        EventKind::Set,
        EventKind::Transit,
        EventKind::CivilDawn,
        EventKind::CivilDusk,
        EventKind::NauticalDawn,
        EventKind::NauticalDusk,
        EventKind::AstronomicalDawn,
        EventKind::AstronomicalDusk,
        EventKind::MarchEquinox,
        EventKind::JuneSolstice,
        EventKind::SeptemberEquinox,
        EventKind::DecemberSolstice,
    ]
    .into_iter()
    .find(|k| k.name() == name)
}

#[test]
fn rise_set_transit_twilight_against_skyfield() {
    let text = include_str!("../../tests/data/events_reference.csv");
    let opts = EventOptions::default();
    let mut cache: Vec<((String, String), Vec<Event>)> = Vec::new();
    let (mut n, mut worst_s, mut worst_az) = (0, 0.0f64, 0.0f64);
    for l in text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("site")) {
        let f: Vec<&str> = l.split(',').collect();
        let num = |i: usize| f[i].parse::<f64>().unwrap_or(f64::NAN);
        let (lat, lon, h) = (num(1), num(2), num(3));
        let d: Vec<i64> = f[4].split('-').map(|x| x.parse().unwrap_or(0)).collect();
        let day0 =
            Calendar::Gregorian.jd(Date { year: d[0], month: d[1] as u32, day: d[2] as u32 }, 0.0).expect("date");
        let body = Body::parse(f[5]).expect("body");
        let Some(kind) = kind_of(f[6]) else { continue };
        let key = (format!("{lat},{lon},{}", f[4]), f[5].to_string());
        let events = match cache.iter().find(|(k, _)| *k == key) {
            Some((_, e)) => e.clone(),
            None => {
                let obs = Observer::from_degrees(lat, lon, h).expect("site");
                let mut e = rise_set_transit(body, &obs, day0, day0 + 1.0, &opts);
                if body == Body::Sun {
                    e.extend(twilights(&obs, day0, day0 + 1.0, &opts));
                }
                cache.push((key, e.clone()));
                e
            }
        };
        let ours: Vec<&Event> = events.iter().filter(|e| e.kind == kind).collect();
        if f[8] == "none" {
            assert!(ours.is_empty(), "{l}: we found {ours:?}");
            continue;
        }
        let jd = num(7);
        let best = ours.iter().min_by(|a, b| (a.jd_ut - jd).abs().total_cmp(&(b.jd_ut - jd).abs()));
        let Some(e) = best else { panic!("{l}: no {kind:?} found") };
        let ds = (e.jd_ut - jd) * 86_400.0;
        // Azimuth at skyfield's instant (so that a time difference does not show as one).
        let obs = Observer::from_degrees(lat, lon, h).expect("site");
        let az_then = Ctx { obs: &obs, opts: &opts }.topo(body, jd).0;
        let daz = ((az_then.to_degrees() - num(9) + 540.0).rem_euclid(360.0) - 180.0).abs();
        // Skyfield puts the Sun's centre at a fixed −50′ and the Moon's upper limb at −34′; we
        // refract at the limb with Sæmundsson's formula (34.3′ at the horizon for 1010 hPa, 10 °C).
        let limit: f64 = match (body, kind) {
            (_, EventKind::Transit) => 2.0,
            (Body::Moon, _) => 30.0,
            (_, EventKind::Rise | EventKind::Set) => 15.0,
            _ => 5.0,
        };
        // Near the polar night the Sun grazes the horizon and a small difference of horizon
        // altitude becomes a long time: bound the difference in altitude terms as well (0.02°; the
        // two horizon definitions differ by about 0.01°).
        let limit = if kind == EventKind::Transit {
            limit
        } else {
            let c = Ctx { obs: &obs, opts: &opts };
            let rate = ((c.topo(body, e.jd_ut + 60.0 / 86_400.0).1 - c.topo(body, e.jd_ut - 60.0 / 86_400.0).1)
                / 120.0)
                .abs()
                .to_degrees();
            limit.max(0.02 / rate)
        };
        assert!(ds.abs() <= limit, "{l}: ours {} ({ds:+.1} s)", e.jd_ut);
        assert!(daz <= 0.01, "{l}: azimuth {}", az_then.to_degrees());
        worst_s = worst_s.max(ds.abs());
        worst_az = worst_az.max(daz);
        n += 1;
    }
    eprintln!("{n} events; worst {worst_s:.1} s, {worst_az:.4}° azimuth");
    assert!(n > 200);
}

#[test]
fn seasons_against_skyfield_and_de406() {
    let text = include_str!("../../tests/data/seasons_reference.csv");
    let obs = Observer::from_degrees(51.2, 11.9, 0.0).expect("site");
    let mut n = 0;
    let mut worst = 0.0f64;
    for l in text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("year")) {
        let f: Vec<&str> = l.split(',').collect();
        let Some(kind) = kind_of(f[1]) else { continue };
        let jd_tt: f64 = f[2].parse().expect("jd_tt");
        // Search ±3 days in TT (a fixed ΔT of 0 makes UT = TT), so ΔT models do not enter.
        let opts = EventOptions { delta_t: crate::delta_t::DeltaTModel::Fixed(0.0), ..Default::default() };
        let found = seasons(&obs, jd_tt - 3.0, jd_tt + 3.0, &opts);
        let e = found.iter().find(|e| e.kind == kind).unwrap_or_else(|| panic!("{l}: not found"));
        let ds = (e.jd_ut - jd_tt) * 86_400.0;
        // 1″ of solar longitude is 24 s of time: the ephemeris error budget (1″ modern, 10″ at
        // −2000) sets the bounds.
        let limit = if f[5].starts_with("de406") { 240.0 } else { 30.0 };
        assert!(ds.abs() <= limit, "{l}: {ds:+.1} s");
        worst = worst.max(ds.abs());
        n += 1;
    }
    eprintln!("{n} seasons; worst {worst:.1} s");
    assert!(n > 400);
}

#[test]
fn lunar_standstills_against_skyfield() {
    // tests/data/lunar_standstills_reference.csv, method smoothed_envelope: the same definition
    // computed by skyfield + DE421. Major 2006-06-22, minor 2015-10-09, major 2025-01-25.
    let text = include_str!("../../tests/data/lunar_standstills_reference.csv");
    let obs = Observer::from_degrees(51.2, 11.9, 0.0).expect("site");
    let opts = EventOptions::default();
    let mut n = 0;
    for l in text.lines().filter(|l| l.ends_with("smoothed_envelope")) {
        let f: Vec<&str> = l.split(',').collect();
        let jd: f64 = f[2].parse().expect("jd");
        let dec: f64 = f[4].parse().expect("dec");
        let want = if f[0] == "major_standstill" { EventKind::MajorStandstill } else { EventKind::MinorStandstill };
        let found = lunar_standstills(&obs, jd - 60.0, jd + 60.0, &opts);
        let e = found.iter().find(|e| e.kind == want).unwrap_or_else(|| panic!("{l}: {found:?}"));
        assert!((e.jd_ut - jd).abs() < 3.0, "{l}: {} ({:+.1} d)", e.jd_ut, e.jd_ut - jd);
        let v = e.value.expect("value").to_degrees();
        assert!((v - dec).abs() < 0.005, "{l}: {v}");
        n += 1;
    }
    assert_eq!(n, 3);
}

#[test]
fn standstill_search_is_skipped_only_far_from_the_node_passages() {
    // The node passes the equinoxes at the standstills of the reference (2006-06-22, 2015-10-09,
    // 2025-01-25): a span holding one is searched; 2020 and 2026 (a year from each) are not.
    let jd = |y: f64| 2_451_545.0 + (y - 2000.0) * 365.25;
    for (y, searched) in [(2006.47, true), (2015.77, true), (2025.07, true), (2020.0, false), (2026.2, false)] {
        let (from, to) = (jd(y) - 30.0, jd(y) + 30.0);
        assert_eq!(node_at_an_equinox_near(from, to), searched, "{y}");
    }
    // The major standstill of −2500 found by the search (a two-year span around the passage of
    // the node that Meeus's polynomial gives) lies inside the gated window.
    let found = lunar_standstills(
        &Observer::from_degrees(51.2, 11.9, 0.0).expect("site"),
        jd(-2500.0) - 365.25 * 5.0,
        jd(-2500.0) + 365.25 * 5.0,
        &EventOptions::default(),
    );
    assert!(!found.is_empty(), "a standstill within 5 years of −2500");
    for e in &found {
        assert!(node_at_an_equinox_near(e.jd_ut - 1.0, e.jd_ut + 1.0), "{e:?}");
    }
}

/// Rise and set times in the far past (−2900 … −500) against DE406 with the long-term CIO-based
/// Earth rotation (tools/astro-reference/make_ancient_rise.py): the upper limb on the airless
/// geodetic horizon, with the row's ΔT fixed, so that only the ephemeris and the Earth's
/// rotation are compared. With the CIO locator taken as 0 these were 3–4 minutes late at −2500.
#[test]
fn ancient_rise_and_set_against_de406() {
    let text = include_str!("../../tests/data/rise_ancient_de406.csv");
    let (mut worst_sun, mut worst_moon, mut n) = (0.0f64, 0.0f64, 0);
    for l in text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("body")) {
        let f: Vec<&str> = l.split(',').collect();
        let Ok(body) = Body::parse(f[0]) else { continue };
        let num = |i: usize| f[i].parse::<f64>().unwrap_or(f64::NAN);
        let obs = Observer::from_degrees(num(2), num(3), num(4)).expect("site");
        let opts = EventOptions {
            atmosphere: crate::topocentric::Atmosphere::NONE,
            delta_t: crate::delta_t::DeltaTModel::Fixed(num(7)),
        };
        let kind = if f[1] == "rise" { EventKind::Rise } else { EventKind::Set };
        let from = num(5);
        let found = rise_set(body, &obs, from, from + 1.5, &opts);
        let Some(e) = found.iter().find(|e| e.kind == kind) else { panic!("{l}: none found") };
        let ds = (e.jd_ut - num(6)) * 86_400.0;
        let daz = ((e.azimuth.to_degrees() - num(8) + 540.0).rem_euclid(360.0) - 180.0).abs();
        assert!(daz < 0.01, "{l}: azimuth {}", e.azimuth.to_degrees());
        if body == Body::Sun {
            worst_sun = worst_sun.max(ds.abs());
        } else {
            worst_moon = worst_moon.max(ds.abs());
        }
        n += 1;
    }
    eprintln!("ancient rise/set vs DE406: Sun {worst_sun:.2} s, Moon {worst_moon:.2} s, {n} events");
    assert!(n >= 80, "{n}");
    assert!(worst_sun < 2.0, "Sun {worst_sun:.2} s");
    assert!(worst_moon < 5.0, "Moon {worst_moon:.2} s");
}

/// Sunrise and sunset over synthetic ridges (a constant 2° and 5°, and a slope rising toward
/// the south) against skyfield and DE421 (tools/horizon-reference/make_ridge_rise.py): the
/// upper limb at the ridge's apparent altitude toward the Sun, refracted at the limb's own
/// altitude (at the centre's it would be 1.3′ higher at 2°: 9 s at an equinox). The refraction
/// formulas differ (Bennett's in skyfield, Sæmundsson's here: < 0.1′ at 2°).
#[test]
fn sunrise_over_a_ridge_against_skyfield() {
    let text = include_str!("../../tests/data/ridge_rise_skyfield.csv");
    let obs = Observer::from_degrees(51.19822, 11.86464, 160.0).expect("site");
    let opts = EventOptions::default();
    let ridge = |name: &str| -> Box<dyn Fn(f64) -> f64> {
        match name {
            "flat2" => Box::new(|_| 2f64.to_radians()),
            "flat5" => Box::new(|_| 5f64.to_radians()),
            _ => Box::new(|az: f64| (2.5 + 0.05 * (az.to_degrees() - 90.0)).to_radians()),
        }
    };
    let (mut worst, mut n) = (0.0f64, 0);
    for l in text.lines().filter(|l| !l.starts_with('#')) {
        let f: Vec<&str> = l.split(',').collect();
        let num = |i: usize| f[i].parse::<f64>().unwrap_or(f64::NAN);
        let kind = if f[1] == "horizon_rise" { EventKind::HorizonRise } else { EventKind::HorizonSet };
        let h = ridge(f[0]);
        let from = num(2) - 0.25;
        let found = rise_set_over(Body::Sun, &obs, from, from + 0.5, &opts, &*h, (-0.1, 0.3));
        let Some(e) = found
            .iter()
            .filter(|e| e.kind == kind)
            .min_by(|a, b| (a.jd_ut - num(2)).abs().total_cmp(&(b.jd_ut - num(2)).abs()))
        else {
            panic!("{l}: none found in {found:?}")
        };
        let ds = (e.jd_ut - num(2)) * 86_400.0;
        assert!((e.azimuth.to_degrees() - num(3)).abs() < 0.01, "{l}: azimuth {} at {ds:.1} s", e.azimuth.to_degrees());
        assert!((e.altitude.to_degrees() - num(4)).abs() < 0.3, "{l}: centre altitude {}", e.altitude.to_degrees());
        worst = worst.max(ds.abs());
        n += 1;
    }
    eprintln!("sunrise over ridges vs skyfield: worst {worst:.2} s over {n} events");
    assert_eq!(n, 18);
    assert!(worst < 2.0, "worst {worst:.2} s");
    // The flat horizon's rise is earlier than the ridge's: the ridge delays it.
    let flat = rise_set(Body::Sun, &obs, 2461119.5, 2461120.5, &opts);
    let over = rise_set_over(Body::Sun, &obs, 2461119.5, 2461120.5, &opts, &|_| 2f64.to_radians(), (0.03, 0.04));
    assert!(over[0].jd_ut - flat[0].jd_ut > 10.0 / 1440.0, "{:?} {:?}", over[0], flat[0]);
}

/// A notch in a high ridge: the Sun shows through it, then hides again, then rises over the
/// ridge: three gleams in the morning, each found.
#[test]
fn a_notch_gives_several_gleams() {
    let obs = Observer::from_degrees(51.19822, 11.86464, 160.0).expect("site");
    let opts = EventOptions::default();
    // 2026-12-21: the Sun rises near azimuth 128°; a 6° ridge with a 1°-deep notch 1.5° wide
    // at 131°–132.5°... the Sun climbs about 0.3° per degree of azimuth there.
    let h = |az: f64| {
        let a = az.to_degrees();
        if (131.0..132.5).contains(&a) {
            1f64.to_radians()
        } else {
            6f64.to_radians()
        }
    };
    let ev = rise_set_over(Body::Sun, &obs, 2461395.5, 2461396.0, &opts, &h, (1f64.to_radians(), 6f64.to_radians()));
    let kinds: Vec<EventKind> = ev.iter().map(|e| e.kind).collect();
    assert!(kinds.len() >= 3, "{ev:?}");
    assert_eq!(kinds[0], EventKind::HorizonRise);
    assert_eq!(kinds[1], EventKind::HorizonSet);
    assert_eq!(kinds[2], EventKind::HorizonRise);
}
