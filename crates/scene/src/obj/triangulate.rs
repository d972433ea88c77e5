//! Polygon triangulation for OBJ faces: quads split on the right diagonal, convex polygons as a
//! fan, concave ones by ear clipping in the plane of their Newell normal.
//!
//! Cost: a convex polygon of n corners is recognised and fanned in O(n) (one pass over its
//! turning angles). Ear clipping after Eberly, "Triangulation by Ear Clipping" (Geometric
//! Tools, 2002): a vertex is an ear when it is convex and no reflex vertex lies inside its
//! triangle; only the reflex vertices are tested, so a polygon with r reflex corners costs
//! O(n · r). That work is bounded by [`EAR_CLIP_WORK`] steps: past it (a huge, very concave
//! face), the rest of the polygon is finished as a fan, so a face can never stall a load. A
//! polygon with no ear (self-intersecting or degenerate) is finished as a fan as well, so every
//! n-gon gives exactly n − 2 triangles.

/// Most elementary steps (ear tests against one reflex vertex, or moves to the next corner)
/// ear clipping may spend on one polygon before the rest is fanned: about a tenth of a second.
pub const EAR_CLIP_WORK: u64 = 50_000_000;

/// Newell's normal of a polygon (Sutherland, Sproull & Schumacker 1974): its length is twice
/// the polygon's area, so summing it into vertex normals weights faces by area.
pub fn newell_normal(p: &[[f32; 3]]) -> [f32; 3] {
    let mut n = [0.0f64; 3];
    for i in 0..p.len() {
        let a = p[i];
        let b = p[(i + 1) % p.len()];
        n[0] += (a[1] as f64 - b[1] as f64) * (a[2] as f64 + b[2] as f64);
        n[1] += (a[2] as f64 - b[2] as f64) * (a[0] as f64 + b[0] as f64);
        n[2] += (a[0] as f64 - b[0] as f64) * (a[1] as f64 + b[1] as f64);
    }
    [n[0] as f32, n[1] as f32, n[2] as f32]
}

fn cross2(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Triangulates the polygon `p` (corners in order) into `out` as triples of corner numbers
/// (0-based into `p`), keeping the polygon's winding. Always appends `p.len() − 2` triangles.
pub fn triangulate(p: &[[f32; 3]], normal: [f32; 3], out: &mut Vec<[u32; 3]>) {
    let n = p.len();
    match n {
        0..=2 => {}
        3 => out.push([0, 1, 2]),
        4 => {
            // Split on the diagonal that keeps both triangles facing the polygon's way: for a
            // concave quad that is the diagonal through the reflex corner.
            let d = |a: usize, b: usize, c: usize| {
                let u = sub(p[b], p[a]);
                let v = sub(p[c], p[a]);
                dot(cross(u, v), normal)
            };
            if d(0, 1, 2) > 0.0 && d(0, 2, 3) > 0.0 || !(d(1, 2, 3) > 0.0 && d(1, 3, 0) > 0.0) {
                out.push([0, 1, 2]);
                out.push([0, 2, 3]);
            } else {
                out.push([1, 2, 3]);
                out.push([1, 3, 0]);
            }
        }
        _ => {
            let q = project(p, normal);
            if convex_2d(&q) {
                out.extend((1..n as u32 - 1).map(|i| [0, i, i + 1]));
            } else {
                ear_clip(&q, out);
            }
        }
    }
}

/// True when the polygon `p` (n ≥ 3 corners) is convex and simple in the plane of `normal`
/// (turning left, or straight on, at every corner, and once around in all): then the fan
/// (0, i, i + 1) triangulates it. O(n).
pub fn is_convex(p: &[[f32; 3]], normal: [f32; 3]) -> bool {
    p.len() >= 3 && convex_2d(&project(p, normal))
}

/// The corners projected onto the plane that drops the normal's largest component, counter-
/// clockwise as seen from the normal's side.
fn project(p: &[[f32; 3]], normal: [f32; 3]) -> Vec<[f64; 2]> {
    let a = [normal[0].abs(), normal[1].abs(), normal[2].abs()];
    let (u, v, sign) = if a[2] >= a[0] && a[2] >= a[1] {
        (0, 1, normal[2])
    } else if a[0] >= a[1] {
        (1, 2, normal[0])
    } else {
        (2, 0, normal[1])
    };
    let flip = sign < 0.0;
    p.iter().map(|c| if flip { [c[v] as f64, c[u] as f64] } else { [c[u] as f64, c[v] as f64] }).collect()
}

/// Convex and simple: no right turn between consecutive (non-zero) edges, and the turning
/// angles sum to one full turn (a pentagram turns left everywhere but twice around).
fn convex_2d(q: &[[f64; 2]]) -> bool {
    let n = q.len();
    let edge = |i: usize| {
        let (a, b) = (q[i], q[(i + 1) % n]);
        [b[0] - a[0], b[1] - a[1]]
    };
    let Some(first) = (0..n).find(|&i| edge(i) != [0.0, 0.0]) else { return false };
    let mut prev = edge(first);
    let mut total = 0.0f64;
    for k in 1..=n {
        let e = edge((first + k) % n);
        if e == [0.0, 0.0] {
            continue;
        }
        let cross = prev[0] * e[1] - prev[1] * e[0];
        let dot = prev[0] * e[0] + prev[1] * e[1];
        let turn = cross.atan2(dot);
        if turn < -1e-9 {
            return false;
        }
        total += turn;
        prev = e;
    }
    (total - std::f64::consts::TAU).abs() < 1e-6
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f64; 3] {
    [a[0] as f64 - b[0] as f64, a[1] as f64 - b[1] as f64, a[2] as f64 - b[2] as f64]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn dot(a: [f64; 3], b: [f32; 3]) -> f64 {
    a[0] * b[0] as f64 + a[1] * b[1] as f64 + a[2] * b[2] as f64
}

fn ear_clip(q: &[[f64; 2]], out: &mut Vec<[u32; 3]>) {
    let n = q.len();
    let mut prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
    let mut next: Vec<usize> = (0..n).map(|i| (i + 1) % n).collect();
    let convex = |i: usize, prev: &[usize], next: &[usize]| cross2(q[prev[i]], q[i], q[next[i]]) > 0.0;
    let mut reflex: Vec<bool> = (0..n).map(|i| !convex(i, &prev, &next)).collect();
    let mut removed = vec![false; n];
    // The reflex corners, compacted now and then as corners are clipped or turn convex.
    let mut reflex_list: Vec<usize> = (0..n).filter(|&i| reflex[i]).collect();
    let mut remaining = n;
    let mut cur = 0usize;
    let mut since_clip = 0usize;
    let mut work = 0u64;
    while remaining > 3 && work < EAR_CLIP_WORK {
        let (pi, ni) = (prev[cur], next[cur]);
        let mut ear = !reflex[cur];
        work += 1;
        if ear {
            let (a, b, c) = (q[pi], q[cur], q[ni]);
            // Any reflex vertex (other than the triangle's own) inside or on the triangle blocks it.
            let mut stale = 0usize;
            for &j in &reflex_list {
                work += 1;
                if removed[j] || !reflex[j] {
                    stale += 1;
                    continue;
                }
                if j == pi || j == ni {
                    continue;
                }
                let pj = q[j];
                if cross2(a, b, pj) >= 0.0 && cross2(b, c, pj) >= 0.0 && cross2(c, a, pj) >= 0.0 {
                    ear = false;
                    break;
                }
            }
            if stale * 2 > reflex_list.len() {
                reflex_list.retain(|&j| !removed[j] && reflex[j]);
            }
        }
        if ear || since_clip > remaining {
            // Clip (when nothing is an ear after a full round, the polygon is degenerate or
            // self-intersecting: clip anyway so the result still covers it).
            out.push([pi as u32, cur as u32, ni as u32]);
            next[pi] = ni;
            prev[ni] = pi;
            removed[cur] = true;
            remaining -= 1;
            for k in [pi, ni] {
                let was = reflex[k];
                reflex[k] = !convex(k, &prev, &next);
                if reflex[k] && !was {
                    reflex_list.push(k);
                }
            }
            cur = pi;
            since_clip = 0;
        } else {
            cur = ni;
            since_clip += 1;
        }
    }
    // Out of work (or down to the last triangle): fan the rest from the current corner.
    let mut a = next[cur];
    let mut b = next[a];
    while remaining > 2 && b != cur {
        out.push([cur as u32, a as u32, b as u32]);
        a = b;
        b = next[b];
        remaining -= 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area2(p: &[[f32; 3]], t: &[[u32; 3]]) -> f64 {
        // Sum of signed triangle areas (×2) projected on z.
        t.iter()
            .map(|t| {
                let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
                ((b[0] - a[0]) as f64 * (c[1] - a[1]) as f64) - ((b[1] - a[1]) as f64 * (c[0] - a[0]) as f64)
            })
            .sum()
    }

    #[test]
    fn concave_quad_uses_reflex_diagonal() {
        // A dart: vertex 2 is reflex. Splitting on 0–2 keeps both triangles inside.
        let p = [[0.0, 0.0, 0.0], [2.0, 1.0, 0.0], [0.5, 0.5, 0.0], [1.0, 2.0, 0.0]];
        let n = newell_normal(&p);
        let mut t = Vec::new();
        triangulate(&p, n, &mut t);
        assert_eq!(t.len(), 2);
        // Every triangle must have the polygon's orientation (positive area) and the sum must
        // equal the polygon's area (shoelace: 1.5).
        let poly_area2 = n[2] as f64;
        assert!((area2(&p, &t) - poly_area2).abs() < 1e-6, "{t:?}");
        for tri in &t {
            assert!(area2(&p, std::slice::from_ref(tri)) > 0.0, "{t:?}");
        }
    }

    #[test]
    fn concave_polygon_area_is_preserved() {
        // A comb (concave, 12 vertices) in the xy plane, and the same wound clockwise.
        let mut p = vec![[0.0f32, 0.0, 0.0], [5.0, 0.0, 0.0], [5.0, 3.0, 0.0]];
        for k in 0..4 {
            let x = 5.0 - k as f32 - 0.25;
            p.push([x, 1.0, 0.0]);
            p.push([x - 0.5, 3.0, 0.0]);
        }
        p.push([0.0, 3.0, 0.0]);
        let n = newell_normal(&p);
        let mut t = Vec::new();
        triangulate(&p, n, &mut t);
        assert_eq!(t.len(), p.len() - 2);
        assert!((area2(&p, &t) - n[2] as f64).abs() < 1e-4);
        for tri in &t {
            assert!(area2(&p, std::slice::from_ref(tri)) > -1e-9, "inverted triangle {tri:?}");
        }
        let mut r = p.clone();
        r.reverse();
        let n = newell_normal(&r);
        let mut t = Vec::new();
        triangulate(&r, n, &mut t);
        assert!((area2(&r, &t) - n[2] as f64).abs() < 1e-4);
    }

    #[test]
    fn big_convex_polygon_and_degenerate_one() {
        let p: Vec<[f32; 3]> =
            (0..5000).map(|i| i as f32 / 5000.0 * std::f32::consts::TAU).map(|a| [a.cos(), 0.0, a.sin()]).collect();
        let n = newell_normal(&p);
        let mut t = Vec::new();
        triangulate(&p, n, &mut t);
        assert_eq!(t.len(), 4998);
        // All points on one line: still n − 2 triangles, no hang.
        let line: Vec<[f32; 3]> = (0..50).map(|i| [i as f32, 0.0, 0.0]).collect();
        let mut t = Vec::new();
        triangulate(&line, newell_normal(&line), &mut t);
        assert_eq!(t.len(), 48);
    }

    #[test]
    fn convexity_is_recognised() {
        let square = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 2.0, 0.0], [0.0, 2.0, 0.0]];
        assert!(is_convex(&square, newell_normal(&square)), "a collinear corner is still convex");
        let mut cw = square;
        cw.reverse();
        assert!(is_convex(&cw, newell_normal(&cw)));
        // A pentagram turns left at every corner but goes twice around.
        let star: Vec<[f32; 3]> =
            (0..5).map(|k| (k * 2 % 5) as f32 / 5.0 * std::f32::consts::TAU).map(|a| [a.cos(), a.sin(), 0.0]).collect();
        assert!(!is_convex(&star, [0.0, 0.0, 1.0]));
        let dart = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [2.0, 1.0, 0.0], [4.0, 4.0, 0.0], [0.0, 4.0, 0.0]];
        assert!(!is_convex(&dart, newell_normal(&dart)));
        let mut t = Vec::new();
        triangulate(&dart, newell_normal(&dart), &mut t);
        assert!((area2(&dart, &t) - 24.0).abs() < 1e-9, "{t:?}");
    }

    #[test]
    fn huge_faces_finish() {
        // A convex million-gon: one pass to see it is convex, then a fan (ear clipping walked all
        // remaining corners for every ear: hours).
        let n = 1_000_000;
        let p: Vec<[f32; 3]> = (0..n)
            .map(|i| i as f64 / n as f64 * std::f64::consts::TAU)
            .map(|a| [a.cos() as f32 * 1e3, a.sin() as f32 * 1e3, 0.0])
            .collect();
        let mut t = Vec::new();
        triangulate(&p, newell_normal(&p), &mut t);
        assert_eq!(t.len(), n - 2);
        // A comb of 50 000 teeth (100 000 corners, half of them reflex): more than the work
        // bound, so ear clipping stops there and fans the rest; still n − 2 triangles.
        let teeth = 50_000;
        let mut p = vec![[0.0f32, 0.0, 0.0], [teeth as f32, 0.0, 0.0]];
        for k in (0..teeth).rev() {
            p.push([k as f32 + 0.9, 2.0, 0.0]);
            p.push([k as f32 + 0.5, 1.0, 0.0]);
        }
        let mut t = Vec::new();
        triangulate(&p, newell_normal(&p), &mut t);
        assert_eq!(t.len(), p.len() - 2);
        assert!(t.iter().flatten().all(|&i| (i as usize) < p.len()));
    }
}
