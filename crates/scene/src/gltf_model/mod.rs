//! glTF 2.0 and GLB models (Khronos glTF 2.0 specification, 2021) through the `gltf` crate's
//! JSON model, with our own bounds-checked buffer reading ([`accessor`]).
//!
//! Read: the default scene's node hierarchy with its transforms (§3.5, TRS or matrix, composed
//! in `f64`), every primitive mode that makes triangles (TRIANGLES, TRIANGLE_STRIP and
//! TRIANGLE_FAN converted to lists, §3.7.2.1; POINTS and LINES* skipped with a warning),
//! indexed and not, POSITION, NORMAL, TEXCOORD_n, COLOR_0 (linear, stored sRGB-encoded),
//! KHR_mesh_quantization (normalised and integer attributes), sparse accessors,
//! KHR_texture_transform (baked into the texture coordinates of the primitive, from the base
//! colour slot), KHR_materials_emissive_strength, metallic-roughness materials ([`material`]);
//! buffers and images in the GLB BIN chunk, in `data:` URIs ([`uri`]) or in files beside the
//! model, found through the scene's [`Resolver`] (confined to the scene folder as OBJ's names
//! are). A required extension other than those is an error naming it. Skins and morph targets
//! are drawn in the static pose (the nodes' own transforms, no joint matrices, no morph
//! weights), with a warning; animations are not played.
//!
//! Frame: glTF's +Y up, metres, mapped as Blender's importer maps it, (x, y, z) → (x, −z, y),
//! then the scene's [`ModelTransform`].

mod accessor;
mod material;
mod uri;

use crate::coords::{ModelTransform, ObjOrder};
use crate::diag::{quote, Diagnostic, Error, Result, Warnings};
use crate::model_file::builder::{linear_to_srgb8, MeshBuilder, MissingNormals, Part};
use crate::model_file::{FormatMaterial, FormatModel};
use crate::obj::ObjCounts;
use crate::source::{Bytes, Located, Lookup, ReadLimits, Resolver, OUTSIDE};
use glam::{DMat3, DMat4, DQuat, DVec3, DVec4};
use gltf::mesh::Mode;
use std::collections::HashMap;
use std::sync::Arc;

/// The extensions a file may require (`extensionsRequired`) and still load.
pub const SUPPORTED_REQUIRED: &[&str] =
    &["KHR_mesh_quantization", "KHR_texture_transform", "KHR_materials_emissive_strength"];

/// The most triangles a glTF model may make once its meshes are instanced by its nodes
/// (2^28): instancing multiplies geometry beyond what the file's size bounds.
pub const MAX_TRIANGLES: usize = 1 << 28;

/// How to load a glTF file.
#[derive(Debug, Clone, Copy)]
pub struct GltfOptions {
    /// The scene's transform, applied after glTF's y-up → z-up map.
    pub transform: ModelTransform,
    /// Ignore the file's normals and compute them.
    pub generate_normals: bool,
    /// Limits on reading external buffers.
    pub read_limits: ReadLimits,
}

/// Loads the glTF JSON or GLB `bytes` of `file` (shown in messages); `base` is the model's
/// folder relative to the resolver's root, for external buffers and images.
pub fn load_gltf(
    file: &str,
    bytes: &[u8],
    resolver: &Resolver,
    base: &str,
    opts: &GltfOptions,
    warnings: &mut Warnings,
) -> Result<FormatModel> {
    load_gltf_with(file, bytes, &|| {}, resolver, base, opts, warnings)
}

/// [`load_gltf`] of a file's [`Bytes`]: the pages of a memory-mapped GLB are handed back to the
/// kernel after each primitive is read ([`Bytes::release`]; read again from the file if another
/// primitive needs them), so the file does not stay resident beside the mesh made of it.
pub fn load_gltf_bytes(
    file: &str,
    bytes: &Bytes,
    resolver: &Resolver,
    base: &str,
    opts: &GltfOptions,
    warnings: &mut Warnings,
) -> Result<FormatModel> {
    load_gltf_with(file, bytes, &|| bytes.release(0..bytes.len()), resolver, base, opts, warnings)
}

#[allow(clippy::too_many_arguments)]
fn load_gltf_with(
    file: &str,
    bytes: &[u8],
    release: &dyn Fn(),
    resolver: &Resolver,
    base: &str,
    opts: &GltfOptions,
    warnings: &mut Warnings,
) -> Result<FormatModel> {
    let err = |msg: String| Error::at(file, None, None, msg);
    let doc = parse_document(file, bytes)?;
    let (document, blob) = (doc.document, doc.blob);
    let buffers = load_buffers(file, &document, blob, resolver, base, opts.read_limits)?;

    // The nodes to draw, with their global matrices.
    let scene = document.default_scene().or_else(|| document.scenes().next());
    let mut roots: Vec<gltf::Node> = match &scene {
        Some(s) => s.nodes().collect(),
        None => Vec::new(),
    };
    if scene.is_none() {
        // No scene: every node without a parent (the specification leaves this to the loader).
        let mut has_parent = vec![false; document.nodes().len()];
        for n in document.nodes() {
            for c in n.children() {
                has_parent[c.index()] = true;
            }
        }
        roots = document.nodes().filter(|n| !has_parent[n.index()]).collect();
    }
    let to_zup = DMat4::from_mat3(ObjOrder::Xzy.matrix());
    let scene_m = opts.transform.matrix * to_zup;
    let mut visited = vec![false; document.nodes().len()];
    let mut stack: Vec<(gltf::Node, DMat4)> = roots.into_iter().rev().map(|n| (n, scene_m)).collect();

    let mut ctx = Ctx {
        file,
        release,
        buffers: &buffers,
        builder: MeshBuilder::default(),
        materials: Vec::new(),
        material_of: HashMap::new(),
        images: Vec::new(),
        image_of: HashMap::new(),
        missing_images: Vec::new(),
        document: &document,
        resolver,
        base,
        counts: ObjCounts::default(),
        warned: Vec::new(),
        generate_normals: opts.generate_normals,
        warnings,
    };
    while let Some((node, parent)) = stack.pop() {
        if std::mem::replace(&mut visited[node.index()], true) {
            return Err(err(format!(
                "node {} is reached twice in the node hierarchy (a node may have one parent only, §3.5.1)",
                node.index()
            )));
        }
        let global = parent * local_matrix(&node);
        if let Some(mesh) = node.mesh() {
            if node.skin().is_some() {
                ctx.warn_once(
                    "skin",
                    "skinned meshes are drawn in their static pose (node transforms only); animations are not played",
                );
            }
            let name =
                node.name().or(mesh.name()).map(str::to_string).unwrap_or_else(|| format!("node {}", node.index()));
            let object = ctx.builder.object(&name);
            for prim in mesh.primitives() {
                ctx.primitive(&prim, object, &global, mesh.index())?;
            }
        }
        for c in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((c, global));
        }
    }
    if document.animations().next().is_some() {
        ctx.warn_once("anim", "the file's animations are not played; the static pose is drawn");
    }
    let counts = ctx.counts;
    let (mesh, colors) = ctx.builder.finish();
    Ok(FormatModel {
        mesh,
        colors,
        materials: ctx.materials,
        images: ctx.images,
        missing_images: ctx.missing_images,
        counts,
    })
}

struct Doc<'a> {
    document: gltf::Document,
    /// The GLB's BIN chunk, borrowed from the file.
    blob: Option<&'a [u8]>,
}

/// The JSON and BIN chunks of a GLB file (glTF 2.0 §4.4: a 12-byte header `glTF`, version 2,
/// total length; chunks of (length, type, data), JSON first), with every length checked.
fn split_glb<'a>(file: &str, bytes: &'a [u8]) -> Result<(&'a [u8], Option<&'a [u8]>)> {
    let err = |msg: String| Error::at(file, None, None, msg);
    let word = |at: usize| bytes.get(at..at + 4).map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]) as usize);
    let (Some(version), Some(total)) = (word(4), word(8)) else {
        return Err(err(format!("truncated GLB: {} bytes, fewer than its 12-byte header", bytes.len())));
    };
    if version != 2 {
        return Err(err(format!("GLB version {version}; only glTF 2.0 (version 2) is read")));
    }
    if total > bytes.len() {
        return Err(err(format!("truncated GLB: its header says {total} bytes, the file has {}", bytes.len())));
    }
    let mut chunks: Vec<(u32, &[u8])> = Vec::new();
    let mut at = 12usize;
    while at + 8 <= total {
        let (Some(len), Some(kind)) = (word(at), word(at + 4)) else { break };
        let start = at + 8;
        let end = start.checked_add(len).filter(|&e| e <= total).ok_or_else(|| {
            err(format!("truncated GLB: a chunk of {len} bytes at byte {at} runs past the file's {total} bytes"))
        })?;
        chunks.push((kind as u32, &bytes[start..end]));
        at = end.next_multiple_of(4);
    }
    let json = match chunks.first() {
        Some((0x4E4F_534A, j)) => *j,
        _ => return Err(err("not a valid GLB file: its first chunk is not JSON".to_string())),
    };
    let bin = chunks.get(1).filter(|(k, _)| *k == 0x004E_4942).map(|(_, b)| *b);
    Ok((json, bin))
}

/// Parses and validates the document: GLB container or JSON, required extensions, indices.
fn parse_document<'a>(file: &str, bytes: &'a [u8]) -> Result<Doc<'a>> {
    let err = |line: Option<u32>, col: Option<u32>, msg: String| Error::at(file, line, col, msg);
    let first = bytes.iter().copied().find(|b| !b.is_ascii_whitespace());
    if !bytes.starts_with(b"glTF") && first != Some(b'{') {
        return Err(err(
            None,
            None,
            format!(
                "neither a GLB file (magic `glTF`) nor glTF JSON: starts with `{}`",
                crate::diag::quote_bytes(&bytes[..bytes.len().min(16)])
            ),
        ));
    }
    // Required extensions first, from the raw JSON: a Draco or meshopt file is refused by the
    // extension's name even where the rest does not deserialise without it.
    if let Some(names) = required_extensions(bytes) {
        check_required(file, &names)?;
    }
    let (json_bytes, blob) = if bytes.starts_with(b"glTF") { split_glb(file, bytes)? } else { (bytes, None) };
    let g = gltf::Gltf::from_slice_without_validation(json_bytes).map_err(|e| match e {
        gltf::Error::Deserialize(j) => {
            err(Some(j.line() as u32), Some(j.column() as u32), format!("not valid glTF JSON: {j}"))
        }
        gltf::Error::Binary(b) => err(None, None, format!("not a valid GLB file: {b}")),
        other => err(None, None, format!("not a valid glTF file: {other}")),
    })?;
    let mut json = g.document.into_json();
    check_required(file, &json.extensions_required)?;
    json.extensions_required.clear();
    // gltf-json 1.4's validation indexes the accessors by a primitive's POSITION before it
    // checks the index (mesh.rs, primitive_validate_hook): an index past the list would panic
    // there, so every attribute's accessor index is checked first.
    for (mi, m) in json.meshes.iter().enumerate() {
        for (pi, p) in m.primitives.iter().enumerate() {
            if let Some(bad) = p.attributes.values().find(|a| a.value() >= json.accessors.len()) {
                return Err(err(
                    None,
                    None,
                    format!(
                        "invalid glTF: mesh {mi} primitive {pi} names accessor {}, but the file has {}",
                        bad.value(),
                        json.accessors.len()
                    ),
                ));
            }
        }
    }
    let document = gltf::Document::from_json(json).map_err(|e| match e {
        gltf::Error::Validation(list) => {
            let shown: Vec<String> = list.iter().take(5).map(|(p, e)| format!("{p}: {e}")).collect();
            let more = if list.len() > 5 { format!(" (and {} more)", list.len() - 5) } else { String::new() };
            err(None, None, format!("invalid glTF: {}{more}", quote(&shown.join("; "))))
        }
        other => err(None, None, format!("invalid glTF: {other}")),
    })?;
    Ok(Doc { document, blob })
}

/// `extensionsRequired` of the JSON (the GLB's JSON chunk, or the whole file), when it parses.
fn required_extensions(bytes: &[u8]) -> Option<Vec<String>> {
    let json = if bytes.starts_with(b"glTF") {
        let len = u32::from_le_bytes(bytes.get(12..16)?.try_into().ok()?) as usize;
        bytes.get(20..20usize.checked_add(len)?)?
    } else {
        bytes
    };
    let v: serde_json::Value = serde_json::from_slice(json).ok()?;
    let list = v.get("extensionsRequired")?.as_array()?;
    Some(list.iter().filter_map(|e| e.as_str().map(str::to_string)).collect())
}

/// An error naming the required extensions that are not supported.
fn check_required(file: &str, required: &[String]) -> Result<()> {
    let names: Vec<String> =
        required.iter().filter(|e| !SUPPORTED_REQUIRED.contains(&e.as_str())).map(|e| explain_extension(e)).collect();
    if names.is_empty() {
        return Ok(());
    }
    Err(Error::at(
        file,
        None,
        None,
        format!(
            "requires glTF extension{} that scenery3d does not support: {} (supported: {})",
            if names.len() > 1 { "s" } else { "" },
            names.join("; "),
            SUPPORTED_REQUIRED.join(", ")
        ),
    ))
}

/// What a required extension is and what to do about it.
fn explain_extension(name: &str) -> String {
    let hint = match name {
        "KHR_draco_mesh_compression" => " (Draco-compressed geometry; decompress it, e.g. `gltf-transform copy`)",
        "EXT_meshopt_compression" => " (meshoptimizer-compressed buffers; decompress it, e.g. `gltfpack -noq`)",
        "KHR_texture_basisu" => " (KTX2/Basis textures; convert them to PNG or JPEG)",
        "EXT_texture_webp" => " (WebP textures; convert them to PNG or JPEG)",
        _ => "",
    };
    format!("{}{hint}", quote(name))
}

/// The buffers' bytes: the GLB BIN chunk, `data:` URIs, files beside the model.
fn load_buffers<'a>(
    file: &str,
    document: &gltf::Document,
    mut blob: Option<&'a [u8]>,
    resolver: &Resolver,
    base: &str,
    limits: ReadLimits,
) -> Result<Vec<accessor::Buf<'a>>> {
    let err = |msg: String| Error::at(file, None, None, msg);
    let mut out = Vec::with_capacity(document.buffers().len());
    for b in document.buffers() {
        let data = match b.source() {
            gltf::buffer::Source::Bin => accessor::Buf::Slice(blob.take().ok_or_else(|| {
                err(format!("buffer {} refers to the GLB BIN chunk, which the file does not have", b.index()))
            })?),
            gltf::buffer::Source::Uri(u) => match uri::data_uri(u) {
                Some(r) => accessor::Buf::Owned(r.map_err(|m| err(format!("buffer {}: {m}", b.index())))?),
                None => {
                    let name = uri::percent_decode(u);
                    match resolver.locate(base, &name) {
                        Lookup::Found(loc) => accessor::Buf::File(loc.read(limits)?),
                        Lookup::Missing => {
                            return Err(err(format!(
                                "buffer {} file `{}` not found (looked for {})",
                                b.index(),
                                quote(&name),
                                quote(&resolver.display_of(&join(base, &name)))
                            )))
                        }
                        Lookup::Outside => {
                            return Err(err(format!("buffer {} file `{}` {OUTSIDE}", b.index(), quote(&name))))
                        }
                    }
                }
            },
        };
        if data.len() < b.length() {
            return Err(err(format!(
                "buffer {} has {} bytes, but its byteLength says {} (truncated file?)",
                b.index(),
                data.len(),
                b.length()
            )));
        }
        out.push(data);
    }
    Ok(out)
}

fn join(base: &str, name: &str) -> String {
    if base.is_empty() {
        name.to_string()
    } else {
        format!("{base}/{name}")
    }
}

/// A node's local matrix (TRS composed in f64, or its matrix).
fn local_matrix(node: &gltf::Node) -> DMat4 {
    match node.transform() {
        gltf::scene::Transform::Matrix { matrix } => DMat4::from_cols_array_2d(&matrix.map(|c| c.map(|v| v as f64))),
        gltf::scene::Transform::Decomposed { translation: t, rotation: r, scale: s } => {
            let q = DQuat::from_xyzw(r[0] as f64, r[1] as f64, r[2] as f64, r[3] as f64);
            let q = if q.length_squared() > 0.0 { q.normalize() } else { DQuat::IDENTITY };
            DMat4::from_scale_rotation_translation(
                DVec3::new(s[0] as f64, s[1] as f64, s[2] as f64),
                q,
                DVec3::new(t[0] as f64, t[1] as f64, t[2] as f64),
            )
        }
    }
}

struct Ctx<'a> {
    file: &'a str,
    /// Hands the file's pages back to the kernel (after a primitive's accessors are read).
    release: &'a dyn Fn(),
    buffers: &'a [accessor::Buf<'a>],
    builder: MeshBuilder,
    materials: Vec<FormatMaterial>,
    material_of: HashMap<Option<usize>, usize>,
    images: Vec<Located>,
    image_of: HashMap<usize, Option<usize>>,
    missing_images: Vec<String>,
    document: &'a gltf::Document,
    resolver: &'a Resolver,
    base: &'a str,
    counts: ObjCounts,
    warned: Vec<&'static str>,
    generate_normals: bool,
    warnings: &'a mut Warnings,
}

impl Ctx<'_> {
    fn warn_once(&mut self, key: &'static str, msg: &str) {
        if !self.warned.contains(&key) {
            self.warned.push(key);
            self.warnings.push(Diagnostic::warning(self.file, None, None, msg));
        }
    }

    fn err(&self, mesh: usize, prim: usize, msg: String) -> Error {
        Error::at(self.file, None, None, format!("mesh {mesh} primitive {prim}: {msg}"))
    }

    /// Appends one primitive of a node with global matrix `m` (model → world).
    fn primitive(&mut self, prim: &gltf::Primitive, object: usize, m: &DMat4, mesh: usize) -> Result<()> {
        let pi = prim.index();
        match prim.mode() {
            Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan => {}
            Mode::Points => {
                self.warn_once("points", "POINTS primitives are not drawn (only triangles are)");
                return Ok(());
            }
            Mode::Lines | Mode::LineLoop | Mode::LineStrip => {
                self.warn_once("lines", "LINES primitives are not drawn (only triangles are)");
                return Ok(());
            }
        }
        if prim.morph_targets().next().is_some() {
            self.warn_once("morph", "morph targets are not applied; the base shape is drawn");
        }
        let Some(pos_acc) = prim.get(&gltf::Semantic::Positions) else {
            self.warn_once("nopos", "a primitive without POSITION is skipped");
            return Ok(());
        };
        let at = |e: String, what: &str, acc: &gltf::Accessor| format!("{what} (accessor {}): {e}", acc.index());
        let raw_pos = accessor::read_vec::<3>(&pos_acc, self.buffers)
            .map_err(|e| self.err(mesh, pi, at(e, "POSITION", &pos_acc)))?;
        let n = raw_pos.len();
        let det = DMat3::from_mat4(*m).determinant();
        let normal_m =
            if det.abs() > 1e-300 { DMat3::from_mat4(*m).inverse().transpose() } else { DMat3::from_mat4(*m) };
        let positions: Vec<[f32; 3]> = raw_pos
            .iter()
            .map(|p| {
                let v = *m * DVec4::new(p[0] as f64, p[1] as f64, p[2] as f64, 1.0);
                [v.x as f32, v.y as f32, v.z as f32]
            })
            .collect();
        drop(raw_pos);
        // A large primitive (a scan): the mapped file's pages go back to the kernel after each
        // accessor is read (read again from the file if another one needs them).
        let big = n > 1 << 18;
        let release = || {
            if big {
                (self.release)();
            }
        };
        release();
        let mut normals = Vec::new();
        if let Some(acc) = prim.get(&gltf::Semantic::Normals) {
            let raw =
                accessor::read_vec::<3>(&acc, self.buffers).map_err(|e| self.err(mesh, pi, at(e, "NORMAL", &acc)))?;
            if raw.len() != n {
                return Err(self.err(mesh, pi, format!("NORMAL has {} elements, POSITION {n}", raw.len())));
            }
            normals = raw
                .iter()
                .map(|v| {
                    let w = normal_m * DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64);
                    [w.x as f32, w.y as f32, w.z as f32]
                })
                .collect();
            self.counts.normals += n;
            release();
        }
        let material = self.material_index(prim)?;
        // The texture coordinates of the base colour slot (else emissive, else normal map),
        // with its KHR_texture_transform, then flipped to OBJ's v (0 at the image's bottom).
        let mat = prim.material();
        let pbr = mat.pbr_metallic_roughness();
        let tf = pbr
            .base_color_texture()
            .or_else(|| mat.emissive_texture())
            .map(|i| material::UvTransform::of(&i))
            .or_else(|| {
                mat.normal_texture()
                    .map(|t| material::UvTransform { m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], set: t.tex_coord() })
            })
            .unwrap_or(material::UvTransform { m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], set: 0 });
        let mut uvs = Vec::new();
        if let Some(acc) = prim.get(&gltf::Semantic::TexCoords(tf.set)) {
            let raw =
                accessor::read_vec::<2>(&acc, self.buffers).map_err(|e| self.err(mesh, pi, at(e, "TEXCOORD", &acc)))?;
            if raw.len() != n {
                return Err(self.err(
                    mesh,
                    pi,
                    format!("TEXCOORD_{} has {} elements, POSITION {n}", tf.set, raw.len()),
                ));
            }
            uvs = raw
                .iter()
                .map(|uv| {
                    let [u, v] = tf.apply(*uv);
                    [u, 1.0 - v]
                })
                .collect();
            self.counts.texcoords += n;
            release();
        }
        let mut colors = Vec::new();
        if let Some(acc) = prim.get(&gltf::Semantic::Colors(0)) {
            let (raw, dims) =
                accessor::read(&acc, self.buffers).map_err(|e| self.err(mesh, pi, at(e, "COLOR_0", &acc)))?;
            if dims < 3 || raw.len() != n * dims {
                return Err(self.err(mesh, pi, format!("COLOR_0 must be {n} RGB or RGBA elements")));
            }
            colors = raw
                .chunks_exact(dims)
                .map(|c| {
                    let a = if dims == 4 { (c[3].clamp(0.0, 1.0) * 255.0 + 0.5) as u8 } else { 255 };
                    [linear_to_srgb8(c[0]), linear_to_srgb8(c[1]), linear_to_srgb8(c[2]), a]
                })
                .collect();
            release();
        }
        let indices: Vec<u32> = match prim.indices() {
            Some(acc) => {
                let ix = accessor::read_indices(&acc, self.buffers)
                    .map_err(|e| self.err(mesh, pi, at(e, "indices", &acc)))?;
                if let Some((k, bad)) = ix.iter().enumerate().find(|(_, &i)| i as usize >= n) {
                    return Err(self.err(
                        mesh,
                        pi,
                        format!(
                            "index {bad} (element {k} of accessor {}) is out of range: the primitive has {n} vertices",
                            acc.index()
                        ),
                    ));
                }
                ix
            }
            None => (0..n as u32).collect(),
        };
        let flip = det < 0.0;
        if prim.mode() == Mode::Triangles && indices.len() % 3 != 0 {
            self.warn_once("rest", "a TRIANGLES primitive's index count is not a multiple of 3; the rest is ignored");
        }
        release();
        let mut triangles = to_triangles(prim.mode(), indices);
        if flip {
            for t in &mut triangles {
                t.swap(1, 2);
            }
        }
        if self.builder.triangles() + triangles.len() > MAX_TRIANGLES {
            return Err(Error::at(
                self.file,
                None,
                None,
                format!("the model makes more than {MAX_TRIANGLES} triangles once its nodes instance their meshes; refusing to load it"),
            ));
        }
        self.counts.positions += n;
        self.counts.faces += triangles.len();
        // Flat shading without normals: derived per pixel, unless a normal map needs tangents
        // (MikkTSpace works on stored normals).
        let missing = if mat.normal_texture().is_some() { MissingNormals::Flat } else { MissingNormals::Derived };
        let part = Part { object, material, positions, normals, uvs, colors, triangles };
        self.builder.add(part, missing, self.generate_normals);
        Ok(())
    }

    /// The model's material for the primitive's glTF material (made on first use).
    fn material_index(&mut self, prim: &gltf::Primitive) -> Result<usize> {
        let gm = prim.material();
        let key = gm.index();
        if let Some(&i) = self.material_of.get(&key) {
            return Ok(i);
        }
        let file = self.file.to_string();
        let (def, maps) = material::material_def(&gm, &file, |t| self.image_index(t));
        self.materials.push(FormatMaterial { def, kd: maps[0], ke: maps[1], bump: maps[2], alpha_from_texture: false });
        let i = self.materials.len() - 1;
        self.material_of.insert(key, i);
        Ok(i)
    }

    /// The index into the model's images of a texture's image, and how it is shown; `None` when
    /// it is missing (warned about once).
    fn image_index(&mut self, t: &gltf::Texture) -> Option<(usize, String)> {
        let json = self.document.as_json();
        let img_i = json.textures.get(t.index())?.source.value();
        if let Some(found) = self.image_of.get(&img_i) {
            return found.map(|i| (i, self.images[i].display()));
        }
        let img = json.images.get(img_i)?;
        let name = format!("{}#image{img_i}", self.file);
        let loc: std::result::Result<Located, (String, String)> = match (&img.buffer_view, &img.uri) {
            (Some(v), _) => match json.buffer_views.get(v.value()) {
                Some(view) => {
                    let b = view.buffer.value();
                    let start = view.byte_offset.map_or(0, |o| o.0 as usize);
                    let end = start.saturating_add(view.byte_length.0 as usize);
                    match self.buffers.get(b).and_then(|d| d.get(start..end)) {
                        Some(bytes) => Ok(Located::Memory(name.clone(), Arc::from(bytes))),
                        None => Err((name.clone(), "its buffer view runs past the end of its buffer".to_string())),
                    }
                }
                None => Err((name.clone(), "its buffer view does not exist".to_string())),
            },
            (None, Some(u)) => match uri::data_uri(u) {
                Some(Ok(bytes)) => Ok(Located::Memory(name.clone(), Arc::from(bytes))),
                Some(Err(m)) => Err((name.clone(), m)),
                None => {
                    let rel = uri::percent_decode(u);
                    match self.resolver.locate(self.base, &rel) {
                        Lookup::Found(l) => Ok(l),
                        Lookup::Missing => Err((rel.clone(), "not found".to_string())),
                        Lookup::Outside => Err((rel.clone(), OUTSIDE.to_string())),
                    }
                }
            },
            (None, None) => Err((name.clone(), "the image has neither a uri nor a bufferView".to_string())),
        };
        match loc {
            Ok(l) => {
                self.images.push(l);
                let i = self.images.len() - 1;
                self.image_of.insert(img_i, Some(i));
                Some((i, self.images[i].display()))
            }
            Err((shown, why)) => {
                self.image_of.insert(img_i, None);
                self.warnings.push(Diagnostic::warning(
                    self.file,
                    None,
                    None,
                    format!("image {img_i} `{}` {why}; the material falls back to its colours", quote(&shown)),
                ));
                if !self.missing_images.contains(&shown) {
                    self.missing_images.push(shown);
                }
                None
            }
        }
    }
}

/// Triangles of a primitive mode (§3.7.2.1): lists as they are, strips with every other
/// triangle's winding restored, fans around the first vertex. Degenerate triangles (two equal
/// indices: strip restarts) are dropped.
pub(crate) fn to_triangles(mode: Mode, mut ix: Vec<u32>) -> Vec<[u32; 3]> {
    let tris: Vec<[u32; 3]> = match mode {
        Mode::Triangles => {
            // Taken from the end a million at a time, the index list shrinking as the
            // triangles grow: never both in full (12 bytes a triangle each for a scan).
            ix.truncate(ix.len() / 3 * 3);
            let mut tris = Vec::with_capacity(ix.len() / 3);
            while !ix.is_empty() {
                let keep = ix.len().saturating_sub(3 << 20);
                tris.extend(ix[keep..].chunks_exact(3).rev().map(|c| [c[0], c[1], c[2]]));
                ix.truncate(keep);
                ix.shrink_to_fit();
            }
            tris.reverse();
            tris
        }
        Mode::TriangleStrip if ix.len() >= 3 => (0..ix.len() - 2)
            .map(|i| if i % 2 == 0 { [ix[i], ix[i + 1], ix[i + 2]] } else { [ix[i], ix[i + 2], ix[i + 1]] })
            .collect(),
        Mode::TriangleFan if ix.len() >= 3 => (1..ix.len() - 1).map(|i| [ix[i], ix[i + 1], ix[0]]).collect(),
        _ => Vec::new(),
    };
    tris.into_iter().filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_and_fans_keep_their_winding() {
        // A strip of 4 vertices: (0,1,2), (1,3,2) – both counter-clockwise for a zig-zag strip.
        assert_eq!(to_triangles(Mode::TriangleStrip, [0, 1, 2, 3].to_vec()), vec![[0, 1, 2], [1, 3, 2]]);
        assert_eq!(to_triangles(Mode::TriangleFan, [0, 1, 2, 3].to_vec()), vec![[1, 2, 0], [2, 3, 0]]);
        assert_eq!(to_triangles(Mode::Triangles, [0, 1, 2, 3].to_vec()), vec![[0, 1, 2]]);
        assert!(to_triangles(Mode::TriangleStrip, [0, 1].to_vec()).is_empty());
        // A restart by repeated indices: (0,1,2), then the degenerate ones dropped, (5,7,6), (6,7,8).
        assert_eq!(
            to_triangles(Mode::TriangleStrip, [0, 1, 2, 2, 5, 5, 6, 7, 8].to_vec()),
            vec![[0, 1, 2], [5, 7, 6], [6, 7, 8]]
        );
    }
}
