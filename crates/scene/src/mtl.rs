//! Wavefront MTL material libraries, with Stellarium's Scenery3d extensions.
//!
//! Read: `newmtl`, `Ka`, `Kd`, `Ks`, `Ke`, `Ns`, `d`, `Tr` (= 1 − d), `Ni`, `illum`,
//! `map_Ka`, `map_Kd`, `map_Ks`, `map_Ke`, `map_d`, `map_bump`/`bump`/`norm`,
//! `map_height`/`disp`, with the texture options of the MTL specification kept (not swallowed
//! into the file name), and Stellarium's `bAlphatest`, `bBackface`, `fAlphaThreshold`,
//! `vis_fadeIn`, `vis_fadeOut`. Keys are matched without regard to case. Paths may use
//! backslashes and contain spaces.

use crate::diag::{quote, Diagnostic, Warnings};
use crate::number::parse_f64_str;

/// Options written before a texture's file name (MTL specification, "Texture map statements").
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct TextureOptions {
    /// `-blendu on|off`.
    pub blend_u: Option<bool>,
    /// `-blendv on|off`.
    pub blend_v: Option<bool>,
    /// `-bm mult`: bump multiplier (normal/bump strength).
    pub bump_multiplier: Option<f32>,
    /// `-boost value`: mip-map sharpness boost.
    pub boost: Option<f32>,
    /// `-cc on|off`: colour correction.
    pub color_correction: Option<bool>,
    /// `-clamp on|off`: clamp instead of repeat.
    pub clamp: Option<bool>,
    /// `-imfchan r|g|b|m|l|z`: channel used for scalar maps.
    pub imfchan: Option<char>,
    /// `-mm base gain`: value range modification.
    pub mm: Option<[f32; 2]>,
    /// `-o u v w`: texture coordinate offset (default 0 0 0).
    pub offset: [f32; 3],
    /// `-s u v w`: texture coordinate scale (default 1 1 1).
    pub scale: [f32; 3],
    /// `-t u v w`: turbulence (default 0 0 0).
    pub turbulence: [f32; 3],
    /// `-texres n`: resolution hint.
    pub texres: Option<u32>,
    /// `-type sphere|cube_top|...`: reflection map type.
    pub map_type: Option<String>,
}

/// A texture named by a material: the path as written (backslashes turned to `/`) and its
/// options.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TextureRef {
    /// Path relative to the MTL file's folder, `/`-separated.
    pub path: String,
    /// The options before the name.
    pub options: TextureOptions,
    /// 1-based line in the MTL file.
    pub line: u32,
}

/// A material as written in the MTL file, before Stellarium's fix-up rules
/// ([`crate::material::Material`] applies them). `None` = not given.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MaterialDef {
    /// `newmtl` name.
    pub name: String,
    /// MTL file the material comes from.
    pub file: String,
    /// 1-based line of its `newmtl`.
    pub line: u32,
    /// `Ka` ambient colour (linear RGB, 0..1).
    pub ka: Option<[f32; 3]>,
    /// `Kd` diffuse colour.
    pub kd: Option<[f32; 3]>,
    /// `Ks` specular colour.
    pub ks: Option<[f32; 3]>,
    /// `Ke` emissive colour.
    pub ke: Option<[f32; 3]>,
    /// `Ns` specular exponent.
    pub ns: Option<f32>,
    /// `d` opacity (or 1 − `Tr`).
    pub d: Option<f32>,
    /// `Ni` index of refraction.
    pub ni: Option<f32>,
    /// `illum` model 0–10.
    pub illum: Option<i32>,
    /// `map_Ka`.
    pub map_ka: Option<TextureRef>,
    /// `map_Kd`.
    pub map_kd: Option<TextureRef>,
    /// `map_Ks`.
    pub map_ks: Option<TextureRef>,
    /// `map_Ke`.
    pub map_ke: Option<TextureRef>,
    /// `map_d`.
    pub map_d: Option<TextureRef>,
    /// `map_bump`, `bump` or `norm`: a tangent-space normal map.
    pub map_bump: Option<TextureRef>,
    /// `map_height` or `disp`: a height map (parallax occlusion mapping).
    pub map_height: Option<TextureRef>,
    /// Stellarium `bAlphatest`.
    pub alpha_test: Option<bool>,
    /// Stellarium `bBackface`: draw back faces (no culling).
    pub backface: Option<bool>,
    /// Stellarium `fAlphaThreshold`.
    pub alpha_threshold: Option<f32>,
    /// Stellarium `vis_fadeIn`: JD (UT) of first visibility and of full visibility.
    pub vis_fade_in: Option<[f64; 2]>,
    /// Stellarium `vis_fadeOut`: JD (UT) of the end of full visibility and of last visibility.
    pub vis_fade_out: Option<[f64; 2]>,
}

/// Keys that are valid MTL (or common extensions) but do nothing here; read silently.
const IGNORED: &[&str] = &[
    "tf",
    "sharpness",
    "map_ns",
    "decal",
    "refl",
    "pr",
    "pm",
    "ps",
    "pc",
    "pcr",
    "aniso",
    "anisor",
    "map_pr",
    "map_pm",
    "map_ps",
    "map_rma",
    "map_orm",
    "map_aat",
    "map_tr",
];

/// Parses an MTL file's bytes. Problems are warnings naming the line; nothing is fatal.
pub fn parse_mtl(file: &str, bytes: &[u8], warnings: &mut Warnings) -> Vec<MaterialDef> {
    if let Some(kind) = crate::text::utf16_kind(bytes) {
        let msg = format!("{}; its materials are not read", crate::text::utf16_message(kind));
        warnings.push(Diagnostic::warning(file, None, None, msg));
        return Vec::new();
    }
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let text = String::from_utf8_lossy(bytes);
    let mut out: Vec<MaterialDef> = Vec::new();
    let mut warned_before = false;
    let mut warned_unknown: Vec<String> = Vec::new();
    for (ln, line) in crate::text::logical_lines(&text) {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let (key, rest) = match t.find(|c: char| c.is_whitespace()) {
            Some(i) => (&t[..i], t[i..].trim()),
            None => (t, ""),
        };
        let lkey = key.to_ascii_lowercase();
        let warn = |w: &mut Warnings, col: usize, msg: String| {
            w.push(Diagnostic::warning(file, Some(ln), Some(col as u32), msg));
        };
        let value_col = line.len() - line.trim_start().len() + key.len() + 2;
        if lkey == "newmtl" {
            out.push(MaterialDef { name: rest.to_string(), file: file.to_string(), line: ln, ..Default::default() });
            continue;
        }
        let Some(m) = out.last_mut() else {
            if !warned_before {
                warned_before = true;
                warn(warnings, 1, format!("`{}` before any `newmtl`; ignored (and any more such lines)", quote(key)));
            }
            continue;
        };
        match lkey.as_str() {
            "ka" | "kd" | "ks" | "ke" => match color(rest) {
                Ok(c) => {
                    let slot = match lkey.as_str() {
                        "ka" => &mut m.ka,
                        "kd" => &mut m.kd,
                        "ks" => &mut m.ks,
                        _ => &mut m.ke,
                    };
                    *slot = Some(c);
                }
                Err(msg) => warn(warnings, value_col, format!("{key}: {msg}; ignored")),
            },
            "ns" | "ni" | "d" | "tr" | "falphathreshold" => match parse_f64_str(rest) {
                Ok(v) => {
                    let v = v as f32;
                    match lkey.as_str() {
                        "ns" => m.ns = Some(v),
                        "ni" => m.ni = Some(v),
                        "d" => m.d = Some(v.clamp(0.0, 1.0)),
                        "tr" => {
                            if m.d.is_none() {
                                m.d = Some((1.0 - v).clamp(0.0, 1.0));
                            }
                        }
                        _ => m.alpha_threshold = Some(v),
                    }
                }
                Err(e) => {
                    // "d -halo 0.5" is valid MTL: take the last number.
                    let last = rest.split_whitespace().last().unwrap_or("");
                    match (lkey.as_str(), parse_f64_str(last)) {
                        ("d", Ok(v)) => m.d = Some((v as f32).clamp(0.0, 1.0)),
                        _ => warn(warnings, value_col, format!("{key}: {}; ignored", e.describe(rest.as_bytes()))),
                    }
                }
            },
            "illum" => match rest.parse::<i32>() {
                Ok(v) if (0..=10).contains(&v) => m.illum = Some(v),
                _ => warn(warnings, value_col, format!("illum: `{}` is not a model number 0–10; ignored", quote(rest))),
            },
            "balphatest" | "bbackface" => match boolean(rest) {
                Some(b) => {
                    if lkey == "balphatest" {
                        m.alpha_test = Some(b)
                    } else {
                        m.backface = Some(b)
                    }
                }
                None => warn(
                    warnings,
                    value_col,
                    format!("{}: `{}` is not 0/1/true/false; ignored", quote(key), quote(rest)),
                ),
            },
            "vis_fadein" | "vis_fadeout" => {
                let nums: Vec<Result<f64, _>> = rest
                    .split(|c: char| c == ',' || c.is_whitespace())
                    .filter(|s| !s.is_empty())
                    .map(parse_f64_str)
                    .collect();
                match nums.as_slice() {
                    [Ok(a), Ok(b)] if a <= b => {
                        if lkey == "vis_fadein" {
                            m.vis_fade_in = Some([*a, *b])
                        } else {
                            m.vis_fade_out = Some([*a, *b])
                        }
                    }
                    _ => warn(
                        warnings,
                        value_col,
                        format!("{}: `{}` is not two Julian dates in order; ignored", quote(key), quote(rest)),
                    ),
                }
            }
            "map_ka" | "map_kd" | "map_ks" | "map_ke" | "map_d" | "map_bump" | "bump" | "norm" | "map_norm"
            | "map_height" | "disp" | "map_disp" => {
                let tex = texture(rest, ln, value_col, file, warnings);
                let Some(tex) = tex else {
                    warn(warnings, value_col, format!("{key} without a file name; ignored"));
                    continue;
                };
                let slot = match lkey.as_str() {
                    "map_ka" => &mut m.map_ka,
                    "map_kd" => &mut m.map_kd,
                    "map_ks" => &mut m.map_ks,
                    "map_ke" => &mut m.map_ke,
                    "map_d" => &mut m.map_d,
                    "map_height" | "disp" | "map_disp" => &mut m.map_height,
                    _ => &mut m.map_bump,
                };
                *slot = Some(tex);
            }
            k if IGNORED.contains(&k) => {}
            _ => {
                if !warned_unknown.contains(&lkey) {
                    warned_unknown.push(lkey.clone());
                    warn(warnings, 1, format!("unknown material statement `{}`; ignored", quote(key)));
                }
            }
        }
    }
    out
}

fn boolean(s: &str) -> Option<bool> {
    match s.trim().to_ascii_lowercase().as_str() {
        "1" | "true" | "on" | "yes" => Some(true),
        "0" | "false" | "off" | "no" => Some(false),
        _ => None,
    }
}

/// `r g b` or one grey value, in [0, 1] (values above 1 are kept: HDR emission).
fn color(rest: &str) -> Result<[f32; 3], String> {
    let parts: Vec<&str> = rest.split_whitespace().collect();
    if parts.first().is_some_and(|p| *p == "spectral" || *p == "xyz") {
        return Err(format!("`{}` colours are not supported", quote(parts[0])));
    }
    let vals: Result<Vec<f64>, _> = parts.iter().map(|p| parse_f64_str(p)).collect();
    match vals {
        Ok(v) if v.len() == 3 => Ok([v[0] as f32, v[1] as f32, v[2] as f32]),
        Ok(v) if v.len() == 1 => Ok([v[0] as f32; 3]),
        Ok(v) => Err(format!("expected 1 or 3 numbers, got {}", v.len())),
        Err(e) => {
            let bad = parts.iter().find(|p| parse_f64_str(p).is_err()).copied().unwrap_or("");
            Err(e.describe(bad.as_bytes()))
        }
    }
}

/// Parses `[options] file name with spaces`.
fn texture(rest: &str, ln: u32, col0: usize, file: &str, warnings: &mut Warnings) -> Option<TextureRef> {
    let mut o = TextureOptions { scale: [1.0; 3], ..Default::default() };
    let mut s = rest;
    loop {
        s = s.trim_start();
        if !s.starts_with('-') {
            break;
        }
        let (opt, after) = split_word(s);
        let lopt = opt.to_ascii_lowercase();
        let col = col0 + (rest.len() - s.len());
        let take_word = |s: &mut &str| -> Option<String> {
            let (w, a) = split_word(s.trim_start());
            if w.is_empty() {
                None
            } else {
                *s = a;
                Some(w.to_string())
            }
        };
        let mut after = after;
        let bad = |warnings: &mut Warnings, what: &str| {
            warnings.push(Diagnostic::warning(
                file,
                Some(ln),
                Some(col as u32),
                format!("texture option `{}`: {what}", quote(opt)),
            ));
        };
        match lopt.as_str() {
            "-blendu" | "-blendv" | "-cc" | "-clamp" => {
                let v = take_word(&mut after).and_then(|w| boolean(&w));
                match v {
                    Some(b) => match lopt.as_str() {
                        "-blendu" => o.blend_u = Some(b),
                        "-blendv" => o.blend_v = Some(b),
                        "-cc" => o.color_correction = Some(b),
                        _ => o.clamp = Some(b),
                    },
                    None => bad(warnings, "expects on or off"),
                }
            }
            "-bm" | "-boost" | "-texres" => match take_word(&mut after).map(|w| parse_f64_str(&w)) {
                Some(Ok(v)) => match lopt.as_str() {
                    "-bm" => o.bump_multiplier = Some(v as f32),
                    "-boost" => o.boost = Some(v as f32),
                    _ => o.texres = Some(v.max(0.0) as u32),
                },
                _ => bad(warnings, "expects a number"),
            },
            "-mm" => {
                let a = take_word(&mut after).map(|w| parse_f64_str(&w));
                let b = take_word(&mut after).map(|w| parse_f64_str(&w));
                match (a, b) {
                    (Some(Ok(a)), Some(Ok(b))) => o.mm = Some([a as f32, b as f32]),
                    _ => bad(warnings, "expects two numbers"),
                }
            }
            "-o" | "-s" | "-t" => {
                let mut v = if lopt == "-s" { [1.0f32; 3] } else { [0.0f32; 3] };
                let mut n = 0;
                while n < 3 {
                    let (w, a) = split_word(after.trim_start());
                    match parse_f64_str(w) {
                        Ok(x) if !w.is_empty() => {
                            v[n] = x as f32;
                            n += 1;
                            after = a;
                        }
                        _ => break,
                    }
                }
                if n == 0 {
                    bad(warnings, "expects 1 to 3 numbers");
                }
                match lopt.as_str() {
                    "-o" => o.offset = v,
                    "-s" => o.scale = v,
                    _ => o.turbulence = v,
                }
            }
            "-imfchan" => match take_word(&mut after) {
                Some(w) if w.len() == 1 && "rgbmlz".contains(w.as_str()) => o.imfchan = w.chars().next(),
                _ => bad(warnings, "expects one of r g b m l z"),
            },
            "-type" => match take_word(&mut after) {
                Some(w) => o.map_type = Some(w),
                None => bad(warnings, "expects a type"),
            },
            _ => bad(warnings, "unknown; skipped"),
        }
        s = after;
    }
    let name = s.trim();
    if name.is_empty() {
        return None;
    }
    Some(TextureRef { path: crate::source::normalize_rel(name), options: o, line: ln })
}

fn split_word(s: &str) -> (&str, &str) {
    match s.find(char::is_whitespace) {
        Some(i) => (&s[..i], &s[i..]),
        None => (s, ""),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_values_options_and_extensions() {
        let text = "# x\r\nnewmtl Stone wall\r\nKa 0.1 0.2 0.3\r\nKd 0.5\r\nTr 0.25\r\nillum 2\r\n\
map_Kd -s 2 2 1 -o 0.5 -clamp on textures\\My Stone.JPG\r\nbump -bm 0.8 normal map.png\r\n\
disp -mm 0 1 height.png\r\nbAlphatest 1\r\nbBackface true\r\nfAlphaThreshold 0.3\r\nvis_fadeIn 2451545.0 2451546.0\r\n";
        let mut w = Warnings::default();
        let m = parse_mtl("a.mtl", text.as_bytes(), &mut w);
        assert!(w.is_empty(), "{:?}", w.to_strings());
        assert_eq!(m.len(), 1);
        let m = &m[0];
        assert_eq!(m.name, "Stone wall");
        assert_eq!(m.ka, Some([0.1, 0.2, 0.3]));
        assert_eq!(m.kd, Some([0.5; 3]));
        assert_eq!(m.d, Some(0.75));
        assert_eq!(m.illum, Some(2));
        let kd = m.map_kd.as_ref().expect("map_Kd");
        assert_eq!(kd.path, "textures/My Stone.JPG");
        assert_eq!(kd.options.scale, [2.0, 2.0, 1.0]);
        assert_eq!(kd.options.offset, [0.5, 0.0, 0.0]);
        assert_eq!(kd.options.clamp, Some(true));
        let b = m.map_bump.as_ref().expect("bump");
        assert_eq!(b.path, "normal map.png");
        assert_eq!(b.options.bump_multiplier, Some(0.8));
        assert_eq!(m.map_height.as_ref().map(|t| t.options.mm), Some(Some([0.0, 1.0])));
        assert_eq!(m.alpha_test, Some(true));
        assert_eq!(m.backface, Some(true));
        assert_eq!(m.alpha_threshold, Some(0.3));
        assert_eq!(m.vis_fade_in, Some([2451545.0, 2451546.0]));
    }

    #[test]
    fn problems_are_warnings_with_places() {
        let text = "Kd 1 1 1\nnewmtl a\nKd 1 x 1\nNs nan\nmap_Kd\nfoo 1\nfoo 2\nmap_Kd -zz t.png\n";
        let mut w = Warnings::default();
        let m = parse_mtl("b.mtl", text.as_bytes(), &mut w);
        assert_eq!(m.len(), 1);
        assert_eq!(m[0].map_kd.as_ref().map(|t| t.path.as_str()), Some("t.png"));
        let s = w.to_strings();
        assert_eq!(s.len(), 6, "{s:?}");
        assert!(s[0].starts_with("b.mtl:1:1: `Kd` before any `newmtl`"), "{}", s[0]);
        assert!(s[1].starts_with("b.mtl:3:4: Kd: `x` is not a number"), "{}", s[1]);
        assert!(s[2].contains("b.mtl:4:4: Ns: `nan` is not a finite number"), "{}", s[2]);
        assert!(s[3].contains("map_Kd without a file name"), "{}", s[3]);
        assert!(s[4].contains("unknown material statement `foo`"), "{}", s[4]);
        assert!(s[5].contains("texture option `-zz`: unknown"), "{}", s[5]);
    }
}
