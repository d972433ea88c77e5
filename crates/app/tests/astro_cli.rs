//! `scenery3d sky` and `scenery3d events` as a user runs them.

use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = match Command::new(env!("CARGO_BIN_EXE_scenery3d")).args(args).output() {
        Ok(o) => o,
        Err(e) => panic!("cannot run scenery3d: {e}"),
    };
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn sky_json_has_the_conventions_fields() {
    let (code, out, err) = run(&[
        "sky",
        "--lat",
        "51.198",
        "--lon",
        "11.865",
        "--height",
        "160",
        "--at",
        "2026-12-21T07:45:00Z",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    for k in ["utc", "jd_ut", "jd_tt", "delta_t_s", "delta_t_sigma_s"] {
        assert!(v["time"].get(k).is_some(), "time.{k}");
    }
    assert_eq!(v["time"]["utc"], "2026-12-21T07:45:00Z");
    assert_eq!(v["observer"]["height_m"], 160.0);
    let bodies = v["bodies"].as_array().expect("bodies");
    let names: Vec<&str> = bodies.iter().filter_map(|b| b["name"].as_str()).collect();
    assert_eq!(names, ["sun", "moon", "mercury", "venus", "mars", "jupiter", "saturn", "uranus", "neptune"]);
    let keys = [
        "azimuth_deg",
        "altitude_deg",
        "altitude_airless_deg",
        "ra_deg",
        "dec_deg",
        "ecliptic_lon_deg",
        "ecliptic_lat_deg",
        "distance_km",
        "magnitude",
        "illuminated_fraction",
        "angular_diameter_deg",
    ];
    for b in bodies {
        for k in keys {
            assert!(b[k].as_f64().is_some_and(f64::is_finite), "{} {k}", b["name"]);
        }
    }
    // The winter-solstice Sun, just after sunrise at Goseck: southeast, a few degrees up, near
    // the solstice declination, refracted above its airless altitude.
    let sun = &bodies[0];
    let (az, alt, airless) = (
        sun["azimuth_deg"].as_f64().unwrap_or(0.0),
        sun["altitude_deg"].as_f64().unwrap_or(0.0),
        sun["altitude_airless_deg"].as_f64().unwrap_or(0.0),
    );
    assert!((130.0..140.0).contains(&az) && (2.0..4.0).contains(&alt) && alt > airless, "{sun}");
    assert!((sun["dec_deg"].as_f64().unwrap_or(0.0) + 23.436).abs() < 0.01);
    assert_eq!(v["light"]["source"], "sun");
    assert_eq!(v["light"]["direction_enu"].as_array().map(Vec::len), Some(3));
}

#[test]
fn sky_in_4800_bce_and_from_a_scene() {
    let (code, out, err) = run(&["sky", "--scene", "goseck", "--at", "-4799-12-21T07:45:00Z"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("ΔT is uncertain by ±5"), "{out}");
    let (code, out, _) = run(&["sky", "--scene", "goseck", "--jd-tt", "2451545.0", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert!((v["observer"]["lat_deg"].as_f64().unwrap_or(0.0) - 51.198).abs() < 0.001);
    assert_eq!(v["time"]["jd_tt"], 2451545.0);
}

#[test]
fn events_json_and_table() {
    let (code, out, err) = run(&[
        "events",
        "--lat",
        "51.198",
        "--lon",
        "11.865",
        "--from",
        "2026-12-21T00:00Z",
        "--to",
        "2026-12-22T00:00Z",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let ev = v["events"].as_array().expect("events");
    let kinds: Vec<&str> = ev.iter().filter_map(|e| e["kind"].as_str()).collect();
    for k in ["rise", "set", "transit", "civil_dawn", "astronomical_dusk", "december_solstice"] {
        assert!(kinds.contains(&k), "{k} in {kinds:?}");
    }
    let sol = ev.iter().find(|e| e["kind"] == "december_solstice").expect("solstice");
    // The December solstice of 2026 is on Dec 21 at 20:50 UT (published almanac value).
    assert!(sol["time"].as_str().is_some_and(|t| t.starts_with("2026-12-21T20:5")), "{sol}");
    for e in ev {
        for k in ["time", "jd_ut", "body", "kind", "azimuth_deg", "altitude_deg"] {
            assert!(e.get(k).is_some(), "{k}");
        }
    }
    assert!(v["delta_t_s"].is_f64() && v["delta_t_sigma_s"].is_f64());
}

#[test]
fn bad_input_names_the_value_and_the_form() {
    for (args, needle) in [
        (vec!["sky", "--lat", "51", "--lon", "0", "--at", "2026-13-01T00:00Z"], "month 13 does not exist"),
        (vec!["sky", "--lat", "51", "--lon", "0", "--at", "yesterday"], "expected ISO 8601"),
        (vec!["sky", "--lat", "51", "--lon", "0", "--at", "-9000-01-01T00:00Z"], "outside the supported span"),
        (vec!["sky", "--at", "2026-01-01T00:00Z"], "give a place"),
        (
            vec!["events", "--lat", "51", "--lon", "0", "--from", "2026-01-02T00:00Z", "--to", "2026-01-01T00:00Z"],
            "must be after",
        ),
        (
            vec![
                "events",
                "--lat",
                "51",
                "--lon",
                "0",
                "--from",
                "2026-01-01T00:00Z",
                "--to",
                "2026-01-02T00:00Z",
                "--body",
                "pluto",
            ],
            "unknown body `pluto`",
        ),
        (vec!["sky", "--scene", "../scene/tests/data/scenes/mini", "--at", "2026-01-01T00:00:00 LAST"], ""),
    ] {
        let (code, out, err) = run(&args);
        if needle.is_empty() {
            assert_eq!(code, 0, "{args:?}: {err}");
            assert!(!out.contains("NaN"));
            continue;
        }
        assert_eq!(code, 1, "{args:?}: {out}");
        assert!(err.starts_with("error: ") && err.contains(needle), "{args:?}: {err}");
        // Said once: a chain of errors must not repeat its text.
        let first = err.lines().next().unwrap_or("");
        assert_eq!(first.matches(needle).count(), 1, "{args:?}: {err}");
    }
}

/// Without a time, `sky` takes the moment the viewer opens at: the built-in Goseck scene's
/// solstice sunrise of 4900 BCE, else now, and says which.
#[test]
fn sky_without_a_time_takes_the_viewers_start() {
    let (code, out, err) = run(&["sky", "--scene", "goseck", "--json"]);
    assert_eq!(code, 0, "{err}");
    // The solstice at the end of 4900 BCE fell on 26 January −4898 (4899 BCE) of the Julian calendar.
    assert!(
        err.contains("-4898-01-26")
            && err.contains("Julian calendar, 4899 BCE")
            && err.contains("winter-solstice sunrise"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let sun = v["bodies"].as_array().and_then(|b| b.iter().find(|b| b["name"] == "sun").cloned()).expect("sun");
    // 5 minutes after the upper limb's rise the Sun is just above the horizon, in the south-east.
    let (az, alt) = (sun["azimuth_deg"].as_f64().unwrap_or(0.0), sun["altitude_deg"].as_f64().unwrap_or(-90.0));
    assert!((alt - 0.5).abs() < 0.6 && (az - 130.0).abs() < 8.0, "az {az} alt {alt}");
    assert_eq!(v["time"]["scale"], "UT1");
    let (code, out, err) = run(&["sky", "--lat", "51", "--lon", "0", "--json"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("(now;"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["time"]["scale"], "UTC");
}

/// Values that used to be accepted silently (wrapped, clamped or turned into NaN) are refused
/// with one line that names the option, the value and the valid range (exit 2, a usage error),
/// and negative values are taken after an option without `=`.
#[test]
fn out_of_range_options_are_refused_with_the_range() {
    for (extra, flag, range) in [
        (vec!["--lon", "400"], "--lon", "-180 … 360"),
        (vec!["--lon", "1e300"], "--lon", "-180 … 360"),
        (vec!["--lat", "95"], "--lat", "-90 … 90"),
        (vec!["--height", "-1e7"], "--height", "-500 … 100000"),
        (vec!["--height", "1e9"], "--height", "-500 … 100000"),
        (vec!["--temperature", "-300"], "--temperature", "-100 … 60"),
        (vec!["--pressure", "NaN"], "--pressure", "0 … 1200"),
        (vec!["--pressure", "-5"], "--pressure", "0 … 1200"),
        (vec!["--delta-t", "NaN"], "--delta-t", "-1000000 … 1000000"),
        (vec!["--delta-t", "1e12"], "--delta-t", "-1000000 … 1000000"),
    ] {
        let mut args = vec!["sky", "--at", "2026-01-01T00:00Z"];
        for (k, v) in [("--lat", "51"), ("--lon", "11")] {
            if extra[0] != k {
                args.extend([k, v]);
            }
        }
        args.extend(extra.iter().copied());
        let (code, out, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {out}");
        let first = err.lines().next().unwrap_or("");
        assert!(first.contains(flag) && first.contains(extra[1]) && first.contains(range), "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?} printed {out}");
    }
    // Negative values without `=`.
    let (code, _, err) = run(&["sky", "--lat", "51", "--lon", "-1", "--jd", "-1", "--pressure", "0"]);
    assert_eq!(code, 0, "{err}");
    // A JD out of range is named with the range, not printed with 309 digits.
    let (code, _, err) = run(&["sky", "--lat", "51", "--lon", "11", "--jd", "1e308"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.len() < 400 && err.contains("-105205 … 3547660"), "{err}");
    // A year out of range is reported as the year given.
    let (code, _, err) = run(&["sky", "--lat", "51", "--lon", "11", "--at", "99999-01-01T00:00Z"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("year 99999") && !err.contains("99997"), "{err}");
}

/// `scenery3d events … | head -1`: the reader closes the pipe early; the program must not panic.
#[cfg(unix)]
#[test]
fn a_closed_pipe_ends_quietly() {
    use std::io::Read;
    use std::process::Stdio;
    let mut child = match Command::new(env!("CARGO_BIN_EXE_scenery3d"))
        .args([
            "events",
            "--lat",
            "51.198",
            "--lon",
            "11.865",
            "--from",
            "2026-01-01T00:00Z",
            "--to",
            "2026-12-31T00:00Z",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
    {
        Ok(c) => c,
        Err(e) => panic!("cannot run scenery3d: {e}"),
    };
    // Read one byte, then close our end of stdout while the program still has much to print.
    let mut first = [0u8; 1];
    if let Some(out) = child.stdout.as_mut() {
        assert!(out.read_exact(&mut first).is_ok(), "no output at all");
    }
    drop(child.stdout.take());
    let out = match child.wait_with_output() {
        Ok(o) => o,
        Err(e) => panic!("waiting for scenery3d: {e}"),
    };
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "panicked on a closed pipe: {stderr}");
}
