//! Terrain elevation models: SRTM/NASADEM `.hgt` tiles ([`hgt`]) and GeoTIFF elevation rasters
//! ([`geotiff`]) in geographic (EPSG:4326) or UTM WGS 84 (EPSG:326zz/327zz, [`utm`])
//! coordinates, several at once, sampled bilinearly at a latitude and longitude.
//!
//! Heights are what the files give: metres above the geoid (EGM96 for SRTM/NASADEM), i.e.
//! near sea level. Latitudes and longitudes are WGS 84 geodetic, degrees. Samples are kept as
//! read (`i16` for `.hgt` and 16-bit GeoTIFFs, `f32` otherwise): four 1″ tiles are 104 MB.
//! Nothing is half-loaded: [`Dem::open`] either reads every file or returns the first error.

pub mod geotiff;
pub mod hgt;
pub mod utm;

use crate::diag::{Error, Result};
use std::path::PathBuf;
use utm::UtmZone;

/// The coordinate system of a raster's grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crs {
    /// x = longitude east, y = latitude north, degrees (WGS 84, EPSG:4326).
    Geographic,
    /// x = easting, y = northing, metres in a UTM zone on WGS 84 (EPSG:326zz / 327zz).
    Utm(UtmZone),
}

/// The samples of a raster, row-major from the first row of the file.
#[derive(Debug, Clone)]
pub enum Samples {
    /// 16-bit integers; `i16::MIN` (−32768, SRTM's void) means no data.
    I16(Vec<i16>),
    /// 32-bit floats; NaN means no data.
    F32(Vec<f32>),
}

impl Samples {
    fn len(&self) -> usize {
        match self {
            Samples::I16(v) => v.len(),
            Samples::F32(v) => v.len(),
        }
    }

    /// Sample `i` in metres, `None` for no data.
    #[inline]
    fn get(&self, i: usize) -> Option<f32> {
        match self {
            Samples::I16(v) => match v[i] {
                i16::MIN => None,
                h => Some(f32::from(h)),
            },
            Samples::F32(v) => Some(v[i]).filter(|h| h.is_finite()),
        }
    }
}

/// One elevation grid with its georeference: the centre of the pixel in column `c`, row `r`
/// is at `x = x0 + c·dx`, `y = y0 + r·dy` in [`Crs`] units (GeoTIFF 1.1, OGC 19-008r4, §B.6:
/// PixelIsArea rasters are shifted here by half a pixel so that samples sit at centres).
#[derive(Debug, Clone)]
pub struct Raster {
    /// The file as the user named it.
    pub file: String,
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// The grid's coordinate system.
    pub crs: Crs,
    /// x of the centre of column 0 (degrees east or metres easting).
    pub x0: f64,
    /// x step per column (degrees or metres, non-zero).
    pub dx: f64,
    /// y of the centre of row 0 (degrees north or metres northing).
    pub y0: f64,
    /// y step per row (degrees or metres, non-zero; negative for north-up rasters).
    pub dy: f64,
    samples: Samples,
    max_m: f32,
    /// Highest sample of each block of [`Raster::BLOCK`]² cells (samples `B·i ..= B·i + B`),
    /// row-major, `blocks_x` per row: a bound for ray marching to skip whole blocks.
    block_max: Vec<f32>,
    blocks_x: usize,
}

impl Raster {
    /// A raster from its parts; `samples` must hold `width · height` values (checked: an error
    /// naming `file` otherwise), `dx`, `dy` finite and non-zero.
    pub fn new(
        file: String,
        width: usize,
        height: usize,
        crs: Crs,
        origin: [f64; 2],
        step: [f64; 2],
        samples: Samples,
    ) -> Result<Raster> {
        if width < 2 || height < 2 || width.checked_mul(height) != Some(samples.len()) {
            return Err(Error::at(
                &file,
                None,
                None,
                format!(
                    "{width} × {height} grid with {} samples (need at least 2 × 2 and one sample per pixel)",
                    samples.len()
                ),
            ));
        }
        if !(step[0].is_finite()
            && step[1].is_finite()
            && step[0] != 0.0
            && step[1] != 0.0
            && origin.iter().all(|v| v.is_finite()))
        {
            return Err(Error::at(
                &file,
                None,
                None,
                format!("unusable georeference: origin {origin:?}, pixel size {step:?}"),
            ));
        }
        let (block_max, blocks_x) = block_maxima(&samples, width, height);
        let max_m = block_max.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        Ok(Raster {
            file,
            width,
            height,
            crs,
            x0: origin[0],
            dx: step[0],
            y0: origin[1],
            dy: step[1],
            samples,
            max_m,
            block_max,
            blocks_x,
        })
    }

    /// Side of the blocks of [`Raster::block_max`], cells.
    pub const BLOCK: usize = 32;

    /// Highest sample (metres; −∞ when all are void) of the cells in block (`bc`, `br`), that
    /// is of the samples in columns `BLOCK·bc ..= BLOCK·bc + BLOCK` and the same rows: every
    /// bilinear height at a (col, row) with ⌊col⌋/BLOCK = bc, ⌊row⌋/BLOCK = br is below it.
    #[inline]
    pub fn block_max(&self, bc: usize, br: usize) -> f32 {
        self.block_max.get(br * self.blocks_x + bc).copied().unwrap_or(f32::INFINITY)
    }

    /// Highest sample, metres (−∞ when every sample is void).
    pub fn max_elevation(&self) -> f32 {
        self.max_m
    }

    /// The fractional (column, row) of geodetic latitude/longitude (degrees) in this grid.
    /// Geographic grids take the longitude within ±180° of the grid's first column.
    #[inline]
    pub fn pixel_of(&self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        let (x, y) = match self.crs {
            Crs::Geographic => (self.x0 + (lon_deg - self.x0 + 540.0).rem_euclid(360.0) - 180.0, lat_deg),
            Crs::Utm(z) => utm::forward(z, lat_deg, lon_deg),
        };
        ((x - self.x0) / self.dx, (y - self.y0) / self.dy)
    }

    /// Geodetic latitude/longitude (degrees) of the fractional pixel (column, row).
    pub fn lat_lon_of(&self, col: f64, row: f64) -> (f64, f64) {
        let (x, y) = (self.x0 + col * self.dx, self.y0 + row * self.dy);
        match self.crs {
            Crs::Geographic => (y, x),
            Crs::Utm(z) => utm::inverse(z, x, y),
        }
    }

    /// True when the bilinear cell around (col, row) lies inside the grid.
    #[inline]
    pub fn covers(&self, col: f64, row: f64) -> bool {
        col >= 0.0 && row >= 0.0 && col <= (self.width - 1) as f64 && row <= (self.height - 1) as f64
    }

    /// The sample nearest to (col, row), metres, `None` outside the grid or for a void.
    pub fn nearest(&self, col: f64, row: f64) -> Option<f32> {
        let (c, r) = (col.round(), row.round());
        if c < 0.0 || r < 0.0 || c >= self.width as f64 || r >= self.height as f64 {
            return None;
        }
        self.samples.get(r as usize * self.width + c as usize)
    }

    /// Bilinear elevation (metres) at (col, row) (which must satisfy [`Raster::covers`]);
    /// void corners are left out and the weights of the others renormalised; `None` where the
    /// nearest of the four is void (a void covers the half pixel around it).
    #[inline]
    pub fn bilinear(&self, col: f64, row: f64) -> Option<f32> {
        let c = (col as usize).min(self.width - 2);
        let r = (row as usize).min(self.height - 2);
        let (fc, fr) = ((col - c as f64) as f32, (row - r as f64) as f32);
        let i = r * self.width + c;
        if let Samples::I16(v) = &self.samples {
            let (a, b, cc, d) = (v[i], v[i + 1], v[i + self.width], v[i + self.width + 1]);
            if a != i16::MIN && b != i16::MIN && cc != i16::MIN && d != i16::MIN {
                let top = f32::from(a) + (f32::from(b) - f32::from(a)) * fc;
                let bot = f32::from(cc) + (f32::from(d) - f32::from(cc)) * fc;
                return Some(top + (bot - top) * fr);
            }
        }
        let corners = [
            (self.samples.get(i), (1.0 - fc) * (1.0 - fr)),
            (self.samples.get(i + 1), fc * (1.0 - fr)),
            (self.samples.get(i + self.width), (1.0 - fc) * fr),
            (self.samples.get(i + self.width + 1), fc * fr),
        ];
        // A void covers the half pixel around it: no data where the nearest sample is void.
        let nearest = usize::from(fc >= 0.5) + 2 * usize::from(fr >= 0.5);
        corners[nearest].0?;
        let (mut sum, mut wsum) = (0.0f32, 0.0f32);
        for (h, w) in corners {
            if let Some(h) = h {
                sum += h * w;
                wsum += w;
            }
        }
        (wsum > 0.0).then(|| sum / wsum)
    }

    /// Nominal pixel size, metres (east, north), at the grid's centre.
    pub fn pixel_size_m(&self) -> (f64, f64) {
        match self.crs {
            Crs::Utm(_) => (self.dx.abs(), self.dy.abs()),
            Crs::Geographic => {
                let lat = (self.y0 + self.dy * (self.height - 1) as f64 / 2.0).to_radians();
                let m_per_deg = std::f64::consts::PI / 180.0 * 6_371_000.0;
                (self.dx.abs() * m_per_deg * lat.cos(), self.dy.abs() * m_per_deg)
            }
        }
    }
}

/// Per-block maxima of the samples (see [`Raster::block_max`]) and the blocks per row.
fn block_maxima(samples: &Samples, width: usize, height: usize) -> (Vec<f32>, usize) {
    use rayon::prelude::*;
    let b = Raster::BLOCK;
    let (bx, by) = ((width - 1).div_ceil(b), (height - 1).div_ceil(b));
    let rows: Vec<Vec<f32>> = (0..by)
        .into_par_iter()
        .map(|br| {
            let mut out = vec![f32::NEG_INFINITY; bx];
            for r in br * b..=((br + 1) * b).min(height - 1) {
                for (bc, m) in out.iter_mut().enumerate() {
                    for c in bc * b..=((bc + 1) * b).min(width - 1) {
                        if let Some(h) = samples.get(r * width + c) {
                            *m = m.max(h);
                        }
                    }
                }
            }
            out
        })
        .collect();
    (rows.concat(), bx)
}

/// Latitude/longitude bounds, degrees (of the sample centres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Southern edge, degrees north.
    pub south: f64,
    /// Northern edge, degrees north.
    pub north: f64,
    /// Western edge, degrees east.
    pub west: f64,
    /// Eastern edge, degrees east (may exceed 180 for grids across the antimeridian).
    pub east: f64,
}

/// A terrain elevation model: one or more rasters; where they overlap, the first file given
/// wins (1″ and 3″ SRTM tiles share their edge rows and columns, so tiles join seamlessly).
#[derive(Debug, Clone)]
pub struct Dem {
    rasters: Vec<Raster>,
}

impl Dem {
    /// Reads every file: `.hgt` (or `.hgt.zip`) tiles by their name, GeoTIFFs (`.tif`,
    /// `.tiff`) by their GeoKeys. Errors name the file and what is wrong; no file given is an
    /// error too.
    pub fn open(paths: &[PathBuf]) -> Result<Dem> {
        if paths.is_empty() {
            return Err(Error::at("<dem>", None, None, "no elevation files given"));
        }
        let rasters = paths.iter().map(|p| open_one(p)).collect::<Result<Vec<_>>>()?;
        Ok(Dem { rasters })
    }

    /// A model from rasters already read (at least one).
    pub fn from_rasters(rasters: Vec<Raster>) -> Result<Dem> {
        if rasters.is_empty() {
            return Err(Error::at("<dem>", None, None, "no elevation rasters given"));
        }
        Ok(Dem { rasters })
    }

    /// The rasters in the order given.
    pub fn rasters(&self) -> &[Raster] {
        &self.rasters
    }

    /// Total samples over all rasters.
    pub fn sample_count(&self) -> usize {
        self.rasters.iter().map(|r| r.width * r.height).sum()
    }

    /// Highest sample of all rasters, metres (−∞ when all are void).
    pub fn max_elevation(&self) -> f64 {
        f64::from(self.rasters.iter().map(Raster::max_elevation).fold(f32::NEG_INFINITY, f32::max))
    }

    /// The finest nominal pixel size of any raster, metres.
    pub fn resolution_m(&self) -> f64 {
        self.rasters
            .iter()
            .map(|r| {
                let (e, n) = r.pixel_size_m();
                e.min(n)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Latitude/longitude box around all sample centres (UTM grids by their edges, sampled).
    pub fn bounds(&self) -> Bounds {
        let mut b = Bounds { south: 90.0, north: -90.0, west: f64::INFINITY, east: f64::NEG_INFINITY };
        for r in &self.rasters {
            let (w, h) = ((r.width - 1) as f64, (r.height - 1) as f64);
            for k in 0..=16 {
                let t = k as f64 / 16.0;
                for (c, rr) in [(t * w, 0.0), (t * w, h), (0.0, t * h), (w, t * h)] {
                    let (lat, lon) = r.lat_lon_of(c, rr);
                    b.south = b.south.min(lat);
                    b.north = b.north.max(lat);
                    b.west = b.west.min(lon);
                    b.east = b.east.max(lon);
                }
            }
        }
        b
    }

    /// Elevation at geodetic latitude/longitude (degrees, WGS 84), metres as the files give
    /// (above the geoid for SRTM), bilinear between the four nearest samples; `None` outside
    /// every raster or where all four are void. Between abutting rasters that do not share
    /// edge samples (PixelIsArea GeoTIFF mosaics), the four corners come from whichever
    /// raster holds each.
    pub fn elevation_at(&self, lat_deg: f64, lon_deg: f64) -> Option<f64> {
        if !(lat_deg.is_finite() && lon_deg.is_finite()) || lat_deg.abs() > 90.0 {
            return None;
        }
        let mut seam = None;
        for (k, r) in self.rasters.iter().enumerate() {
            let (c, rr) = r.pixel_of(lat_deg, lon_deg);
            if r.covers(c, rr) {
                if let Some(h) = r.bilinear(c, rr) {
                    return Some(f64::from(h));
                }
            } else if seam.is_none() && c > -1.0 && rr > -1.0 && c < r.width as f64 && rr < r.height as f64 {
                seam = Some((k, c, rr));
            }
        }
        let (k, c, rr) = seam?;
        let r = &self.rasters[k];
        let (c0, r0) = (c.floor(), rr.floor());
        let (fc, fr) = (c - c0, rr - r0);
        let (mut sum, mut wsum) = (0.0, 0.0);
        for (dc, dr, w) in [
            (0.0, 0.0, (1.0 - fc) * (1.0 - fr)),
            (1.0, 0.0, fc * (1.0 - fr)),
            (0.0, 1.0, (1.0 - fc) * fr),
            (1.0, 1.0, fc * fr),
        ] {
            let (lat, lon) = r.lat_lon_of(c0 + dc, r0 + dr);
            let h = self.rasters.iter().find_map(|q| {
                let (qc, qr) = q.pixel_of(lat, lon);
                q.nearest(qc, qr)
            });
            if let Some(h) = h {
                sum += f64::from(h) * w;
                wsum += w;
            }
        }
        (wsum > 0.0).then(|| sum / wsum)
    }
}

fn open_one(path: &std::path::Path) -> Result<Raster> {
    let name = path.to_string_lossy().to_string();
    let lower = name.to_ascii_lowercase();
    if lower.ends_with(".hgt") || lower.ends_with(".hgt.zip") {
        hgt::read_hgt(path)
    } else if lower.ends_with(".tif") || lower.ends_with(".tiff") {
        geotiff::read_geotiff(path)
    } else {
        Err(Error::at(name, None, None, "not an elevation file scenery3d reads (give .hgt, .hgt.zip, .tif or .tiff)"))
    }
}
