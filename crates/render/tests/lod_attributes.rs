//! Issue 17: levels of detail that keep texture coordinates and vertex colours. The coarser
//! levels of `render::lod` are compared with the analytic surfaces they were made from (not
//! with anything the simplifier computed): at sample points of every coarse triangle, the
//! texture coordinates and colours interpolated across it must stay near the analytic unwrap
//! and colour function at the interpolated position, and no triangle may span the UV seam.
//! With the simplifier on positions only (`meshopt_simplify`, before this issue) both tests
//! fail: on nearly flat ground it thins the vertices evenly, the soft colour stripe and the
//! stretched part of the chart as much as the plain rest. The seam itself was kept then too:
//! meshoptimizer 1.3 keeps seams from the shared positions alone (see `render::lod`).

use render::lod::{build, ClusteredMesh};
use scene::aabb::Aabb;
use scene::mesh::{Mesh, MeshGroup, Vertex};

/// Quads a side of the test grids (1 m cells): 51 200 triangles, one cluster with levels.
const N: u32 = 160;
/// Where the two UV islands meet, metres east.
const SEAM_X: f32 = 80.0;
/// Height of the undulation, metres.
const AMPLITUDE: f32 = 0.05;
/// The texture's side in texels, for stating UV errors in texels.
const TEXELS: f32 = 1024.0;

/// A gentle undulation (metres) and its normal.
fn height(x: f32, y: f32) -> (f32, [f32; 3]) {
    let (a, b) = (x / 25.0, y / 35.0);
    let z = AMPLITUDE * a.sin() * b.cos();
    let (dx, dy) = (AMPLITUDE / 25.0 * a.cos() * b.cos(), -AMPLITUDE / 35.0 * a.sin() * b.sin());
    let l = (dx * dx + dy * dy + 1.0).sqrt();
    (z, [-dx / l, -dy / l, 1.0 / l])
}

/// The analytic unwrap: two islands side by side in the texture, the west half of the grid
/// (x ≤ [`SEAM_X`]) in u ∈ [0.02, 0.48], the east half in u ∈ [0.52, 0.98], each warped
/// (u not affine in x, y, as an unwrap of a curved chart is): the vertices on x = SEAM_X have
/// two texture coordinates, a UV seam.
fn unwrap(east: bool, x: f32, y: f32) -> [f32; 2] {
    let s = if east { (x - SEAM_X) / SEAM_X } else { x / SEAM_X };
    let t = y / N as f32;
    let pi = std::f32::consts::PI;
    // A local stretch of the chart (5 m wide, up to 12 texels) as unwrapping a bump leaves.
    let (bx, by) = if east { (120.0, 50.0) } else { (40.0, 100.0) };
    let bump = 0.012 * (-((x - bx) * (x - bx) + (y - by) * (y - by)) / 25.0).exp();
    let warp = s + 0.12 * (4.0 * pi * t).sin() * (pi * s).sin();
    [
        if east { 0.52 } else { 0.02 } + 0.46 * warp + bump,
        0.02 + 0.96 * t + 0.03 * (pi * s).sin() * (2.0 * pi * t).cos() + bump,
    ]
}

/// The analytic vertex colour (sRGB-encoded, 0 … 1): a soft winding stripe (a path, a field's
/// edge; 1/e half-width 3 m) over a slowly varying ground colour.
fn colour(x: f32, y: f32) -> [f32; 4] {
    let d = (x - 70.0 - 25.0 * (y / 30.0).sin()) / 3.0;
    let stripe = (-d * d).exp();
    let ground = 0.3 + 0.1 * (x / 40.0).sin() * (y / 50.0).cos();
    [ground + 0.6 * stripe, ground + 0.1 * (y / 60.0).cos() + 0.4 * stripe, 0.25 + 0.2 * stripe, 1.0]
}

/// The N × N grid; with `seam`, the vertices of column x = SEAM_X are doubled (one for each
/// island) and every vertex has the analytic unwrap's coordinates, else no texture coordinates.
fn grid(seam: bool) -> Mesh {
    let mut m = Mesh::default();
    let r = N + 1;
    let mut east_copy = vec![u32::MAX; r as usize];
    for j in 0..=N {
        for i in 0..=N {
            let (x, y) = (i as f32, j as f32);
            let (z, normal) = height(x, y);
            let uv = if seam { unwrap(x > SEAM_X, x, y) } else { [0.0; 2] };
            m.vertices.push(Vertex { position: [x, y, z], normal, uv });
        }
    }
    if seam {
        for (j, slot) in east_copy.iter_mut().enumerate() {
            let (x, y) = (SEAM_X, j as f32);
            let (z, normal) = height(x, y);
            *slot = m.vertices.len() as u32;
            m.vertices.push(Vertex { position: [x, y, z], normal, uv: unwrap(true, x, y) });
        }
    }
    let seam_col = SEAM_X as u32;
    let id = |i: u32, j: u32, east_cell: bool| {
        if seam && east_cell && i == seam_col {
            east_copy[j as usize]
        } else {
            j * r + i
        }
    };
    for j in 0..N {
        for i in 0..N {
            let e = i >= seam_col;
            let (a, b, c, d) = (id(i, j, e), id(i + 1, j, e), id(i + 1, j + 1, e), id(i, j + 1, e));
            m.indices.extend_from_slice(&[a, b, c, a, c, d]);
        }
    }
    m.groups.push(MeshGroup { object: 0, material: 0, first_index: 0, triangles: 2 * N * N, bounds: Aabb::EMPTY });
    m
}

/// Barycentric sample points of a triangle: its corners, edge midpoints, centre and six more.
const SAMPLES: [[f32; 3]; 13] = [
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.5, 0.5, 0.0],
    [0.0, 0.5, 0.5],
    [0.5, 0.0, 0.5],
    [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0],
    [2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0],
    [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0],
    [1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0],
    [0.25, 0.25, 0.5],
    [0.25, 0.5, 0.25],
    [0.5, 0.25, 0.25],
];

fn mix<const K: usize>(b: &[f32; 3], v: [[f32; K]; 3]) -> [f32; K] {
    std::array::from_fn(|k| b[0] * v[0][k] + b[1] * v[1][k] + b[2] * v[2][k])
}

/// The one cluster of `c` and its level `level`'s triangles.
fn level_triangles(c: &ClusteredMesh, level: usize) -> Vec<[u32; 3]> {
    assert_eq!(c.clusters.len(), 1);
    let levels = &c.clusters[0].levels;
    assert!(levels.len() > level, "{} levels", levels.len());
    c.indices[levels[level].index_range()].chunks(3).map(|t| [t[0], t[1], t[2]]).collect()
}

/// Worst and mean UV error (texels) of level `level`, and the triangles that span both islands.
fn uv_errors(m: &Mesh, c: &ClusteredMesh, level: usize) -> (f32, f32, usize) {
    let (mut worst, mut sum, mut n, mut crossing) = (0.0f32, 0.0f64, 0usize, 0usize);
    for t in level_triangles(c, level) {
        let v = t.map(|i| m.vertices[i as usize]);
        let east: Vec<bool> = v.iter().map(|v| v.uv[0] > 0.5).collect();
        if east.iter().any(|&e| e != east[0]) {
            crossing += 1;
            continue;
        }
        for b in &SAMPLES {
            let p = mix(b, v.map(|v| v.position));
            let uv = mix(b, v.map(|v| v.uv));
            let want = unwrap(east[0], p[0], p[1]);
            let e = ((uv[0] - want[0]).hypot(uv[1] - want[1])) * TEXELS;
            worst = worst.max(e);
            sum += e as f64;
            n += 1;
        }
    }
    (worst, (sum / n.max(1) as f64) as f32, crossing)
}

#[test]
fn a_coarse_level_of_a_seamed_textured_grid_follows_the_analytic_unwrap() {
    let m = grid(true);
    let c = build(&m, &[], 65_536, true);
    // Every vertex a level keeps has the unwrap's coordinates of its own position and island.
    for t in level_triangles(&c, 3) {
        for &i in &t {
            let v = m.vertices[i as usize];
            let east = v.uv[0] > 0.5;
            assert!(if east { v.position[0] >= SEAM_X } else { v.position[0] <= SEAM_X });
            let want = unwrap(east, v.position[0], v.position[1]);
            assert!((v.uv[0] - want[0]).abs() < 1e-6 && (v.uv[1] - want[1]).abs() < 1e-6);
        }
    }
    for level in 0..c.clusters[0].levels.len() {
        let (worst, mean, crossing) = uv_errors(&m, &c, level);
        let tris = c.clusters[0].levels[level].triangles;
        println!("level {level}: {tris} triangles, UV error worst {worst:.2} texels, mean {mean:.3}, {crossing} across the seam");
    }
    // Level 0 is within 0.4 texels (the 1 m grid's own interpolation). The bounds are about
    // twice what the attribute-aware levels reach; positions alone gave 7.1 and 71 texels at
    // the worst, 3.4 on average at level 3.
    for (level, max_worst, max_mean) in [(2, 3.5, 0.5), (3, 35.0, 2.0)] {
        let (worst, mean, crossing) = uv_errors(&m, &c, level);
        assert_eq!(crossing, 0, "level {level}: triangles across the UV seam");
        assert!(
            worst <= max_worst && mean <= max_mean,
            "level {level}: UV error worst {worst:.2} texels, mean {mean:.3}"
        );
    }
}

/// Worst and mean colour error (units of 1/255) of level `level`.
fn colour_errors(m: &Mesh, colors: &[[u8; 4]], c: &ClusteredMesh, level: usize) -> (f32, f32) {
    let (mut worst, mut sum, mut n) = (0.0f32, 0.0f64, 0usize);
    for t in level_triangles(c, level) {
        let p3 = t.map(|i| m.vertices[i as usize].position);
        let c3 = t.map(|i| colors[i as usize].map(|x| x as f32 / 255.0));
        for b in &SAMPLES {
            let p = mix(b, p3);
            let got = mix(b, c3);
            let want = colour(p[0], p[1]);
            let e = (0..3).map(|k| (got[k] - want[k]).abs()).fold(0.0, f32::max) * 255.0;
            worst = worst.max(e);
            sum += e as f64;
            n += 1;
        }
    }
    (worst, (sum / n.max(1) as f64) as f32)
}

#[test]
fn a_coarse_level_of_a_vertex_coloured_terrain_keeps_its_colours() {
    let m = grid(false);
    let colors: Vec<[u8; 4]> =
        m.vertices.iter().map(|v| colour(v.position[0], v.position[1]).map(|c| (c * 255.0).round() as u8)).collect();
    let c = build(&m, &colors, 65_536, true);
    for level in 0..c.clusters[0].levels.len() {
        let (worst, mean) = colour_errors(&m, &colors, &c, level);
        let tris = c.clusters[0].levels[level].triangles;
        println!("level {level}: {tris} triangles, colour error worst {worst:.1}/255, mean {mean:.2}/255");
    }
    // Level 0 is within 13.6/255 (the 1 m grid's own interpolation of the 3 m stripe). Positions
    // alone gave 110/255 and 154/255 at the worst, 2.7/255 on average at level 3: the stripe
    // flattened.
    for (level, max_worst, max_mean) in [(2, 40.0, 1.5), (3, 90.0, 2.2)] {
        let (worst, mean) = colour_errors(&m, &colors, &c, level);
        assert!(
            worst <= max_worst && mean <= max_mean,
            "level {level}: colour error worst {worst:.1}/255, mean {mean:.2}/255"
        );
    }
}
