//! The site around the scene in the viewer: the landscape layer drawn behind the model, and the
//! terrain's horizon recomputed in the background as the eye moves (so the horizon drops as
//! you climb or fly), hiding the light behind it.

use super::Viewer;
use crate::site::Site;
use crate::viewer::background::{Background, Poll};
use glam::DVec3;
use render::offscreen::FrameLight;
use scene::horizon_line::HorizonLine;
use std::sync::Arc;

/// Horizontal distance the eye moves before the terrain's horizon is computed again, metres.
const TERRAIN_MOVE_M: f64 = 25.0;
/// Vertical distance, metres.
const TERRAIN_CLIMB_M: f64 = 2.0;
/// Relative change of the eye's height above the ground before the flat ground is laid again
/// (its haze near the horizon depends on that height).
const GROUND_HEIGHT_CHANGE: f64 = 0.25;

/// What the viewer knows about the site.
pub struct SiteView {
    /// The landscape and terrain, loaded once per scene.
    pub site: Arc<Site>,
    /// The terrain's horizon from the eye of `terrain_eye`.
    terrain: Option<HorizonLine>,
    /// Where `terrain` (or the running job) was computed from.
    terrain_eye: Option<DVec3>,
    job: Option<Background<Result<Option<HorizonLine>, String>>>,
    /// The eye of the landscape layer the renderer holds (`None`: not uploaded).
    uploaded_eye: Option<DVec3>,
    /// The landscape's and terrain's horizon combined, kept with `terrain` (every frame's light
    /// and the event jumps read it).
    combined: Option<HorizonLine>,
}

impl SiteView {
    /// The site's view before any horizon is computed.
    pub fn new(site: Site) -> SiteView {
        let combined = site.combined(None);
        SiteView { site: Arc::new(site), terrain: None, terrain_eye: None, job: None, uploaded_eye: None, combined }
    }

    /// Takes in a new terrain horizon.
    fn set_terrain(&mut self, terrain: Option<HorizonLine>) {
        self.combined = self.site.combined(terrain.as_ref());
        self.terrain = terrain;
    }

    /// The renderer lost the layer (a new renderer): upload it again.
    pub fn forget_upload(&mut self) {
        self.uploaded_eye = None;
    }

    /// The landscape layer for an eye at `eye` (with the last terrain horizon).
    pub fn layer(&self, sc: &scene::Scene, eye: DVec3) -> Option<render::sky::landscape::LandscapeLayer> {
        self.site.layer(sc, eye, self.terrain.as_ref())
    }

    /// The horizon that hides the light now, if any.
    pub fn light_horizon(&self) -> Option<&HorizonLine> {
        self.combined.as_ref()
    }
}

impl Viewer {
    /// Keeps the terrain's horizon and the landscape layer up to date with the eye: starts a
    /// background computation when the eye has moved [`TERRAIN_MOVE_M`] or climbed
    /// [`TERRAIN_CLIMB_M`], takes in a finished one, and uploads the layer when it changed.
    pub(super) fn follow_site(&mut self) {
        let eye = self.walker.camera(self.sc.info.cam_near_z, self.sc.info.cam_far_z).eye;
        let mut changed = false;
        if let Some(j) = &self.site.job {
            match j.poll() {
                Poll::Pending => {}
                Poll::Ready(Ok(line)) => {
                    self.site.set_terrain(line);
                    self.site.job = None;
                    changed = true;
                }
                Poll::Ready(Err(e)) => {
                    self.ui.say(format!("the terrain's horizon: {e}"));
                    self.site.job = None;
                }
                Poll::Lost => self.site.job = None,
            }
        }
        let moved = |a: Option<DVec3>| {
            a.is_none_or(|p| (p - eye).truncate().length() > TERRAIN_MOVE_M || (p.z - eye.z).abs() > TERRAIN_CLIMB_M)
        };
        if self.site.site.dem.is_some() && self.site.job.is_none() && moved(self.site.terrain_eye) {
            let (site, sc) = (self.site.site.clone(), self.sc.clone());
            let job = Background::spawn("terrain horizon", Some(self.window.clone()), move || {
                let above = crate::site::eye_height_over_ground(&sc, eye) as f64;
                site.terrain_at(&sc, eye, above).map_err(|e| format!("{e:#}"))
            });
            match job {
                Ok(j) => {
                    self.site.job = Some(j);
                    self.site.terrain_eye = Some(eye);
                }
                Err(e) => self.ui.say(format!("the terrain's horizon: {e:#}")),
            }
        }
        // Heights from the walking index (the walker reads it every frame anyway), not the
        // full scan of the one-off commands, and only once the eye has moved.
        let height_changed = self.site.uploaded_eye.is_none_or(|p| {
            let h = |q: DVec3| (q.z - self.sc.heightmap.height(q.x as f32, q.y as f32) as f64).max(0.1);
            p != eye && (h(eye) / h(p) - 1.0).abs() > GROUND_HEIGHT_CHANGE
        });
        if changed || height_changed {
            let layer = self.site.site.layer(&self.sc, eye, self.site.terrain.as_ref());
            if let Err(e) = self.renderer.set_landscape(&self.gpu, layer.as_ref()) {
                self.ui.say(format!("the landscape: {e}"));
            }
            self.cube.clear();
            self.site.uploaded_eye = Some(eye);
        }
        self.renderer.show_landscape(self.settings.landscape);
    }

    /// `light` hidden behind the landscape's and terrain's horizon, when they are drawn, with the
    /// scene's ground colour for the light its ground reflects.
    pub(super) fn light_over_site(&self, light: FrameLight) -> FrameLight {
        let light = self.site.site.light_on_ground(&self.sc, light);
        match (self.settings.landscape, self.site.light_horizon()) {
            (true, Some(h)) => crate::site::light_over(light, h),
            _ => light,
        }
    }
}
