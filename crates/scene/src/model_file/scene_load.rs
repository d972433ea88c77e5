//! `scenery=` and `ground=` for glTF and PLY files: read the file through the scene's
//! [`Resolver`], pick the loader by its name ([`ModelFormat::of`]), decode its textures.

use super::{finish_materials, FormatModel, ModelFormat};
use crate::coords::ModelTransform;
use crate::diag::{Diagnostic, Result, Warnings};
use crate::gltf_model::{load_gltf_bytes, GltfOptions};
use crate::material::Material;
use crate::mesh::Mesh;
use crate::obj::{load_obj, ObjCounts, ObjOptions};
use crate::ply::{load_ply_bytes, PlyOptions};
use crate::scene::LoadOptions;
use crate::source::{parent_of, Located, Resolver};
use crate::texture::TextureImage;
use std::time::Instant;

/// A glTF or PLY model with its materials and textures.
#[derive(Debug)]
pub struct LoadedModel {
    /// The mesh, world frame.
    pub mesh: Mesh,
    /// sRGB-encoded RGBA8 per vertex, or empty.
    pub colors: Vec<[u8; 4]>,
    /// Materials after the fix-up rules.
    pub materials: Vec<Material>,
    /// Decoded textures.
    pub textures: Vec<TextureImage>,
    /// Texture files named but missing or unreadable.
    pub missing_textures: Vec<String>,
    /// What the file held.
    pub counts: ObjCounts,
    /// When parsing ended (textures start).
    pub parse_done: Instant,
    /// Milliseconds spent on textures.
    pub textures_ms: f64,
}

/// Reads a glTF or PLY model (`name` as the ini writes it, found at `loc`).
#[allow(clippy::too_many_arguments)]
fn read_format_model(
    format: ModelFormat,
    resolver: &Resolver,
    loc: &Located,
    name: &str,
    transform: ModelTransform,
    generate_normals: bool,
    opts: &LoadOptions,
    warnings: &mut Warnings,
) -> Result<FormatModel> {
    let shown = loc.display();
    let bytes = loc.read(opts.read_limits)?;
    let base = parent_of(&crate::source::normalize_rel(name));
    match format {
        ModelFormat::Gltf => {
            let o = GltfOptions { transform, generate_normals, read_limits: opts.read_limits };
            load_gltf_bytes(&shown, &bytes, resolver, &base, &o, warnings)
        }
        _ => load_ply_bytes(&shown, &bytes, resolver, &base, &PlyOptions { transform, generate_normals }, warnings),
    }
}

/// Loads the scene's model when it is a glTF or PLY file; `None` for OBJ (the caller's path).
#[allow(clippy::too_many_arguments)]
pub fn load_scenery(
    resolver: &Resolver,
    loc: &Located,
    name: &str,
    transform: ModelTransform,
    generate_normals: bool,
    transparency_threshold: f32,
    opts: &LoadOptions,
    warnings: &mut Warnings,
) -> Result<Option<LoadedModel>> {
    let Some(format) = ModelFormat::of(name).filter(|f| *f != ModelFormat::Obj) else { return Ok(None) };
    let model = read_format_model(format, resolver, loc, name, transform, generate_normals, opts, warnings)?;
    if model.mesh.indices.is_empty() {
        warnings.push(Diagnostic::warning(loc.display(), None, None, "the model has no faces; nothing will be drawn"));
    }
    let parse_done = Instant::now();
    let f = finish_materials(&model, opts.texture_limits, opts.skip_textures, transparency_threshold, warnings);
    let textures_ms = parse_done.elapsed().as_secs_f64() * 1000.0;
    Ok(Some(LoadedModel {
        mesh: model.mesh,
        colors: model.colors,
        materials: f.materials,
        textures: f.textures,
        missing_textures: f.missing,
        counts: model.counts,
        parse_done,
        textures_ms,
    }))
}

/// Loads a ground file (`ground=`) of any model format: its world-frame mesh, normals and
/// textures not needed.
pub fn load_ground(
    resolver: &Resolver,
    loc: &Located,
    name: &str,
    transform: ModelTransform,
    opts: &LoadOptions,
    warnings: &mut Warnings,
) -> Result<Mesh> {
    match ModelFormat::of(name).unwrap_or(ModelFormat::Obj) {
        ModelFormat::Obj => {
            let bytes = loc.read(opts.read_limits)?;
            let o = ObjOptions { transform, generate_normals: true, chunk_bytes: 0 };
            Ok(load_obj(&loc.display(), &bytes, &o, warnings)?.mesh)
        }
        f => Ok(read_format_model(f, resolver, loc, name, transform, false, opts, warnings)?.mesh),
    }
}
