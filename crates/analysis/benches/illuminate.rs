//! Speed of the light analysis on the built-in Goseck scene: rays per second of the BVH
//! (shadow rays from the centre toward random directions above the horizon, one core and all
//! cores), and the time of `lit_intervals` for 1, 10 and 100 years at a 60-s step for a target
//! 0.5 m above the centre (the Sun), each a single run (the first year also for the Moon).
//!
//! `cargo bench -p scenery3d-analysis --bench illuminate [-- --rounds 3 --rays 1000000 --years 1,10,100]`

use analysis::{lit_intervals, Geometry, IlluminateOptions, Target};
use astro::ephem::Body;
use astro::topocentric::Observer;
use glam::{DVec3, Vec3};
use rayon::prelude::*;
use std::time::Instant;

fn arg<T: std::str::FromStr>(name: &str, default: T) -> T {
    let args: Vec<String> = std::env::args().collect();
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    let rounds: usize = arg("--rounds", 3usize).max(1);
    let n_rays: usize = arg("--rays", 1_000_000usize);
    let years: String = arg("--years", "1,10,100".to_string());
    let src = scene::discover::resolve_scene_arg(None).unwrap_or_else(|e| panic!("{e}"));
    let sc = scene::load_scene(src, &scene::LoadOptions { skip_textures: true, ..Default::default() })
        .unwrap_or_else(|e| panic!("{e}"));
    let g = sc.viewpoints[0].grid_position;
    let ground = sc.info.grid_frame().grid_to_world(DVec3::new(g[0], g[1], g[2]));
    let loc = sc.info.location.clone().unwrap_or_else(|| panic!("no location"));
    let obs = Observer::from_degrees(loc.lat_deg, loc.lon_deg, 160.0).unwrap_or_else(|e| panic!("{e}"));
    let t = Instant::now();
    let geom = Geometry::from_scene(&sc, 0.0);
    println!(
        "Goseck: {} casting triangles, occluder built in {:.1} ms",
        geom.occluder().bvh().triangle_count(),
        t.elapsed().as_secs_f64() * 1e3
    );
    let target = Target { world: ground + DVec3::Z * 0.5, normal: None };
    // Rays: from the target toward directions above the horizon, altitude 0–30° (where the
    // Sun's rays meet the palisade and the bank).
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    let mut rnd = || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40) as f32 / (1u64 << 24) as f32
    };
    let dirs: Vec<Vec3> = (0..n_rays)
        .map(|_| {
            let (az, alt) = (rnd() * std::f32::consts::TAU, (rnd() * 30.0).to_radians());
            Vec3::new(az.sin() * alt.cos(), az.cos() * alt.cos(), alt.sin())
        })
        .collect();
    let o = target.world.as_vec3();
    let (mut single, mut multi) = (Vec::new(), Vec::new());
    let mut blocked = 0;
    for _ in 0..rounds {
        let t = Instant::now();
        blocked = dirs.iter().filter(|d| geom.blocked(o, **d)).count();
        single.push(n_rays as f64 / t.elapsed().as_secs_f64());
        let t = Instant::now();
        let b2 = dirs.par_iter().filter(|d| geom.blocked(o, **d)).count();
        multi.push(n_rays as f64 / t.elapsed().as_secs_f64());
        assert_eq!(blocked, b2);
    }
    println!(
        "shadow rays: {:.2} M/s on one core, {:.2} M/s on {} threads (median of {rounds}; {:.0} % blocked)",
        median(single) / 1e6,
        median(multi) / 1e6,
        rayon::current_num_threads(),
        100.0 * blocked as f64 / n_rays as f64
    );
    let from = 2_451_545.0 - 6899.0 * 365.25; // −4899
    for (body, list) in [(Body::Sun, years.as_str()), (Body::Moon, "1")] {
        for y in list.split(',').filter_map(|y| y.trim().parse::<f64>().ok()) {
            let opts = IlluminateOptions { body, step_s: 60.0, ..Default::default() };
            let t = Instant::now();
            let r = lit_intervals(&geom, &obs, &target, from, from + y * 365.25, &opts, None)
                .unwrap_or_else(|e| panic!("{e}"));
            let dt = t.elapsed().as_secs_f64();
            println!(
                "{}: {y} years at 60 s: {dt:.2} s ({} intervals, {:.1} M instants, {:.2} M instants/s)",
                body.name(),
                r.intervals.len(),
                r.samples as f64 / 1e6,
                r.samples as f64 / dt / 1e6
            );
        }
    }
}
