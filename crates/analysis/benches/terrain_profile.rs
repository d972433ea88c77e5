//! Speed of the terrain horizon: a full profile (7200 azimuths, 150 km, k = 0.13) from four
//! synthetic 1″ tiles (4 × 3601² ≈ 52 M samples, written to a temporary folder and read back
//! with `Dem::open`), beside the time of a plain sweep that reads every sample once (the cost
//! of touching the data), each the median of several rounds. Two landscapes: rolling hills
//! (the horizon is near and high, so rays stop early) and a plain with a single high sample
//! (only its blocks prune: the worst case). Wall times depend on what else runs on the machine;
//! the CPU time (all threads) divided by the thread count is the wall time on idle cores.
//!
//! `cargo bench -p scenery3d-analysis --bench terrain_profile [-- --rounds 5 --height 2]`

use analysis::terrain::{terrain_horizon_above_ground, TerrainOptions};
use rayon::prelude::*;
use scene::dem::Dem;
use std::time::Instant;

fn arg<T: std::str::FromStr>(name: &str, default: T) -> T {
    let args: Vec<String> = std::env::args().collect();
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// CPU time of this process so far (user + system, all threads), seconds, from
/// /proc/self/stat (Linux; 0 elsewhere). On a shared machine the wall time depends on the
/// load; CPU time / threads is what the wall time would be on idle cores.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command's closing parenthesis: state is field 3, utime 14, stime 15.
    let rest = stat.rsplit_once(')').map(|x| x.1).unwrap_or("");
    let f: Vec<f64> = rest.split_whitespace().map(|x| x.parse().unwrap_or(0.0)).collect();
    (f.get(11).copied().unwrap_or(0.0) + f.get(12).copied().unwrap_or(0.0)) / 100.0
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Hills and valleys: a few hundred metres of relief at wavelengths of 3–40 km.
fn height(lat: f64, lon: f64) -> f64 {
    let (x, y) = ((lon - 7.0) * 77_000.0, (lat - 46.0) * 111_000.0);
    600.0
        + 300.0 * (x / 6_000.0).sin() * (y / 9_000.0).cos()
        + 150.0 * ((x + y) / 2_500.0).sin()
        + 400.0 * ((x - 0.3 * y) / 40_000.0).cos()
}

/// A plain at 100–140 m with one 4000-m sample near the south-west corner: the DEM's highest
/// sample no longer prunes anything, so most rays run the full 150 km (the worst case).
fn plain(lat: f64, lon: f64) -> f64 {
    if (lat - 45.01).abs() < 1e-6 && (lon - 6.01).abs() < 1e-6 {
        return 4000.0;
    }
    120.0 + 20.0 * ((lon - 7.0) * 40.0).sin() * ((lat - 46.0) * 30.0).cos()
}

fn main() {
    let rounds: usize = arg("--rounds", 5usize).max(1);
    let eye: f64 = arg("--height", 1.7f64);
    run("rolling hills", height, rounds, eye);
    run("plain with one 4000-m peak", plain, rounds, eye);
}

fn run(name: &str, height: fn(f64, f64) -> f64, rounds: usize, eye: f64) {
    println!("== {name}");
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let t = Instant::now();
    let paths: Vec<_> = [(45, 6), (45, 7), (46, 6), (46, 7)]
        .par_iter()
        .map(|&(la, lo)| {
            let n = 3601usize;
            let mut bytes = Vec::with_capacity(2 * n * n);
            for r in 0..n {
                for c in 0..n {
                    let (lat, lon) = (f64::from(la) + 1.0 - r as f64 / 3600.0, f64::from(lo) + c as f64 / 3600.0);
                    let h = height((lat * 3600.0).round() / 3600.0, (lon * 3600.0).round() / 3600.0);
                    bytes.extend_from_slice(&(h.round() as i16).to_be_bytes());
                }
            }
            let p = dir.path().join(format!("N{la:02}E{lo:03}.hgt"));
            std::fs::write(&p, bytes).unwrap_or_else(|e| panic!("{e}"));
            p
        })
        .collect();
    println!("wrote four 1\" tiles in {:.2} s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    let dem = Dem::open(&paths).unwrap_or_else(|e| panic!("{e}"));
    println!(
        "opened {} samples in {:.2} s; {} threads",
        dem.sample_count(),
        t.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    );
    // The plain sweep: every sample read once (all cores), as bilinear lookups at pixel centres.
    let mut sweep = Vec::new();
    let mut check = 0.0;
    let cpu0 = cpu_seconds();
    for _ in 0..rounds {
        let t = Instant::now();
        check = dem
            .rasters()
            .par_iter()
            .map(|r| {
                (0..r.height)
                    .into_par_iter()
                    .map(|row| {
                        (0..r.width - 1).filter_map(|c| r.bilinear(c as f64, row as f64)).map(f64::from).sum::<f64>()
                    })
                    .sum::<f64>()
            })
            .sum::<f64>();
        sweep.push(t.elapsed().as_secs_f64());
    }
    let cpu = (cpu_seconds() - cpu0) / rounds as f64;
    println!(
        "plain sweep over all samples: {:.3} s median, CPU {cpu:.3} s a sweep (mean height {:.1} m)",
        median(sweep),
        check / dem.sample_count() as f64
    );
    for (label, lat, lon) in [("centre (46.0, 7.0)", 46.0, 7.0), ("off-centre (45.6, 6.4)", 45.6, 6.4)] {
        let opts = TerrainOptions::default();
        let mut times = Vec::new();
        let mut line = None;
        let cpu0 = cpu_seconds();
        for _ in 0..rounds {
            let t = Instant::now();
            line = Some(terrain_horizon_above_ground(&dem, lat, lon, eye, &opts).unwrap_or_else(|e| panic!("{e}")));
            times.push(t.elapsed().as_secs_f64());
        }
        let cpu = (cpu_seconds() - cpu0) / rounds as f64;
        let line = line.unwrap_or_else(|| panic!("no rounds"));
        let far = line.distance_m.iter().flatten().fold(0.0f64, |m, &d| m.max(d));
        println!(
            "profile from {label}, eye {eye} m: {:.3} s median of {rounds}, CPU {cpu:.3} s a profile \
             ({} azimuths, highest {:.2}°, farthest point {:.1} km)",
            median(times),
            line.len(),
            line.max_altitude(),
            far / 1e3
        );
    }
}
