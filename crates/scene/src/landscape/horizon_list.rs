//! Stellarium's `polygonal_horizon_list`: a text file of (azimuth, altitude) points and the
//! horizon line it defines.
//!
//! Behaviour follows `Landscape::createPolygonalHorizon` in Stellarium's
//! `src/core/modules/Landscape.cpp` (read in its Qt 5 form, commit 00dbe8f, and its Qt 6 form of
//! Stellarium 24; GPL, this is our own code):
//! - one point a line, the first two white-space separated fields; lines that are empty, white
//!   space only or start with `#` are skipped. We also accept `;` comments, comments after the
//!   numbers (`10 2.5 # Jura`), and commas as separators (CSV), which Stellarium does not.
//! - the six modes `azDeg_altDeg` (default), `azDeg_zdDeg`, `azRad_altRad`, `azRad_zdRad`,
//!   `azGrad_altGrad`, `azGrad_zdGrad`; `polygonal_angle_rotatez` (degrees) is added to every
//!   azimuth: Stellarium converts a listed azimuth `a` to its internal azimuth `180° − rot − a`,
//!   i.e. the true azimuth `a + rot`.
//! - the points are **not sorted**: Stellarium joins them in file order into one closed
//!   spherical polygon (great-circle edges, the last point joined to the first) and fills the
//!   complement of the part around the zenith as ground. Consecutive duplicate points are
//!   dropped. Where the list steps back in azimuth (Geneva's `220 1.5` before `218 1`), the
//!   edges fold over each other; `getOpacity` then reports ground up to the highest edge above
//!   that azimuth (with a sliver of sky between the folds, an artefact). The horizon line here is
//!   that upper envelope: at each azimuth the highest altitude of any edge that spans it.
//! - `polygonal_horizon_inverted` made Stellarium (0.19–0.22) build the same ground region the
//!   other way round (reversed contour, complement taken twice): a workaround for lists below
//!   0° in its polygon code, not a different horizon. Stellarium 24 (Qt 6) no longer reads the
//!   key and inverts by itself when the ground would contain the zenith. The line is the same.
//! - Stellarium's mode table lists `azGrad_zdGrad` twice and not `azGrad_altGrad`, so
//!   Stellarium itself refuses `azGrad_altGrad` ("invalid polygonal_horizon_list_mode"); this
//!   reader takes it as documented (gon azimuth and altitude).
//!
//! Where Stellarium silently reads text as 0 (`QString::toFloat`), this reader refuses the file
//! with the place and the value: nothing half-loaded.

use crate::diag::{quote, Error, Result};
use crate::horizon_line::HorizonLine;
use crate::number::parse_f64_str;

/// The unit and quantity of the two columns of a horizon list (`polygonal_horizon_list_mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ListMode {
    /// Azimuth and altitude in degrees (Stellarium's default).
    AzDegAltDeg,
    /// Azimuth in degrees, zenith distance in degrees.
    AzDegZdDeg,
    /// Azimuth and altitude in radians.
    AzRadAltRad,
    /// Azimuth in radians, zenith distance in radians.
    AzRadZdRad,
    /// Azimuth and altitude in gon (grad, 400 to the circle).
    AzGradAltGrad,
    /// Azimuth in gon, zenith distance in gon.
    AzGradZdGrad,
}

impl ListMode {
    /// The mode named as in landscape.ini (case-sensitive, as Stellarium compares it).
    pub fn parse(name: &str) -> Option<ListMode> {
        Some(match name {
            "azDeg_altDeg" => ListMode::AzDegAltDeg,
            "azDeg_zdDeg" => ListMode::AzDegZdDeg,
            "azRad_altRad" => ListMode::AzRadAltRad,
            "azRad_zdRad" => ListMode::AzRadZdRad,
            "azGrad_altGrad" => ListMode::AzGradAltGrad,
            "azGrad_zdGrad" => ListMode::AzGradZdGrad,
            _ => return None,
        })
    }

    /// Converts one listed pair to (true azimuth, altitude) in degrees, before the rotation.
    pub fn to_az_alt_deg(self, a: f64, b: f64) -> (f64, f64) {
        let (deg_per_unit, zd) = match self {
            ListMode::AzDegAltDeg => (1.0, false),
            ListMode::AzDegZdDeg => (1.0, true),
            ListMode::AzRadAltRad => (180.0 / std::f64::consts::PI, false),
            ListMode::AzRadZdRad => (180.0 / std::f64::consts::PI, true),
            ListMode::AzGradAltGrad => (0.9, false),
            ListMode::AzGradZdGrad => (0.9, true),
        };
        let az = a * deg_per_unit;
        let alt = if zd { 90.0 - b * deg_per_unit } else { b * deg_per_unit };
        (az, alt)
    }
}

/// One point of a horizon list: true azimuth and apparent altitude, degrees (rotation applied),
/// with the 1-based line it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HorizonPoint {
    /// True azimuth, degrees, in [0, 360).
    pub azimuth_deg: f64,
    /// Altitude, degrees, in [−90, 90].
    pub altitude_deg: f64,
    /// Line of the list file.
    pub line: u32,
}

/// Parses the text of a horizon list (`file` names it in messages) in `mode`, adding
/// `rotate_deg` (Stellarium's `polygonal_angle_rotatez`) to every azimuth. Errors name
/// `file:line:col` and the offending field; a list without any point, or one whose edges wind
/// round more than [`MAX_TURNS`] times, is an error.
pub fn parse_list(file: &str, text: &str, mode: ListMode, rotate_deg: f64) -> Result<Vec<HorizonPoint>> {
    let mut points: Vec<HorizonPoint> = Vec::new();
    for (idx, raw) in text.split('\n').enumerate() {
        let line_no = (idx + 1) as u32;
        let raw = raw.strip_suffix('\r').unwrap_or(raw);
        let body = match raw.find(['#', ';']) {
            Some(i) => &raw[..i],
            None => raw,
        };
        let mut fields = Vec::with_capacity(2);
        let mut start = None;
        for (i, c) in body.char_indices().chain(std::iter::once((body.len(), ' '))) {
            let sep = c.is_whitespace() || c == ',';
            match (sep, start) {
                (false, None) => start = Some(i),
                (true, Some(s)) => {
                    fields.push((s, &body[s..i]));
                    start = None;
                }
                _ => {}
            }
        }
        if fields.is_empty() {
            continue;
        }
        if fields.len() < 2 {
            return Err(Error::at(
                file,
                Some(line_no),
                Some(fields[0].0 as u32 + 1),
                format!("`{}` is one value; a horizon point is `azimuth altitude`", quote(raw.trim())),
            ));
        }
        let mut v = [0.0f64; 2];
        for (k, (col, tok)) in fields.iter().take(2).enumerate() {
            v[k] = parse_f64_str(tok).map_err(|e| {
                Error::at(
                    file,
                    Some(line_no),
                    Some(*col as u32 + 1),
                    format!("{} in a horizon list", e.describe(tok.as_bytes())),
                )
            })?;
        }
        let (az, alt) = mode.to_az_alt_deg(v[0], v[1]);
        if !(-90.0..=90.0).contains(&alt) {
            return Err(Error::at(
                file,
                Some(line_no),
                Some(fields[1].0 as u32 + 1),
                format!("altitude {alt}° (from `{}`) is outside −90°…90°", quote(fields[1].1)),
            ));
        }
        let p = HorizonPoint { azimuth_deg: (az + rotate_deg).rem_euclid(360.0), altitude_deg: alt, line: line_no };
        // Stellarium drops a point equal to the one before it.
        if points.last().is_some_and(|q| q.azimuth_deg == p.azimuth_deg && q.altitude_deg == p.altitude_deg) {
            continue;
        }
        points.push(p);
    }
    if points.is_empty() {
        return Err(Error::at(file, None, None, "the horizon list has no points"));
    }
    // The work of the horizon line grows with the azimuth the edges span: a real list goes
    // round once (with a few folds); one that winds round and round is not a horizon.
    let turns: f64 = (0..points.len())
        .map(|i| {
            let d = (points[(i + 1) % points.len()].azimuth_deg - points[i].azimuth_deg).rem_euclid(360.0);
            d.min(360.0 - d)
        })
        .sum::<f64>()
        / 360.0;
    if turns > MAX_TURNS {
        return Err(Error::at(
            file,
            None,
            None,
            format!("the horizon list's edges span {turns:.0} turns of azimuth (at most {MAX_TURNS:.0}): not a horizon line"),
        ));
    }
    Ok(points)
}

/// The most turns of azimuth the edges of a horizon list may span together (see [`parse_list`]).
pub const MAX_TURNS: f64 = 100.0;

/// The largest horizon list file read, bytes (64 MiB: a point every 0.0001° is 40 MB).
pub const MAX_LIST_BYTES: u64 = 64 << 20;

/// A unit vector in the east-north-up frame for (true azimuth, altitude) in radians.
fn enu(az: f64, alt: f64) -> [f64; 3] {
    [alt.cos() * az.sin(), alt.cos() * az.cos(), alt.sin()]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// The horizon line of a point list, `n` samples (sample `k` at `k·360°/n`): the closed polygon
/// of the points in file order with great-circle edges (as Stellarium's spherical polygon draws
/// it), each edge spanning the shorter way round in azimuth; at each sample the highest altitude
/// of the edges that span it (see the module documentation). Samples no edge spans (a list that
/// does not go round) are interpolated linearly between their spanned neighbours; the second
/// value counts them. Distances are `None`.
pub fn horizon_from_points(points: &[HorizonPoint], n: usize) -> (HorizonLine, usize) {
    let n = n.max(1);
    let step = 360.0 / n as f64;
    let mut alt = vec![f64::NEG_INFINITY; n];
    if points.len() == 1 {
        return (HorizonLine::flat(n, points[0].altitude_deg), 0);
    }
    let m = points.len();
    for i in 0..m {
        let p = points[i];
        let q = points[(i + 1) % m];
        let mut d = (q.azimuth_deg - p.azimuth_deg).rem_euclid(360.0);
        if d > 180.0 {
            d -= 360.0;
        }
        let (a0, a1, h0, h1) = if d >= 0.0 {
            (p.azimuth_deg, p.azimuth_deg + d, p.altitude_deg, q.altitude_deg)
        } else {
            (q.azimuth_deg, q.azimuth_deg - d, q.altitude_deg, p.altitude_deg)
        };
        // Samples with a0 <= k·step <= a1 (azimuths unwrapped past 360°).
        let k0 = (a0 / step).ceil() as i64;
        let k1 = (a1 / step).floor() as i64;
        if a1 - a0 < 1e-12 {
            // A vertical edge (a repeated azimuth): the higher end counts at that azimuth.
            let k = (a0 / step).round() as i64;
            if ((k as f64) * step - a0).abs() < 1e-9 {
                let kk = k.rem_euclid(n as i64) as usize;
                alt[kk] = alt[kk].max(h0.max(h1));
            }
            continue;
        }
        let (u, v) = (enu(a0.to_radians(), h0.to_radians()), enu(a1.to_radians(), h1.to_radians()));
        let nrm = cross(u, v);
        for k in k0..=k1 {
            let az = k as f64 * step;
            let kk = k.rem_euclid(n as i64) as usize;
            let h = if (az - a0).abs() < 1e-9 {
                h0
            } else if (az - a1).abs() < 1e-9 {
                h1
            } else {
                // On the great circle through u and v: n · (cos h sin A, cos h cos A, sin h) = 0.
                let horiz = nrm[0] * az.to_radians().sin() + nrm[1] * az.to_radians().cos();
                if nrm[2].abs() < 1e-15 {
                    h0 + (h1 - h0) * (az - a0) / (a1 - a0)
                } else {
                    (-horiz / nrm[2]).atan().to_degrees()
                }
            };
            alt[kk] = alt[kk].max(h);
        }
    }
    let filled = fill_gaps(&mut alt);
    (HorizonLine { altitude_deg: alt, distance_m: vec![None; n] }, filled)
}

/// Replaces non-finite samples by linear interpolation (round the circle) between the nearest
/// finite ones; returns how many were replaced (all 0° if none is finite).
pub(crate) fn fill_gaps(alt: &mut [f64]) -> usize {
    let n = alt.len();
    let known: Vec<usize> = (0..n).filter(|&k| alt[k].is_finite()).collect();
    if known.is_empty() {
        alt.iter_mut().for_each(|a| *a = 0.0);
        return n;
    }
    let mut filled = 0;
    for (j, &k) in known.iter().enumerate() {
        let next = known[(j + 1) % known.len()];
        let gap = (next + n - k) % n;
        let gap = if gap == 0 { n } else { gap };
        for s in 1..gap {
            let t = s as f64 / gap as f64;
            alt[(k + s) % n] = alt[k] + (alt[next] - alt[k]) * t;
            filled += 1;
        }
    }
    filled
}

/// The text of a horizon list in `azDeg_altDeg` for `line`: a comment header, then one
/// `azimuth altitude` pair a line (degrees, 0.001° precision), azimuths increasing from 0°.
pub fn write_list(line: &HorizonLine, header: &str) -> String {
    let mut s = String::new();
    for h in header.lines() {
        s.push_str("# ");
        s.push_str(h);
        s.push('\n');
    }
    s.push_str("# azimuth_deg altitude_deg (true azimuth from north through east; apparent altitude)\n");
    for k in 0..line.len() {
        s.push_str(&format!("{:.3} {:.3}\n", line.azimuth_deg(k), line.altitude_deg[k]));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_and_rotation() {
        let p = parse_list("h.txt", "100 10\n", ListMode::AzGradZdGrad, 5.0).expect("parses");
        assert!((p[0].azimuth_deg - 95.0).abs() < 1e-12 && (p[0].altitude_deg - 81.0).abs() < 1e-12);
        let p = parse_list("h.txt", "3.14159265358979 0.5\n", ListMode::AzRadAltRad, 0.0).expect("parses");
        assert!((p[0].azimuth_deg - 180.0).abs() < 1e-9);
        let p = parse_list("h.txt", "350 80\n", ListMode::AzDegZdDeg, 20.0).expect("parses");
        assert!((p[0].azimuth_deg - 10.0).abs() < 1e-9 && (p[0].altitude_deg - 10.0).abs() < 1e-12);
        let p = parse_list("h.txt", "-10 2\n-370 3\n", ListMode::AzDegAltDeg, -5.0).expect("parses");
        assert!((p[0].azimuth_deg - 345.0).abs() < 1e-9 && (p[1].azimuth_deg - 345.0).abs() < 1e-9);
    }

    #[test]
    fn bad_lines_name_the_place() {
        let e = parse_list("h.txt", "# c\n0 1\n10 abc\n", ListMode::AzDegAltDeg, 0.0).unwrap_err().to_string();
        assert_eq!(e, "h.txt:3:4: `abc` is not a number in a horizon list");
        let e = parse_list("h.txt", "0 1\n  42\n", ListMode::AzDegAltDeg, 0.0).unwrap_err().to_string();
        assert!(e.starts_with("h.txt:2:3: `42` is one value"), "{e}");
        let e = parse_list("h.txt", "0 95\n", ListMode::AzDegAltDeg, 0.0).unwrap_err().to_string();
        assert!(e.starts_with("h.txt:1:3: altitude 95°"), "{e}");
        let e = parse_list("h.txt", "# only comments\n\n", ListMode::AzDegAltDeg, 0.0).unwrap_err().to_string();
        assert_eq!(e, "h.txt: the horizon list has no points");
        // 0, 179, 0, 179, …: each edge spans 179°; 300 of them wind round 149 times.
        let zigzag: String = (0..300).map(|i| format!("{} 1\n", if i % 2 == 0 { 0 } else { 179 })).collect();
        let e = parse_list("h.txt", &zigzag, ListMode::AzDegAltDeg, 0.0).unwrap_err().to_string();
        assert!(e.starts_with("h.txt: the horizon list's edges span 149 turns"), "{e}");
        // A real list with folds is far below the limit.
        assert!(parse_list("h.txt", "0 1\n120 2\n100 3\n240 1\n", ListMode::AzDegAltDeg, 0.0).is_ok());
    }

    #[test]
    fn csv_comments_and_wrap() {
        let p =
            parse_list("h.txt", "; x\r\n0,1 ; a\r\n90, 2,extra\r\n\r\n370 3 # wraps\r\n", ListMode::AzDegAltDeg, 0.0)
                .expect("parses");
        let v: Vec<(f64, f64, u32)> = p.iter().map(|p| (p.azimuth_deg, p.altitude_deg, p.line)).collect();
        assert_eq!(v, vec![(0.0, 1.0, 2), (90.0, 2.0, 3), (10.0, 3.0, 5)]);
    }

    #[test]
    fn envelope_of_a_fold_and_gaps() {
        // 211 1.5, 220 1.5, 218 1, 231 1 (Geneva): at 219° the fold's top edge (1.5°) wins.
        let pts = |v: &[(f64, f64)]| -> Vec<HorizonPoint> {
            v.iter().map(|&(a, h)| HorizonPoint { azimuth_deg: a, altitude_deg: h, line: 0 }).collect()
        };
        let (line, filled) = horizon_from_points(
            &pts(&[(0.0, 0.0), (120.0, 0.0), (211.0, 1.5), (220.0, 1.5), (218.0, 1.0), (231.0, 1.0), (300.0, 0.0)]),
            360,
        );
        assert_eq!(filled, 0);
        assert!((line.altitude_deg[219] - 1.5).abs() < 0.01, "{}", line.altitude_deg[219]);
        assert!((line.altitude_deg[225] - 1.0).abs() < 0.01);
        // A list covering only 0…90°: the closing edge goes back; 91…359 interpolated.
        let (line, filled) = horizon_from_points(&pts(&[(0.0, 2.0), (90.0, 2.0)]), 4);
        assert_eq!(filled, 2);
        assert!(line.altitude_deg.iter().all(|&a| a >= 2.0 - 1e-9));
    }
}
