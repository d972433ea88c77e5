//! The viewer's planetarium projections (fisheye, stereographic, equirectangular, cylindrical,
//! domemaster) through the renderer's cube faces, with Stellarium's lazy cube updates: the six
//! faces do not depend on the view direction, so turning only remaps them; they are drawn again
//! when the eye, the size or an option changes, and, while only time passes, at most once per
//! update interval.

use anyhow::Result;
use render::device::Gpu;
use render::gpu_scene::GpuScene;
use render::offscreen::{FrameLight, FrameSettings, FrameStats, Renderer};
use render::projection::{face_size, CubeFaces, Projection, Remapper};
use scene::Scene;
use std::time::Instant;

/// The largest cube face the viewer draws, pixels.
pub const MAX_FACE: u32 = 2048;

/// The faces, the remap and what the faces were drawn for.
#[derive(Default)]
pub struct CubeView {
    faces: Option<CubeFaces>,
    remapper: Option<(wgpu::TextureFormat, Remapper)>,
    /// The face settings (view-independent) the faces were drawn with, and when.
    drawn: Option<(FrameSettings, Instant)>,
}

/// The part of a face's settings that time alone does not change (the light zeroed).
fn without_light(fs: &FrameSettings) -> FrameSettings {
    FrameSettings { light: FrameLight::DARK, ..*fs }
}

/// Whether faces drawn for `drawn` `age_s` seconds ago must be drawn again for `want`: any
/// change but the light's at once, a change of the light (time passing) after `interval_s`.
pub fn stale(drawn: Option<&FrameSettings>, age_s: f64, want: &FrameSettings, interval_s: f64) -> bool {
    match drawn {
        None => true,
        Some(d) if without_light(d) != without_light(want) => true,
        Some(d) => d.light != want.light && age_s >= interval_s,
    }
}

impl CubeView {
    /// Forgets the faces (a new scene or renderer).
    pub fn clear(&mut self) {
        self.faces = None;
        self.drawn = None;
    }

    /// Draws `fs` (the viewer's frame: its camera, size and options) through `projection` into
    /// `target`, with `fov_deg` across the width for the projections that take one. The faces
    /// are drawn again only when [`stale`]; returns their statistics when they were.
    #[allow(clippy::too_many_arguments)]
    pub fn draw(
        &mut self,
        gpu: &Gpu,
        renderer: &mut Renderer,
        gs: &GpuScene,
        sc: &Scene,
        fs: &FrameSettings,
        (projection, fov_deg, interval_s): (Projection, f64, f64),
        target: &wgpu::TextureView,
    ) -> Result<Option<FrameStats>> {
        let max = gpu.device.limits().max_texture_dimension_2d.min(MAX_FACE);
        let n = face_size(projection, fs.width, fov_deg, max);
        let face_cam = render::camera::Camera { azimuth_deg: 0.0, altitude_deg: 0.0, fov_deg: 90.0, ..fs.camera };
        let want = FrameSettings { camera: face_cam, width: n, height: n, aovs: false, ..*fs };
        let age = self.drawn.as_ref().map_or(f64::INFINITY, |(_, t)| t.elapsed().as_secs_f64());
        let mut stats = None;
        if self.faces.as_ref().is_none_or(|f| f.size != n)
            || stale(self.drawn.as_ref().map(|d| &d.0), age, &want, interval_s)
        {
            stats = Some(renderer.render_faces(gpu, gs, sc, &want, n, &mut self.faces)?);
            self.drawn = Some((want, Instant::now()));
        }
        let format = renderer.format();
        if self.remapper.as_ref().is_none_or(|(f, _)| *f != format) {
            self.remapper = Some((format, Remapper::new(gpu, format)));
        }
        if let (Some(faces), Some((_, remap))) = (&self.faces, &self.remapper) {
            let out = FrameSettings { camera: render::camera::Camera { fov_deg, ..fs.camera }, ..*fs };
            remap.draw_into(gpu, faces, &out, projection, target);
        }
        Ok(stats)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;
    use render::camera::Camera;
    use render::shadow::ShadowSettings;

    fn settings(eye_x: f64, sun_z: f32) -> FrameSettings {
        let camera = Camera {
            eye: DVec3::new(eye_x, 0.0, 1.7),
            azimuth_deg: 0.0,
            altitude_deg: 0.0,
            fov_deg: 90.0,
            near: 0.3,
            far: 1000.0,
        };
        let light =
            FrameLight { direction: [0.0, 0.6, sun_z], directional: [0.5; 3], ambient: [0.1; 3], ..FrameLight::DARK };
        FrameSettings { sky: true, tone_map: true, ..FrameSettings::new(camera, (512, 512), light) }
    }

    #[test]
    fn moving_redraws_at_once_and_time_only_after_the_interval() {
        let a = settings(0.0, 0.8);
        assert!(stale(None, 0.0, &a, 1.0), "nothing drawn yet");
        assert!(!stale(Some(&a), 0.1, &a, 1.0), "nothing changed");
        assert!(stale(Some(&a), 0.1, &settings(0.01, 0.8), 1.0), "the eye moved 1 cm");
        let later = settings(0.0, 0.79);
        assert!(!stale(Some(&a), 0.5, &later, 1.0), "only time passed, within the interval");
        assert!(stale(Some(&a), 1.5, &later, 1.0), "only time passed, past the interval");
        let no_shadows = FrameSettings { shadows: ShadowSettings { enabled: false, ..ShadowSettings::default() }, ..a };
        assert!(stale(Some(&a), 0.0, &no_shadows, 1.0), "an option changed");
    }
}
