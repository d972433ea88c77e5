//! Clusters with levels of detail: the mesh's groups cut into spatially coherent clusters
//! ([`scene::cluster`]), each with a chain of coarser index lists from meshoptimizer's
//! attribute-aware simplifier (Kapoulkine, meshoptimizer 1.3 `meshopt_simplifyWithAttributes`:
//! quadric edge collapse after Garland & Heckbert 1997, with attribute quadrics after Hoppe 1999,
//! through the `meshopt` crate) and the choice of a level per cluster per frame from its error
//! projected to pixels.
//!
//! Every level of a cluster ¼ of the triangles of the one before (while that still removes at
//! least 40 %), simplified from the one before with the cluster's border locked
//! (`LockBorder`), so neighbouring clusters at different levels share their border vertices
//! and do not crack. The simplifier weighs the shading normal, the texture coordinates and the
//! vertex colours besides the positions ([`NORMAL_WEIGHT`], [`COLOUR_WEIGHT`], [`uv_weight`]),
//! so flat but textured or coloured parts keep the vertices their texture mapping or colours
//! need. UV seams (vertices of one position with different texture coordinates) are kept by
//! the bundled meshoptimizer 1.3 without being told: it finds the vertices that share a
//! position and classifies them as seam vertices, which collapse only along the seam, both
//! sides together, never across it (`classifyVertices`, `kCanCollapse` in `simplifier.cpp`;
//! `meshopt_SimplifyPermissive`, which would allow collapses across them, is not used).
//! A level's error is the sum of the simplifier's errors down the chain (metres, world frame;
//! absolute errors, `ErrorAbsolute`): how far the coarse surface may lie from the full one, an
//! attribute deviation Δa over a patch of size d counted as d · Δa · weight metres (the
//! README's "a change of 1/weight in attribute value over a distance d is approximately
//! equivalent to a change of d in position").
//!
//! Only clusters of at least [`LOD_MIN_TRIANGLES`] get coarser levels: small models draw as
//! they always did.

use glam::Vec3;
use rayon::prelude::*;
use scene::aabb::Aabb;
use scene::cluster::{cluster_mesh, Clustering, MAX_CLUSTER_TRIANGLES};
use scene::mesh::Mesh;

/// Clusters smaller than this (triangles) have only their full level.
pub const LOD_MIN_TRIANGLES: u32 = 32_768;
/// At most this many levels a cluster, the full one included (4⁵ = 1024× fewer at the last).
pub const MAX_LEVELS: usize = 6;
/// A level is simplified further only while it has this many triangles (the last ~128).
const COARSEST_FROM: usize = 512;
/// A coarser level is drawn while its error projects to at most this many pixels.
pub const LOD_ERROR_PIXELS: f32 = 1.0;

/// One level of a cluster.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    /// First index in [`ClusteredMesh::indices`].
    pub first_index: u32,
    /// Triangles.
    pub triangles: u32,
    /// How far its surface may lie from the full one, metres (0 for level 0), its attributes'
    /// deviations included as the module's documentation says.
    pub error_m: f32,
}

impl Level {
    /// Its slice of [`ClusteredMesh::indices`].
    pub fn index_range(&self) -> std::ops::Range<usize> {
        self.first_index as usize..self.first_index as usize + 3 * self.triangles as usize
    }
}

/// A cluster of one group with its levels (level 0 = all its triangles).
#[derive(Debug, Clone, PartialEq)]
pub struct LodCluster {
    /// Index of its group in the mesh's groups.
    pub group: usize,
    /// Bounds of its triangles, world frame, metres.
    pub bounds: Aabb,
    /// Levels, finest first.
    pub levels: Vec<Level>,
}

/// The index list the renderer uploads: the mesh's triangles in cluster order (same length as
/// `Mesh::indices`, each group's range holding its own triangles), then the coarser levels.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ClusteredMesh {
    /// Level 0 of every cluster (`Mesh::indices` reordered), then the coarser levels.
    pub indices: Vec<u32>,
    /// Clusters in group order.
    pub clusters: Vec<LodCluster>,
    /// Per group, its clusters (a range of `clusters`).
    pub group_clusters: Vec<std::ops::Range<usize>>,
}

/// Weight of each component of the shading normal (unit vector) in the simplifier's error:
/// meshoptimizer's README ("Attribute-aware simplification") uses 0.5 for normals.
pub const NORMAL_WEIGHT: f32 = 0.5;
/// Weight of each channel of a vertex colour (sRGB-encoded, as 0 … 1): the README's "around
/// 1.0" for normalised attributes such as vertex colours.
pub const COLOUR_WEIGHT: f32 = 1.0;
/// Floats of attributes a vertex: normal (3), texture coordinates (2), colour RGBA (4).
const ATTRIBUTES: usize = 9;

/// The weight of the texture coordinates of the triangles `tris` (vertex ids into `mesh`):
/// the README's automatic weight, the reciprocal of the average UV density
/// 1 / √(Σ |UV area| / triangles), so that a texture coordinate off by one triangle's extent in
/// the texture weighs as much as a position off by that triangle's size. 0 where the
/// triangles have no UV area (untextured meshes carry zero coordinates).
pub fn uv_weight(mesh: &Mesh, tris: &[u32]) -> f32 {
    let uv = |i: u32| mesh.vertices.get(i as usize).map_or([0.0; 2], |v| v.uv);
    let (mut area, mut n) = (0.0f64, 0usize);
    for t in tris.chunks_exact(3) {
        let (a, b, c) = (uv(t[0]), uv(t[1]), uv(t[2]));
        let cross = (b[0] - a[0]) as f64 * (c[1] - a[1]) as f64 - (b[1] - a[1]) as f64 * (c[0] - a[0]) as f64;
        if cross.is_finite() {
            area += 0.5 * cross.abs();
        }
        n += 1;
    }
    let mean = if n == 0 { 0.0 } else { area / n as f64 };
    if mean > 1e-18 {
        (1.0 / mean.sqrt()) as f32
    } else {
        0.0
    }
}

/// The attributes of the vertices `ids` of `mesh` for the simplifier, [`ATTRIBUTES`] floats
/// each (normal, UV, colour in 0 … 1 from `colors`, white where it has none); non-finite
/// values read as 0.
fn attributes(mesh: &Mesh, colors: &[[u8; 4]], ids: &[u32]) -> Vec<f32> {
    let mut out = Vec::with_capacity(ids.len() * ATTRIBUTES);
    for &i in ids {
        let v = mesh.vertices.get(i as usize).copied().unwrap_or_default();
        let c = colors.get(i as usize).copied().unwrap_or([255; 4]);
        let values = v.normal.iter().chain(&v.uv).copied().chain(c.iter().map(|&x| x as f32 / 255.0));
        out.extend(values.map(|x| if x.is_finite() { x } else { 0.0 }));
    }
    out
}

/// The coarser levels of the triangles `tris` (global vertex ids into `mesh`, vertex colours
/// `colors` or none): index lists of global ids with their cumulative errors, metres.
fn coarser_levels(mesh: &Mesh, colors: &[[u8; 4]], tris: &[u32]) -> Vec<(Vec<u32>, f32)> {
    let mut ids = tris.to_vec();
    ids.sort_unstable();
    ids.dedup();
    let mut cur: Vec<u32> = tris.iter().map(|v| ids.binary_search(v).unwrap_or(0) as u32).collect();
    let pos: Vec<[f32; 3]> =
        ids.iter().map(|&i| mesh.vertices.get(i as usize).map_or([0.0; 3], |v| v.position)).collect();
    let Ok(adapter) = meshopt::VertexDataAdapter::new(bytemuck::cast_slice(&pos), 12, 0) else { return Vec::new() };
    let attrs = attributes(mesh, colors, &ids);
    let uv = uv_weight(mesh, tris);
    let colour = if colors.is_empty() { 0.0 } else { COLOUR_WEIGHT };
    let n = NORMAL_WEIGHT;
    let mut weights = [n, n, n, uv, uv, colour, colour, colour, colour];
    // An attribute the same on every vertex of the cluster (the alpha of opaque colours, the
    // normal of flat ground) adds no error: weight 0 leaves it out of the quadrics.
    for (k, w) in weights.iter_mut().enumerate() {
        let mut values = attrs.iter().skip(k).step_by(ATTRIBUTES);
        let first = values.next().copied().unwrap_or(0.0);
        if values.all(|&x| x == first) {
            *w = 0.0;
        }
    }
    let locks = vec![meshopt::SimplifyVertex::None; ids.len()];
    let options = meshopt::SimplifyOptions::LockBorder | meshopt::SimplifyOptions::ErrorAbsolute;
    let mut out = Vec::new();
    let mut error = 0.0f32;
    while out.len() + 1 < MAX_LEVELS && cur.len() / 3 >= COARSEST_FROM {
        let target = (cur.len() / 12).max(1) * 3;
        let mut e = 0.0f32;
        let next = meshopt::simplify_with_attributes_and_locks(
            &cur,
            &adapter,
            &attrs,
            &weights,
            ATTRIBUTES * 4,
            &locks,
            target,
            f32::MAX,
            options,
            Some(&mut e),
        );
        if next.is_empty() || next.len() * 10 > cur.len() * 6 {
            break;
        }
        error += if e.is_finite() { e } else { f32::MAX };
        out.push((next.iter().map(|&l| ids.get(l as usize).copied().unwrap_or(0)).collect(), error));
        cur = next;
    }
    out
}

/// Clusters `mesh` (at most `max_triangles` a cluster, [`MAX_CLUSTER_TRIANGLES`] by default)
/// and, with `lod`, builds the coarser levels of clusters of at least [`LOD_MIN_TRIANGLES`]
/// (in parallel), weighing `colors` (one per vertex, sRGB RGBA8, `scene::Scene::vertex_colors`;
/// empty = none) with the normals and texture coordinates.
pub fn build(mesh: &Mesh, colors: &[[u8; 4]], max_triangles: u32, lod: bool) -> ClusteredMesh {
    let Clustering { mut indices, clusters } = cluster_mesh(mesh, max_triangles);
    let coarse: Vec<Vec<(Vec<u32>, f32)>> = clusters
        .par_iter()
        .map(|c| {
            if lod && c.triangles >= LOD_MIN_TRIANGLES {
                indices.get(c.index_range()).map_or_else(Vec::new, |t| coarser_levels(mesh, colors, t))
            } else {
                Vec::new()
            }
        })
        .collect();
    let mut group_clusters = vec![0..0; mesh.groups.len()];
    let mut out = Vec::with_capacity(clusters.len());
    for (k, (c, extra)) in clusters.into_iter().zip(coarse).enumerate() {
        let mut levels = vec![Level { first_index: c.first_index, triangles: c.triangles, error_m: 0.0 }];
        for (ix, error_m) in extra {
            levels.push(Level { first_index: indices.len() as u32, triangles: (ix.len() / 3) as u32, error_m });
            indices.extend_from_slice(&ix);
        }
        if let Some(r) = group_clusters.get_mut(c.group as usize) {
            if r.start == r.end {
                *r = k..k + 1;
            } else {
                r.end = k + 1;
            }
        }
        out.push(LodCluster { group: c.group as usize, bounds: c.bounds, levels });
    }
    ClusteredMesh { indices, clusters: out, group_clusters }
}

/// The default clustering of [`build`].
pub fn build_default(mesh: &Mesh, colors: &[[u8; 4]], lod: bool) -> ClusteredMesh {
    build(mesh, colors, MAX_CLUSTER_TRIANGLES, lod)
}

/// Distance from `eye` to the box `b`, metres (0 inside it).
pub fn box_distance(b: &Aabb, eye: Vec3) -> f32 {
    let lo = Vec3::from_array(b.min);
    let hi = Vec3::from_array(b.max);
    (lo - eye).max(eye - hi).max(Vec3::ZERO).length()
}

/// The coarsest level of `levels` whose error seen from `eye` spans at most `max_pixels`
/// pixels of `pixel_angle` radians each (the camera's field of view across the width over the
/// width in pixels): error / distance ≤ max_pixels · pixel_angle, the distance being the
/// nearest point of `bounds`. Level 0 from inside the box.
pub fn choose_level(levels: &[Level], bounds: &Aabb, eye: Vec3, pixel_angle: f32, max_pixels: f32) -> usize {
    let allowed = box_distance(bounds, eye) * pixel_angle * max_pixels;
    if allowed.is_nan() || allowed <= 0.0 || bounds.is_empty() {
        return 0;
    }
    levels.iter().rposition(|l| l.error_m <= allowed).unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use scene::mesh::{MeshGroup, Vertex};

    /// A `n`×`n` quad grid of 1 m cells over gentle hills, one group.
    fn hills(n: u32) -> Mesh {
        let mut m = Mesh::default();
        for j in 0..=n {
            for i in 0..=n {
                let (x, y) = (i as f32, j as f32);
                let z = 2.0 * (x * 0.05).sin() * (y * 0.04).cos();
                m.vertices.push(Vertex { position: [x, y, z], normal: [0.0, 0.0, 1.0], uv: [0.0; 2] });
            }
        }
        for j in 0..n {
            for i in 0..n {
                let a = j * (n + 1) + i;
                m.indices.extend_from_slice(&[a, a + 1, a + n + 2, a, a + n + 2, a + n + 1]);
            }
        }
        m.groups.push(MeshGroup { object: 0, material: 0, first_index: 0, triangles: 2 * n * n, bounds: Aabb::EMPTY });
        m
    }

    #[test]
    fn levels_shrink_their_errors_grow_and_level_0_is_the_mesh() {
        let m = hills(256);
        let c = build(&m, &[], 32_768, true);
        assert_eq!(c.clusters.len(), 4);
        assert_eq!(c.group_clusters, vec![0..4]);
        let mut level0 = Vec::new();
        for cl in &c.clusters {
            assert!(cl.levels.len() >= 3, "{} levels", cl.levels.len());
            for w in cl.levels.windows(2) {
                assert!(w[1].triangles * 10 <= w[0].triangles * 6);
                assert!(w[1].error_m >= w[0].error_m);
            }
            level0.extend_from_slice(&c.indices[cl.levels[0].index_range()]);
            // A coarser level uses only the cluster's vertices.
            let mut own: Vec<u32> = c.indices[cl.levels[0].index_range()].to_vec();
            own.sort_unstable();
            for l in &cl.levels[1..] {
                assert!(c.indices[l.index_range()].iter().all(|v| own.binary_search(v).is_ok()));
            }
        }
        assert_eq!(level0.len(), m.indices.len());
        let (mut a, mut b) = (
            level0.chunks(3).map(|t| t.to_vec()).collect::<Vec<_>>(),
            m.indices.chunks(3).map(|t| t.to_vec()).collect::<Vec<_>>(),
        );
        a.sort();
        b.sort();
        assert_eq!(a, b);
    }

    #[test]
    fn the_locked_border_is_kept_at_every_level() {
        // The border vertices of each cluster (edges used by one triangle of it) are in each of
        // its levels: neighbours at different levels meet without cracks.
        let m = hills(256);
        let c = build(&m, &[], 32_768, true);
        for cl in &c.clusters {
            let full = &c.indices[cl.levels[0].index_range()];
            let mut edges = std::collections::HashMap::new();
            for t in full.chunks(3) {
                for k in 0..3 {
                    let (a, b) = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
                    *edges.entry((a, b)).or_insert(0) += 1;
                }
            }
            let border: std::collections::HashSet<u32> =
                edges.iter().filter(|(_, &n)| n == 1).flat_map(|((a, b), _)| [*a, *b]).collect();
            for l in &cl.levels[1..] {
                let used: std::collections::HashSet<u32> = c.indices[l.index_range()].iter().copied().collect();
                assert!(border.iter().all(|v| used.contains(v)), "a border vertex dropped");
            }
        }
    }

    #[test]
    fn without_lod_or_for_small_clusters_there_is_one_level() {
        let m = hills(256);
        assert!(build(&m, &[], 32_768, false).clusters.iter().all(|c| c.levels.len() == 1));
        assert!(build(&m, &[], 1000, true).clusters.iter().all(|c| c.levels.len() == 1));
        let e = build(&Mesh::default(), &[], 8192, true);
        assert!(e.clusters.is_empty() && e.indices.is_empty());
    }

    #[test]
    fn the_uv_weight_is_the_reciprocal_of_the_mean_uv_triangle_side() {
        // Two triangles over a 1 m square mapped to a 0.1 × 0.4 patch of the texture: mean UV
        // area 0.02, weight 1/√0.02; no UV area (untextured): weight 0, never infinite.
        let mut m = Mesh::default();
        for (p, uv) in
            [([0.0, 0.0], [0.0, 0.0]), ([1.0, 0.0], [0.1, 0.0]), ([1.0, 1.0], [0.1, 0.4]), ([0.0, 1.0], [0.0, 0.4])]
        {
            m.vertices.push(Vertex { position: [p[0], p[1], 0.0], normal: [0.0, 0.0, 1.0], uv });
        }
        let tris = [0, 1, 2, 0, 2, 3];
        assert!((uv_weight(&m, &tris) - 1.0 / 0.02f32.sqrt()).abs() < 1e-3);
        for v in &mut m.vertices {
            v.uv = [0.5, 0.5];
        }
        assert_eq!(uv_weight(&m, &tris), 0.0);
        assert_eq!(uv_weight(&m, &[]), 0.0);
    }

    #[test]
    fn the_level_follows_the_projected_error() {
        let b = Aabb { min: [0.0; 3], max: [10.0; 3] };
        let levels: Vec<Level> =
            [0.0, 0.01, 0.1, 1.0].iter().map(|&e| Level { first_index: 0, triangles: 1, error_m: e }).collect();
        let px = 0.001; // 1 mrad a pixel
        assert_eq!(choose_level(&levels, &b, Vec3::splat(5.0), px, 1.0), 0); // inside
                                                                             // 0.01 m at 10 m is 1 mrad = 1 px: level 1; 0.1 m needs 100 m.
        assert_eq!(choose_level(&levels, &b, Vec3::new(20.0, 5.0, 5.0), px, 1.0), 1);
        assert_eq!(choose_level(&levels, &b, Vec3::new(110.0, 5.0, 5.0), px, 1.0), 2);
        assert_eq!(choose_level(&levels, &b, Vec3::new(1e4, 5.0, 5.0), px, 1.0), 3);
        assert_eq!(choose_level(&levels, &b, Vec3::new(f32::NAN, 5.0, 5.0), px, 1.0), 0);
        assert!((box_distance(&b, Vec3::new(13.0, 14.0, 5.0)) - 5.0).abs() < 1e-6);
    }
}
