//! BVH build time and rays per second: shadow rays (`occluded`, any hit) on one core and on
//! all cores (rayon), and closest-hit rays (`intersect`), for (a) the built-in Goseck scene
//! with rays from random ground points toward a low Sun and (b) a generated field of about a
//! million triangles (random boxes on a ground grid).
//!
//! `cargo bench -p scenery3d-scene --bench rays [-- --rounds 5 --rays 1000000 --tris 1000000]`
//!
//! Every figure is the median of `--rounds` runs; each build is timed as a single run.

use glam::Vec3;
use rayon::prelude::*;
use scene::bvh::Bvh;
use std::time::Instant;

/// xorshift64*, uniform in [0, 1).
struct Rng(u64);

impl Rng {
    fn f(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range(&mut self, a: f32, b: f32) -> f32 {
        a + (b - a) * self.f()
    }
    fn dir(&mut self) -> Vec3 {
        loop {
            let v = Vec3::new(self.range(-1.0, 1.0), self.range(-1.0, 1.0), self.range(-1.0, 1.0));
            if v.length_squared() > 0.01 && v.length_squared() <= 1.0 {
                return v.normalize();
            }
        }
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// Unit direction toward a body at true azimuth `az` and altitude `alt` (degrees; world frame
/// x = East, y = North, z = Up).
fn toward(az: f32, alt: f32) -> Vec3 {
    let (az, alt) = (az.to_radians(), alt.to_radians());
    Vec3::new(az.sin() * alt.cos(), az.cos() * alt.cos(), alt.sin())
}

/// A ground grid of `side`² cells over ±`half` m and random boxes (10 triangles each, no
/// bottom) up to `tris` triangles in all.
fn field(tris: usize, half: f32, side: u32, g: &mut Rng) -> (Vec<[f32; 3]>, Vec<u32>) {
    let (mut pos, mut idx) = (Vec::new(), Vec::new());
    let h = |x: f32, y: f32| 0.5 * (x * 0.03).sin() * (y * 0.02).cos();
    for j in 0..=side {
        for i in 0..=side {
            let (x, y) = (-half + 2.0 * half * i as f32 / side as f32, -half + 2.0 * half * j as f32 / side as f32);
            pos.push([x, y, h(x, y)]);
        }
    }
    for j in 0..side {
        for i in 0..side {
            let a = j * (side + 1) + i;
            idx.extend_from_slice(&[a, a + 1, a + side + 2, a, a + side + 2, a + side + 1]);
        }
    }
    while idx.len() / 3 + 10 <= tris {
        let c = Vec3::new(g.range(-half, half), g.range(-half, half), 0.0);
        let (w, d, top) = (g.range(0.2, 2.0), g.range(0.2, 2.0), g.range(0.5, 8.0));
        let (s, co) = g.range(0.0, std::f32::consts::PI).sin_cos();
        let base = pos.len() as u32;
        for z in [h(c.x, c.y) - 0.2, top] {
            for (dx, dy) in [(-w, -d), (w, -d), (w, d), (-w, d)] {
                pos.push([c.x + 0.5 * (dx * co - dy * s), c.y + 0.5 * (dx * s + dy * co), z]);
            }
        }
        for k in 0..4u32 {
            let (a, b) = (base + k, base + (k + 1) % 4);
            idx.extend_from_slice(&[a, b, b + 4, a, b + 4, a + 4]);
        }
        idx.extend_from_slice(&[base + 4, base + 5, base + 6, base + 4, base + 6, base + 7]);
    }
    (pos, idx)
}

struct Rays {
    origins: Vec<Vec3>,
    dirs: Vec<Vec3>,
}

fn report(name: &str, pos: &[[f32; 3]], idx: &[u32], shadow: &Rays, closest: &Rays, rounds: usize) {
    let mut builds = Vec::new();
    let mut bvh = Bvh::default();
    for _ in 0..rounds {
        let t = Instant::now();
        bvh = Bvh::build(pos, idx);
        builds.push(t.elapsed().as_secs_f64());
    }
    let first = builds[0];
    println!(
        "{name}: {} triangles, {} nodes, depth {}, {:.1} MiB; build {:.1} ms (median of {rounds}; first {:.1} ms)",
        bvh.triangle_count(),
        bvh.node_count(),
        bvh.depth(),
        bvh.memory_bytes() as f64 / (1 << 20) as f64,
        median(builds) * 1e3,
        first * 1e3
    );
    let n = shadow.origins.len();
    let (mut single, mut multi, mut near, mut coherent) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut blocked, mut hits) = (0, 0);
    // The same shadow rays in Z order of their origins (as for a grid of points).
    let b = bvh.bounds();
    let key = |p: Vec3| {
        let q =
            |c: f32, k: usize| (((c - b.min[k]) / (b.max[k] - b.min[k]).max(1e-6)).clamp(0.0, 1.0) * 65535.0) as u32;
        let spread = |mut v: u32| {
            v = (v | (v << 8)) & 0x00FF_00FF;
            v = (v | (v << 4)) & 0x0F0F_0F0F;
            v = (v | (v << 2)) & 0x3333_3333;
            (v | (v << 1)) & 0x5555_5555
        };
        spread(q(p.x, 0)) | (spread(q(p.y, 1)) << 1)
    };
    let mut sorted: Vec<(Vec3, Vec3)> = shadow.origins.iter().copied().zip(shadow.dirs.iter().copied()).collect();
    sorted.sort_by_key(|(o, _)| key(*o));
    let occ = |i: usize| bvh.occluded(shadow.origins[i], shadow.dirs[i], 0.0, f32::INFINITY);
    for _ in 0..rounds {
        let t = Instant::now();
        blocked = (0..n).filter(|&i| occ(i)).count();
        single.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let b2 = (0..n).into_par_iter().filter(|&i| occ(i)).count();
        multi.push(t.elapsed().as_secs_f64());
        assert_eq!(b2, blocked);
        let t = Instant::now();
        let b3 = sorted.iter().filter(|(o, d)| bvh.occluded(*o, *d, 0.0, f32::INFINITY)).count();
        coherent.push(t.elapsed().as_secs_f64());
        assert_eq!(b3, blocked);
        let t = Instant::now();
        hits = (0..closest.origins.len())
            .filter(|&i| bvh.intersect(closest.origins[i], closest.dirs[i], 0.0, f32::INFINITY).is_some())
            .count();
        near.push(t.elapsed().as_secs_f64());
    }
    let m = |v: Vec<f64>, n: usize| n as f64 / median(v) / 1e6;
    println!(
        "  shadow rays ({:.1} % blocked), random order: {:.2} M/s on one thread, {:.2} M/s on {} threads; \
         in Z order: {:.2} M/s on one thread",
        100.0 * blocked as f64 / n as f64,
        m(single, n),
        m(multi, n),
        rayon::current_num_threads(),
        m(coherent, n),
    );
    println!(
        "  closest-hit rays in random directions ({:.1} % hit): {:.2} M/s on one thread",
        100.0 * hits as f64 / closest.origins.len() as f64,
        m(near, closest.origins.len()),
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let get = |flag: &str, def: u64| {
        args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).and_then(|v| v.parse().ok()).unwrap_or(def)
    };
    let rounds = get("--rounds", 5).max(1) as usize;
    let n = get("--rays", 1_000_000).max(1) as usize;
    let tris = get("--tris", 1_000_000) as usize;
    let mut g = Rng(0x2545_F491_4F6C_DD1D);
    println!("{rounds} rounds, {n} rays, {} threads", rayon::current_num_threads());

    // (a) Goseck: ground points inside the ditch's outer edge, the Sun at 5° toward the SE
    // gate; closest-hit rays from eye height in all directions.
    let src = scene::discover::resolve_scene_arg(None).unwrap_or_else(|e| panic!("{e}"));
    let s = scene::load_scene(src, &scene::LoadOptions { skip_textures: true, ..Default::default() })
        .unwrap_or_else(|e| panic!("{e}"));
    let pos: Vec<[f32; 3]> = s.mesh.vertices.iter().map(|v| v.position).collect();
    let sun = toward(129.4, 5.0);
    let ground = |g: &mut Rng, r: f32, above: f32| {
        let (x, y) = (g.range(-r, r), g.range(-r, r));
        Vec3::new(x, y, s.heightmap.height(x, y) + above)
    };
    let shadow = Rays { origins: (0..n).map(|_| ground(&mut g, 45.0, 0.002)).collect(), dirs: vec![sun; n] };
    let closest =
        Rays { origins: (0..n).map(|_| ground(&mut g, 45.0, 1.6)).collect(), dirs: (0..n).map(|_| g.dir()).collect() };
    report("goseck", &pos, &s.mesh.indices, &shadow, &closest, rounds);

    // (b) The generated field: ground points, the Sun at 10°; closest-hit rays as above.
    let half = 300.0;
    let (pos, idx) = field(tris, half, 200, &mut g);
    let sun = toward(200.0, 10.0);
    let ground = |g: &mut Rng, above: f32| {
        let (x, y) = (g.range(-half, half) * 0.9, g.range(-half, half) * 0.9);
        Vec3::new(x, y, 0.5 * (x * 0.03).sin() * (y * 0.02).cos() + above)
    };
    let shadow = Rays { origins: (0..n).map(|_| ground(&mut g, 0.01)).collect(), dirs: vec![sun; n] };
    let closest =
        Rays { origins: (0..n).map(|_| ground(&mut g, 1.6)).collect(), dirs: (0..n).map(|_| g.dir()).collect() };
    report("field", &pos, &idx, &shadow, &closest, rounds);
}
