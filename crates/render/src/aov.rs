//! The arbitrary output variables of CONVENTIONS.md: `depth` (distance along the camera's axis,
//! metres, or along the pixel's ray in the cube projections; +∞ for sky), `position` (world frame, metres), `normal` (world frame, shading normal),
//! `albedo` (Kd × diffuse map, linear) and `shadow` (visibility of the directional light after
//! filtering, 1 = lit). Sky pixels have position, normal and shadow NaN and albedo 0.

use crate::readback::f16_to_f32;

/// A texel of a cube face: (face 0…5, x, y in pixels).
pub type FaceTexel = (usize, u32, u32);

/// The names `--aov` accepts.
pub const NAMES: [&str; 5] = ["depth", "position", "normal", "albedo", "shadow"];

/// The AOVs of one frame, rows top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct Aovs {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Per pixel: world position (m) and view depth (m); `None` for sky.
    pub surface: Vec<Option<[f32; 4]>>,
    /// Per pixel: shading normal and shadow visibility.
    pub normal_shadow: Vec<[f32; 4]>,
    /// Per pixel: albedo (linear RGB) and opacity.
    pub albedo: Vec<[f32; 4]>,
}

fn words(b: &[u8]) -> impl Iterator<Item = [u32; 4]> + '_ {
    b.chunks_exact(16)
        .map(|c| std::array::from_fn(|i| u32::from_le_bytes([c[4 * i], c[4 * i + 1], c[4 * i + 2], c[4 * i + 3]])))
}

/// The two f16 of WGSL's `pack2x16float` (first in the low half).
fn halves(w: u32) -> [f32; 2] {
    [f16_to_f32(w as u16), f16_to_f32((w >> 16) as u16)]
}

impl Aovs {
    /// From the two read-back Rgba32Uint targets of the AOV pass (see `AovOut` in main.wgsl).
    pub fn from_targets(width: u32, height: u32, position_depth: &[u8], normal_albedo: &[u8]) -> Aovs {
        let surface = words(position_depth)
            .map(|w| {
                let p = w.map(f32::from_bits);
                (p[3] > 0.0).then_some(p)
            })
            .collect();
        let (mut normal_shadow, mut albedo) = (Vec::new(), Vec::new());
        for w in words(normal_albedo) {
            let (a, b, c, d) = (halves(w[0]), halves(w[1]), halves(w[2]), halves(w[3]));
            normal_shadow.push([a[0], a[1], b[0], b[1]]);
            albedo.push([c[0], c[1], d[0], d[1]]);
        }
        Aovs { width, height, surface, normal_shadow, albedo }
    }

    /// `width`×`height` pixels of sky (for stitching tiles).
    pub fn empty(width: u32, height: u32) -> Aovs {
        let n = (width as usize) * (height as usize);
        Aovs { width, height, surface: vec![None; n], normal_shadow: vec![[0.0; 4]; n], albedo: vec![[0.0; 4]; n] }
    }

    /// Copies `part` into these AOVs with its top left at (`x`, `y`).
    pub fn paste(&mut self, part: &Aovs, x: u32, y: u32) {
        for row in 0..part.height as usize {
            let w = part.width as usize;
            let (src, dst) = (row * w, (y as usize + row) * self.width as usize + x as usize);
            if dst + w > self.surface.len() || src + w > part.surface.len() {
                return;
            }
            self.surface[dst..dst + w].copy_from_slice(&part.surface[src..src + w]);
            self.normal_shadow[dst..dst + w].copy_from_slice(&part.normal_shadow[src..src + w]);
            self.albedo[dst..dst + w].copy_from_slice(&part.albedo[src..src + w]);
        }
    }

    /// The AOVs of a `width`×`height` image drawn through cube faces: output pixel k shows
    /// texel `lookup[k]` = (face, x, y) of `faces` (`None`: outside the projection's image, left
    /// as sky). A panorama has no one camera axis, so its depth is the distance from `eye`
    /// (world, metres) along the pixel's ray.
    pub fn gather(
        width: u32,
        height: u32,
        lookup: &[Option<(usize, u32, u32)>],
        faces: &[Aovs],
        eye: [f32; 3],
    ) -> Aovs {
        let mut out = Aovs::empty(width, height);
        for (k, l) in lookup.iter().enumerate().take(out.surface.len()) {
            let Some((face, x, y)) = *l else { continue };
            let Some(f) = faces.get(face) else { continue };
            let i = (y.min(f.height.saturating_sub(1)) * f.width + x.min(f.width.saturating_sub(1))) as usize;
            let (Some(surface), Some(ns), Some(al)) = (f.surface.get(i), f.normal_shadow.get(i), f.albedo.get(i))
            else {
                continue;
            };
            out.surface[k] = surface.map(|p| {
                let d = [p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]];
                [p[0], p[1], p[2], (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt().max(1e-30)]
            });
            out.normal_shadow[k] = *ns;
            out.albedo[k] = *al;
        }
        out
    }

    /// One AOV by name as (channels, values row by row): 1 channel for `depth` and `shadow`,
    /// 3 for the others. `None` for an unknown name.
    pub fn channel(&self, name: &str) -> Option<(usize, Vec<f32>)> {
        let n = self.surface.len();
        let nan3 = [f32::NAN; 3];
        let mut out = Vec::with_capacity(n * 3);
        let channels = match name {
            "depth" => {
                out.extend(self.surface.iter().map(|s| s.map_or(f32::INFINITY, |p| p[3])));
                1
            }
            "shadow" => {
                out.extend(self.surface.iter().zip(&self.normal_shadow).map(|(s, ns)| s.map_or(f32::NAN, |_| ns[3])));
                1
            }
            "position" => {
                out.extend(self.surface.iter().flat_map(|s| s.map_or(nan3, |p| [p[0], p[1], p[2]])));
                3
            }
            "normal" => {
                out.extend(
                    self.surface
                        .iter()
                        .zip(&self.normal_shadow)
                        .flat_map(|(s, ns)| s.map_or(nan3, |_| [ns[0], ns[1], ns[2]])),
                );
                3
            }
            "albedo" => {
                out.extend(
                    self.surface.iter().zip(&self.albedo).flat_map(|(s, a)| s.map_or([0.0; 3], |_| [a[0], a[1], a[2]])),
                );
                3
            }
            _ => return None,
        };
        Some((channels, out))
    }
}
