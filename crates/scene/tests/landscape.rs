//! Stellarium landscapes: real ones from Stellarium's repository (Geneva, Zero, the ini files of
//! Moon, Trees, Guéreins) and synthetic ones whose expected panorama and horizon are worked
//! out by hand from Stellarium's formulas (tools/landscape-reference/make_textures.py describes
//! the textures). See tests/data/landscapes/README.md for the sources and licences.

use scene::horizon_line::HorizonLine;
use scene::landscape::export::{export_polygonal, landscape_ini_text, ExportSpec};
use scene::landscape::resolve::{find_and_load, resolve, FoundBy, SearchPath};
use scene::landscape::{load_landscape, HorizonOrigin, Landscape, LandscapeKind, LandscapeOptions, Pressure};
use scene::texture::TextureImage;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/landscapes").join(name)
}

/// Options that do not look at the machine's Stellarium folders.
fn opts() -> LandscapeOptions {
    LandscapeOptions { texture_dirs: Vec::new(), ..Default::default() }
}

fn load(name: &str) -> (Landscape, scene::Warnings) {
    load_landscape(&data(name), &opts()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The panorama pixel toward true azimuth `az` and altitude `alt` (degrees).
fn px(t: &TextureImage, az: f64, alt: f64) -> [u8; 4] {
    let x = ((az / 360.0 * t.width as f64).floor() as u32).min(t.width - 1);
    let y = (((90.0 - alt) / 180.0 * t.height as f64).floor() as u32).min(t.height - 1);
    let i = ((y * t.width + x) * 4) as usize;
    [t.rgba[i], t.rgba[i + 1], t.rgba[i + 2], t.rgba[i + 3]]
}

/// The classical great-circle formula (spherical trigonometry): the latitude at longitude λ of
/// the great circle through (λ1, φ1) and (λ2, φ2):
/// tan φ = (tan φ1 sin(λ2 − λ) + tan φ2 sin(λ − λ1)) / sin(λ2 − λ1).
fn great_circle_alt(a1: f64, h1: f64, a2: f64, h2: f64, a: f64) -> f64 {
    let r = f64::to_radians;
    ((r(h1).tan() * r(a2 - a).sin() + r(h2).tan() * r(a - a1).sin()) / r(a2 - a1).sin()).atan().to_degrees()
}

#[test]
fn geneva_horizon_matches_the_list() {
    let (l, w) = load("geneva");
    assert_eq!(
        w.to_strings(),
        vec![format!(
            "{}:21:1: [location] atmospheric_exinction_coefficient: not a key Stellarium reads (did you mean `atmospheric_extinction_coefficient`?); ignored",
            data("geneva").join("landscape.ini").display()
        )]
    );
    assert_eq!((l.id.as_str(), l.name.as_str(), l.kind), ("geneva", "Geneva", LandscapeKind::Polygonal));
    assert_eq!(l.horizon_source, HorizonOrigin::List);
    assert_eq!(l.horizon.len(), 3600);
    // Values read off horizon_Geneve.txt by hand, at listed azimuths.
    for (az, alt) in [
        (0.0, 2.0),
        (5.0, 1.0),
        (20.0, 0.5),
        (73.0, 2.0),
        (93.0, 3.5),
        (120.0, 4.0),
        (145.0, 4.5),
        (180.0, 2.0),
        (231.0, 1.0),
        (250.0, 2.5),
        (320.0, 3.0),
    ] {
        assert!((l.horizon.altitude_at(az) - alt).abs() < 1e-9, "{az}: {} vs {alt}", l.horizon.altitude_at(az));
    }
    // Between 320° (3°) and 360° (2°): the great-circle edge, by the classical formula.
    let expect = great_circle_alt(320.0, 3.0, 360.0, 2.0, 340.0);
    assert!((l.horizon.altitude_at(340.0) - expect).abs() < 1e-9, "{} vs {expect}", l.horizon.altitude_at(340.0));
    assert!(expect > 2.5, "the great circle bulges above the straight line: {expect}");
    // The fold (211 1.5, 220 1.5, 218 1, 231 1): Stellarium's polygon is ground up to the
    // highest edge, the 211…220 one at 1.5° (a little more on the great circle).
    let top = great_circle_alt(211.0, 1.5, 220.0, 1.5, 219.0);
    assert!(
        (l.horizon.altitude_at(219.0) - top).abs() < 1e-9 && (top - 1.5) > 0.0 && top < 1.51,
        "{}",
        l.horizon.altitude_at(219.0)
    );
    // Colours: sRGB .15,.45,.45 → linear; the line colour .25,.15,.15.
    let lin = |v: f64| ((v + 0.055) / 1.055).powf(2.4) as f32;
    assert!((l.ground_color[0] - lin(0.15)).abs() < 1e-6 && (l.ground_color[2] - lin(0.45)).abs() < 1e-6);
    assert!(l.horizon_line_color.is_some_and(|c| (c[0] - lin(0.25)).abs() < 1e-6));
    assert_eq!(l.minimal_brightness, Some(0.15));
    let loc = l.location.clone().expect("location");
    assert_eq!((loc.latitude_deg, loc.longitude_deg, loc.altitude_m), (Some(46.2), Some(6.15), Some(375.0)));
    assert_eq!(
        (loc.light_pollution, loc.pressure, loc.temperature_c),
        (Some(7), Some(Pressure::FromAltitude), Some(10.0))
    );
    // Geneva spells it "atmospheric_exinction_coefficient": Stellarium ignores it, so do we.
    assert_eq!(loc.extinction_coefficient, None);
    assert!(l.panorama.is_none());
    // The fill: ground_color (sRGB .15,.45,.45 → 38,115,115) below the line, 720 × 360, ½° a
    // row: row y spans 90 − y/2 … 90 − (y+1)/2 degrees. Column 275 is centred on 137.75°,
    // between 130° and 145° at 4.5° (the great circle a little higher): row 171 (4.5…4.0°) is
    // covered, row 170 (5.0…4.5°) by (h − 4.5)/0.5, row 169 not at all.
    let fill = l.panorama_or_fill(720);
    assert_eq!((fill.width, fill.height), (720, 360));
    let at = |x: u32, y: u32| fill.rgba[((y * 720 + x) * 4) as usize..((y * 720 + x) * 4 + 4) as usize].to_vec();
    let h = great_circle_alt(130.0, 4.5, 145.0, 4.5, 137.75);
    assert_eq!(at(275, 171), vec![38, 115, 115, 255]);
    assert_eq!(at(275, 170)[3], ((h - 4.5) / 0.5 * 255.0).round() as u8);
    assert_eq!(at(275, 169)[3], 0);
}

#[test]
fn zero_is_flat_with_cardinal_spikes() {
    let (l, _) = load("zero");
    assert!(l.horizon.altitude_deg.iter().all(|&a| (-1e-12..=0.0100001).contains(&a)), "{}", l.horizon.max_altitude());
    assert_eq!(l.horizon.altitude_at(45.0), 0.0);
    assert_eq!(l.horizon.altitude_at(200.0), 0.0);
    // The 0.01° spikes at 0, 90, 180, 270 (+0.00001° rotation): the samples there are within
    // 0.00001/0.1 of the tip.
    for az in [0.0, 90.0, 180.0, 270.0] {
        assert!((l.horizon.altitude_at(az) - 0.01).abs() < 1e-5, "{az}: {}", l.horizon.altitude_at(az));
    }
}

#[test]
fn spherical_panorama_in_true_azimuths() {
    let (l, w) = load("synth_spherical");
    assert!(w.is_empty(), "{:?}", w.to_strings());
    let p = l.panorama.as_ref().expect("panorama");
    // 360-wide source → 360 × 180, never upsampled.
    assert_eq!((p.width, p.height), (360, 180));
    // angle_rotatez = 30: the image's left edge is at 90° + 30° = 120°; the quarters (red 10°,
    // green 20°, blue 5°, white 0°) span 120–210, 210–300, 300–30, 30–120.
    for (az, colour, top) in [
        (165.0, [255, 0, 0], 10.0),
        (255.0, [0, 255, 0], 20.0),
        (345.0, [0, 0, 255], 5.0),
        (15.0, [0, 0, 255], 5.0),
        (75.0, [255, 255, 255], 0.0),
    ] {
        let below = px(p, az, top - 2.5);
        assert_eq!(below, [colour[0], colour[1], colour[2], 255], "{az} below {top}");
        assert_eq!(px(p, az, top + 2.5)[3], 0, "{az} above {top}");
        // getOpacity samples rows of 1°: opaque from 10.0° (row 80) down; the 0.05° scan finds
        // it within one step.
        let h = l.horizon.altitude_at(az);
        assert!((top - 0.051..=top + 1e-9).contains(&h), "{az}: horizon {h} vs {top}");
    }
    assert_eq!(l.horizon_source, HorizonOrigin::Opacity);
    assert!(l.fog.is_none() && l.illumination.is_none());
}

#[test]
fn fisheye_south_on_top_east_at_right() {
    let (l, _) = load("synth_fisheye");
    let p = l.panorama.as_ref().expect("panorama");
    // 200 px over 180°: 360 · 200 / 180 = 400 wide.
    assert_eq!((p.width, p.height), (400, 200));
    // angle_rotatez = 45: the texture's right (east) is at 135°, its top (south) at 225°, its
    // left (west) at 315°, its bottom (north) at 45°.
    for (az, c) in [(135.0, [255, 0, 0]), (225.0, [0, 255, 0]), (315.0, [0, 0, 255]), (45.0, [255, 255, 255])] {
        assert_eq!(px(p, az, 0.0), [c[0], c[1], c[2], 255], "{az}");
        // Below the texture's circle (−30°: r = 120/90 > 1) the edge colour.
        assert_eq!(px(p, az, -30.0), [c[0], c[1], c[2], 255], "{az} below");
        assert_eq!(px(p, az, 40.0)[3], 0);
    }
    // Sky within r < 0.8: altitude 90 − 0.8·90 = 18°; texels are 0.9° of radius.
    for k in (0..3600).step_by(97) {
        let h = l.horizon.altitude_deg[k];
        assert!((h - 18.0).abs() < 1.0, "{k}: {h}");
    }
}

#[test]
fn old_style_panels_ground_and_tan_mode() {
    let (l, _) = load("synth_old_style");
    let p = l.panorama.as_ref().expect("panorama");
    // Four 64-px panels: 256 × 128.
    assert_eq!((p.width, p.height), (256, 128));
    assert_eq!(l.angle_rotatez_deg, 10.0);
    // decor_angle_rotatez = 10: side0 (red) from 90 + 10 = 100° to 190°, then green, blue,
    // white. Calibrated: panel y = (h + 10)/40; opaque for y ≤ ½ → h ≤ 10°.
    for (az, c) in [(145.0, [255, 0, 0]), (235.0, [0, 255, 0]), (325.0, [0, 0, 255]), (55.0, [255, 255, 255])] {
        assert_eq!(px(p, az, 0.0), [c[0], c[1], c[2], 255], "{az}");
        assert_eq!(px(p, az, 20.0)[3], 0, "{az} above");
        let h = l.horizon.altitude_at(az);
        assert!((9.949..=10.0 + 1e-9).contains(&h), "{az}: {h}");
    }
    // The ground disc at tan(−30°): seen below −30°. At −60° ρ = tan 30°/tan 60° = 1/3; toward
    // the south (Stellarium's +x) the texture's right half (grey 128), toward the north its
    // left half (black). Between −30° and −10° nothing is drawn (a hole, alpha 0).
    assert_eq!(px(p, 180.0, -60.0), [128, 128, 128, 255]);
    assert_eq!(px(p, 0.0, -60.0), [0, 0, 0, 255]);
    assert_eq!(px(p, 90.0, -20.0)[3], 0);

    // tan_mode: y = (tan h − tan(−10°)) / (tan 30° − tan(−10°)) = ½ at
    // h = atan((0.577350 − 0.176327)/2) = atan(0.200512) = 11.338°.
    let d = tempfile::tempdir().expect("tempdir");
    copy_dir(&data("synth_old_style"), d.path());
    let ini = d.path().join("landscape.ini");
    let text = std::fs::read_to_string(&ini).expect("read") + "tan_mode = true\n";
    std::fs::write(&ini, text).expect("write");
    let (t, _) = load_landscape(d.path(), &opts()).expect("loads");
    let h = t.horizon.altitude_at(145.0);
    assert!((h - 11.338).abs() < 0.06, "{h}");
}

#[allow(clippy::expect_used)] // a test helper: a failure is a test failure
fn copy_dir(from: &Path, to: &Path) {
    for e in std::fs::read_dir(from).expect("read_dir").flatten() {
        std::fs::copy(e.path(), to.join(e.file_name())).expect("copy");
    }
}

#[test]
fn stellarium_ini_files_with_stand_in_textures() {
    let (moon, _) = load("moon");
    assert_eq!(moon.kind, LandscapeKind::Spherical);
    let loc = moon.location.as_ref().expect("location");
    assert_eq!(loc.planet, "Moon");
    // +20d11'27" = 20 + 11/60 + 27/3600; +30d46'18"E.
    assert!((loc.latitude_deg.expect("lat") - (20.0 + 11.0 / 60.0 + 27.0 / 3600.0)).abs() < 1e-9);
    assert!((loc.longitude_deg.expect("lon") - (30.0 + 46.0 / 60.0 + 18.0 / 3600.0)).abs() < 1e-9);
    // Stand-in opaque below its middle row: horizon at 0° (within one 0.05° step).
    assert!(moon.horizon.altitude_deg.iter().all(|&h| (-0.051..=1e-9).contains(&h)), "{}", moon.horizon.max_altitude());
    assert_eq!(moon.panorama.as_ref().map(|p| p.width), Some(64));

    let (trees, _) = load("trees");
    assert_eq!(trees.kind, LandscapeKind::Fisheye);
    assert!(trees.fog.is_some() && trees.illumination.is_some());
    let loc = trees.location.as_ref().expect("location");
    assert!((loc.longitude_deg.expect("lon") + (123.0 + 39.0 / 60.0 + 16.0 / 3600.0)).abs() < 1e-9);
    assert_eq!(
        (loc.light_pollution, loc.pressure, loc.extinction_coefficient),
        (Some(7), Some(Pressure::Millibar(1013.0)), Some(0.27))
    );
    assert_eq!(loc.timezone.as_deref(), Some("America/Los_Angeles"));
    // 32 px over 190°: 360·32/190 = 60.6 → 60.
    assert_eq!(trees.panorama.as_ref().map(|p| (p.width, p.height)), Some((60, 30)));

    let (g, w) = load("guereins");
    assert_eq!(g.kind, LandscapeKind::OldStyle);
    let ws = w.to_strings().join("\n");
    assert!(ws.contains("fogtex: texture `fog.png` not found"), "{ws}");
    assert!(ws.contains("calibrated"), "{ws}");
    assert!(g.fog.is_none());
    assert_eq!(g.name, "Guereins");
    // Uncalibrated, not tan_mode: y = (tan h − sin(−22°))/sin 40°, t = 0.005 + 0.995 y; the
    // stand-ins are opaque for t ≤ ½: tan h ≤ 0.4975·0.642788 − 0.374607 → h = −3.137°.
    let h = g.horizon.altitude_at(10.0);
    assert!((h + 3.137).abs() < 0.06, "{h}");
}

#[allow(clippy::expect_used)] // a test helper: a failure is a test failure
fn write_landscape(dir: &Path, ini: &str, files: &[(&str, &str)]) {
    std::fs::write(dir.join("landscape.ini"), ini).expect("write ini");
    for (n, t) in files {
        std::fs::write(dir.join(n), t).expect("write");
    }
}

#[allow(clippy::expect_used)] // a test helper: a failure is a test failure
fn load_err(ini: &str, files: &[(&str, &str)]) -> String {
    let d = tempfile::tempdir().expect("tempdir");
    write_landscape(d.path(), ini, files);
    match load_landscape(d.path(), &opts()) {
        Ok(_) => panic!("loaded: {ini}"),
        Err(e) => e.to_string().replace(&d.path().display().to_string(), "DIR"),
    }
}

#[test]
fn bad_landscapes_are_refused_with_the_place() {
    let poly = "[landscape]\nname = X\ntype = polygonal\npolygonal_horizon_list = h.txt\n";
    let e = load_err(poly, &[("h.txt", "0 1\n90 2\nNaN? 3\n")]);
    assert_eq!(e, "DIR/h.txt:3:1: `NaN?` is not a number in a horizon list");
    let e = load_err(poly, &[("h.txt", "0 1\n90 2.5deg\n")]);
    assert!(e.starts_with("DIR/h.txt:2:4: `2.5deg` is not a number"), "{e}");
    let e = load_err("[landscape]\nname = X\ntype = polygonal\npolygonal_horizon_list = missing.txt\n", &[]);
    assert!(e.starts_with("DIR/landscape.ini:4:26: polygonal_horizon_list `missing.txt` not found"), "{e}");
    let e = load_err("[landscape]\nname = X\ntype = polygonal\n", &[]);
    assert!(e.contains("needs [landscape] polygonal_horizon_list"), "{e}");
    let e = load_err("[landscape]\nname = X\ntype = panoramic\n", &[]);
    assert_eq!(e, "DIR/landscape.ini:3:8: unknown landscape type `panoramic`; Stellarium knows polygonal, spherical, fisheye and old_style");
    let e = load_err("[landscape]\ntype = polygonal\n", &[]);
    assert!(e.contains("name is missing"), "{e}");
    let e = load_err(&format!("{poly}polygonal_horizon_list_mode = azDeg_elevDeg\n"), &[("h.txt", "0 1\n")]);
    assert!(e.starts_with("DIR/landscape.ini:5:31: unknown polygonal_horizon_list_mode `azDeg_elevDeg`"), "{e}");
    let e = load_err("[landscape]\nname = X\ntype = spherical\nmaptex = gone.png\n", &[]);
    assert_eq!(e, "DIR/landscape.ini:4:10: [landscape] maptex: texture `gone.png` not found in DIR");
    let e = load_err("[landscape]\nname = X\ntype = spherical\nmaptex = bad.png\n", &[("bad.png", "not a png")]);
    assert!(e.starts_with("DIR/bad.png: ") && e.contains("named by DIR/landscape.ini:4"), "{e}");
    let old =
        "[landscape]\nname = X\ntype = old_style\nnbsidetex = 1\ntex0 = s.png\nnbside = 1\ndecor_alt_angle = 40\n";
    let e = load_err(&format!("{old}side0 = tex0:0:zero:1:1\n"), &[]);
    assert!(e.starts_with("DIR/landscape.ini:8:9: [landscape] side0: `zero` is not a number"), "{e}");
    let e = load_err(&format!("{old}side0 = tex0:0:0:1\n"), &[]);
    assert!(e.contains("side0: `tex0:0:0:1` is not `texture:x0:y0:x1:y1`"), "{e}");
    let e = load_err(&format!("{old}side0 = tex3:0:0:1:1\n"), &[]);
    assert!(e.contains("must start with tex0…tex0"), "{e}");
    let e = load_err("[landscape]\nname = X\ntype = old_style\nnbsidetex = 2.5\n", &[]);
    assert!(e.starts_with("DIR/landscape.ini:4:13: [landscape] nbsidetex: `2.5` is not a whole number"), "{e}");
    let e = load_err(&format!("{poly}minimal_brightness = dim\n"), &[("h.txt", "0 1\n")]);
    assert!(e.starts_with("DIR/landscape.ini:5:22: [landscape] minimal_brightness: `dim` is not a number"), "{e}");
    let e = load_err(&format!("{poly}[location]\nlatitude = north\n"), &[("h.txt", "0 1\n")]);
    assert!(e.starts_with("DIR/landscape.ini:6:12: [location] latitude:"), "{e}");
}

#[test]
fn a_photo_with_a_list_takes_the_list() {
    let d = tempfile::tempdir().expect("tempdir");
    copy_dir(&data("synth_spherical"), d.path());
    let ini = d.path().join("landscape.ini");
    let text = std::fs::read_to_string(&ini).expect("read")
        + "polygonal_horizon_list = h.txt\npolygonal_angle_rotatez = 10\npolygonal_horizon_list_mode = azDeg_zdDeg\n";
    std::fs::write(&ini, text).expect("write");
    std::fs::write(d.path().join("h.txt"), "0 87\n120 87\n240 87\n").expect("write");
    let (l, _) = load_landscape(d.path(), &opts()).expect("loads");
    assert_eq!(l.horizon_source, HorizonOrigin::List);
    // Zenith distance 87° = altitude 3°, rotated +10°: at 10°, 130°, 250° exactly 3°.
    for az in [10.0, 130.0, 250.0] {
        assert!((l.horizon.altitude_at(az) - 3.0).abs() < 1e-9, "{az}");
    }
    assert!(l.panorama.is_some());
}

#[test]
fn export_reads_back_and_suits_stellarium() {
    let (g, _) = load("geneva");
    let d = tempfile::tempdir().expect("tempdir");
    let out = d.path().join("out");
    let spec = ExportSpec {
        name: "Geneva\nexport",
        author: "test",
        description: "",
        horizon: &g.horizon.resampled(720),
        ground_color: [0.15, 0.45, 0.45],
        minimal_brightness: 0.15,
        location: Some((46.2, 6.15, 375.0)),
    };
    let paths = export_polygonal(&out, &spec).expect("exports");
    assert_eq!(paths, vec![out.join("landscape.ini"), out.join("horizon.txt")]);
    // No temporary files left behind.
    let names: Vec<String> =
        std::fs::read_dir(&out).expect("dir").flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    assert_eq!(names.len(), 2, "{names:?}");
    // Stellarium's reader: lines starting with '#' skipped, the rest split on white space,
    // the first two fields read as numbers; it needs name, type and the list.
    let list = std::fs::read_to_string(out.join("horizon.txt")).expect("read");
    let mut n = 0;
    for line in list.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#')) {
        let f: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(f.len(), 2, "{line}");
        assert!(f[0].parse::<f32>().is_ok() && f[1].parse::<f32>().is_ok(), "{line}");
        n += 1;
    }
    assert_eq!(n, 720);
    let ini = landscape_ini_text(&spec);
    for key in [
        "name = Geneva export\n",
        "type = polygonal\n",
        "polygonal_horizon_list = horizon.txt\n",
        "polygonal_horizon_list_mode = azDeg_altDeg\n",
        "[location]\n",
        "latitude = 46.2000000\n",
    ] {
        assert!(ini.contains(key), "{key} in {ini}");
    }
    // Our own reader: the same horizon (0.001° in the file, 0.00001° rotation).
    let (back, w) = load_landscape(&out, &opts()).expect("reads back");
    assert!(w.is_empty(), "{:?}", w.to_strings());
    assert_eq!(back.name, "Geneva export");
    for k in 0..720 {
        let az = k as f64 * 0.5;
        assert!((back.horizon.altitude_at(az) - spec.horizon.altitude_at(az)).abs() < 2e-3, "{az}");
    }
    assert_eq!(back.location.and_then(|l| l.altitude_m), Some(375.0));
    // Overwriting works (rename over the old file).
    export_polygonal(&out, &ExportSpec { horizon: &HorizonLine::flat(4, 1.0), ..spec.clone() }).expect("again");
    let (again, _) = load_landscape(&out, &opts()).expect("reads back");
    // Four points at 1°: Stellarium joins them by great circles, 1.414° half way.
    let mid = great_circle_alt(0.0, 1.0, 90.0, 1.0, 45.0);
    assert!((again.horizon.altitude_at(45.0) - mid).abs() < 1e-3 && mid > 1.41, "{}", again.horizon.altitude_at(45.0));
}

#[test]
fn resolve_by_path_id_and_name() {
    let d = tempfile::tempdir().expect("tempdir");
    let (r1, r2) = (d.path().join("user"), d.path().join("system"));
    for (root, id, name) in [(&r1, "alpha", "Alpha"), (&r2, "alpha", "Alpha system"), (&r2, "beta", "Beta Site")] {
        std::fs::create_dir_all(root.join(id)).expect("mkdir");
        std::fs::write(root.join(id).join("landscape.ini"), format!("[landscape]\nname = {name}\n")).expect("write");
    }
    let sp = SearchPath { roots: vec![r1.clone(), r2.clone()] };
    let r = resolve("alpha", None, &sp);
    assert_eq!(r.found, Some((r1.join("alpha"), FoundBy::Id)), "the user folder first");
    let r = resolve("Beta Site", None, &sp);
    assert_eq!(r.found, Some((r2.join("beta"), FoundBy::Name)));
    let p = r2.join("beta").join("landscape.ini");
    assert_eq!(resolve(&p.display().to_string(), None, &sp).found, Some((r2.join("beta"), FoundBy::Path)));
    assert_eq!(resolve("beta", Some(&r2), &sp).found, Some((r2.join("beta"), FoundBy::Path)));
    let r = resolve("gamma", None, &sp);
    assert_eq!(r.found, None);
    let msg = r.not_found_message("gamma");
    assert!(msg.contains(&r1.join("gamma/landscape.ini").display().to_string()), "{msg}");
    assert!(msg.contains(&r2.join("gamma/landscape.ini").display().to_string()), "{msg}");
    assert!(msg.contains("name ="), "{msg}");
    assert_eq!(resolve("", None, &sp).found, None);
    // find_and_load: a missing one is a warning, a found but broken one (no type) an error.
    let (none, w) = find_and_load("gamma", None, &sp, &opts()).expect("a warning, not an error");
    assert!(none.is_none() && w.to_strings()[0].contains("landscape `gamma` not found"), "{:?}", w.to_strings());
    assert!(find_and_load("alpha", None, &sp, &opts()).is_err_and(|e| e.to_string().contains("type is missing")));
    let geneva = SearchPath { roots: vec![data("")] };
    let (g, _) = find_and_load("Geneva", None, &geneva, &opts()).expect("loads");
    assert_eq!(g.map(|g| g.id), Some("geneva".to_string()));
}

#[test]
fn old_style_fog_and_lights() {
    let d = tempfile::tempdir().expect("tempdir");
    copy_dir(&data("synth_old_style"), d.path());
    image::RgbaImage::from_pixel(16, 8, image::Rgba([200, 200, 200, 255])).save(d.path().join("fog.png")).expect("png");
    image::RgbaImage::from_pixel(64, 32, image::Rgba([255, 220, 0, 255])).save(d.path().join("l2.png")).expect("png");
    let ini = d.path().join("landscape.ini");
    let text = std::fs::read_to_string(&ini).expect("read")
        + "fogtex = fog.png\nfog = fogtex:0:0:1:1\nfog_angle_shift = -5\nfog_alt_angle = 10\nlight2 = l2.png\n";
    std::fs::write(&ini, text).expect("write");
    let (l, _) = load_landscape(d.path(), &opts()).expect("loads");
    // Calibrated fog: a cylinder from tan(−5°) to tan(5°): the band −5° … 5° all round.
    let fog = l.fog.as_ref().expect("fog");
    for az in [0.0, 100.0, 250.0] {
        assert_eq!(px(fog, az, 0.0), [200, 200, 200, 255], "{az}");
        assert_eq!(px(fog, az, 8.0)[3], 0);
        assert_eq!(px(fog, az, -8.0)[3], 0);
    }
    // light2 belongs to tex2 (blue, 280°–10° with the 10° rotation); the other panels are dark.
    let lights = l.illumination.as_ref().expect("illumination");
    assert_eq!(px(lights, 325.0, 0.0), [255, 220, 0, 255]);
    assert_eq!(px(lights, 145.0, 0.0)[3], 0);
    assert_eq!(px(lights, 325.0, 40.0)[3], 0);
}

#[test]
fn spherical_crop_and_bottom_cap() {
    let d = tempfile::tempdir().expect("tempdir");
    copy_dir(&data("synth_spherical"), d.path());
    let ini = d.path().join("landscape.ini");
    let text = std::fs::read_to_string(&ini).expect("read")
        + "maptex_top = 60\nmaptex_bottom = -30\nbottom_cap_color = 1,0,1\n";
    std::fs::write(&ini, text).expect("write");
    let (l, _) = load_landscape(d.path(), &opts()).expect("loads");
    let p = l.panorama.as_ref().expect("panorama");
    // The 180 rows now span 60° … −30°, ½° a row: the red quarter's skyline (row 80 from the
    // top) is at 60 − 80·½ = 20°, the green one's (row 70) at 25°.
    for (az, top) in [(165.0, 20.0), (255.0, 25.0)] {
        let h = l.horizon.altitude_at(az);
        assert!((top - 0.051..=top + 1e-9).contains(&h), "{az}: {h}");
    }
    // Above maptex_top: sky; below maptex_bottom: the cap colour, opaque.
    assert_eq!(px(p, 165.0, 70.0)[3], 0);
    assert_eq!(px(p, 165.0, -45.0), [255, 0, 255, 255]);
    assert_eq!(px(p, 165.0, -20.0), [255, 0, 0, 255]);
    // maptex_bottom above maptex_top is refused.
    std::fs::write(
        &ini,
        "[landscape]\nname = X\ntype = spherical\nmaptex = pano.png\nmaptex_top = -40\nmaptex_bottom = -20\n",
    )
    .expect("write");
    let e = load_landscape(d.path(), &opts()).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("maptex_top = -40 and maptex_bottom = -20: need −90 ≤ bottom < top ≤ 90"), "{e}");
}

/// The reference horizon of tools/landscape-reference/horizon_refs.py (numpy, the classical
/// great-circle formula, the upper envelope of the edges in file order).
#[allow(clippy::expect_used)] // a test helper: a failure is a test failure
fn reference(name: &str) -> Vec<(f64, f64)> {
    let text = std::fs::read_to_string(data(&format!("{name}_horizon_ref.csv"))).expect("reference");
    text.lines()
        .skip(1)
        .map(|l| {
            let (a, h) = l.split_once(',').expect("two columns");
            (a.parse().expect("azimuth"), h.parse().expect("altitude"))
        })
        .collect()
}

#[test]
fn polygonal_horizons_match_the_independent_script() {
    for name in ["geneva", "zero"] {
        let (l, _) = load(name);
        let r = reference(name);
        assert_eq!(r.len(), l.horizon.len());
        let worst = r
            .iter()
            .enumerate()
            .map(|(k, &(az, h))| {
                assert!((l.horizon.azimuth_deg(k) - az).abs() < 1e-9);
                (l.horizon.altitude_deg[k] - h).abs()
            })
            .fold(0.0f64, f64::max);
        assert!(worst < 1e-6, "{name}: worst difference {worst}°");
    }
}

/// Mutated copies of real files (bytes flipped, lines cut, numbers huge): every load ends in a
/// landscape or an error, never a panic, and errors name a file.
#[test]
fn hostile_mutations_never_panic() {
    let d = tempfile::tempdir().expect("tempdir");
    let ini0 = std::fs::read(data("synth_old_style").join("landscape.ini")).expect("ini");
    let list0 = std::fs::read(data("geneva").join("horizon_Geneve.txt")).expect("list");
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let specials: [&[u8]; 8] = [b"1e308", b"-0", b"nan", b"99999999999", b"\xff\xfe", b"=", b"[", b"\n"];
    for round in 0..200 {
        let sub = d.path().join(format!("r{round}"));
        std::fs::create_dir_all(&sub).expect("mkdir");
        for i in 0..4 {
            std::fs::copy(data("synth_old_style").join(format!("side{i}.png")), sub.join(format!("side{i}.png")))
                .expect("copy");
        }
        let mutate = |src: &[u8], next: &mut dyn FnMut() -> u64| {
            let mut v = src.to_vec();
            for _ in 0..(1 + next() % 6) {
                let at = (next() as usize) % v.len().max(1);
                match next() % 3 {
                    0 => v[at] = (next() & 0xFF) as u8,
                    1 => v.truncate(at),
                    _ => {
                        let s = specials[(next() % specials.len() as u64) as usize];
                        v.splice(at..at, s.iter().copied());
                    }
                }
            }
            v
        };
        let (ini, list) = if round % 2 == 0 {
            (mutate(&ini0, &mut next), list0.clone())
        } else {
            let poly = b"[landscape]\nname = P\ntype = polygonal\npolygonal_horizon_list = h.txt\n".to_vec();
            (poly, mutate(&list0, &mut next))
        };
        std::fs::write(sub.join("landscape.ini"), ini).expect("write");
        std::fs::write(sub.join("h.txt"), list).expect("write");
        let opts = LandscapeOptions { horizon_samples: 360, ..opts() };
        if let Err(e) = load_landscape(&sub, &opts) {
            assert!(e.to_string().contains(&sub.display().to_string()), "{e}");
        }
    }
}
