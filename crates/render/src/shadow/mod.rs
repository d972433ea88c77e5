//! Shadows of the directional light (the thesis' §3.2): which shadow maps a frame needs
//! ([`plan`]), how they are focused ([`focus`]) and split ([`cascades`]), and the pass that draws
//! them ([`pass`]).

pub mod accuracy;
pub mod cascades;
pub mod focus;
pub mod map_view;
pub mod pass;

use crate::camera::Camera;
use focus::{Crop, Hexahedron, LightBasis, ViewFrustum};
use glam::DVec3;
use scene::aabb::Aabb;

/// How the main pass filters the shadow map (thesis §3.2.4). With the `clap` feature it is a
/// `clap::ValueEnum` under the names of [`ShadowFilter::ALL`] (`--shadow-filter`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum ShadowFilter {
    /// The nearest texel: hard, aliased edges (for measurements).
    Hard,
    /// The hardware's bilinear 2×2 percentage-closer filter.
    Pcf,
    /// 16 Poisson-disk taps of 2×2 PCF, rotated per pixel.
    Poisson16,
    /// 64 Poisson-disk taps, rotated per pixel.
    Poisson64,
    /// Percentage-closer soft shadows with the penumbra of the light's angular size.
    #[default]
    Pcss,
}

impl ShadowFilter {
    /// Every filter, by its command-line name.
    pub const ALL: [(&'static str, ShadowFilter); 5] = [
        ("hard", ShadowFilter::Hard),
        ("pcf", ShadowFilter::Pcf),
        ("poisson16", ShadowFilter::Poisson16),
        ("poisson64", ShadowFilter::Poisson64),
        ("pcss", ShadowFilter::Pcss),
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        Self::ALL.iter().find(|(_, f)| *f == self).map_or("pcss", |(n, _)| n)
    }

    /// The number the shader reads.
    pub fn shader_id(self) -> f32 {
        match self {
            ShadowFilter::Hard => 0.0,
            ShadowFilter::Pcf => 1.0,
            ShadowFilter::Poisson16 => 2.0,
            ShadowFilter::Poisson64 => 3.0,
            ShadowFilter::Pcss => 4.0,
        }
    }
}

/// The shadow options of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowSettings {
    /// Shadows on or off.
    pub enabled: bool,
    /// Number of cascades, 1 to 4.
    pub splits: u32,
    /// Side of each shadow map in texels, 256 to 8192 (capped by the device).
    pub map_size: u32,
    /// The filter.
    pub filter: ShadowFilter,
    /// Focus each map on the visible receivers (off: one map over the whole scene box, the
    /// thesis' unfocused baseline; splits are then ignored).
    pub focus: bool,
    /// Shadows end at this view distance, metres (the scene's shadowDistance).
    pub distance: f64,
    /// λ of the practical split scheme (the scene's shadowSplitWeight or its heuristic).
    pub split_weight: f64,
    /// Snap the maps to whole texels so edges do not shimmer while the camera moves.
    pub snap: bool,
    /// The share of each split over which it blends into the next.
    pub blend_band: f32,
    /// Radius of the fixed Poisson filters and the smallest PCSS radius, in texels.
    pub pcf_radius: f32,
    /// Tint the fragments by the split they read (debug view).
    pub show_splits: bool,
    /// Receiver offset along its normal, texels of its split (× the sine of the light's angle
    /// of incidence), against acne (§3.2.2.1).
    pub normal_offset: f32,
    /// Constant depth bias, texels of the split.
    pub depth_bias: f32,
}

const NORMAL_OFFSET: f32 = 0.0;
const DEPTH_BIAS: f32 = 0.25;

impl Default for ShadowSettings {
    fn default() -> Self {
        ShadowSettings {
            enabled: true,
            splits: 4,
            map_size: 2048,
            filter: ShadowFilter::default(),
            focus: true,
            distance: 10_000.0,
            split_weight: 0.8,
            snap: true,
            blend_band: 0.1,
            pcf_radius: 1.5,
            show_splits: false,
            normal_offset: NORMAL_OFFSET,
            depth_bias: DEPTH_BIAS,
        }
    }
}

/// One shadow map of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplitPlan {
    /// View distance where the split begins, metres.
    pub near: f64,
    /// View distance where it ends, metres.
    pub far: f64,
    /// Its projection; `None` when no receiver of the scene is in it (nothing to draw).
    pub crop: Option<Crop>,
}

/// The shadow maps of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ShadowPlan {
    /// The light basis (world frame).
    pub basis: LightBasis,
    /// The splits, nearest first.
    pub splits: Vec<SplitPlan>,
    /// Shadows fade out over the last split's blend band (they end at the shadow distance
    /// before the scene does).
    pub fade_at_end: bool,
}

/// Decides the shadow maps for `camera` (image aspect `aspect` = width / height) over a scene
/// bounded by `bounds` (world frame), for a light toward the unit vector `to_light`. `None` when
/// shadows are off, the light direction is not a direction, or the scene is empty.
pub fn plan(camera: &Camera, aspect: f64, bounds: &Aabb, to_light: DVec3, s: &ShadowSettings) -> Option<ShadowPlan> {
    if !s.enabled || bounds.is_empty() || !to_light.is_finite() || to_light.length_squared() < 1e-12 {
        return None;
    }
    // The box, padded so that a scene that is a single plane still has a volume.
    let (min, max) = (DVec3::from_array(bounds.min.map(f64::from)), DVec3::from_array(bounds.max.map(f64::from)));
    let pad = DVec3::splat(1e-3 * (max - min).max_element() + 0.01);
    let (min, max) = (min - pad, max + pad);
    let scene_box = Hexahedron::from_box(min, max);
    let basis = LightBasis::new(to_light);
    let size = s.map_size.max(1);
    if !s.focus {
        let crop = focus::crop(&basis, &scene_box.corners, &scene_box, size, false);
        return Some(ShadowPlan {
            basis,
            splits: vec![SplitPlan { near: 0.0, far: f64::MAX, crop }],
            fade_at_end: false,
        });
    }
    let dir = camera.direction();
    let right = {
        let r = dir.cross(DVec3::Z);
        if r.length_squared() < 1e-24 {
            DVec3::X
        } else {
            r.normalize()
        }
    };
    let up = right.cross(dir);
    let fov_x = camera.fov_deg.clamp(0.1, 179.0).to_radians();
    let tan_x = (fov_x / 2.0).tan();
    let tan_y = tan_x / aspect.max(1e-6);
    let shadow_far = s.distance.min(camera.far).max(camera.near * 1.01);
    let range = cascades::depth_range_of_box(camera.eye, dir, min, max, camera.near, shadow_far);
    let Some((lo, hi)) = range else {
        return Some(ShadowPlan { basis, splits: Vec::new(), fade_at_end: false });
    };
    let view = ViewFrustum { eye: camera.eye, dir, right, up, tan_x, tan_y };
    let n = s.splits.clamp(1, 4) as usize;
    let bounds_of_splits = cascades::practical_splits(lo, hi, n, s.split_weight);
    let splits = bounds_of_splits
        .windows(2)
        .map(|w| {
            let slice = Hexahedron::frustum_slice(&view, w[0], w[1]);
            let receivers = focus::intersection_points(&slice, &scene_box);
            SplitPlan { near: w[0], far: w[1], crop: focus::crop(&basis, &receivers, &scene_box, size, s.snap) }
        })
        .collect();
    let box_far =
        cascades::depth_range_of_box(camera.eye, dir, min, max, camera.near, f64::INFINITY).map_or(hi, |r| r.1);
    Some(ShadowPlan { basis, splits, fade_at_end: box_far > shadow_far + 1e-9 })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> Camera {
        Camera {
            eye: DVec3::new(0.0, -40.0, 1.7),
            azimuth_deg: 0.0,
            altitude_deg: -5.0,
            fov_deg: 60.0,
            near: 0.3,
            far: 10_000.0,
        }
    }

    #[test]
    fn focused_cascades_are_smaller_near_the_eye() {
        let b = Aabb { min: [-50.0, -50.0, 0.0], max: [50.0, 50.0, 5.0] };
        let p = plan(&cam(), 16.0 / 9.0, &b, DVec3::new(0.5, -0.5, 0.7).normalize(), &ShadowSettings::default())
            .unwrap_or_else(|| panic!("no plan"));
        assert_eq!(p.splits.len(), 4);
        let texels: Vec<f64> = p.splits.iter().map(|s| s.crop.map_or(f64::MAX, |c| c.texel_m)).collect();
        assert!(texels.windows(2).all(|w| w[0] < w[1]), "{texels:?}");
        // The whole scene box (≈ 141 m across in the light's view) in one 2048 map: ≥ 5 cm texels;
        // the first cascade must be far finer.
        let unfocused = plan(
            &cam(),
            16.0 / 9.0,
            &b,
            DVec3::new(0.5, -0.5, 0.7).normalize(),
            &ShadowSettings { focus: false, ..Default::default() },
        )
        .unwrap_or_else(|| panic!("no plan"));
        let t0 = unfocused.splits[0].crop.map_or(0.0, |c| c.texel_m);
        assert!(t0 > 0.05 && texels[0] < t0 / 10.0, "{t0} {texels:?}");
        // The splits end where the box ends along the view (≈ 90 m), not at camFarZ.
        let last = p.splits.last().map_or(0.0, |s| s.far);
        assert!(last < 100.0, "{last}");
    }

    #[test]
    fn degenerate_inputs_give_plans_without_nan() {
        let flat = Aabb { min: [-10.0, -10.0, 0.0], max: [10.0, 10.0, 0.0] };
        for l in [DVec3::Z, DVec3::X, DVec3::new(0.0, 0.0, -1.0)] {
            let p = plan(&cam(), 1.0, &flat, l, &ShadowSettings::default()).unwrap_or_else(|| panic!());
            for s in &p.splits {
                if let Some(c) = s.crop {
                    assert!(c.matrix.to_cols_array().iter().all(|x| x.is_finite()), "{l:?}");
                }
            }
        }
        assert!(plan(&cam(), 1.0, &flat, DVec3::ZERO, &ShadowSettings::default()).is_none());
        let zero = ShadowSettings { distance: 0.0, ..Default::default() };
        let p = plan(&cam(), 1.0, &flat, DVec3::Z, &zero).unwrap_or_else(|| panic!());
        assert!(p.splits.iter().all(|s| s.near.is_finite() && s.far.is_finite()));
    }
}
