//! Finding a landscape from a `--landscape PATH|ID` argument or a scene's `[model] landscape=`.
//!
//! Stellarium (`LandscapeMgr::setCurrentLandscapeID`, `getNameToDirMap`, `StelFileMgr`) looks
//! for `landscapes/<id>/landscape.ini` in its user data folder first (`~/.stellarium` on Linux,
//! `~/Library/Application Support/Stellarium` on macOS, `%APPDATA%\Stellarium` on Windows),
//! then in its installed data; the id is the folder's name. `setCurrentLandscapeName` instead
//! looks a landscape up by the `[landscape] name` key of every landscape.ini (exact,
//! case-sensitive): this is what the Scenery3d plugin calls with `[model] landscape`. So
//! [`resolve`] takes, in order:
//! 1. a path to a landscape folder or its landscape.ini (relative to `base`, else the current
//!    folder);
//! 2. an id: `<root>/<id>/landscape.ini` for each root of the [`SearchPath`] in order;
//! 3. a name: the first folder under those roots whose landscape.ini says `name = <value>`.
//!
//! The search path (CONVENTIONS.md's order): Stellarium's user folder, each `SCENERY3D_PATH`
//! folder (its `landscapes/` subfolder, then the folder itself),
//! `$XDG_DATA_HOME/scenery3d/landscapes`, then `/usr/share/stellarium/landscapes` and
//! `/usr/local/share/stellarium/landscapes`.

use std::path::{Path, PathBuf};

/// The folders that hold landscape folders, in search order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SearchPath {
    /// Each folder holds `<id>/landscape.ini`.
    pub roots: Vec<PathBuf>,
}

fn home() -> Option<PathBuf> {
    std::env::var_os("HOME").filter(|h| !h.is_empty()).map(PathBuf::from)
}

/// Stellarium's user data folder for this platform, if the home folder is known.
pub fn stellarium_user_dir() -> Option<PathBuf> {
    if cfg!(target_os = "windows") {
        return std::env::var_os("APPDATA").map(|a| PathBuf::from(a).join("Stellarium"));
    }
    let h = home()?;
    Some(if cfg!(target_os = "macos") {
        h.join("Library/Application Support/Stellarium")
    } else {
        h.join(".stellarium")
    })
}

/// Stellarium's installed data folders (Linux and BSD packages, a local build).
pub fn stellarium_install_dirs() -> Vec<PathBuf> {
    vec![PathBuf::from("/usr/share/stellarium"), PathBuf::from("/usr/local/share/stellarium")]
}

/// The `textures/` folders Stellarium's `getTexturePath` falls back to: the user folder's, then
/// the installed ones.
pub fn stellarium_texture_dirs() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = stellarium_user_dir().into_iter().map(|d| d.join("textures")).collect();
    v.extend(stellarium_install_dirs().into_iter().map(|d| d.join("textures")));
    v
}

impl SearchPath {
    /// The search path from the environment (`HOME`, `SCENERY3D_PATH`, `XDG_DATA_HOME`).
    pub fn from_env() -> SearchPath {
        let mut roots = Vec::new();
        if let Some(u) = stellarium_user_dir() {
            roots.push(u.join("landscapes"));
        }
        if let Some(p) = std::env::var_os("SCENERY3D_PATH") {
            for d in std::env::split_paths(&p).filter(|d| !d.as_os_str().is_empty()) {
                roots.push(d.join("landscapes"));
                roots.push(d);
            }
        }
        let xdg = std::env::var_os("XDG_DATA_HOME")
            .filter(|x| !x.is_empty())
            .map(PathBuf::from)
            .or_else(|| home().map(|h| h.join(".local/share")));
        if let Some(x) = xdg {
            roots.push(x.join("scenery3d/landscapes"));
        }
        roots.extend(stellarium_install_dirs().into_iter().map(|d| d.join("landscapes")));
        SearchPath { roots }
    }
}

/// How a landscape was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FoundBy {
    /// The argument is a path.
    Path,
    /// The argument is a folder name under a root.
    Id,
    /// The argument is the `name=` of a landscape under a root.
    Name,
}

/// The outcome of [`resolve`]: the folder found (if any) and every place looked at.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolution {
    /// The landscape folder and how it was found.
    pub found: Option<(PathBuf, FoundBy)>,
    /// The places tried, in order (files and, for the name search, the folders scanned).
    pub tried: Vec<PathBuf>,
}

impl Resolution {
    /// The warning for a landscape that was not found, naming every place tried.
    pub fn not_found_message(&self, arg: &str) -> String {
        let places: Vec<String> = self.tried.iter().map(|p| p.display().to_string()).collect();
        format!(
            "landscape `{}` not found (as a path, an id or a name); looked for: {}",
            crate::diag::quote(arg),
            places.join(", ")
        )
    }
}

/// Finds the landscape `arg` names (see the module documentation); `base` is the folder a
/// relative path is taken from (a scene folder), else the current folder.
pub fn resolve(arg: &str, base: Option<&Path>, search: &SearchPath) -> Resolution {
    let mut tried = Vec::new();
    let arg_t = arg.trim();
    if arg_t.is_empty() {
        return Resolution { found: None, tried };
    }
    let p = Path::new(arg_t);
    let as_path = match base {
        Some(b) if p.is_relative() => b.join(p),
        _ => p.to_path_buf(),
    };
    let looks_like_path = arg_t.contains('/') || arg_t.contains('\\') || arg_t.ends_with(".ini") || p.is_absolute();
    for cand in [as_path.clone(), as_path.join("landscape.ini")] {
        if cand.is_file() && cand.file_name().is_some_and(|n| n.to_string_lossy().ends_with(".ini")) {
            let folder = cand.parent().map(Path::to_path_buf).unwrap_or_default();
            return Resolution { found: Some((folder, FoundBy::Path)), tried };
        }
    }
    tried.push(as_path.join("landscape.ini"));
    if looks_like_path {
        return Resolution { found: None, tried };
    }
    for root in &search.roots {
        let ini = root.join(arg_t).join("landscape.ini");
        if ini.is_file() {
            return Resolution { found: Some((root.join(arg_t), FoundBy::Id)), tried };
        }
        tried.push(ini);
    }
    for root in &search.roots {
        let Ok(rd) = std::fs::read_dir(root) else { continue };
        let mut dirs: Vec<PathBuf> = rd.flatten().map(|e| e.path()).filter(|p| p.is_dir()).collect();
        dirs.sort();
        for d in dirs {
            if ini_name(&d.join("landscape.ini")).as_deref() == Some(arg_t) {
                return Resolution { found: Some((d, FoundBy::Name)), tried };
            }
        }
        tried.push(root.join("*/landscape.ini (name =)"));
    }
    Resolution { found: None, tried }
}

/// The `[landscape] name` of a landscape.ini, if it can be read.
fn ini_name(path: &Path) -> Option<String> {
    let bytes = std::fs::read(path).ok()?;
    let mut w = crate::diag::Warnings::default();
    let ini = crate::ini::Ini::parse(&path.display().to_string(), &bytes, &mut w);
    ini.get("landscape", "name").map(|e| e.value.trim().to_string())
}

/// Finds (see [`resolve`]) and loads the landscape `arg` names. Not found: `Ok((None, w))` with
/// one warning in `w` naming every place tried ([`Resolution::not_found_message`]), so that a
/// scene still opens; found but unreadable: the loader's error.
pub fn find_and_load(
    arg: &str,
    base: Option<&Path>,
    search: &SearchPath,
    opts: &super::LandscapeOptions,
) -> crate::diag::Result<(Option<super::Landscape>, crate::diag::Warnings)> {
    let r = resolve(arg, base, search);
    match r.found {
        Some((folder, _)) => super::load_landscape(&folder, opts).map(|(l, w)| (Some(l), w)),
        None => {
            let mut w = crate::diag::Warnings::default();
            w.push(crate::diag::Diagnostic::warning("--landscape", None, None, r.not_found_message(arg)));
            Ok((None, w))
        }
    }
}
