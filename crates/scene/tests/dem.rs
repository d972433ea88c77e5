//! The elevation-model reader against references it did not compute: GeoTIFFs written by
//! `tifffile` with hand-set GeoKeys and their expected heights (positions of UTM pixels from
//! pyproj), UTM coordinates from pyproj (tools/terrain-reference/make_geotiffs.py), SRTM tiles
//! written here from a closed-form grid, and the bad inputs the issue lists.

use scene::dem::utm::{forward, inverse, UtmZone};
use scene::dem::Dem;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/dem").join(name)
}

fn open_err(paths: &[PathBuf]) -> String {
    match Dem::open(paths) {
        Ok(_) => panic!("{paths:?} should not open"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn geotiff_heights_match_the_writer() {
    let text = std::fs::read_to_string(data("expected.csv")).unwrap_or_else(|e| panic!("{e}"));
    let mut checked = 0;
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let dem = Dem::open(&[data(f[0])]).unwrap_or_else(|e| panic!("{e}"));
        let (lat, lon): (f64, f64) = (f[1].parse().unwrap_or(f64::NAN), f[2].parse().unwrap_or(f64::NAN));
        let got = dem.elevation_at(lat, lon);
        match f[3].parse::<f64>() {
            Ok(want) => {
                let got = got.unwrap_or_else(|| panic!("{line}: no data"));
                assert!((got - want).abs() < 2e-3, "{line}: got {got}");
            }
            Err(_) => assert_eq!(got, None, "{line}"),
        }
        checked += 1;
    }
    assert_eq!(checked, 17);
}

#[test]
fn utm_matches_proj() {
    let text = std::fs::read_to_string(data("utm_reference.csv")).unwrap_or_else(|e| panic!("{e}"));
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect();
        let zone = UtmZone { zone: v[0] as u8, north: v[1] == 1.0 };
        let (e, n) = forward(zone, v[2], v[3]);
        // PROJ's extended transverse Mercator (Poder/Engsager) agrees with Krüger to < 1 mm
        // within a few degrees of the central meridian.
        assert!((e - v[4]).abs() < 1e-3 && (n - v[5]).abs() < 1e-3, "{line}: got {e:.4} {n:.4}");
        let (lat, lon) = inverse(zone, v[4], v[5]);
        assert!((lat - v[2]).abs() < 1e-8, "{line}: lat {lat}");
        assert!(((lon - v[3] + 540.0).rem_euclid(360.0) - 180.0).abs() < 1e-8, "{line}: lon {lon}");
    }
}

#[test]
fn geotiff_bad_inputs_say_what_is_wrong() {
    let e = open_err(&[data("plain.tif")]);
    assert!(e.contains("plain.tif") && e.contains("no georeference"), "{e}");
    let e = open_err(&[data("swiss_lv95.tif")]);
    assert!(e.contains("swiss_lv95.tif") && e.contains("EPSG:2056") && e.contains("not supported"), "{e}");
    let e = open_err(&[data("rgb_4326.tif")]);
    assert!(e.contains("3 samples per pixel"), "{e}");
    let e = open_err(&[data("expected.csv")]);
    assert!(e.contains("expected.csv") && e.contains("not an elevation file"), "{e}");
    let e = open_err(&[data("missing.tif")]);
    assert!(e.contains("missing.tif"), "{e}");
    let e = open_err(&[]);
    assert!(e.contains("no elevation files"), "{e}");
}

#[test]
fn zipped_tile_with_a_void() {
    let dem = Dem::open(&[data("N00E010.hgt.zip")]).unwrap_or_else(|e| panic!("{e}"));
    // Row 600, column 600 of a 3" tile from 1 N (row 0) and 10 E: the tile's centre.
    assert_eq!(dem.elevation_at(0.5, 10.5), Some(1000.0));
    let h = dem.elevation_at(0.5 + 0.5 / 1200.0, 10.5).unwrap_or(f64::NAN);
    assert!((h - 503.5).abs() < 1e-3, "{h}");
    assert_eq!(dem.elevation_at(0.25, 10.25), Some(7.0));
    // The void at the north-west corner: only the valid neighbours count; exactly on it nothing.
    assert_eq!(dem.elevation_at(1.0, 10.0), None);
    assert_eq!(dem.elevation_at(1.0 - 0.5 / 1200.0, 10.0 + 0.5 / 1200.0), Some(7.0));
    assert_eq!(dem.elevation_at(-0.01, 10.5), None);
    assert_eq!(dem.max_elevation(), 1000.0);
    let b = dem.bounds();
    assert_eq!((b.south, b.north, b.west, b.east), (0.0, 1.0, 10.0, 11.0));
}

/// The closed-form grid of the seam test: h = i + 2j with i, j the 3" rows (from 45 N
/// northwards) and columns (from 6 E eastwards), so bilinear heights are exactly
/// 1200·(lat − 45) + 2400·(lon − 6) everywhere, across tile edges too.
fn write_linear_tiles(dir: &Path) -> Vec<PathBuf> {
    let mut paths = Vec::new();
    for (la, lo) in [(46, 7), (45, 6), (46, 6), (45, 7)] {
        let mut bytes = Vec::with_capacity(2 * 1201 * 1201);
        for r in 0..1201 {
            for c in 0..1201 {
                let i = (la - 45) * 1200 + (1200 - r);
                let j = (lo - 6) * 1200 + c;
                bytes.extend_from_slice(&((i + 2 * j) as i16).to_be_bytes());
            }
        }
        let p = dir.join(format!("N{la:02}E{lo:03}.hgt"));
        std::fs::write(&p, bytes).unwrap_or_else(|e| panic!("{e}"));
        paths.push(p);
    }
    paths
}

#[test]
fn hgt_tiles_join_seamlessly() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let dem = Dem::open(&write_linear_tiles(dir.path())).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(dem.sample_count(), 4 * 1201 * 1201);
    let mut s = 0x1234_5678u64;
    for k in 0..2000 {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let u = (s >> 11) as f64 / (1u64 << 53) as f64;
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let v = (s >> 11) as f64 / (1u64 << 53) as f64;
        // Half the points within 2 pixels of the seams at 46 N and 7 E.
        let (lat, lon) = if k % 2 == 0 {
            (45.0 + 2.0 * u, 6.0 + 2.0 * v)
        } else {
            (46.0 + (u - 0.5) / 300.0, 7.0 + (v - 0.5) / 300.0)
        };
        let want = 1200.0 * (lat - 45.0) + 2400.0 * (lon - 6.0);
        let got = dem.elevation_at(lat, lon).unwrap_or(f64::NAN);
        assert!((got - want).abs() < 2e-3, "{lat} {lon}: {got} vs {want}");
    }
    assert_eq!(dem.elevation_at(44.99, 6.5), None);
    assert_eq!(dem.elevation_at(46.5, 8.01), None);
    assert_eq!(dem.elevation_at(f64::NAN, 7.0), None);
    let b = dem.bounds();
    assert_eq!((b.south, b.north, b.west, b.east), (45.0, 47.0, 6.0, 8.0));
    assert!((dem.resolution_m() - 92.66 * 46.5f64.to_radians().cos()).abs() < 0.1, "{}", dem.resolution_m());
}

#[test]
fn hgt_bad_inputs_name_file_and_fault() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let truncated = dir.path().join("N46E006.hgt");
    std::fs::write(&truncated, vec![0u8; 2 * 1201 * 1201 - 2]).unwrap_or_else(|e| panic!("{e}"));
    let e = open_err(&[truncated]);
    assert!(
        e.contains("N46E006.hgt") && e.contains("2884800 bytes is not an SRTM tile") && e.contains("truncated 1201"),
        "{e}"
    );
    let wrong = dir.path().join("S12W077.hgt");
    std::fs::write(&wrong, vec![0u8; 2 * 1000 * 1000]).unwrap_or_else(|e| panic!("{e}"));
    let e = open_err(&[wrong]);
    assert!(e.contains("S12W077.hgt") && e.contains("2000000 bytes"), "{e}");
    let empty = dir.path().join("N00E000.hgt");
    std::fs::write(&empty, b"").unwrap_or_else(|e| panic!("{e}"));
    assert!(open_err(&[empty]).contains("0 bytes"));
    let badname = dir.path().join("tile.hgt");
    std::fs::write(&badname, vec![0u8; 2 * 1201 * 1201]).unwrap_or_else(|e| panic!("{e}"));
    let e = open_err(&[badname]);
    assert!(e.contains("tile.hgt") && e.contains("corner"), "{e}");
    let badzip = dir.path().join("N01E001.hgt.zip");
    std::fs::write(&badzip, b"PK\x03\x04 not really a zip").unwrap_or_else(|e| panic!("{e}"));
    let e = open_err(&[badzip]);
    assert!(e.contains("N01E001.hgt.zip") && e.contains("zip"), "{e}");
    // One good and one bad file: nothing is loaded.
    let good = write_linear_tiles(dir.path()).remove(0);
    let e = open_err(&[good, dir.path().join("S12W077.hgt")]);
    assert!(e.contains("S12W077.hgt"), "{e}");
}

#[test]
fn tiles_across_the_antimeridian() {
    // h = i + 2j with j the 3" column counted eastwards from 179 E, continuing past 180°.
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let mut paths = Vec::new();
    for (name, j0) in [("N10E179.hgt", 0), ("N10W180.hgt", 1200)] {
        let mut bytes = Vec::new();
        for r in 0..1201 {
            for c in 0..1201 {
                bytes.extend_from_slice(&(((1200 - r) + 2 * (j0 + c)) as i16).to_be_bytes());
            }
        }
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap_or_else(|e| panic!("{e}"));
        paths.push(p);
    }
    let dem = Dem::open(&paths).unwrap_or_else(|e| panic!("{e}"));
    for (lat, lon) in
        [(10.5, 179.9999), (10.5, -179.9999), (10.25, 180.0), (10.25, -180.0), (10.7, 539.5), (10.7, -181.0)]
    {
        let east = (lon - 179.0f64).rem_euclid(360.0);
        let want = 1200.0 * (lat - 10.0) + 2400.0 * east;
        let got = dem.elevation_at(lat, lon).unwrap_or(f64::NAN);
        assert!((got - want).abs() < 2e-3, "{lat} {lon}: {got} vs {want}");
    }
    assert_eq!(dem.elevation_at(10.5, 178.99), None);
    assert_eq!(dem.elevation_at(10.5, -178.99), None);
}

#[test]
fn hostile_geotiff_sizes_are_refused_before_allocating() {
    // A valid TIFF header claiming 100000 × 100000 float samples in a few hundred bytes.
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let src = std::fs::read(data("swiss_lv95.tif")).unwrap_or_else(|e| panic!("{e}"));
    // Patch ImageWidth (256) and ImageLength (257) in the first IFD (little-endian, tifffile).
    assert_eq!(&src[..2], b"II");
    let ifd = u32::from_le_bytes([src[4], src[5], src[6], src[7]]) as usize;
    let n = u16::from_le_bytes([src[ifd], src[ifd + 1]]) as usize;
    let mut out = src.clone();
    for k in 0..n {
        let e = ifd + 2 + 12 * k;
        let tag = u16::from_le_bytes([src[e], src[e + 1]]);
        if tag == 256 || tag == 257 {
            // Type LONG, count 1, value 100000.
            out[e + 2..e + 4].copy_from_slice(&4u16.to_le_bytes());
            out[e + 8..e + 12].copy_from_slice(&100_000u32.to_le_bytes());
        }
    }
    let p = dir.path().join("huge.tif");
    std::fs::write(&p, out).unwrap_or_else(|e| panic!("{e}"));
    let e = open_err(&[p]);
    // Refused either by the tiff crate (the strips do not match the size) or by the size guard.
    assert!(e.contains("huge.tif") && (e.contains("100000 × 100000") || e.contains("not a readable TIFF")), "{e}");
}
