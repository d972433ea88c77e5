//! `scenery3d list [DIR...] [--json]`.

use anyhow::Result;
use scene::discover::{list_scenes, search_path};
use std::path::PathBuf;

/// Arguments of `list`.
#[derive(Debug, clap::Args)]
pub struct ListArgs {
    /// Folders to look in (each a scene folder or a folder of scene folders; default: the
    /// search path). The built-in scenes are listed after them, unless --no-builtin.
    pub dirs: Vec<PathBuf>,
    /// Leave out the built-in scenes.
    #[arg(long)]
    pub no_builtin: bool,
    /// Print JSON: an array of {"id", "name", "author", "path"}.
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: ListArgs) -> Result<()> {
    let dirs = if a.dirs.is_empty() { search_path() } else { a.dirs };
    let scenes = list_scenes(&dirs, !a.no_builtin);
    if a.json {
        println!("{}", serde_json::to_string_pretty(&scenes)?);
        return Ok(());
    }
    if scenes.is_empty() {
        println!("no scenes found in {}", dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>().join(", "));
        return Ok(());
    }
    let w_id = scenes.iter().map(|s| s.id.chars().count()).max().unwrap_or(2).max(2);
    let w_name = scenes.iter().map(|s| s.name.chars().count()).max().unwrap_or(4).max(4);
    println!("{:w_id$}  {:w_name$}  PATH", "ID", "NAME");
    for s in &scenes {
        println!("{:w_id$}  {:w_name$}  {}", s.id, s.name, s.path);
    }
    Ok(())
}
