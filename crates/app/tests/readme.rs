//! Every command in README.md runs as written (issue 18: examples must not rot): each
//! `cargo run --release -- ARGS` line is run with this build's binary, at small sizes (a
//! `--size` is scaled to at most 64 pixels, shadow maps are 256²) and with its output files
//! moved into a temporary folder; each `cargo bench -p CRATE --bench NAME` must name a bench
//! that exists. The two commands not run here: `cargo run --release` (the viewer; run under
//! Xvfb by viewer_smoke.rs) and `cargo test --workspace` (this).

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The command lines of the README's indented code blocks that start with `cargo`, without
/// their trailing `# comment`.
fn readme_commands() -> Vec<String> {
    let text = include_str!("../../../README.md");
    text.lines()
        .filter(|l| l.starts_with("    cargo "))
        .map(|l| match l.find("  #") {
            Some(i) => l[..i].trim().to_string(),
            None => l.trim().to_string(),
        })
        .collect()
}

/// `WxH` scaled so that its larger side is at most 64, keeping the aspect ratio.
fn small_size(s: &str) -> String {
    let (w, h) =
        s.split_once('x').map_or((64.0, 36.0), |(w, h)| (w.parse().unwrap_or(64.0), h.parse().unwrap_or(36.0)));
    let k = (64.0 / f64::max(w, h)).min(1.0);
    format!("{}x{}", ((w * k).round() as u32).max(8), ((h * k).round() as u32).max(8))
}

/// The arguments of a `cargo run --release -- ARGS` line made small and writing into `tmp`.
fn shrink(args: &[&str], tmp: &Path) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < args.len() {
        let a = args[i];
        let value = args.get(i + 1).copied();
        match (a, value) {
            ("--size", Some(v)) => {
                out.extend(["--size".into(), small_size(v)]);
                i += 2;
                continue;
            }
            ("--out" | "--plot" | "--export-stellarium", Some(v)) => {
                let name = Path::new(v).file_name().map_or("out.png".into(), |n| n.to_string_lossy().into_owned());
                out.extend([a.to_string(), tmp.join(name).display().to_string()]);
                i += 2;
                continue;
            }
            _ => out.push(a.to_string()),
        }
        i += 1;
    }
    if args.first() == Some(&"render") {
        if !args.contains(&"--out") {
            out.extend(["--out".into(), tmp.join("render.png").display().to_string()]);
        }
        if !args.contains(&"--size") {
            out.extend(["--size".into(), "64x36".into()]);
        }
        out.extend(["--shadow-size".into(), "256".into()]);
    }
    out
}

#[test]
fn every_readme_command_runs() {
    let commands = readme_commands();
    assert!(commands.len() >= 20, "{} commands found in README.md", commands.len());
    let tmp = tempfile::tempdir().expect("temporary folder");
    let mut ran = 0;
    for line in &commands {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["cargo", "run", "--release"] | ["cargo", "test", "--workspace"] => continue,
            ["cargo", "bench", "-p", krate, "--bench", name] => {
                let dir = krate.strip_prefix("scenery3d-").unwrap_or("app");
                let manifest = std::fs::read_to_string(repo_root().join("crates").join(dir).join("Cargo.toml"))
                    .unwrap_or_else(|e| panic!("{line}: crates/{dir}/Cargo.toml: {e}"));
                assert!(manifest.contains(&format!("name = \"{krate}\"")), "{line}: no package {krate}");
                assert!(manifest.contains(&format!("name = \"{name}\"")), "{line}: no bench {name} in {krate}");
                assert!(
                    repo_root().join("crates").join(dir).join("benches").join(format!("{name}.rs")).is_file(),
                    "{line}"
                );
            }
            ["cargo", "run", "--release", "--", rest @ ..] => {
                let args = shrink(rest, tmp.path());
                let out = Command::new(env!("CARGO_BIN_EXE_scenery3d"))
                    .args(&args)
                    .current_dir(repo_root())
                    .env("HOME", tmp.path())
                    .env("XDG_CONFIG_HOME", tmp.path())
                    .env("XDG_DATA_HOME", tmp.path())
                    .env("SCENERY3D_PATH", tmp.path().join("no-scenes"))
                    // As on a machine without a session: Mesa must not complain (issue 18).
                    .env_remove("XDG_RUNTIME_DIR")
                    .output()
                    .unwrap_or_else(|e| panic!("{line}: cannot run: {e}"));
                let err = String::from_utf8_lossy(&out.stderr);
                assert!(out.status.success(), "README command failed: {line}\n(run as {args:?})\n{err}");
                // Long jobs say how far they are when stderr is not a terminal (here a pipe).
                if rest.first() == Some(&"render") {
                    assert!(err.contains("render: drawing") || err.contains("render: 1/"), "{line}: {err}");
                }
                assert!(!err.contains("XDG_RUNTIME_DIR"), "{line}: {err}");
                ran += 1;
            }
            _ => panic!("README command in a form this test does not know: {line}"),
        }
    }
    assert!(ran >= 15, "{ran} commands run");
    // What the commands wrote is where the README says (moved into the temporary folder).
    for f in ["goseck.png", "horizon.png", "dome.png", "darker.png"] {
        assert!(tmp.path().join(f).is_file(), "{f}");
    }
}
