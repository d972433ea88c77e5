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
