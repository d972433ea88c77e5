//! The BVH against a brute-force loop over all triangles (an independent double-precision
//! Möller–Trumbore written here), on a random triangle soup and on the built-in Goseck scene;
//! hand-computed geometry; bad input.

use glam::{DVec3, Vec3};
use scene::bvh::Bvh;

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

/// Möller & Trumbore 1997 in f64, both faces: `(t, smallest barycentric)` of the hit.
fn moller_trumbore(o: DVec3, d: DVec3, p: [DVec3; 3]) -> Option<(f64, f64)> {
    let e1 = p[1] - p[0];
    let e2 = p[2] - p[0];
    let pv = d.cross(e2);
    let det = e1.dot(pv);
    if det.abs() < 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let tv = o - p[0];
    let u = tv.dot(pv) * inv;
    let qv = tv.cross(e1);
    let v = d.dot(qv) * inv;
    if u < 0.0 || v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some((e2.dot(qv) * inv, u.min(v).min(1.0 - u - v)))
}

/// The closest hit with t_min < t < t_max over all triangles: `(t, smallest barycentric)`.
fn brute_force(pos: &[[f32; 3]], idx: &[u32], o: Vec3, d: Vec3, t_min: f32, t_max: f32) -> Option<(f64, f64)> {
    let (o, d) = (o.as_dvec3(), d.as_dvec3());
    let mut best: Option<(f64, f64)> = None;
    for t in idx.chunks_exact(3) {
        let p = [0, 1, 2].map(|k| Vec3::from(pos[t[k] as usize]).as_dvec3());
        if let Some((th, b)) = moller_trumbore(o, d, p) {
            if th > t_min as f64 && th < t_max as f64 && best.is_none_or(|(bt, _)| th < bt) {
                best = Some((th, b));
            }
        }
    }
    best
}

/// Casts the rays through both; returns the number of hit/miss disagreements that are
/// explained by a grazing hit (within 1e-5 of an edge, where f32 and f64 may round apart).
fn compare(pos: &[[f32; 3]], idx: &[u32], rays: &[(Vec3, Vec3, f32, f32)]) -> (usize, usize) {
    let bvh = Bvh::build(pos, idx);
    let (mut grazing, mut hits) = (0, 0);
    for (k, &(o, d, t0, t1)) in rays.iter().enumerate() {
        let r = brute_force(pos, idx, o, d, t0, t1);
        let h = bvh.intersect(o, d, t0, t1);
        let occ = bvh.occluded(o, d, t0, t1);
        let all = bvh.occluded_by(o, d, t0, t1, |_, _, _| true);
        let none = bvh.occluded_by(o, d, t0, t1, |_, _, _| false);
        assert!(!none, "ray {k}: nothing accepted yet occluded");
        assert_eq!(occ, h.is_some(), "ray {k}: occluded and intersect disagree");
        assert_eq!(all, occ, "ray {k}");
        match (r, h) {
            (Some((rt, _)), Some(h)) => {
                hits += 1;
                assert!(((h.t as f64 - rt) / rt.max(1e-3)).abs() < 1e-4, "ray {k}: t {} vs reference {rt}", h.t);
                // The reported triangle and barycentrics give the hit point.
                let tri = &idx[3 * h.triangle as usize..];
                let [a, b, c] = [0, 1, 2].map(|i| Vec3::from(pos[tri[i] as usize]));
                let p = a * (1.0 - h.u - h.v) + b * h.u + c * h.v;
                let q = o + d * h.t;
                assert!((p - q).length() < 1e-3 * (1.0 + q.length()), "ray {k}: point {p} vs {q}");
            }
            (None, None) => {}
            (Some((_, bary)), None) => {
                assert!(bary < 1e-5, "ray {k}: reference hits (min barycentric {bary}), BVH misses");
                grazing += 1;
            }
            (None, Some(h)) => {
                let bary = h.u.min(h.v).min(1.0 - h.u - h.v);
                assert!(bary < 1e-5, "ray {k}: BVH hits {h:?}, reference misses");
                grazing += 1;
            }
        }
    }
    (grazing, hits)
}

#[test]
fn random_soup_matches_brute_force() {
    let mut g = Rng(0x9E37_79B9_7F4A_7C15);
    let mut pos = Vec::new();
    for _ in 0..3000 {
        let c = Vec3::new(g.range(-50.0, 50.0), g.range(-50.0, 50.0), g.range(0.0, 20.0));
        let s = g.range(0.5, 6.0);
        for _ in 0..3 {
            pos.push((c + g.dir() * s).to_array());
        }
    }
    let idx: Vec<u32> = (0..pos.len() as u32).collect();
    let mut rays = Vec::new();
    for k in 0..4000 {
        let o = Vec3::new(g.range(-60.0, 60.0), g.range(-60.0, 60.0), g.range(-5.0, 25.0));
        // Unit and non-unit directions, open and bounded intervals.
        let d = g.dir() * if k % 3 == 0 { g.range(0.1, 10.0) } else { 1.0 };
        let t1 = if k % 2 == 0 { f32::INFINITY } else { g.range(1.0, 80.0) };
        rays.push((o, d, if k % 5 == 0 { g.range(0.0, 5.0) } else { 0.0 }, t1));
    }
    let (grazing, hits) = compare(&pos, &idx, &rays);
    assert!(grazing <= 2, "{grazing} grazing disagreements");
    assert!(hits > 1000, "only {hits} hits: the test would not test much");
}

#[test]
fn goseck_scene_matches_brute_force() {
    let src = scene::discover::resolve_scene_arg(None).unwrap_or_else(|e| panic!("{e}"));
    let s = scene::load_scene(src, &scene::LoadOptions { skip_textures: true, ..Default::default() })
        .unwrap_or_else(|e| panic!("{e}"));
    let pos: Vec<[f32; 3]> = s.mesh.vertices.iter().map(|v| v.position).collect();
    let b = s.mesh.bounds;
    let mut g = Rng(42);
    let mut rays = Vec::new();
    for k in 0..3000 {
        // From near the ground inside the scene: low sun-like rays, and all directions.
        let o = Vec3::new(
            g.range(b.min[0], b.max[0]) * 0.6,
            g.range(b.min[1], b.max[1]) * 0.6,
            s.heightmap.height(0.0, 0.0) + g.range(-0.5, 3.0),
        );
        let d = if k % 2 == 0 {
            let (az, alt) = (g.range(0.0, std::f32::consts::TAU), g.range(0.0, 0.3));
            Vec3::new(az.sin() * alt.cos(), az.cos() * alt.cos(), alt.sin())
        } else {
            g.dir()
        };
        rays.push((o, d, 0.0, f32::INFINITY));
    }
    let (grazing, hits) = compare(&pos, &s.mesh.indices, &rays);
    assert!(grazing <= 3, "{grazing} grazing disagreements");
    assert!(hits > 500, "only {hits} hits");
    let bvh = Bvh::from_mesh(&s.mesh);
    assert_eq!(bvh.triangle_count(), s.mesh.triangle_count());
    assert_eq!(bvh.bounds(), s.mesh.bounds);
}

/// A 1 m square at z = 1 centred above the origin.
fn square() -> Bvh {
    let p = [[-0.5, -0.5, 1.0], [0.5, -0.5, 1.0], [0.5, 0.5, 1.0], [-0.5, 0.5, 1.0]];
    Bvh::build(&p, &[0, 1, 2, 0, 2, 3])
}

#[test]
fn square_blocks_what_it_covers() {
    let b = square();
    let up = Vec3::Z;
    assert!(b.occluded(Vec3::new(0.2, 0.3, 0.0), up, 0.0, f32::INFINITY));
    assert!(!b.occluded(Vec3::new(2.0, 0.0, 0.0), up, 0.0, f32::INFINITY));
    // The segment ends before the square (t is in metres for a unit direction).
    assert!(!b.occluded(Vec3::new(0.2, 0.3, 0.0), up, 0.0, 0.99));
    assert!(b.occluded(Vec3::new(0.2, 0.3, 0.0), up, 0.0, 1.01));
    // ... or starts after it.
    assert!(!b.occluded(Vec3::new(0.2, 0.3, 0.0), up, 1.01, 5.0));
    // From above (back face) too; t scales with the direction's length.
    let h = b.intersect(Vec3::new(0.2, 0.3, 3.0), Vec3::new(0.0, 0.0, -4.0), 0.0, f32::INFINITY).unwrap();
    assert!((h.t - 0.5).abs() < 1e-6, "{h:?}");
    // Through the shared diagonal and a corner: watertight, the ray hits.
    assert!(b.occluded(Vec3::new(0.1, 0.1, 0.0), up, 0.0, 2.0));
    assert!(b.occluded(Vec3::new(-0.5, -0.5, 0.0), up, 0.0, 2.0));
    // Parallel to the square in its plane: no hit, no NaN trouble.
    assert!(!b.occluded(Vec3::new(-2.0, 0.0, 1.0), Vec3::X, 0.0, f32::INFINITY));
}

/// Watertightness: a fine grid of triangles sharing edges; rays through its vertices and
/// along its edges all hit.
#[test]
fn no_leaks_through_shared_edges() {
    let n = 64u32;
    let mut pos = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            // An irregular surface so that edges are not axis-aligned in the ray's frame.
            let (x, y) = (i as f32 / n as f32 * 10.0, j as f32 / n as f32 * 10.0);
            pos.push([x, y, 1.0 + 0.3 * (x * 1.3).sin() * (y * 0.7).cos()]);
        }
    }
    let mut idx = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            idx.extend_from_slice(&[a, a + 1, a + n + 2, a, a + n + 2, a + n + 1]);
        }
    }
    let b = Bvh::build(&pos, &idx);
    let dirs = [Vec3::Z, Vec3::new(0.3, -0.2, 1.0), Vec3::new(-0.7, 0.1, 0.5)];
    let inner = |m: Vec3| m.x > 2.0 && m.x < 8.0 && m.y > 2.0 && m.y < 8.0;
    let mut targets: Vec<Vec3> = pos.iter().map(|p| Vec3::from(*p)).filter(|p| inner(*p)).collect();
    for t in idx.chunks_exact(3) {
        for (a, c) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            let m = (Vec3::from(pos[a as usize]) + Vec3::from(pos[c as usize])) * 0.5;
            if inner(m) {
                targets.push(m);
            }
        }
    }
    assert!(targets.len() > 10_000);
    let mut misses = 0;
    for m in &targets {
        for d in dirs {
            if !b.occluded(*m - d * 3.0, d, 0.0, 10.0) {
                misses += 1;
            }
        }
    }
    assert_eq!(misses, 0);
}

#[test]
fn bad_input_never_panics() {
    let nan = f32::NAN;
    // Empty.
    let e = Bvh::build(&[], &[]);
    assert!(e.is_empty() && e.bounds().is_empty());
    assert_eq!(e.intersect(Vec3::ZERO, Vec3::Z, 0.0, f32::INFINITY), None);
    assert!(!e.occluded(Vec3::ZERO, Vec3::Z, 0.0, f32::INFINITY));
    // Degenerate (repeated and collinear vertices), NaN and infinite vertices, indices past the
    // end, a trailing partial triangle: all left out, the one good triangle kept.
    let p = [
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 1.0],
        [0.0, 1.0, 1.0],
        [2.0, 0.0, 1.0],
        [nan, 0.0, 1.0],
        [f32::INFINITY, 0.0, 0.0],
    ];
    let idx = [0, 0, 1, 0, 1, 3, 0, 1, 4, 0, 5, 2, 0, 1, 99, 0, 1, 2, 0, 1];
    let b = Bvh::build(&p, &idx);
    assert_eq!(b.triangle_count(), 1);
    let h = b.intersect(Vec3::new(0.2, 0.2, 0.0), Vec3::Z, 0.0, f32::INFINITY).unwrap();
    assert_eq!(h.triangle, 5);
    // Bad rays: zero, NaN or infinite direction, NaN origin, NaN or empty intervals.
    let o = Vec3::new(0.2, 0.2, 0.0);
    for (o, d, t0, t1) in [
        (o, Vec3::ZERO, 0.0, f32::INFINITY),
        (o, Vec3::new(0.0, nan, 1.0), 0.0, f32::INFINITY),
        (o, Vec3::new(0.0, f32::INFINITY, 1.0), 0.0, f32::INFINITY),
        (Vec3::new(nan, 0.0, 0.0), Vec3::Z, 0.0, f32::INFINITY),
        (o, Vec3::Z, nan, f32::INFINITY),
        (o, Vec3::Z, 0.0, nan),
        (o, Vec3::Z, 2.0, 1.0),
    ] {
        assert_eq!(b.intersect(o, d, t0, t1), None);
        assert!(!b.occluded(o, d, t0, t1));
        assert!(!b.occluded_by(o, d, t0, t1, |_, _, _| true));
    }
    // Only degenerate triangles: an empty BVH.
    assert!(Bvh::build(&p, &[0, 1, 3, 4, 4, 4]).is_empty());
    // Filtering: leaving the good triangle out leaves nothing.
    assert!(Bvh::build_filtered(&p, &idx, |t| t != 5).is_empty());
}
