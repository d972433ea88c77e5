//! Ground height for walking: answers "height at (x, y)" as Stellarium's `Heightmap` does:
//! the highest triangle whose vertical projection contains the point, or the null height where
//! none does.
//!
//! The triangles are indexed by a hierarchy of uniform grids over the plan (a "loose" multi-level
//! grid): level 0 has about four triangles per cell (at most 1024 cells a side), each further
//! level has cells twice as wide. A triangle is filed in the finest level where its plan bounding
//! box touches at most 2 × 2 cells, so it is listed in at most four cells whatever its size:
//! memory and build time are linear in the triangles (many large overlapping triangles, such as
//! stacked floors or a file of identical triangles, cost no more than small ones). A query looks
//! at one cell per level.

use crate::aabb::Aabb;

/// Ground heights over a set of triangles (world frame, metres), indexed by a multi-level grid
/// built on first use.
#[derive(Debug, Clone)]
pub struct Heightmap {
    points: Vec<[f32; 3]>,
    /// Triangles as triples into `points` (unfiltered).
    indices: Vec<u32>,
    grid: std::sync::OnceLock<Grid>,
    null_height: f32,
}

/// The multi-level grid over the ground triangles.
#[derive(Debug, Clone)]
struct Grid {
    /// The kept triangles (not vertical, not degenerate in plan, finite).
    tris: Vec<[u32; 3]>,
    /// Per level: index of its first cell in `cell_start`, and its cells per side.
    levels: Vec<(usize, [usize; 2])>,
    /// Start of each cell's run in `cell_items` (all levels, one extra entry at the end).
    cell_start: Vec<usize>,
    cell_items: Vec<u32>,
    /// Plan origin of the grid (world x, y, metres).
    min: [f32; 2],
    /// Level-0 cell size (metres).
    cell: [f32; 2],
    /// Level-0 cells per side.
    n: [usize; 2],
}

/// Whether the point (x, y) lies in the plan of triangle `p` (edges included), and the height
/// of the triangle there.
#[inline]
fn height_in(p: &[[f32; 3]; 3], x: f32, y: f32) -> Option<f32> {
    let det = plan_det(p);
    let l1 = ((p[1][1] - p[2][1]) * (x - p[2][0]) + (p[2][0] - p[1][0]) * (y - p[2][1])) / det;
    let l2 = ((p[2][1] - p[0][1]) * (x - p[2][0]) + (p[0][0] - p[2][0]) * (y - p[2][1])) / det;
    let l3 = 1.0 - l1 - l2;
    let tol = -1e-5;
    (l1 >= tol && l2 >= tol && l3 >= tol).then(|| l1 * p[0][2] + l2 * p[1][2] + l3 * p[2][2])
}

/// The triangle's corners when it holds ground: inside `points`, finite, not vertical.
#[inline]
fn ground_tri(points: &[[f32; 3]], t: &[u32]) -> Option<[[f32; 3]; 3]> {
    ground_corners([*points.get(t[0] as usize)?, *points.get(t[1] as usize)?, *points.get(t[2] as usize)?])
}

/// The corners `p` when they hold ground: finite, not vertical.
#[inline]
fn ground_corners(p: [[f32; 3]; 3]) -> Option<[[f32; 3]; 3]> {
    (plan_det(&p).abs() > 1e-12 && p.iter().flatten().all(|c| c.is_finite())).then_some(p)
}

/// Twice the signed plan area of a triangle (the barycentric determinant).
#[inline]
fn plan_det(p: &[[f32; 3]; 3]) -> f32 {
    (p[1][1] - p[2][1]) * (p[0][0] - p[2][0]) + (p[2][0] - p[1][0]) * (p[0][1] - p[2][1])
}

/// Cells per side of level `l` for `n0` cells at level 0.
#[inline]
fn level_side(n0: usize, l: usize) -> usize {
    ((n0 - 1) >> l) + 1
}

impl Heightmap {
    /// A heightmap with no triangles: every query answers `null_height` (ground=NULL).
    pub fn flat(null_height: f32) -> Heightmap {
        Heightmap { points: Vec::new(), indices: Vec::new(), grid: std::sync::OnceLock::new(), null_height }
    }

    /// Heights over the triangles `indices` (triples into `points`, world metres). Triangles
    /// that are vertical or degenerate in plan, or index past `points`, are left out (they hold
    /// no ground). The index is built on the first query, in parallel, in time and memory
    /// linear in the triangles.
    pub fn new(points: Vec<[f32; 3]>, indices: &[u32], null_height: f32) -> Heightmap {
        use rayon::prelude::*;
        // Copied in parallel (a large model's index list is tens of MB).
        let mut own = Vec::with_capacity(indices.len() / 3 * 3);
        own.par_extend(indices[..indices.len() / 3 * 3].par_iter().copied());
        Heightmap { points, indices: own, grid: std::sync::OnceLock::new(), null_height }
    }

    /// Builds the index now (else the first query does).
    pub fn prepare(&self) {
        self.grid();
    }

    fn grid(&self) -> &Grid {
        self.grid.get_or_init(|| Grid::build(&self.points, &self.indices))
    }
}

impl Grid {
    fn build(points: &[[f32; 3]], indices: &[u32]) -> Grid {
        use rayon::prelude::*;
        let tris: Vec<[u32; 3]> =
            indices.par_chunks_exact(3).filter_map(|t| ground_tri(points, t).map(|_| [t[0], t[1], t[2]])).collect();
        if tris.is_empty() {
            return Grid {
                tris,
                levels: vec![(0, [1, 1])],
                cell_start: vec![0, 0],
                cell_items: Vec::new(),
                min: [0.0; 2],
                cell: [1.0; 2],
                n: [1, 1],
            };
        }
        let b = tris
            .par_iter()
            .fold(Aabb::default, |mut b, t| {
                for &i in t {
                    b.add(points[i as usize]);
                }
                b
            })
            .reduce(Aabb::default, |a, b| a.union(&b));
        // About four triangles per cell at level 0, at most 1024 cells a side.
        let side = ((tris.len() as f64 / 4.0).sqrt().ceil() as usize).clamp(1, 1024);
        let size = [(b.max[0] - b.min[0]).max(1e-3), (b.max[1] - b.min[1]).max(1e-3)];
        let n = [side, side];
        let cell = [size[0] / side as f32, size[1] / side as f32];
        let min = [b.min[0], b.min[1]];
        // Levels until one has at most 2 × 2 cells (every triangle fits there).
        let mut levels = Vec::new();
        let mut cells = 0usize;
        loop {
            let l = levels.len();
            let s = [level_side(n[0], l), level_side(n[1], l)];
            levels.push((cells, s));
            cells += s[0] * s[1];
            if s[0] <= 2 && s[1] <= 2 {
                break;
            }
        }
        // Per triangle: its level and cell range there (x0, x1, y0, y1), at most 2 × 2 cells.
        let ranges: Vec<(u8, [u16; 4])> = tris
            .par_iter()
            .map(|t| {
                let mut r = [u16::MAX, 0, u16::MAX, 0];
                for &i in t {
                    let p = points[i as usize];
                    for axis in 0..2 {
                        let c =
                            (((p[axis] - min[axis]) / cell[axis]).floor().max(0.0) as usize).min(n[axis] - 1) as u16;
                        r[axis * 2] = r[axis * 2].min(c);
                        r[axis * 2 + 1] = r[axis * 2 + 1].max(c);
                    }
                }
                let mut l = 0usize;
                while l + 1 < levels.len() && ((r[1] >> l) - (r[0] >> l) > 1 || (r[3] >> l) - (r[2] >> l) > 1) {
                    l += 1;
                }
                (l as u8, [r[0] >> l, r[1] >> l, r[2] >> l, r[3] >> l])
            })
            .collect();
        let cell_of = |l: u8, x: u16, y: u16| {
            let (base, s) = levels[l as usize];
            base + y as usize * s[0] + x as usize
        };
        let mut cell_start = vec![0usize; cells + 1];
        for &(l, r) in &ranges {
            for y in r[2]..=r[3] {
                for x in r[0]..=r[1] {
                    cell_start[cell_of(l, x, y) + 1] += 1;
                }
            }
        }
        for i in 0..cells {
            cell_start[i + 1] += cell_start[i];
        }
        let mut fill = cell_start.clone();
        let mut cell_items = vec![0u32; cell_start[cells]];
        for (ti, &(l, r)) in ranges.iter().enumerate() {
            for y in r[2]..=r[3] {
                for x in r[0]..=r[1] {
                    let c = cell_of(l, x, y);
                    cell_items[fill[c]] = ti as u32;
                    fill[c] += 1;
                }
            }
        }
        Grid { tris, levels, cell_start, cell_items, min, cell, n }
    }
}

impl Heightmap {
    /// Sets the height used where no ground triangle lies under the point.
    pub fn set_null_height(&mut self, h: f32) {
        self.null_height = h;
    }

    /// The height used where no ground triangle lies under the point (metres, world z).
    pub fn null_height(&self) -> f32 {
        self.null_height
    }

    /// Number of indexed triangles (the ground triangles; builds the index).
    pub fn triangle_count(&self) -> usize {
        if self.indices.is_empty() {
            return 0;
        }
        self.grid().tris.len()
    }

    /// Number of (cell, triangle) entries of the index: at most four per triangle (builds the
    /// index).
    pub fn cell_entries(&self) -> usize {
        if self.indices.is_empty() {
            return 0;
        }
        self.grid().cell_items.len()
    }

    /// Ground height (world z, metres) at world (x, y): the highest triangle containing the
    /// point (edges included), else the null height. The first call builds the index.
    pub fn height(&self, x: f32, y: f32) -> f32 {
        if self.indices.is_empty() || !x.is_finite() || !y.is_finite() {
            return self.null_height;
        }
        let g = self.grid();
        if g.tris.is_empty() {
            return self.null_height;
        }
        let fx = (x - g.min[0]) / g.cell[0];
        let fy = (y - g.min[1]) / g.cell[1];
        let eps = 1e-4;
        if fx < -eps || fy < -eps || fx > g.n[0] as f32 + eps || fy > g.n[1] as f32 + eps {
            return self.null_height;
        }
        let cx = (fx.max(0.0) as usize).min(g.n[0] - 1);
        let cy = (fy.max(0.0) as usize).min(g.n[1] - 1);
        let mut best = f32::NEG_INFINITY;
        for (l, &(base, s)) in g.levels.iter().enumerate() {
            let c = base + (cy >> l) * s[0] + (cx >> l);
            for &ti in &g.cell_items[g.cell_start[c]..g.cell_start[c + 1]] {
                let t = g.tris[ti as usize];
                let p = [self.points[t[0] as usize], self.points[t[1] as usize], self.points[t[2] as usize]];
                if let Some(h) = height_in(&p, x, y) {
                    best = best.max(h);
                }
            }
        }
        if best == f32::NEG_INFINITY {
            self.null_height
        } else {
            best
        }
    }

    /// The same answer as [`Heightmap::height`] found by testing every triangle (in parallel),
    /// without building the index: for a single query, such as the start view's height.
    pub fn height_scan(&self, x: f32, y: f32) -> f32 {
        self.scan(x, y, std::slice::from_ref(&(0..self.indices.len() / 3)))
    }

    /// [`Heightmap::height_scan`] for a heightmap made from a mesh's `indices` (in that order):
    /// only the triangles of the `groups` whose plan box, widened by twice the tolerance of the
    /// scan's box test, holds (x, y) are tested. The tolerance grows with a triangle's extent,
    /// which is at most its group's, so no triangle the full scan would take is left out: the
    /// answer is the same, at the cost of the groups near the point.
    pub fn height_scan_groups(&self, x: f32, y: f32, groups: &[crate::mesh::MeshGroup]) -> f32 {
        self.scan(x, y, &group_ranges(self.indices.len() / 3, x, y, groups))
    }

    /// The highest triangle over (x, y) among the triangle ranges `ranges`, by testing each.
    fn scan(&self, x: f32, y: f32, ranges: &[std::ops::Range<usize>]) -> f32 {
        let best = scan_triangles(&|i| self.points.get(i as usize).copied(), &self.indices, ranges, x, y);
        if best == f32::NEG_INFINITY {
            self.null_height
        } else {
            best
        }
    }
}

/// The answer of [`Heightmap::height_scan_groups`] on a heightmap made from `mesh` (its vertex
/// positions and indices, world metres) with null height `null_height`, without making one:
/// for a single query on a scene that is not walked on (`LoadOptions::no_walking`), which then
/// need not copy the mesh.
pub fn mesh_height_scan_groups(mesh: &crate::mesh::Mesh, x: f32, y: f32, null_height: f32) -> f32 {
    let ranges = group_ranges(mesh.indices.len() / 3, x, y, &mesh.groups);
    let n = mesh.indices.len() / 3 * 3;
    let best =
        scan_triangles(&|i| mesh.vertices.get(i as usize).map(|v| v.position), &mesh.indices[..n], &ranges, x, y);
    if best == f32::NEG_INFINITY {
        null_height
    } else {
        best
    }
}

/// The triangle ranges (of `n` triangles, in a mesh's index order) of the `groups` whose plan
/// box, widened by twice the tolerance of the scan's box test, holds (x, y).
fn group_ranges(n: usize, x: f32, y: f32, groups: &[crate::mesh::MeshGroup]) -> Vec<std::ops::Range<usize>> {
    groups
        .iter()
        .filter(|g| {
            let b = &g.bounds;
            let eps = 2e-4 * (b.max[0] - b.min[0]).max(b.max[1] - b.min[1]).max(1e-3);
            x >= b.min[0] - eps && x <= b.max[0] + eps && y >= b.min[1] - eps && y <= b.max[1] + eps
        })
        .map(|g| {
            let s = (g.first_index as usize / 3).min(n);
            s..(s + g.triangles as usize).min(n)
        })
        .collect()
}

/// The highest of the triangles `ranges` (triples of `indices`; `point(i)` is vertex i's
/// position) over (x, y), by testing each in parallel; `f32::NEG_INFINITY` for none.
fn scan_triangles(
    point: &(impl Fn(u32) -> Option<[f32; 3]> + Sync),
    indices: &[u32],
    ranges: &[std::ops::Range<usize>],
    x: f32,
    y: f32,
) -> f32 {
    use rayon::prelude::*;
    if !x.is_finite() || !y.is_finite() {
        return f32::NEG_INFINITY;
    }
    ranges
        .iter()
        .map(|r| {
            indices[r.start * 3..r.end * 3]
                .par_chunks_exact(3)
                .filter_map(|t| {
                    // The plan box first (six comparisons reject nearly every triangle; NaN
                    // fails them too), then the full test.
                    let (a, b, c) = (point(t[0])?, point(t[1])?, point(t[2])?);
                    let (lo_x, hi_x) = (a[0].min(b[0]).min(c[0]), a[0].max(b[0]).max(c[0]));
                    let (lo_y, hi_y) = (a[1].min(b[1]).min(c[1]), a[1].max(b[1]).max(c[1]));
                    let eps = 1e-4 * (hi_x - lo_x).max(hi_y - lo_y).max(1e-3);
                    let inside = x >= lo_x - eps && x <= hi_x + eps && y >= lo_y - eps && y <= hi_y + eps;
                    if !inside {
                        return None;
                    }
                    height_in(&ground_corners([a, b, c])?, x, y)
                })
                .reduce(|| f32::NEG_INFINITY, f32::max)
        })
        .fold(f32::NEG_INFINITY, f32::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_step_and_outside() {
        // A tilted plane z = 0.1 x over [0,10]², two triangles, plus a 2 m high platform over
        // [4,6]² (the highest triangle wins, as in Stellarium).
        let pos = [
            [0.0, 0.0, 0.0],
            [10.0, 0.0, 1.0],
            [10.0, 10.0, 1.0],
            [0.0, 10.0, 0.0],
            [4.0, 4.0, 2.0],
            [6.0, 4.0, 2.0],
            [6.0, 6.0, 2.0],
            [4.0, 6.0, 2.0],
        ];
        let idx = [0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7];
        let h = Heightmap::new(pos.to_vec(), &idx, -5.0);
        assert!((h.height(2.5, 7.0) - 0.25).abs() < 1e-6);
        assert!((h.height(9.0, 1.0) - 0.9).abs() < 1e-6);
        assert_eq!(h.height(5.0, 5.0), 2.0);
        assert_eq!(h.height(11.0, 5.0), -5.0);
        assert_eq!(h.height(f32::NAN, 5.0), -5.0);
        // On the shared diagonal, no crack.
        assert!((h.height(3.0, 3.0) - 0.3).abs() < 1e-6);
        assert_eq!(Heightmap::flat(3.0).height(1.0, 2.0), 3.0);
    }

    /// The highest triangle by brute force, for comparison.
    fn brute(pos: &[[f32; 3]], idx: &[u32], x: f32, y: f32) -> Option<f32> {
        let mut best: Option<f32> = None;
        for t in idx.chunks_exact(3) {
            let p = [pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]];
            let det = plan_det(&p);
            if det.abs() <= 1e-12 {
                continue;
            }
            let l1 = ((p[1][1] - p[2][1]) * (x - p[2][0]) + (p[2][0] - p[1][0]) * (y - p[2][1])) / det;
            let l2 = ((p[2][1] - p[0][1]) * (x - p[2][0]) + (p[0][0] - p[2][0]) * (y - p[2][1])) / det;
            let l3 = 1.0 - l1 - l2;
            if l1 >= 1e-4 && l2 >= 1e-4 && l3 >= 1e-4 {
                let h = l1 * p[0][2] + l2 * p[1][2] + l3 * p[2][2];
                best = Some(best.map_or(h, |b: f32| b.max(h)));
            }
        }
        best
    }

    #[test]
    fn overlapping_large_triangles_cost_at_most_four_entries_each() {
        // A 100 × 100 terrain of small triangles, 2 000 stacked floor quads over all of it and
        // 20 000 identical large triangles: the old single grid listed every large triangle in
        // every cell it covered (hundreds of millions of entries, or a u32 overflow and a panic).
        let mut pos = Vec::new();
        let mut idx = Vec::new();
        let g = 100usize;
        for j in 0..=g {
            for i in 0..=g {
                pos.push([i as f32, j as f32, ((i * 7 + j * 3) % 5) as f32 * 0.1]);
            }
        }
        for j in 0..g {
            for i in 0..g {
                let a = (j * (g + 1) + i) as u32;
                let (b, c, d) = (a + 1, a + 1 + (g as u32 + 1), a + (g as u32 + 1));
                idx.extend_from_slice(&[a, b, c, a, c, d]);
            }
        }
        for k in 0..2000 {
            let z = 1.0 + k as f32 * 0.001;
            let base = pos.len() as u32;
            pos.extend_from_slice(&[[10.0, 10.0, z], [60.0, 10.0, z], [60.0, 60.0, z], [10.0, 60.0, z]]);
            idx.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
        let base = pos.len() as u32;
        pos.extend_from_slice(&[[-5.0, -5.0, 0.5], [105.0, -5.0, 0.5], [-5.0, 105.0, 0.5]]);
        for _ in 0..20_000 {
            idx.extend_from_slice(&[base, base + 1, base + 2]);
        }
        let h = Heightmap::new(pos.clone(), &idx, -1.0);
        assert_eq!(h.triangle_count(), idx.len() / 3);
        assert!(h.cell_entries() <= 4 * h.triangle_count(), "{} entries", h.cell_entries());
        let mut next = crate::test_rng::xorshift64(0x9E37_79B9_7F4A_7C15);
        for _ in 0..300 {
            let x = next();
            let px = (x & 0xFFFF) as f32 / 65535.0 * 120.0 - 10.0;
            let py = ((x >> 16) & 0xFFFF) as f32 / 65535.0 * 120.0 - 10.0;
            if let Some(want) = brute(&pos, &idx, px, py) {
                assert!((h.height(px, py) - want).abs() < 1e-4, "({px}, {py})");
                assert!((h.height_scan(px, py) - want).abs() < 1e-4, "scan at ({px}, {py})");
            }
        }
        assert!((h.height(30.0, 30.0) - (1.0 + 1999.0 * 0.001)).abs() < 1e-5);
        assert_eq!(h.height(104.0, 104.0), -1.0);
    }

    /// The group-culled scan against the full one, on points inside, on the edges and corners
    /// of the groups' boxes and just outside them (within and past the tolerance).
    #[test]
    fn group_scan_matches_the_full_scan() {
        use crate::mesh::MeshGroup;
        let pos = [
            [0.0, 0.0, 0.0],
            [10.0, 0.0, 1.0],
            [10.0, 10.0, 1.0],
            [0.0, 10.0, 0.0],
            [4.0, 4.0, 2.0],
            [6.0, 4.0, 2.0],
            [6.0, 6.0, 2.0],
            [4.0, 6.0, 2.0],
            [20.0, 20.0, 7.0],
            [30.0, 20.0, 7.0],
            [20.0, 30.0, 7.0],
        ];
        let idx = [0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7, 8, 9, 10];
        let group = |first: u32, n: u32| MeshGroup {
            object: 0,
            material: 0,
            first_index: first * 3,
            triangles: n,
            bounds: Aabb::of_points(
                idx[first as usize * 3..(first + n) as usize * 3].iter().map(|&i| &pos[i as usize]),
            ),
        };
        let groups = [group(0, 2), group(2, 2), group(4, 1)];
        let h = Heightmap::new(pos.to_vec(), &idx, -5.0);
        assert_eq!(h.height_scan_groups(5.0, 5.0, &groups), 2.0);
        assert!((h.height_scan_groups(21.0, 21.0, &groups) - 7.0).abs() < 1e-5);
        assert!((h.height_scan_groups(2.5, 7.0, &groups) - 0.25).abs() < 1e-6);
        assert_eq!(h.height_scan_groups(15.0, 15.0, &groups), -5.0);
        assert_eq!(h.height_scan_groups(f32::NAN, 1.0, &groups), -5.0);
        let mut xs: Vec<f32> = (-4..=128).map(|i| i as f32 * 0.25).collect();
        for e in [0.0f32, 4.0, 6.0, 10.0, 20.0, 30.0] {
            for d in [-2e-3f32, -1e-3, -1e-4, -1e-6, 0.0, 1e-6, 1e-4, 1e-3, 2e-3] {
                xs.push(e + d);
            }
        }
        for &x in &xs {
            for &y in &xs {
                let (a, b) = (h.height_scan(x, y), h.height_scan_groups(x, y, &groups));
                assert_eq!(a.to_bits(), b.to_bits(), "({x}, {y}): {a} against {b}");
            }
        }
    }
}
