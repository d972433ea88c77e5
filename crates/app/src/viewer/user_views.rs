//! The user's own viewpoints of a scene, kept in
//! `$XDG_DATA_HOME/scenery3d/viewpoints/<scene id>.ini` (default `~/.local/share/...`), never in
//! the scene folder, in Stellarium's `viewpoints.ini` layout (`[StoredViews]`, `i/label`,
//! `i/position = E,N,H,eye`, `i/view_fov = az,alt,fov`, optional `i/JD`), so the scene's own
//! parser reads them back. Written atomically (a temporary file, then a rename).
//!
//! Positions are grid E, N, H of the feet (metres) and the eye height above them; angles in
//! degrees (azimuth from true north through east); the date as a Julian date UT.

use crate::output::atomically;
use anyhow::{Context, Result};
use scene::ini::Ini;
use scene::viewpoints::{parse_viewpoints, Viewpoint};
use scene::Warnings;
use std::path::{Path, PathBuf};

/// `$XDG_DATA_HOME`, else `~/.local/share`; `None` without either variable.
pub fn data_home() -> Option<PathBuf> {
    let non_empty = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty()).map(PathBuf::from);
    non_empty("XDG_DATA_HOME").or_else(|| non_empty("HOME").map(|h| h.join(".local").join("share")))
}

/// The file of scene `scene_id`'s user viewpoints under `data_home`: the id with every
/// character but letters, digits, `-`, `_` and `.` replaced by `_` (and no leading dot).
pub fn views_path(data_home: &Path, scene_id: &str) -> PathBuf {
    let mut safe: String =
        scene_id.chars().map(|c| if c.is_alphanumeric() || "-_.".contains(c) { c } else { '_' }).collect();
    if safe.is_empty() || safe.starts_with('.') {
        safe.insert(0, '_');
    }
    data_home.join("scenery3d").join("viewpoints").join(format!("{safe}.ini"))
}

/// Reads the views at `path`: none when there is no file; entries that cannot be read are
/// skipped, and those problems (file, line, value) come back as warnings.
pub fn load(path: &Path) -> (Vec<Viewpoint>, Vec<String>) {
    match std::fs::read(path) {
        Ok(bytes) => {
            let mut w = Warnings::default();
            let ini = Ini::parse(&path.display().to_string(), &bytes, &mut w);
            let v = parse_viewpoints(&ini, &mut w);
            (v, w.to_strings())
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => (Vec::new(), Vec::new()),
        Err(e) => (Vec::new(), vec![format!("{}: {e}", path.display())]),
    }
}

/// A value in double quotes with the ini reader's escapes.
fn quoted(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\0' => {}
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The file's text for `views`.
pub fn to_text(views: &[Viewpoint]) -> String {
    let mut t = String::from("; scenery3d: your viewpoints of this scene (Stellarium's viewpoints.ini layout)\n");
    t.push_str(&format!("[StoredViews]\nsize = {}\n", views.len()));
    for (k, v) in views.iter().enumerate() {
        let i = k + 1;
        let [e, n, h] = v.grid_position;
        let [az, alt, fov] = v.az_alt_fov;
        t.push_str(&format!("{i}/label = {}\n", quoted(&v.label)));
        if !v.description.is_empty() {
            t.push_str(&format!("{i}/description = {}\n", quoted(&v.description)));
        }
        t.push_str(&format!("{i}/position = {e},{n},{h},{}\n", v.eye_height));
        t.push_str(&format!("{i}/view_fov = {az},{alt},{fov}\n"));
        if let Some(jd) = v.jd {
            t.push_str(&format!("{i}/JD = {jd}\n"));
        }
    }
    t
}

/// Writes `views` to `path` atomically, making its folder; an empty list removes the file.
pub fn save(path: &Path, views: &[Viewpoint]) -> Result<()> {
    if views.is_empty() {
        return match std::fs::remove_file(path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(e).with_context(|| format!("{}", path.display())),
            _ => Ok(()),
        };
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))?;
    }
    let text = to_text(views);
    atomically(path, |mut f| {
        use std::io::Write;
        f.write_all(text.as_bytes()).with_context(|| format!("{}", path.display()))?;
        f.sync_all().with_context(|| format!("{}", path.display()))
    })
}

/// The user viewpoints of the scene shown.
#[derive(Debug, Default)]
pub struct UserViews {
    /// The file (`None` without a data folder: nothing can be saved).
    pub path: Option<PathBuf>,
    /// The views in file order.
    pub views: Vec<Viewpoint>,
}

impl UserViews {
    /// The views of scene `scene_id` from the user's data folder, with the problems found.
    pub fn for_scene(scene_id: &str) -> (UserViews, Vec<String>) {
        let Some(path) = data_home().map(|d| views_path(&d, scene_id)) else {
            return (UserViews::default(), vec!["neither XDG_DATA_HOME nor HOME is set: views cannot be saved".into()]);
        };
        let (views, warnings) = load(&path);
        (UserViews { path: Some(path), views }, warnings)
    }

    /// Adds `v` and writes the file; on failure the list is left as it was.
    pub fn add(&mut self, v: Viewpoint) -> Result<()> {
        let path = self.path.as_deref().context("no data folder (set XDG_DATA_HOME or HOME)")?;
        let mut next = self.views.clone();
        next.push(v);
        save(path, &next)?;
        self.views = next;
        Ok(())
    }

    /// Removes view `k` and writes the file; on failure the list is left as it was.
    pub fn delete(&mut self, k: usize) -> Result<()> {
        let path = self.path.as_deref().context("no data folder (set XDG_DATA_HOME or HOME)")?;
        if k >= self.views.len() {
            return Ok(());
        }
        let mut next = self.views.clone();
        next.remove(k);
        save(path, &next)?;
        self.views = next;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(label: &str, jd: Option<f64>) -> Viewpoint {
        Viewpoint {
            label: label.to_string(),
            description: String::new(),
            grid_position: [700135.234567, 5675768.19, 160.123456789],
            eye_height: 1.65,
            az_alt_fov: [129.41234, -3.5, 47.25],
            jd,
        }
    }

    fn files(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .map(|r| r.filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into_owned()).collect())
            .unwrap_or_default();
        v.sort();
        v
    }

    #[test]
    fn saved_views_round_trip_under_the_data_folder_atomically_and_delete() {
        let tmp = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let (data, scene_folder) = (tmp.path().join("data"), tmp.path().join("scenes").join("goseck"));
        std::fs::create_dir_all(&scene_folder).unwrap_or_else(|e| panic!("{e}"));
        let path = views_path(&data, "goseck");
        assert_eq!(path, data.join("scenery3d/viewpoints/goseck.ini"));
        assert!(!path.starts_with(&scene_folder));
        let mut u = UserViews { path: Some(path.clone()), views: Vec::new() };
        let odd = "Gate \"SE\" \\ sunrise; # not a comment\nsecond line";
        u.add(view(odd, Some(-68_263.123456789))).unwrap_or_else(|e| panic!("{e:#}"));
        u.add(view("no date", None)).unwrap_or_else(|e| panic!("{e:#}"));
        let (back, warnings) = load(&path);
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(back, u.views, "every number and the label come back exactly");
        assert_eq!(back[0].label, odd);
        assert_eq!(files(path.parent().unwrap_or(&data)), ["goseck.ini"], "no temporary file is left");
        assert!(files(&scene_folder).is_empty(), "nothing is written into the scene folder");
        u.delete(0).unwrap_or_else(|e| panic!("{e:#}"));
        assert_eq!(load(&path).0.iter().map(|v| v.label.as_str()).collect::<Vec<_>>(), ["no date"]);
        u.delete(0).unwrap_or_else(|e| panic!("{e:#}"));
        assert!(!path.exists(), "the last delete removes the file");
        assert!(load(&path).0.is_empty() && load(&path).1.is_empty());
    }

    #[test]
    fn a_failed_write_keeps_the_list_and_the_old_file() {
        let tmp = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let path = views_path(tmp.path(), "x");
        let mut u = UserViews { path: Some(path.clone()), views: Vec::new() };
        u.add(view("kept", None)).unwrap_or_else(|e| panic!("{e:#}"));
        // A folder where the temporary file would go makes the write fail.
        let tmp_name = path.with_file_name(".x.ini.tmp");
        std::fs::create_dir_all(&tmp_name).unwrap_or_else(|e| panic!("{e}"));
        let e = u.add(view("lost", None)).err().map(|e| format!("{e:#}")).unwrap_or_default();
        assert!(e.contains(".x.ini.tmp"), "the error names the file: {e}");
        assert_eq!(u.views.len(), 1);
        assert_eq!(load(&path).0.len(), 1, "the old file is whole");
    }

    #[test]
    fn scene_ids_become_safe_file_names() {
        let d = Path::new("/d");
        assert_eq!(views_path(d, "a/b c"), Path::new("/d/scenery3d/viewpoints/a_b_c.ini"));
        assert_eq!(views_path(d, ".."), Path::new("/d/scenery3d/viewpoints/_...ini"));
        assert_eq!(views_path(d, ""), Path::new("/d/scenery3d/viewpoints/_.ini"));
    }
}
