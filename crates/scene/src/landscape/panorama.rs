//! Stellarium's photo landscapes mapped onto the sphere, and their resampling into one
//! equirectangular panorama in true azimuths.
//!
//! The mappings are those of the `getOpacity` functions and the draw calls of
//! `LandscapeSpherical`, `LandscapeFisheye` and `LandscapeOldStyle` in Stellarium's
//! `src/core/modules/Landscape.cpp` (commit 00dbe8f; GPL, read for behaviour). Stellarium's
//! internal azimuth is `180° − A` for the true azimuth `A`, and its draw calls rotate the
//! landscape by `zrotation(−angle_rotatez)`: a texture point that would be at true azimuth `A`
//! appears at `A + angle_rotatez`. Texture coordinates below are `u` (0 = left edge, 1 = right)
//! and `t` (0 = bottom row, 1 = top row, as OpenGL reads Stellarium's images).
//!
//! The draw calls were checked against the geometry of `StelPainter` (`src/core/StelPainter.cpp`):
//! `sSphere` (spherical; s = 0, ¼, ½, ¾ at east, south, west, north with `flipTexture`),
//! `sSphereMap` (fisheye; the texture radius clamped at ½ outside `texturefov`), `sCylinder`
//! (old_style fog; s = 0 at east, increasing through south) and `computeFanDisk` (the ground:
//! texture `½ + x/2r, ½ + y/2r`).
//!
//! - spherical: `u = ((A − 90° − rot) / 360°) mod 1` (the left edge at east, 90° + rot),
//!   `t = (h − maptex_bottom) / (maptex_top − maptex_bottom)`, linear in altitude; above the top
//!   nothing (sky), below the bottom the `bottom_cap_color` if given, else a hole.
//! - fisheye: `r = (90° − h) / (texturefov / 2)`, `u = ½ (1 + r sin(A − rot))`, the row from the
//!   top `½ (1 + r cos(A − rot))` (south at the top, east at the right); outside the circle the
//!   edge colour (OpenGL clamps; `getOpacity` calls it opaque).
//! - old_style: `nbside · nb_decor_repeat` panels round the horizon from `90° + rot` eastward,
//!   each `tex:x0:y0:x1:y1` stretched over its share; vertically `y` in [0, 1] over the panel is
//!   `(h − shift)/alt` (calibrated), `(tan h − tan shift)/(tan(shift + alt) − tan shift)`
//!   (calibrated, `tan_mode`), or Stellarium's legacy `(tan h − f(shift))/f(alt)` with
//!   `f = sin` (or `tan` in `tan_mode`) when not calibrated; then `t = y0 + y (y1 − y0)`. The
//!   ground is a disc at height `tan`/`sin(ground_angle_shift)` under a unit cylinder, its
//!   texture centred, turned by `+ground_angle_rotatez` in Stellarium's frame (x = south,
//!   y = east: `u = ½ + ½ x`, `t = ½ + ½ y`), drawn before or after the panels
//!   (`draw_ground_first`).

use crate::texture::TextureImage;
use rayon::prelude::*;

/// One panel of an old_style landscape: which texture and the part of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SidePanel {
    /// Index into the side textures (`texN`).
    pub tex: usize,
    /// `x0, y0, x1, y1` texture coordinates (0…1, y from the bottom).
    pub coords: [f64; 4],
}

/// The vertical placement of old_style panels and fog (Stellarium's keys, degrees).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// `decor_angle_shift` / `fog_angle_shift`: the bottom, degrees.
    pub shift_deg: f64,
    /// `decor_alt_angle` / `fog_alt_angle`: the extent, degrees.
    pub alt_deg: f64,
}

/// How a photo landscape's textures lie on the sphere.
#[derive(Debug, Clone)]
pub enum Mapping {
    /// `type = spherical`.
    Spherical {
        /// `angle_rotatez`, degrees.
        rot_deg: f64,
        /// `maptex_top` (or the fog's/illumination's own), degrees.
        top_deg: f64,
        /// `maptex_bottom`, degrees.
        bottom_deg: f64,
        /// `bottom_cap_color` as 8-bit sRGB, opaque, below `bottom_deg`.
        bottom_cap: Option<[u8; 3]>,
    },
    /// `type = fisheye`.
    Fisheye {
        /// `angle_rotatez`, degrees.
        rot_deg: f64,
        /// `texturefov`, degrees (the circle's full angle).
        fov_deg: f64,
    },
    /// `type = old_style`.
    OldStyle(OldStyle),
}

/// The geometry of an old_style landscape.
#[derive(Debug, Clone)]
pub struct OldStyle {
    /// `side0 …`, in order round the horizon.
    pub sides: Vec<SidePanel>,
    /// `nb_decor_repeat` (≥ 1).
    pub repeat: usize,
    /// `decor_angle_shift`, `decor_alt_angle`.
    pub decor: Band,
    /// `decor_angle_rotatez`, degrees.
    pub rot_deg: f64,
    /// `ground_angle_shift`, degrees.
    pub ground_shift_deg: f64,
    /// `ground_angle_rotatez`, degrees.
    pub ground_rot_deg: f64,
    /// `draw_ground_first`.
    pub ground_first: bool,
    /// `tan_mode`.
    pub tan_mode: bool,
    /// `calibrated`.
    pub calibrated: bool,
    /// `fog_angle_shift`, `fog_alt_angle`.
    pub fog: Band,
}

impl OldStyle {
    /// The panel's `y` (0 bottom … 1 top) at altitude `h` (degrees), per Stellarium's modes.
    fn panel_y(&self, h: f64) -> f64 {
        let (s, a) = (self.decor.shift_deg, self.decor.alt_deg);
        let tan = |d: f64| d.to_radians().tan();
        let sin = |d: f64| d.to_radians().sin();
        match (self.calibrated, self.tan_mode) {
            (true, false) => (h - s) / a,
            (true, true) => (tan(h) - tan(s)) / (tan(s + a) - tan(s)),
            (false, true) => (tan(h) - tan(s)) / tan(a),
            (false, false) => (tan(h) - sin(s)) / sin(a),
        }
    }

    /// (side index, panel-local x in [0, 1)) at true azimuth `az` (degrees).
    fn panel_at(&self, az: f64) -> (usize, f64) {
        let slots = (self.sides.len() * self.repeat.max(1)) as f64;
        let phot = ((az - 90.0 - self.rot_deg) / 360.0).rem_euclid(1.0);
        let f = phot * slots;
        let slot = (f.floor() as usize).min(slots as usize - 1);
        (slot % self.sides.len(), f - f.floor())
    }
}

/// The textures of one layer (the landscape itself, its fog or its illumination).
#[derive(Debug, Clone)]
pub struct Layer {
    /// The mapping (for old_style: the panels; `textures[i]` is `texI`, `None` where absent).
    pub mapping: Mapping,
    /// The textures (one for spherical and fisheye; the side textures, then the ground for
    /// old_style).
    pub textures: Vec<Option<TextureImage>>,
    /// old_style only: the ground texture.
    pub ground: Option<TextureImage>,
    /// old_style only: this layer is the fog band (`textures[0]` the fog texture on its
    /// cylinder) rather than the panels and the ground.
    pub old_style_fog: bool,
}

/// A colour sample, premultiplied, channels 0…1.
type Px = [f32; 4];

#[inline(always)]
fn fetch(t: &TextureImage, x: i64, y: i64, wrap_x: bool) -> Px {
    let w = t.width as i64;
    let h = t.height as i64;
    let x = if (0..w).contains(&x) {
        x
    } else if wrap_x {
        x.rem_euclid(w)
    } else {
        x.clamp(0, w - 1)
    };
    let y = y.clamp(0, h - 1);
    let i = ((y * w + x) * 4) as usize;
    let p: [u8; 4] = t.rgba.get(i..i + 4).and_then(|p| p.try_into().ok()).unwrap_or([0; 4]);
    const K: f32 = 1.0 / 255.0;
    let a = p[3] as f32 * K;
    let s = a * K;
    [p[0] as f32 * s, p[1] as f32 * s, p[2] as f32 * s, a]
}

/// Samples `t` at (u, t) texture coordinates: bilinear (premultiplied) or nearest (as
/// Stellarium's `QImage::pixel` in `getOpacity`).
#[inline]
fn sample(tex: &TextureImage, u: f64, tc: f64, wrap_x: bool, bilinear: bool) -> Px {
    let fx = u * tex.width as f64;
    let fy = (1.0 - tc) * tex.height as f64;
    if !bilinear {
        return fetch(tex, fx.floor() as i64, fy.floor() as i64, wrap_x);
    }
    let (px, py) = (fx - 0.5, fy - 0.5);
    let (x0, y0) = (px.floor(), py.floor());
    let (ax, ay) = ((px - x0) as f32, (py - y0) as f32);
    let (x0, y0) = (x0 as i64, y0 as i64);
    let p00 = fetch(tex, x0, y0, wrap_x);
    let p10 = fetch(tex, x0 + 1, y0, wrap_x);
    let p01 = fetch(tex, x0, y0 + 1, wrap_x);
    let p11 = fetch(tex, x0 + 1, y0 + 1, wrap_x);
    let mut out = [0.0f32; 4];
    for c in 0..4 {
        let top = p00[c] + (p10[c] - p00[c]) * ax;
        let bot = p01[c] + (p11[c] - p01[c]) * ax;
        out[c] = top + (bot - top) * ay;
    }
    out
}

/// `top` over `bottom`, premultiplied.
fn over(top: Px, bottom: Px) -> Px {
    let k = 1.0 - top[3];
    [top[0] + bottom[0] * k, top[1] + bottom[1] * k, top[2] + bottom[2] * k, top[3] + bottom[3] * k]
}

const CLEAR: Px = [0.0; 4];

impl Layer {
    /// The layer's colour (premultiplied) toward true azimuth `az` and altitude `h`, degrees.
    pub fn color_at(&self, az: f64, h: f64, bilinear: bool) -> Px {
        match &self.mapping {
            Mapping::Spherical { rot_deg, top_deg, bottom_deg, bottom_cap } => {
                let Some(Some(tex)) = self.textures.first() else { return CLEAR };
                if h > *top_deg {
                    return CLEAR;
                }
                if h < *bottom_deg {
                    return match bottom_cap {
                        Some(c) => [c[0] as f32 / 255.0, c[1] as f32 / 255.0, c[2] as f32 / 255.0, 1.0],
                        None => CLEAR,
                    };
                }
                let u = ((az - 90.0 - rot_deg) / 360.0).rem_euclid(1.0);
                let t = (h - bottom_deg) / (top_deg - bottom_deg);
                sample(tex, u, t, true, bilinear)
            }
            Mapping::Fisheye { rot_deg, fov_deg } => {
                let Some(Some(tex)) = self.textures.first() else { return CLEAR };
                let r = ((90.0 - h) / (fov_deg / 2.0)).min(1.0);
                let a = (az - rot_deg).to_radians();
                let u = 0.5 * (1.0 + r * a.sin());
                let from_top = 0.5 * (1.0 + r * a.cos());
                sample(tex, u, 1.0 - from_top, false, bilinear)
            }
            Mapping::OldStyle(o) if self.old_style_fog => self.fog_band_at(o, az, h, bilinear),
            Mapping::OldStyle(o) => {
                let decor = self.decor_at(o, az, h, bilinear);
                let ground = self.ground_at(o, az, h, bilinear);
                if o.ground_first {
                    over(decor, ground)
                } else {
                    over(ground, decor)
                }
            }
        }
    }

    fn decor_at(&self, o: &OldStyle, az: f64, h: f64, bilinear: bool) -> Px {
        if o.sides.is_empty() {
            return CLEAR;
        }
        let y = o.panel_y(h);
        if !(0.0..=1.0).contains(&y) || !y.is_finite() {
            return CLEAR;
        }
        let (i, x_in) = o.panel_at(az);
        let side = o.sides[i];
        let Some(Some(tex)) = self.textures.get(side.tex) else { return CLEAR };
        let c = side.coords;
        sample(tex, c[0] + x_in * (c[2] - c[0]), c[1] + y * (c[3] - c[1]), false, bilinear)
    }

    fn ground_at(&self, o: &OldStyle, az: f64, h: f64, bilinear: bool) -> Px {
        let Some(tex) = &self.ground else { return CLEAR };
        let s = o.ground_shift_deg.to_radians();
        let vshift = if o.tan_mode || o.calibrated { s.tan() } else { s.sin() };
        if h >= 0.0 || vshift >= 0.0 {
            return CLEAR;
        }
        let rho = vshift / h.to_radians().tan();
        if rho > 1.0 {
            return CLEAR;
        }
        // Stellarium's frame: x = south, y = east; internal azimuth φ = 180° − A.
        let psi = (180.0 - az - o.ground_rot_deg).to_radians();
        let (xl, yl) = (rho * psi.cos(), rho * psi.sin());
        sample(tex, 0.5 + 0.5 * xl, 0.5 + 0.5 * yl, false, bilinear)
    }

    /// Fog of an old_style landscape: the fog texture on its cylinder (`u` from east like the
    /// panels, turned with them only when calibrated, as Stellarium's drawFog does).
    fn fog_band_at(&self, o: &OldStyle, az: f64, h: f64, bilinear: bool) -> Px {
        let Some(Some(tex)) = self.textures.first() else { return CLEAR };
        let tan = |d: f64| d.to_radians().tan();
        let sin = |d: f64| d.to_radians().sin();
        let (s, a) = (o.fog.shift_deg, o.fog.alt_deg);
        let vpos = if o.tan_mode || o.calibrated { tan(s) } else { sin(s) };
        let height = if o.calibrated {
            tan(a + s) - tan(s)
        } else if o.tan_mode {
            tan(a)
        } else {
            sin(a)
        };
        let y = (tan(h) - vpos) / height;
        if !(0.0..=1.0).contains(&y) || !y.is_finite() {
            return CLEAR;
        }
        let rot = if o.calibrated { o.rot_deg } else { 0.0 };
        let u = ((az - 90.0 - rot) / 360.0).rem_euclid(1.0);
        sample(tex, u, y, true, bilinear)
    }
}

/// Resamples `f(az, h)` (premultiplied colour toward true azimuth `az`, altitude `h`, degrees)
/// into a `width × width/2` equirectangular RGBA8 image: column `x` at azimuth
/// `(x + ½)/W · 360°`, row `y` at altitude `90° − (y + ½)/H · 180°`, straight alpha.
pub fn resample(name: &str, width: u32, f: &(dyn Fn(f64, f64) -> Px + Sync)) -> TextureImage {
    let w = width.max(2) & !1;
    let h = w / 2;
    let mut rgba = vec![0u8; w as usize * h as usize * 4];
    rgba.par_chunks_mut(w as usize * 4).enumerate().for_each(|(y, row)| {
        let alt = 90.0 - (y as f64 + 0.5) / h as f64 * 180.0;
        for (x, px) in row.chunks_exact_mut(4).enumerate() {
            let az = (x as f64 + 0.5) / w as f64 * 360.0;
            let c = f(az, alt);
            let a = c[3].clamp(0.0, 1.0);
            if a > 0.0 {
                for k in 0..3 {
                    px[k] = ((c[k] / a).clamp(0.0, 1.0) * 255.0).round() as u8;
                }
            }
            px[3] = (a * 255.0).round() as u8;
        }
    });
    let has_alpha = rgba.chunks_exact(4).any(|p| p[3] < 255);
    TextureImage { path: name.to_string(), width: w, height: h, rgba, has_alpha, source_size: [w, h], downscaled: None }
}

/// The horizon as Stellarium's `getOpacity` sees a photo landscape: for each of `n` azimuths
/// (sample `k` at `k·360°/n`), the highest altitude (scanning down from the zenith in steps of
/// `step_deg`) where the nearest texel's alpha is ≥ ½; −90° where none is.
pub fn horizon_from_opacity(n: usize, step_deg: f64, alpha_at: &(dyn Fn(f64, f64) -> f32 + Sync)) -> Vec<f64> {
    let steps = (180.0 / step_deg).ceil() as usize;
    (0..n.max(1))
        .into_par_iter()
        .map(|k| {
            let az = k as f64 * 360.0 / n.max(1) as f64;
            (0..=steps)
                .map(|s| (90.0 - s as f64 * step_deg).max(-90.0))
                .find(|&h| alpha_at(az, h) >= 0.5)
                .unwrap_or(-90.0)
        })
        .collect()
}

/// A horizon line drawn as a panorama of the same grid as [`resample`]'s (`width × width/2`,
/// column `x` at azimuth `(x + ½)/W · 360°`): `rgb` (8-bit sRGB) below the line, sky above,
/// alpha the fraction of each pixel's altitude span below the line (antialiased vertically).
/// What a polygonal landscape's fill looks like before Stellarium's brightness is applied.
pub fn rasterize_horizon(
    name: &str,
    line: &crate::horizon_line::HorizonLine,
    rgb: [u8; 3],
    width: u32,
) -> TextureImage {
    let w = width.max(2) & !1;
    let h = w / 2;
    let tops: Vec<f64> = (0..w).map(|x| line.altitude_at((x as f64 + 0.5) / w as f64 * 360.0)).collect();
    let mut rgba = vec![0u8; w as usize * h as usize * 4];
    rgba.par_chunks_mut(w as usize * 4).enumerate().for_each(|(y, row)| {
        let a_top = 90.0 - y as f64 / h as f64 * 180.0;
        let a_bot = 90.0 - (y + 1) as f64 / h as f64 * 180.0;
        for (px, &top) in row.chunks_exact_mut(4).zip(&tops) {
            let cover = ((top - a_bot) / (a_top - a_bot)).clamp(0.0, 1.0);
            if cover > 0.0 {
                px[..3].copy_from_slice(&rgb);
                px[3] = (cover * 255.0).round() as u8;
            }
        }
    });
    let has_alpha = rgba.chunks_exact(4).any(|p| p[3] < 255);
    TextureImage { path: name.to_string(), width: w, height: h, rgba, has_alpha, source_size: [w, h], downscaled: None }
}
