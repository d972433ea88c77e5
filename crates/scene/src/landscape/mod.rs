//! Stellarium landscapes: a folder with a `landscape.ini` and its files, read with Stellarium's
//! behaviour (`src/core/modules/Landscape.cpp`, `LandscapeMgr.cpp` of Stellarium/stellarium;
//! GPL, read for behaviour, not copied) into one [`Landscape`] for every type.
//!
//! - [`load_landscape`]: `polygonal`, `spherical`, `fisheye` and `old_style`; photo types are
//!   resampled on the CPU ([`panorama`]) into one equirectangular RGBA8 sRGB panorama in true
//!   azimuths, with the fog and illumination layers the same way; the horizon line comes from
//!   the `polygonal_horizon_list` ([`horizon_list`]) when one is given (with any type, as in
//!   Stellarium), else from the panorama's opacity as Stellarium's `getOpacity` sees it.
//! - [`brightness`]: Stellarium's landscape brightness from the Sun's and Moon's altitudes.
//! - [`resolve`]: a `--landscape PATH|ID` or `[model] landscape=` value to a folder.
//! - [`export`]: writing a polygonal landscape that Stellarium loads.
//!
//! Nothing here touches a GPU or writes anywhere but [`export`]'s target folder.

pub mod brightness;
pub mod export;
pub mod horizon_list;
mod keys;
mod load;
pub mod panorama;
pub mod resolve;

pub use load::{load_landscape, LandscapeOptions};

use crate::horizon_line::HorizonLine;
use crate::texture::TextureImage;

/// Stellarium's landscape types (`[landscape] type`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LandscapeKind {
    /// A horizon list filled with `ground_color`.
    Polygonal,
    /// An equirectangular photo panorama (`maptex`).
    Spherical,
    /// A fisheye photo, zenith at the centre (`maptex`, `texturefov`).
    Fisheye,
    /// Side panels round a cylinder, a ground disc and a fog band (Stellarium's first kind).
    OldStyle,
}

impl LandscapeKind {
    /// The kind named as in landscape.ini (`polygonal`, `spherical`, `fisheye`, `old_style`).
    pub fn parse(name: &str) -> Option<LandscapeKind> {
        Some(match name {
            "polygonal" => LandscapeKind::Polygonal,
            "spherical" => LandscapeKind::Spherical,
            "fisheye" => LandscapeKind::Fisheye,
            "old_style" => LandscapeKind::OldStyle,
            _ => return None,
        })
    }

    /// The name as landscape.ini writes it.
    pub fn name(self) -> &'static str {
        match self {
            LandscapeKind::Polygonal => "polygonal",
            LandscapeKind::Spherical => "spherical",
            LandscapeKind::Fisheye => "fisheye",
            LandscapeKind::OldStyle => "old_style",
        }
    }
}

/// `[location] atmospheric_pressure`: Stellarium's −1 means "from the altitude" (standard
/// atmosphere), other negative values "no change" (left out here).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Pressure {
    /// −1: `1013.25 · (1 − 0.0065 h / 288.15)^5.255` mbar at the altitude `h` (LandscapeMgr).
    FromAltitude,
    /// A pressure in millibar (hPa).
    Millibar(f64),
}

/// The `[location]` section of a landscape.ini (Stellarium's `Landscape::loadCommon`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LandscapeLocation {
    /// `planet` (default `Earth`).
    pub planet: String,
    /// `latitude`, degrees north (decimal or DMS as `StelUtils::getDecAngle` reads it).
    pub latitude_deg: Option<f64>,
    /// `longitude`, degrees east.
    pub longitude_deg: Option<f64>,
    /// `altitude`, metres above sea level, as written (Stellarium rounds it to whole metres).
    pub altitude_m: Option<f64>,
    /// `name` (Stellarium uses the landscape's name where absent).
    pub name: Option<String>,
    /// `country`.
    pub country: Option<String>,
    /// `state`.
    pub state: Option<String>,
    /// `timezone` (an IANA name, as written).
    pub timezone: Option<String>,
    /// `light_pollution`: Bortle class 1…9 (Stellarium: ≤ 0 means "no change", > 9 is 9).
    pub light_pollution: Option<u8>,
    /// `display_fog` (−1 or absent: no change).
    pub display_fog: Option<bool>,
    /// `atmospheric_extinction_coefficient`, magnitudes per airmass (negative: no change).
    pub extinction_coefficient: Option<f64>,
    /// `atmospheric_temperature`, °C (≤ −273.15: no change).
    pub temperature_c: Option<f64>,
    /// `atmospheric_pressure`.
    pub pressure: Option<Pressure>,
}

/// A Stellarium landscape, whatever its type. Azimuths are true (from north through east),
/// altitudes apparent, degrees. Colours are linear RGB (converted from the sRGB display values
/// landscape.ini gives).
#[derive(Debug, Clone)]
pub struct Landscape {
    /// Stellarium's id: the folder's name.
    pub id: String,
    /// The landscape.ini as the user would name it.
    pub ini_file: String,
    /// `[landscape] name` (required by Stellarium).
    pub name: String,
    /// `[landscape] author`.
    pub author: String,
    /// `[landscape] description`, with Stellarium's `\n` handling (`\n\n` a paragraph break,
    /// a lone `\n` a space).
    pub description: String,
    /// `[landscape] type`.
    pub kind: LandscapeKind,
    /// `[location]`, if the file has that section.
    pub location: Option<LandscapeLocation>,
    /// The horizon: apparent altitude of the top of the opaque landscape per true azimuth;
    /// distances `None`.
    pub horizon: HorizonLine,
    /// Where the horizon comes from.
    pub horizon_source: HorizonOrigin,
    /// The photo (or old_style panels and ground) as one equirectangular RGBA8 sRGB panorama in
    /// true azimuths: width W, height W/2; column x at azimuth (x + ½)/W · 360°, row y at
    /// altitude 90° − (y + ½)/H · 180°; alpha 0 where the sky shows. `None` for polygonal.
    pub panorama: Option<TextureImage>,
    /// The illumination layer (night lights, `maptex_illum` / `lightN`), the same grid, drawn
    /// additively by Stellarium when the Sun is down ([`brightness`]).
    pub illumination: Option<TextureImage>,
    /// The fog layer (`maptex_fog` / `fogtex`), the same grid, added with the intensity
    /// `0.1 + 0.1 · brightness` when fog is on.
    pub fog: Option<TextureImage>,
    /// `ground_color` (polygonal; default black), linear.
    pub ground_color: [f32; 3],
    /// `horizon_line_color`, linear; `None`: the line is not drawn (Stellarium reads it only
    /// with a `polygonal_horizon_list`).
    pub horizon_line_color: Option<[f32; 3]>,
    /// `minimal_brightness` 0…1, if set (Stellarium's −1 default: not set).
    pub minimal_brightness: Option<f32>,
    /// `minimal_altitude`, degrees (default −2): the lowest altitude the landscape covers.
    pub minimal_altitude_deg: f64,
    /// `polygonal_horizon_inverted` as read (same horizon; see [`horizon_list`]).
    pub polygonal_inverted: bool,
    /// The rotation that was applied to the panorama (`angle_rotatez`, or old_style's
    /// `decor_angle_rotatez`), degrees; for information.
    pub angle_rotatez_deg: f64,
}

/// Where a [`Landscape`]'s horizon line comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum HorizonOrigin {
    /// The `polygonal_horizon_list`.
    List,
    /// The panorama's opacity (alpha ≥ ½ as Stellarium's `getOpacity` samples it).
    Opacity,
}

impl Landscape {
    /// The panorama to draw: the photo's ([`Landscape::panorama`]) or, for a polygonal
    /// landscape, its horizon filled with `ground_color` ([`panorama::rasterize_horizon`],
    /// `width` wide, sRGB).
    pub fn panorama_or_fill(&self, width: u32) -> std::borrow::Cow<'_, TextureImage> {
        match &self.panorama {
            Some(p) => std::borrow::Cow::Borrowed(p),
            None => {
                let rgb = self.ground_color.map(|c| (keys::linear_to_srgb(c) * 255.0).round() as u8);
                std::borrow::Cow::Owned(panorama::rasterize_horizon(
                    &format!("{} (ground fill)", self.ini_file),
                    &self.horizon,
                    rgb,
                    width,
                ))
            }
        }
    }
}
