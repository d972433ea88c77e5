//! Issue 16 as a user meets it: a terrain elevation model and a Stellarium landscape through
//! `horizon`, `events`, `illuminate` and `render`. The DEM is a synthetic SRTM tile written
//! here from a formula (a plain at 160 m with a ridge 1500 m high, 20 km east of Goseck); the
//! references are that formula's closed-form horizon, Stellarium's own Geneva landscape
//! (crates/scene/tests/data/landscapes/geneva, read off its horizon file by hand) and the
//! flat-horizon events.

use std::path::{Path, PathBuf};
use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_scenery3d")).args(args).output().unwrap_or_else(|e| panic!("{e}"));
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(out: &str) -> serde_json::Value {
    serde_json::from_str(out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

const LAT: f64 = 51.19822;
const LON: f64 = 11.86464;
/// The ridge's crest: 20 km east of the site, 1500 m above the 160 m plain.
const RIDGE_X_M: f64 = 20_000.0;
const RIDGE_H_M: f64 = 1500.0;

/// The terrain's height at (lat, lon): the plain with a ridge running north–south (a Gaussian
/// profile of 2 km across, full height within ±20 km north and south).
fn height(lat: f64, lon: f64) -> f64 {
    let x = (lon - LON) * 111_320.0 * LAT.to_radians().cos();
    let y = (lat - LAT) * 111_320.0;
    160.0 + RIDGE_H_M * (-((x - RIDGE_X_M) / 2000.0).powi(2)).exp() * (-(y / 20_000.0).powi(4)).exp()
}

/// Writes the two 3″ tiles N51E011 and N51E012 (1201 × 1201 big-endian i16, rows from the north).
fn tiles(dir: &Path) -> Vec<PathBuf> {
    let n = 1201usize;
    [11, 12]
        .iter()
        .map(|&lon0| {
            let mut bytes = Vec::with_capacity(n * n * 2);
            for r in 0..n {
                for c in 0..n {
                    let lat = 52.0 - r as f64 / (n - 1) as f64;
                    let lon = lon0 as f64 + c as f64 / (n - 1) as f64;
                    bytes.extend_from_slice(&(height(lat, lon).round() as i16).to_be_bytes());
                }
            }
            let p = dir.join(format!("N51E{lon0:03}.hgt"));
            std::fs::write(&p, bytes).unwrap_or_else(|e| panic!("{e}"));
            p
        })
        .collect()
}

fn dem_args(files: &[PathBuf]) -> Vec<String> {
    let mut v = vec!["--dem".to_string()];
    v.extend(files.iter().map(|f| f.display().to_string()));
    v
}

#[test]
fn the_terrain_horizon_from_the_command_line() {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let files = tiles(d.path());
    let export = d.path().join("stellarium");
    let mut args: Vec<String> = ["horizon", "--lat", &LAT.to_string(), "--lon", &LON.to_string(), "--json"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    args.extend(dem_args(&files));
    args.extend(["--export-stellarium".to_string(), export.display().to_string()]);
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, out, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let rows = v["profile"].as_array().unwrap_or_else(|| panic!("{v}"));
    assert_eq!(rows.len(), 7200, "0.05° rows by default");
    let row = |az: f64| {
        rows.iter()
            .find(|r| (r["azimuth_deg"].as_f64().unwrap_or(-1.0) - az).abs() < 1e-6)
            .unwrap_or_else(|| panic!("no row at {az}"))
    };
    // Due east, the crest: the eye 1.7 m over the plain; the closed form to first order
    // atan((Δh − d²(1 − k)/(2R))/d) with R = 6 381 km (the east–west radius at 51°), k = 0.13.
    let east = row(90.0);
    assert_eq!(east["source"], "terrain");
    let dist = east["distance_m"].as_f64().unwrap_or(0.0);
    assert!((dist - RIDGE_X_M).abs() < 300.0, "the crest at {dist} m");
    let dh = RIDGE_H_M - 1.7;
    let expect = ((dh - RIDGE_X_M * RIDGE_X_M * 0.87 / (2.0 * 6_381_000.0)) / RIDGE_X_M).atan().to_degrees();
    let alt = east["altitude_deg"].as_f64().unwrap_or(0.0);
    assert!((alt - expect).abs() < 0.03, "east {alt}° against {expect}°");
    // Due west, the plain: the dip of the horizon from 1.7 m with refraction, −√(2h(1−k)/R).
    let west = row(270.0)["altitude_deg"].as_f64().unwrap_or(0.0);
    let dip = -(2.0 * 1.7 * 0.87 / 6_381_000.0f64).sqrt().to_degrees();
    assert!((west - dip).abs() < 0.01, "west {west}° against {dip}°");
    // The export is a polygonal landscape Stellarium reads, with the place and the same line.
    let ini = std::fs::read_to_string(export.join("landscape.ini")).unwrap_or_else(|e| panic!("{e}"));
    for key in [
        "type = polygonal",
        "polygonal_horizon_list = horizon.txt",
        "polygonal_horizon_list_mode = azDeg_altDeg",
        "latitude",
        "longitude",
        "altitude",
    ] {
        assert!(ini.contains(key), "landscape.ini lacks `{key}`:\n{ini}");
    }
    let list = std::fs::read_to_string(export.join("horizon.txt")).unwrap_or_else(|e| panic!("{e}"));
    let at90 = list
        .lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| {
            let mut f = l.split_whitespace().map(|x| x.parse::<f64>().ok());
            Some((f.next()??, f.next()??))
        })
        .find(|(az, _)| (*az - 90.0).abs() < 1e-6)
        .unwrap_or_else(|| panic!("no 90° in horizon.txt"));
    assert!((at90.1 - alt).abs() < 0.01, "{at90:?} against {alt}");
    // And scenery3d reads the export back as a landscape with that horizon.
    let (code, out, err) = run(&[
        "horizon",
        "--lat",
        &LAT.to_string(),
        "--lon",
        &LON.to_string(),
        "--landscape",
        &export.display().to_string(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let back = v["profile"].as_array().and_then(|r| r.iter().find(|r| r["azimuth_deg"] == 90.0)).cloned();
    let back = back.unwrap_or_else(|| panic!("{v}"));
    assert_eq!(back["source"], "landscape");
    assert!((back["altitude_deg"].as_f64().unwrap_or(0.0) - alt).abs() < 0.01, "{back}");
}

#[test]
fn the_sun_rises_later_over_the_ridge_and_lights_the_scene_later() {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let files = tiles(d.path());
    // 2026-03-20 at Goseck: the Sun rises near azimuth 90°, behind the crest (about 4.2° high).
    let mut args: Vec<String> =
        ["events", "--scene", "goseck", "--from", "2026-03-20T00:00Z", "--to", "2026-03-20T12:00Z"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    args.extend(["--body", "sun", "--kinds", "rise", "--json"].map(String::from));
    args.extend(dem_args(&files));
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, out, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let ev = v["events"].as_array().unwrap_or_else(|| panic!("{v}"));
    let jd = |k: &str| ev.iter().find(|e| e["kind"] == k).and_then(|e| e["jd_ut"].as_f64()).unwrap_or(f64::NAN);
    let (flat, over) = (jd("rise"), jd("horizon_rise"));
    // At an equinox at 51.2° N the Sun climbs 15°·cos φ = 9.4° an hour: about 27 minutes to
    // 4.2°, from the flat rise (upper limb at 0°, refraction at both) roughly 25–30 minutes.
    let late_min = (over - flat) * 1440.0;
    assert!((22.0..34.0).contains(&late_min), "the ridge delays the sunrise by {late_min:.1} min");
    // `illuminate` at the centre of the circle: no light before the Sun clears the ridge.
    let mut args: Vec<String> = [
        "illuminate",
        "goseck",
        "--viewpoint",
        "1",
        "--from",
        "2026-03-20T04:00Z",
        "--to",
        "2026-03-20T08:00Z",
        "--json",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    args.extend(dem_args(&files));
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, out, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let first = v["intervals"][0]["start"].as_str().unwrap_or_else(|| panic!("{v}")).to_string();
    let over_s = (over - over.floor() - 0.5).rem_euclid(1.0) * 86_400.0;
    let t = first.split('T').nth(1).unwrap_or("").trim_end_matches('Z').to_string();
    let p: Vec<f64> = t.split(':').filter_map(|x| x.parse().ok()).collect();
    let first_s = p[0] * 3600.0 + p[1] * 60.0 + p.get(2).copied().unwrap_or(0.0);
    // Within seconds of each other: illuminate counts the first sliver of the disc anywhere on
    // its rim over the horizon at the rim point's own azimuth, events the top of the disc.
    assert!((first_s - over_s).abs() < 10.0, "lit at {first}, the Sun clears the ridge at {over_s:.0} s");
}

#[test]
fn a_stellarium_landscape_is_drawn_and_hides_the_sky() {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let geneva = format!("{}/../scene/tests/data/landscapes/geneva", env!("CARGO_MANIFEST_DIR"));
    let out = d.path().join("g.png");
    // Looking east at 2° from the centre of Goseck: Geneva's list has the Voirons at 3.5° from
    // 78° to 93°; with the landscape the view there is its ground colour (.15,.45,.45: teal),
    // without it sky.
    let base = ["render", "--size", "160x90", "--samples", "1", "--no-shadows", "--at", "2026-06-21T10:00Z"];
    let cam = ["--camera", "700135.23,5675768.19,165,85,3,30"];
    let mut a: Vec<&str> = base.to_vec();
    a.extend(cam);
    let o = out.display().to_string();
    a.extend(["--landscape", &geneva, "--out", &o]);
    let (code, _, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let px = |path: &Path| {
        let dec =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap_or_else(|e| panic!("{e}"))));
        let mut r = dec.read_info().unwrap_or_else(|e| panic!("{e}"));
        let mut buf = vec![0; r.output_buffer_size().unwrap_or(0)];
        r.next_frame(&mut buf).unwrap_or_else(|e| panic!("{e}"));
        // The centre column, a little above the image centre (altitude ≈ 3.5°·… below 3.5°).
        let (x, y) = (80usize, 43usize);
        let i = (y * 160 + x) * 4;
        [buf[i] as f64, buf[i + 1] as f64, buf[i + 2] as f64]
    };
    let with = px(&out);
    assert!(with[1] > with[0] + 15.0 && with[2] > with[0] + 15.0, "teal ground colour expected, got {with:?}");
    let bare = d.path().join("bare.png");
    let b = bare.display().to_string();
    let mut a: Vec<&str> = base.to_vec();
    a.extend(cam);
    a.extend(["--no-landscape", "--out", &b]);
    let (code, _, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let without = px(&bare);
    assert!(without[2] > without[1] && without[2] > without[0] + 10.0, "sky expected, got {without:?}");
    // With Stellarium's light model (its plain background) the landscape is drawn too, as
    // Stellarium draws it (it was the background only).
    let stel = d.path().join("stel.png");
    let st = stel.display().to_string();
    let mut a: Vec<&str> = base.to_vec();
    a.extend(cam);
    a.extend(["--sky", "stellarium", "--landscape", &geneva, "--out", &st]);
    let (code, _, err) = run(&a);
    assert_eq!(code, 0, "{err}");
    let s = px(&stel);
    assert!(
        s[1] > s[0] + 15.0 && s[2] > s[0] + 15.0 && s[2] < s[1] + 10.0,
        "teal ground under --sky stellarium, got {s:?}"
    );
}
