//! F12 / Ctrl+S: the scene without the panels through the chosen projection, written as a PNG
//! with `render`'s text chunks.

use super::Viewer;
use crate::frame::{light_diameter, options_text, png_text, Metadata};
use crate::output::write_png;
use anyhow::{anyhow, Context, Result};
use render::offscreen::{FrameSettings, Renderer};
use render::projection::Projection;
use std::path::PathBuf;

impl Viewer {
    /// Renders the scene (without the panels) at the window's size and writes it as PNG with
    /// `render`'s text chunks into `$XDG_PICTURES_DIR`, else the current folder.
    pub fn screenshot(&mut self) -> Result<PathBuf> {
        self.follow_sky();
        let fs = self.frame_settings();
        if self.shot_renderer.is_none() {
            self.shot_renderer = Some(Renderer::new(&self.gpu, &self.gs, self.renderer_samples));
        }
        let sky_frame = self.lit_sky.as_ref().and_then(|(_, _, l)| l.sky.as_ref());
        let projection = self.projection();
        let r = self.shot_renderer.as_mut().ok_or_else(|| anyhow!("no renderer"))?;
        r.set_sky(&self.gpu, sky_frame);
        r.set_lod(self.settings.lod);
        let layer = self.settings.landscape.then(|| self.site.layer(&self.sc, fs.camera.eye)).flatten();
        r.set_landscape(&self.gpu, layer.as_ref())?;
        let shot = match projection {
            Projection::Fisheye | Projection::Stereographic | Projection::Cylindrical => FrameSettings {
                camera: render::camera::Camera { fov_deg: self.settings.projection_fov, ..fs.camera },
                ..fs
            },
            _ => fs,
        };
        let f = r.render_projected(&self.gpu, &self.gs, &self.sc, &shot, projection, None)?;
        let refraction = if self.model.no_refraction {
            "off".to_string()
        } else {
            format!("{} hPa {} °C", self.model.pressure, self.model.temperature)
        };
        let text = png_text(&Metadata {
            scene: &self.sc,
            sky: &self.sky,
            calendar: self.model.calendar(),
            cam_desc: if self.walker.fly { "viewer (flying)" } else { "viewer (walking)" },
            camera: &fs.camera,
            options: format!(
                "projection {}, {}, {}",
                projection.name(),
                options_text(
                    (fs.width, fs.height, self.renderer_samples),
                    &self.look(),
                    &fs.shadows,
                    light_diameter(&self.sky),
                    &refraction,
                ),
                self.lit_sky.as_ref().map_or("", |(_, _, l)| l.description.as_str())
            ),
            adapter: self.gpu.summary.to_string(),
        });
        let path = screenshot_path(&self.sc.id)?;
        write_png(&path, &f.image, &text)?;
        Ok(path)
    }
}

/// `scenery3d-ID-NNNN.png`, the first number not taken, in `$XDG_PICTURES_DIR` (when it is
/// set and a folder) or the current folder.
fn screenshot_path(id: &str) -> Result<PathBuf> {
    let dir = std::env::var_os("XDG_PICTURES_DIR")
        .filter(|d| !d.is_empty())
        .map(PathBuf::from)
        .filter(|d| d.is_dir())
        .unwrap_or_else(|| PathBuf::from("."));
    let safe: String = id.chars().map(|c| if c.is_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect();
    (0..10_000)
        .map(|k| dir.join(format!("scenery3d-{safe}-{k:04}.png")))
        .find(|p| !p.exists())
        .with_context(|| format!("{}: 10 000 screenshots already", dir.display()))
}
