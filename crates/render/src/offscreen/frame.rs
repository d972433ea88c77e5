//! The types of one frame: its light ([`FrameLight`]), everything that decides it
//! ([`FrameSettings`], with the [`Torch`]), and what comes back ([`Frame`]: the [`Image`],
//! the AOVs, the [`FrameStats`]).

use crate::aov::Aovs;
use crate::camera::Camera;
use crate::shadow::pass::ShadowStats;
use crate::shadow::{ShadowPlan, ShadowSettings};

/// The light and the look of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameLight {
    /// Unit vector toward the light, world frame.
    pub direction: [f32; 3],
    /// Colour × directional intensity (linear RGB).
    pub directional: [f32; 3],
    /// Ambient intensity (linear RGB): with `ground_albedo` unset the same for every surface
    /// (Stellarium's model); with it set, what a surface facing straight up receives (the sky's
    /// illuminance/π × exposure).
    pub ambient: [f32; 3],
    /// The diffuse reflectance of the ground around the scene (linear RGB), which makes the
    /// ambient term a hemisphere: a surface of unit normal n receives the sky's ambient × (1 +
    /// n_z)/2 plus the light the ground reflects, ρ × (ambient + directional × max(l_z, 0)) × (1
    /// − n_z)/2 (a uniform sky over a sunlit Lambertian plane; the view factors of Howell,
    /// "A Catalog of Radiation Heat Transfer Configuration Factors", B-12). A wall in the shade
    /// then gets half the sky and half the ground's light, and a surface facing down the ground's
    /// alone. `None`: the uniform ambient of Stellarium's light model.
    pub ground_albedo: Option<[f32; 3]>,
    /// Specular factor.
    pub specular: f32,
    /// Emission factor.
    pub emissive: f32,
    /// Angular radius of the light's disc, radians (0 for a point such as Venus): the size of
    /// the PCSS penumbra.
    pub angular_radius: f32,
}

impl FrameLight {
    /// No light at all.
    pub const DARK: FrameLight = FrameLight {
        direction: [0.0, 0.0, 1.0],
        directional: [0.0; 3],
        ambient: [0.0; 3],
        ground_albedo: None,
        specular: 0.0,
        emissive: 0.0,
        angular_radius: 0.0,
    };

    /// The renderer's light from the astronomy engine's light model and the apparent angular
    /// diameter (radians) of the body that casts it.
    pub fn from_astro(l: &astro::light::Light, angular_diameter: f64) -> FrameLight {
        let c = l.color.map(|x| x as f32);
        let d = l.directional as f32;
        let a = l.ambient as f32;
        FrameLight {
            direction: l.direction_enu.map(|x| x as f32),
            directional: [c[0] * d, c[1] * d, c[2] * d],
            ambient: [a, a, a],
            ground_albedo: None,
            specular: l.specular as f32,
            emissive: l.emissive as f32,
            angular_radius: (angular_diameter / 2.0).max(0.0) as f32,
        }
    }
}

/// Everything that decides a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSettings {
    /// The camera.
    pub camera: Camera,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// The light.
    pub light: FrameLight,
    /// Background colour (linear RGB) where no geometry is drawn.
    pub background: [f32; 3],
    /// Normal mapping on or off.
    pub normal_maps: bool,
    /// Frustum culling of material groups (and of shadow casters per split) on or off.
    pub culling: bool,
    /// Shadows.
    pub shadows: ShadowSettings,
    /// Also render the AOVs (depth, position, normal, albedo, shadow).
    pub aovs: bool,
    /// The torch, a point light at the eye (`None` = off).
    pub torch: Option<Torch>,
    /// Parallax occlusion mapping of materials with map_height: the depth of the height field in
    /// texture units (Stellarium's parallaxScale, [`PARALLAX_SCALE`]); 0 = off.
    pub parallax_scale: f32,
    /// Draw the sky of [`Renderer::set_sky`] where no geometry is (else the background colour).
    pub sky: bool,
    /// The light is in display units (luminance × exposure, [`crate::sky::compose`]): tone-map
    /// the frame ([`crate::sky`]'s ACES curve). Off for Stellarium's light model, whose values
    /// are already in [0, 1].
    pub tone_map: bool,
    /// How far the eye has adapted to the dark, 0 (cones: daylight) … 1 (rods only: a moonless
    /// night), for the Purkinje shift of tone-mapped frames ([`crate::sky::compose::night_vision`]).
    pub night_vision: f32,
}

impl FrameSettings {
    /// A `width`×`height` frame from `camera` lit by `light` with the defaults: a black
    /// background, normal maps and culling on, default shadows, no AOVs, no torch,
    /// Stellarium's parallax scale, no sky, no tone map (Stellarium's light model).
    pub fn new(camera: Camera, (width, height): (u32, u32), light: FrameLight) -> FrameSettings {
        FrameSettings {
            camera,
            width,
            height,
            light,
            background: [0.0; 3],
            normal_maps: true,
            culling: true,
            shadows: ShadowSettings::default(),
            aovs: false,
            torch: None,
            parallax_scale: PARALLAX_SCALE,
            sky: false,
            tone_map: false,
            night_vision: 0.0,
        }
    }
}

/// Stellarium's default parallax scale (texture units per unit of height).
pub const PARALLAX_SCALE: f32 = 0.015;

/// The torch of Stellarium's Scenery3d: a point light at the eye whose diffuse light falls off
/// as (1 − d²/range²)² with the distance d, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torch {
    /// Diffuse intensity at the eye (Stellarium's default 0.5).
    pub brightness: f32,
    /// Distance where the light ends, metres (default 5).
    pub range: f32,
}

impl Default for Torch {
    fn default() -> Self {
        Torch { brightness: 0.5, range: 5.0 }
    }
}

/// What the frame drew.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Material groups drawn.
    pub groups_drawn: usize,
    /// Groups skipped by frustum culling.
    pub groups_culled: usize,
    /// Triangles submitted.
    pub triangles: u64,
    /// The shadow pass.
    pub shadow: ShadowStats,
    /// Views whose shadow maps were reused from the previous draw instead of drawn (the same
    /// plan, scene and time: the faces of an unfocused map, a still frame).
    pub shadow_maps_reused: u32,
}

/// An 8-bit sRGB RGBA image, rows top to bottom.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width · height · 4` bytes.
    pub rgba: Vec<u8>,
}

/// A rendered frame.
#[derive(Debug, Clone)]
pub struct Frame {
    /// The picture.
    pub image: Image,
    /// The AOVs, when asked for.
    pub aovs: Option<Aovs>,
    /// What was drawn.
    pub stats: FrameStats,
    /// The shadow maps used (`None` with shadows off).
    pub shadow_plan: Option<ShadowPlan>,
}
