//! The apparent places against JPL: DE421 (1900–2050) and DE406 (−3000…+3000), from
//! tests/data/geo_ecl_de421.csv and geo_ecl_de406.csv (made by tools/astro-reference).

use super::*;

fn rows(text: &str) -> Vec<(Body, f64, f64, f64, f64)> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("body"))
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Some((
                Body::parse(f[0]).ok()?,
                f[1].parse().ok()?,
                f[2].parse().ok()?,
                f[3].parse().ok()?,
                f[4].parse().ok()?,
            ))
        })
        .collect()
}

/// Largest angular difference (arcsec) per body between our apparent ecliptic place and JPL's.
fn worst(text: &str) -> Vec<(Body, f64, f64)> {
    let mut out: Vec<(Body, f64, f64)> = Vec::new();
    for (body, jd, lon, lat, dist) in rows(text) {
        let e = Epoch::at(jd);
        let a = apparent(body, &e);
        // Light-time corrected distances, as the reference gives them, within the truncation
        // budgets of tools/ephemeris-data (Moon 5 km modern, 30 km far; planets' radius vectors
        // to 10⁻⁵ modern and 2·10⁻⁴ far, relative).
        let far = (jd - 2_451_545.0).abs() > 200.0 * 365.25;
        let tol = match (body, far) {
            (Body::Moon, false) => 5.0,
            (Body::Moon, true) => 30.0,
            (_, false) => 1e-5 * dist,
            (_, true) => 2e-4 * dist,
        };
        assert!((a.distance_km - dist).abs() < tol, "{body:?} at {jd}: {} km vs {dist}", a.distance_km);
        let (l0, b0) = (lon.to_radians(), lat.to_radians());
        let v0 = [b0.cos() * l0.cos(), b0.cos() * l0.sin(), b0.sin()];
        let v1 = [a.ecl_lat.cos() * a.ecl_lon.cos(), a.ecl_lat.cos() * a.ecl_lon.sin(), a.ecl_lat.sin()];
        let c = [v0[1] * v1[2] - v0[2] * v1[1], v0[2] * v1[0] - v0[0] * v1[2], v0[0] * v1[1] - v0[1] * v1[0]];
        let sep = norm(c).atan2(v0[0] * v1[0] + v0[1] * v1[1] + v0[2] * v1[2]).to_degrees() * 3600.0;
        match out.iter_mut().find(|w| w.0 == body) {
            Some(w) => {
                if sep > w.1 {
                    w.1 = sep;
                    w.2 = jd;
                }
            }
            None => out.push((body, sep, jd)),
        }
    }
    out
}

#[test]
fn against_de421_1900_2050() {
    let w = worst(include_str!("../../tests/data/geo_ecl_de421.csv"));
    eprintln!("DE421 worst: {w:?}");
    for (body, sep, jd) in w {
        let limit = match body {
            Body::Sun => 1.0,
            Body::Moon => 5.0,
            _ => 2.0,
        };
        assert!(sep <= limit, "{body:?}: {sep:.3}″ at JD {jd}");
    }
}

#[test]
fn against_de406_3000_bce_to_3000_ce() {
    let w = worst(include_str!("../../tests/data/geo_ecl_de406.csv"));
    eprintln!("DE406 worst: {w:?}");
    for (body, sep, jd) in w {
        // Jupiter: VSOP87 alone is up to 169″ from DE406 before about −1500; with the
        // DE406-fitted correction (crate::vsop_correction) it is within 30″ like the rest.
        let limit = match body {
            Body::Sun => 10.0,
            Body::Moon => 60.0,
            _ => 30.0,
        };
        assert!(sep <= limit, "{body:?}: {sep:.3}″ at JD {jd}");
    }
}

/// Jupiter, Saturn, Uranus and Neptune at 400 random instants over −3000…+3000 against DE406
/// (tests/data/geo_ecl_outer_de406.csv, tools/astro-reference/make_reference.py --outer-only;
/// its instants are not the 4-day grid the corrections were fitted on): issue 3's 30″ for all
/// four. VSOP87 alone misses by up to 164″, 297″, 89″ and 134″ here.
#[test]
fn outer_planets_against_de406_3000_bce_to_3000_ce() {
    let w = worst(include_str!("../../tests/data/geo_ecl_outer_de406.csv"));
    eprintln!("DE406 outer worst: {w:?}");
    assert_eq!(w.len(), 4);
    for (body, sep, jd) in w {
        assert!(sep <= 30.0, "{body:?}: {sep:.3}″ at JD {jd}");
    }
}

/// The same four at 200 random instants over 1900–2050 against skyfield + DE421
/// (tests/data/geo_ecl_outer_de421.csv): issue 3's 2″ (VSOP87 alone: Neptune 2.4″).
#[test]
fn outer_planets_against_de421_1900_2050() {
    let w = worst(include_str!("../../tests/data/geo_ecl_outer_de421.csv"));
    eprintln!("DE421 outer worst: {w:?}");
    assert_eq!(w.len(), 4);
    for (body, sep, jd) in w {
        assert!(sep <= 2.0, "{body:?}: {sep:.3}″ at JD {jd}");
    }
}

/// Topocentric airless azimuth/altitude at given UT1 (and the TT skyfield used) against
/// skyfield + DE421, tests/data/topo_altaz_de421.csv.
#[test]
fn topocentric_against_skyfield_de421() {
    use crate::topocentric::Observer;
    let text = include_str!("../../tests/data/topo_altaz_de421.csv");
    let mut worst: Vec<(Body, f64)> = Vec::new();
    for l in text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("body")) {
        let f: Vec<&str> = l.split(',').collect();
        let Ok(body) = Body::parse(f[0]) else { continue };
        let num = |i: usize| f[i].parse::<f64>().unwrap_or(f64::NAN);
        let (lat, lon, h, ut1, tt, az, alt) = (num(1), num(2), num(3), num(4), num(5), num(6), num(7));
        let o = Observer::from_degrees(lat, lon, h).expect("valid site");
        let e = Epoch::at(tt);
        let a = apparent(body, &e);
        let gast = e.orientation.gast(ut1);
        let obs = o.true_of_date_km(gast);
        let v = [0, 1, 2].map(|k| a.direction_tod[k] * a.distance_km - obs[k]);
        let (our_az, our_alt) = o.az_alt(v, gast);
        let daz = ((our_az.to_degrees() - az + 540.0).rem_euclid(360.0) - 180.0) * alt.to_radians().cos();
        let err = (daz * daz + (our_alt.to_degrees() - alt).powi(2)).sqrt();
        match worst.iter_mut().find(|w| w.0 == body) {
            Some(w) => w.1 = w.1.max(err),
            None => worst.push((body, err)),
        }
    }
    eprintln!("topocentric worst (deg): {worst:?}");
    for (body, err) in worst {
        let limit = if body == Body::Moon { 0.003 } else { 0.001 };
        assert!(err <= limit, "{body:?}: {err:.5}°");
    }
}

/// Meeus, *Astronomical Algorithms* (2nd ed.): example 25.b (the Sun with the complete VSOP87,
/// 1992 October 13.0 TD: α = 13ʰ13ᵐ30.749ˢ, δ = −7°47′01.74″) and example 47.a (the Moon with
/// his truncated ELP-2000/82, 1992 April 12.0 TD: λ = 133.162655°, β = −3.229126°,
/// Δ = 368 409.7 km). Meeus's truncated series with its older mean elements is 14.6″ from ours
/// in longitude here, while ours is within 1.8″ of DE421 over 1900–2050: the bound of 20″ only
/// catches gross errors (a nutation sign, a frame mix-up); the DE421 test is the tight one.
#[test]
fn meeus_worked_examples() {
    let sun = apparent(Body::Sun, &Epoch::exact(2_448_908.5));
    let ra = (13.0 + 13.0 / 60.0 + 30.749 / 3600.0) * 15.0;
    let dec: f64 = -(7.0 + 47.0 / 60.0 + 1.74 / 3600.0);
    let dra = (sun.ra.to_degrees() - ra) * 3600.0 * dec.to_radians().cos();
    let ddec = (sun.dec.to_degrees() - dec) * 3600.0;
    assert!(dra.abs() < 1.0 && ddec.abs() < 1.0, "Sun: {dra:.2}″, {ddec:.2}″");
    let moon = apparent(Body::Moon, &Epoch::exact(2_448_724.5));
    let dl = (moon.ecl_lon.to_degrees() - 133.162655) * 3600.0;
    let db = (moon.ecl_lat.to_degrees() + 3.229126) * 3600.0;
    assert!(dl.abs() < 20.0 && db.abs() < 5.0, "Moon: {dl:.1}″, {db:.1}″");
    // Meeus gives the instantaneous distance; ours is the light path (the Moon at t − τ, the
    // Earth at t), which differs by up to v⊕·τ = 38 km.
    assert!((moon.distance_km - 368_409.7).abs() < 50.0, "{}", moon.distance_km);
}

/// Where the DE406 corrections of the outer planets end (DE406's span, JD 625 360.5 and
/// 2 816 848.5) and where their fade-out ends 100 years further: no seam in the apparent
/// longitude (second difference over 0.05 d, as in the test below).
#[test]
fn continuous_where_the_outer_corrections_end() {
    let wrap = |x: f64| (x + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    for body in [Body::Jupiter, Body::Saturn, Body::Uranus, Body::Neptune] {
        for edge in [625_360.5, 625_360.5 - 36_525.0, 2_816_848.5, 2_816_848.5 + 36_525.0] {
            let step = 0.05;
            let lon = |t: f64| apparent(body, &Epoch::at(t)).ecl_lon;
            // Around the edge, the light time included (up to 0.17 d for Neptune).
            let mut t = edge - 2.0;
            while t < edge + 2.0 {
                let second = wrap(lon(t + step) - lon(t)) - wrap(lon(t) - lon(t - step));
                // Smooth motion: < 0.03″ (the Earth's orbital acceleration seen at Jupiter).
                assert!(
                    second.abs().to_degrees() * 3600.0 < 0.5,
                    "{body:?} at JD {t}: {}″",
                    second.to_degrees() * 3600.0
                );
                t += 0.0173;
            }
        }
    }
}

/// Beyond DE406's span there is no ephemeris to compare with: the positions must at least be
/// continuous (no seam where a cache segment or model piece changes) from −5000 to −3000.
#[test]
fn continuous_in_the_far_past() {
    for body in [Body::Sun, Body::Moon, Body::Mars, Body::Jupiter] {
        let step = 0.05;
        let lon = |t: f64| apparent(body, &Epoch::at(t)).ecl_lon;
        let mut t = 2_451_545.0 - 7000.0 * 365.25;
        let end = t + 400.0;
        while t < end {
            // Second difference of the longitude over 0.05 d: smooth motion gives tiny values
            // (the Moon's ~13°/day changes by < 0.01″·); a jump would show as itself.
            let wrap = |x: f64| (x + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
            let second = wrap(lon(t + step) - lon(t)) - wrap(lon(t) - lon(t - step));
            assert!(second.abs().to_degrees() * 3600.0 < 5.0, "{body:?} at JD {t}: {}″", second.to_degrees() * 3600.0);
            t += 7.3;
        }
    }
}

/// Topocentric (azimuth, airless altitude) in degrees of `body` from `o` at UT1 `ut1` and TT `tt`,
/// through the same path as `scenery3d sky`.
fn topo_deg(body: Body, o: &crate::topocentric::Observer, ut1: f64, tt: f64) -> (f64, f64) {
    let (_, az, alt, _) = crate::sky::topocentric(body, &Epoch::at(tt), o, ut1);
    (az.to_degrees(), alt.to_degrees())
}

/// The angular distance (degrees) between two (azimuth, altitude) pairs in degrees, small-angle.
fn sky_error(a: (f64, f64), b: (f64, f64)) -> f64 {
    let daz = ((a.0 - b.0 + 540.0).rem_euclid(360.0) - 180.0) * b.1.to_radians().cos();
    (daz * daz + (a.1 - b.1).powi(2)).sqrt()
}

/// The ancient sky at a given UT1: Earth rotation with the long-term CIO locator. Reference:
/// DE406 through ERFA's CIO-based rotation with s integrated along the long-term pole
/// (tools/astro-reference/make_earth_rotation.py), 60 instants × Sun and Moon in −2900 … −500 at
/// six random sites, with the file's TT (no ΔT model enters). With s = 0 they were up to 1.1° off.
#[test]
fn ancient_topocentric_against_de406() {
    use crate::topocentric::Observer;
    let text = include_str!("../../tests/data/topo_ancient_de406.csv");
    let (mut worst_sun, mut worst_moon, mut n) = (0.0f64, 0.0f64, 0);
    for l in text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("body")) {
        let f: Vec<&str> = l.split(',').collect();
        let Ok(body) = Body::parse(f[0]) else { continue };
        let num = |i: usize| f[i].parse::<f64>().unwrap_or(f64::NAN);
        let o = Observer::from_degrees(num(1), num(2), num(3)).expect("valid site");
        let err = sky_error(topo_deg(body, &o, num(4), num(5)), (num(6), num(7)));
        if body == Body::Sun {
            worst_sun = worst_sun.max(err);
        } else {
            worst_moon = worst_moon.max(err);
        }
        n += 1;
    }
    eprintln!("ancient topocentric vs DE406 (deg): Sun {worst_sun:.5}, Moon {worst_moon:.5}, {n} rows");
    assert!(n >= 100, "{n} rows");
    assert!(worst_sun <= 0.01, "Sun {worst_sun:.5}°");
    assert!(worst_moon <= 0.02, "Moon {worst_moon:.5}°");
}

/// Modern positions at a clock time in UTC, read as UTC (leap seconds, UT1 − UTC from the
/// engine's IERS ΔT): skyfield 1.55 + DE421 with its own leap-second and UT1 tables, 1980–2025.
#[test]
fn modern_topocentric_at_utc_against_skyfield() {
    use crate::calendar::Calendar;
    use crate::delta_t::DeltaTModel;
    use crate::time::parse_time;
    use crate::topocentric::Observer;
    let text = include_str!("../../tests/data/topo_utc_skyfield.csv");
    let (mut worst_sun, mut worst_moon, mut worst_ut1_s, mut n) = (0.0f64, 0.0f64, 0.0f64, 0);
    for l in text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("body")) {
        let f: Vec<&str> = l.split(',').collect();
        let Ok(body) = Body::parse(f[0]) else { continue };
        let num = |i: usize| f[i].parse::<f64>().unwrap_or(f64::NAN);
        let o = Observer::from_degrees(num(1), num(2), num(3)).expect("valid site");
        let t = parse_time(f[4], Calendar::Standard).expect("ISO time");
        let ut1 = t.to_jd_ut(Calendar::Standard, f[4], None, |_| 0.0).expect("instant");
        worst_ut1_s = worst_ut1_s.max((ut1 - num(6)).abs() * 86_400.0);
        let tt = ut1 + DeltaTModel::Smh2016.at_ut(ut1).seconds / 86_400.0;
        let err = sky_error(topo_deg(body, &o, ut1, tt), (num(8), num(9)));
        if body == Body::Sun {
            worst_sun = worst_sun.max(err);
        } else {
            worst_moon = worst_moon.max(err);
        }
        n += 1;
    }
    eprintln!("UTC topocentric vs skyfield (deg): Sun {worst_sun:.5}, Moon {worst_moon:.5}; UT1 within {worst_ut1_s:.3} s; {n} rows");
    assert!(n >= 40, "{n} rows");
    // skyfield interpolates IERS daily values; the engine samples ΔT monthly: 0.05 s.
    assert!(worst_ut1_s < 0.05, "UT1 differs by {worst_ut1_s:.3} s");
    assert!(worst_sun <= 0.001, "Sun {worst_sun:.5}°");
    assert!(worst_moon <= 0.001, "Moon {worst_moon:.5}°");
}
