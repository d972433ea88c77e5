//! SRTM / NASADEM `.hgt` tiles: a square grid of big-endian `i16` heights in metres above the
//! EGM96 geoid, 3601 × 3601 (1″) or 1201 × 1201 (3″), rows from north to south, the file name
//! giving the south-west corner (`N46E006.hgt`: 46°N … 47°N, 6°E … 7°E; `s12w077.hgt`), edge
//! rows and columns shared with the neighbouring tiles; −32768 marks a void (NASA JPL, "SRTM
//! Topography", SRTM documentation v2.0, §3; NASADEM user guide, 2020, §4). `.hgt.zip` files
//! (one tile, stored or deflated, as NASA and USGS distribute them) are read too.

use super::{Crs, Raster, Samples};
use crate::diag::{quote, Error, Result};
use std::io::Read;
use std::path::Path;

/// Side lengths of the tiles this reader accepts (1″ and 3″).
pub const TILE_SIDES: [usize; 2] = [3601, 1201];

/// The south-west corner (latitude, longitude in whole degrees) a tile's file name gives:
/// `[NS]dd[EW]ddd` at its start, any case, anything after (`N46E006.SRTMGL1.hgt`).
pub fn corner_from_name(name: &str) -> Option<(i32, i32)> {
    let b = name.as_bytes();
    if b.len() < 7 || !b[1..3].iter().all(u8::is_ascii_digit) || !b[4..7].iter().all(u8::is_ascii_digit) {
        return None;
    }
    let lat: i32 = name.get(1..3)?.parse().ok()?;
    let lon: i32 = name.get(4..7)?.parse().ok()?;
    let lat = match b[0].to_ascii_uppercase() {
        b'N' => lat,
        b'S' => -lat,
        _ => return None,
    };
    let lon = match b[3].to_ascii_uppercase() {
        b'E' => lon,
        b'W' => -lon,
        _ => return None,
    };
    ((-90..90).contains(&lat) && (-180..180).contains(&lon)).then_some((lat, lon))
}

/// Reads one `.hgt` or `.hgt.zip` tile. Errors (naming the file): a name without the corner,
/// a size that is not 2·3601² or 2·1201² bytes (a truncated or foreign file), an unreadable
/// zip.
pub fn read_hgt(path: &Path) -> Result<Raster> {
    let file = path.to_string_lossy().to_string();
    let base = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let (lat, lon) = corner_from_name(&base).ok_or_else(|| {
        Error::at(
            &file,
            None,
            None,
            format!("the name {:?} does not start with the tile's corner like N46E006 or S12W077", quote(&base)),
        )
    })?;
    let io = |e: std::io::Error| Error::Io { path: file.clone(), error: e };
    let bytes = if base.to_ascii_lowercase().ends_with(".zip") {
        unzip_tile(&file, &std::fs::read(path).map_err(io)?)?
    } else {
        std::fs::read(path).map_err(io)?
    };
    tile_from_bytes(file, lat, lon, &bytes)
}

/// A tile from its bytes (as in a `.hgt` file) and its south-west corner (whole degrees).
pub fn tile_from_bytes(file: String, lat: i32, lon: i32, bytes: &[u8]) -> Result<Raster> {
    let Some(&n) = TILE_SIDES.iter().find(|&&n| bytes.len() == 2 * n * n) else {
        let near = [1201, 3601].into_iter().find(|&n| bytes.len() < 2 * n * n).unwrap_or(3601);
        return Err(Error::at(
            file,
            None,
            None,
            format!(
                "{} bytes is not an SRTM tile: a 1″ tile has 2·3601² = 25934402 bytes, a 3″ tile 2·1201² = 2884802 \
                 (truncated {near} × {near} tile?)",
                bytes.len()
            ),
        ));
    };
    let samples: Vec<i16> = bytes.chunks_exact(2).map(|c| i16::from_be_bytes([c[0], c[1]])).collect();
    let step = 1.0 / (n - 1) as f64;
    Raster::new(
        file,
        n,
        n,
        Crs::Geographic,
        [f64::from(lon), f64::from(lat) + 1.0],
        [step, -step],
        Samples::I16(samples),
    )
}

fn u16_at(b: &[u8], i: usize) -> Option<usize> {
    Some(usize::from(u16::from_le_bytes([*b.get(i)?, *b.get(i + 1)?])))
}

fn u32_at(b: &[u8], i: usize) -> Option<usize> {
    Some(u32::from_le_bytes([*b.get(i)?, *b.get(i + 1)?, *b.get(i + 2)?, *b.get(i + 3)?]) as usize)
}

/// The first `.hgt` member of a zip archive (PKWARE APPNOTE 6.3, §4.3: end of central
/// directory, central directory header, local file header), stored or deflated, at most the
/// size of a 1″ tile.
fn unzip_tile(file: &str, zip: &[u8]) -> Result<Vec<u8>> {
    let bad = |what: &str| Error::at(file, None, None, format!("not a readable zip archive: {what}"));
    let max = 2 * TILE_SIDES[0] * TILE_SIDES[0];
    let tail = zip.len().saturating_sub(65_557);
    let eocd = (tail..zip.len().saturating_sub(21))
        .rev()
        .find(|&i| zip[i..i + 4] == [0x50, 0x4b, 0x05, 0x06])
        .ok_or_else(|| bad("no end of central directory"))?;
    let entries = u16_at(zip, eocd + 10).ok_or_else(|| bad("short end record"))?;
    let mut at = u32_at(zip, eocd + 16).ok_or_else(|| bad("short end record"))?;
    for _ in 0..entries {
        if zip.get(at..at + 4) != Some(&[0x50, 0x4b, 0x01, 0x02]) {
            return Err(bad("broken central directory"));
        }
        let field = |o: usize| u16_at(zip, at + o).ok_or_else(|| bad("short central directory"));
        let method = field(10)?;
        let csize = u32_at(zip, at + 20).ok_or_else(|| bad("short central directory"))?;
        let (nlen, xlen, clen) = (field(28)?, field(30)?, field(32)?);
        let local = u32_at(zip, at + 42).ok_or_else(|| bad("short central directory"))?;
        let name = zip.get(at + 46..at + 46 + nlen).ok_or_else(|| bad("short central directory"))?;
        at += 46 + nlen + xlen + clen;
        if !String::from_utf8_lossy(name).to_ascii_lowercase().ends_with(".hgt") {
            continue;
        }
        if zip.get(local..local + 4) != Some(&[0x50, 0x4b, 0x03, 0x04]) {
            return Err(bad("broken local header"));
        }
        let start = local + 30 + u16_at(zip, local + 26).unwrap_or(0) + u16_at(zip, local + 28).unwrap_or(0);
        let data =
            zip.get(start..start.saturating_add(csize)).ok_or_else(|| bad("member data past the end (truncated?)"))?;
        return match method {
            0 => Ok(data.to_vec()),
            8 => {
                let mut out = Vec::new();
                flate2::read::DeflateDecoder::new(data)
                    .take(max as u64 + 1)
                    .read_to_end(&mut out)
                    .map_err(|e| bad(&format!("deflate error {e}")))?;
                Ok(out)
            }
            m => Err(bad(&format!("compression method {m} (only stored and deflate are read)"))),
        };
    }
    Err(bad("no .hgt file inside"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert_eq!(corner_from_name("N46E006.hgt"), Some((46, 6)));
        assert_eq!(corner_from_name("s12w077.hgt"), Some((-12, -77)));
        assert_eq!(corner_from_name("S00W180.SRTMGL1.hgt.zip"), Some((0, -180)));
        assert_eq!(corner_from_name("X46E006.hgt"), None);
        assert_eq!(corner_from_name("N9E006.hgt"), None);
        assert_eq!(corner_from_name("N91E006.hgt"), None);
        assert_eq!(corner_from_name(""), None);
    }
}
