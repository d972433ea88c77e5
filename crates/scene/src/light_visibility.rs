//! "Is this point lit by this body?": exact shadow rays against the scene's shadow-casting
//! triangles, with alpha-tested holes and the finite disc of the Sun or Moon.
//!
//! Which materials cast shadows follows Stellarium's Scenery3d shadow pass ([`casting`]):
//! fully transparent (`d = 0`) or faded-out materials cast none; blended materials cast none
//! when their effective opacity `d · fade` is below 0.2; alpha-tested materials (`bAlphatest`
//! with a diffuse texture that has alpha) cast with their holes, a hit counting only where the
//! nearest texel's alpha is at least the material's `alpha_threshold`; everything else is
//! opaque. This is the exact reference the GPU shadow maps are measured against.
//!
//! All positions and directions are in the world frame (x = East, y = North, z = Up), metres.

use crate::bvh::Bvh;
use crate::material::Material;
use crate::mesh::Mesh;
use crate::scene::Scene;
use crate::texture::TextureImage;
use glam::Vec3;
use rayon::prelude::*;

/// `samples` unit directions spread area-uniformly over the disc of angular radius
/// `angular_radius` (radians, at most π) about the unit vector `l` (any frame): a Vogel
/// (golden-angle) spiral on the spherical cap, 1 − cos ρ = 2 sin²(ρ/2) uniform in [0, 1 − cos R]
/// (Vogel 1979, "A better way to construct the sunflower head").
pub fn disc_directions(l: glam::DVec3, angular_radius: f64, samples: u32) -> impl Iterator<Item = glam::DVec3> {
    let (e1, e2) = l.any_orthonormal_pair();
    let sin_half = (0.5 * angular_radius.clamp(0.0, std::f64::consts::PI)).sin();
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..samples).map(move |i| {
        let s = (i as f64 + 0.5) / samples.max(1) as f64;
        let rho = 2.0 * (s.sqrt() * sin_half).asin();
        let phi = i as f64 * golden;
        l * rho.cos() + (e1 * phi.cos() + e2 * phi.sin()) * rho.sin()
    })
}

/// How a material takes part in shadows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Casting {
    /// Casts no shadow.
    None,
    /// Every triangle blocks light.
    Opaque,
    /// Blocks light where the diffuse texture's alpha reaches the threshold.
    AlphaTested,
}

/// Opacity below which a blended material casts no shadow (Stellarium's shadow pass).
pub const MIN_CASTING_OPACITY: f32 = 0.2;

/// How `m` casts shadows at Julian date `jd_ut` (UT, the scale of `vis_fadeIn`/`vis_fadeOut`,
/// as [`Material::fade_at`]). `textures` are the scene's, to see whether the diffuse texture
/// has alpha. Blended means, as in the renderer, `has_transparency` or a fade below 1.
pub fn casting(m: &Material, textures: &[TextureImage], jd_ut: f64) -> Casting {
    let fade = m.fade_at(jd_ut);
    if m.traits.fully_transparent || fade <= 0.0 {
        return Casting::None;
    }
    let blended = m.traits.has_transparency || fade < 1.0;
    if blended && m.d * fade < MIN_CASTING_OPACITY {
        return Casting::None;
    }
    match m.map_kd.and_then(|t| textures.get(t)) {
        Some(t) if m.alpha_test && t.has_alpha => Casting::AlphaTested,
        _ => Casting::Opaque,
    }
}

/// The alpha channel of one texture, rows top to bottom.
#[derive(Debug, Clone)]
struct AlphaMask {
    width: u32,
    height: u32,
    alpha: Vec<u8>,
}

impl AlphaMask {
    fn new(t: &TextureImage) -> Option<AlphaMask> {
        let n = (t.width as usize).checked_mul(t.height as usize)?;
        if n == 0 || t.rgba.len() < 4 * n {
            return None;
        }
        Some(AlphaMask {
            width: t.width,
            height: t.height,
            alpha: t.rgba.chunks_exact(4).take(n).map(|p| p[3]).collect(),
        })
    }

    /// Alpha of the nearest texel at OBJ texture coordinates (v = 0 at the bottom), repeated
    /// outside [0, 1].
    fn at(&self, uv: [f32; 2]) -> u8 {
        let wrap = |c: f32| if c.is_finite() { c - c.floor() } else { 0.0 };
        let (s, t) = (wrap(uv[0]), wrap(uv[1]));
        let col = ((s * self.width as f32) as usize).min(self.width as usize - 1);
        let row = (((1.0 - t) * self.height as f32) as usize).min(self.height as usize - 1);
        self.alpha.get(row * self.width as usize + col).copied().unwrap_or(255)
    }
}

/// One alpha-tested triangle: its mask, threshold and vertex texture coordinates.
#[derive(Debug, Clone, Copy)]
struct AlphaTri {
    mask: u32,
    threshold: f32,
    uv: [[f32; 2]; 3],
}

const OPAQUE: u32 = u32::MAX;

/// The scene's shadow casters at one date, ready for shadow rays (world frame, metres).
#[derive(Debug, Clone)]
pub struct SceneOccluder {
    bvh: Bvh,
    /// Per mesh triangle: index into `alpha_tris`, or [`OPAQUE`].
    alpha_slot: Vec<u32>,
    alpha_tris: Vec<AlphaTri>,
    masks: Vec<AlphaMask>,
    offset: f32,
}

impl SceneOccluder {
    /// The casters of `mesh` with its `materials` (indexed by `MeshGroup::material`) and
    /// `textures` at Julian date `jd_ut` (UT; it only matters for time-faded materials).
    /// Triangles outside every group, or of a group whose material index is out of range,
    /// are opaque. Built in parallel.
    pub fn new(mesh: &Mesh, materials: &[Material], textures: &[TextureImage], jd_ut: f64) -> SceneOccluder {
        let tri_count = mesh.triangle_count();
        let mut cast = vec![Casting::Opaque; tri_count];
        let mut alpha_slot = vec![OPAQUE; tri_count];
        let mut alpha_tris = Vec::new();
        let mut masks = Vec::new();
        let mut mask_of_texture = std::collections::HashMap::new();
        for g in &mesh.groups {
            let first = g.first_index as usize / 3;
            let last = (first + g.triangles as usize).min(tri_count);
            let Some(m) = materials.get(g.material) else { continue };
            let mut c = casting(m, textures, jd_ut);
            let mut mask = None;
            if c == Casting::AlphaTested {
                mask = m.map_kd.and_then(|t| {
                    let next = masks.len() as u32;
                    match mask_of_texture.get(&t) {
                        Some(&k) => Some(k),
                        None => {
                            let am = AlphaMask::new(textures.get(t)?)?;
                            masks.push(am);
                            mask_of_texture.insert(t, next);
                            Some(next)
                        }
                    }
                });
                if mask.is_none() {
                    c = Casting::Opaque;
                }
            }
            for t in first.min(last)..last {
                cast[t] = c;
                if let Some(mask) = mask {
                    let uv = |k: usize| {
                        mesh.indices
                            .get(3 * t + k)
                            .and_then(|&i| mesh.vertices.get(i as usize))
                            .map_or([0.0; 2], |v| v.uv)
                    };
                    alpha_slot[t] = alpha_tris.len() as u32;
                    alpha_tris.push(AlphaTri { mask, threshold: m.alpha_threshold, uv: [uv(0), uv(1), uv(2)] });
                }
            }
        }
        let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position).collect();
        let bvh = Bvh::build_filtered(&positions, &mesh.indices, |t| cast[t as usize] != Casting::None);
        let b = bvh.bounds();
        let scale = if b.is_empty() { 1.0 } else { b.min.iter().chain(&b.max).fold(0.0f32, |m, c| m.max(c.abs())) };
        SceneOccluder { bvh, alpha_slot, alpha_tris, masks, offset: (OFFSET_PER_METRE * scale).max(1e-6) }
    }

    /// [`SceneOccluder::new`] for a loaded scene.
    pub fn from_scene(scene: &Scene, jd_ut: f64) -> SceneOccluder {
        SceneOccluder::new(&scene.mesh, &scene.materials, &scene.textures, jd_ut)
    }

    /// The BVH of the casting triangles.
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// The distance (metres) a shadow ray starts off the surface: `2·10⁻⁵` of the largest
    /// coordinate of the casters' bounds (about 100 float roundings), at least 1 µm.
    pub fn offset(&self) -> f32 {
        self.offset
    }

    /// Replaces the surface offset (metres; negative values are taken as 0).
    pub fn with_offset(mut self, offset: f32) -> SceneOccluder {
        self.offset = offset.max(0.0);
        self
    }

    /// True when the ray from `origin` along `dir` (world frame; any length, `t` in its units)
    /// is blocked by a caster with `t_min < t < t_max`, alpha holes letting light through.
    pub fn blocked(&self, origin: Vec3, dir: Vec3, t_min: f32, t_max: f32) -> bool {
        if self.alpha_tris.is_empty() {
            return self.bvh.occluded(origin, dir, t_min, t_max);
        }
        self.bvh.occluded_by(origin, dir, t_min, t_max, |tri, u, v| self.accepts(tri, u, v))
    }

    /// Whether a hit on triangle `tri` at barycentrics (`u`, `v`) blocks light.
    fn accepts(&self, tri: u32, u: f32, v: f32) -> bool {
        let Some(a) = self.alpha_slot.get(tri as usize).and_then(|&s| self.alpha_tris.get(s as usize)) else {
            return true;
        };
        let w = 1.0 - u - v;
        let uv = [0, 1].map(|k| w * a.uv[0][k] + u * a.uv[1][k] + v * a.uv[2][k]);
        match self.masks.get(a.mask as usize) {
            Some(m) => m.at(uv) as f32 / 255.0 >= a.threshold,
            None => true,
        }
    }

    /// Whether `point` (world metres) sees the centre of a point light in the unit direction
    /// `to_light` (world frame; normalised here). With a surface `normal` facing away from the
    /// light (`normal · to_light ≤ 0`) the point is unlit. See [`SceneOccluder::lit_fraction`].
    pub fn is_lit(&self, point: Vec3, normal: Option<Vec3>, to_light: Vec3) -> bool {
        self.lit_fraction(point, normal, to_light, 0.0, 1) > 0.5
    }

    /// The fraction in [0, 1] of a body's disc (centre in the direction `to_light`, world
    /// frame, normalised here; angular radius `angular_radius` in radians, 0.004654 for the
    /// Sun) visible from `point` (world metres).
    ///
    /// With `samples ≤ 1` or a radius ≤ 0 the body is a point: the result is 0 or 1. Otherwise
    /// `samples` rays go to directions spread area-uniformly over the disc (a Vogel spiral on the
    /// spherical cap, deterministic), and the result is the fraction not blocked. Rays start
    /// [`SceneOccluder::offset`] off the surface along `normal`, or along `to_light` without a
    /// normal. A `normal` with `normal · to_light ≤ 0` gives 0 (the surface faces away); a
    /// zero or non-finite normal counts as none. Non-finite `point` or `to_light`, or a zero
    /// `to_light`, give 0.
    pub fn lit_fraction(
        &self,
        point: Vec3,
        normal: Option<Vec3>,
        to_light: Vec3,
        angular_radius: f32,
        samples: u32,
    ) -> f32 {
        let Some(l) = to_light.try_normalize() else { return 0.0 };
        if !point.is_finite() {
            return 0.0;
        }
        let n = normal.and_then(Vec3::try_normalize);
        let origin = match n {
            Some(n) if n.dot(l) <= 0.0 => return 0.0,
            Some(n) => point + n * self.offset,
            None => point + l * self.offset,
        };
        if samples <= 1 || angular_radius.is_nan() || angular_radius <= 0.0 {
            return if self.blocked(origin, l, 0.0, f32::INFINITY) { 0.0 } else { 1.0 };
        }
        let lit = disc_directions(l.as_dvec3(), angular_radius as f64, samples)
            .filter(|d| !self.blocked(origin, d.as_vec3(), 0.0, f32::INFINITY))
            .count();
        lit as f32 / samples as f32
    }

    /// [`SceneOccluder::lit_fraction`] for many `(point, normal)` pairs, in parallel (rayon);
    /// the results are in the order of `points`.
    pub fn lit_fractions(
        &self,
        points: &[(Vec3, Option<Vec3>)],
        to_light: Vec3,
        angular_radius: f32,
        samples: u32,
    ) -> Vec<f32> {
        points.par_iter().map(|&(p, n)| self.lit_fraction(p, n, to_light, angular_radius, samples)).collect()
    }
}

/// Shadow-ray offset per metre of the largest coordinate.
const OFFSET_PER_METRE: f32 = 2e-5;
