//! Writing a horizon as a Stellarium polygonal landscape (`horizon --export-stellarium DIR`).
//!
//! Stellarium loads a polygonal landscape (`LandscapePolygonal::load`, `Landscape::loadCommon`)
//! when `[landscape]` has a non-empty `name` (without it: "No valid landscape definition"),
//! `type = polygonal`, and a `polygonal_horizon_list` file in the folder with at least one
//! `azimuth altitude` line. Everything else has defaults: `polygonal_horizon_list_mode`
//! azDeg_altDeg, `ground_color` 0,0,0, `minimal_brightness` −1 (unset), no `[location]`
//! (then the landscape does not move the observer). We write those keys and `[location]`
//! (latitude, longitude in decimal degrees, altitude in metres), and, as Stellarium's own
//! `zero` landscape does, `polygonal_angle_rotatez = 0.00001` because "a horizon with edges at
//! exactly 0 or 180 degrees azimuth causes bad effects" in its polygon code.
//!
//! Each file is written atomically: a temporary file in the same folder, flushed, then renamed.

use super::horizon_list::write_list;
use crate::diag::{Error, Result};
use crate::horizon_line::HorizonLine;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The name of the horizon list file written beside landscape.ini.
pub const HORIZON_FILE: &str = "horizon.txt";

/// What to write.
#[derive(Debug, Clone)]
pub struct ExportSpec<'a> {
    /// `[landscape] name` (line breaks become spaces; an empty name becomes `Horizon`).
    pub name: &'a str,
    /// `[landscape] author`.
    pub author: &'a str,
    /// `[landscape] description`.
    pub description: &'a str,
    /// The horizon (true azimuths, apparent altitudes, degrees).
    pub horizon: &'a HorizonLine,
    /// `ground_color`, display (sRGB) values 0…1 as landscape.ini holds them.
    pub ground_color: [f64; 3],
    /// `minimal_brightness`, 0…1.
    pub minimal_brightness: f64,
    /// `[location]`: latitude (degrees north), longitude (degrees east), altitude (metres).
    pub location: Option<(f64, f64, f64)>,
}

fn one_line(s: &str) -> String {
    s.replace(['\r', '\n'], " ").trim().to_string()
}

/// The text of the landscape.ini for `spec`.
pub fn landscape_ini_text(spec: &ExportSpec) -> String {
    let name = match one_line(spec.name) {
        n if n.is_empty() => "Horizon".to_string(),
        n => n,
    };
    let c = spec.ground_color.map(|v| v.clamp(0.0, 1.0));
    let mut s = String::new();
    s.push_str("[landscape]\n");
    s.push_str(&format!("name = {name}\n"));
    if !spec.author.trim().is_empty() {
        s.push_str(&format!("author = {}\n", one_line(spec.author)));
    }
    if !spec.description.trim().is_empty() {
        s.push_str(&format!("description = {}\n", one_line(spec.description)));
    }
    s.push_str("type = polygonal\n");
    s.push_str(&format!("polygonal_horizon_list = {HORIZON_FILE}\n"));
    s.push_str("polygonal_horizon_list_mode = azDeg_altDeg\n");
    s.push_str("; as Stellarium's own `zero` landscape: keeps polygon edges off exactly 0 and 180 degrees\n");
    s.push_str("polygonal_angle_rotatez = 0.00001\n");
    s.push_str(&format!("ground_color = {:.4},{:.4},{:.4}\n", c[0], c[1], c[2]));
    s.push_str(&format!("minimal_brightness = {:.4}\n", spec.minimal_brightness.clamp(0.0, 1.0)));
    if let Some((lat, lon, alt)) = spec.location {
        s.push_str("\n[location]\nplanet = Earth\n");
        s.push_str(&format!("latitude = {lat:.7}\nlongitude = {lon:.7}\naltitude = {alt:.1}\n"));
    }
    s
}

/// Writes `bytes` to `path` atomically (temporary file in the same folder, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |p: &Path| {
        let p = p.display().to_string();
        move |error| Error::Io { path: p, error }
    };
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let file_name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{file_name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp).map_err(io(&tmp))?;
        f.write_all(bytes).map_err(io(&tmp))?;
        f.sync_all().map_err(io(&tmp))?;
        std::fs::rename(&tmp, path).map_err(io(path))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Writes `dir/landscape.ini` and `dir/horizon.txt` (creating `dir`), each atomically; returns
/// the two paths. The horizon list has one `azimuth altitude` line per sample of the line.
pub fn export_polygonal(dir: &Path, spec: &ExportSpec) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|error| Error::Io { path: dir.display().to_string(), error })?;
    let list = dir.join(HORIZON_FILE);
    let header = format!("Horizon of {} written by scenery3d {}", one_line(spec.name), env!("CARGO_PKG_VERSION"));
    write_atomic(&list, write_list(spec.horizon, &header).as_bytes())?;
    let ini = dir.join("landscape.ini");
    write_atomic(&ini, landscape_ini_text(spec).as_bytes())?;
    Ok(vec![ini, list])
}
