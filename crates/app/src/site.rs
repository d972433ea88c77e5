//! The site around a scene: a Stellarium landscape, a terrain elevation model, and the plain
//! ground beyond the model, as the renderer draws them, as they hide the light, and as the
//! horizon of `horizon`, `events` and `illuminate`.
//!
//! Where the eye is on Earth: the scene's `[location]` is taken as the world origin's place;
//! an eye at world (x, y) is `x` metres east and `y` north of it (on the ellipsoid's local
//! radii of curvature; within a few kilometres of the origin this is exact to centimetres), or,
//! for a scene whose grid is UTM (`convergence_angle = from_utm`), the grid position through the
//! inverse UTM projection. Its height above sea level is the grid height H = z + orig_H.

use anyhow::{anyhow, Context, Result};
use glam::DVec3;
use render::offscreen::FrameLight;
use render::sky::landscape::{LandscapeLayer, Panorama};
use scene::dem::Dem;
use scene::horizon_line::{CombinedHorizon, HorizonLine, HorizonSource};
use scene::landscape::{Landscape, LandscapeKind, LandscapeOptions};
use scene::Scene;
use std::path::PathBuf;

/// The options of every command that knows the site's horizon.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SiteArgs {
    /// A Stellarium landscape around the scene: a folder, its landscape.ini, or an id looked up
    /// in ~/.stellarium/landscapes, SCENERY3D_PATH, $XDG_DATA_HOME/scenery3d/landscapes and
    /// Stellarium's installed landscapes (default: the scene's `[model] landscape`).
    #[arg(long, value_name = "PATH|ID")]
    pub landscape: Option<String>,
    /// Draw and use no landscape and no terrain (not even the scene's own).
    #[arg(long)]
    pub no_landscape: bool,
    /// Terrain elevation files around the scene: SRTM/NASADEM .hgt tiles (1″ or 3″) or GeoTIFF
    /// rasters in EPSG:4326 or UTM (default: the scene's `[location] dem`).
    #[arg(long, value_name = "FILE", num_args = 1..)]
    pub dem: Vec<PathBuf>,
    /// Coefficient of terrestrial refraction for the terrain's horizon (0.13: daytime over
    /// land; 0 switches it off).
    #[arg(long, default_value_t = 0.13, allow_negative_numbers = true)]
    pub refraction_coefficient: f64,
    /// How far the terrain's horizon is searched, kilometres.
    #[arg(long, default_value_t = 150.0)]
    pub terrain_radius: f64,
}

/// The site's landscape and terrain, loaded once.
pub struct Site {
    /// The Stellarium landscape, if one is used.
    pub landscape: Option<Landscape>,
    /// The terrain, if one is used.
    pub dem: Option<Dem>,
    /// The terrain horizon's settings.
    pub terrain: analysis::terrain::TerrainOptions,
    /// Nothing at all beyond the model (`--no-landscape`).
    pub bare: bool,
    /// The scene's ground albedo ([`scene::albedo::ground_albedo`], a pass over every triangle),
    /// worked out on the first [`Site::layer`] and kept: a site belongs to one scene.
    albedo: std::sync::OnceLock<[f32; 3]>,
}

impl Site {
    /// No landscape and no terrain: the flat ground beyond the model only.
    pub fn none() -> Site {
        Site { landscape: None, dem: None, terrain: Default::default(), bare: false, albedo: Default::default() }
    }

    /// Loads what the arguments and the scene name. A landscape that is not found is a
    /// warning naming every place looked at (the scene still opens); one that is found but
    /// cannot be read, and a DEM that cannot be read, are errors.
    pub fn load(a: &SiteArgs, scene: Option<&Scene>) -> Result<Site> {
        let dir = scene.and_then(scene_folder);
        Site::load_for(a, scene.map(|s| &s.info), dir)
    }

    /// [`Site::load`] from what a scene's scenery3d.ini says (`info`) and its folder `dir`
    /// (`None` for a built-in scene), without its model.
    pub fn load_for(
        a: &SiteArgs,
        info: Option<&scene::scene_info::SceneInfo>,
        scene_dir: Option<PathBuf>,
    ) -> Result<Site> {
        let k = a.refraction_coefficient;
        if !(k.is_finite() && k > -1.0 && k < 1.0) {
            anyhow::bail!("--refraction-coefficient {k}: expected a number between -1 and 1 (0.13 is usual)");
        }
        let r = a.terrain_radius;
        if !(r.is_finite() && r > 0.0 && r <= 2000.0) {
            anyhow::bail!("--terrain-radius {r}: expected more than 0 and at most 2000 km");
        }
        let terrain = analysis::terrain::TerrainOptions { radius_m: r * 1000.0, refraction_k: k, ..Default::default() };
        if a.no_landscape {
            return Ok(Site { landscape: None, dem: None, terrain, bare: true, albedo: Default::default() });
        }
        let wanted =
            a.landscape.clone().or_else(|| info.map(|i| i.landscape.trim().to_string()).filter(|l| !l.is_empty()));
        let landscape = match wanted {
            // Stellarium's `zero` (a flat horizon at 0°) is what the ground beyond the model
            // already is: not finding its folder loses nothing.
            Some(arg) => {
                let search = scene::landscape::resolve::SearchPath::from_env();
                let opts = LandscapeOptions::default();
                let (l, warnings) =
                    scene::landscape::resolve::find_and_load(&arg, scene_dir.as_deref(), &search, &opts)?;
                if l.is_some() || !arg.eq_ignore_ascii_case("zero") {
                    for w in warnings.to_strings() {
                        eprintln!("warning: {w}");
                    }
                }
                l
            }
            None => None,
        };
        let dem_files: Vec<PathBuf> = if !a.dem.is_empty() {
            a.dem.clone()
        } else {
            match (info, &scene_dir) {
                (Some(i), Some(dir)) => {
                    i.location.as_ref().map(|l| l.dem.iter().map(|f| dir.join(f)).collect()).unwrap_or_default()
                }
                _ => Vec::new(),
            }
        };
        let dem =
            if dem_files.is_empty() { None } else { Some(Dem::open(&dem_files).context("terrain elevation model")?) };
        Ok(Site { landscape, dem, terrain, bare: false, albedo: Default::default() })
    }

    /// The terrain's horizon from geodetic `lat`, `lon` (degrees) with the eye at
    /// `eye_elevation_m` above sea level, but never below `eye_above_ground_m` over the DEM's
    /// ground there (a model whose ground lies under the DEM's would see the DEM's own cells
    /// around it as a wall).
    pub fn terrain_horizon(
        &self,
        lat: f64,
        lon: f64,
        eye_elevation_m: f64,
        eye_above_ground_m: f64,
    ) -> Result<Option<HorizonLine>> {
        let Some(dem) = &self.dem else { return Ok(None) };
        let ground = dem.elevation_at(lat, lon);
        let eye = ground.map_or(eye_elevation_m, |g| eye_elevation_m.max(g + eye_above_ground_m));
        Ok(Some(analysis::terrain::terrain_horizon(dem, lat, lon, eye, &self.terrain)?))
    }

    /// [`Site::terrain_horizon`] seen from the world point `world` of `scene` (its place from
    /// [`geographic`]), at least `above_ground_m` over the DEM's ground; `None` without a DEM.
    pub fn terrain_at(&self, scene: &Scene, world: DVec3, above_ground_m: f64) -> Result<Option<HorizonLine>> {
        if self.dem.is_none() {
            return Ok(None);
        }
        let (lat, lon, elev) = geographic(scene, world)?;
        self.terrain_horizon(lat, lon, elev, above_ground_m)
    }

    /// The horizons of the landscape and the terrain, with where each comes from.
    pub fn horizons<'a>(&'a self, terrain: Option<&'a HorizonLine>) -> Vec<(HorizonSource, &'a HorizonLine)> {
        let mut v = Vec::new();
        if let Some(l) = &self.landscape {
            v.push((HorizonSource::Landscape, &l.horizon));
        }
        if let Some(t) = terrain {
            v.push((HorizonSource::Terrain, t));
        }
        v
    }

    /// The diffuse reflectance of `scene`'s ground (the mean colour of its upward-facing
    /// surfaces, [`scene::albedo::ground_albedo`]), worked out once per site.
    pub fn ground_albedo(&self, scene: &Scene) -> [f32; 3] {
        *self.albedo.get_or_init(|| scene::albedo::ground_albedo(scene))
    }

    /// `light` with the ground's bounce (a hemisphere ambient, [`FrameLight::ground_albedo`])
    /// in `scene`'s ground colour instead of the sky model's grey; Stellarium's uniform
    /// ambient stays as it is.
    pub fn light_on_ground(&self, scene: &Scene, light: FrameLight) -> FrameLight {
        FrameLight { ground_albedo: light.ground_albedo.map(|_| self.ground_albedo(scene)), ..light }
    }

    /// The landscape layer the renderer draws for an eye at `eye` (world frame) of `scene`,
    /// with the terrain's horizon `terrain` from there; `None` with `--no-landscape`.
    pub fn layer(&self, scene: &Scene, eye: DVec3, terrain: Option<&HorizonLine>) -> Option<LandscapeLayer> {
        if self.bare {
            return None;
        }
        let mut layer = ground_layer(scene, eye, self.ground_albedo(scene));
        if let Some(line) = self.combined(terrain) {
            // The flat ground's dip stays the floor: a landscape below it shows the ground.
            let floor = layer.horizon_alt_rad[0] as f64;
            layer.horizon_alt_rad = line.altitude_deg.iter().map(|a| a.to_radians().max(floor) as f32).collect();
            layer.horizon_dist_m = line.distance_m.iter().map(|d| d.unwrap_or(0.0) as f32).collect();
        }
        if let Some(l) = &self.landscape {
            if l.kind == LandscapeKind::Polygonal || l.panorama.is_none() {
                layer.ground_color = l.ground_color;
            }
            layer.line_color = l.horizon_line_color;
            layer.minimal_brightness = l.minimal_brightness.unwrap_or(0.0).clamp(0.0, 1.0) * MINIMAL_BRIGHTNESS_DISPLAY;
            // A photo's own haze is in the photo; a terrain beyond it is not drawn over it.
            if terrain.is_none() {
                if let Some(p) = &l.panorama {
                    layer.panorama = Some(Panorama { width: p.width, height: p.height, rgba: p.rgba.clone() });
                }
            }
        }
        Some(layer)
    }

    /// The landscape's and the terrain's horizons combined (the highest at each azimuth), or
    /// `None` without either: what the layer draws, and what hides the light (the model hides
    /// it by its own shadows).
    pub fn combined(&self, terrain: Option<&HorizonLine>) -> Option<HorizonLine> {
        let parts = self.horizons(terrain);
        if parts.is_empty() {
            return None;
        }
        let n = parts.iter().map(|(_, l)| l.len()).max().unwrap_or(3600).clamp(360, 7200);
        Some(CombinedHorizon::of(&parts, n).line)
    }
}

/// The display value (before the tone map) that Stellarium's `minimal_brightness` of 1 stands
/// for: a white surface in full daylight is 0.9 ([`render::sky::compose::key_value`]).
pub const MINIMAL_BRIGHTNESS_DISPLAY: f32 = 0.9;

/// The folder of a scene loaded from disk (a built-in scene has none).
fn scene_folder(scene: &Scene) -> Option<PathBuf> {
    folder_of(&scene.path)
}

/// The folder of a scene path as [`Scene::path`] or a scene argument names it.
pub fn folder_of(path: &str) -> Option<PathBuf> {
    let p = PathBuf::from(path);
    if path.starts_with("builtin:") {
        return None;
    }
    if p.is_dir() {
        Some(p)
    } else {
        p.parent().map(|d| d.to_path_buf())
    }
}

/// WGS 84 semi-major axis (m) and first eccentricity squared.
const WGS84_A: f64 = 6_378_137.0;
const WGS84_E2: f64 = 6.694_379_990_141_3e-3;

/// Geodetic latitude and longitude (degrees) and height above sea level (metres) of a point
/// of `scene` at `world` (see the module documentation for the method).
pub fn geographic(scene: &Scene, world: DVec3) -> Result<(f64, f64, f64)> {
    let info = &scene.info;
    let loc = info.location.as_ref().ok_or_else(|| {
        anyhow!(
            "{}: the scene has no [location]; a terrain or landscape needs its latitude and longitude",
            info.ini_file
        )
    })?;
    let frame = info.grid_frame();
    let grid = frame.world_to_grid(world);
    if matches!(info.coord.convergence_spec, scene::scene_info::ConvergenceSpec::FromUtm) {
        let zone = scene::coords::utm_zone(loc.lat_deg, loc.lon_deg);
        if let Some(z) = scene::dem::utm::UtmZone::from_epsg(if loc.lat_deg >= 0.0 { 32600 } else { 32700 } + zone) {
            let (lat, lon) = scene::dem::utm::inverse(z, grid.x, grid.y);
            return Ok((lat, lon, grid.z));
        }
    }
    let phi = loc.lat_deg.to_radians();
    let w = (1.0 - WGS84_E2 * phi.sin().powi(2)).sqrt();
    let meridian = WGS84_A * (1.0 - WGS84_E2) / (w * w * w);
    let normal = WGS84_A / w;
    let lat = loc.lat_deg + (world.y / meridian).to_degrees();
    let lon = loc.lon_deg + (world.x / (normal * phi.cos().max(1e-9))).to_degrees();
    Ok((lat, lon, grid.z))
}

/// Rises and sets of `body` over `horizon` between `from` and `to` (UT Julian dates):
/// [`astro::events::rise_set_over`] with the line's altitudes and its range.
pub fn rise_set_over_line(
    body: astro::ephem::Body,
    obs: &astro::topocentric::Observer,
    (from, to): (f64, f64),
    opts: &astro::events::EventOptions,
    horizon: &HorizonLine,
) -> Vec<astro::events::Event> {
    let h = |az: f64| horizon.altitude_at(az.to_degrees()).to_radians();
    let range = (horizon.min_altitude().to_radians(), horizon.max_altitude().to_radians());
    astro::events::rise_set_over(body, obs, from, to, opts, &h, range)
}

/// The part of a disc of angular radius `radius` whose centre is `above` the horizon (both
/// radians) that shows over it: the area above a chord, 1 − (acos x − x√(1 − x²))/π with
/// x = above / radius; 0 or 1 for a point.
pub fn disc_fraction_above(above: f64, radius: f64) -> f64 {
    if radius <= 0.0 {
        return if above > 0.0 { 1.0 } else { 0.0 };
    }
    let x = (above / radius).clamp(-1.0, 1.0);
    1.0 - (x.acos() - x * (1.0 - x * x).sqrt()) / std::f64::consts::PI
}

/// `light` with its direct term scaled by the part of its disc above `horizon` (the light
/// set behind a ridge leaves the scene in the shade).
pub fn light_over(light: FrameLight, horizon: &HorizonLine) -> FrameLight {
    let d = light.direction.map(f64::from);
    let az = d[0].atan2(d[1]).to_degrees();
    let alt = d[2].clamp(-1.0, 1.0).asin();
    let above = alt - horizon.altitude_at(az).to_radians();
    let f = disc_fraction_above(above, light.angular_radius as f64) as f32;
    FrameLight { directional: light.directional.map(|c| c * f), ..light }
}

/// The eye's height above the ground the flat fill lies on, metres: above the scene's walkable
/// ground there (at least 0.1 m).
pub fn eye_height_over_ground(scene: &Scene, eye: DVec3) -> f32 {
    let ground = scene.heightmap.height_scan(eye.x as f32, eye.y as f32) as f64;
    (eye.z - ground).max(0.1) as f32
}

/// The landscape layer of a scene without a landscape or terrain: its ground continued as a
/// plane to the horizon, in `albedo` (the mean colour of the model's upward-facing surfaces), so
/// the world does not end at the model's edge.
fn ground_layer(scene: &Scene, eye: DVec3, albedo: [f32; 3]) -> LandscapeLayer {
    let mut l = LandscapeLayer::flat_ground(eye_height_over_ground(scene, eye), albedo);
    l.haze_distance_m = haze_distance_m(scene.info.coord.origin[2] + eye.z);
    l
}

/// The e-folding distance of the aerial perspective at `elevation_m` above sea level, metres:
/// 1/β with β the green (550 nm) extinction coefficient of the sky's own atmosphere there
/// ([`astro::atmosphere::medium::Medium::earth`] with its default aerosols: about 10 km at sea
/// level), so distant ground fades into the airlight the sky is drawn with.
pub fn haze_distance_m(elevation_m: f64) -> f32 {
    let m = astro::atmosphere::medium::Medium::earth(astro::atmosphere::medium::DEFAULT_AOD_550);
    let beta = m.extinction(elevation_m.clamp(0.0, 10_000.0))[1];
    (1.0 / beta.max(1e-9)).min(1e9) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disc_fraction() {
        assert_eq!(disc_fraction_above(0.0, 0.01), 0.5);
        assert_eq!(disc_fraction_above(0.02, 0.01), 1.0);
        assert_eq!(disc_fraction_above(-0.02, 0.01), 0.0);
        // Half the radius above: the segment below a chord at x = −½ is (π/3 − √3/4)/π = 19.6 %.
        let f = disc_fraction_above(0.005, 0.01);
        assert!((f - (1.0 - 0.19550)).abs() < 1e-4, "{f}");
        assert_eq!(disc_fraction_above(1e-9, 0.0), 1.0);
    }
}
