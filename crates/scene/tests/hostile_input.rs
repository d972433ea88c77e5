//! Hostile inputs generated at run time (too big to check in): each one must load, or fail
//! with a message naming the file and the place, in time and memory linear in its size.

use scene::source::SceneRoot;
use scene::{load_scene, LoadOptions, Scene, SceneSource};
use std::fmt::Write as _;
use std::path::Path;

fn load_obj_text(dir: &Path, name: &str, text: &str) -> Result<Scene, String> {
    std::fs::write(dir.join(name), text).unwrap_or_else(|e| panic!("write {name}: {e}"));
    load_scene(SceneSource::ModelFile(SceneRoot::Dir(dir.to_path_buf()), name.to_string()), &LoadOptions::default())
        .map_err(|e| e.to_string())
}

#[test]
fn identical_triangles_build_a_bounded_heightmap() {
    // 200 000 copies of one large triangle (issue 14: the count of (triangle, cell) pairs
    // overflowed a u32 and the heightmap indexing panicked).
    let d = tempfile::tempdir().expect("tempdir");
    let mut t = String::from("v 0 0 0\nv 1000 0 0\nv 0 1000 5\n");
    for _ in 0..200_000 {
        t.push_str("f 1 2 3\n");
    }
    let s = load_obj_text(d.path(), "same.obj", &t).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.mesh.triangle_count(), 200_000);
    assert_eq!(s.heightmap.triangle_count(), 200_000);
    assert!(s.heightmap.cell_entries() <= 4 * 200_000, "{}", s.heightmap.cell_entries());
    assert!((s.heightmap.height(100.0, 100.0) - 0.5).abs() < 1e-3);
}

#[test]
fn terrain_with_stacked_floors_builds_a_bounded_heightmap() {
    // A 150² terrain and 5 000 stacked floor quads over it (issue 14: 34 s and 1.8 GiB).
    let d = tempfile::tempdir().expect("tempdir");
    let g = 150usize;
    let mut t = String::new();
    for j in 0..=g {
        for i in 0..=g {
            let _ = writeln!(t, "v {i} {j} {}", (i + j) % 3);
        }
    }
    for j in 0..g {
        for i in 0..g {
            let a = j * (g + 1) + i + 1;
            let _ = writeln!(t, "f {a} {} {} {}", a + 1, a + g + 2, a + g + 1);
        }
    }
    let first = (g + 1) * (g + 1);
    for k in 0..5000 {
        let z = 10.0 + k as f64 * 0.01;
        let _ = writeln!(t, "v 0 0 {z}\nv {g} 0 {z}\nv {g} {g} {z}\nv 0 {g} {z}");
        let b = first + 4 * k + 1;
        let _ = writeln!(t, "f {b} {} {} {}", b + 1, b + 2, b + 3);
    }
    let s = load_obj_text(d.path(), "floors.obj", &t).unwrap_or_else(|e| panic!("{e}"));
    let tris = s.heightmap.triangle_count();
    assert_eq!(tris, 2 * g * g + 2 * 5000);
    assert!(s.heightmap.cell_entries() <= 4 * tris, "{}", s.heightmap.cell_entries());
    assert!((s.heightmap.height(20.5, 30.5) - (10.0 + 4999.0 * 0.01)).abs() < 1e-3);
}

#[test]
fn a_million_corner_convex_face_loads() {
    // Issue 14: ear clipping was O(n²) even for convex faces; this face never finished.
    let d = tempfile::tempdir().expect("tempdir");
    let n = 1_000_000usize;
    let mut t = String::with_capacity(n * 40);
    for i in 0..n {
        let a = i as f64 / n as f64 * std::f64::consts::TAU;
        let _ = writeln!(t, "v {:.6} {:.6} 0", 500.0 * a.cos(), 500.0 * a.sin());
    }
    t.push('f');
    for i in 1..=n {
        let _ = write!(t, " {i}");
    }
    t.push('\n');
    let s = load_obj_text(d.path(), "disc.obj", &t).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.mesh.triangle_count(), n - 2);
}

#[test]
fn a_face_past_the_corner_limit_is_an_error_with_its_place() {
    let d = tempfile::tempdir().expect("tempdir");
    let n = scene::obj::MAX_FACE_CORNERS + 1;
    let mut t = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\nf");
    let mut col = 2usize;
    let mut last_col = 0;
    for i in 0..n {
        t.push_str(" 1");
        col += 2;
        if i + 1 == n {
            last_col = col - 1;
        }
    }
    t.push('\n');
    let e = load_obj_text(d.path(), "long.obj", &t).expect_err("refused");
    assert!(
        e.contains(&format!("long.obj:4:{last_col}: face with more than 4194304 corners")),
        "{}",
        &e[..e.len().min(300)]
    );
}

/// Writes a scene folder: a minimal scenery3d.ini naming `model.obj`, and the given files.
fn scene_folder(dir: &Path, files: &[(&str, &[u8])]) {
    let ini = "[model]\nname = Test\nscenery = model.obj\n[location]\nlatitude = 48\nlongitude = 16\n";
    std::fs::write(dir.join("scenery3d.ini"), ini).unwrap_or_else(|e| panic!("write ini: {e}"));
    for (name, bytes) in files {
        let p = dir.join(name);
        if let Some(parent) = p.parent() {
            std::fs::create_dir_all(parent).unwrap_or_else(|e| panic!("mkdir {}: {e}", parent.display()));
        }
        std::fs::write(&p, bytes).unwrap_or_else(|e| panic!("write {name}: {e}"));
    }
}

fn load_folder(dir: &Path, opts: &LoadOptions) -> Result<Scene, String> {
    load_scene(SceneSource::Folder(SceneRoot::Dir(dir.to_path_buf())), opts).map_err(|e| e.to_string())
}

const TRIANGLE: &[u8] = b"mtllib model.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl m\nf 1/1 2/1 3/1\n";

#[test]
fn messages_name_the_file_once_and_say_why_a_folder_cannot_be_read() {
    let d = tempfile::tempdir().expect("tempdir");
    scene_folder(
        d.path(),
        &[("model.obj", TRIANGLE), ("model.mtl", b"newmtl m\nmap_Kd junk.png\n"), ("junk.png", b"\x89PNG\r\n\x1a\nno")],
    );
    let s = load_folder(d.path(), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let w = s.warnings.to_strings();
    let junk = w.iter().find(|x| x.contains("junk.png")).unwrap_or_else(|| panic!("{w:#?}"));
    assert_eq!(junk.matches("junk.png").count(), 1, "{junk}");
    assert!(junk.starts_with(&format!("{}: cannot decode", d.path().join("junk.png").display())), "{junk}");
    // A folder that cannot be listed says why, not "no scenery3d.ini".
    let gone = d.path().join("no-such-folder");
    let e = load_folder(&gone, &LoadOptions::default()).expect_err("no folder");
    assert!(e.contains("No such file or directory (os error 2)") && !e.contains("no scenery3d.ini"), "{e}");
    assert_eq!(e.matches("os error").count(), 1, "{e}");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let locked = d.path().join("locked");
        std::fs::create_dir(&locked).expect("mkdir");
        scene_folder(&locked, &[("model.obj", TRIANGLE)]);
        std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o000)).expect("chmod");
        // Root reads it anyway: then there is nothing to check.
        if std::fs::read_dir(&locked).is_err() {
            let e = load_folder(&locked, &LoadOptions::default()).expect_err("locked");
            assert!(e.contains("Permission denied") && !e.contains("no scenery3d.ini"), "{e}");
        }
        std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o755)).expect("chmod back");
    }
}

#[test]
fn an_ini_naming_a_model_outside_its_folder_is_refused() {
    let top = tempfile::tempdir().expect("tempdir");
    let root = top.path().join("scene");
    std::fs::create_dir(&root).expect("mkdir");
    std::fs::write(top.path().join("model.obj"), TRIANGLE).expect("write");
    let long = "x".repeat(300);
    for (scenery, quoted) in
        [("../model.obj", "../model.obj".to_string()), (&*format!("/{long}.obj"), format!("/{}…", "x".repeat(79)))]
    {
        let ini = format!("[model]\nname = T\nscenery = {scenery}\n[location]\nlatitude = 1\nlongitude = 2\n");
        std::fs::write(root.join("scenery3d.ini"), ini).expect("write");
        let e = load_folder(&root, &LoadOptions::default()).expect_err("refused");
        assert!(e.contains(&format!("scenery3d.ini:3: scenery file `{quoted}` is outside the scene folder")), "{e}");
        assert!(!e.contains(&long), "quotes at most 80 characters: {e}");
    }
    std::fs::write(
        root.join("scenery3d.ini"),
        "[model]\nscenery = ../model.obj\n[location]\nlatitude = 1\nlongitude = 2\n",
    )
    .expect("write");
    let opts = LoadOptions { allow_outside_paths: true, ..Default::default() };
    let s = load_folder(&root, &opts).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.mesh.triangle_count(), 1);
}

#[test]
fn large_textures_are_downscaled_while_decoding_within_one_budget() {
    // Issue 14: six 16384² PNGs took 6.1 GiB. Here a 16384 × 2048 PNG (128 MiB decoded at full
    // size) loads with a decoder allocation limit of 32 MiB: it is downscaled row by row to the
    // GPU's 8192 and never exists at full size; the budget then halves the largest again.
    let d = tempfile::tempdir().expect("tempdir");
    let wide = image::RgbImage::from_fn(16384, 2048, |x, _| image::Rgb([(x % 2 * 200) as u8, 50, 50]));
    wide.save(d.path().join("wide.png")).expect("save");
    image::RgbImage::from_pixel(256, 256, image::Rgb([9, 9, 9])).save(d.path().join("small.png")).expect("save");
    scene_folder(d.path(), &[("model.obj", TRIANGLE), ("model.mtl", b"newmtl m\nmap_Kd wide.png\nmap_Ke small.png\n")]);
    let mut opts = LoadOptions::default();
    opts.texture_limits.max_alloc = 32 << 20;
    let s = load_folder(d.path(), &opts).unwrap_or_else(|e| panic!("{e}"));
    let w = s.warnings.to_strings();
    let t = &s.textures[0];
    assert_eq!((t.width, t.height, t.source_size), (8192, 1024, [16384, 2048]), "{w:#?}");
    assert_eq!(t.downscaled, Some(scene::texture::Downscale::GpuLimit));
    assert_eq!(&t.rgba[..4], &[100, 50, 50, 255], "pairs of columns averaged");
    assert!(
        w.iter()
            .any(|x| x
                .ends_with("wide.png: 16384×2048 texture downscaled to 8192×1024 (the GPU's largest texture is 8192)")),
        "{w:#?}"
    );
    assert_eq!((s.textures[1].width, s.textures[1].downscaled), (256, None));
    // A 4 MiB budget for both: the wide one is halved until the two fit.
    opts.texture_limits.budget_bytes = 4 << 20;
    let s = load_folder(d.path(), &opts).unwrap_or_else(|e| panic!("{e}"));
    let total: usize = s.textures.iter().map(|t| t.rgba.len()).sum();
    assert!(total <= 4 << 20, "{total}");
    assert_eq!(s.textures[0].downscaled, Some(scene::texture::Downscale::Budget));
    assert_eq!(s.textures[0].width, 2048);
    assert!(s.warnings.to_strings().iter().any(|x| x.contains("would exceed the texture budget of 4 MiB")));
}
