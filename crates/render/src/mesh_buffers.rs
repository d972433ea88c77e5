//! The scene's vertex, tangent, colour and index buffers, split into chunks where the mesh
//! exceeds the device's `max_buffer_size`: each chunk holds its own vertices (renumbered) and
//! indices, and each level of each cluster ([`crate::lod`]) becomes one or more (chunk, index
//! range) draws. A mesh that fits is one chunk with the mesh's own vertices and the clustered
//! index list.

use crate::culling::outside;
use crate::device::Gpu;
use crate::lod::{self, ClusteredMesh, LodCluster};
use glam::Vec4;
use scene::mesh::Mesh;
use std::ops::Range;
use wgpu::util::DeviceExt;

/// Bytes of one vertex (position, normal, uv) and of one tangent.
const VERTEX_BYTES: u64 = 32;
const TANGENT_BYTES: u64 = 16;

/// What one chunk holds, before upload: global vertex ids in local order, local indices, and the
/// draws of each index range that falls in it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ChunkPlan {
    /// Global vertex id of each local vertex; empty = the mesh's vertices as they are.
    pub vertex_ids: Vec<u32>,
    /// Triangle indices into the chunk's vertices; empty = the given indices as they are.
    pub indices: Vec<u32>,
    /// (range, index range in this chunk).
    pub draws: Vec<(usize, Range<u32>)>,
}

/// Splits the triangles `indices[r]` of each of `ranges` (over `vertices` vertices) into chunks
/// of at most `max_vertices` vertices and `max_indices` indices. Triangles keep their order and
/// their range; a range may span chunks. Everything fitting is one chunk of the arrays as given.
pub fn plan_chunks(
    indices: &[u32],
    vertices: usize,
    ranges: &[Range<usize>],
    max_vertices: usize,
    max_indices: usize,
) -> Vec<ChunkPlan> {
    let (max_v, max_i) = (max_vertices.max(3), (max_indices / 3 * 3).max(3));
    if vertices <= max_v && indices.len() <= max_i {
        let draws = ranges.iter().enumerate().map(|(k, r)| (k, r.start as u32..r.end as u32)).collect();
        return vec![ChunkPlan { vertex_ids: Vec::new(), indices: Vec::new(), draws }];
    }
    let mut local = vec![u32::MAX; vertices];
    let mut chunks = Vec::new();
    let mut cur = ChunkPlan::default();
    for (gi, g) in ranges.iter().enumerate() {
        let mut start = cur.indices.len() as u32;
        for tri in indices.get(g.clone()).unwrap_or(&[]).chunks_exact(3) {
            let new_vertices = tri.iter().filter(|&&v| local.get(v as usize).is_some_and(|l| *l == u32::MAX)).count();
            if cur.vertex_ids.len() + new_vertices > max_v || cur.indices.len() + 3 > max_i {
                if cur.indices.len() as u32 > start {
                    cur.draws.push((gi, start..cur.indices.len() as u32));
                }
                for &v in &cur.vertex_ids {
                    local[v as usize] = u32::MAX;
                }
                chunks.push(std::mem::take(&mut cur));
                start = 0;
            }
            for &v in tri {
                let Some(slot) = local.get_mut(v as usize) else { continue };
                if *slot == u32::MAX {
                    *slot = cur.vertex_ids.len() as u32;
                    cur.vertex_ids.push(v);
                }
                cur.indices.push(*slot);
            }
        }
        if cur.indices.len() as u32 > start {
            cur.draws.push((gi, start..cur.indices.len() as u32));
        }
    }
    if !cur.indices.is_empty() {
        chunks.push(cur);
    }
    chunks
}

/// One uploaded chunk.
pub struct MeshChunk {
    /// Positions, normals, texture coordinates (32 bytes a vertex).
    pub vertices: wgpu::Buffer,
    /// Tangents (16 bytes a vertex).
    pub tangents: wgpu::Buffer,
    /// Vertex colours (4 bytes a vertex, sRGB-encoded RGBA8; white for vertices past the
    /// scene's list); `None` when the scene has no vertex colours.
    pub colors: Option<wgpu::Buffer>,
    /// Triangle indices.
    pub indices: wgpu::Buffer,
}

/// (chunk, index range in its index buffer): one draw call.
pub type Draw = (usize, Range<u32>);

/// The uploaded mesh.
pub struct MeshBuffers {
    /// The chunks (one unless the mesh exceeds the device's buffer size).
    pub chunks: Vec<MeshChunk>,
    /// The clusters ([`crate::lod`]) with their levels (only level 0 where the mesh is split
    /// into chunks).
    pub clusters: Vec<LodCluster>,
    /// Per material group, its clusters (a range of `clusters`).
    pub group_clusters: Vec<Range<usize>>,
    /// Per cluster, per level: its draws.
    pub draws: Vec<Vec<Vec<Draw>>>,
}

/// What [`MeshBuffers::draw_group_culled`] drew.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Drawn {
    /// Clusters drawn.
    pub clusters: usize,
    /// Clusters outside the planes.
    pub culled: usize,
    /// Triangles drawn.
    pub triangles: u64,
}

impl MeshBuffers {
    /// Uploads `mesh` with `tangents` (one per vertex) and `colors` (one per vertex, sRGB-encoded
    /// RGBA8, `scene::Scene::vertex_colors`; empty = no colour buffer, drawn with the main
    /// pass's colour-less pipelines) in chunks that fit the device, its groups cut into
    /// clusters with levels of detail ([`crate::lod::build_default`]). The index buffer holds
    /// level 0 of every cluster (the mesh's triangles reordered), then the coarser levels;
    /// a mesh that needs several chunks is drawn at level 0 only.
    pub fn upload(gpu: &Gpu, mesh: &Mesh, tangents: &[[f32; 4]], colors: &[[u8; 4]]) -> MeshBuffers {
        let max = gpu.device.limits().max_buffer_size;
        let with_colours = !colors.is_empty();
        let (max_v, max_i) = ((max / VERTEX_BYTES) as usize, (max / 4) as usize);
        let ClusteredMesh { indices, mut clusters, group_clusters } = lod::build_default(mesh, colors, true);
        let fits = mesh.vertices.len() <= max_v && indices.len() <= max_i;
        if !fits {
            for c in &mut clusters {
                c.levels.truncate(1);
            }
        }
        // One range per (cluster, level), flattened.
        let mut ranges = Vec::new();
        for c in &clusters {
            ranges.extend(c.levels.iter().map(|l| l.index_range()));
        }
        let level0 = &indices[..if fits { indices.len() } else { mesh.indices.len().min(indices.len()) }];
        let plans = plan_chunks(level0, mesh.vertices.len(), &ranges, max_v, max_i);
        let d = &gpu.device;
        let buffer = |label: &str, bytes: &[u8], usage| {
            let contents = if bytes.is_empty() { &[0u8; 64][..] } else { bytes };
            d.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents, usage })
        };
        let vertex_bytes = |ids: &mut dyn Iterator<Item = usize>| -> (Vec<u8>, Vec<u8>, Vec<u8>) {
            let mut v = Vec::new();
            let mut t = Vec::new();
            let mut c = Vec::new();
            for i in ids {
                let (Some(x), Some(tg)) = (mesh.vertices.get(i), tangents.get(i)) else { continue };
                for f in x.position.iter().chain(&x.normal).chain(&x.uv) {
                    v.extend_from_slice(&f.to_le_bytes());
                }
                t.extend_from_slice(bytemuck::cast_slice(tg));
                if with_colours {
                    c.extend_from_slice(colors.get(i).unwrap_or(&[255; 4]));
                }
            }
            debug_assert_eq!(v.len() as u64 / VERTEX_BYTES, t.len() as u64 / TANGENT_BYTES);
            (v, t, c)
        };
        let mut flat = vec![Vec::new(); ranges.len()];
        let mut chunks = Vec::with_capacity(plans.len());
        for (k, p) in plans.iter().enumerate() {
            let (v, t, c, i) = if p.vertex_ids.is_empty() {
                let (v, t, c) = vertex_bytes(&mut (0..mesh.vertices.len()));
                (v, t, c, bytemuck::cast_slice(level0))
            } else {
                let (v, t, c) = vertex_bytes(&mut p.vertex_ids.iter().map(|&g| g as usize));
                (v, t, c, bytemuck::cast_slice(&p.indices))
            };
            chunks.push(MeshChunk {
                vertices: buffer("vertices", &v, wgpu::BufferUsages::VERTEX),
                tangents: buffer("tangents", &t, wgpu::BufferUsages::VERTEX),
                colors: with_colours.then(|| buffer("vertex colours", &c, wgpu::BufferUsages::VERTEX)),
                indices: buffer("indices", i, wgpu::BufferUsages::INDEX),
            });
            for (ri, r) in &p.draws {
                if let Some(d) = flat.get_mut(*ri) {
                    d.push((k, r.clone()));
                }
            }
        }
        let mut flat = flat.into_iter();
        let draws =
            clusters.iter().map(|c| c.levels.iter().map(|_| flat.next().unwrap_or_default()).collect()).collect();
        MeshBuffers { chunks, clusters, group_clusters, draws }
    }

    /// True when the mesh was uploaded with vertex colours (slot 2 of the main pass).
    pub fn colours(&self) -> bool {
        self.chunks.first().is_some_and(|c| c.colors.is_some())
    }

    /// Records level `level` of cluster `ci` into `pass`, binding a chunk's buffers when it
    /// changes (`bound` remembers the chunk bound last; `tangents` binds slot 1 (tangents) and
    /// slot 2 (vertex colours, where uploaded) too: the main pass's layout). Returns the
    /// triangles drawn.
    pub fn draw_cluster(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        ci: usize,
        level: usize,
        bound: &mut Option<usize>,
        tangents: bool,
    ) -> u64 {
        let mut triangles = 0;
        for (k, r) in self.draws.get(ci).and_then(|l| l.get(level)).into_iter().flatten() {
            let Some(c) = self.chunks.get(*k) else { continue };
            if *bound != Some(*k) {
                pass.set_vertex_buffer(0, c.vertices.slice(..));
                if tangents {
                    pass.set_vertex_buffer(1, c.tangents.slice(..));
                    if let Some(colors) = &c.colors {
                        pass.set_vertex_buffer(2, colors.slice(..));
                    }
                }
                pass.set_index_buffer(c.indices.slice(..), wgpu::IndexFormat::Uint32);
                *bound = Some(*k);
            }
            pass.draw_indexed(r.clone(), 0, 0..1);
            triangles += (r.end - r.start) as u64 / 3;
        }
        triangles
    }

    /// Records every cluster of group `gi` at level 0 (see [`MeshBuffers::draw_cluster`]).
    pub fn draw_group(&self, pass: &mut wgpu::RenderPass<'_>, gi: usize, bound: &mut Option<usize>, tangents: bool) {
        self.draw_group_culled(pass, gi, bound, tangents, None, &[]);
    }

    /// Records the clusters of group `gi` that are not outside `planes` (all of them for
    /// `None`), cluster `ci` at level `levels[ci]` (level 0 past the end of `levels`): the
    /// shadow pass's casters, at the levels the camera draws them.
    pub fn draw_group_culled(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        gi: usize,
        bound: &mut Option<usize>,
        tangents: bool,
        planes: Option<&[Vec4; 6]>,
        levels: &[usize],
    ) -> Drawn {
        let mut d = Drawn::default();
        for ci in self.group_clusters.get(gi).cloned().unwrap_or(0..0) {
            let Some(c) = self.clusters.get(ci) else { continue };
            if planes.is_some_and(|p| !c.bounds.is_empty() && outside(p, c.bounds.min, c.bounds.max)) {
                d.culled += 1;
                continue;
            }
            d.triangles += self.draw_cluster(pass, ci, levels.get(ci).copied().unwrap_or(0), bound, tangents);
            d.clusters += 1;
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scene::mesh::{MeshGroup, Vertex};

    fn ranges(m: &Mesh) -> Vec<Range<usize>> {
        m.groups.iter().map(|g| g.index_range()).collect()
    }

    /// A strip of `n` triangles over `n + 2` vertices in two groups.
    fn strip(n: u32) -> Mesh {
        let mut m = Mesh::default();
        for i in 0..n + 2 {
            m.vertices.push(Vertex { position: [i as f32, (i % 2) as f32, 0.0], ..Default::default() });
        }
        for i in 0..n {
            m.indices.extend_from_slice(&[i, i + 1, i + 2]);
        }
        let half = n / 2;
        m.groups.push(MeshGroup {
            object: 0,
            material: 0,
            first_index: 0,
            triangles: half,
            bounds: Default::default(),
        });
        m.groups.push(MeshGroup {
            object: 0,
            material: 1,
            first_index: 3 * half,
            triangles: n - half,
            bounds: Default::default(),
        });
        m
    }

    #[test]
    fn a_mesh_that_fits_is_one_chunk_of_its_own_arrays() {
        let m = strip(10);
        let p = plan_chunks(&m.indices, m.vertices.len(), &ranges(&m), 100, 100);
        assert_eq!(p.len(), 1);
        assert!(p[0].vertex_ids.is_empty() && p[0].indices.is_empty());
        assert_eq!(p[0].draws, vec![(0, 0..15), (1, 15..30)]);
    }

    #[test]
    fn a_large_mesh_splits_with_every_triangle_kept_in_its_group() {
        let m = strip(101);
        for (max_v, max_i) in [(7, 1000), (1000, 12), (5, 9)] {
            let plans = plan_chunks(&m.indices, m.vertices.len(), &ranges(&m), max_v, max_i);
            assert!(plans.len() > 1);
            let mut seen: Vec<(usize, [[f32; 3]; 3])> = Vec::new();
            for p in &plans {
                assert!(p.vertex_ids.len() <= max_v && p.indices.len() <= max_i, "{max_v} {max_i}");
                for (g, r) in &p.draws {
                    for t in p.indices[r.start as usize..r.end as usize].chunks(3) {
                        seen.push((*g, [0, 1, 2].map(|k| m.vertices[p.vertex_ids[t[k] as usize] as usize].position)));
                    }
                }
            }
            let want: Vec<(usize, [[f32; 3]; 3])> = m
                .groups
                .iter()
                .enumerate()
                .flat_map(|(gi, g)| {
                    m.indices[g.index_range()].chunks(3).map(move |t| (gi, [0, 1, 2].map(|k| t[k]))).collect::<Vec<_>>()
                })
                .map(|(gi, t)| (gi, t.map(|v| m.vertices[v as usize].position)))
                .collect();
            assert_eq!(seen, want, "limits {max_v}, {max_i}");
        }
    }
}
