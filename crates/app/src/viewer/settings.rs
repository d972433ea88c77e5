//! The viewer's render settings, kept between runs in `$XDG_CONFIG_HOME/scenery3d/viewer.json`
//! (or `~/.config/scenery3d/viewer.json`), written atomically (a temporary file, then a rename).

use super::keys::Navigation;
use crate::output::atomically;
use crate::shadow_args::ShadowArgs;
use anyhow::{Context, Result};
use render::offscreen::Torch;
use render::shadow::{ShadowFilter, ShadowSettings};
use scene::Scene;
use std::path::{Path, PathBuf};

/// What the render settings panel sets. Unknown or missing fields take their defaults, so an
/// older or newer file still loads.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Settings {
    /// Shadows on.
    pub shadows: bool,
    /// Shadow cascades, 1 to 4.
    pub splits: u32,
    /// Side of each shadow map, texels (256 to 8192).
    pub map_size: u32,
    /// The shadow filter by its command-line name (hard, pcf, poisson16, poisson64, pcss).
    pub filter: String,
    /// Normal mapping on.
    pub normal_maps: bool,
    /// Parallax occlusion mapping on.
    pub parallax: bool,
    /// The torch (a point light at the eye) on.
    pub torch: bool,
    /// The torch's brightness (Stellarium's default 0.5).
    pub torch_brightness: f32,
    /// The torch's range, metres.
    pub torch_range: f32,
    /// Wait for the display's vertical blank.
    pub vsync: bool,
    /// Show the debug overlay (frame time, triangles, culling, splits).
    pub debug_overlay: bool,
    /// Levels of detail of large meshes (render::lod): far clusters of a scan drawn coarser,
    /// their error under a pixel; off draws every triangle.
    pub lod: bool,
    /// Walls stop the walker (the scene's shadow-casting surfaces, by ray casting).
    pub collision: bool,
    /// Multisample anti-aliasing: samples per pixel, 1 (off) or 4.
    pub msaa: u32,
    /// The sky and light by `--sky` name: `atmosphere` (physically based, tone-mapped) or
    /// `stellarium` (Stellarium's light model over a plain background).
    pub sky: String,
    /// The projection by `--projection` name (perspective, fisheye, stereographic, equirect,
    /// cylindrical, domemaster).
    pub projection: String,
    /// FOV across the width of the fisheye, stereographic and cylindrical projections, degrees
    /// (90 to 360).
    pub projection_fov: f64,
    /// Stops added to the automatic exposure of the physical sky.
    pub exposure_compensation_ev: f64,
    /// Seconds between redraws of the cube faces while only time passes (Stellarium's lazy
    /// cube updates; moving or changing an option redraws at once).
    pub cube_interval_s: f64,
    /// The keyboard layout by [`Navigation`] name: `stellarium` (arrows turn, Ctrl+arrows
    /// walk) or `wasd` (arrows walk).
    pub navigation: String,
    /// Draw the 3D view at a lower resolution, with lighter shadows, while moving when frames
    /// are slow (always on a software adapter), and at full quality once still.
    pub dynamic_resolution: bool,
    /// The keys panel (F1) has been opened once: the start hint "F1: keys" is no longer shown.
    pub keys_seen: bool,
    /// Draw the landscape, the terrain and the ground beyond the model (G), and let them hide
    /// the light.
    pub landscape: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            shadows: true,
            splits: 4,
            map_size: 2048,
            filter: "pcss".into(),
            normal_maps: true,
            parallax: true,
            torch: false,
            torch_brightness: 0.5,
            torch_range: 5.0,
            vsync: true,
            debug_overlay: false,
            lod: true,
            collision: false,
            msaa: 1,
            sky: "atmosphere".into(),
            projection: "perspective".into(),
            projection_fov: 180.0,
            cube_interval_s: 1.0,
            exposure_compensation_ev: 0.0,
            navigation: Navigation::default().name().into(),
            dynamic_resolution: true,
            keys_seen: false,
            landscape: true,
        }
    }
}

impl Settings {
    /// The same with every number inside its range and a known filter.
    pub fn sanitized(mut self) -> Settings {
        let d = Settings::default();
        self.splits = self.splits.clamp(1, 4);
        if self.msaa != 4 {
            self.msaa = 1;
        }
        self.map_size = self.map_size.clamp(256, 8192).next_power_of_two().min(8192);
        if !render::projection::Projection::ALL.iter().any(|(n, _)| *n == self.projection) {
            self.projection = d.projection.clone();
        }
        self.projection_fov =
            if self.projection_fov.is_finite() { self.projection_fov.clamp(90.0, 360.0) } else { d.projection_fov };
        self.exposure_compensation_ev = if self.exposure_compensation_ev.is_finite() {
            self.exposure_compensation_ev.clamp(-6.0, 6.0)
        } else {
            d.exposure_compensation_ev
        };
        self.cube_interval_s =
            if self.cube_interval_s.is_finite() { self.cube_interval_s.clamp(0.0, 60.0) } else { d.cube_interval_s };
        if crate::frame::SkyMode::from_name(&self.sky).is_none() {
            self.sky = d.sky.clone();
        }
        if Navigation::from_name(&self.navigation).is_none() {
            self.navigation = d.navigation.clone();
        }
        if !ShadowFilter::ALL.iter().any(|(n, _)| *n == self.filter) {
            self.filter = d.filter;
        }
        if !(self.torch_brightness.is_finite() && self.torch_brightness >= 0.0) {
            self.torch_brightness = d.torch_brightness;
        }
        if !(self.torch_range.is_finite() && self.torch_range > 0.0) {
            self.torch_range = d.torch_range;
        }
        self
    }

    /// The renderer's shadow settings for scene `sc` (its shadowDistance and split weight),
    /// through the same rules as `render`'s options.
    pub fn shadow_settings(&self, sc: &Scene) -> ShadowSettings {
        let args = ShadowArgs {
            no_shadows: !self.shadows,
            shadow_splits: self.splits,
            shadow_size: self.map_size,
            shadow_filter: ShadowFilter::ALL
                .iter()
                .find(|(n, _)| *n == self.filter)
                .map_or(ShadowFilter::default(), |(_, f)| *f),
            no_shadow_focus: false,
            shadow_distance: None,
            shadow_split_weight: None,
            shadow_debug: None,
        };
        args.settings(sc).unwrap_or_else(|_| ShadowSettings { enabled: self.shadows, ..ShadowSettings::default() })
    }

    /// The keyboard layout.
    pub fn navigation(&self) -> Navigation {
        Navigation::from_name(&self.navigation).unwrap_or_default()
    }

    /// The torch, when on.
    pub fn torch(&self) -> Option<Torch> {
        self.torch.then_some(Torch { brightness: self.torch_brightness, range: self.torch_range })
    }
}

/// `$XDG_CONFIG_HOME/scenery3d/viewer.json`, else `~/.config/scenery3d/viewer.json`; `None`
/// without either variable.
pub fn default_path() -> Option<PathBuf> {
    let non_empty = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty()).map(PathBuf::from);
    let base = non_empty("XDG_CONFIG_HOME").or_else(|| non_empty("HOME").map(|h| h.join(".config")))?;
    Some(base.join("scenery3d").join("viewer.json"))
}

/// Reads the settings at `path`: the defaults when there is no file; an unreadable or broken
/// file gives the defaults and a warning.
pub fn load(path: &Path) -> (Settings, Option<String>) {
    match std::fs::read_to_string(path) {
        Ok(text) => match serde_json::from_str::<Settings>(&text) {
            Ok(s) => (s.sanitized(), None),
            Err(e) => (Settings::default(), Some(format!("{}: {e}; using the default settings", path.display()))),
        },
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => (Settings::default(), None),
        Err(e) => (Settings::default(), Some(format!("{}: {e}; using the default settings", path.display()))),
    }
}

/// Writes `s` to `path` atomically, making its folder if needed.
pub fn save(path: &Path, s: &Settings) -> Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))?;
    }
    let text = serde_json::to_string_pretty(s)?;
    atomically(path, |mut f| {
        use std::io::Write;
        f.write_all(text.as_bytes()).with_context(|| format!("{}", path.display()))?;
        f.sync_all().with_context(|| format!("{}", path.display()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_defaults_and_repair() {
        let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let path = dir.path().join("scenery3d").join("viewer.json");
        assert_eq!(load(&path), (Settings::default(), None), "no file: defaults, no warning");
        let s = Settings {
            shadows: false,
            splits: 2,
            filter: "poisson16".into(),
            torch: true,
            collision: true,
            navigation: "wasd".into(),
            dynamic_resolution: false,
            keys_seen: true,
            ..Settings::default()
        };
        save(&path, &s).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(load(&path).0, s);
        assert_eq!(load(&path).0.navigation(), Navigation::Wasd, "the layout is kept");
        let leftovers: Vec<_> = std::fs::read_dir(path.parent().unwrap_or(dir.path()))
            .unwrap_or_else(|e| panic!("{e}"))
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name() != "viewer.json")
            .collect();
        assert!(leftovers.is_empty(), "no temporary file is left");
        // Missing fields take defaults, bad values are repaired, garbage warns.
        std::fs::write(&path, r#"{"splits": 9, "filter": "blur", "map_size": 1000, "msaa": 3, "navigation": "vi"}"#)
            .unwrap_or_else(|e| panic!("{e}"));
        let (r, w) = load(&path);
        assert_eq!(r.navigation(), Navigation::Stellarium, "an unknown layout: the default");
        assert!(w.is_none() && r.splits == 4 && r.filter == "pcss" && r.map_size == 1024 && r.shadows);
        assert!(!r.collision, "an older file without the field: collision off");
        assert_eq!(r.msaa, 1, "3 samples: off");
        std::fs::write(&path, "{not json").unwrap_or_else(|e| panic!("{e}"));
        let (r, w) = load(&path);
        assert!(r == Settings::default() && w.is_some_and(|w| w.contains("viewer.json")));
    }
}
