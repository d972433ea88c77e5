//! Reading a landscape folder into a [`Landscape`] (Stellarium's `Landscape*::load`,
//! `Landscape::loadCommon` and `LandscapeMgr::createFromFile`).

use super::horizon_list::{horizon_from_points, parse_list, ListMode};
use super::keys::{srgb_to_linear, Keys};
use super::panorama::{horizon_from_opacity, resample, Band, Layer, Mapping, OldStyle, SidePanel};
use super::{HorizonOrigin, Landscape, LandscapeKind, LandscapeLocation, Pressure};
use crate::diag::{quote, Diagnostic, Error, Result, Warnings};
use crate::ini::{Entry, Ini};
use crate::source::Located;
use crate::texture::{decode_all, TextureImage, TextureLimits};
use std::path::{Path, PathBuf};

/// How to load a landscape.
#[derive(Debug, Clone)]
pub struct LandscapeOptions {
    /// Limits and budget for decoding the textures.
    pub texture_limits: TextureLimits,
    /// Largest panorama width, pixels (default 4096; never more than the source's resolution).
    pub max_width: u32,
    /// Samples of the horizon line round the circle (default 3600: 0.1°).
    pub horizon_samples: usize,
    /// Altitude step when scanning a photo's opacity for its horizon, degrees (default 0.05).
    pub opacity_step_deg: f64,
    /// Folders searched for a texture not in the landscape folder, after it (Stellarium's
    /// `textures/` folders: `getTexturePath` falls back to them; fog.png lives there).
    pub texture_dirs: Vec<PathBuf>,
}

impl Default for LandscapeOptions {
    fn default() -> Self {
        LandscapeOptions {
            texture_limits: TextureLimits::default(),
            max_width: 4096,
            horizon_samples: 3600,
            opacity_step_deg: 0.05,
            texture_dirs: super::resolve::stellarium_texture_dirs(),
        }
    }
}

/// Loads the landscape at `path` (its folder, or its landscape.ini). Errors name the file,
/// line and value: a missing `name` or `type`, an unknown type, a bad number, a missing
/// texture or horizon list, a horizon list with text in it. Optional layers that cannot be
/// found (fog, illumination) are warnings, as in Stellarium.
pub fn load_landscape(path: &Path, opts: &LandscapeOptions) -> Result<(Landscape, Warnings)> {
    let (folder, ini_path) = if path.is_dir() {
        (path.to_path_buf(), path.join("landscape.ini"))
    } else {
        (path.parent().map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from(".")), path.to_path_buf())
    };
    let id = folder
        .canonicalize()
        .unwrap_or_else(|_| folder.clone())
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let file = ini_path.display().to_string();
    let bytes = std::fs::read(&ini_path).map_err(|error| Error::Io { path: file.clone(), error })?;
    let mut warnings = Warnings::default();
    let ini = Ini::parse(&file, &bytes, &mut warnings);
    let k = Keys { ini: &ini };
    super::keys::typo_warnings(&ini, &mut warnings);
    let ctx = Ctx { folder: &folder, opts, k: &k };

    let name = k.string("landscape", "name").unwrap_or_default();
    if name.is_empty() {
        return Err(Error::at(
            &file,
            None,
            None,
            "[landscape] name is missing: Stellarium refuses a landscape without a name",
        ));
    }
    let type_entry = k.entry("landscape", "type").ok_or_else(|| {
        Error::at(&file, None, None, "[landscape] type is missing (polygonal, spherical, fisheye or old_style)")
    })?;
    let kind = LandscapeKind::parse(type_entry.value.trim()).ok_or_else(|| {
        k.err(
            type_entry,
            format!(
                "unknown landscape type `{}`; Stellarium knows polygonal, spherical, fisheye and old_style",
                quote(type_entry.value.trim())
            ),
        )
    })?;
    let location = read_location(&k)?;
    let minimal_brightness = k.number("landscape", "minimal_brightness", -1.0)?;
    let minimal_altitude_deg = k.number("landscape", "minimal_altitude", -2.0)?;

    // The polygon, if any (all types: Landscape::loadCommon).
    let mut list_horizon = None;
    let mut horizon_line_color = None;
    let mut polygonal_inverted = false;
    if let Some((list_name, entry)) = k.non_empty("landscape", "polygonal_horizon_list") {
        let mode = match k.entry("landscape", "polygonal_horizon_list_mode") {
            None => ListMode::AzDegAltDeg,
            Some(e) => ListMode::parse(e.value.trim()).ok_or_else(|| {
                k.err(e, format!("unknown polygonal_horizon_list_mode `{}`; expected azDeg_altDeg, azDeg_zdDeg, azRad_altRad, azRad_zdRad, azGrad_altGrad or azGrad_zdGrad", quote(e.value.trim())))
            })?,
        };
        let rot = k.number("landscape", "polygonal_angle_rotatez", 0.0)?;
        polygonal_inverted = k.bool("landscape", "polygonal_horizon_inverted", false)?;
        let list_path = ctx.find(&list_name, false).ok_or_else(|| {
            k.err(entry, format!("polygonal_horizon_list `{}` not found in {}", quote(&list_name), folder.display()))
        })?;
        let list_file = list_path.display().to_string();
        let size = std::fs::metadata(&list_path).map_err(|error| Error::Io { path: list_file.clone(), error })?.len();
        if size > super::horizon_list::MAX_LIST_BYTES {
            return Err(Error::at(
                &list_file,
                None,
                None,
                format!(
                    "{size} bytes is larger than a horizon list may be ({} bytes)",
                    super::horizon_list::MAX_LIST_BYTES
                ),
            ));
        }
        let text = std::fs::read(&list_path).map_err(|error| Error::Io { path: list_file.clone(), error })?;
        if let Some(kind) = crate::text::utf16_kind(&text) {
            return Err(Error::at(&list_file, None, None, crate::text::utf16_message(kind)));
        }
        let points = parse_list(&list_file, &String::from_utf8_lossy(&text), mode, rot)?;
        let (line, filled) = horizon_from_points(&points, opts.horizon_samples);
        if filled > 0 {
            warnings.push(Diagnostic::warning(
                &list_file,
                None,
                None,
                format!(
                    "the horizon list does not go all round: {filled} of {} azimuth samples interpolated",
                    line.len()
                ),
            ));
        }
        list_horizon = Some(line);
        horizon_line_color = k.color("landscape", "horizon_line_color")?.filter(|c| c[0] >= 0.0).map(lin3);
    }

    let mut angle_rotatez_deg = k.number("landscape", "angle_rotatez", 0.0)?;
    let (main, fog, illum) = match kind {
        LandscapeKind::Polygonal => {
            if list_horizon.is_none() {
                return Err(Error::at(
                    &file,
                    None,
                    None,
                    "a polygonal landscape needs [landscape] polygonal_horizon_list",
                ));
            }
            (None, None, None)
        }
        LandscapeKind::Spherical => ctx.spherical(&mut warnings)?,
        LandscapeKind::Fisheye => ctx.fisheye(&mut warnings)?,
        LandscapeKind::OldStyle => {
            angle_rotatez_deg = k.number("landscape", "decor_angle_rotatez", 0.0)?;
            ctx.old_style(&mut warnings)?
        }
    };

    let (panorama, horizon, horizon_source) = match (&main, list_horizon) {
        (Some((layer, w)), list) => {
            let pano = resample(&format!("{file} (panorama)"), *w, &|az, h| layer.color_at(az, h, true));
            let (line, src) = match list {
                Some(l) => (l, HorizonOrigin::List),
                None => {
                    if let Mapping::OldStyle(o) = &layer.mapping {
                        if !o.calibrated {
                            warnings.push(Diagnostic::warning(&file, None, None, "an old_style landscape without `calibrated = true`: its horizon is taken from the panels as drawn; Stellarium's own getOpacity treats it as the mathematical horizon"));
                        }
                    }
                    let alt = horizon_from_opacity(opts.horizon_samples, opts.opacity_step_deg, &|az, h| {
                        layer.color_at(az, h, false)[3]
                    });
                    let n = alt.len();
                    (
                        crate::horizon_line::HorizonLine { altitude_deg: alt, distance_m: vec![None; n] },
                        HorizonOrigin::Opacity,
                    )
                }
            };
            (Some(pano), line, src)
        }
        (None, Some(l)) => (None, l, HorizonOrigin::List),
        (None, None) => no_content(&file)?,
    };
    let layer_pano = |l: &Option<(Layer, u32)>, what: &str| {
        l.as_ref().map(|(layer, w)| resample(&format!("{file} ({what})"), *w, &|az, h| layer.color_at(az, h, true)))
    };
    let fog = layer_pano(&fog, "fog");
    let illumination = layer_pano(&illum, "illumination");

    let ground_color = lin3(k.color("landscape", "ground_color")?.unwrap_or([0.0; 3]));
    let description = stellarium_description(&k.string("landscape", "description").unwrap_or_default());
    Ok((
        Landscape {
            id,
            ini_file: file,
            name,
            author: k.string("landscape", "author").unwrap_or_default(),
            description,
            kind,
            location,
            horizon,
            horizon_source,
            panorama,
            illumination,
            fog,
            ground_color,
            horizon_line_color,
            minimal_brightness: (minimal_brightness >= 0.0).then_some(minimal_brightness.min(1.0) as f32),
            minimal_altitude_deg,
            polygonal_inverted,
            angle_rotatez_deg,
        },
        warnings,
    ))
}

/// Stellarium's `loadCommon`: a literal `\\n`, white space, `\\n` is a paragraph break (there
/// `<br />`, here a line break); any other literal `\\n` a space.
fn stellarium_description(d: &str) -> String {
    let mut out = String::with_capacity(d.len());
    let mut rest = d;
    while let Some(i) = rest.find("\\n") {
        out.push_str(&rest[..i]);
        let after = &rest[i + 2..];
        let trimmed = after.trim_start();
        if let Some(r) = trimmed.strip_prefix("\\n") {
            out.push('\n');
            rest = r;
        } else {
            out.push(' ');
            rest = after;
        }
    }
    out.push_str(rest);
    out
}

fn no_content<T>(file: &str) -> Result<T> {
    Err(Error::at(file, None, None, "the landscape has neither textures nor a horizon list"))
}

fn lin3(c: [f64; 3]) -> [f32; 3] {
    [srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2])]
}

fn read_location(k: &Keys) -> Result<Option<LandscapeLocation>> {
    if k.ini.section("location").is_none() {
        return Ok(None);
    }
    let angle = |key: &str| -> Result<Option<f64>> {
        match k.non_empty("location", key) {
            None => Ok(None),
            Some((v, e)) => {
                crate::angle::parse_degrees(&v).map(Some).map_err(|m| k.err(e, format!("[location] {key}: {m}")))
            }
        }
    };
    let lp = k.int("location", "light_pollution", -1)?;
    let fog = k.int("location", "display_fog", -1)?;
    let ext = k.number("location", "atmospheric_extinction_coefficient", -1.0)?;
    let temp = k.number("location", "atmospheric_temperature", -1000.0)?;
    let p = k.number("location", "atmospheric_pressure", -2.0)?;
    Ok(Some(LandscapeLocation {
        planet: k.non_empty("location", "planet").map(|(v, _)| v).unwrap_or_else(|| "Earth".to_string()),
        latitude_deg: angle("latitude")?,
        longitude_deg: angle("longitude")?,
        altitude_m: k.opt_number("location", "altitude")?,
        name: k.non_empty("location", "name").map(|(v, _)| v),
        country: k.non_empty("location", "country").map(|(v, _)| v),
        state: k.non_empty("location", "state").map(|(v, _)| v),
        timezone: k.non_empty("location", "timezone").map(|(v, _)| v),
        light_pollution: (lp > 0).then_some(lp.min(9) as u8),
        display_fog: (fog >= 0).then_some(fog != 0),
        extinction_coefficient: (ext >= 0.0).then_some(ext),
        temperature_c: (temp > -273.15).then_some(temp),
        pressure: if p >= 0.0 {
            Some(Pressure::Millibar(p))
        } else if p == -1.0 {
            Some(Pressure::FromAltitude)
        } else {
            None
        },
    }))
}

type LayerW = Option<(Layer, u32)>;

struct Ctx<'a> {
    folder: &'a Path,
    opts: &'a LandscapeOptions,
    k: &'a Keys<'a>,
}

impl Ctx<'_> {
    /// A file of the landscape: in its folder (exact, then any case), then, for textures, the
    /// global texture folders (Stellarium's `getTexturePath`).
    fn find(&self, name: &str, texture: bool) -> Option<PathBuf> {
        let name = name.replace('\\', "/");
        let mut dirs = vec![self.folder.to_path_buf()];
        if texture {
            dirs.extend(self.opts.texture_dirs.iter().cloned());
        }
        for d in dirs {
            let p = d.join(&name);
            if p.is_file() {
                return Some(p);
            }
            let lower = name.to_lowercase();
            if let Ok(rd) = std::fs::read_dir(&d) {
                for e in rd.flatten() {
                    if e.file_name().to_string_lossy().to_lowercase() == lower && e.path().is_file() {
                        return Some(e.path());
                    }
                }
            }
        }
        None
    }

    /// The textures named by `keys` (entries; `None` to skip), decoded together under the
    /// limits. A required one that is missing or broken is an error at its key; an optional
    /// one a warning and `None`.
    fn textures(&self, keys: &[(Option<&Entry>, bool)], warnings: &mut Warnings) -> Result<Vec<Option<TextureImage>>> {
        let mut located = Vec::new();
        let mut slots = Vec::new();
        for (entry, required) in keys {
            let Some(e) = entry else {
                slots.push(None);
                continue;
            };
            let v = e.value.trim();
            match self.find(v, true) {
                Some(p) => {
                    slots.push(Some(located.len()));
                    located.push((Located::Disk(p), *e, *required));
                }
                None => {
                    let msg =
                        format!("[landscape] {}: texture `{}` not found in {}", e.key, quote(v), self.folder.display());
                    if *required {
                        return Err(self.k.err(e, msg));
                    }
                    warnings.push(Diagnostic::warning(
                        &self.k.ini.file,
                        Some(e.line),
                        Some(e.value_col),
                        format!("{msg}; layer left out"),
                    ));
                    slots.push(None);
                }
            }
        }
        let files: Vec<Located> = located.iter().map(|(l, _, _)| l.clone()).collect();
        let mut decoded: Vec<Option<TextureImage>> = Vec::new();
        for (r, (l, e, required)) in decode_all(&files, self.opts.texture_limits).into_iter().zip(&located) {
            match r {
                Ok(t) => decoded.push(Some(t)),
                Err(m) if *required => {
                    return Err(Error::at(
                        l.display(),
                        None,
                        None,
                        format!("{m} (named by {}:{})", self.k.ini.file, e.line),
                    ))
                }
                Err(m) => {
                    warnings.push(Diagnostic::warning(l.display(), None, None, format!("{m}; layer left out")));
                    decoded.push(None);
                }
            }
        }
        Ok(slots.into_iter().map(|s| s.and_then(|i| decoded[i].take())).collect())
    }

    fn required(&self, key: &str) -> Result<&Entry> {
        self.k
            .entry("landscape", key)
            .filter(|e| !e.value.trim().is_empty())
            .ok_or_else(|| Error::at(&self.k.ini.file, None, None, format!("[landscape] {key} is missing")))
    }

    fn optional(&self, key: &str) -> Option<&Entry> {
        self.k.entry("landscape", key).filter(|e| !e.value.trim().is_empty())
    }

    fn width(&self, w: f64) -> u32 {
        ((w.round() as u32).min(self.opts.max_width).max(2)) & !1
    }

    fn spherical(&self, warnings: &mut Warnings) -> Result<(LayerW, LayerW, LayerW)> {
        let k = self.k;
        let rot = k.number("landscape", "angle_rotatez", 0.0)?;
        let cap = k
            .color("landscape", "bottom_cap_color")?
            .filter(|c| c[0] >= 0.0)
            .map(|c| c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8));
        let mut bands = Vec::new();
        for (top, bottom) in [
            ("maptex_top", "maptex_bottom"),
            ("maptex_fog_top", "maptex_fog_bottom"),
            ("maptex_illum_top", "maptex_illum_bottom"),
        ] {
            let t = k.number("landscape", top, 90.0)?;
            let b = k.number("landscape", bottom, -90.0)?;
            if !(b < t && (-90.0..=90.0).contains(&b) && (-90.0..=90.0).contains(&t)) {
                let e = k.entry("landscape", top).or_else(|| k.entry("landscape", bottom));
                let msg = format!("[landscape] {top} = {t} and {bottom} = {b}: need −90 ≤ bottom < top ≤ 90");
                return Err(match e {
                    Some(e) => k.err(e, msg),
                    None => Error::at(&k.ini.file, None, None, msg),
                });
            }
            bands.push((t, b));
        }
        let tex = self.textures(
            &[
                (Some(self.required("maptex")?), true),
                (self.optional("maptex_fog"), false),
                (self.optional("maptex_illum"), false),
            ],
            warnings,
        )?;
        let mk = |t: Option<TextureImage>, (top, bottom): (f64, f64), cap: Option<[u8; 3]>| {
            t.map(|t| {
                let w = self.width(t.width as f64);
                (
                    Layer {
                        mapping: Mapping::Spherical { rot_deg: rot, top_deg: top, bottom_deg: bottom, bottom_cap: cap },
                        textures: vec![Some(t)],
                        ground: None,
                        old_style_fog: false,
                    },
                    w,
                )
            })
        };
        let mut it = tex.into_iter();
        let (m, f, i) = (it.next().flatten(), it.next().flatten(), it.next().flatten());
        Ok((mk(m, bands[0], cap), mk(f, bands[1], None), mk(i, bands[2], None)))
    }

    fn fisheye(&self, warnings: &mut Warnings) -> Result<(LayerW, LayerW, LayerW)> {
        let k = self.k;
        let rot = k.number("landscape", "angle_rotatez", 0.0)?;
        let fov = k.number("landscape", "texturefov", 360.0)?;
        if !(fov > 0.0 && fov <= 360.0) {
            let e = k.entry("landscape", "texturefov");
            let msg = format!("[landscape] texturefov = {fov}: need 0 < texturefov ≤ 360 degrees");
            return Err(e.map(|e| k.err(e, msg.clone())).unwrap_or_else(|| Error::at(&k.ini.file, None, None, msg)));
        }
        if k.entry("landscape", "tan_mode").is_some() {
            let e = k.entry("landscape", "tan_mode").cloned();
            if let Some(e) = e {
                warnings.push(Diagnostic::warning(
                    &k.ini.file,
                    Some(e.line),
                    Some(e.value_col),
                    "tan_mode has no effect on a fisheye landscape in Stellarium; ignored",
                ));
            }
        }
        let tex = self.textures(
            &[
                (Some(self.required("maptex")?), true),
                (self.optional("maptex_fog"), false),
                (self.optional("maptex_illum"), false),
            ],
            warnings,
        )?;
        let mk = |t: Option<TextureImage>| {
            t.map(|t| {
                let w = self.width(360.0 * t.height.min(t.width) as f64 / fov);
                (
                    Layer {
                        mapping: Mapping::Fisheye { rot_deg: rot, fov_deg: fov },
                        textures: vec![Some(t)],
                        ground: None,
                        old_style_fog: false,
                    },
                    w,
                )
            })
        };
        let mut it = tex.into_iter();
        Ok((mk(it.next().flatten()), mk(it.next().flatten()), mk(it.next().flatten())))
    }

    fn old_style(&self, warnings: &mut Warnings) -> Result<(LayerW, LayerW, LayerW)> {
        let k = self.k;
        let nb_tex = k.int("landscape", "nbsidetex", 0)?;
        let nb_side = k.int("landscape", "nbside", 0)?;
        let bad_count = |key: &str, v: i64| {
            let msg = format!("[landscape] {key} = {v}: need 1…1024");
            k.entry("landscape", key)
                .map(|e| k.err(e, msg.clone()))
                .unwrap_or_else(|| Error::at(&k.ini.file, None, None, msg))
        };
        if !(1..=1024).contains(&nb_tex) {
            return Err(bad_count("nbsidetex", nb_tex));
        }
        if !(1..=1024).contains(&nb_side) {
            return Err(bad_count("nbside", nb_side));
        }
        let repeat = k.int("landscape", "nb_decor_repeat", 1)?;
        if !(1..=1024).contains(&repeat) {
            return Err(bad_count("nb_decor_repeat", repeat));
        }
        let mut tex_keys = Vec::new();
        for i in 0..nb_tex {
            let key = format!("tex{i}");
            tex_keys.push((Some(self.required(&key)?), true));
        }
        for i in 0..nb_tex {
            tex_keys.push((self.optional(&format!("light{i}")), false));
        }
        let ground_entry = self.optional("groundtex");
        tex_keys.push((ground_entry, true));
        tex_keys.push((self.optional("fogtex"), false));
        let mut sides = Vec::new();
        for i in 0..nb_side {
            let key = format!("side{i}");
            let e = self.required(&key)?;
            sides.push(parse_side(k, e, nb_tex as usize)?);
        }
        // Stellarium's draw takes side i's texture and the coordinates of side[texnum].
        let sides: Vec<SidePanel> = sides
            .iter()
            .map(|s| SidePanel { tex: s.tex, coords: sides.get(s.tex).map(|t| t.coords).unwrap_or(s.coords) })
            .collect();
        for key in ["ground", "fog"] {
            if let Some(e) = self.optional(key) {
                parse_coords(k, e, key)?;
            }
        }
        let geometry = OldStyle {
            sides,
            repeat: repeat as usize,
            decor: Band {
                shift_deg: k.number("landscape", "decor_angle_shift", 0.0)?,
                alt_deg: k.number("landscape", "decor_alt_angle", 0.0)?,
            },
            rot_deg: k.number("landscape", "decor_angle_rotatez", 0.0)?,
            ground_shift_deg: k.number("landscape", "ground_angle_shift", 0.0)?,
            ground_rot_deg: k.number("landscape", "ground_angle_rotatez", 0.0)?,
            ground_first: k.bool("landscape", "draw_ground_first", false)?,
            tan_mode: k.bool("landscape", "tan_mode", false)?,
            calibrated: k.bool("landscape", "calibrated", false)?,
            fog: Band {
                shift_deg: k.number("landscape", "fog_angle_shift", 0.0)?,
                alt_deg: k.number("landscape", "fog_alt_angle", 0.0)?,
            },
        };
        if geometry.decor.alt_deg <= 0.0 {
            let msg = format!("[landscape] decor_alt_angle = {}: need a positive angle", geometry.decor.alt_deg);
            return Err(k
                .entry("landscape", "decor_alt_angle")
                .map(|e| k.err(e, msg.clone()))
                .unwrap_or_else(|| Error::at(&k.ini.file, None, None, msg)));
        }
        let mut tex = self.textures(&tex_keys, warnings)?;
        let fog_tex = tex.pop().flatten();
        let ground = tex.pop().flatten();
        let lights: Vec<Option<TextureImage>> = tex.split_off(nb_tex as usize);
        let slots = nb_side as f64 * repeat as f64;
        let width_of = |tx: &[Option<TextureImage>]| {
            let w: f64 = geometry
                .sides
                .iter()
                .map(|s| {
                    tx.get(s.tex)
                        .and_then(|t| t.as_ref())
                        .map_or(0.0, |t| (s.coords[2] - s.coords[0]).abs() * t.width as f64)
                })
                .sum::<f64>()
                * slots
                / nb_side as f64;
            self.width(w)
        };
        let w = width_of(&tex);
        let main = Layer { mapping: Mapping::OldStyle(geometry.clone()), textures: tex, ground, old_style_fog: false };
        let illum = lights.iter().any(Option::is_some).then(|| {
            (
                Layer {
                    mapping: Mapping::OldStyle(geometry.clone()),
                    textures: lights,
                    ground: None,
                    old_style_fog: false,
                },
                w,
            )
        });
        let fog = fog_tex.map(|t| {
            (
                Layer {
                    mapping: Mapping::OldStyle(geometry.clone()),
                    textures: vec![Some(t)],
                    ground: None,
                    old_style_fog: true,
                },
                w,
            )
        });
        Ok((Some((main, w)), fog, illum))
    }
}

/// `sideN = texM:x0:y0:x1:y1`.
fn parse_side(k: &Keys, e: &Entry, nb_tex: usize) -> Result<SidePanel> {
    let v = e.value.trim();
    let (name, _) = v.split_once(':').unwrap_or((v, ""));
    let tex =
        name.strip_prefix("tex").and_then(|n| n.parse::<usize>().ok()).filter(|&n| n < nb_tex).ok_or_else(|| {
            k.err(
                e,
                format!(
                    "[landscape] {}: `{}` must start with tex0…tex{} (a declared side texture)",
                    e.key,
                    quote(v),
                    nb_tex - 1
                ),
            )
        })?;
    Ok(SidePanel { tex, coords: parse_coords(k, e, &e.key)? })
}

/// The four numbers after the name in `name:x0:y0:x1:y1`.
fn parse_coords(k: &Keys, e: &Entry, key: &str) -> Result<[f64; 4]> {
    let v = e.value.trim();
    let parts: Vec<&str> = v.split(':').collect();
    if parts.len() != 5 {
        return Err(k.err(e, format!("[landscape] {key}: `{}` is not `texture:x0:y0:x1:y1`", quote(v))));
    }
    let mut c = [0.0; 4];
    for (i, p) in parts[1..].iter().enumerate() {
        c[i] = crate::number::parse_f64_str(p).map_err(|err| {
            k.err(
                e,
                format!(
                    "[landscape] {key}: {} in `{}` (texture:x0:y0:x1:y1)",
                    err.describe(p.trim().as_bytes()),
                    quote(v)
                ),
            )
        })?;
    }
    Ok(c)
}

#[cfg(test)]
mod tests {
    #[test]
    fn descriptions_as_stellarium_joins_them() {
        // Garching's landscape.ini: "…in Garching\nbei Munchen, Germany." (a literal \n).
        assert_eq!(
            super::stellarium_description(r"A view from the ESO headquarters in Garching\nbei Munchen, Germany."),
            "A view from the ESO headquarters in Garching bei Munchen, Germany."
        );
        assert_eq!(super::stellarium_description(r"one\n  \ntwo\n"), "one\ntwo ");
        assert_eq!(super::stellarium_description("plain"), "plain");
    }
}
