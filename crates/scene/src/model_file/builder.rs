//! Appending already-indexed parts (a glTF primitive, a PLY file) to one [`Mesh`]: world-frame
//! positions, normals computed where the file has none, and per-vertex colours.

use crate::aabb::Aabb;
use crate::mesh::{Mesh, MeshGroup, MeshObject, Vertex};

/// Opaque white, the colour of vertices of a part without colours when another part has them.
pub const WHITE: [u8; 4] = [255; 4];

/// One indexed piece of geometry with one material, in the world frame.
#[derive(Debug, Default)]
pub(crate) struct Part {
    /// Index into the mesh's objects ([`MeshBuilder::object`]).
    pub object: usize,
    /// Index into the model's materials.
    pub material: usize,
    /// Positions, world frame, metres.
    pub positions: Vec<[f32; 3]>,
    /// Normals, world frame (any length), one per position, or empty: computed.
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates in OBJ's convention (v = 0 at the image's bottom), or empty.
    pub uvs: Vec<[f32; 2]>,
    /// sRGB-encoded RGBA colours, one per position, or empty.
    pub colors: Vec<[u8; 4]>,
    /// Triangles, counter-clockwise front faces in the world frame; every index is below
    /// `positions.len()` (the loaders check).
    pub triangles: Vec<[u32; 3]>,
}

/// How normals are made for a part without them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum MissingNormals {
    /// Area-weighted vertex normals over the shared vertices (PLY scans).
    Smooth,
    /// One normal per triangle, vertices unshared (glTF 2.0 §3.7.2.1: "client implementations
    /// MUST calculate flat normals"), for materials whose normal maps need tangents.
    Flat,
    /// Flat too, but the vertices stay shared with a zero normal: the renderer takes the face
    /// normal from the screen derivatives of the position (a third of the vertices of `Flat`:
    /// 16 instead of 96 bytes a triangle for a scan).
    Derived,
}

/// Builds a [`Mesh`] from parts.
#[derive(Debug, Default)]
pub(crate) struct MeshBuilder {
    mesh: Mesh,
    colors: Vec<[u8; 4]>,
}

impl MeshBuilder {
    /// Adds a named object; returns its index.
    pub fn object(&mut self, name: &str) -> usize {
        self.mesh.objects.push(MeshObject { name: name.to_string(), bounds: Aabb::EMPTY });
        self.mesh.objects.len() - 1
    }

    /// Number of triangles so far.
    pub fn triangles(&self) -> usize {
        self.mesh.indices.len() / 3
    }

    /// Appends a part. Normals the part lacks are made as `missing` says; `generate` ignores
    /// the part's normals and computes smooth ones over its shared vertices (scenery3d.ini's
    /// `scenery_generate_normals`: for a large glTF scan without normals, a third of the
    /// vertices flat normals would take).
    pub fn add(&mut self, mut part: Part, mut missing: MissingNormals, generate: bool) {
        if part.triangles.is_empty() {
            return;
        }
        if generate {
            part.normals.clear();
            missing = MissingNormals::Smooth;
        }
        if part.normals.is_empty() && missing == MissingNormals::Flat {
            self.add_flat(part);
            return;
        }
        let derived = part.normals.is_empty() && missing == MissingNormals::Derived;
        // Written straight into the mesh, each of the part's arrays dropped once it is used
        // (a 30 M-triangle scan: the part's positions, normals and triangles never live beside
        // all of the mesh's arrays; the smooth normals are summed in the vertices themselves).
        let smooth = part.normals.is_empty() && !derived;
        let base = self.mesh.vertices.len() as u32;
        let n = part.positions.len();
        if !part.colors.is_empty() && self.colors.len() < self.mesh.vertices.len() {
            self.colors.resize(self.mesh.vertices.len(), WHITE);
        }
        self.mesh.vertices.reserve(n);
        let normals = std::mem::take(&mut part.normals);
        let uvs = std::mem::take(&mut part.uvs);
        for (i, &position) in part.positions.iter().enumerate() {
            self.mesh.vertices.push(Vertex {
                position,
                normal: if smooth { [0.0; 3] } else { normals.get(i).copied().unwrap_or([0.0; 3]) },
                uv: uvs.get(i).copied().unwrap_or([0.0; 2]),
            });
        }
        drop((normals, uvs));
        drop(std::mem::take(&mut part.positions));
        let colors = std::mem::take(&mut part.colors);
        if !colors.is_empty() {
            if self.colors.is_empty() && base == 0 {
                self.colors = colors;
            } else {
                self.colors.extend_from_slice(&colors);
            }
            self.colors.resize(self.mesh.vertices.len(), WHITE);
        } else if !self.colors.is_empty() {
            self.colors.resize(self.mesh.vertices.len(), WHITE);
        }
        let own = &mut self.mesh.vertices[base as usize..];
        if smooth {
            // Area-weighted: the sum of the face normals around each vertex.
            for t in &part.triangles {
                let f = face_normal(t.map(|i| own[i as usize].position));
                for &i in t {
                    let a = &mut own[i as usize].normal;
                    a[0] += f[0];
                    a[1] += f[1];
                    a[2] += f[2];
                }
            }
        }
        if !derived {
            for v in own.iter_mut() {
                v.normal = unit_or_up(v.normal);
            }
        }
        // Bounds of the vertices the triangles use (a part's unused vertices do not count).
        let mut bounds = Aabb::EMPTY;
        for t in &part.triangles {
            for &i in t {
                bounds.add(own[i as usize].position);
            }
        }
        let first_index = self.mesh.indices.len() as u32;
        let count = part.triangles.len() as u32;
        let tris = std::mem::take(&mut part.triangles);
        if self.mesh.indices.is_empty() && base == 0 {
            // The first part's triangles become the index list without a copy.
            self.mesh.indices = tris.into_flattened();
        } else {
            self.mesh.indices.reserve(tris.len() * 3);
            self.mesh.indices.extend(tris.iter().flatten().map(|&i| base + i));
        }
        self.push_group(part.object, part.material, count, first_index, bounds);
    }

    /// Appends a part without normals with three vertices of its own for every triangle, each
    /// carrying the face normal, written straight into the mesh.
    fn add_flat(&mut self, part: Part) {
        if !part.colors.is_empty() && self.colors.len() < self.mesh.vertices.len() {
            self.colors.resize(self.mesh.vertices.len(), WHITE);
        }
        let coloured = !part.colors.is_empty() || !self.colors.is_empty();
        let m = part.triangles.len() * 3;
        self.mesh.vertices.reserve(m);
        self.mesh.indices.reserve(m);
        if coloured {
            self.colors.reserve(m);
        }
        let first_index = self.mesh.indices.len() as u32;
        let mut bounds = Aabb::EMPTY;
        for t in &part.triangles {
            let c = t.map(|i| part.positions[i as usize]);
            let normal = unit_or_up(face_normal(c));
            for (k, &i) in t.iter().enumerate() {
                bounds.add(c[k]);
                self.mesh.indices.push(self.mesh.vertices.len() as u32);
                let uv = part.uvs.get(i as usize).copied().unwrap_or([0.0; 2]);
                self.mesh.vertices.push(Vertex { position: c[k], normal, uv });
                if coloured {
                    self.colors.push(part.colors.get(i as usize).copied().unwrap_or(WHITE));
                }
            }
        }
        self.push_group(part.object, part.material, part.triangles.len() as u32, first_index, bounds);
    }

    fn push_group(&mut self, object: usize, material: usize, triangles: u32, first_index: u32, bounds: Aabb) {
        if let Some(o) = self.mesh.objects.get_mut(object) {
            o.bounds = o.bounds.union(&bounds);
        }
        self.mesh.bounds = self.mesh.bounds.union(&bounds);
        self.mesh.groups.push(MeshGroup { object, material, first_index, triangles, bounds });
    }

    /// The mesh and its colours (one per vertex, or empty when no part had any).
    pub fn finish(self) -> (Mesh, Vec<[u8; 4]>) {
        (self.mesh, self.colors)
    }
}

/// The cross product of a triangle's edges (twice its area, along its front normal).
fn face_normal(c: [[f32; 3]; 3]) -> [f32; 3] {
    let u = [c[1][0] - c[0][0], c[1][1] - c[0][1], c[1][2] - c[0][2]];
    let v = [c[2][0] - c[0][0], c[2][1] - c[0][1], c[2][2] - c[0][2]];
    [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
}

/// `n` normalised, or +z where it has no direction (a degenerate face, a NaN).
fn unit_or_up(n: [f32; 3]) -> [f32; 3] {
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if l > 1e-30 && l.is_finite() {
        [n[0] / l, n[1] / l, n[2] / l]
    } else {
        [0.0, 0.0, 1.0]
    }
}

/// Linear [0, 1] → sRGB-encoded 8 bits (IEC 61966-2-1).
pub fn linear_to_srgb8(c: f32) -> u8 {
    let c = if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) };
    let s = if c <= 0.003_130_8 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0 + 0.5) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_encoding_matches_the_standard() {
        // IEC 61966-2-1 reference points: 0 → 0, 1 → 255, 0.5 linear → 0.7354 → 188, 0.2159 → 0.5020 → 128.
        assert_eq!(linear_to_srgb8(0.0), 0);
        assert_eq!(linear_to_srgb8(1.0), 255);
        assert_eq!(linear_to_srgb8(0.5), 188);
        assert_eq!(linear_to_srgb8(0.2159), 128);
        assert_eq!(linear_to_srgb8(f32::NAN), 0);
        assert_eq!(linear_to_srgb8(7.0), 255);
    }

    #[test]
    fn colours_are_filled_with_white_for_parts_without_them() {
        let tri = || Part {
            positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            triangles: vec![[0, 1, 2]],
            ..Default::default()
        };
        let mut b = MeshBuilder::default();
        b.object("a");
        b.add(tri(), MissingNormals::Smooth, false);
        b.add(Part { colors: vec![[1, 2, 3, 4]; 3], ..tri() }, MissingNormals::Flat, false);
        b.add(tri(), MissingNormals::Smooth, false);
        let (mesh, colors) = b.finish();
        assert_eq!(mesh.vertices.len(), 9);
        assert_eq!(colors.len(), 9);
        assert_eq!(colors[0], WHITE);
        assert_eq!(colors[3], [1, 2, 3, 4]);
        assert_eq!(colors[8], WHITE);
        assert_eq!(mesh.vertices[4].normal, [0.0, 0.0, 1.0]);
        assert_eq!(mesh.groups.len(), 3);
        assert_eq!(mesh.indices[3..6], [3, 4, 5]);
    }
}
