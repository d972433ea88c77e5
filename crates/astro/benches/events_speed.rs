//! A year of events at one place, and PyEphem's time for the same events in the same run.
//!
//! `cargo bench -p scenery3d-astro --bench events_speed`
//!
//! Goseck (51.198° N, 11.865° E, 160 m), 2026-01-01 … 2027-01-01 UT: the Sun's and the Moon's
//! rises, sets and upper transits, civil, nautical and astronomical dawn and dusk, and the
//! equinoxes and solstices, what `scenery3d events --kinds rise,set,transit,twilight,season`
//! lists (about 3 180 events), on one core, median of 9 runs; then sunrises and sunsets alone
//! (`--kinds rise,set --body sun`), and the default set with the lunar standstills. Each run starts
//! with empty per-thread caches (a fresh thread), as a new `scenery3d events` process does.
//! PyEphem does the same set through
//! `tools/astro-reference/photometry_events/bench_events_pyephem.py` with the Python in
//! `$PYEPHEM_PYTHON` (default `python3`); if it is not available that is said and skipped.

use astro::ephem::Body;
use astro::events::{lunar_standstills, rise_set, rise_set_transit, seasons, twilights, EventOptions};
use astro::topocentric::Observer;
use std::time::Instant;

/// The median time (s) of 9 runs of `f` (each on a fresh thread), and its result's length.
fn median_s(f: fn(&Observer) -> usize, obs: &Observer) -> (f64, usize) {
    let mut runs = Vec::new();
    let mut n = 0;
    for _ in 0..9 {
        let o = *obs;
        let (dt, count) = std::thread::spawn(move || {
            let t = Instant::now();
            let count = f(&o);
            (t.elapsed().as_secs_f64(), count)
        })
        .join()
        .unwrap_or((f64::NAN, 0));
        runs.push(dt);
        n = count;
    }
    runs.sort_by(|a, b| a.total_cmp(b));
    (runs[4], n)
}

const FROM: f64 = 2_461_041.5; // 2026-01-01T00:00 UT
const TO: f64 = 2_461_406.5; // 2027-01-01T00:00 UT

fn pyephem_set(obs: &Observer) -> usize {
    let opts = EventOptions::default();
    let mut n = 0;
    for b in [Body::Sun, Body::Moon] {
        n += rise_set_transit(b, obs, FROM, TO, &opts).len();
    }
    n + twilights(obs, FROM, TO, &opts).len() + seasons(obs, FROM, TO, &opts).len()
}

fn sunrises(obs: &Observer) -> usize {
    rise_set(Body::Sun, obs, FROM, TO, &EventOptions::default()).len()
}

fn with_standstills(obs: &Observer) -> usize {
    pyephem_set(obs) + lunar_standstills(obs, FROM, TO, &EventOptions::default()).len()
}

fn main() {
    let obs = Observer::from_degrees(51.198, 11.865, 160.0).unwrap_or_else(|e| panic!("{e}"));
    let (t_set, n_set) = median_s(pyephem_set, &obs);
    println!("scenery3d events (sun+moon rise/set/transit, twilights, seasons): {n_set} in {t_set:.4} s (median of 9)");
    let (t_sun, n_sun) = median_s(sunrises, &obs);
    println!("scenery3d sunrises and sunsets only: {n_sun} in {t_sun:.4} s");
    let (t_all, n_all) = median_s(with_standstills, &obs);
    println!("scenery3d default set (with lunar standstills): {n_all} in {t_all:.4} s");
    let py = std::env::var("PYEPHEM_PYTHON").unwrap_or_else(|_| "python3".into());
    let script =
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../tools/astro-reference/photometry_events/bench_events_pyephem.py");
    match std::process::Command::new(&py).arg(script).output() {
        Ok(out) if out.status.success() => {
            let s = String::from_utf8_lossy(&out.stdout);
            print!("{s}");
            let secs = s
                .lines()
                .find(|l| l.starts_with("pyephem_events_seconds"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|w| w.parse::<f64>().ok());
            if let Some(p) = secs {
                println!("ratio PyEphem / scenery3d for the same set: {:.1}x faster", p / t_set);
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
