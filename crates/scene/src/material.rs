//! Materials after Stellarium's fix-up rules (`S3DScene::Material::fixup`), ready for the
//! renderer.
//!
//! The rules, in order:
//! 1. `Kd` missing → 0.8 grey (with a warning when there is no diffuse texture either).
//! 2. With `illum` given: `Ka` missing → 0.2 grey; then
//!    - 0: colour only: `Ka` = `Kd`, no specular highlight, no transparency;
//!    - 1: diffuse and ambient: no specular highlight, no transparency;
//!    - 2: + specular (highlight only where `Ks` and `Ns` are non-zero), no transparency;
//!    - 3, 5, 8 (ray-traced reflection variants): treated as 2 (reflections are not drawn);
//!    - 4, 6, 7, 9 (glass, refraction, translucency): treated as Stellarium treats 9 —
//!      transparency from `d` (or from the diffuse texture's alpha when `d` is not given);
//!    - 10 (shadow matte): treated as 1.
//!
//!    Stellarium knows only 0, 1, 2 and 9 and warns about the others; we map them as above.
//! 3. Without `illum`: `Ka` missing → `Ka` = `Kd`; `d` missing → 1.
//! 4. Transparency (blending) when 0 < d < 1, or d = 1 with a diffuse texture that has alpha.
//!    d = 0 → the material is not drawn.
//! 5. Specular highlight when |Ks|² > 0.0001 and `Ns` > 0.0001; `Ks`, `Ke` missing → black.

use crate::mtl::{MaterialDef, TextureRef};
use crate::texture::TextureId;

/// A material ready to draw. Colours are linear RGB.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Name (`newmtl`), or "" for the default material.
    pub name: String,
    /// Ambient reflectance.
    pub ka: [f32; 3],
    /// Diffuse reflectance.
    pub kd: [f32; 3],
    /// Specular reflectance.
    pub ks: [f32; 3],
    /// Emission (visible at night).
    pub ke: [f32; 3],
    /// Blinn–Phong exponent.
    pub ns: f32,
    /// Opacity in [0, 1].
    pub d: f32,
    /// `illum` as written.
    pub illum: Option<i32>,
    /// Diffuse texture (sRGB), if it loaded.
    pub map_kd: Option<TextureId>,
    /// Emissive texture (sRGB), if it loaded.
    pub map_ke: Option<TextureId>,
    /// Tangent-space normal map (linear), if it loaded.
    pub map_bump: Option<TextureId>,
    /// Height map for parallax occlusion mapping (linear), if it loaded.
    pub map_height: Option<TextureId>,
    /// Options of the textures as written (scale, offset, clamp, bump multiplier, ...).
    pub refs: MaterialTextureRefs,
    /// Discard fragments whose alpha is below [`Material::alpha_threshold`] (`bAlphatest`).
    pub alpha_test: bool,
    /// Alpha-test threshold (`fAlphaThreshold`, else the scene's transparency_threshold).
    pub alpha_threshold: f32,
    /// Draw back faces (`bBackface`): no back-face culling.
    pub backface: bool,
    /// JD (UT) range of fading in: [first visible, fully visible] (−∞ when not given).
    pub vis_fade_in: [f64; 2],
    /// JD (UT) range of fading out: [last fully visible, last visible] (+∞ when not given).
    pub vis_fade_out: [f64; 2],
    /// Derived switches.
    pub traits: MaterialTraits,
}

/// The texture statements of a material as written, kept for their options.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MaterialTextureRefs {
    /// `map_Kd`.
    pub map_kd: Option<TextureRef>,
    /// `map_Ke`.
    pub map_ke: Option<TextureRef>,
    /// `map_bump`.
    pub map_bump: Option<TextureRef>,
    /// `map_height`.
    pub map_height: Option<TextureRef>,
    /// `map_d` (read, not used by Stellarium).
    pub map_d: Option<TextureRef>,
}

/// What the fix-up rules decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MaterialTraits {
    /// Draw a specular highlight.
    pub has_specularity: bool,
    /// Blend (draw back to front).
    pub has_transparency: bool,
    /// d = 0: never drawn.
    pub fully_transparent: bool,
    /// Has a normal or height map, so vertices need tangents.
    pub needs_tangents: bool,
    /// Has a time fade (vis_fadeIn/vis_fadeOut).
    pub has_time_fade: bool,
}

/// What the texture loader found for a material's maps.
#[derive(Debug, Clone, Copy, Default)]
pub struct LoadedMaps {
    /// Diffuse texture.
    pub kd: Option<TextureId>,
    /// Whether the diffuse texture has an alpha channel.
    pub kd_has_alpha: bool,
    /// Emissive texture.
    pub ke: Option<TextureId>,
    /// Normal map.
    pub bump: Option<TextureId>,
    /// Height map.
    pub height: Option<TextureId>,
}

impl Material {
    /// The material used for faces without `usemtl` or with an unknown name: Stellarium's
    /// defaults (Kd = 0.8 grey, Ka = Kd, opaque).
    pub fn default_named(name: &str, transparency_threshold: f32) -> Material {
        let def = MaterialDef { name: name.to_string(), ..Default::default() };
        Material::fix_up(&def, LoadedMaps::default(), transparency_threshold).0
    }

    /// Applies the fix-up rules (module documentation) to a material as written, given what
    /// its textures turned out to be. Returns the material and the warnings the rules give.
    pub fn fix_up(def: &MaterialDef, maps: LoadedMaps, transparency_threshold: f32) -> (Material, Vec<String>) {
        let mut warnings = Vec::new();
        let mut t = MaterialTraits {
            has_specularity: def.ks.is_some_and(|ks| ks.iter().map(|c| c * c).sum::<f32>() > 0.0001)
                && def.ns.is_some_and(|ns| ns > 0.0001),
            ..Default::default()
        };
        let kd = match def.kd {
            Some(kd) => kd,
            None => {
                if maps.kd.is_none() && !def.name.is_empty() {
                    warnings.push(format!("material `{}` has no Kd; 0.8 grey is used", crate::diag::quote(&def.name)));
                }
                [0.8; 3]
            }
        };
        let mut d = def.d;
        let mut ka = def.ka;
        t.has_transparency = match d {
            Some(d) if d < 1.0 => true,
            _ => maps.kd_has_alpha,
        };
        match def.illum {
            Some(illum) => {
                if ka.is_none() {
                    ka = Some([0.2; 3]);
                }
                match illum {
                    0 => {
                        ka = Some(kd);
                        t.has_specularity = false;
                        t.has_transparency = false;
                    }
                    1 | 10 => {
                        t.has_specularity = false;
                        t.has_transparency = false;
                    }
                    2 | 3 | 5 | 8 => t.has_transparency = false,
                    _ => {
                        // 4, 6, 7, 9: transparent materials.
                        if d.is_none() {
                            d = Some(1.0);
                            t.has_transparency = maps.kd_has_alpha;
                        } else {
                            t.has_transparency = true;
                        }
                    }
                }
            }
            None => {
                if ka.is_none() {
                    ka = Some(kd);
                }
            }
        }
        let d = d.unwrap_or(1.0);
        t.fully_transparent = d == 0.0;
        t.needs_tangents = maps.bump.is_some() || maps.height.is_some();
        t.has_time_fade = def.vis_fade_in.is_some() || def.vis_fade_out.is_some();
        let m = Material {
            name: def.name.clone(),
            ka: ka.unwrap_or(kd),
            kd,
            ks: def.ks.unwrap_or([0.0; 3]),
            ke: def.ke.unwrap_or([0.0; 3]),
            ns: def.ns.unwrap_or(0.0),
            d,
            illum: def.illum,
            map_kd: maps.kd,
            map_ke: maps.ke,
            map_bump: maps.bump,
            map_height: maps.height,
            refs: MaterialTextureRefs {
                map_kd: def.map_kd.clone(),
                map_ke: def.map_ke.clone(),
                map_bump: def.map_bump.clone(),
                map_height: def.map_height.clone(),
                map_d: def.map_d.clone(),
            },
            alpha_test: def.alpha_test.unwrap_or(false),
            alpha_threshold: def.alpha_threshold.unwrap_or(transparency_threshold),
            backface: def.backface.unwrap_or(false),
            vis_fade_in: def.vis_fade_in.unwrap_or([f64::NEG_INFINITY; 2]),
            vis_fade_out: def.vis_fade_out.unwrap_or([f64::INFINITY; 2]),
            traits: t,
        };
        (m, warnings)
    }

    /// Visibility in [0, 1] at Julian date `jd` (UT) from vis_fadeIn/vis_fadeOut, as
    /// Stellarium's `updateFadeInfo`: rising linearly over the fade-in range, 1 between, falling
    /// over the fade-out range, 0 outside.
    pub fn fade_at(&self, jd: f64) -> f32 {
        let [a, b] = self.vis_fade_in;
        let [c, e] = self.vis_fade_out;
        if jd >= a && jd <= b && b > a {
            ((jd - a) / (b - a)) as f32
        } else if jd >= c && jd <= e && e > c {
            1.0 - ((jd - c) / (e - c)) as f32
        } else if jd >= b && jd <= c {
            1.0
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn def() -> MaterialDef {
        MaterialDef { name: "m".into(), ..Default::default() }
    }

    #[test]
    fn stellarium_rules() {
        // No Kd: 0.8 grey, Ka = Kd, opaque.
        let (m, w) = Material::fix_up(&def(), LoadedMaps::default(), 0.5);
        assert_eq!(m.kd, [0.8; 3]);
        assert_eq!(m.ka, [0.8; 3]);
        assert_eq!(m.d, 1.0);
        assert_eq!(w.len(), 1);
        // illum 0: Ka = Kd and no specular even with Ks/Ns.
        let d0 = MaterialDef { kd: Some([0.5; 3]), ks: Some([1.0; 3]), ns: Some(50.0), illum: Some(0), ..def() };
        let (m, _) = Material::fix_up(&d0, LoadedMaps::default(), 0.5);
        assert_eq!(m.ka, [0.5; 3]);
        assert!(!m.traits.has_specularity);
        // illum 2 without Ka: Ka = 0.2; specular when Ks and Ns are set; d < 1 is not blended.
        let d2 = MaterialDef { illum: Some(2), d: Some(0.5), ..d0.clone() };
        let (m, _) = Material::fix_up(&d2, LoadedMaps::default(), 0.5);
        assert_eq!(m.ka, [0.2; 3]);
        assert!(m.traits.has_specularity);
        assert!(!m.traits.has_transparency);
        // illum 2 with Ns = 0 (a common exporter bug): no highlight.
        let (m, _) = Material::fix_up(&MaterialDef { ns: Some(0.0), ..d2.clone() }, LoadedMaps::default(), 0.5);
        assert!(!m.traits.has_specularity);
        // illum 9 with d: blended; without d: only if the texture has alpha.
        let (m, _) = Material::fix_up(&MaterialDef { illum: Some(9), ..d2.clone() }, LoadedMaps::default(), 0.5);
        assert!(m.traits.has_transparency);
        let d9 = MaterialDef { illum: Some(9), d: None, ..d2 };
        let (m, _) = Material::fix_up(&d9, LoadedMaps::default(), 0.5);
        assert!(!m.traits.has_transparency);
        assert_eq!(m.d, 1.0);
        // No illum: d < 1 blends; d = 0 is never drawn.
        let (m, _) = Material::fix_up(&MaterialDef { d: Some(0.0), ..def() }, LoadedMaps::default(), 0.5);
        assert!(m.traits.fully_transparent && m.traits.has_transparency);
        // Alpha threshold falls back to the scene's transparency_threshold.
        assert_eq!(m.alpha_threshold, 0.5);
    }

    #[test]
    fn fades() {
        let d = MaterialDef { vis_fade_in: Some([10.0, 20.0]), vis_fade_out: Some([30.0, 40.0]), ..def() };
        let (m, _) = Material::fix_up(&d, LoadedMaps::default(), 0.5);
        assert_eq!(m.fade_at(5.0), 0.0);
        assert_eq!(m.fade_at(15.0), 0.5);
        assert_eq!(m.fade_at(25.0), 1.0);
        assert_eq!(m.fade_at(35.0), 0.5);
        assert_eq!(m.fade_at(45.0), 0.0);
        let (m, _) = Material::fix_up(&def(), LoadedMaps::default(), 0.5);
        assert_eq!(m.fade_at(2451545.0), 1.0);
    }
}
