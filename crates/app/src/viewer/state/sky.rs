//! The viewer's sky and frame settings: the projection and sky mode of the settings, the sky
//! composed again when the clock has moved [`RECOMPOSE_S`](super::RECOMPOSE_S) or the mode
//! changed, and the renderer's settings of a frame.

use super::{Viewer, RECOMPOSE_S};
use crate::frame::{frame_settings, lighting, SkyMode};
use crate::viewer::dynres::Quality;
use render::offscreen::FrameSettings;
use render::projection::Projection;
use render::shadow::ShadowFilter;
use render::sky::compose::Exposure;

impl Viewer {
    /// The projection of the settings.
    pub(super) fn projection(&self) -> Projection {
        Projection::ALL
            .iter()
            .find(|(n, _)| *n == self.settings.projection)
            .map_or(Projection::Perspective, |(_, p)| *p)
    }

    /// The sky mode of the settings.
    pub(super) fn sky_mode(&self) -> SkyMode {
        SkyMode::from_name(&self.settings.sky).unwrap_or_default()
    }

    /// Recomposes the sky when the clock has moved [`RECOMPOSE_S`] from the composed instant or
    /// the mode changed (the star places and the atmosphere's tables take tens of ms).
    pub(super) fn follow_sky(&mut self) {
        let mode = (self.sky_mode(), self.settings.exposure_compensation_ev.to_bits());
        let stale = match &self.lit_sky {
            Some((jd, m, _)) => *m != mode || ((self.sky.jd_ut - jd) * 86_400.0).abs() >= RECOMPOSE_S,
            None => true,
        };
        if stale {
            let exposure = Exposure { ev100: None, compensation_ev: self.settings.exposure_compensation_ev };
            let lit = lighting(&self.sky, &self.model.atmosphere(), mode.0, &exposure);
            self.lit_sky = Some((self.sky.jd_ut, mode, lit));
            self.sky_uploaded = false;
        }
    }

    /// The renderer's settings of the frame now: the walker's camera, the window's size, the
    /// look and shadows of the settings, lit by the composed sky (Stellarium's light until one
    /// is composed), the light hidden behind the site's horizon.
    pub(super) fn frame_settings(&self) -> FrameSettings {
        let cam = self.walker.camera(self.sc.info.cam_near_z, self.sc.info.cam_far_z);
        let base = frame_settings(cam, self.surface.size(), &self.look(), self.settings.shadow_settings(&self.sc));
        let lit = match &self.lit_sky {
            Some((_, _, lit)) => lit.apply(base),
            None => {
                lighting(&self.sky, &self.model.atmosphere(), SkyMode::Stellarium, &Exposure::default()).apply(base)
            }
        };
        FrameSettings { light: self.light_over_site(lit.light), ..lit }
    }

    /// The frame settings at quality `q`: the reduced size and, for the light moving frames,
    /// lighter shadows (at most 2 splits of at most 1024² texels, the bilinear filter instead
    /// of the Poisson and PCSS ones) and no parallax mapping.
    pub(super) fn frame_settings_at(&self, q: Quality) -> FrameSettings {
        let fs = self.frame_settings();
        if q.is_full() {
            return fs;
        }
        let (width, height) = q.size((fs.width, fs.height));
        let mut f = FrameSettings { width, height, ..fs };
        if q.light {
            f.parallax_scale = 0.0;
            f.shadows.splits = 1;
            f.shadows.map_size = f.shadows.map_size.min(512);
            if !matches!(f.shadows.filter, ShadowFilter::Hard) {
                f.shadows.filter = ShadowFilter::Pcf;
            }
        }
        f
    }
}
