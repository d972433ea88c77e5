//! `scenery3d`: walk through 3D models of architecture and landscape under the astronomically
//! correct sky. This binary holds the command line; the work is done by the library crates.

mod cmd;
mod frame;
mod load_args;
mod output;
mod place;
mod progress;
mod shadow_args;
mod site;
mod size;
mod start;
mod viewer;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Walk through 3D models of architecture and landscape under the astronomically correct sky.
///
/// Scenes are Stellarium Scenery3d folders (scenery3d.ini + OBJ/MTL); a SCENE argument is a
/// scene folder, its scenery3d.ini, a bare model file (.obj, .obj.gz, .gltf, .glb, .ply, .ply.gz), or a scene id found on the search
/// path (SCENERY3D_PATH, $XDG_DATA_HOME/scenery3d/scenes, ~/.stellarium/scenery3d, then the
/// built-in scenes). Without SCENE the built-in Goseck circle is used.
#[derive(Debug, Parser)]
#[command(name = "scenery3d", version, about, long_about, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Without a subcommand: the viewer (`scenery3d [SCENE]` = `scenery3d view [SCENE]`).
    #[command(flatten)]
    view: viewer::ViewArgs,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Walk through the scene in a window under the sky of any moment (the default without a
    /// subcommand): W/A/S/D, mouse drag, J/K/L for time, F1 for the keys.
    View(Box<viewer::ViewArgs>),
    /// Load a scene and report what it holds: geometry, materials, textures, location, grid,
    /// start view, warnings and load times.
    Info(cmd::info::InfoArgs),
    /// List the scenes on the search path (or in the given folders) and the built-in ones.
    List(cmd::list::ListArgs),
    /// The Sun, the Moon and the planets at a place and instant: topocentric and geocentric
    /// positions, brightness, and the light they give the scene.
    Sky(cmd::sky::SkyArgs),
    /// Rises, sets, transits, twilights, equinoxes, solstices and lunar standstills in a span.
    Events(cmd::events::EventsArgs),
    /// When the Sun, the Moon or Venus lights a point of the scene: every lit interval in a span
    /// (exact ray casting against the model), or the first and last light of each day.
    Illuminate(Box<cmd::illuminate::IlluminateArgs>),
    /// The horizon the model makes around an observer, with the rise and set points of the Sun
    /// and the Moon over it at the solstices, equinoxes and lunar standstills of a year.
    Horizon(Box<cmd::horizon::HorizonArgs>),
    /// Render the scene headless to a PNG, lit by the body the sky gives at that instant.
    Render(Box<cmd::render::RenderArgs>),
}

fn main() -> ExitCode {
    reset_sigpipe();
    private_runtime_dir();
    let cli = Cli::parse();
    let result = match cli.command {
        None => viewer::run(cli.view),
        Some(Command::View(a)) => viewer::run(*a),
        Some(Command::Info(a)) => cmd::info::run(a),
        Some(Command::List(a)) => cmd::list::run(a),
        Some(Command::Sky(a)) => cmd::sky::run(a),
        Some(Command::Events(a)) => cmd::events::run(a),
        Some(Command::Render(a)) => cmd::render::run(*a),
        Some(Command::Illuminate(a)) => cmd::illuminate::run(*a),
        Some(Command::Horizon(a)) => cmd::horizon::run(*a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

/// Let a closed pipe (`scenery3d events … | head`) end the program quietly, as it ends `cat`,
/// instead of making `println!` panic: Rust ignores SIGPIPE by default.
#[cfg(unix)]
fn reset_sigpipe() {
    // SAFETY: called first in `main`, before any thread exists; SIG_DFL is a valid disposition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

#[cfg(not(unix))]
fn reset_sigpipe() {}

/// Mesa's EGL and Vulkan loaders print `error: XDG_RUNTIME_DIR is invalid or not set` (twice)
/// when there is no runtime directory, which reads as a failure of scenery3d. Where
/// `$XDG_RUNTIME_DIR` is unset or not a directory, point it at a private one
/// (`$TMPDIR/scenery3d-runtime-<uid>`, mode 0700), before any thread or adapter exists.
#[cfg(unix)]
fn private_runtime_dir() {
    use std::os::unix::fs::{DirBuilderExt, MetadataExt, PermissionsExt};
    let valid = std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| std::path::Path::new(&d).is_dir());
    if valid {
        return;
    }
    // SAFETY: getuid has no preconditions.
    let uid = unsafe { libc::getuid() };
    let dir = std::env::temp_dir().join(format!("scenery3d-runtime-{uid}"));
    let _ = std::fs::DirBuilder::new().mode(0o700).create(&dir);
    // Use it only if it is ours and private (another user could have made it first).
    let ours = std::fs::symlink_metadata(&dir)
        .is_ok_and(|m| m.is_dir() && m.uid() == uid && m.permissions().mode() & 0o077 == 0);
    if ours {
        // Called first in `main`, before any thread exists (set_var is unsafe from edition 2024).
        std::env::set_var("XDG_RUNTIME_DIR", &dir);
    }
}

#[cfg(not(unix))]
fn private_runtime_dir() {}
