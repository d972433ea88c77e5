//! glTF 2.0 metallic-roughness materials (§3.9) mapped onto the MTL-style material the
//! renderer draws (Blinn–Phong after Stellarium).
//!
//! - `baseColorFactor` rgb → `Kd` (and `Ka` = `Kd`); its alpha → `d` for `alphaMode` BLEND;
//!   `baseColorTexture` → `map_Kd`.
//! - Specular: `Ks` = mix(0.04, base colour, metallic) (the Fresnel reflectance at normal
//!   incidence of glTF's BRDF, §B.3.2), exponent `Ns` = 2/α² − 2 with α = roughness² (the
//!   Blinn–Phong exponent equivalent to a Beckmann lobe, Walter et al. 2007 eq. 30); rough
//!   materials (α² ≥ 1) have no highlight.
//! - `normalTexture` → `map_bump` with its `scale` as the bump multiplier.
//! - `emissiveFactor` × `KHR_materials_emissive_strength` → `Ke`; `emissiveTexture` → `map_Ke`.
//! - `alphaMode`: OPAQUE → opaque (`illum` 2); MASK → alpha test at `alphaCutoff` (default 0.5);
//!   BLEND → blended (`illum` 9, `d` = base colour alpha).
//! - `doubleSided` → `bBackface` (no culling).
//! - A texture whose sampler clamps both ways (CLAMP_TO_EDGE) → `-clamp on`.
//!
//! Not drawn: the metallic-roughness and occlusion textures (the renderer has no slot).

use crate::mtl::{MaterialDef, TextureOptions, TextureRef};

/// The material for a glTF material, with the names its textures are shown under. `file` is
/// the model file (for messages); `image` maps a texture to an index into the model's images.
pub(crate) fn material_def(
    m: &gltf::Material,
    file: &str,
    mut image: impl FnMut(&gltf::Texture) -> Option<(usize, String)>,
) -> (MaterialDef, [Option<usize>; 3]) {
    let pbr = m.pbr_metallic_roughness();
    let base = pbr.base_color_factor();
    let kd = [base[0], base[1], base[2]];
    let metallic = pbr.metallic_factor().clamp(0.0, 1.0);
    let roughness = pbr.roughness_factor().clamp(0.0, 1.0);
    let ks = kd.map(|c| 0.04 + (c - 0.04) * metallic);
    let alpha2 = (roughness * roughness).powi(2);
    let ns = if alpha2 >= 1.0 { 0.0 } else { (2.0 / alpha2.max(1e-6) - 2.0).min(10_000.0) };
    let strength = m.emissive_strength().unwrap_or(1.0);
    let ke = m.emissive_factor().map(|c| c * strength);
    let name = m.name().map(str::to_string).unwrap_or_else(|| match m.index() {
        Some(i) => format!("material {i}"),
        None => "default material".to_string(),
    });
    let mut tref = |t: &gltf::Texture, mut options: TextureOptions| {
        options.clamp = clamped(t);
        image(t).map(|(i, path)| (i, TextureRef { path, options, line: 0 }))
    };
    let kd_map = pbr.base_color_texture().and_then(|i| tref(&i.texture(), TextureOptions::default()));
    let ke_map = m.emissive_texture().and_then(|i| tref(&i.texture(), TextureOptions::default()));
    let bump_map = m.normal_texture().and_then(|n| {
        let opts = TextureOptions { bump_multiplier: Some(n.scale()), ..TextureOptions::default() };
        tref(&n.texture(), opts)
    });
    let blend = m.alpha_mode() == gltf::material::AlphaMode::Blend;
    let mask = m.alpha_mode() == gltf::material::AlphaMode::Mask;
    let def = MaterialDef {
        name,
        file: file.to_string(),
        line: 0,
        ka: Some(kd),
        kd: Some(kd),
        ks: Some(ks),
        ke: Some(ke),
        ns: Some(ns),
        d: Some(if blend { base[3].clamp(0.0, 1.0) } else { 1.0 }),
        illum: Some(if blend { 9 } else { 2 }),
        map_kd: kd_map.as_ref().map(|(_, r)| r.clone()),
        map_ke: ke_map.as_ref().map(|(_, r)| r.clone()),
        map_bump: bump_map.as_ref().map(|(_, r)| r.clone()),
        alpha_test: Some(mask),
        alpha_threshold: mask.then(|| m.alpha_cutoff().unwrap_or(0.5)),
        backface: Some(m.double_sided()),
        ..MaterialDef::default()
    };
    (def, [kd_map.map(|(i, _)| i), ke_map.map(|(i, _)| i), bump_map.map(|(i, _)| i)])
}

/// The sampler's wrapping as MTL's `-clamp`: `Some(true)` when both `wrapS` and `wrapT` are
/// CLAMP_TO_EDGE (§3.8.4.2, 33071), else `None` (REPEAT, glTF's default, or MIRRORED_REPEAT,
/// which the renderer draws as repeat; it then clamps only where the coordinates stay inside
/// [0, 1]).
fn clamped(t: &gltf::Texture) -> Option<bool> {
    use gltf::texture::WrappingMode::ClampToEdge;
    let s = t.sampler();
    (s.wrap_s() == ClampToEdge && s.wrap_t() == ClampToEdge).then_some(true)
}

/// KHR_texture_transform of a texture slot as an affine map of glTF texture coordinates
/// (offset, rotation in radians, scale; the extension's `uv' = T · R · S · uv`), and the
/// coordinate set it reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct UvTransform {
    /// Rows of the 2×3 matrix.
    pub m: [[f32; 3]; 2],
    /// TEXCOORD_n set.
    pub set: u32,
}

impl UvTransform {
    /// The slot's transform (identity without the extension).
    pub fn of(info: &gltf::texture::Info) -> UvTransform {
        match info.texture_transform() {
            Some(t) => {
                let [tx, ty] = t.offset();
                let [sx, sy] = t.scale();
                let (s, c) = t.rotation().sin_cos();
                UvTransform {
                    m: [[c * sx, s * sy, tx], [-s * sx, c * sy, ty]],
                    set: t.tex_coord().unwrap_or(info.tex_coord()),
                }
            }
            None => UvTransform { m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], set: info.tex_coord() },
        }
    }

    /// The transformed coordinate.
    pub fn apply(&self, uv: [f32; 2]) -> [f32; 2] {
        let [a, b] = self.m;
        [a[0] * uv[0] + a[1] * uv[1] + a[2], b[0] * uv[0] + b[1] * uv[1] + b[2]]
    }
}
