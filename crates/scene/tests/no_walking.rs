//! `LoadOptions::no_walking` (what `scenery3d info --json` loads with): no heightmap is made of a
//! scenery that is its own ground, and nothing else changes — the mesh, the warnings and the
//! start view are those of the ordinary load. The start heights are checked against the plane
//! the terrain is made of (worked out by hand below), not only against the other load.

use scene::source::SceneRoot;
use scene::{load_scene, LoadOptions, Scene, SceneSource};
use std::fmt::Write as _;
use std::path::Path;

/// The terrain's height: the plane z = 5 + 0.1 x + 0.2 y (a plane, so every triangle of the
/// grid lies in it and the height anywhere over the grid is this, up to f32 rounding).
fn plane(x: f64, y: f64) -> f64 {
    5.0 + 0.1 * x + 0.2 * y
}

/// A 40 × 30 m grid of 1 m quads over the plane, cut into 6 objects with 3 materials (so the
/// start scan's group selection matters), plus a floor quad 2 m above the plane at x, y in
/// [30, 32] (the highest triangle wins).
fn terrain() -> String {
    let (nx, ny) = (40usize, 30usize);
    let mut t = String::from("mtllib none.mtl\n");
    for j in 0..=ny {
        for i in 0..=nx {
            let _ = writeln!(t, "v {i} {j} {}", plane(i as f64, j as f64));
        }
    }
    for j in 0..ny {
        if j % 5 == 0 {
            let _ = writeln!(t, "o band{}\nusemtl m{}", j / 5, j % 3);
        }
        for i in 0..nx {
            let a = j * (nx + 1) + i + 1;
            let _ = writeln!(t, "f {a} {} {} {}", a + 1, a + nx + 2, a + nx + 1);
        }
    }
    let _ = writeln!(t, "o floor\nusemtl m0");
    let n = (nx + 1) * (ny + 1);
    for (x, y) in [(30.0, 30.0), (32.0, 30.0), (32.0, 32.0), (30.0, 32.0)] {
        let _ = writeln!(t, "v {x} {y} {}", plane(x, y) + 2.0);
    }
    let _ = writeln!(t, "f {} {} {} {}", n + 1, n + 2, n + 3, n + 4);
    t
}

fn load(dir: &Path, source: &str, no_walking: bool) -> Scene {
    let src = if source.ends_with(".obj") {
        SceneSource::ModelFile(SceneRoot::Dir(dir.to_path_buf()), source.to_string())
    } else {
        SceneSource::Folder(SceneRoot::Dir(dir.join(source)))
    };
    load_scene(src, &LoadOptions { no_walking, ..Default::default() }).unwrap_or_else(|e| panic!("{e}"))
}

/// Everything but the heightmap is the same with and without `no_walking`.
fn assert_same_but_ground(a: &Scene, b: &Scene) {
    assert_eq!(a.mesh.vertices, b.mesh.vertices);
    assert_eq!(a.mesh.indices, b.mesh.indices);
    assert_eq!(a.mesh.groups, b.mesh.groups);
    assert_eq!(a.mesh.bounds, b.mesh.bounds);
    assert_eq!(a.warnings.to_strings(), b.warnings.to_strings());
    assert_eq!(a.start, b.start);
    assert_eq!(a.heightmap.null_height(), b.heightmap.null_height());
}

#[test]
fn a_bare_model_loads_the_same_without_its_heightmap() {
    let d = tempfile::tempdir().expect("tempdir");
    std::fs::write(d.path().join("terrain.obj"), terrain()).expect("write");
    let walk = load(d.path(), "terrain.obj", false);
    let info = load(d.path(), "terrain.obj", true);
    assert_same_but_ground(&walk, &info);
    // The start is the centre of the model's box (x 0..40, y 0..32): (20, 16), on the plane.
    let [x, y, z] = info.start.feet_world;
    assert_eq!((x, y), (20.0, 16.0));
    assert!((z - plane(20.0, 16.0)).abs() < 1e-4, "{z}");
    // Without walking the heightmap holds nothing; with it, the terrain and the floor.
    assert_eq!(info.heightmap.triangle_count(), 0);
    assert_eq!(info.heightmap.height(31.0, 31.0), info.heightmap.null_height());
    assert_eq!(walk.heightmap.triangle_count(), 40 * 30 * 2 + 2);
    assert!((walk.heightmap.height(31.0, 31.0) as f64 - (plane(31.0, 31.0) + 2.0)).abs() < 1e-4);
}

#[test]
fn a_scene_folder_start_on_the_floor_and_off_the_model() {
    let d = tempfile::tempdir().expect("tempdir");
    for (name, start) in [("on_floor", [31.5, 30.5]), ("off_model", [-50.0, 10.0]), ("edge", [40.0, 0.0])] {
        let dir = d.path().join(name);
        std::fs::create_dir(&dir).expect("mkdir");
        std::fs::write(dir.join("terrain.obj"), terrain()).expect("write");
        let ini = format!(
            "[model]\nname = {name}\nscenery = terrain.obj\nobj_order = XYZ\n\n[coord]\n\
             grid_name = local\norig_E = 0\norig_N = 0\norig_H = 0\nstart_E = {}\nstart_N = {}\n",
            start[0], start[1]
        );
        std::fs::write(dir.join("scenery3d.ini"), ini).expect("write");
        let walk = load(d.path(), name, false);
        let info = load(d.path(), name, true);
        assert_same_but_ground(&walk, &info);
        let [x, y, z] = info.start.feet_world;
        let want = match name {
            "on_floor" => plane(x, y) + 2.0,
            // Off the model: the null height, the lowest z of the model (its corner at 0, 0).
            "off_model" => plane(0.0, 0.0),
            _ => plane(40.0, 0.0),
        };
        assert!((z - want).abs() < 1e-4, "{name}: {z} against {want}");
    }
}

#[test]
fn a_separate_ground_file_is_still_made_into_a_heightmap() {
    let d = tempfile::tempdir().expect("tempdir");
    let dir = d.path().join("with_ground");
    std::fs::create_dir(&dir).expect("mkdir");
    std::fs::write(dir.join("terrain.obj"), terrain()).expect("write");
    std::fs::write(dir.join("ground.obj"), "v -100 -100 1\nv 100 -100 1\nv 100 100 1\nv -100 100 1\nf 1 2 3 4\n")
        .expect("write");
    let ini = "[model]\nname = g\nscenery = terrain.obj\nground = ground.obj\nobj_order = XYZ\n\n[coord]\n\
               grid_name = local\norig_E = 0\norig_N = 0\norig_H = 0\n";
    std::fs::write(dir.join("scenery3d.ini"), ini).expect("write");
    let walk = load(d.path(), "with_ground", false);
    let info = load(d.path(), "with_ground", true);
    assert_same_but_ground(&walk, &info);
    assert_eq!(info.heightmap.triangle_count(), 2);
    assert_eq!(info.heightmap.height(0.0, 0.0), 1.0);
    assert_eq!(info.start.feet_world[2], 1.0);
}
