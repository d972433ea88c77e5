//! GeoTIFF elevation rasters (OGC GeoTIFF 1.1, OGC 19-008r4): one band of `i16`, `u16`, `i32`,
//! `f32` or `f64` samples in strips or tiles (uncompressed, LZW or deflate, read by the `tiff`
//! crate), georeferenced by ModelPixelScaleTag (33550) with ModelTiepointTag (33922), or by a
//! ModelTransformationTag (34264) without rotation, and by the GeoKeyDirectoryTag (34735):
//! GTModelTypeGeoKey (1024: 1 projected, 2 geographic), GTRasterTypeGeoKey (1025: 1
//! PixelIsArea, the default, or 2 PixelIsPoint), GeographicTypeGeoKey (2048: 4326 WGS 84) and
//! ProjectedCSTypeGeoKey (3072: 32601–32660, 32701–32760 WGS 84 / UTM). GDAL's nodata value
//! (tag 42113, ASCII) marks voids. Heights are taken as metres.

use super::utm::UtmZone;
use super::{Crs, Raster, Samples};
use crate::diag::{quote, Error, Result};
use std::path::Path;
use tiff::decoder::{Decoder, DecodingResult, Limits};
use tiff::tags::Tag;

/// The largest decoded raster accepted, bytes (a 1° × 1° 1″ tile as `f64` is 104 MB).
pub const MAX_DECODED_BYTES: usize = 2 << 30;

/// The largest ratio of decoded size to file size accepted (see [`read_geotiff`]).
pub const MAX_RATIO: u64 = 4096;

/// GeoKeys this reader uses (OGC 19-008r4, §7.1.4 and annex C).
mod key {
    pub const MODEL_TYPE: u16 = 1024;
    pub const RASTER_TYPE: u16 = 1025;
    pub const GEOGRAPHIC_TYPE: u16 = 2048;
    pub const GEOG_ANGULAR_UNITS: u16 = 2054;
    pub const PROJECTED_CS_TYPE: u16 = 3072;
    pub const PROJ_LINEAR_UNITS: u16 = 3076;
}

/// Reads one GeoTIFF elevation raster. Errors name the file and what is wrong: not a TIFF,
/// several bands, no georeference, a rotated grid, a coordinate system other than EPSG:4326
/// and WGS 84 / UTM (naming its EPSG code), sample types other than the five above.
pub fn read_geotiff(path: &Path) -> Result<Raster> {
    let file = path.to_string_lossy().to_string();
    let f = std::fs::File::open(path).map_err(|e| Error::Io { path: file.clone(), error: e })?;
    let err = |m: String| Error::at(&file, None, None, m);
    let terr = |e: tiff::TiffError| Error::at(&file, None, None, format!("not a readable TIFF: {e}"));
    let mut limits = Limits::default();
    limits.decoding_buffer_size = MAX_DECODED_BYTES;
    let mut dec = Decoder::new(std::io::BufReader::new(f)).map_err(terr)?.with_limits(limits);
    let (w, h) = dec.dimensions().map_err(terr)?;
    let spp: u16 = dec.find_tag_unsigned(Tag::SamplesPerPixel).map_err(terr)?.unwrap_or(1);
    if spp != 1 {
        return Err(err(format!("{spp} samples per pixel: an elevation raster has one band")));
    }
    // A small file must not make us allocate gigabytes: deflate and LZW shrink a raster by at
    // most about 1000 : 1 (constant data), so allow 4096 : 1.
    let bits: u64 = dec.find_tag_unsigned(Tag::BitsPerSample).map_err(terr)?.unwrap_or(8);
    let decoded = u64::from(w) * u64::from(h) * bits.div_ceil(8);
    let file_len = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    if decoded > MAX_DECODED_BYTES as u64 || decoded > file_len.saturating_mul(MAX_RATIO) {
        return Err(err(format!(
            "{w} × {h} samples of {bits} bits ({decoded} bytes) is more than this reader takes from a {file_len}-byte \
             file (at most {MAX_DECODED_BYTES} bytes, {MAX_RATIO} × the file)"
        )));
    }
    let keys = match dec.find_tag(Tag::GeoKeyDirectoryTag).map_err(terr)? {
        Some(v) => v.into_u16_vec().map_err(terr)?,
        None => return Err(err("no georeference: the GeoKeyDirectoryTag (34735) is missing (not a GeoTIFF?)".into())),
    };
    let geokey = |id: u16| -> Option<u16> {
        // Header of 4 shorts, then (KeyID, TIFFTagLocation, Count, Value) per key; only keys
        // stored inline (location 0) are shorts.
        keys.get(4..)?.chunks_exact(4).find(|k| k[0] == id && k[1] == 0).map(|k| k[3])
    };
    let crs = match geokey(key::MODEL_TYPE) {
        Some(2) => {
            match geokey(key::GEOGRAPHIC_TYPE) {
                Some(4326) => {}
                Some(c) => {
                    return Err(err(format!(
                        "geographic coordinate system EPSG:{c} is not supported (only EPSG:4326, WGS 84)"
                    )))
                }
                None => {
                    return Err(err(
                        "geographic raster without GeographicTypeGeoKey (2048): datum unknown, give EPSG:4326".into(),
                    ))
                }
            }
            if let Some(u) = geokey(key::GEOG_ANGULAR_UNITS).filter(|&u| u != 9102) {
                return Err(err(format!("angular unit EPSG:{u} is not supported (only degrees, 9102)")));
            }
            Crs::Geographic
        }
        Some(1) => {
            let code = geokey(key::PROJECTED_CS_TYPE).ok_or_else(|| {
                err("projected raster without ProjectedCSTypeGeoKey (3072): projection unknown".into())
            })?;
            let zone = UtmZone::from_epsg(u32::from(code)).ok_or_else(|| {
                err(format!("projection EPSG:{code} is not supported (only EPSG:4326 and WGS 84 / UTM, EPSG:32601–32660, 32701–32760)"))
            })?;
            if let Some(u) = geokey(key::PROJ_LINEAR_UNITS).filter(|&u| u != 9001) {
                return Err(err(format!("linear unit EPSG:{u} is not supported (only metres, 9001)")));
            }
            Crs::Utm(zone)
        }
        Some(t) => return Err(err(format!("GTModelTypeGeoKey {t} is not supported (1 projected or 2 geographic)"))),
        None => return Err(err("no georeference: GTModelTypeGeoKey (1024) is missing".into())),
    };
    let point = geokey(key::RASTER_TYPE) == Some(2);
    let f64s = |dec: &mut Decoder<_>, tag| -> Result<Option<Vec<f64>>> {
        match dec.find_tag(tag).map_err(terr)? {
            Some(v) => Ok(Some(v.into_f64_vec().map_err(terr)?)),
            None => Ok(None),
        }
    };
    let scale = f64s(&mut dec, Tag::ModelPixelScaleTag)?;
    let tie = f64s(&mut dec, Tag::ModelTiepointTag)?;
    let trafo = f64s(&mut dec, Tag::ModelTransformationTag)?;
    // Raster space (i, j) → model (x, y): x = a + i·sx, y = b + j·sy, raster space as in
    // §B.6 (PixelIsArea: pixel (c, r) spans [c, c+1); PixelIsPoint: its centre is at (c, r)).
    let (a, sx, b, sy) = match (scale, tie, trafo) {
        (Some(s), Some(t), _) if s.len() >= 2 && t.len() >= 6 => (t[3] - t[0] * s[0], s[0], t[4] + t[1] * s[1], -s[1]),
        (_, _, Some(m)) if m.len() == 16 => {
            if m[1] != 0.0 || m[4] != 0.0 {
                return Err(err(format!("a rotated grid (ModelTransformationTag terms {}, {}) is not supported", m[1], m[4])));
            }
            (m[3], m[0], m[7], m[5])
        }
        _ => {
            return Err(err(
                "no georeference: needs ModelPixelScaleTag (33550) with ModelTiepointTag (33922), or ModelTransformationTag (34264)"
                    .into(),
            ))
        }
    };
    let half = if point { 0.0 } else { 0.5 };
    let nodata = match dec.find_tag(Tag::GdalNodata).map_err(terr)? {
        Some(v) => {
            let s = v.into_string().map_err(terr)?;
            let t = s.trim_matches(|c: char| c == '\0' || c.is_whitespace());
            Some(t.parse::<f64>().map_err(|_| err(format!("GDAL_NODATA (42113) {:?} is not a number", quote(t))))?)
        }
        None => None,
    };
    let data = dec.read_image().map_err(terr)?;
    let is_void = |v: f64| nodata.is_some_and(|n| v == n || (n.is_nan() && v.is_nan()));
    let to_i16 = |v: i16| if is_void(f64::from(v)) { i16::MIN } else { v };
    let to_f32 = |v: f64| if is_void(v) { f32::NAN } else { v as f32 };
    let samples = match data {
        DecodingResult::I16(v) => Samples::I16(v.into_iter().map(to_i16).collect()),
        DecodingResult::U16(v) if v.iter().all(|&x| x <= i16::MAX as u16) => {
            Samples::I16(v.into_iter().map(|x| to_i16(x as i16)).collect())
        }
        DecodingResult::U16(v) => Samples::F32(v.into_iter().map(|x| to_f32(f64::from(x))).collect()),
        DecodingResult::I32(v) => Samples::F32(v.into_iter().map(|x| to_f32(f64::from(x))).collect()),
        DecodingResult::F32(v) => Samples::F32(v.into_iter().map(|x| to_f32(f64::from(x))).collect()),
        DecodingResult::F64(v) => Samples::F32(v.into_iter().map(to_f32).collect()),
        other => {
            let t = match other {
                DecodingResult::U8(_) => "u8",
                DecodingResult::I8(_) => "i8",
                DecodingResult::U32(_) => "u32",
                DecodingResult::U64(_) => "u64",
                DecodingResult::I64(_) => "i64",
                _ => "f16",
            };
            return Err(err(format!("{t} samples are not supported (i16, u16, i32, f32 or f64 heights)")));
        }
    };
    Raster::new(file, w as usize, h as usize, crs, [a + half * sx, b + half * sy], [sx, sy], samples)
}
