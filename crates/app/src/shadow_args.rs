//! The shadow options of `render` and the viewer (`--no-shadows`, `--shadow-splits`,
//! `--shadow-filter`, …) and the renderer's [`ShadowSettings`] they give for a scene.

use anyhow::{bail, Result};
use render::shadow::{ShadowFilter, ShadowSettings};
use scene::Scene;

/// The shadow options of `render` (and the viewer).
#[derive(Debug, Clone, clap::Args)]
pub struct ShadowArgs {
    /// Switch shadows off.
    #[arg(long)]
    pub no_shadows: bool,
    /// Cascades of the shadow map, 1 to 4.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=4))]
    pub shadow_splits: u32,
    /// Side of each shadow map in texels, 256 to 8192 (capped by the device).
    #[arg(long, default_value_t = 2048, value_parser = clap::value_parser!(u32).range(256..=8192))]
    pub shadow_size: u32,
    /// Shadow filter: hard, pcf (hardware 2×2), poisson16, poisson64, or pcss (soft shadows from
    /// the light's true angular size).
    #[arg(long, value_enum, default_value_t = ShadowFilter::Pcss)]
    pub shadow_filter: ShadowFilter,
    /// One shadow map over the whole scene instead of maps focused on what the camera sees
    /// (the unfocused baseline of the thesis; --shadow-splits is then ignored).
    #[arg(long)]
    pub no_shadow_focus: bool,
    /// Shadows end at this distance from the eye, metres (default: the scene's shadowDistance).
    #[arg(long)]
    pub shadow_distance: Option<f64>,
    /// Split weight λ of the practical split scheme, 0 (uniform) to 1 (logarithmic) (default:
    /// the scene's shadowSplitWeight or Stellarium's heuristic).
    #[arg(long)]
    pub shadow_split_weight: Option<f64>,
    /// Debug views: `splits` tints the picture by the cascade each pixel reads; `maps` also
    /// writes each shadow map as `OUT.shadowmapN.png`.
    #[arg(long, value_enum)]
    pub shadow_debug: Option<ShadowDebug>,
}

/// The shadow debug views of `--shadow-debug`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ShadowDebug {
    /// Tint the picture by the cascade each pixel reads.
    Splits,
    /// Tint by cascade and write each shadow map as `OUT.shadowmapN.png`.
    Maps,
}

impl ShadowArgs {
    /// The renderer's settings for scene `sc`.
    pub fn settings(&self, sc: &Scene) -> Result<ShadowSettings> {
        if let Some(d) = self.shadow_distance.filter(|d| !(d.is_finite() && *d >= 0.0)) {
            bail!("--shadow-distance {d}: expected a distance of 0 m or more");
        }
        if let Some(w) = self.shadow_split_weight.filter(|w| !(0.0..=1.0).contains(w)) {
            bail!("--shadow-split-weight {w}: expected a number from 0 to 1");
        }
        Ok(ShadowSettings {
            enabled: !self.no_shadows,
            splits: self.shadow_splits,
            map_size: self.shadow_size,
            filter: self.shadow_filter,
            focus: !self.no_shadow_focus,
            distance: self.shadow_distance.unwrap_or(sc.info.shadow_distance),
            split_weight: self.shadow_split_weight.unwrap_or_else(|| sc.shadow_split_weight()),
            show_splits: self.shadow_debug.is_some(),
            ..ShadowSettings::default()
        })
    }
}
