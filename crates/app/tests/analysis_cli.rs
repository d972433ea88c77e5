//! `scenery3d illuminate` and `scenery3d horizon` as a user runs them, checked against the
//! `events` command (an independent computation: root finding on the refracted upper limb) and
//! against the geometry of the built-in Goseck scene.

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

fn pole_fence() -> String {
    format!("{}/../render/tests/data/pole_fence", env!("CARGO_MANIFEST_DIR"))
}

fn json(out: &str) -> serde_json::Value {
    serde_json::from_str(out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

#[test]
fn open_ground_is_lit_from_sunrise_to_sunset() {
    // 60 m from the pole and the fence, on open ground: lit from sunrise to sunset, as `events`
    // finds them (the location of the scene's ini: 51.198° N, 11.865° E, 160 m).
    let (from, to) = ("2026-03-10T00:00:00Z", "2026-03-11T00:00:00Z");
    let (code, out, err) =
        run(&["illuminate", &pole_fence(), "--target", "60,-60,0.001", "--from", from, "--to", to, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let iv = v["intervals"].as_array().unwrap_or_else(|| panic!("{v}"));
    assert_eq!(iv.len(), 1, "{v}");
    assert_eq!(v["target"]["grid"], serde_json::json!([60.0, -60.0, 0.001]));
    let (code, out, err) = run(&[
        "events",
        "--lat",
        "51.198217",
        "--lon",
        "11.864642",
        "--height",
        "160",
        "--from",
        from,
        "--to",
        to,
        "--body",
        "sun",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let ev = json(&out);
    let jd = |kind: &str| {
        ev["events"]
            .as_array()
            .and_then(|a| a.iter().find(|e| e["body"] == "sun" && e["kind"] == kind))
            .and_then(|e| e["jd_ut"].as_f64())
            .unwrap_or_else(|| panic!("no sun {kind}: {ev}"))
    };
    let parse = |s: &serde_json::Value| s.as_str().unwrap_or_else(|| panic!("{s}")).to_string();
    // The interval's start and end strings are whole seconds; compare through their clock
    // times with the events' Julian dates.
    let seconds = |t: &str| {
        let hms = &t[11..19];
        let p: Vec<f64> = hms.split(':').map(|x| x.parse().unwrap_or(f64::NAN)).collect();
        p[0] * 3600.0 + p[1] * 60.0 + p[2]
    };
    let day_s = |jd: f64| ((jd + 0.5).fract()) * 86_400.0;
    let start = seconds(&parse(&iv[0]["start"]));
    let end = seconds(&parse(&iv[0]["end"]));
    assert!((start - day_s(jd("rise"))).abs() <= 2.0, "lit from {start} s, sunrise at {} s", day_s(jd("rise")));
    assert!((end - day_s(jd("set"))).abs() <= 2.0, "lit until {end} s, sunset at {} s", day_s(jd("set")));
    assert!(v["time_uncertainty_s"].as_f64().is_some_and(|u| u < 5.0));
}

#[test]
fn goseck_horizon_frames_the_solstice_sunrise_in_the_gate() {
    // From the centre of the circle in 4900 BCE the winter-solstice Sun rises at 129.42° (the
    // azimuth the south-east gate was built on, viewpoints.ini) through the gap in the
    // palisades, so over a horizon far lower than the palisades beside the gate.
    let (code, out, err) = run(&["horizon", "goseck", "--viewpoint", "1", "--year", "-4899", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let paths = v["rise_set"]["paths"].as_array().unwrap_or_else(|| panic!("{v}"));
    let dec = paths.iter().find(|p| p["label"] == "december_solstice").unwrap_or_else(|| panic!("{v}"));
    let az = dec["rise"]["azimuth_deg"].as_f64().unwrap_or(f64::NAN);
    assert!((az - 129.42).abs() < 0.1, "rise at {az}°");
    let alt = |a: f64| {
        let rows = v["profile"].as_array().unwrap_or_else(|| panic!());
        let r = rows.iter().find(|r| (r["azimuth_deg"].as_f64().unwrap_or(0.0) - a).abs() < 0.05);
        r.and_then(|r| r["altitude_deg"].as_f64()).unwrap_or(-90.0)
    };
    assert!(alt(129.4) < 0.5 && alt(135.0) > 1.0, "gate {}°, palisade {}°", alt(129.4), alt(135.0));
}

/// Issue 18: `--each-day` ended with a row `- - 0 0` for a day the span only touches, read as
/// "never lit"; such days now say which part was searched (table) and `whole_day: false` (JSON).
#[test]
fn each_day_marks_the_days_the_span_only_touches() {
    // 11.86° E: local mean time is UT + 47 min, so 00:00 UT starts 47 minutes into the day.
    let base = [
        "illuminate",
        "--target",
        "60,-60,0.001",
        "--from",
        "2026-03-10T00:00Z",
        "--to",
        "2026-03-12T00:00Z",
        "--each-day",
    ];
    let mut args: Vec<String> = base.iter().map(|s| s.to_string()).collect();
    args.insert(1, pole_fence());
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, out, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<&str> = out.lines().filter(|l| l.starts_with("2026-03-1")).collect();
    assert_eq!(rows.len(), 3, "{out}");
    assert!(rows[0].contains("00:47–24:00 only"), "{}", rows[0]);
    assert!(rows[1].contains("whole day"), "{}", rows[1]);
    assert!(rows[2].contains("00:00–00:47 only"), "{}", rows[2]);
    let mut a = a.clone();
    a.push("--json");
    let (code, out, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let whole: Vec<bool> = json(&out)["days"]
        .as_array()
        .map(|d| d.iter().filter_map(|x| x["whole_day"].as_bool()).collect())
        .unwrap_or_default();
    assert_eq!(whole, vec![false, true, false]);
}

#[test]
fn a_missing_target_names_both_ways_to_give_one() {
    let (code, _, err) = run(&["illuminate", "goseck", "--from", "2026-01-01T00:00Z", "--to", "2026-01-02T00:00Z"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("--target") && err.contains("--viewpoint"), "{err}");
}

#[test]
fn bad_spans_and_targets_are_refused_clearly() {
    let cases: [(&[&str], &str); 4] = [
        (&["--target", "0,0,1", "--from", "2026-01-02T00:00Z", "--to", "2026-01-01T00:00Z"], "must be after"),
        (&["--target", "0,0", "--from", "2026-01-01T00:00Z", "--to", "2026-01-02T00:00Z"], "three numbers"),
        (&["--target", "0,0,1", "--from", "2026-01-01T00:00Z", "--to", "2226-01-02T00:00Z"], "100 years"),
        (
            &["--target", "0,0,1", "--normal", "0,0,0", "--from", "2026-01-01T00:00Z", "--to", "2026-01-02T00:00Z"],
            "zero",
        ),
    ];
    for (args, msg) in cases {
        let mut all = vec!["illuminate", "goseck"];
        all.extend_from_slice(args);
        let (code, _, err) = run(&all);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(err.contains(msg), "{args:?}: {err}");
    }
}
