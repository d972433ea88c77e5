//! The terrain horizon against an independent exact computation: synthetic 3″ SRTM tiles
//! (a plane, a cone, two ridges; formulas in tools/terrain-reference/exact_horizon.py, which
//! this test writes as `.hgt` files) and the horizons that script computed with geodesics
//! (geographiclib), ECEF vectors and a circular line of sight (checked in as
//! tests/data/terrain/exact_horizon.csv); the plane also against the closed-form dip.

use analysis::terrain::{
    ground_elevation, terrain_horizon, terrain_horizon_above_ground, TerrainError, TerrainOptions,
};
use scene::dem::Dem;
use std::path::{Path, PathBuf};

const LAT0: f64 = 46.02;
const LON0: f64 = 7.03;
const K: f64 = 0.13;

fn formula(case: &str, lat: f64, lon: f64) -> f64 {
    let c0 = 46.02f64.to_radians().cos();
    let x = (lon - 7.03) * 111320.0 * c0;
    let y = (lat - 46.02) * 111320.0;
    match case {
        "plane" => 0.0,
        "cone" => 200.0 + 1500.0 * (1.0 - (x - 5000.0).hypot(y - 14000.0) / 6000.0).max(0.0),
        _ => (800.0 * (1.0 - (x - 25000.0).abs() / 2000.0).max(0.0))
            .max(600.0 * (1.0 - (y + 30000.0).abs() / 3000.0).max(0.0)),
    }
}

fn eye(case: &str) -> f64 {
    match case {
        "plane" => 100.0,
        "cone" => 400.0,
        _ => 50.0,
    }
}

/// The four tiles of `case` (global row i from 45 N, column j from 6 E, as the script does).
fn write_tiles(dir: &Path, case: &str) -> Vec<PathBuf> {
    let mut paths = Vec::new();
    for (la, lo) in [(46, 7), (45, 6), (46, 6), (45, 7)] {
        let mut bytes = Vec::with_capacity(2 * 1201 * 1201);
        for r in 0..1201 {
            for c in 0..1201 {
                let i = (la - 45) * 1200 + (1200 - r);
                let j = (lo - 6) * 1200 + c;
                let h = (formula(case, 45.0 + f64::from(i) / 1200.0, 6.0 + f64::from(j) / 1200.0) + 0.5).floor();
                bytes.extend_from_slice(&(h as i16).to_be_bytes());
            }
        }
        let p = dir.join(format!("N{la:02}E{lo:03}.hgt"));
        std::fs::write(&p, bytes).unwrap_or_else(|e| panic!("{e}"));
        paths.push(p);
    }
    paths
}

fn reference() -> Vec<(String, f64, f64, f64)> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/terrain/exact_horizon.csv");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{e}"));
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let p = |s: &str| s.parse::<f64>().unwrap_or(f64::NAN);
            (f[0].to_string(), p(f[1]), p(f[2]), p(f[3]))
        })
        .collect()
}

/// Euler's radius of curvature of WGS 84 in azimuth `az` (degrees) at latitude `lat`.
fn r_alpha(lat: f64, az: f64) -> f64 {
    let (a, f) = (6378137.0, 1.0 / 298.257223563);
    let e2 = f * (2.0 - f);
    let w = (1.0 - e2 * lat.to_radians().sin().powi(2)).sqrt();
    let (m, n) = (a * (1.0 - e2) / (w * w * w), a / w);
    1.0 / (az.to_radians().cos().powi(2) / m + az.to_radians().sin().powi(2) / n)
}

#[test]
fn synthetic_horizons_match_the_exact_script() {
    let refs = reference();
    assert!(refs.len() > 200);
    for along in [1.0, 0.25] {
        let worst = compare(&refs, along);
        println!("along-ray step {along} pixel: worst altitude difference from the exact script {worst:.5}°");
    }
}

/// The largest altitude difference (degrees) from the script's horizons, checking each.
fn compare(refs: &[(String, f64, f64, f64)], along: f64) -> f64 {
    let opts = TerrainOptions { radius_m: 60_000.0, along_step_pixels: along, ..TerrainOptions::default() };
    let mut worst = 0.0f64;
    for case in ["plane", "cone", "ridges"] {
        let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let dem = Dem::open(&write_tiles(dir.path(), case)).unwrap_or_else(|e| panic!("{e}"));
        let line = terrain_horizon(&dem, LAT0, LON0, eye(case), &opts).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(line.len(), 7200);
        // The flat plain's dip from the eye (exact on the effective sphere): rays that see
        // only the plain have an ill-defined distance (the maximum is flat).
        let base = if case == "cone" { 200.0 } else { 0.0 };
        for (c, az, alt, dist) in refs.iter().filter(|r| r.0 == case) {
            let k = (az / 0.05).round() as usize % 7200;
            assert!((line.azimuth_deg(k) - az).abs() < 1e-9);
            let got = line.altitude_deg[k];
            worst = worst.max((got - alt).abs());
            assert!((got - alt).abs() < 0.003, "{c} az {az}: {got:.5}° vs exact {alt:.5}°");
            let rp = r_alpha(LAT0, *az) / (1.0 - K);
            let dip = -(rp / (rp + eye(case) - base)).acos().to_degrees();
            let d = line.distance_m[k].unwrap_or(f64::NAN);
            if (alt - dip).abs() > 0.01 {
                assert!((d - dist).abs() < (0.02 * dist).max(300.0), "{c} az {az}: distance {d:.0} vs exact {dist:.0}");
            } else {
                assert!(d > 0.5 * dist && d < 1.5 * dist, "{c} az {az}: distance {d:.0} vs exact {dist:.0}");
            }
            if case == "plane" {
                assert!((got - dip).abs() < 0.002, "plane az {az}: {got:.5}° vs closed-form dip {dip:.5}°");
            }
        }
    }
    worst
}

#[test]
fn ground_and_settings() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let dem = Dem::open(&write_tiles(dir.path(), "cone")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(ground_elevation(&dem, LAT0, LON0), Some(200.0));
    let opts = TerrainOptions { radius_m: 20_000.0, step_deg: 1.0, ..TerrainOptions::default() };
    let above = terrain_horizon_above_ground(&dem, LAT0, LON0, 200.0, &opts).unwrap_or_else(|e| panic!("{e}"));
    let direct = terrain_horizon(&dem, LAT0, LON0, 400.0, &opts).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(above, direct);
    assert_eq!(above.len(), 360);
    // Climbing lowers the horizon everywhere.
    let high = terrain_horizon(&dem, LAT0, LON0, 1400.0, &opts).unwrap_or_else(|e| panic!("{e}"));
    assert!((0..360).all(|k| high.altitude_deg[k] < direct.altitude_deg[k]));
    // Outside the DEM: no ground to stand on; far from it with a short radius: nothing seen.
    assert!(matches!(terrain_horizon_above_ground(&dem, 50.0, 7.0, 1.7, &opts), Err(TerrainError::NoGround { .. })));
    let none = terrain_horizon(&dem, 50.0, 7.0, 100.0, &opts).unwrap_or_else(|e| panic!("{e}"));
    assert!(none.altitude_deg.iter().all(|&a| a == -90.0) && none.distance_m.iter().all(Option::is_none));
    for bad in [
        TerrainOptions { radius_m: 0.0, ..opts },
        TerrainOptions { radius_m: f64::NAN, ..opts },
        TerrainOptions { step_deg: 0.0, ..opts },
        TerrainOptions { step_deg: 90.0, ..opts },
        TerrainOptions { refraction_k: 1.0, ..opts },
        TerrainOptions { along_step_pixels: 0.0, ..opts },
    ] {
        let e = terrain_horizon(&dem, LAT0, LON0, 400.0, &bad).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("is not allowed"), "{bad:?}: {e}");
    }
    assert!(terrain_horizon(&dem, 90.0, 0.0, 0.0, &opts).is_err());
    assert!(terrain_horizon(&dem, LAT0, LON0, f64::INFINITY, &opts).is_err());
}

#[test]
fn utm_raster_gives_the_same_cone() {
    // The cone on a 30-m UTM zone 32 grid (heights from the formula at each pixel centre's
    // latitude/longitude, not rounded): the rays toward it must see what the exact script saw
    // over the 3″ tiles, to the grids' interpolation error (the 3″ grid cuts the apex, which
    // lies between its nodes, by up to ~10 m: 0.03° at 15 km).
    use scene::dem::utm::{forward, inverse, UtmZone};
    use scene::dem::{Crs, Raster, Samples};
    let zone = UtmZone { zone: 32, north: true };
    let (e0, n0) = forward(zone, LAT0, LON0);
    let (w, h, px) = (1001usize, 1201usize, 30.0);
    let (x0, y0) = (e0 - 10_000.0, n0 + 26_000.0);
    let mut samples = Vec::with_capacity(w * h);
    for r in 0..h {
        for c in 0..w {
            let (lat, lon) = inverse(zone, x0 + c as f64 * px, y0 - r as f64 * px);
            samples.push(formula("cone", lat, lon) as f32);
        }
    }
    let raster = Raster::new("cone-utm".into(), w, h, Crs::Utm(zone), [x0, y0], [px, -px], Samples::F32(samples))
        .unwrap_or_else(|e| panic!("{e}"));
    let dem = Dem::from_rasters(vec![raster]).unwrap_or_else(|e| panic!("{e}"));
    assert!((ground_elevation(&dem, LAT0, LON0).unwrap_or(f64::NAN) - 200.0).abs() < 1e-3);
    let opts = TerrainOptions { radius_m: 25_000.0, ..TerrainOptions::default() };
    let line = terrain_horizon(&dem, LAT0, LON0, eye("cone"), &opts).unwrap_or_else(|e| panic!("{e}"));
    let mut n = 0;
    for (_, az, alt, dist) in reference().iter().filter(|r| r.0 == "cone" && r.2 > 1.0) {
        let k = (az / 0.05).round() as usize % 7200;
        let (got, d) = (line.altitude_deg[k], line.distance_m[k].unwrap_or(f64::NAN));
        assert!((got - alt).abs() < 0.03, "az {az}: {got:.5}° vs exact {alt:.5}°");
        assert!((d - dist).abs() < 300.0, "az {az}: {d:.0} m vs exact {dist:.0} m");
        n += 1;
    }
    assert!(n >= 5, "{n}");
}
