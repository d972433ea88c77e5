//! The horizon panorama: azimuth 0–360° left to right, altitude up, the model's silhouette
//! filled, a grid every 10° of azimuth (labelled every 30°) and every 5° or 10° of altitude
//! (labelled), the diurnal arcs of the Sun at the equinoxes and solstices and of the Moon at
//! the standstill extremes, and a marker where each rises and sets over the model's horizon.
//! A legend in the top left corner names each colour. Labels use a built-in 3×5 pixel font
//! (digits, capitals, `-`, `/`, `+`).

use crate::error::AnalysisError;
use crate::horizon::{HorizonProfile, RiseSetPoints};
use image::{Rgba, RgbaImage};

/// 3×5 glyphs of 0–9 and '-', rows top to bottom, 3 bits each (MSB left).
const GLYPHS: [[u8; 5]; 11] = [
    [7, 5, 5, 5, 7],
    [2, 6, 2, 2, 7],
    [7, 1, 7, 4, 7],
    [7, 1, 7, 1, 7],
    [5, 5, 7, 1, 1],
    [7, 4, 7, 1, 7],
    [7, 4, 7, 5, 7],
    [7, 1, 1, 1, 1],
    [7, 5, 7, 5, 7],
    [7, 5, 7, 1, 7],
    [0, 0, 7, 0, 0],
];

/// 3×5 glyphs of A–Z, as [`GLYPHS`].
const LETTERS: [[u8; 5]; 26] = [
    [2, 5, 7, 5, 5],
    [6, 5, 6, 5, 6],
    [3, 4, 4, 4, 3],
    [6, 5, 5, 5, 6],
    [7, 4, 6, 4, 7],
    [7, 4, 6, 4, 4],
    [3, 4, 5, 5, 3],
    [5, 5, 7, 5, 5],
    [7, 2, 2, 2, 7],
    [1, 1, 1, 5, 2],
    [5, 5, 6, 5, 5],
    [4, 4, 4, 4, 7],
    [5, 7, 7, 5, 5],
    [6, 5, 5, 5, 5],
    [2, 5, 5, 5, 2],
    [6, 5, 6, 4, 4],
    [2, 5, 5, 6, 3],
    [6, 5, 6, 5, 5],
    [3, 4, 2, 1, 6],
    [7, 2, 2, 2, 2],
    [5, 5, 5, 5, 7],
    [5, 5, 5, 5, 2],
    [5, 5, 7, 7, 5],
    [5, 5, 2, 5, 5],
    [5, 5, 2, 2, 2],
    [7, 1, 2, 4, 7],
];

/// The glyph of `ch` (letters in either case), if the font has one; a space has none.
fn glyph(ch: char) -> Option<[u8; 5]> {
    match ch {
        '0'..='9' => Some(GLYPHS[ch as usize - '0' as usize]),
        '-' => Some(GLYPHS[10]),
        '/' => Some([1, 1, 2, 4, 4]),
        '+' => Some([0, 2, 7, 2, 0]),
        'a'..='z' => Some(LETTERS[ch as usize - 'a' as usize]),
        'A'..='Z' => Some(LETTERS[ch as usize - 'A' as usize]),
        _ => None,
    }
}

/// The legend's entries: (colour, what it shows, drawn as a line or as a dot).
const LEGEND: [([u8; 4], &str, bool); 8] = [
    ([230, 120, 0, 255], "SUN JUNE SOLSTICE", true),
    ([200, 30, 30, 255], "SUN DECEMBER SOLSTICE", true),
    ([240, 200, 0, 255], "SUN EQUINOXES", true),
    ([60, 60, 220, 255], "MOON MAJOR STANDSTILL", true),
    ([140, 60, 200, 255], "MOON MINOR STANDSTILL", true),
    ([235, 150, 20, 255], "SUN RISE/SET RANGE", false),
    ([120, 200, 255, 255], "MOON RISE/SET RANGE", false),
    ([70, 85, 60, 255], "MODEL HORIZON", false),
];

/// Colour of a path by its label.
fn colour(label: &str) -> [u8; 4] {
    match label {
        "june_solstice" => [230, 120, 0, 255],
        "december_solstice" => [200, 30, 30, 255],
        "march_equinox" | "september_equinox" => [240, 200, 0, 255],
        l if l.starts_with("major") => [60, 60, 220, 255],
        _ => [140, 60, 200, 255],
    }
}

struct Canvas {
    img: RgbaImage,
    lo: f64,
    hi: f64,
}

impl Canvas {
    fn x(&self, az: f64) -> f64 {
        az.rem_euclid(360.0) / 360.0 * self.img.width() as f64
    }
    fn y(&self, alt: f64) -> f64 {
        (self.hi - alt) / (self.hi - self.lo) * self.img.height() as f64
    }
    fn put(&mut self, x: i64, y: i64, c: [u8; 4]) {
        if x >= 0 && y >= 0 && (x as u32) < self.img.width() && (y as u32) < self.img.height() {
            self.img.put_pixel(x as u32, y as u32, Rgba(c));
        }
    }
    fn dot(&mut self, x: f64, y: f64, r: f64, c: [u8; 4]) {
        let ri = r.ceil() as i64;
        for dy in -ri..=ri {
            for dx in -ri..=ri {
                if (dx * dx + dy * dy) as f64 <= r * r {
                    self.put(x.round() as i64 + dx, y.round() as i64 + dy, c);
                }
            }
        }
    }
    fn line(&mut self, a: (f64, f64), b: (f64, f64), r: f64, c: [u8; 4]) {
        let n = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).clamp(1, 100_000);
        for k in 0..=n {
            let f = k as f64 / n as f64;
            self.dot(a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f, r, c);
        }
    }
    fn text(&mut self, x: i64, y: i64, s: &str, scale: i64, c: [u8; 4]) {
        for (k, ch) in s.chars().enumerate() {
            let Some(g) = glyph(ch) else { continue };
            for (row, bits) in g.iter().enumerate() {
                for col in 0..3 {
                    if bits & (4 >> col) != 0 {
                        for sy in 0..scale {
                            for sx in 0..scale {
                                self.put(x + (k as i64 * 4 + col) * scale + sx, y + row as i64 * scale + sy, c);
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Draws the panorama of `profile` with the paths of `points` into a `width` × `height` RGBA
/// image (at least 64 × 32; smaller sizes are raised to that). The altitude range runs from
/// −5° (lower if the profile dips further, down to −30°) to 5° above the profile's highest
/// point, at least 20°, at most 90°.
pub fn plot_horizon(profile: &HorizonProfile, points: &RiseSetPoints, width: u32, height: u32) -> RgbaImage {
    let (w, h) = (width.max(64), height.max(32));
    let min_prof = profile.altitude_deg.iter().flatten().fold(f64::INFINITY, |m, &a| m.min(a));
    let lo = (min_prof.min(-4.0) - 1.0).max(-30.0);
    let hi = (profile.max_altitude() + 5.0).clamp(20.0, 90.0);
    let mut c = Canvas { img: RgbaImage::new(w, h), lo, hi };
    // Sky and, below the astronomical horizon, a paler band.
    for y in 0..h {
        let alt = hi - (y as f64 + 0.5) / h as f64 * (hi - lo);
        let f = ((alt - lo) / (hi - lo)).clamp(0.0, 1.0);
        let sky = if alt >= 0.0 {
            [(190.0 - 90.0 * f) as u8, (215.0 - 70.0 * f) as u8, 245, 255]
        } else {
            [215, 220, 228, 255]
        };
        for x in 0..w {
            c.img.put_pixel(x, y, Rgba(sky));
        }
    }
    // Grid.
    let alt_step = if hi - lo > 40.0 { 10.0 } else { 5.0 };
    let mut a = (lo / alt_step).ceil() * alt_step;
    while a <= hi {
        let y = c.y(a);
        let col = if a == 0.0 { [90, 90, 110, 255] } else { [160, 170, 190, 255] };
        c.line((0.0, y), (w as f64, y), 0.0, col);
        a += alt_step;
    }
    for k in 0..36 {
        let x = c.x(k as f64 * 10.0);
        let col = if k % 9 == 0 { [90, 90, 110, 255] } else { [160, 170, 190, 255] };
        c.line((x, 0.0), (x, h as f64), 0.0, col);
    }
    // Silhouette.
    for x in 0..w {
        let az = (x as f64 + 0.5) / w as f64 * 360.0;
        let alt = profile.altitude_at(az);
        if alt <= -90.0 {
            continue;
        }
        let y0 = c.y(alt).max(0.0) as u32;
        for y in y0..h {
            c.img.put_pixel(x, y, Rgba([70, 85, 60, 255]));
        }
    }
    // The curves of the rising and setting points over the year: where on the horizon the Sun
    // (declination between the solstices) and the Moon (between the major standstills) can rise
    // and set, drawn along the silhouette (the Moon's a little above the Sun's).
    for (curve, col, lift) in
        [(&points.sun_curve, [235, 150, 20, 255], 0.0), (&points.moon_curve, [120, 200, 255, 255], 6.0)]
    {
        let pts: Vec<(f64, f64)> = curve
            .iter()
            .flat_map(|p| [p.rise_azimuth_deg, p.set_azimuth_deg])
            .flatten()
            .map(|az| (c.x(az), c.y(profile.effective_altitude_at(az)) - 3.0 - lift))
            .collect();
        for (x, y) in pts {
            c.dot(x, y, 2.0, col);
        }
    }
    // Diurnal arcs and the rise/set markers.
    for p in &points.paths {
        let col = colour(&p.label);
        for s in p.arc.windows(2) {
            if (s[1][0] - s[0][0]).abs() < 180.0 {
                c.line((c.x(s[0][0]), c.y(s[0][1])), (c.x(s[1][0]), c.y(s[1][1])), 1.0, col);
            }
        }
        for x in [p.rise, p.set].into_iter().flatten() {
            let (px, py) = (c.x(x.azimuth_deg), c.y(x.horizon_altitude_deg));
            c.dot(px, py, 4.5, [255, 255, 255, 255]);
            c.dot(px, py, 3.0, col);
        }
    }
    // Labels.
    let scale = if h >= 400 { 2 } else { 1 };
    for k in 0..12 {
        let az = k * 30;
        let x = c.x(az as f64) as i64 + 2;
        c.text(x, h as i64 - 6 * scale - 2, &az.to_string(), scale, [255, 255, 255, 255]);
    }
    let mut a = (lo / alt_step).ceil() * alt_step;
    while a <= hi {
        let y = c.y(a) as i64 - 6 * scale;
        if y < h as i64 - 14 * scale {
            c.text(2, y, &format!("{}", a as i64), scale, [20, 20, 40, 255]);
        }
        a += alt_step;
    }
    // Legend: a panel with a swatch and a name per colour.
    let (line_h, pad) = (7 * scale, 3 * scale);
    let width_px = (LEGEND.iter().map(|e| e.1.len()).max().unwrap_or(0) as i64 * 4 + 9) * scale + 2 * pad;
    let height_px = LEGEND.len() as i64 * line_h + 2 * pad;
    let (x0, y0) = (20 * scale, 2 * scale);
    if width_px + x0 < w as i64 && height_px + y0 < h as i64 {
        for y in y0..y0 + height_px {
            for x in x0..x0 + width_px {
                c.put(x, y, [250, 250, 252, 255]);
            }
        }
        for (k, (col, name, is_line)) in LEGEND.iter().enumerate() {
            let y = y0 + pad + k as i64 * line_h;
            let mid = (y + 2 * scale) as f64;
            if *is_line {
                c.line(((x0 + pad) as f64, mid), ((x0 + pad + 6 * scale) as f64, mid), 0.5 * scale as f64, *col);
            } else {
                c.dot((x0 + pad + 3 * scale) as f64, mid, 1.5 * scale as f64, *col);
            }
            c.text(x0 + pad + 9 * scale, y, name, scale, [20, 20, 40, 255]);
        }
    }
    c.img
}

/// [`plot_horizon`] encoded as PNG bytes (for `--plot FILE.png`).
pub fn plot_horizon_png(
    profile: &HorizonProfile,
    points: &RiseSetPoints,
    width: u32,
    height: u32,
) -> Result<Vec<u8>, AnalysisError> {
    let img = plot_horizon(profile, points, width, height);
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).map_err(|e| AnalysisError::Encode(e.to_string()))?;
    Ok(out.into_inner())
}
