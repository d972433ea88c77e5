//! Typed access to the keys of a `landscape.ini`, refusing values Stellarium would silently
//! read as 0 (Qt's `toFloat`/`toInt`) with an error naming `file:line:col` and the value.

use crate::diag::{quote, Error, Result};
use crate::ini::{Entry, Ini};
use crate::number::parse_f64_str;

/// A landscape.ini with typed getters; `section/key` as Stellarium's `QSettings` names them.
pub(crate) struct Keys<'a> {
    pub ini: &'a Ini,
}

impl<'a> Keys<'a> {
    pub fn entry(&self, section: &str, key: &str) -> Option<&'a Entry> {
        self.ini.get(section, key)
    }

    pub fn err(&self, e: &Entry, msg: String) -> Error {
        Error::at(&self.ini.file, Some(e.line), Some(e.value_col), msg)
    }

    /// The trimmed string value, if the key is present.
    pub fn string(&self, section: &str, key: &str) -> Option<String> {
        self.entry(section, key).map(|e| e.value.trim().to_string())
    }

    /// A present, non-empty string value.
    pub fn non_empty(&self, section: &str, key: &str) -> Option<(String, &'a Entry)> {
        let e = self.entry(section, key)?;
        let v = e.value.trim();
        (!v.is_empty()).then(|| (v.to_string(), e))
    }

    /// A finite number, or `default` when the key is absent.
    pub fn number(&self, section: &str, key: &str, default: f64) -> Result<f64> {
        Ok(self.opt_number(section, key)?.unwrap_or(default))
    }

    /// A finite number, if the key is present (an empty value counts as absent).
    pub fn opt_number(&self, section: &str, key: &str) -> Result<Option<f64>> {
        let Some(e) = self.entry(section, key) else { return Ok(None) };
        let v = e.value.trim();
        if v.is_empty() {
            return Ok(None);
        }
        parse_f64_str(v)
            .map(Some)
            .map_err(|err| self.err(e, format!("[{section}] {key}: {}", err.describe(v.as_bytes()))))
    }

    /// A whole number, or `default` when absent.
    pub fn int(&self, section: &str, key: &str, default: i64) -> Result<i64> {
        let Some(e) = self.entry(section, key) else { return Ok(default) };
        let v = e.value.trim();
        v.parse::<i64>().map_err(|_| self.err(e, format!("[{section}] {key}: `{}` is not a whole number", quote(v))))
    }

    /// A boolean as Qt reads one (`true`/`false`, `1`/`0`, also `yes`/`no`, `on`/`off`), or
    /// `default` when absent.
    pub fn bool(&self, section: &str, key: &str, default: bool) -> Result<bool> {
        let Some(e) = self.entry(section, key) else { return Ok(default) };
        match e.value.trim().to_ascii_lowercase().as_str() {
            "true" | "1" | "yes" | "on" => Ok(true),
            "false" | "0" | "no" | "off" | "" => Ok(false),
            _ => Err(self.err(e, format!("[{section}] {key}: `{}` is not true or false", quote(e.value.trim())))),
        }
    }

    /// `r,g,b` (Stellarium's `strToVec3f`), each finite.
    pub fn color(&self, section: &str, key: &str) -> Result<Option<[f64; 3]>> {
        let Some(e) = self.entry(section, key) else { return Ok(None) };
        let parts: Vec<&str> = e.value.split(',').map(str::trim).collect();
        let bad = || self.err(e, format!("[{section}] {key}: `{}` is not a colour `r,g,b`", quote(e.value.trim())));
        if parts.len() != 3 {
            return Err(bad());
        }
        let mut c = [0.0; 3];
        for (k, p) in parts.iter().enumerate() {
            c[k] = parse_f64_str(p).map_err(|_| bad())?;
        }
        Ok(Some(c))
    }
}

/// An sRGB-encoded display value (0…1, as Stellarium's colours are used on screen) to linear.
/// IEC 61966-2-1 transfer function; values outside [0, 1] are clamped.
pub fn srgb_to_linear(v: f64) -> f32 {
    let v = v.clamp(0.0, 1.0);
    (if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }) as f32
}

/// The keys Stellarium reads in `[landscape]` (Landscape.cpp, all types; `texN`, `lightN`,
/// `sideN` are matched by prefix).
const LANDSCAPE_KEYS: &[&str] = &[
    "name",
    "author",
    "description",
    "type",
    "version",
    "polygonal_horizon_list",
    "polygonal_horizon_list_mode",
    "polygonal_angle_rotatez",
    "polygonal_horizon_inverted",
    "ground_color",
    "horizon_line_color",
    "minimal_brightness",
    "minimal_altitude",
    "tesselate_rows",
    "tesselate_cols",
    "maptex",
    "maptex_top",
    "maptex_bottom",
    "maptex_fog",
    "maptex_fog_top",
    "maptex_fog_bottom",
    "maptex_illum",
    "maptex_illum_top",
    "maptex_illum_bottom",
    "angle_rotatez",
    "bottom_cap_color",
    "texturefov",
    "tan_mode",
    "nbsidetex",
    "nbside",
    "groundtex",
    "ground",
    "fogtex",
    "fog",
    "nb_decor_repeat",
    "decor_alt_angle",
    "decor_angle_shift",
    "decor_angle_rotatez",
    "ground_angle_shift",
    "ground_angle_rotatez",
    "fog_alt_angle",
    "fog_angle_shift",
    "draw_ground_first",
    "calibrated",
];

/// The keys Stellarium reads in `[location]` (`Landscape::loadCommon`).
const LOCATION_KEYS: &[&str] = &[
    "planet",
    "latitude",
    "longitude",
    "altitude",
    "country",
    "state",
    "name",
    "timezone",
    "light_pollution",
    "display_fog",
    "atmospheric_extinction_coefficient",
    "atmospheric_temperature",
    "atmospheric_pressure",
];

/// Levenshtein distance of two short ASCII strings.
fn distance(a: &str, b: &str) -> usize {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, &ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb)).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Warnings for keys that Stellarium does not read but that are within two edits of one it
/// does (a typo such as Geneva's `atmospheric_exinction_coefficient`): Stellarium ignores
/// them silently; so does the loader, but it says so.
pub(crate) fn typo_warnings(ini: &Ini, warnings: &mut crate::diag::Warnings) {
    for (section, known) in [("landscape", LANDSCAPE_KEYS), ("location", LOCATION_KEYS)] {
        let Some(s) = ini.section(section) else { continue };
        for e in &s.entries {
            let k = e.key.as_str();
            let numbered = ["tex", "light", "side"]
                .iter()
                .any(|p| k.strip_prefix(p).is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit())));
            if numbered || known.contains(&k) {
                continue;
            }
            if let Some(best) = known.iter().filter(|c| distance(k, c) <= 2).min_by_key(|c| distance(k, c)) {
                warnings.push(crate::diag::Diagnostic::warning(
                    &ini.file,
                    Some(e.line),
                    Some(1),
                    format!("[{section}] {}: not a key Stellarium reads (did you mean `{best}`?); ignored", quote(k)),
                ));
            }
        }
    }
}

/// Linear to the sRGB-encoded value (IEC 61966-2-1), both 0…1 (clamped).
pub fn linear_to_srgb(v: f32) -> f32 {
    let v = v.clamp(0.0, 1.0) as f64;
    (if v <= 0.0031308 { v * 12.92 } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 }) as f32
}
