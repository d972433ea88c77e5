//! The scenes panel (F8): every scene on the search path (CONVENTIONS.md: `SCENERY3D_PATH`,
//! `$XDG_DATA_HOME/scenery3d/scenes`, `~/.stellarium/scenery3d`, the built-in ones) with its
//! name, author and description as text; choosing one loads it on a background thread (the
//! model, its observer and its ray caster) while the current scene stays up. A load that fails
//! leaves the current scene alone and keeps its errors (file, line and value, as the loader
//! words them) for the panel.

use super::background::{Background, Poll};
use crate::place::scene_observer;
use analysis::Geometry;
use astro::topocentric::Observer;
use scene::discover::{list_scenes, resolve_scene_arg, search_path};
use scene::{load_description, load_scene, LoadOptions, Scene};
use std::sync::Arc;
use winit::window::Window;

/// One scene of the list.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneCard {
    /// The id (folder name).
    pub id: String,
    /// `[model] name`.
    pub name: String,
    /// `[model] author`.
    pub author: String,
    /// The folder, or `builtin:ID`: what [`SceneLoader::start`] takes.
    pub path: String,
    /// The description as plain text (`scene::text::html_to_text`); empty when there is none.
    pub description: String,
}

/// Lists the scenes of the search path and the built-in ones, with their descriptions.
pub fn scene_cards() -> Vec<SceneCard> {
    list_scenes(&search_path(), true)
        .into_iter()
        .map(|e| {
            let description = resolve_scene_arg(Some(&e.path))
                .and_then(|src| load_description(src, &LoadOptions::default()))
                .map(|html| scene::text::html_to_text(&html))
                .unwrap_or_default();
            SceneCard { id: e.id, name: e.name, author: e.author, path: e.path, description }
        })
        .collect()
}

/// A scene loaded off the window's thread, ready to be shown.
#[derive(Debug)]
pub struct Loaded {
    /// The scene.
    pub scene: Scene,
    /// Its observer (the scene's location).
    pub obs: Observer,
    /// Its ray caster at the clock's instant.
    pub geometry: Geometry,
}

/// Loads `path` (a scene folder, `builtin:ID` or any SCENE argument) with the command line's
/// loading options and everything the viewer needs from it; the errors as lines (the loader
/// names file, line and column).
pub fn load(path: &str, jd_ut: f64, options: &LoadOptions) -> Result<Loaded, Vec<String>> {
    let src = resolve_scene_arg(Some(path)).map_err(|e| vec![e.to_string()])?;
    let scene = load_scene(src, options).map_err(|e| vec![e.to_string()])?;
    let obs = scene_observer(&scene).map_err(|e| vec![format!("{}: {e:#}", scene.path)])?;
    let geometry = Geometry::from_scene(&scene, jd_ut);
    Ok(Loaded { scene, obs, geometry })
}

/// A scene load on its thread: the scene, or its errors line by line.
pub type LoadJob = Background<Result<Loaded, Vec<String>>>;

/// The panel's state: the list, the load under way and the last load's errors.
#[derive(Debug, Default)]
pub struct SceneLoader {
    /// The scenes found (listed in the background when the panel first opens).
    pub cards: Option<Vec<SceneCard>>,
    listing: Option<Background<Vec<SceneCard>>>,
    /// The load under way: the card's name and the job.
    pub loading: Option<(String, LoadJob)>,
    /// The loading options of the command line (`--texture-budget`, `--allow-outside-paths`),
    /// for every scene loaded from the panel.
    pub options: LoadOptions,
    /// The scene that failed and why, line by line.
    pub failed: Option<(String, Vec<String>)>,
}

impl SceneLoader {
    /// Lists the scenes again in the background.
    pub fn rescan(&mut self, wake: Option<Arc<Window>>) {
        if self.listing.is_none() {
            self.listing = Background::spawn("scene list", wake, scene_cards).ok();
        }
    }

    /// A loader whose scenes are loaded with `options` (the command line's).
    pub fn with_options(options: LoadOptions) -> SceneLoader {
        SceneLoader { options, ..SceneLoader::default() }
    }

    /// Whether the list is being made.
    pub fn listing(&self) -> bool {
        self.listing.is_some()
    }

    /// Starts loading `path` (shown as `name`) at the clock's instant `jd_ut`; a load under way
    /// is dropped (its thread finishes unheard).
    pub fn start(&mut self, name: &str, path: &str, jd_ut: f64, wake: Option<Arc<Window>>) {
        let p = path.to_string();
        let options = self.options.clone();
        match Background::spawn("scene load", wake, move || load(&p, jd_ut, &options)) {
            Ok(job) => {
                self.loading = Some((name.to_string(), job));
                self.failed = None;
            }
            Err(e) => self.failed = Some((name.to_string(), vec![format!("{e:#}")])),
        }
    }

    /// Takes in what the background finished: a loaded scene to show (the caller replaces its
    /// scene with it); a failed load gives `None` and keeps its errors in
    /// [`SceneLoader::failed`], so the current scene stays.
    pub fn poll(&mut self) -> Option<Loaded> {
        if let Some(j) = &self.listing {
            match j.poll() {
                Poll::Pending => {}
                Poll::Ready(c) => {
                    self.cards = Some(c);
                    self.listing = None;
                }
                Poll::Lost => {
                    self.cards.get_or_insert_with(Vec::new);
                    self.listing = None;
                }
            }
        }
        let (name, job) = self.loading.as_ref()?;
        let r = match job.poll() {
            Poll::Pending => return None,
            Poll::Ready(r) => r,
            Poll::Lost => Err(vec!["the load stopped without a result (a bug: see the terminal)".to_string()]),
        };
        let name = name.clone();
        self.loading = None;
        match r {
            Ok(l) => Some(l),
            Err(e) => {
                self.failed = Some((name, e));
                None
            }
        }
    }
}

/// The panel's contents: `current` is the id of the scene shown; a chosen card goes to
/// `choose` as (name, path).
pub fn scenes_panel(ui: &mut egui::Ui, st: &SceneLoader, current: &str, choose: &mut Option<(String, String)>) -> bool {
    let mut rescan = false;
    ui.horizontal(|ui| {
        if ui.add_enabled(!st.listing(), egui::Button::new("Rescan")).clicked() {
            rescan = true;
        }
    });
    ui.add(
        egui::Label::new(
            egui::RichText::new(
                "from SCENERY3D_PATH, $XDG_DATA_HOME/scenery3d/scenes, ~/.stellarium/scenery3d, built in",
            )
            .weak()
            .small(),
        )
        .wrap(),
    );
    if let Some((name, job)) = &st.loading {
        ui.horizontal(|ui| {
            ui.label(format!("loading {name}: {:.0} s", job.elapsed_s()));
            // A bar without a known end: the loader does not report its progress.
            let phase = (job.elapsed_s() % 4.0 / 4.0) as f32;
            ui.add(egui::ProgressBar::new(phase).desired_width(120.0));
        });
    }
    if let Some((name, errors)) = &st.failed {
        ui.colored_label(egui::Color32::LIGHT_RED, format!("{name} could not be loaded; the current scene stays:"));
        for e in errors {
            ui.colored_label(egui::Color32::LIGHT_RED, e.as_str());
        }
    }
    ui.separator();
    match &st.cards {
        None => {
            ui.label("looking for scenes…");
        }
        Some(cards) if cards.is_empty() => {
            ui.label("No scenes found.");
        }
        Some(cards) => {
            egui::ScrollArea::vertical().max_height(360.0).show(ui, |ui| {
                for c in cards {
                    let title = if c.name.is_empty() { c.id.clone() } else { c.name.clone() };
                    let here = c.id == current;
                    ui.horizontal(|ui| {
                        let b = ui.add_enabled(
                            st.loading.is_none() && !here,
                            egui::Button::new(egui::RichText::new(&title).strong()),
                        );
                        if b.on_hover_text(&c.path).clicked() {
                            *choose = Some((title.clone(), c.path.clone()));
                        }
                        if here {
                            ui.weak("(shown)");
                        }
                    });
                    if !c.author.is_empty() {
                        ui.label(format!("by {}", c.author));
                    }
                    if !c.description.is_empty() {
                        let short: String = c.description.chars().take(240).collect();
                        let more = c.description.chars().count() > 240;
                        let l = ui.add(
                            egui::Label::new(
                                egui::RichText::new(if more { format!("{short}…") } else { short }).small(),
                            )
                            .wrap(),
                        );
                        if more {
                            l.on_hover_text(&c.description);
                        }
                    }
                    ui.separator();
                }
            });
        }
    }
    rescan
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;
    use std::time::{Duration, Instant};

    fn data(rel: &str) -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/data").join(rel)
    }

    fn finish(l: &mut SceneLoader) -> Option<Loaded> {
        let t = Instant::now();
        while l.loading.is_some() {
            if let Some(s) = l.poll() {
                return Some(s);
            }
            assert!(t.elapsed() < Duration::from_secs(120), "the load did not finish");
            std::thread::sleep(Duration::from_millis(10));
        }
        None
    }

    #[test]
    fn a_failed_load_hands_over_nothing_and_names_the_file_and_line() {
        let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let bad = dir.path().join("broken");
        std::fs::create_dir_all(&bad).unwrap_or_else(|e| panic!("{e}"));
        std::fs::write(bad.join("scenery3d.ini"), "[model]\nname = Broken\nscenery = missing.obj\n")
            .unwrap_or_else(|e| panic!("{e}"));
        let mut l = SceneLoader::default();
        l.start("Broken", &bad.display().to_string(), 2451545.0, None);
        assert!(finish(&mut l).is_none(), "a broken scene must not replace the current one");
        let (name, errors) = l.failed.clone().unwrap_or_else(|| panic!("no errors kept"));
        assert_eq!(name, "Broken");
        let e = errors.join("\n");
        assert!(e.contains("scenery3d.ini:3") && e.contains("missing.obj"), "file, line and value: {e}");

        // A good one afterwards loads and clears the error.
        let mini = data("scenes/mini");
        l.start("Mini", &mini.display().to_string(), 2451545.0, None);
        assert!(l.failed.is_none());
        let s = finish(&mut l).unwrap_or_else(|| panic!("mini did not load: {:?}", l.failed));
        assert_eq!(s.scene.id, "mini");
        assert!(s.scene.mesh.triangle_count() > 0 && s.geometry.occluder().bvh().triangle_count() > 0);
        assert!((s.obs.lat.to_degrees() - 48.525).abs() < 0.01, "the scene's observer: {}", s.obs.lat.to_degrees());
    }

    #[test]
    fn the_built_in_scene_is_listed_with_its_description_as_text() {
        let cards = scene_cards();
        let g = cards.iter().find(|c| c.path == "builtin:goseck").unwrap_or_else(|| panic!("{cards:?}"));
        assert!(!g.name.is_empty());
        assert!(!g.description.is_empty() && !g.description.contains("<p>"), "{}", g.description);
    }
}
