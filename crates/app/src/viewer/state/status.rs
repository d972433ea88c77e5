//! What the status line and the panels read: the place, the view, the light, the time with
//! its calendar, the viewpoints, and the adapter and resolution of the frame.

use super::Viewer;
use crate::frame::{az_alt_deg, light_az_alt_deg};
use crate::viewer::dynres::Quality;
use crate::viewer::lit;
use crate::viewer::pick;
use crate::viewer::ui::Status;
use astro::time::format_readable;
use render::projection::Projection;

impl Viewer {
    /// What the status line and the panels show of the viewer at a frame of quality `q`.
    pub(super) fn status(&self, q: Quality) -> Status {
        let cal = self.model.calendar();
        let grid = self.sc.info.grid_frame().world_to_grid(self.walker.eye);
        let (mut laz, mut lalt) = light_az_alt_deg(&self.sky.light);
        let mut source = self.sky.light.source.name().to_string();
        if let Some((_, _, lit)) = &self.lit_sky {
            (laz, lalt) = az_alt_deg(lit.light.direction.map(f64::from));
            source = lit.source.name().to_string();
        }
        let lon = self.obs.lon.to_degrees();
        Status {
            grid: grid.to_array(),
            eye_height: self.walker.height_above_ground(self.ground()),
            fly: self.walker.fly,
            // The FOV across the width of what is shown (the projection's where it has one).
            view: [
                self.walker.azimuth_deg,
                self.walker.altitude_deg,
                match self.projection() {
                    Projection::Perspective => self.walker.fov_deg,
                    Projection::Equirect => 360.0,
                    Projection::Domemaster => 180.0,
                    _ => self.settings.projection_fov,
                },
            ],
            light: (source, laz, lalt),
            delta_t: (self.sky.delta_t.seconds, self.sky.delta_t.sigma_s),
            utc: format_readable(self.clock.jd_ut, cal),
            lmst: {
                let lmst = self.clock.jd_ut + lon / 360.0;
                let text = astro::time::format_clock(lmst, cal).replace('Z', " LMST");
                format!("{text}, {}", astro::time::date_note(lmst, cal, ""))
            },
            jd_ut: self.clock.jd_ut,
            rate: self.clock.rate_text(),
            stats: self.stats,
            frame_ms: self.frame_ms,
            viewpoints: self
                .sc
                .viewpoints
                .iter()
                .map(|v| (v.label.clone(), scene::text::html_to_text(&v.description)))
                .collect(),
            lmt_offset_days: lit::lmt_offset_days(&self.obs),
            calendar: cal,
            scene_id: self.sc.id.clone(),
            user_views: self
                .user_views
                .views
                .iter()
                .map(|v| {
                    let [e, n, h] = v.grid_position;
                    let when = v.jd.map(|jd| format!("{}; ", format_readable(jd, cal))).unwrap_or_default();
                    (v.label.clone(), format!("{when}E {e:.2} N {n:.2} H {h:.2} m, az {:.1}°", v.az_alt_fov[0]))
                })
                .collect(),
            user_views_file: self.user_views.path.as_ref().map(|p| p.display().to_string()),
            marker: self.lit.target.and_then(|t| {
                let (w, h) = self.surface.size();
                let cam = self.walker.camera(self.sc.info.cam_near_z, self.sc.info.cam_far_z);
                pick::project(&cam, t.picked.world, w, h).map(|(x, y)| [x, y])
            }),
            render_note: self.render_note(q),
        }
    }

    /// What the status line says about the adapter and the resolution of a frame at `q`.
    fn render_note(&self, q: Quality) -> Option<String> {
        let (w, h) = self.surface.size();
        let (dw, dh) = q.size((w, h));
        match (&self.software, q.is_full()) {
            (Some(name), true) if self.dynres.enabled => {
                Some(format!("software adapter ({name}): {w}×{h}, lower while moving"))
            }
            (Some(name), true) => Some(format!("software adapter ({name}): {w}×{h}")),
            (Some(name), false) => Some(format!("software adapter ({name}): {dw}×{dh} while moving")),
            (None, false) => Some(format!("{dw}×{dh} while moving")),
            (None, true) => None,
        }
    }
}
