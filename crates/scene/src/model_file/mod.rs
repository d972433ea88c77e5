//! Model files other than OBJ (glTF 2.0 / GLB, PLY): picking the loader by the file's name, and
//! turning what those loaders return (a mesh, materials as written, the images they name) into
//! the scene's materials and decoded textures under the same budget as OBJ's.
//!
//! Frames: every loader returns positions and normals in the world frame of CONVENTIONS.md
//! (x = East, y = North, z = Up, metres). glTF is y-up (glTF 2.0 §3.4 "Coordinate System and
//! Units": +Y up, +Z forward, metres) and is first mapped as Blender's importer maps it,
//! (x, y, z)_glTF → (x, −z, y), so glTF's −Z is north; PLY has no axis convention and is read
//! z-up like an OBJ with `obj_order = XYZ`. Then the scene's `obj_order`, `obj2grid_trafo`
//! and meridian convergence apply as for OBJ (docs/MODEL-FORMATS.md).

pub(crate) mod builder;
pub mod scene_load;

use crate::diag::{Diagnostic, Warnings};
use crate::material::{LoadedMaps, Material};
use crate::mesh::Mesh;
use crate::mtl::MaterialDef;
use crate::obj::ObjCounts;
use crate::source::Located;
use crate::texture::{decode_all, Downscale, TextureImage, TextureLimits};

/// The format of a model file, from its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelFormat {
    /// Wavefront OBJ (`.obj`, `.obj.gz`).
    Obj,
    /// glTF 2.0, JSON (`.gltf`) or binary (`.glb`).
    Gltf,
    /// Stanford PLY (`.ply`, `.ply.gz`), ASCII or binary.
    Ply,
}

impl ModelFormat {
    /// The format a file name's extension says (case-insensitive), or `None` for other names.
    /// `.gz` is accepted after `.obj` and `.ply` (a gzip-compressed glTF is no standard file).
    pub fn of(name: &str) -> Option<ModelFormat> {
        let lower = name.to_ascii_lowercase();
        if lower.ends_with(".obj") || lower.ends_with(".obj.gz") {
            Some(ModelFormat::Obj)
        } else if lower.ends_with(".gltf") || lower.ends_with(".glb") {
            Some(ModelFormat::Gltf)
        } else if lower.ends_with(".ply") || lower.ends_with(".ply.gz") {
            Some(ModelFormat::Ply)
        } else {
            None
        }
    }

    /// The file name without the format's extensions (`.obj`, `.obj.gz`, `.gltf`, `.glb`,
    /// `.ply`, `.ply.gz`, in any case); other names are returned unchanged.
    pub fn stem(name: &str) -> &str {
        let lower = name.to_ascii_lowercase();
        for ext in [".obj.gz", ".ply.gz", ".obj", ".gltf", ".glb", ".ply"] {
            if lower.ends_with(ext) && name.len() > ext.len() {
                return &name[..name.len() - ext.len()];
            }
        }
        name
    }
}

/// A material as a glTF or PLY file gives it, before its textures are decoded.
#[derive(Debug, Clone, Default)]
pub struct FormatMaterial {
    /// The material in MTL terms (colours linear RGB; `illum` 2 for opaque, 9 for blended).
    pub def: MaterialDef,
    /// Diffuse (base colour) texture: index into [`FormatModel::images`].
    pub kd: Option<usize>,
    /// Emissive texture.
    pub ke: Option<usize>,
    /// Tangent-space normal map.
    pub bump: Option<usize>,
    /// Whether the diffuse texture's alpha makes the material blended (PLY, as OBJ); glTF
    /// decides by its `alphaMode` instead.
    pub alpha_from_texture: bool,
}

/// What a glTF or PLY loader returns.
#[derive(Debug, Default)]
pub struct FormatModel {
    /// The mesh in the world frame; each group's `material` indexes `materials`.
    pub mesh: Mesh,
    /// sRGB-encoded RGBA8 colours, one per vertex of `mesh`, or empty when the file has none.
    pub colors: Vec<[u8; 4]>,
    /// The materials.
    pub materials: Vec<FormatMaterial>,
    /// The images the materials use, found (on disk, or bytes inside the model file).
    pub images: Vec<Located>,
    /// Images that are named but missing or refused, as written (already warned about).
    pub missing_images: Vec<String>,
    /// What the file held: vertices read, faces (triangles) kept, texture coordinates and
    /// normals read.
    pub counts: ObjCounts,
}

impl FormatModel {
    /// Checks the model's invariants (for the fuzz targets and tests): every index below the
    /// vertex count, whole triangles, colours one per vertex (or none), groups inside the index
    /// list with existing materials, material images that exist, finite positions' bounds.
    pub fn check(&self) -> Result<(), String> {
        let m = &self.mesh;
        let n = m.vertices.len() as u32;
        if let Some(i) = m.indices.iter().find(|&&i| i >= n) {
            return Err(format!("index {i} past {n} vertices"));
        }
        if m.indices.len() % 3 != 0 {
            return Err(format!("{} indices: not whole triangles", m.indices.len()));
        }
        if !self.colors.is_empty() && self.colors.len() != m.vertices.len() {
            return Err(format!("{} colours for {} vertices", self.colors.len(), m.vertices.len()));
        }
        for g in &m.groups {
            if g.index_range().end > m.indices.len()
                || g.material >= self.materials.len()
                || g.object >= m.objects.len()
            {
                return Err(format!("group {g:?} outside the mesh"));
            }
        }
        for mat in &self.materials {
            for i in [mat.kd, mat.ke, mat.bump].into_iter().flatten() {
                if i >= self.images.len() {
                    return Err(format!("material image {i} of {}", self.images.len()));
                }
            }
        }
        if m.vertices.iter().any(|v| v.normal.iter().any(|c| !c.is_finite())) {
            return Err("a normal is not finite".to_string());
        }
        Ok(())
    }
}

/// Materials and textures made from a [`FormatModel`].
#[derive(Debug, Default)]
pub struct FinishedMaterials {
    /// The scene's materials, indexed by the mesh groups.
    pub materials: Vec<Material>,
    /// Decoded textures, indexed by the materials' texture ids.
    pub textures: Vec<TextureImage>,
    /// Texture files named but missing or unreadable.
    pub missing: Vec<String>,
}

/// Decodes the model's images (in parallel, within `limits`; none when `skip_textures`) and
/// applies the fix-up rules of [`Material::fix_up`] to its materials. A texture that does not
/// decode is a warning; its material falls back to its colours.
pub fn finish_materials(
    model: &FormatModel,
    limits: TextureLimits,
    skip_textures: bool,
    transparency_threshold: f32,
    warnings: &mut Warnings,
) -> FinishedMaterials {
    let mut out = FinishedMaterials { missing: model.missing_images.clone(), ..Default::default() };
    let decoded = if skip_textures { Vec::new() } else { decode_all(&model.images, limits) };
    let mut texture_of_image: Vec<Option<usize>> = vec![None; model.images.len()];
    for (i, r) in decoded.into_iter().enumerate() {
        match r {
            Ok(img) => {
                if let Some(why) = img.downscaled {
                    let why = match why {
                        Downscale::GpuLimit => format!("the GPU's largest texture is {}", limits.max_dimension),
                        Downscale::Budget => format!(
                            "the scene's textures would exceed the texture budget of {} MiB",
                            limits.budget_bytes >> 20
                        ),
                    };
                    let [w, h] = img.source_size;
                    let msg = format!("{w}×{h} texture downscaled to {}×{} ({why})", img.width, img.height);
                    warnings.push(Diagnostic::warning(&img.path, None, None, msg));
                }
                texture_of_image[i] = Some(out.textures.len());
                out.textures.push(img);
            }
            Err(msg) => {
                let name = model.images[i].display();
                warnings.push(Diagnostic::warning(
                    &name,
                    None,
                    None,
                    format!("{msg}; the material falls back to its colours"),
                ));
                out.missing.push(name);
            }
        }
    }
    for m in &model.materials {
        let tex = |s: Option<usize>| s.and_then(|i| texture_of_image.get(i).copied().flatten());
        let kd = tex(m.kd);
        let maps = LoadedMaps {
            kd,
            kd_has_alpha: m.alpha_from_texture && kd.is_some_and(|t| out.textures[t].has_alpha),
            ke: tex(m.ke),
            bump: tex(m.bump),
            height: None,
        };
        let (mat, msgs) = Material::fix_up(&m.def, maps, transparency_threshold);
        for msg in msgs {
            warnings.push(Diagnostic::warning(&m.def.file, None, None, msg));
        }
        out.materials.push(mat);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_and_stems_by_name() {
        assert_eq!(ModelFormat::of("a.OBJ"), Some(ModelFormat::Obj));
        assert_eq!(ModelFormat::of("a.obj.gz"), Some(ModelFormat::Obj));
        assert_eq!(ModelFormat::of("scan.ply.GZ"), Some(ModelFormat::Ply));
        assert_eq!(ModelFormat::of("m.glb"), Some(ModelFormat::Gltf));
        assert_eq!(ModelFormat::of("m.gltf"), Some(ModelFormat::Gltf));
        assert_eq!(ModelFormat::of("m.gltf.gz"), None);
        assert_eq!(ModelFormat::of("m.fbx"), None);
        assert_eq!(ModelFormat::stem("Temple.v2.glb"), "Temple.v2");
        assert_eq!(ModelFormat::stem("scan.PLY.gz"), "scan");
        assert_eq!(ModelFormat::stem("a.obj.gz"), "a");
        assert_eq!(ModelFormat::stem(".ply"), ".ply");
        assert_eq!(ModelFormat::stem("x.fbx"), "x.fbx");
    }
}
