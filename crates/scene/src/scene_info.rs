//! `scenery3d.ini`: what a scene folder says about itself, read as Stellarium's Scenery3d
//! reads it (`SceneInfo::loadByID`), with the same keys and defaults.

use crate::angle::parse_degrees;
use crate::coords::{convergence_from_meridian, utm_central_meridian, utm_zone, GridFrame, ObjOrder};
use crate::diag::{quote, Diagnostic, Warnings};
use crate::ini::{Entry, Ini};
use crate::number::parse_f64_str;
use glam::DMat4;

/// What the scene walks on (`[model] ground`).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub enum GroundSpec {
    /// No `ground` key (or an empty one): walk on the scenery itself.
    Scenery,
    /// `ground=NULL`: flat ground at `zero_ground_height`.
    Flat,
    /// A separate OBJ file (relative to the scene folder) used only for walking.
    File(String),
}

/// Height of the location (`[location] altitude`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Altitude {
    /// Metres above sea level.
    Metres(f64),
    /// `from_model`: the centre height of the model's bounding box plus orig_H.
    FromModel,
}

/// `[location]`: where on Earth the scene is.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Location {
    /// Place name (defaults to the scene's name).
    pub name: String,
    /// Planet (Earth unless said otherwise).
    pub planet: String,
    /// Geodetic latitude in degrees, north positive.
    pub lat_deg: f64,
    /// Longitude in degrees, east positive.
    pub lon_deg: f64,
    /// Height above sea level, if given.
    pub altitude: Option<Altitude>,
    /// Country, if given.
    pub country: Option<String>,
    /// State or region, if given.
    pub state: Option<String>,
    /// IANA time zone name, if given.
    pub timezone: Option<String>,
    /// `dem` (a scenery3d extension): terrain elevation files (SRTM `.hgt`, GeoTIFF) for the
    /// horizon beyond the model, relative to the scene folder, as written (comma separated).
    pub dem: Vec<String>,
    /// The line of `dem` in scenery3d.ini.
    pub dem_line: Option<u32>,
}

/// How the meridian convergence was given (`[coord] convergence_angle`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum ConvergenceSpec {
    /// A number of degrees.
    Degrees(f64),
    /// `from_grid`: computed from `grid_meridian` and the location.
    FromGrid,
    /// `from_utm`: computed from the location's UTM zone.
    FromUtm,
}

/// `[coord]`: the grid and the start view.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Coord {
    /// Name of the grid (e.g. "UTM 33 U (WGS 84)").
    pub grid_name: String,
    /// (orig_E, orig_N, orig_H): grid coordinates of the model origin, metres.
    pub origin: [f64; 3],
    /// How the convergence was given.
    pub convergence_spec: ConvergenceSpec,
    /// The meridian convergence γ resolved to degrees (0 when it could not be computed).
    pub convergence_deg: f64,
    /// `grid_meridian` in degrees east, if given.
    pub grid_meridian_deg: Option<f64>,
    /// (start_E, start_N) in grid metres; `None` = the centre of the model's bounding box.
    pub start_en: Option<[f64; 2]>,
    /// start_H (kept for completeness; Stellarium puts the viewer on the ground).
    pub start_h: Option<f64>,
    /// Eye height above the ground, metres (start_Eye, default 1.65).
    pub start_eye: f64,
    /// zero_ground_height in world z metres; `None` = the lowest z of the ground (or model).
    pub zero_ground_height: Option<f64>,
    /// start_az_alt_fov: view azimuth (true, degrees from north through east), altitude and
    /// field of view in degrees.
    pub start_az_alt_fov: Option<[f64; 3]>,
}

/// Everything `scenery3d.ini` says, with Stellarium's defaults filled in.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SceneInfo {
    /// The file the information came from, as the user names it.
    pub ini_file: String,
    /// `[model] name`.
    pub name: String,
    /// `[model] author`.
    pub author: String,
    /// `[model] description` (HTML; description files override it, see `Scene`).
    pub description: String,
    /// `[model] copyright`.
    pub copyright: String,
    /// `[model] landscape` (Stellarium landscape name, kept as metadata).
    pub landscape: String,
    /// `[model] scenery`: the model file, relative to the scene folder (may end in `.gz`).
    pub scenery: String,
    /// Line of the `scenery` key, for messages.
    pub scenery_line: Option<u32>,
    /// `[model] ground`.
    pub ground: GroundSpec,
    /// Line of the `ground` key, for messages.
    pub ground_line: Option<u32>,
    /// `[model] obj_order`.
    pub obj_order: ObjOrder,
    /// `[model] camNearZ`, metres (default 0.3).
    pub cam_near_z: f64,
    /// `[model] camFarZ`, metres (default 10000).
    pub cam_far_z: f64,
    /// `[model] shadowDistance`, metres (default camFarZ, clamped to it).
    pub shadow_distance: f64,
    /// `[model] shadowSplitWeight` in [0, 1]; `None` (the ini's −1) = Stellarium's heuristic,
    /// see [`SceneInfo::split_weight_for_bounds`].
    pub shadow_split_weight: Option<f64>,
    /// `[model] obj2grid_trafo`: 16 numbers, column-major (OpenGL order, translation in
    /// elements 13–15), identity when absent.
    #[serde(skip)]
    pub obj2grid: DMat4,
    /// `[general] transparency_threshold` (default 0.5): alpha below it is discarded by alpha
    /// testing.
    pub transparency_threshold: f64,
    /// `[general] scenery_generate_normals`: ignore the file's normals and compute them.
    pub scenery_generate_normals: bool,
    /// `[general] ground_generate_normals`.
    pub ground_generate_normals: bool,
    /// `[location]`, if the file has that section.
    pub location: Option<Location>,
    /// `[coord]`.
    pub coord: Coord,
}

/// Keys Stellarium reads, per section; any other key gets a warning.
const KNOWN: &[(&str, &[&str])] = &[
    (
        "model",
        &[
            "name",
            "author",
            "description",
            "copyright",
            "landscape",
            "scenery",
            "ground",
            "obj_order",
            "camNearZ",
            "camFarZ",
            "shadowDistance",
            "shadowSplitWeight",
            "obj2grid_trafo",
        ],
    ),
    ("general", &["transparency_threshold", "scenery_generate_normals", "ground_generate_normals"]),
    (
        "location",
        &[
            "name",
            "planetName",
            "latitude",
            "longitude",
            "altitude",
            "country",
            "state",
            "timezone",
            "landscapeKey",
            "dem",
        ],
    ),
    (
        "coord",
        &[
            "grid_name",
            "gridType",
            "orig_E",
            "orig_N",
            "orig_H",
            "convergence_angle",
            "grid_meridian",
            "start_E",
            "start_N",
            "start_H",
            "start_Eye",
            "zero_ground_height",
            "start_az_alt_fov",
        ],
    ),
];

struct Reader<'a> {
    ini: &'a Ini,
    warnings: &'a mut Warnings,
}

impl Reader<'_> {
    fn entry(&self, section: &str, key: &str) -> Option<&Entry> {
        self.ini.get(section, key)
    }

    fn string(&self, section: &str, key: &str) -> Option<String> {
        self.entry(section, key).map(|e| e.value.clone())
    }

    fn warn(&mut self, e: &Entry, msg: String) {
        let d = Diagnostic::warning(&self.ini.file, Some(e.line), Some(e.value_col), msg);
        self.warnings.push(d);
    }

    fn number(&mut self, section: &str, key: &str) -> Option<f64> {
        let e = self.entry(section, key)?.clone();
        match parse_f64_str(&e.value) {
            Ok(v) => Some(v),
            Err(err) => {
                let msg = format!("[{section}] {key}: {}; the default is used", err.describe(e.value.as_bytes()));
                self.warn(&e, msg);
                None
            }
        }
    }

    fn boolean(&mut self, section: &str, key: &str) -> bool {
        // As Qt's QVariant::toBool on a string: false for "", "0" and "false".
        match self.entry(section, key) {
            Some(e) => {
                let v = e.value.trim().to_ascii_lowercase();
                !(v.is_empty() || v == "0" || v == "false")
            }
            None => false,
        }
    }

    fn numbers(&mut self, section: &str, key: &str, count: usize) -> Option<Vec<f64>> {
        let e = self.entry(section, key)?.clone();
        let parts: Vec<&str> = e.value.split(',').collect();
        if parts.len() != count {
            let msg = format!(
                "[{section}] {key}: expected {count} comma-separated numbers, got `{}`; ignored",
                quote(&e.value)
            );
            self.warn(&e, msg);
            return None;
        }
        let mut out = Vec::with_capacity(count);
        for p in parts {
            match parse_f64_str(p) {
                Ok(v) => out.push(v),
                Err(err) => {
                    let msg = format!("[{section}] {key}: {}; ignored", err.describe(p.trim().as_bytes()));
                    self.warn(&e, msg);
                    return None;
                }
            }
        }
        Some(out)
    }

    fn angle(&mut self, section: &str, key: &str) -> Option<f64> {
        let e = self.entry(section, key)?.clone();
        match parse_degrees(&e.value) {
            Ok(v) => Some(v),
            Err(msg) => {
                self.warn(&e, format!("[{section}] {key}: {msg}"));
                None
            }
        }
    }
}

/// The name of a bare model file without `.obj`, `.obj.gz`, `.gltf`, `.glb`, `.ply` or
/// `.ply.gz` (any case, [`crate::model_file::ModelFormat::stem`]): the scene's name and id.
pub(crate) fn model_file_stem(file_name: &str) -> String {
    crate::model_file::ModelFormat::stem(file_name).to_string()
}

impl SceneInfo {
    /// Reads a parsed `scenery3d.ini`. Bad values are warnings and fall back to the defaults;
    /// the only error is a missing `[model] scenery`, without which there is nothing to load.
    pub fn from_ini(ini: &Ini, warnings: &mut Warnings) -> Result<SceneInfo, Diagnostic> {
        for section in &ini.sections {
            let known = KNOWN.iter().find(|(s, _)| *s == section.name).map(|(_, k)| *k);
            for e in &section.entries {
                let ok = known.is_some_and(|k| k.contains(&e.key.as_str()));
                if !ok {
                    let what = if known.is_some() { "unknown key" } else { "key in an unknown section" };
                    warnings.push(Diagnostic::warning(
                        &ini.file,
                        Some(e.line),
                        Some(1),
                        format!("{what} `[{}] {}` ignored", quote(&section.name), quote(&e.key)),
                    ));
                }
            }
        }
        let mut r = Reader { ini, warnings };
        let name = r.string("model", "name").unwrap_or_default();
        let scenery_entry = r.entry("model", "scenery").cloned();
        let Some(scenery_entry) = scenery_entry.filter(|e| !e.value.trim().is_empty()) else {
            let line = r.ini.section("model").map(|s| s.line).filter(|l| *l > 0);
            return Err(Diagnostic::error(
                &ini.file,
                line,
                None,
                "`[model] scenery` is missing: it must name the model file (e.g. `scenery=model.obj`)",
            ));
        };
        let ground_entry = r.entry("model", "ground").cloned();
        let ground = match ground_entry.as_ref().map(|e| e.value.trim()) {
            None | Some("") => GroundSpec::Scenery,
            Some("NULL") => GroundSpec::Flat,
            Some(f) => GroundSpec::File(f.to_string()),
        };
        let obj_order = match r.entry("model", "obj_order").cloned() {
            None => ObjOrder::Xyz,
            Some(e) => ObjOrder::parse(&e.value).unwrap_or_else(|| {
                r.warn(
                    &e,
                    format!(
                        "[model] obj_order: `{}` is not one of XYZ, XZY, YXZ, YZX, ZXY, ZYX; XYZ is used",
                        quote(&e.value)
                    ),
                );
                ObjOrder::Xyz
            }),
        };
        let cam_near_z = r.number("model", "camNearZ").unwrap_or(0.3);
        let cam_far_z = r.number("model", "camFarZ").unwrap_or(10000.0);
        let shadow_distance = r.number("model", "shadowDistance").unwrap_or(cam_far_z).min(cam_far_z);
        let shadow_split_weight = r.number("model", "shadowSplitWeight").filter(|w| *w >= 0.0).map(|w| w.min(1.0));
        let obj2grid = match r.numbers("model", "obj2grid_trafo", 16) {
            Some(v) => {
                let mut a = [0.0; 16];
                a.copy_from_slice(&v);
                DMat4::from_cols_array(&a)
            }
            None => DMat4::IDENTITY,
        };
        let transparency_threshold = r.number("general", "transparency_threshold").unwrap_or(0.5);
        let scenery_generate_normals = r.boolean("general", "scenery_generate_normals");
        let ground_generate_normals = r.boolean("general", "ground_generate_normals");

        let location = if r.ini.section("location").is_some() {
            let altitude = match r.entry("location", "altitude").cloned() {
                None => None,
                Some(e) if e.value.trim() == "from_model" => Some(Altitude::FromModel),
                Some(_) => r.number("location", "altitude").map(Altitude::Metres),
            };
            let mut lat = r.angle("location", "latitude").unwrap_or(0.0);
            if !(-90.0..=90.0).contains(&lat) {
                if let Some(e) = r.entry("location", "latitude").cloned() {
                    r.warn(&e, format!("[location] latitude {lat}° is beyond ±90°; 0 is used"));
                }
                lat = 0.0;
            }
            let lon = r.angle("location", "longitude").unwrap_or(0.0);
            let lon = if (-180.0..=180.0).contains(&lon) { lon } else { (lon + 180.0).rem_euclid(360.0) - 180.0 };
            Some(Location {
                name: r.string("location", "name").unwrap_or_else(|| name.clone()),
                planet: r.string("location", "planetName").unwrap_or_else(|| "Earth".to_string()),
                lat_deg: lat,
                lon_deg: lon,
                altitude,
                country: r.string("location", "country"),
                state: r.string("location", "state"),
                timezone: r.string("location", "timezone"),
                dem: r
                    .string("location", "dem")
                    .map(|v| v.split(',').map(|f| f.trim().to_string()).filter(|f| !f.is_empty()).collect())
                    .unwrap_or_default(),
                dem_line: r.entry("location", "dem").map(|e| e.line),
            })
        } else {
            None
        };

        let origin = [
            r.number("coord", "orig_E").unwrap_or(0.0),
            r.number("coord", "orig_N").unwrap_or(0.0),
            r.number("coord", "orig_H").unwrap_or(0.0),
        ];
        let grid_meridian_deg = r.angle("coord", "grid_meridian");
        let conv_entry = r.entry("coord", "convergence_angle").cloned();
        let (convergence_spec, convergence_deg) = match conv_entry {
            None => (ConvergenceSpec::Degrees(0.0), 0.0),
            Some(e) => match e.value.trim() {
                "from_grid" => {
                    let g = match (&location, grid_meridian_deg) {
                        (Some(loc), Some(l0)) => convergence_from_meridian(loc.lat_deg, loc.lon_deg, l0).to_degrees(),
                        (None, _) => {
                            r.warn(
                                &e,
                                "[coord] convergence_angle=from_grid needs a [location] section; 0 is used".into(),
                            );
                            0.0
                        }
                        (_, None) => {
                            r.warn(&e, "[coord] convergence_angle=from_grid needs grid_meridian; 0 is used".into());
                            0.0
                        }
                    };
                    (ConvergenceSpec::FromGrid, g)
                }
                "from_utm" => {
                    let g = match &location {
                        Some(loc) => {
                            let l0 = utm_central_meridian(utm_zone(loc.lat_deg, loc.lon_deg));
                            convergence_from_meridian(loc.lat_deg, loc.lon_deg, l0).to_degrees()
                        }
                        None => {
                            r.warn(
                                &e,
                                "[coord] convergence_angle=from_utm needs a [location] section; 0 is used".into(),
                            );
                            0.0
                        }
                    };
                    (ConvergenceSpec::FromUtm, g)
                }
                _ => {
                    let v = r.number("coord", "convergence_angle").unwrap_or(0.0);
                    (ConvergenceSpec::Degrees(v), v)
                }
            },
        };
        let start_e = r.number("coord", "start_E");
        let start_n = r.number("coord", "start_N");
        let start_en = match (start_e, start_n) {
            (Some(e), Some(n)) => Some([e, n]),
            (None, None) => None,
            _ => {
                let e = r.entry("coord", "start_E").or_else(|| r.entry("coord", "start_N")).cloned();
                if let Some(e) = e {
                    r.warn(&e, "[coord] start_E and start_N must be given together; the model centre is used".into());
                }
                None
            }
        };
        let start_az_alt_fov = r.numbers("coord", "start_az_alt_fov", 3).map(|v| [v[0], v[1], v[2]]);
        let coord = Coord {
            grid_name: r.string("coord", "grid_name").unwrap_or_else(|| "Unspecified Coordinate Frame".to_string()),
            origin,
            convergence_spec,
            convergence_deg,
            grid_meridian_deg,
            start_en,
            start_h: r.number("coord", "start_H"),
            start_eye: r.number("coord", "start_Eye").unwrap_or(1.65),
            zero_ground_height: r.number("coord", "zero_ground_height"),
            start_az_alt_fov,
        };
        Ok(SceneInfo {
            ini_file: ini.file.clone(),
            name,
            author: r.string("model", "author").unwrap_or_default(),
            description: r.string("model", "description").unwrap_or_default(),
            copyright: r.string("model", "copyright").unwrap_or_default(),
            landscape: r.string("model", "landscape").unwrap_or_default(),
            scenery: scenery_entry.value.trim().to_string(),
            scenery_line: Some(scenery_entry.line),
            ground,
            ground_line: ground_entry.map(|e| e.line),
            obj_order,
            cam_near_z,
            cam_far_z,
            shadow_distance,
            shadow_split_weight,
            obj2grid,
            transparency_threshold,
            scenery_generate_normals,
            ground_generate_normals,
            location,
            coord,
        })
    }

    /// A scene made from a bare model file: Stellarium's defaults, no location.
    pub fn for_model_file(file_name: &str) -> SceneInfo {
        let stem = model_file_stem(file_name);
        let scenery = Entry { key: "scenery".into(), value: file_name.into(), line: 0, value_col: 0 };
        let ini = Ini {
            file: format!("{file_name} (no scenery3d.ini)"),
            sections: vec![crate::ini::Section { name: "model".into(), line: 0, entries: vec![scenery] }],
        };
        let mut info = match SceneInfo::from_ini(&ini, &mut Warnings::default()) {
            Ok(info) => info,
            // Only a missing `scenery` is an error, and it is set above.
            Err(_) => unreachable!("the scenery key is present"),
        };
        info.name = stem;
        info.scenery_line = None;
        info
    }

    /// The grid frame (origin and convergence in radians).
    pub fn grid_frame(&self) -> GridFrame {
        GridFrame { origin: self.coord.origin, convergence_rad: self.coord.convergence_deg.to_radians() }
    }

    /// The shadow split weight: the ini's value, or Stellarium's heuristic from the largest
    /// world x or y of the scene's bounding box (`S3DScene::setModel`): < 100 m → 0.5,
    /// < 200 m → 0.6, < 400 m → 0.7, else 0.99.
    pub fn split_weight_for_bounds(&self, max_xy: f64) -> f64 {
        self.shadow_split_weight.unwrap_or(if max_xy < 100.0 {
            0.5
        } else if max_xy < 200.0 {
            0.6
        } else if max_xy < 400.0 {
            0.7
        } else {
            0.99
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(text: &str) -> (Result<SceneInfo, Diagnostic>, Warnings) {
        let mut w = Warnings::default();
        let ini = Ini::parse("scenery3d.ini", text.as_bytes(), &mut w);
        (SceneInfo::from_ini(&ini, &mut w), w)
    }

    #[test]
    fn defaults_are_stellariums() {
        let (i, w) = info("[model]\nscenery=a.obj\n");
        let i = i.expect("valid");
        assert!(w.is_empty());
        assert_eq!(i.cam_near_z, 0.3);
        assert_eq!(i.cam_far_z, 10000.0);
        assert_eq!(i.shadow_distance, 10000.0);
        assert_eq!(i.shadow_split_weight, None);
        assert_eq!(i.split_weight_for_bounds(150.0), 0.6);
        assert_eq!(i.split_weight_for_bounds(1000.0), 0.99);
        assert_eq!(i.ground, GroundSpec::Scenery);
        assert_eq!(i.coord.start_eye, 1.65);
        assert_eq!(i.transparency_threshold, 0.5);
        assert!(i.location.is_none());
        assert_eq!(i.coord.grid_name, "Unspecified Coordinate Frame");
    }

    #[test]
    fn shadow_distance_is_clamped_and_ground_null() {
        let (i, _) =
            info("[model]\nscenery=a.obj\nground=NULL\ncamFarZ=500\nshadowDistance=900\nshadowSplitWeight=-1\n");
        let i = i.expect("valid");
        assert_eq!(i.shadow_distance, 500.0);
        assert_eq!(i.ground, GroundSpec::Flat);
        assert_eq!(i.shadow_split_weight, None);
    }

    #[test]
    fn missing_scenery_is_an_error_with_a_place() {
        let (i, _) = info("[model]\nname=x\n");
        let e = i.expect_err("no scenery");
        assert_eq!(
            e.to_string(),
            "scenery3d.ini:1: `[model] scenery` is missing: it must name the model file (e.g. `scenery=model.obj`)"
        );
    }

    #[test]
    fn bad_values_warn_and_default() {
        let (i, w) = info(
            "[model]\nscenery=a.obj\ncamNearZ=abc\nobj_order=QQQ\nfoo=1\n[location]\nlatitude=95\n[coord]\nstart_E=5\n",
        );
        let i = i.expect("valid");
        assert_eq!(i.cam_near_z, 0.3);
        let s = w.to_strings().join("\n");
        assert!(s.contains("scenery3d.ini:3:10: [model] camNearZ: `abc` is not a number"), "{s}");
        assert!(s.contains("scenery3d.ini:4:11: [model] obj_order: `QQQ`"), "{s}");
        assert!(s.contains("scenery3d.ini:5:1: unknown key `[model] foo` ignored"), "{s}");
        assert!(s.contains("latitude 95° is beyond ±90°"), "{s}");
        assert!(s.contains("start_E and start_N must be given together"), "{s}");
    }

    #[test]
    fn convergence_forms() {
        let (i, _) = info("[model]\nscenery=a.obj\n[location]\nlatitude=51.198\nlongitude=11.865\n[coord]\nconvergence_angle=from_utm\n");
        let g = i.expect("valid").coord.convergence_deg;
        // tan γ = tan(2.865°)·sin(51.198°): 2.2338°.
        assert!((g - 2.2338).abs() < 0.001, "{g}");
        let (i, _) = info("[model]\nscenery=a.obj\n[location]\nlatitude=+48d08'47.9\"\nlongitude=16.2524\n[coord]\nconvergence_angle=from_grid\ngrid_meridian=15\n");
        let i = i.expect("valid");
        assert!((i.location.as_ref().map(|l| l.lat_deg).unwrap_or(0.0) - 48.146639).abs() < 1e-5);
        assert!((i.coord.convergence_deg - 0.933).abs() < 0.002);
        let (i, _) = info("[model]\nscenery=a.obj\n[coord]\nconvergence_angle=-4.2\n");
        assert_eq!(i.expect("valid").coord.convergence_deg, -4.2);
    }
}
