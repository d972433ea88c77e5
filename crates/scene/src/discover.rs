//! Finding scenes: the search path of CONVENTIONS.md and the SCENE argument of the command line.

use crate::builtin;
use crate::diag::{Error, Result, Warnings};
use crate::ini::Ini;
use crate::scene::SceneSource;
use crate::source::{EmbeddedScene, SceneRoot};
use std::path::{Path, PathBuf};

/// The scene search path: `SCENERY3D_PATH` (colon separated), `$XDG_DATA_HOME/scenery3d/scenes`
/// (default `~/.local/share/scenery3d/scenes`), `~/.stellarium/scenery3d`. The built-in scenes
/// come after these.
pub fn search_path() -> Vec<PathBuf> {
    let mut v = Vec::new();
    if let Ok(p) = std::env::var("SCENERY3D_PATH") {
        v.extend(p.split(':').filter(|s| !s.is_empty()).map(PathBuf::from));
    }
    let home = std::env::var_os("HOME").map(PathBuf::from);
    match std::env::var_os("XDG_DATA_HOME").filter(|s| !s.is_empty()) {
        Some(x) => v.push(PathBuf::from(x).join("scenery3d/scenes")),
        None => {
            if let Some(h) = &home {
                v.push(h.join(".local/share/scenery3d/scenes"));
            }
        }
    }
    if let Some(h) = &home {
        v.push(h.join(".stellarium/scenery3d"));
    }
    v
}

/// A scene found on the search path (or built in).
#[derive(Debug, Clone, serde::Serialize)]
pub struct SceneEntry {
    /// The id (folder name) used to open it.
    pub id: String,
    /// `[model] name`.
    pub name: String,
    /// `[model] author`.
    pub author: String,
    /// The folder, or `builtin:ID`.
    pub path: String,
}

fn entry_from_ini(id: String, path: String, bytes: &[u8], file: &str) -> SceneEntry {
    let mut w = Warnings::default();
    let ini = Ini::parse(file, bytes, &mut w);
    let get = |k: &str| ini.get("model", k).map(|e| e.value.clone()).unwrap_or_default();
    SceneEntry { id, name: get("name"), author: get("author"), path }
}

/// Lists the scenes in `dirs` (each sub-folder holding a scenery3d.ini, or the folder itself),
/// followed by the built-in scenes when `with_builtin`. Unreadable folders are skipped.
pub fn list_scenes(dirs: &[PathBuf], with_builtin: bool) -> Vec<SceneEntry> {
    let mut out = Vec::new();
    for d in dirs {
        let ini = d.join("scenery3d.ini");
        if let Ok(b) = std::fs::read(&ini) {
            let id = d.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            out.push(entry_from_ini(id, d.display().to_string(), &b, &ini.display().to_string()));
            continue;
        }
        let Ok(rd) = std::fs::read_dir(d) else { continue };
        let mut subs: Vec<PathBuf> = rd.filter_map(|e| e.ok()).map(|e| e.path()).filter(|p| p.is_dir()).collect();
        subs.sort();
        for s in subs {
            let ini = s.join("scenery3d.ini");
            if let Ok(b) = std::fs::read(&ini) {
                let id = s.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                out.push(entry_from_ini(id, s.display().to_string(), &b, &ini.display().to_string()));
            }
        }
    }
    if with_builtin {
        for e in builtin::SCENES {
            let ini = e.files.iter().find(|(n, _)| *n == "scenery3d.ini").map(|(_, b)| *b).unwrap_or(b"");
            out.push(entry_from_ini(
                e.id.to_string(),
                format!("builtin:{}", e.id),
                ini,
                &format!("builtin:{}/scenery3d.ini", e.id),
            ));
        }
    }
    out
}

fn builtin_by_id(id: &str) -> Option<&'static EmbeddedScene> {
    let id = id.strip_prefix("builtin:").unwrap_or(id);
    builtin::SCENES.iter().copied().find(|e| e.id == id)
}

/// Turns a SCENE argument into a source: a scene folder, a path to its scenery3d.ini, a bare
/// model file (`.obj`, `.obj.gz`, `.gltf`, `.glb`, `.ply`, `.ply.gz`), a scene id on the search
/// path, or `builtin:ID`; `None` = the built-in default scene.
pub fn resolve_scene_arg(arg: Option<&str>) -> Result<SceneSource> {
    let Some(arg) = arg else {
        return Ok(SceneSource::Folder(SceneRoot::Embedded(builtin::DEFAULT)));
    };
    if let Some(e) = arg.strip_prefix("builtin:").and_then(builtin_by_id) {
        return Ok(SceneSource::Folder(SceneRoot::Embedded(e)));
    }
    let p = Path::new(arg);
    if p.is_dir() {
        return Ok(SceneSource::Folder(SceneRoot::Dir(p.to_path_buf())));
    }
    if p.is_file() {
        let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let lower = name.to_ascii_lowercase();
        let dir = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new(".")).to_path_buf();
        if lower == "scenery3d.ini" {
            return Ok(SceneSource::Folder(SceneRoot::Dir(dir)));
        }
        if crate::model_file::ModelFormat::of(&lower).is_some() {
            return Ok(SceneSource::ModelFile(SceneRoot::Dir(dir), name));
        }
        return Err(Error::at(
            arg,
            None,
            None,
            "not a scene: expected a scene folder, its scenery3d.ini, or a model file (.obj, .obj.gz, .gltf, .glb, \
             .ply, .ply.gz)",
        ));
    }
    // A scene id on the search path, then the built-in ones.
    for d in search_path() {
        let cand = d.join(arg);
        if cand.join("scenery3d.ini").is_file() {
            return Ok(SceneSource::Folder(SceneRoot::Dir(cand)));
        }
    }
    if let Some(e) = builtin_by_id(arg) {
        return Ok(SceneSource::Folder(SceneRoot::Embedded(e)));
    }
    let ids: Vec<String> = list_scenes(&search_path(), true).into_iter().map(|e| e.id).collect();
    Err(Error::at(
        arg,
        None,
        None,
        format!(
            "no such file, folder or scene id (known scene ids: {}; the search path is SCENERY3D_PATH, \
             $XDG_DATA_HOME/scenery3d/scenes, ~/.stellarium/scenery3d)",
            ids.join(", ")
        ),
    ))
}
