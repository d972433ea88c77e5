//! Stanford PLY meshes (Turk 1994; [`header`]): ASCII and binary little and big endian, as
//! Meshroom, COLMAP, CloudCompare and MeshLab write them.
//!
//! Read from the `vertex` element: `x y z`, normals `nx ny nz`, colours `red green blue`
//! (`alpha`) as integers 0–255 or floats 0–1 (`diffuse_red` … too; stored as written, taken to
//! be sRGB-encoded as camera colours are), texture coordinates `s t`, `u v` or
//! `texture_u texture_v` (v = 0 at the image's bottom, as OBJ). From the `face` element:
//! `vertex_indices` or `vertex_index`, lists of any size (triangulated as OBJ's polygons,
//! [`crate::obj::triangulate`]), and MeshLab's per-corner `texcoord` lists (each corner then
//! gets a vertex of its own). `comment TextureFile NAME` (MeshLab) names the texture. Other
//! elements are skipped. A file without faces (a point cloud) is an error.
//!
//! Frame: PLY has no axis convention; positions are read as z-up, like an OBJ with
//! `obj_order = XYZ`, and go through the scene's [`ModelTransform`] (so a y-up scan is placed
//! with `obj_order = XZY`).
//!
//! Hostile files: an element count or list length is checked against the bytes that are left
//! before anything is allocated for it, so a header that lies gives an error, not a huge
//! allocation.

pub(crate) mod header;

use crate::coords::ModelTransform;
use crate::diag::{quote, Error, Result, Warnings};
use crate::model_file::builder::{MeshBuilder, MissingNormals, Part};
use crate::model_file::{FormatMaterial, FormatModel};
use crate::mtl::{MaterialDef, TextureOptions, TextureRef};
use crate::obj::triangulate::{newell_normal, triangulate};
use crate::obj::{ObjCounts, MAX_FACE_CORNERS};
use crate::source::{Bytes, Lookup, Resolver, OUTSIDE};
use header::{Format, Scalar};

/// How to load a PLY file.
#[derive(Debug, Clone, Copy)]
pub struct PlyOptions {
    /// Model → world transform.
    pub transform: ModelTransform,
    /// Ignore the file's normals and compute area-weighted ones.
    pub generate_normals: bool,
}

/// Reads values in the body, ASCII or binary, tracking the place for messages.
struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
    format: Format,
    line: u32,
    file: &'a str,
}

impl Reader<'_> {
    fn left(&self) -> usize {
        self.data.len() - self.pos
    }

    fn err(&self, msg: String) -> Error {
        match self.format {
            Format::Ascii => Error::at(self.file, Some(self.line), None, msg),
            _ => Error::at(self.file, None, None, format!("at byte {}: {msg}", self.pos)),
        }
    }

    fn value(&mut self, t: Scalar) -> Result<f64> {
        match self.format {
            Format::Ascii => {
                while self.pos < self.data.len() && self.data[self.pos].is_ascii_whitespace() {
                    if self.data[self.pos] == b'\n' {
                        self.line += 1;
                    }
                    self.pos += 1;
                }
                let start = self.pos;
                while self.pos < self.data.len() && !self.data[self.pos].is_ascii_whitespace() {
                    self.pos += 1;
                }
                if start == self.pos {
                    return Err(self.err("the file ends before the elements its header declares".to_string()));
                }
                let tok = &self.data[start..self.pos];
                let s = std::str::from_utf8(tok).unwrap_or("");
                s.parse::<f64>().map_err(|_| self.err(format!("`{}` is not a number", crate::diag::quote_bytes(tok))))
            }
            f => {
                let n = t.size();
                if self.left() < n {
                    return Err(self.err("the file ends before the elements its header declares".to_string()));
                }
                let b = &self.data[self.pos..self.pos + n];
                self.pos += n;
                let le = f == Format::LittleEndian;
                macro_rules! num {
                    ($ty:ty) => {{
                        let a = b.try_into().unwrap_or([0; std::mem::size_of::<$ty>()]);
                        (if le { <$ty>::from_le_bytes(a) } else { <$ty>::from_be_bytes(a) }) as f64
                    }};
                }
                Ok(match t {
                    Scalar::I8 => b[0] as i8 as f64,
                    Scalar::U8 => b[0] as f64,
                    Scalar::I16 => num!(i16),
                    Scalar::U16 => num!(u16),
                    Scalar::I32 => num!(i32),
                    Scalar::U32 => num!(u32),
                    Scalar::F32 => num!(f32),
                    Scalar::F64 => num!(f64),
                })
            }
        }
    }

    /// Checks that `count` items of `values` numbers and at least `min_bytes` bytes each (in a
    /// binary file) can still follow.
    fn check_room(&self, count: u64, values: u64, min_bytes: u64, what: &str) -> Result<()> {
        // ASCII: a value takes at least two bytes (a digit and a separator), except the last.
        let per = if self.format == Format::Ascii { values.max(1) * 2 } else { min_bytes.max(1) };
        if count.saturating_mul(per) > self.left() as u64 + 1 {
            return Err(self.err(format!(
                "{what} claims {count} entries, but only {} bytes are left in the file (a header or list count that lies?)",
                self.left()
            )));
        }
        Ok(())
    }
}

/// Loads the PLY `data` of `file`; `base` is its folder relative to the resolver's root (for
/// the texture).
pub fn load_ply(
    file: &str,
    data: &[u8],
    resolver: &Resolver,
    base: &str,
    opts: &PlyOptions,
    warnings: &mut Warnings,
) -> Result<FormatModel> {
    load_ply_with(file, data, &|_| {}, resolver, base, opts, warnings)
}

/// [`load_ply`] of a file's [`Bytes`]: the pages of a memory-mapped file are handed back to the
/// kernel as the body is parsed ([`Bytes::release`]), so a 600 MB scan does not stay resident
/// beside the mesh made of it.
pub fn load_ply_bytes(
    file: &str,
    bytes: &Bytes,
    resolver: &Resolver,
    base: &str,
    opts: &PlyOptions,
    warnings: &mut Warnings,
) -> Result<FormatModel> {
    load_ply_with(file, bytes, &|r| bytes.release(r), resolver, base, opts, warnings)
}

/// Bytes parsed between two [`Bytes::release`] calls.
const RELEASE_STEP: usize = 32 << 20;

/// The triangles of face `f` (vertex ids, checked) appended to `tris`: a triangle as it is
/// (reversed where the transform mirrors), a polygon triangulated as OBJ's are.
fn face_triangles(
    f: &[u32],
    positions: &[[f32; 3]],
    flips: bool,
    tris: &mut Vec<[u32; 3]>,
    corners: &mut Vec<[f32; 3]>,
    local: &mut Vec<[u32; 3]>,
) {
    if f.len() < 3 {
        return;
    }
    if f.len() == 3 {
        tris.push(if flips { [f[0], f[2], f[1]] } else { [f[0], f[1], f[2]] });
        return;
    }
    let mut order: Vec<usize> = (0..f.len()).collect();
    if flips {
        order.reverse();
    }
    corners.clear();
    corners.extend(order.iter().map(|&k| positions[f[k] as usize]));
    local.clear();
    triangulate(corners, newell_normal(corners), local);
    tris.extend(local.iter().map(|tri| tri.map(|c| f[order[c as usize]])));
}

#[allow(clippy::too_many_arguments)]
fn load_ply_with(
    file: &str,
    data: &[u8],
    release: &dyn Fn(std::ops::Range<usize>),
    resolver: &Resolver,
    base: &str,
    opts: &PlyOptions,
    warnings: &mut Warnings,
) -> Result<FormatModel> {
    let h = header::parse(file, data)?;
    let mut r = Reader { data, pos: h.body, format: h.format, line: h.lines + 1, file };
    let t = &opts.transform;
    let mut positions: Vec<[f32; 3]> = Vec::new();
    let mut normals: Vec<[f32; 3]> = Vec::new();
    let mut colors: Vec<[u8; 4]> = Vec::new();
    let mut uvs: Vec<[f32; 2]> = Vec::new();
    // Faces flat: the corners of face f are face_idx[face_start[f]..face_start[f + 1]] (4 bytes
    // a corner and a face instead of a Vec per face); MeshLab's corner texture coordinates
    // parallel to face_idx.
    let mut face_idx: Vec<u32> = Vec::new();
    let mut face_start: Vec<u32> = vec![0];
    let mut corner_uvs: Vec<[f32; 2]> = Vec::new();
    let mut corner_uvs_ok = true;
    let mut tc_seen = false;
    let (mut has_n, mut has_c, mut has_uv) = (false, false, false);
    let mut vertex_seen = false;
    let mut face_seen = false;
    // Faces without corner texture coordinates go straight to triangles (no face lists kept).
    let mut tris: Vec<[u32; 3]> = Vec::new();
    let mut faces_read = 0usize;
    let mut fbuf: Vec<u32> = Vec::new();
    let mut local: Vec<[u32; 3]> = Vec::new();
    let mut corners: Vec<[f32; 3]> = Vec::new();
    let mut released = 0usize;
    for el in &h.elements {
        let min_bytes: u64 = el.properties.iter().map(|p| p.list_count.unwrap_or(p.kind).size() as u64).sum();
        r.check_room(el.count, el.properties.len() as u64, min_bytes, &format!("element `{}`", quote(&el.name)))?;
        let is_vertex = el.name == "vertex" && !vertex_seen;
        let is_face = el.name == "face" && !face_seen;
        if !is_vertex && !is_face {
            warnings.push(crate::diag::Diagnostic::warning(
                file,
                Some(el.line),
                None,
                format!("element `{}` is skipped", quote(&el.name)),
            ));
        }
        let col = |name: &str| el.properties.iter().position(|p| p.name == name && p.list_count.is_none());
        let xyz = [col("x"), col("y"), col("z")];
        let nxyz = [col("nx"), col("ny"), col("nz")];
        let rgba = [
            col("red").or(col("diffuse_red")).or(col("r")),
            col("green").or(col("diffuse_green")).or(col("g")),
            col("blue").or(col("diffuse_blue")).or(col("b")),
            col("alpha").or(col("diffuse_alpha")).or(col("a")),
        ];
        let uv = [col("s").or(col("u")).or(col("texture_u")), col("t").or(col("v")).or(col("texture_v"))];
        let idx_prop = el
            .properties
            .iter()
            .position(|p| (p.name == "vertex_indices" || p.name == "vertex_index") && p.list_count.is_some());
        let tc_prop = el.properties.iter().position(|p| p.name == "texcoord" && p.list_count.is_some());
        if is_vertex {
            vertex_seen = true;
            if xyz.iter().any(Option::is_none) {
                return Err(Error::at(file, Some(el.line), None, "the vertex element has no x, y and z properties"));
            }
            let n = el.count as usize;
            positions.reserve(n);
            has_n = nxyz.iter().all(Option::is_some);
            has_c = rgba[..3].iter().all(Option::is_some);
            has_uv = uv.iter().all(Option::is_some);
        }
        if is_face {
            face_seen = true;
            tc_seen = tc_prop.is_some();
            if idx_prop.is_none() {
                return Err(Error::at(file, Some(el.line), None, "the face element has no vertex_indices list"));
            }
            if tc_seen {
                face_start.reserve(el.count as usize);
                face_idx.reserve(3 * el.count as usize);
            } else {
                tris.reserve(el.count as usize);
            }
        }
        let mut vals: Vec<f64> = vec![0.0; el.properties.len()];
        let mut list_vals: Vec<Vec<f64>> = vec![Vec::new(); el.properties.len()];
        for _ in 0..el.count {
            if r.pos - released > RELEASE_STEP {
                release(released..r.pos);
                released = r.pos;
            }
            for (k, p) in el.properties.iter().enumerate() {
                match p.list_count {
                    None => vals[k] = r.value(p.kind)?,
                    Some(ct) => {
                        let c = r.value(ct)?;
                        if c.is_nan() || c < 0.0 || c.fract() != 0.0 {
                            return Err(r.err(format!("list `{}` has a bad length {c}", quote(&p.name))));
                        }
                        let c = c as u64;
                        if c as usize > MAX_FACE_CORNERS {
                            return Err(r.err(format!(
                                "list `{}` has {c} entries, more than the {MAX_FACE_CORNERS} a face may have",
                                quote(&p.name)
                            )));
                        }
                        r.check_room(c, 1, p.kind.size() as u64, &format!("list `{}`", quote(&p.name)))?;
                        let l = &mut list_vals[k];
                        l.clear();
                        for _ in 0..c {
                            l.push(r.value(p.kind)?);
                        }
                    }
                }
            }
            if is_vertex {
                let g = |c: Option<usize>| c.map_or(0.0, |i| vals[i]);
                let w = t.position([g(xyz[0]), g(xyz[1]), g(xyz[2])]);
                positions.push([w[0] as f32, w[1] as f32, w[2] as f32]);
                if has_n {
                    let w = t.normal([g(nxyz[0]), g(nxyz[1]), g(nxyz[2])]);
                    normals.push([w[0] as f32, w[1] as f32, w[2] as f32]);
                }
                if has_c {
                    let c8 = |c: Option<usize>, d: u8| match c {
                        None => d,
                        Some(i) if el.properties[i].kind.is_int() => vals[i].clamp(0.0, 255.0) as u8,
                        Some(i) => (vals[i].clamp(0.0, 1.0) * 255.0 + 0.5) as u8,
                    };
                    colors.push([c8(rgba[0], 255), c8(rgba[1], 255), c8(rgba[2], 255), c8(rgba[3], 255)]);
                }
                if has_uv {
                    uvs.push([g(uv[0]) as f32, g(uv[1]) as f32]);
                }
            } else if is_face {
                let Some(ip) = idx_prop else { continue };
                let ix = &list_vals[ip];
                if face_idx.len() + ix.len() > u32::MAX as usize {
                    return Err(r.err("more than 2^32 face corners".to_string()));
                }
                fbuf.clear();
                for &v in ix {
                    if v.is_nan() || v < 0.0 || v >= positions.len() as f64 || v.fract() != 0.0 {
                        return Err(r.err(format!(
                            "face {faces_read} names vertex {v}, but the file has {} vertices",
                            positions.len()
                        )));
                    }
                    fbuf.push(v as u32);
                }
                faces_read += 1;
                if tc_prop.is_none() {
                    face_triangles(&fbuf, &positions, t.flips_winding, &mut tris, &mut corners, &mut local);
                    continue;
                }
                face_idx.extend_from_slice(&fbuf);
                face_start.push(face_idx.len() as u32);
                if let Some(tp) = tc_prop {
                    let l = &list_vals[tp];
                    corner_uvs_ok &= l.len() == 2 * ix.len();
                    if corner_uvs_ok {
                        corner_uvs.extend(l.chunks_exact(2).map(|c| [c[0] as f32, c[1] as f32]));
                    }
                }
            }
        }
    }
    release(released..r.pos);
    let face = |f: usize| &face_idx[face_start[f] as usize..face_start[f + 1] as usize];
    let n_faces = face_start.len() - 1;
    if tris.is_empty() && (0..n_faces).all(|f| face(f).len() < 3) {
        return Err(Error::at(
            file,
            None,
            None,
            format!(
                "a point cloud: {} vertices and no faces; scenery3d draws surfaces only (mesh it first, e.g. \
                 Poisson reconstruction in MeshLab or CloudCompare)",
                positions.len()
            ),
        ));
    }
    let counts =
        ObjCounts { positions: positions.len(), texcoords: uvs.len(), normals: normals.len(), faces: 0, lines: 0 };
    let has_corner_uvs = tc_seen && corner_uvs_ok && corner_uvs.len() == face_idx.len();
    let mut part = Part { object: 0, material: 0, ..Default::default() };
    if n_faces > 0 {
        tris.reserve(n_faces);
    }
    for fi in 0..n_faces {
        let f = face(fi);
        if f.len() < 3 {
            continue;
        }
        if f.len() == 3 && !has_corner_uvs {
            tris.push(if t.flips_winding { [f[0], f[2], f[1]] } else { [f[0], f[1], f[2]] });
            continue;
        }
        let mut order: Vec<usize> = (0..f.len()).collect();
        if t.flips_winding {
            order.reverse();
        }
        corners.clear();
        corners.extend(order.iter().map(|&k| positions[f[k] as usize]));
        local.clear();
        triangulate(&corners, newell_normal(&corners), &mut local);
        if has_corner_uvs {
            // Each corner its own vertex: the texture coordinates belong to the face.
            for tri in &local {
                let b = part.positions.len() as u32;
                for &c in tri {
                    let k = order[c as usize];
                    let v = f[k] as usize;
                    part.positions.push(positions[v]);
                    if let Some(n) = normals.get(v) {
                        part.normals.push(*n);
                    }
                    if let Some(c) = colors.get(v) {
                        part.colors.push(*c);
                    }
                    part.uvs.push(corner_uvs[face_start[fi] as usize + k]);
                }
                tris.push([b, b + 1, b + 2]);
            }
        } else {
            tris.extend(local.iter().map(|tri| tri.map(|c| f[order[c as usize]])));
        }
    }
    if !has_corner_uvs {
        part.positions = positions;
        part.normals = normals;
        part.colors = colors;
        part.uvs = uvs;
    } else if part.normals.len() != part.positions.len() {
        part.normals.clear();
    }
    part.triangles = tris;
    // The faces as read are not needed any more: the mesh is built without them.
    drop((face_idx, face_start, corner_uvs));
    let counts = ObjCounts { faces: part.triangles.len(), ..counts };

    // The material: white under vertex colours or a texture, Stellarium's 0.8 grey otherwise.
    let mut images = Vec::new();
    let mut missing_images = Vec::new();
    let mut map_kd = None;
    if let Some(tex) = &h.texture_file {
        match resolver.locate(base, tex) {
            Lookup::Found(l) => {
                map_kd = Some(TextureRef { path: l.display(), options: TextureOptions::default(), line: 0 });
                images.push(l);
            }
            why => {
                let why = if matches!(why, Lookup::Outside) { OUTSIDE } else { "not found" };
                warnings.push(crate::diag::Diagnostic::warning(
                    file,
                    None,
                    None,
                    format!("texture `{}` (comment TextureFile) {why}; the colours are used", quote(tex)),
                ));
                missing_images.push(tex.clone());
            }
        }
    }
    let white = !part.colors.is_empty() || map_kd.is_some();
    let kd = if white { [1.0; 3] } else { [0.8; 3] };
    let def =
        MaterialDef { name: String::new(), file: file.to_string(), kd: Some(kd), map_kd, ..MaterialDef::default() };
    let material =
        FormatMaterial { def, kd: (!images.is_empty()).then_some(0), ke: None, bump: None, alpha_from_texture: true };
    let mut b = MeshBuilder::default();
    b.object(crate::model_file::ModelFormat::stem(file.rsplit('/').next().unwrap_or(file)));
    b.add(part, MissingNormals::Smooth, opts.generate_normals);
    let (mesh, colors) = b.finish();
    Ok(FormatModel { mesh, colors, materials: vec![material], images, missing_images, counts })
}
