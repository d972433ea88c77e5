//! A whole scene folder (tests/data/scenes/mini): transforms, ground, start view, paths with
//! backslashes, spaces and the wrong case, a gzipped model, materials, viewpoints and
//! descriptions. The expected numbers are worked out by hand in the comments from the ini.

use scene::discover::{list_scenes, resolve_scene_arg};
use scene::scene_info::GroundSpec;
use scene::source::SceneRoot;
use scene::{load_scene, LoadOptions, SceneSource};
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/scenes/mini")
}

fn load(lang: Option<&str>) -> scene::Scene {
    let opts = LoadOptions { language: lang.map(str::to_string), ..Default::default() };
    load_scene(SceneSource::Folder(SceneRoot::Dir(dir())), &opts).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: [f32; 3], b: [f64; 3]) -> bool {
    (0..3).all(|i| (a[i] as f64 - b[i]).abs() < 1e-5)
}

#[test]
fn mini_scene_loads_as_written() {
    let s = load(Some("en"));
    assert!(s.warnings.is_empty(), "{:#?}", s.warnings.to_strings());
    assert_eq!(s.info.name, "Mini test scene");
    assert_eq!(s.info.author, "scenery3d tests", "quotes removed");
    assert_eq!(s.info.shadow_distance, 500.0, "clamped to camFarZ");
    assert_eq!(s.info.ground, GroundSpec::File("ground.obj".into()));
    assert_eq!(s.mesh.objects.iter().map(|o| o.name.as_str()).collect::<Vec<_>>(), ["Wall", "Pane"]);
    assert_eq!((s.mesh.vertices.len(), s.mesh.triangle_count(), s.mesh.groups.len()), (7, 3, 2));

    // world = Rz(−10°) · (lift 5 m) · XZY(x, y, z) = Rz(−10°)(x, −z, y + 5).
    // Rz(−θ)(x, y) = (x cos θ + y sin θ, −x sin θ + y cos θ).
    let (c, sn) = (10f64.to_radians().cos(), 10f64.to_radians().sin());
    let world = |x: f64, y: f64, z: f64| {
        let (wx, wy, wz) = (x, -z, y + 5.0);
        [wx * c + wy * sn, -wx * sn + wy * c, wz]
    };
    let pos: Vec<[f32; 3]> = s.mesh.vertices.iter().map(|v| v.position).collect();
    for model in [(-1.0, 0.0, 0.0), (1.0, 3.0, 0.0), (3.0, 1.0, 0.0)] {
        let w = world(model.0, model.1, model.2);
        assert!(pos.iter().any(|p| close(*p, w)), "{model:?} → {w:?} not in {pos:?}");
    }
    // The file normal +z (model) becomes −y after XZY, then turns by −10°: (−sin 10°, −cos 10°, 0).
    let wall = &s.mesh.vertices[s.mesh.indices[s.mesh.groups[0].index_range()][0] as usize];
    assert!(close(wall.normal, [-sn, -c, 0.0]), "{:?}", wall.normal);
    assert_eq!(s.mesh.bounds.min[2], 5.0);
    assert_eq!(s.mesh.bounds.max[2], 8.0);

    // Materials: the texture is found at textures/stone.PNG for ..\TEXTURES\Stone.png.
    let stone = &s.materials[s.mesh.groups[0].material];
    assert_eq!(stone.name, "Stone");
    let t = &s.textures[stone.map_kd.expect("texture loaded")];
    assert!(t.path.ends_with("textures/stone.PNG"), "{}", t.path);
    assert_eq!((t.width, t.height, &t.rgba[..4]), (4, 4, &[200u8, 100, 50, 255][..]));
    let glass = &s.materials[s.mesh.groups[1].material];
    assert!(glass.traits.has_transparency && glass.d == 0.5);

    // Ground: the 20 m square at world z = 5, also the height outside it (its lowest z).
    assert_eq!(s.heightmap.height(0.0, 0.0), 5.0);
    assert_eq!(s.heightmap.height(50.0, 0.0), 5.0);
    // Start: grid (1005, 2000) is 5 m grid-east of the origin: world Rz(−10°)(5, 0).
    let [x, y, z] = s.start.feet_world;
    assert!((x - 5.0 * c).abs() < 1e-9 && (y + 5.0 * sn).abs() < 1e-9 && z == 5.0, "{:?}", s.start);
    assert_eq!((s.start.eye_height, s.start.az_alt_fov), (1.5, [90.0, 5.0, 70.0]));
    // altitude = from_model: centre of the model's z range (5..8) + orig_H 300.
    assert_eq!(s.altitude_m, Some(306.5));
    let loc = s.info.location.as_ref().expect("location");
    assert!((loc.lat_deg - (48.0 + 31.0 / 60.0 + 30.4 / 3600.0)).abs() < 1e-12);
    assert_eq!(loc.lon_deg, -16.5);
    assert_eq!(s.viewpoints.len(), 1);
    assert_eq!(s.viewpoints[0].eye_height, 1.6);
    assert_eq!(s.description_html.trim(), "<p>English description</p>");
}

#[test]
fn description_follows_the_language() {
    assert_eq!(load(Some("de_AT.UTF-8")).description_html.trim(), "<p>Deutsche Beschreibung</p>");
    assert_eq!(load(Some("fr")).description_html.trim(), "<p>English description</p>", "falls back to English");
    // The same without loading the model (the viewer's scene list).
    let only = |lang: &str| {
        let opts = LoadOptions { language: Some(lang.to_string()), ..Default::default() };
        scene::load_description(SceneSource::Folder(SceneRoot::Dir(dir())), &opts).unwrap_or_else(|e| panic!("{e}"))
    };
    assert_eq!(only("de").trim(), "<p>Deutsche Beschreibung</p>");
    assert_eq!(only("fr").trim(), "<p>English description</p>");
    let none =
        scene::load_description(SceneSource::Folder(SceneRoot::Dir(dir().join("models"))), &LoadOptions::default());
    assert!(none.is_err_and(|e| e.to_string().contains("scenery3d.ini")), "a folder without scenery3d.ini");
}

#[test]
fn scene_arguments_and_listing() {
    let folder = dir();
    let ini = folder.join("scenery3d.ini");
    for arg in [folder.display().to_string(), ini.display().to_string()] {
        let s = load_scene(resolve_scene_arg(Some(&arg)).expect("resolves"), &LoadOptions::default()).expect("loads");
        assert_eq!(s.info.name, "Mini test scene");
    }
    let bare = folder.join("ground.obj");
    let s =
        load_scene(resolve_scene_arg(Some(&bare.display().to_string())).expect("resolves"), &LoadOptions::default())
            .expect("loads");
    assert_eq!(s.mesh.triangle_count(), 2);
    assert_eq!(s.info.name, "ground");
    let e = resolve_scene_arg(Some("no-such-scene-anywhere")).expect_err("unknown id").to_string();
    assert!(e.starts_with("no-such-scene-anywhere: no such file, folder or scene id"), "{e}");
    assert!(e.contains("goseck"), "lists the known ids: {e}");
    let listed = list_scenes(&[folder.parent().expect("parent").to_path_buf()], true);
    let ids: Vec<&str> = listed.iter().map(|e| e.id.as_str()).collect();
    assert_eq!(ids, ["mini", "goseck"]);
    assert_eq!(listed[0].name, "Mini test scene");
}
