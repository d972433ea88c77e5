//! The sky behind the scene: the atmosphere's radiance around the Sun and the Moon (tables of
//! [`astro::atmosphere`]), the discs of the Sun (limb-darkened) and the Moon (phase, bright
//! limb and earthshine), and the stars and planets as points of their illuminance; all in
//! display units (luminance × exposure) and tone-mapped in the shader, as the physically lit
//! scene is ([`compose`] makes both from the astronomy engine's sky).
//!
//! The sky is drawn inside the main pass after the opaque geometry, only where the depth buffer
//! still holds its cleared value (reversed Z: 0), so the model hides it and blended geometry
//! (glass) shows it through ([`pass`]).

pub mod compose;
pub mod landscape;
pub mod moon_map;
pub mod pass;

/// Columns of each sky-view table (azimuth from the light, 0 … π).
pub const VIEW_WIDTH: usize = 64;
/// Rows of each sky-view table (altitude −90° … +90°, square-root spaced).
pub const VIEW_HEIGHT: usize = 64;

/// A disc in the sky: the Sun or the Moon.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Disc {
    /// Unit vector toward the disc's centre (apparent, refracted), world frame.
    pub direction: [f32; 3],
    /// Angular radius, radians.
    pub angular_radius: f32,
    /// Radiance at the centre of the Sun's disc, or of the Moon's fully lit surface seen at
    /// full phase, after the atmosphere's transmittance, display units (cd/m² × exposure).
    pub radiance: [f32; 3],
    /// Sun: the linear limb-darkening coefficients u per channel, I(μ)/I(1) = 1 − u (1 − μ).
    /// Moon: the earthshine's radiance on the dark side, display units.
    pub extra: [f32; 3],
    /// Moon: unit vector from the Moon toward the Sun, world frame (unused for the Sun).
    pub sun_from_body: [f32; 3],
    /// The eye's adaptation to the disc when it looks at it: the disc's exposure over the
    /// scene's (1 = the same; below 1 when the disc is shown dimmer than the scene's exposure
    /// would make it). The sky in front of the disc is shown at the same factor, and the disc
    /// without the night vision's shift (the eye sees it with its cones).
    pub adaptation: f32,
    /// Moon: unit vector along its rotation axis (selenographic north), world frame, for the
    /// map of its face ([`moon_map`]); unused for the Sun.
    pub axis: [f32; 3],
}

/// A point source (a star or a planet).
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct SkyPoint {
    /// Unit vector toward it (apparent, refracted), world frame.
    pub direction: [f32; 3],
    /// Its illuminance after extinction, display units (lux × exposure, i.e. display
    /// luminance × steradian), linear sRGB.
    pub flux: [f32; 3],
}

/// Everything the sky pass draws for one instant and place.
#[derive(Debug, Clone, PartialEq)]
pub struct SkyFrame {
    /// The sky-view table around the Sun (with the night sky's own glow added), rows from the
    /// nadir, [`VIEW_WIDTH`] × [`VIEW_HEIGHT`], display units.
    pub sun_view: Vec<[f32; 3]>,
    /// The same around the Moon.
    pub moon_view: Vec<[f32; 3]>,
    /// True azimuth (radians from north through east) of the Sun's geometric direction, the
    /// origin of `sun_view`'s columns.
    pub sun_azimuth: f32,
    /// The same for the Moon and `moon_view`.
    pub moon_azimuth: f32,
    /// The Sun's disc.
    pub sun: Disc,
    /// The Moon's disc.
    pub moon: Disc,
    /// Stars and planets.
    pub points: Vec<SkyPoint>,
    /// The dip of the horizon below altitude 0 seen from the observer's height, radians: the
    /// discs are hidden below it (the ground of the tables is there).
    pub horizon_dip: f32,
}

impl SkyFrame {
    /// A plain sky of one colour `background` (linear RGB, drawn as it is, not tone-mapped:
    /// Stellarium's light model, `--sky stellarium`) with no discs and no stars: what the sky
    /// pass draws so that a landscape layer stands over Stellarium's plain background too, and
    /// fades into that colour with its distance.
    pub fn plain(background: [f32; 3]) -> SkyFrame {
        let disc = Disc::default();
        SkyFrame {
            sun_view: vec![background; VIEW_WIDTH * VIEW_HEIGHT],
            moon_view: vec![[0.0; 3]; VIEW_WIDTH * VIEW_HEIGHT],
            sun_azimuth: 0.0,
            moon_azimuth: 0.0,
            sun: disc,
            moon: disc,
            points: Vec::new(),
            horizon_dip: 0.0,
        }
    }
}
