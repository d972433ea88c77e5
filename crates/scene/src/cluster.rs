//! Spatially coherent clusters of a material group's triangles, so that a renderer can cull
//! (and simplify) a single-object scan of tens of millions of triangles piece by piece.
//!
//! A group of more than `max_triangles` triangles is cut into `⌈T / max⌉` runs of equal size
//! along the Z-order (Morton) curve of its triangles' centroids, quantised to 2¹⁰ cubic cells
//! along the longest side of the group's bounding box (Morton 1966; the ordering that linear BVHs use, Lauterbach et al.
//! 2009, "Fast BVH construction on GPUs"). Runs of a Z-order curve are compact where the curve's
//! blocks align with them and at worst two neighbouring blocks. A smaller group is one cluster.
//!
//! The result is a *copy* of the index list in which each cluster is a contiguous sub-range of
//! its group's range: every group keeps its range with the same triangles (permuted), so code
//! that reads groups from the copy (or from the unchanged mesh) sees the same set.

use crate::aabb::Aabb;
use crate::mesh::Mesh;
use rayon::prelude::*;

/// The default largest cluster, triangles (64 Ki: a cluster's triangles are drawn or culled
/// together; small enough that culling a 30 M-triangle scan is per ~2 % of a 1 km view).
pub const MAX_CLUSTER_TRIANGLES: u32 = 65_536;

/// One cluster: `indices[first_index .. first_index + 3·triangles]` of [`Clustering::indices`].
#[derive(Debug, Clone, PartialEq)]
pub struct Cluster {
    /// Index of its group in [`Mesh::groups`].
    pub group: u32,
    /// First index in [`Clustering::indices`] (inside the group's range).
    pub first_index: u32,
    /// Number of triangles.
    pub triangles: u32,
    /// Bounds of its triangles' vertices, world frame, metres.
    pub bounds: Aabb,
}

impl Cluster {
    /// The cluster's slice of [`Clustering::indices`].
    pub fn index_range(&self) -> std::ops::Range<usize> {
        self.first_index as usize..self.first_index as usize + 3 * self.triangles as usize
    }
}

/// The mesh's triangle list reordered so that each cluster is contiguous, and the clusters in
/// group order (the clusters of group `g` follow those of group `g − 1`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Clustering {
    /// Same length as [`Mesh::indices`]; each group's range holds the same triangles.
    pub indices: Vec<u32>,
    /// Clusters, ordered by group and then by position in the group's range.
    pub clusters: Vec<Cluster>,
}

/// Spreads the low 10 bits of `v` to every third bit (bits 0, 3, … 27).
fn spread10(v: u32) -> u64 {
    let mut x = (v & 0x3ff) as u64;
    x = (x | (x << 16)) & 0x0300_00ff;
    x = (x | (x << 8)) & 0x0300_f00f;
    x = (x | (x << 4)) & 0x030c_30c3;
    x = (x | (x << 2)) & 0x0924_9249;
    x
}

/// The 30-bit Morton code of `p`, cell `(p − lo) · inv` per axis clamped to 0 … 1023.
fn morton(p: [f32; 3], lo: [f32; 3], inv: [f32; 3]) -> u64 {
    let q = |k: usize| {
        let t = (p[k] - lo[k]) * inv[k];
        if t.is_finite() {
            (t.clamp(0.0, 1023.0)) as u32
        } else {
            0
        }
    };
    spread10(q(0)) | (spread10(q(1)) << 1) | (spread10(q(2)) << 2)
}

/// Clusters every group of `mesh` into runs of at most `max_triangles` (at least 1) triangles.
/// Indices outside the vertex list (a mesh the loaders would not make) count as the origin.
pub fn cluster_mesh(mesh: &Mesh, max_triangles: u32) -> Clustering {
    let max = max_triangles.max(1) as usize;
    let mut indices = mesh.indices.clone();
    let mut clusters = Vec::new();
    let pos = |i: u32| mesh.vertices.get(i as usize).map_or([0.0; 3], |v| v.position);
    let bounds_of = |tris: &[u32]| {
        let mut b = Aabb::EMPTY;
        for &i in tris {
            b.add(pos(i));
        }
        b
    };
    for (gi, g) in mesh.groups.iter().enumerate() {
        let range = g.index_range();
        let Some(src) = mesh.indices.get(range.clone()) else { continue };
        let t = src.len() / 3;
        if t <= max {
            if t > 0 {
                clusters.push(Cluster {
                    group: gi as u32,
                    first_index: g.first_index,
                    triangles: t as u32,
                    bounds: bounds_of(src),
                });
            }
            continue;
        }
        let gb = bounds_of(src);
        // Cubic cells (the largest extent over 1024): a terrain's few metres of relief must not
        // weigh as much as its kilometres across, or clusters would be contour bands.
        let extent = (0..3).map(|k| gb.max[k] - gb.min[k]).fold(0.0f32, f32::max);
        let inv = [if extent > 0.0 { 1024.0 / extent } else { 0.0 }; 3];
        // (Morton code << 32 | triangle) sorted: the Z-order of the centroids, ties in file order.
        let mut keys: Vec<u64> = src
            .par_chunks_exact(3)
            .enumerate()
            .map(|(k, tri)| {
                let [a, b, c] = [pos(tri[0]), pos(tri[1]), pos(tri[2])];
                let centroid = [0, 1, 2].map(|j| (a[j] + b[j] + c[j]) / 3.0);
                (morton(centroid, gb.min, inv) << 32) | k as u64
            })
            .collect();
        keys.par_sort_unstable();
        let dst = &mut indices[range];
        for (d, key) in dst.chunks_exact_mut(3).zip(&keys) {
            let k = (*key & 0xffff_ffff) as usize * 3;
            d.copy_from_slice(&src[k..k + 3]);
        }
        drop(keys);
        let n = t.div_ceil(max);
        let per = t.div_ceil(n);
        let parts: Vec<(usize, usize)> =
            (0..n).map(|c| (c * per, ((c + 1) * per).min(t))).filter(|p| p.1 > p.0).collect();
        let dst = &indices[g.index_range()];
        let bounds: Vec<Aabb> = parts.par_iter().map(|&(a, b)| bounds_of(&dst[3 * a..3 * b])).collect();
        for ((a, b), bounds) in parts.into_iter().zip(bounds) {
            clusters.push(Cluster {
                group: gi as u32,
                first_index: g.first_index + 3 * a as u32,
                triangles: (b - a) as u32,
                bounds,
            });
        }
    }
    Clustering { indices, clusters }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{MeshGroup, Vertex};

    /// An `n`×`n` grid of quads (2 triangles each) of 1 m, triangles in a scrambled order
    /// (a multiplicative permutation), as one group after `lead` triangles of a small group.
    fn grid(n: u32, lead: u32) -> Mesh {
        let mut m = Mesh::default();
        for j in 0..=n {
            for i in 0..=n {
                m.vertices.push(Vertex { position: [i as f32, j as f32, 0.1 * (i % 3) as f32], ..Default::default() });
            }
        }
        for k in 0..lead {
            m.indices.extend_from_slice(&[k, k + 1, k + n + 2]);
        }
        let quads = n * n;
        let mut tris = Vec::new();
        for q in 0..quads {
            let (i, j) = (q % n, q / n);
            let a = j * (n + 1) + i;
            tris.push([a, a + 1, a + n + 2]);
            tris.push([a, a + n + 2, a + n + 1]);
        }
        // 7919 is prime and does not divide the count: a permutation.
        let t = tris.len();
        for k in 0..t {
            m.indices.extend_from_slice(&tris[(k * 7919) % t]);
        }
        m.groups.push(MeshGroup { object: 0, material: 0, first_index: 0, triangles: lead, bounds: Aabb::EMPTY });
        m.groups.push(MeshGroup {
            object: 0,
            material: 1,
            first_index: 3 * lead,
            triangles: t as u32,
            bounds: Aabb::EMPTY,
        });
        m
    }

    fn sorted_tris(ix: &[u32]) -> Vec<[u32; 3]> {
        let mut v: Vec<[u32; 3]> = ix.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
        v.sort_unstable();
        v
    }

    #[test]
    fn every_triangle_is_in_exactly_one_cluster_of_its_group() {
        let m = grid(64, 5);
        for max in [1u32, 7, 1000, 4096, 8192, 100_000] {
            let c = cluster_mesh(&m, max);
            assert_eq!(c.indices.len(), m.indices.len());
            // The clusters tile each group's range, in order, with no gap or overlap.
            let mut next = 0u32;
            for cl in &c.clusters {
                let g = &m.groups[cl.group as usize];
                assert!(cl.triangles >= 1 && cl.triangles <= max, "max {max}: {}", cl.triangles);
                assert_eq!(cl.first_index, next, "max {max}");
                assert!(g.index_range().contains(&(cl.first_index as usize)));
                assert!(cl.index_range().end <= g.index_range().end);
                next = cl.index_range().end as u32;
                for &v in &c.indices[cl.index_range()] {
                    let p = m.vertices[v as usize].position;
                    assert!((0..3).all(|k| cl.bounds.min[k] <= p[k] && p[k] <= cl.bounds.max[k]));
                }
            }
            assert_eq!(next as usize, m.indices.len());
            // Each group's range holds the same triangles (counted as sorted lists).
            for g in &m.groups {
                assert_eq!(sorted_tris(&c.indices[g.index_range()]), sorted_tris(&m.indices[g.index_range()]));
            }
            let total: u32 = c.clusters.iter().map(|c| c.triangles).sum();
            assert_eq!(total as usize, m.triangle_count());
        }
    }

    #[test]
    fn clusters_of_a_scrambled_grid_are_compact() {
        // 64×64 quads = 8192 triangles in clusters of 512: 16 clusters of 16×16 quads (Z-order
        // blocks of a power-of-two grid), each box 16 m × 16 m (+1 m for the shared edge).
        let m = grid(64, 0);
        let c = cluster_mesh(&m, 512);
        let big: Vec<&Cluster> = c.clusters.iter().filter(|c| c.group == 1).collect();
        assert_eq!(big.len(), 16);
        for cl in big {
            let w = cl.bounds.max[0] - cl.bounds.min[0];
            let h = cl.bounds.max[1] - cl.bounds.min[1];
            assert!(w * h <= 17.0 * 17.0, "a {w} × {h} m cluster");
        }
    }

    #[test]
    fn empty_groups_and_meshes_have_no_clusters_and_a_flat_group_is_one() {
        assert_eq!(cluster_mesh(&Mesh::default(), 10), Clustering::default());
        let mut m = grid(2, 0);
        m.groups.push(MeshGroup { object: 0, material: 0, first_index: 0, triangles: 0, bounds: Aabb::EMPTY });
        let c = cluster_mesh(&m, 1_000);
        assert_eq!(c.clusters.len(), 1);
        assert_eq!(c.indices, m.indices);
        // All vertices at one point: no axis to order by, still every triangle once.
        for v in &mut m.vertices {
            v.position = [3.0, 3.0, 3.0];
        }
        let c = cluster_mesh(&m, 3);
        assert_eq!(c.clusters.iter().map(|c| c.triangles).sum::<u32>(), 8);
    }

    #[test]
    fn morton_interleaves_the_axes() {
        assert_eq!(morton([1.0, 0.0, 0.0], [0.0; 3], [1.0; 3]), 1);
        assert_eq!(morton([0.0, 1.0, 0.0], [0.0; 3], [1.0; 3]), 2);
        assert_eq!(morton([0.0, 0.0, 1.0], [0.0; 3], [1.0; 3]), 4);
        assert_eq!(morton([1023.0; 3], [0.0; 3], [1.0; 3]), (1 << 30) - 1);
        assert_eq!(morton([f32::NAN, -5.0, 1e30], [0.0; 3], [1.0; 3]), spread10(1023) << 2);
    }
}
