//! Apparent topocentric azimuth/altitude per second on one core, for the Sun, the Moon and
//! Jupiter, and PyEphem's figure (Sun, Moon) on the same machine in the same run.
//!
//! `cargo bench -p scenery3d-astro --bench sky_speed`
//!
//! 20 000 distinct instants spread over a year (one computation each: ΔT, TT, orientation from
//! the quarter-day cache, the series, light time, aberration, precession–nutation, the observer,
//! refraction), median of 5 runs. PyEphem is run through
//! `tools/astro-reference/photometry_events/bench_pyephem.py` with the Python in
//! `$PYEPHEM_PYTHON` (default `python3`); if it is not available that is said and skipped.

use astro::ephem::{Body, Epoch};
use astro::sky::topocentric;
use astro::topocentric::{Atmosphere, Observer};
use std::time::Instant;

fn rate(body: Body, obs: &Observer, jds: &[f64]) -> f64 {
    let atm = Atmosphere::default();
    let dt = astro::delta_t::DeltaTModel::Smh2016;
    let mut runs = Vec::new();
    let mut sink = 0.0;
    for _ in 0..5 {
        let t = Instant::now();
        for &jd_ut in jds {
            let tt = jd_ut + dt.at_ut(jd_ut).seconds / 86_400.0;
            let e = Epoch::at(tt);
            let (_, az, alt, _) = topocentric(body, &e, obs, jd_ut);
            sink += az + alt + atm.refraction_from_true(alt);
        }
        runs.push(jds.len() as f64 / t.elapsed().as_secs_f64());
    }
    runs.sort_by(|a, b| a.total_cmp(b));
    assert!(sink.is_finite());
    runs[2]
}

fn main() {
    let obs = Observer::from_degrees(51.198, 11.865, 160.0).unwrap_or_else(|e| panic!("{e}"));
    let n = 20_000;
    let jds: Vec<f64> =
        (0..n).map(|i| 2_461_041.5 + i as f64 * 365.25 / n as f64 + 0.000_123 * (i % 7) as f64).collect();
    // One pass to fill the orientation cache, as a long computation would.
    let _ = rate(Body::Sun, &obs, &jds[..1000]);
    let sun = rate(Body::Sun, &obs, &jds);
    let moon = rate(Body::Moon, &obs, &jds);
    println!("scenery3d sun:  {sun:.0}/s (one core, median of 5 × {n})");
    println!("scenery3d moon: {moon:.0}/s");
    // A planet: VSOP87B of the planet and light time, plus the DE406 correction (vsop_correction).
    let jupiter = rate(Body::Jupiter, &obs, &jds);
    println!("scenery3d jupiter: {jupiter:.0}/s");
    let py = std::env::var("PYEPHEM_PYTHON").unwrap_or_else(|_| "python3".into());
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tools/astro-reference/photometry_events/bench_pyephem.py");
    match std::process::Command::new(&py).arg(script).output() {
        Ok(out) if out.status.success() => {
            let s = String::from_utf8_lossy(&out.stdout);
            print!("{s}");
            let get = |name: &str| {
                s.lines()
                    .find(|l| l.contains(name))
                    .and_then(|l| l.split_whitespace().find_map(|w| w.trim_end_matches("/s").parse::<f64>().ok()))
            };
            if let (Some(ps), Some(pm)) = (get("pyephem sun"), get("pyephem moon")) {
                println!("ratio scenery3d / PyEphem: sun {:.2}x, moon {:.2}x", sun / ps, moon / pm);
            }
        }
        Ok(out) => println!(
            "PyEphem benchmark failed ({}): {}",
            py,
            String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or("")
        ),
        Err(e) => println!("PyEphem benchmark not run ({py}: {e}); set PYEPHEM_PYTHON to a Python with `ephem`"),
    }
}
