//! "When is this lit?": the picked target, the light analysis of `crates/analysis` run for it
//! in the background (Sun, Moon or Venus over the next day, week or month), and the day's lit
//! and unlit segments for the time bar.
//!
//! Times are Julian dates UT; "local" is the scene's local mean time (UT + longitude / 15°),
//! as `scenery3d illuminate` prints it: a civil time zone is not known for the past. Positions
//! are in the world frame (x = East, y = North, z = Up, metres), grid ones E, N, H.

use super::background::{Background, Poll};
use super::pick::Picked;
use analysis::{Geometry, IlluminateOptions, Illumination, LitInterval, Target};
use astro::delta_t::DeltaTModel;
use astro::ephem::Body;
use astro::topocentric::{Atmosphere, Observer};
use glam::DVec3;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use winit::window::Window;

/// The bodies the panel offers.
pub const BODIES: [Body; 3] = [Body::Sun, Body::Moon, Body::Venus];
/// The spans the panel offers: (label, days).
pub const SPANS: [(&str, f64); 3] = [("next day", 1.0), ("7 days", 7.0), ("30 days", 30.0)];

/// The point asked about.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LitTarget {
    /// What the pick found (world frame).
    pub picked: Picked,
    /// The surface point in grid E, N, H, metres.
    pub grid: DVec3,
}

/// One analysis asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LitQuery {
    /// The target.
    pub target: LitTarget,
    /// The light.
    pub body: Body,
    /// Start of the span: the local midnight that begins the clock's day, JD UT.
    pub from_jd_ut: f64,
    /// Length of the span, days.
    pub days: f64,
}

/// A running analysis and how far it got.
#[derive(Debug)]
pub struct LitJob {
    /// The query.
    pub query: LitQuery,
    job: Background<Result<Illumination, String>>,
    /// (days done, days in all), updated from the worker threads.
    progress: Arc<(AtomicU64, AtomicU64)>,
}

impl LitJob {
    /// Fraction done, [0, 1].
    pub fn fraction(&self) -> f32 {
        let (d, n) = (self.progress.0.load(Ordering::Relaxed), self.progress.1.load(Ordering::Relaxed));
        if n == 0 {
            0.0
        } else {
            d as f32 / n as f32
        }
    }

    /// Seconds running.
    pub fn elapsed_s(&self) -> f64 {
        self.job.elapsed_s()
    }
}

/// What the light panel shows and edits.
#[derive(Debug)]
pub struct LitState {
    /// Clicks pick a target (the I key) instead of turning the view.
    pub pick_mode: bool,
    /// The picked point.
    pub target: Option<LitTarget>,
    /// The light asked about.
    pub body: Body,
    /// Index into [`SPANS`].
    pub span: usize,
    /// Show the time bar.
    pub time_bar: bool,
    /// The running analysis.
    pub job: Option<LitJob>,
    /// The last finished analysis.
    pub result: Option<(LitQuery, Illumination)>,
    /// Why the last analysis failed.
    pub error: Option<String>,
}

impl Default for LitState {
    fn default() -> Self {
        LitState {
            pick_mode: false,
            target: None,
            body: Body::Sun,
            span: 0,
            time_bar: true,
            job: None,
            result: None,
            error: None,
        }
    }
}

/// The local-mean-time offset of an observer, days (longitude / 360°).
pub fn lmt_offset_days(obs: &Observer) -> f64 {
    obs.lon.to_degrees() / 360.0
}

/// The start (JD UT) of the local day that holds `jd_ut`, local time being UT + `offset_days`.
pub fn day_start(jd_ut: f64, offset_days: f64) -> f64 {
    // JD + 0.5 is an integer at 0h.
    (jd_ut + offset_days + 0.5).floor() - 0.5 - offset_days
}

/// The lit parts of the day from `day_start_jd` (JD UT) to a day later, as fractions of the
/// day in [0, 1], in time order.
pub fn day_segments(intervals: &[LitInterval], day_start_jd: f64) -> Vec<(f64, f64)> {
    let end = day_start_jd + 1.0;
    intervals
        .iter()
        .filter(|iv| iv.end_jd_ut > day_start_jd && iv.start_jd_ut < end)
        .map(|iv| (iv.start_jd_ut.max(day_start_jd) - day_start_jd, iv.end_jd_ut.min(end) - day_start_jd))
        .filter(|(a, b)| b > a)
        .collect()
}

/// Whether the analysis says the target is lit at `jd_ut`; `None` outside its span.
pub fn lit_at(illum: &Illumination, jd_ut: f64) -> Option<bool> {
    if !(jd_ut >= illum.from_jd_ut && jd_ut <= illum.to_jd_ut) {
        return None;
    }
    Some(illum.intervals.iter().any(|iv| jd_ut >= iv.start_jd_ut && jd_ut < iv.end_jd_ut))
}

/// The analysis target of a pick: the surface point moved off the surface along its normal by
/// the ray caster's surface offset (so that probe rays do not start inside the surface), with
/// the normal (light from behind the clicked face does not count).
pub fn target_of(p: &Picked, geometry: &Geometry) -> Target {
    Target { world: p.world + p.normal * geometry.occluder().offset() as f64, normal: Some(p.normal) }
}

/// The settings of an analysis.
#[derive(Debug, Clone, Copy)]
pub struct Model {
    /// Refraction conditions.
    pub atmosphere: Atmosphere,
    /// ΔT model.
    pub delta_t: DeltaTModel,
}

impl LitState {
    /// Starts the analysis of `q` in the background (a running one is dropped: its thread
    /// finishes unheard).
    pub fn start(&mut self, q: LitQuery, geometry: Arc<Geometry>, obs: Observer, m: Model, wake: Option<Arc<Window>>) {
        let progress = Arc::new((AtomicU64::new(0), AtomicU64::new(0)));
        let p = progress.clone();
        let opts = IlluminateOptions {
            body: q.body,
            atmosphere: m.atmosphere,
            delta_t: m.delta_t,
            refuse_inside: false,
            ..Default::default()
        };
        let work = move || {
            let target = target_of(&q.target.picked, &geometry);
            let report = |done: u64, total: u64| {
                p.1.store(total, Ordering::Relaxed);
                p.0.fetch_max(done, Ordering::Relaxed);
            };
            analysis::lit_intervals(&geometry, &obs, &target, q.from_jd_ut, q.from_jd_ut + q.days, &opts, Some(&report))
                .map_err(|e| {
                    let g = q.target.grid;
                    format!("target grid E {:.3} N {:.3} H {:.3}: {e}", g.x, g.y, g.z)
                })
        };
        match Background::spawn("light analysis", wake, work) {
            Ok(job) => {
                self.job = Some(LitJob { query: q, job, progress });
                self.error = None;
            }
            Err(e) => self.error = Some(format!("{e:#}")),
        }
    }

    /// Takes a finished analysis in; true when something changed.
    pub fn poll(&mut self) -> bool {
        let Some(j) = &self.job else { return false };
        match j.job.poll() {
            Poll::Pending => false,
            Poll::Ready(r) => {
                let q = j.query;
                self.job = None;
                match r {
                    Ok(illum) => {
                        self.result = Some((q, illum));
                        self.error = None;
                    }
                    Err(e) => self.error = Some(e),
                }
                true
            }
            Poll::Lost => {
                self.job = None;
                self.error = Some("the light analysis stopped without a result (a bug: see the terminal)".into());
                true
            }
        }
    }

    /// The finished analysis of the current target and body, if any.
    pub fn current(&self) -> Option<&Illumination> {
        let (q, r) = self.result.as_ref()?;
        (Some(q.target) == self.target && q.body == self.body).then_some(r)
    }

    /// Whether the time bar needs an analysis of the day from `day_start_jd` that the last
    /// one does not cover (and none is running).
    pub fn needs_day(&self, day_start_jd: f64) -> bool {
        if !self.time_bar || self.job.is_some() || self.target.is_none() || self.error.is_some() {
            return false;
        }
        match self.current() {
            Some(r) => !(r.from_jd_ut <= day_start_jd + 1e-9 && r.to_jd_ut >= day_start_jd + 1.0 - 1e-9),
            None => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use analysis::TargetCheck;
    use astro::topocentric::Observer;
    use std::time::Instant;

    fn interval(a: f64, b: f64) -> LitInterval {
        LitInterval {
            start_jd_ut: a,
            end_jd_ut: b,
            duration_s: (b - a) * 86_400.0,
            starts_at_span_start: false,
            ends_at_span_end: false,
            start_lit_fraction: 1.0,
            end_lit_fraction: 1.0,
            start_azimuth_deg: 0.0,
            start_altitude_deg: 0.0,
            end_azimuth_deg: 0.0,
            end_altitude_deg: 0.0,
            max_altitude_deg: 0.0,
            max_altitude_jd_ut: a,
            max_altitude_azimuth_deg: 0.0,
            time_uncertainty_s: 0.0,
        }
    }

    fn illumination(from: f64, to: f64, iv: Vec<LitInterval>) -> Illumination {
        Illumination {
            body: "sun".into(),
            target_world: [0.0; 3],
            normal_world: None,
            from_jd_ut: from,
            to_jd_ut: to,
            step_s: 60.0,
            intervals: iv,
            delta_t_s: 0.0,
            delta_t_sigma_s: 0.0,
            time_uncertainty_s: 0.0,
            target_check: TargetCheck { hits: 0, back_face_hits: 0, outside_bounds: false, inside_geometry: false },
            warnings: vec![],
            samples: 0,
        }
    }

    #[test]
    fn the_local_day_starts_at_local_midnight() {
        // 2451545.0 is 2000-01-01 12:00 UT; at 90° E local mean time is 6 h ahead.
        let off = 0.25;
        let d = day_start(2451545.0, off);
        assert!((d - (2451544.5 - off)).abs() < 1e-12, "{d}");
        // 20:00 UT is 02:00 local the next day.
        assert!((day_start(2451545.0 + 8.0 / 24.0, off) - (2451545.5 - off)).abs() < 1e-12);
        assert!(
            (lmt_offset_days(&Observer { lat: 0.5, lon: std::f64::consts::FRAC_PI_2, height_m: 0.0 }) - 0.25).abs()
                < 1e-12
        );
    }

    #[test]
    fn segments_are_clipped_to_the_day_and_the_state_follows_the_intervals() {
        let d = 100.5;
        let iv = vec![interval(d - 0.1, d + 0.25), interval(d + 0.5, d + 0.75), interval(d + 0.9, d + 1.2)];
        let s = day_segments(&iv, d);
        assert_eq!(s.len(), 3);
        assert!((s[0].0 - 0.0).abs() < 1e-9 && (s[0].1 - 0.25).abs() < 1e-9, "{s:?}");
        assert!((s[1].0 - 0.5).abs() < 1e-9 && (s[1].1 - 0.75).abs() < 1e-9);
        assert!((s[2].0 - 0.9).abs() < 1e-9 && (s[2].1 - 1.0).abs() < 1e-9);
        assert!(day_segments(&iv, d + 5.0).is_empty());
        let r = illumination(d, d + 1.0, iv);
        assert_eq!(lit_at(&r, d + 0.1), Some(true));
        assert_eq!(lit_at(&r, d + 0.3), Some(false));
        assert_eq!(lit_at(&r, d + 0.6), Some(true));
        assert_eq!(lit_at(&r, d + 1.5), None, "outside the analysed span");
    }

    fn wall_geometry() -> Arc<Geometry> {
        // A wall facing east at x = 0 (normal +x), y −50 … 50, z 0 … 20.
        let p = vec![[0.0, 50.0, 0.0], [0.0, -50.0, 0.0], [0.0, -50.0, 20.0], [0.0, 50.0, 20.0]];
        Arc::new(Geometry::from_triangles(p, vec![0, 1, 2, 0, 2, 3]))
    }

    #[test]
    fn an_east_wall_is_lit_in_the_morning_only_and_the_job_runs_in_the_background() {
        let g = wall_geometry();
        let picked = Picked { world: DVec3::new(0.0, 0.0, 10.0), normal: DVec3::X, distance: 5.0, triangle: 0 };
        let target = LitTarget { picked, grid: DVec3::new(1000.0, 2000.0, 310.0) };
        // Greenwich, 2024-06-21 (JD 2460482.5 = 0h UT).
        let obs = Observer { lat: 51.48f64.to_radians(), lon: 0.0, height_m: 0.0 };
        let from = day_start(2460482.5 + 0.3, lmt_offset_days(&obs));
        let q = LitQuery { target, body: Body::Sun, from_jd_ut: from, days: 1.0 };
        let mut st = LitState { target: Some(target), ..LitState::default() };
        let m = Model { atmosphere: Atmosphere::default(), delta_t: DeltaTModel::Smh2016 };
        st.start(q, g, obs, m, None);
        assert!(st.job.is_some(), "{:?}", st.error);
        let t = Instant::now();
        while !st.poll() {
            assert!(t.elapsed().as_secs() < 60, "the analysis did not finish");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let r = st.current().unwrap_or_else(|| panic!("no result: {:?}", st.error));
        // Lit from sunrise (about 3:43 UT) until the Sun passes due south: the wall faces east,
        // so light ends when the Sun's azimuth reaches 180° (local noon, about 12:02 UT).
        assert_eq!(r.intervals.len(), 1, "{:?}", r.intervals);
        let iv = r.intervals[0];
        let hours = |jd: f64| (jd - 2460482.5) * 24.0;
        assert!((hours(iv.start_jd_ut) - 3.73).abs() < 0.1, "sunrise: {} h", hours(iv.start_jd_ut));
        assert!((hours(iv.end_jd_ut) - 12.03).abs() < 0.1, "the Sun due south: {} h", hours(iv.end_jd_ut));
        // The light ends when the disc's last limb (0.27° from the centre) passes the wall's
        // plane: the centre is then 0.27° / cos(altitude) in azimuth past due south.
        let limb = 0.267 / iv.end_altitude_deg.to_radians().cos();
        assert!((iv.end_azimuth_deg - (180.0 + limb)).abs() < 0.05, "{} vs {}", iv.end_azimuth_deg, 180.0 + limb);
        assert!(iv.end_lit_fraction < 0.01 && (iv.max_altitude_azimuth_deg - 180.0).abs() < 0.01);
        assert!(!st.needs_day(from), "the analysed day is covered");
        assert!(st.needs_day(from + 1.0));
    }

    /// Issue 18: the F7 pick on a west-facing palisade post of Goseck (24 m from the centre,
    /// −4898-04-04) was reported "never lit" while points 10–50 cm in front of it got minutes
    /// of sun. Through the viewer's own path (pick from the eye through the shadow casters'
    /// BVH, the face's normal toward the eye, `target_of`'s offset), the inward (west-facing)
    /// facet of the inner-ring post due east of the centre must be lit as long as the points
    /// in front of it, give or take the light the nearer palisade cuts from those a little
    /// further out. What makes a point "never lit" there is real: below about 0.3 m above the
    /// circle's centre the point is under the ground (the ground rises to +0.27 m at the
    /// ring), and only the shadow rays' own hits decide.
    #[test]
    fn a_pick_on_a_goseck_post_is_lit_like_the_points_in_front_of_it() {
        use crate::viewer::pick::pick;
        use render::camera::Camera;
        let src = scene::discover::resolve_scene_arg(None).unwrap_or_else(|e| panic!("{e}"));
        let sc = scene::load_scene(src, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
        let obs = crate::place::scene_observer(&sc).unwrap_or_else(|e| panic!("{e}"));
        let g = Geometry::from_scene(&sc, 0.0);
        let frame = sc.info.grid_frame();
        let noon = astro::calendar::Calendar::Julian
            .jd(astro::calendar::Date { year: -4898, month: 4, day: 4 }, 43_200.0)
            .unwrap_or_else(|e| panic!("{e}"));
        let from = day_start(noon, lmt_offset_days(&obs));
        let opts = IlluminateOptions { refuse_inside: false, ..Default::default() };
        let minutes = |t: &Target| {
            let r =
                analysis::lit_intervals(&g, &obs, t, from, from + 1.0, &opts, None).unwrap_or_else(|e| panic!("{e}"));
            r.intervals.iter().map(|i| i.duration_s).sum::<f64>() / 60.0
        };
        for z in [0.6, 1.2, 2.0] {
            // The facet's centre line: grid offset (24.3825, 0.317) m from the circle's centre.
            let facet = frame.grid_to_world(DVec3::new(700_135.230 + 24.3825, 5_675_768.189 + 0.317, 160.0 + z));
            let eye = facet + DVec3::new(-8.0, 0.0, 0.5);
            let d = facet - eye;
            let cam = Camera {
                eye,
                azimuth_deg: d.x.atan2(d.y).to_degrees(),
                altitude_deg: d.z.atan2(d.x.hypot(d.y)).to_degrees(),
                fov_deg: 20.0,
                near: 0.3,
                far: 3000.0,
            };
            let p = pick(&cam, 200.0, 100.0, 400, 200, g.occluder().bvh(), &sc.mesh)
                .unwrap_or_else(|| panic!("z {z}: the pick misses the post"));
            assert!((p.world - facet).length() < 0.02, "z {z}: picked {:?}, facet {facet:?}", p.world);
            assert!(p.normal.x < -0.95, "z {z}: the facet faces west, toward the eye: {:?}", p.normal);
            let picked = minutes(&target_of(&p, &g));
            let front: Vec<f64> = [0.1, 0.5]
                .iter()
                .map(|&k| minutes(&Target { world: p.world + p.normal * k, normal: Some(p.normal) }))
                .collect();
            eprintln!("z {z} m: picked {picked:.1} min; 10 cm in front {:.1}; 50 cm {:.1}", front[0], front[1]);
            assert!(picked > 60.0, "z {z}: the picked point is lit {picked:.1} min");
            for f in &front {
                assert!((picked - f).abs() < 20.0, "z {z}: picked {picked:.1} min, in front {f:.1} min");
            }
        }
    }
}
