//! Loading Stellarium photo landscapes: decoding, resampling into the 4096 × 2048 panorama and
//! the horizon from the opacity (3600 azimuths), for an 8192 × 4096 spherical PNG and a
//! 4096 × 4096 fisheye PNG written here (a skyline of random heights, opaque below it).
//!
//! `cargo bench -p scenery3d-scene --bench landscape`

use scene::landscape::{load_landscape, LandscapeOptions};
use std::time::Instant;

fn skyline(w: u32, h: u32, f: impl Fn(u32, u32) -> bool) -> image::RgbaImage {
    image::RgbaImage::from_fn(w, h, |x, y| {
        if f(x, y) {
            image::Rgba([(x % 251) as u8, (y % 241) as u8, 90, 255])
        } else {
            image::Rgba([0, 0, 0, 0])
        }
    })
}

fn time(name: &str, dir: &std::path::Path) {
    let opts = LandscapeOptions { texture_dirs: Vec::new(), ..Default::default() };
    let mut times = Vec::new();
    let mut w = 0;
    for _ in 0..3 {
        let t = Instant::now();
        let (l, _) = load_landscape(dir, &opts).unwrap_or_else(|e| panic!("{e}"));
        times.push(t.elapsed().as_secs_f64());
        w = l.panorama.map_or(0, |p| p.width);
    }
    times.sort_by(|a, b| a.total_cmp(b));
    // The decoding alone, for the share of the resampling and the horizon scan.
    let png = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{e}"))
        .flatten()
        .map(|e| e.path())
        .find(|p| p.extension().is_some_and(|x| x == "png"))
        .unwrap_or_else(|| panic!("no png"));
    let t = Instant::now();
    let dec = scene::texture::decode_all(&[scene::source::Located::Disk(png)], opts.texture_limits);
    let decode = t.elapsed().as_secs_f64();
    assert!(dec[0].is_ok());
    println!(
        "{name}: panorama {w} wide; load {:.0} ms (median of 3), of which decoding the PNG {:.0} ms",
        times[1] * 1e3,
        decode * 1e3
    );
}

fn main() {
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let sph = d.path().join("sph");
    let fish = d.path().join("fish");
    for p in [&sph, &fish] {
        std::fs::create_dir_all(p).unwrap_or_else(|e| panic!("{e}"));
    }
    let top = |x: u32| 2048.0 - 200.0 * (1.0 + ((x as f64) * 0.01).sin() * ((x as f64) * 0.0013).cos());
    skyline(8192, 4096, |x, y| y as f64 > top(x)).save(sph.join("p.png")).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(sph.join("landscape.ini"), "[landscape]\nname = S\ntype = spherical\nmaptex = p.png\n")
        .unwrap_or_else(|e| panic!("{e}"));
    skyline(4096, 4096, |x, y| (x as f64 - 2048.0).hypot(y as f64 - 2048.0) > 1700.0)
        .save(fish.join("f.png"))
        .unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(
        fish.join("landscape.ini"),
        "[landscape]\nname = F\ntype = fisheye\nmaptex = f.png\ntexturefov = 180\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    time("spherical 8192×4096", &sph);
    time("fisheye 4096×4096", &fish);
}
