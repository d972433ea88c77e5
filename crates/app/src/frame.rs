//! What `render` and the viewer share about a frame: its light and background from the sky,
//! the renderer's settings, and the parameter text written into PNG files.

use astro::calendar::Calendar;
use astro::ephem::Body;
use astro::light::{Light, LightSource};
use astro::sky::Sky;
use astro::topocentric::Atmosphere;
use render::camera::Camera;
use render::offscreen::{FrameLight, FrameSettings, Torch, PARALLAX_SCALE};
use render::shadow::ShadowSettings;
use render::sky::compose::{compose_with, Exposure};
use render::sky::SkyFrame;
use scene::Scene;

/// The background of Stellarium's light model (`--sky stellarium`): a plain colour from the
/// Sun's altitude (degrees), blue by day, deepening through twilight to night (linear RGB).
pub fn background(sun_alt_deg: f64) -> [f32; 3] {
    let day = [0.30f32, 0.50, 0.85];
    let night = [0.004f32, 0.006, 0.015];
    let t = ((sun_alt_deg + 12.0) / 18.0).clamp(0.0, 1.0) as f32;
    let t = t * t * (3.0 - 2.0 * t);
    [0, 1, 2].map(|i| night[i] + (day[i] - night[i]) * t)
}

/// The apparent angular diameter of `body` in `sky`, radians.
pub fn diameter_of(sky: &Sky, body: Body) -> f64 {
    sky.body(body).illumination.angular_diameter
}

/// The angular diameter of the light source of `sky`, radians (0 for Venus, a point under 1′
/// whose shadows stay sharp, and for no light).
pub fn light_diameter(sky: &Sky) -> f64 {
    match sky.light.source {
        LightSource::Sun => diameter_of(sky, Body::Sun),
        LightSource::Moon => diameter_of(sky, Body::Moon),
        LightSource::Venus | LightSource::None => 0.0,
    }
}

/// The true azimuth (degrees from north through east, [0, 360)) and altitude (degrees) of the
/// unit vector `d` (east, north, up).
pub fn az_alt_deg(d: [f64; 3]) -> (f64, f64) {
    (d[0].atan2(d[1]).to_degrees().rem_euclid(360.0), d[2].clamp(-1.0, 1.0).asin().to_degrees())
}

/// The light's true azimuth (degrees from north through east, [0, 360)) and altitude (degrees).
pub fn light_az_alt_deg(l: &Light) -> (f64, f64) {
    az_alt_deg(l.direction_enu)
}

/// The material options of a frame, besides camera, size, light and shadows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Look {
    /// Normal mapping on.
    pub normal_maps: bool,
    /// Parallax occlusion mapping (map_height) on.
    pub parallax: bool,
    /// The torch at the eye, if on.
    pub torch: Option<Torch>,
    /// Frustum culling on.
    pub culling: bool,
}

/// The renderer's settings for a `width`×`height` pixel frame from `camera` with `look` and
/// `shadows`, in the dark: light it with [`Lighting::apply`].
pub fn frame_settings(
    camera: Camera,
    (width, height): (u32, u32),
    look: &Look,
    shadows: ShadowSettings,
) -> FrameSettings {
    FrameSettings {
        normal_maps: look.normal_maps,
        culling: look.culling,
        shadows,
        torch: look.torch,
        parallax_scale: if look.parallax { PARALLAX_SCALE } else { 0.0 },
        ..FrameSettings::new(camera, (width, height), FrameLight::DARK)
    }
}

/// How a frame's sky and light are made (`--sky`, a `clap::ValueEnum` under the names of
/// [`SkyMode::ALL`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum SkyMode {
    /// The physically based sky of `render::sky`: the atmosphere, Sun, Moon, planets and
    /// stars, with the scene lit in the same physical units, exposed and tone-mapped.
    #[default]
    Atmosphere,
    /// Stellarium's light model over a plain background colour (what Scenery3d shows).
    Stellarium,
}

impl SkyMode {
    /// Every mode by its command-line name.
    pub const ALL: [(&'static str, SkyMode); 2] =
        [("atmosphere", SkyMode::Atmosphere), ("stellarium", SkyMode::Stellarium)];

    /// The mode of a command-line name (`None` if unknown).
    pub fn from_name(name: &str) -> Option<SkyMode> {
        Self::ALL.iter().find(|(n, _)| *n == name).map(|(_, m)| *m)
    }
}

/// The light and the look of a frame from the sky of one instant, whatever its camera, size and
/// shadows: what `render`, the viewer and the tests light a frame with ([`lighting`]).
#[derive(Debug, Clone)]
pub struct Lighting {
    /// The scene's light (display units with the physical sky, Stellarium's otherwise).
    pub light: FrameLight,
    /// The background colour where no sky is drawn (linear RGB).
    pub background: [f32; 3],
    /// The sky to upload with [`render::offscreen::Renderer::set_sky`]: the physical sky, or
    /// Stellarium's plain background ([`SkyFrame::plain`], so the landscape is drawn over it).
    pub sky: Option<SkyFrame>,
    /// The tone map on (the physical sky's display units) or off (Stellarium's model).
    pub tone_map: bool,
    /// The eye's adaptation to the dark, 0 … 1.
    pub night_vision: f32,
    /// The body whose direct light casts the shadows.
    pub source: LightSource,
    /// What the options line of the PNG says about the sky and the light.
    pub description: String,
}

impl Lighting {
    /// `base` (from [`frame_settings`]) lit by this lighting: its light, background, sky, tone
    /// map and night vision.
    pub fn apply(&self, base: FrameSettings) -> FrameSettings {
        FrameSettings {
            light: self.light,
            background: self.background,
            sky: self.sky.is_some(),
            tone_map: self.tone_map,
            night_vision: self.night_vision,
            ..base
        }
    }
}

/// The lighting of `sky` in `mode` at `exposure` (the physical sky's; Stellarium's model has
/// none); `refraction` places the stars.
pub fn lighting(sky: &Sky, refraction: &Atmosphere, mode: SkyMode, exposure: &Exposure) -> Lighting {
    let sun_alt = sky.body(Body::Sun).altitude.to_degrees();
    match mode {
        SkyMode::Stellarium => Lighting {
            light: FrameLight::from_astro(&sky.light, light_diameter(sky)),
            background: background(sun_alt),
            // The plain background drawn by the sky pass, so a landscape stands over it.
            sky: Some(SkyFrame::plain(background(sun_alt))),
            tone_map: false,
            night_vision: 0.0,
            source: sky.light.source,
            description: "sky stellarium (Stellarium's light model)".into(),
        },
        SkyMode::Atmosphere => {
            let c = compose_with(sky, refraction, true, exposure);
            Lighting {
                light: c.light,
                background: background(sun_alt),
                tone_map: true,
                night_vision: c.night_vision as f32,
                source: c.source,
                description: format!(
                    "sky atmosphere (light {}, horizontal illuminance {:.4e} lx, exposure {:.4e} per cd/m² = EV100 {:.2}{}, {} stars and planets)",
                    c.source.name(),
                    c.horizontal_lux,
                    c.exposure,
                    (1.0 / (1.2 * c.exposure)).log2(),
                    match exposure.ev100 {
                        Some(_) => " fixed",
                        None => " automatic",
                    },
                    c.sky.points.len()
                ),
                sky: Some(c.sky),
            }
        }
    }
}

/// The shadow options as written into the PNG; `diameter` is the light's, radians.
pub fn shadow_description(s: &ShadowSettings, diameter: f64) -> String {
    if !s.enabled {
        return "off".into();
    }
    format!(
        "{} (focused {}, {} splits, {} texels, λ {:.2}, distance {} m, light diameter {:.4}°)",
        s.filter.name(),
        s.focus,
        if s.focus { s.splits } else { 1 },
        s.map_size,
        s.split_weight,
        s.distance,
        diameter.to_degrees()
    )
}

/// What a PNG's text chunks say about a frame.
pub struct Metadata<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// The sky of the frame (its time, ΔT and light).
    pub sky: &'a Sky,
    /// The calendar dates are written in.
    pub calendar: Calendar,
    /// Where the camera came from ("start view", "viewer", ...).
    pub cam_desc: &'a str,
    /// The camera (world frame).
    pub camera: &'a Camera,
    /// The options line (size, samples, maps, shadows, ...).
    pub options: String,
    /// The adapter.
    pub adapter: String,
}

/// The iTXt chunks of a frame's PNG: Software, scenery3d:scene, :time, :camera, :light,
/// :options and :adapter.
pub fn png_text(m: &Metadata) -> Vec<(&'static str, String)> {
    let (sc, sky, cam, l) = (m.scene, m.sky, m.camera, &m.sky.light);
    let (az, alt) = light_az_alt_deg(l);
    vec![
        ("Software", format!("scenery3d {}", env!("CARGO_PKG_VERSION"))),
        ("scenery3d:scene", format!("{} ({})", sc.info.name, sc.path)),
        (
            "scenery3d:time",
            format!(
                "{} (JD {:.6} UT1, {:.6} TT, ΔT {:.1} ± {:.1} s)",
                astro::time::format_readable(sky.jd_ut, m.calendar),
                sky.jd_ut,
                sky.jd_tt,
                sky.delta_t.seconds,
                sky.delta_t.sigma_s
            ),
        ),
        (
            "scenery3d:camera",
            format!(
                "{}; eye world ({:.3}, {:.3}, {:.3}) m, az {:.3}°, alt {:.3}°, fov {:.2}°, near {} m, far {} m",
                m.cam_desc, cam.eye.x, cam.eye.y, cam.eye.z, cam.azimuth_deg, cam.altitude_deg, cam.fov_deg, cam.near, cam.far
            ),
        ),
        (
            "scenery3d:light",
            format!(
                "{} az {az:.3}° alt {alt:.3}°; directional {:.4}, ambient {:.4}, specular {:.4}, emissive {:.3}, colour ({:.3}, {:.3}, {:.3})",
                l.source.name(),
                l.directional,
                l.ambient,
                l.specular,
                l.emissive,
                l.color[0],
                l.color[1],
                l.color[2]
            ),
        ),
        ("scenery3d:options", m.options.clone()),
        ("scenery3d:adapter", m.adapter.clone()),
    ]
}

/// The options line of [`Metadata`]: `size WxH, samples N, normal maps B, parallax B, torch …,
/// culling B, shadows …, refraction …` (`refraction`: "off" or "P hPa T °C").
pub fn options_text(
    size: (u32, u32, u32),
    look: &Look,
    shadows: &ShadowSettings,
    diameter: f64,
    refraction: &str,
) -> String {
    format!(
        "size {}x{}, samples {}, normal maps {}, parallax {}, torch {}, culling {}, shadows {}, refraction {}",
        size.0,
        size.1,
        size.2,
        look.normal_maps,
        look.parallax,
        match look.torch {
            Some(t) => format!("{} within {} m", t.brightness, t.range),
            None => "off".into(),
        },
        look.culling,
        shadow_description(shadows, diameter),
        refraction
    )
}
