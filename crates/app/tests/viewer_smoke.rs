//! End to end: the viewer on the built-in scene under a virtual X display (Xvfb), driven by
//! xdotool: walk, open the time panel, speed the clock up, take the viewer's own F12
//! screenshot, check it is a picture and not a blank, close the panel with Escape and quit with
//! two more. It fails (never
//! skips) when Xvfb, xdotool or a graphics adapter is missing.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A child process killed when dropped.
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn need(tool: &str) {
    let found =
        std::env::var_os("PATH").map(|p| std::env::split_paths(&p).any(|d| d.join(tool).is_file())).unwrap_or(false);
    assert!(found, "{tool} is missing: install it (Debian: apt-get install -y xvfb xdotool); this test does not skip");
}

/// One virtual display at a time: the two tests each drive a viewer with xdotool and time its
/// frames, which two at once on a 2-core machine would slow past their waits.
static ONE_DISPLAY: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Starts Xvfb on a display number it picks itself (`-displayfd`: the server takes the first
/// free one, clearing locks left by servers that died, and writes its number once it is ready).
/// Choosing the number here by looking for lock files ran out of numbers on a machine where
/// killed servers had left their locks behind.
fn xvfb() -> (Xvfb, String) {
    use std::io::BufRead;
    let mut child = Command::new("Xvfb")
        .args(["-displayfd", "1", "-screen", "0", "1280x800x24", "-nolisten", "tcp"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("starting Xvfb");
    let stdout = child.stdout.take().expect("Xvfb's stdout");
    let x = Xvfb(child);
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = std::io::BufReader::new(stdout).read_line(&mut line);
        let _ = tx.send(line);
    });
    match rx.recv_timeout(Duration::from_secs(20)) {
        Ok(line) if !line.trim().is_empty() => {
            let display = format!(":{}", line.trim());
            (x, display)
        }
        Ok(_) => panic!("Xvfb exited without naming its display"),
        Err(_) => panic!("Xvfb did not start in 20 s"),
    }
}

/// The X server, stopped with SIGTERM when dropped so that it removes its lock file and socket
/// (SIGKILL leaves them behind).
struct Xvfb(Child);

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = Command::new("kill").args(["-TERM", &self.0.id().to_string()]).status();
        let t = Instant::now();
        while t.elapsed() < Duration::from_secs(5) {
            if let Ok(Some(_)) = self.0.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn xdotool(display: &str, args: &[&str]) -> String {
    let out = Command::new("xdotool").env("DISPLAY", display).args(args).output().expect("running xdotool");
    assert!(out.status.success(), "xdotool {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Waits until `f` gives something, or fails with `what` and the viewer's log.
fn wait_for<T>(what: &str, log: &Path, secs: u64, mut f: impl FnMut() -> Option<T>) -> T {
    let t = Instant::now();
    while t.elapsed() < Duration::from_secs(secs) {
        if let Some(v) = f() {
            return v;
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    panic!("{what} within {secs} s; the viewer said:\n{}", std::fs::read_to_string(log).unwrap_or_default());
}

fn pngs(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|r| {
            r.filter_map(|e| e.ok()).map(|e| e.path()).filter(|p| p.extension().is_some_and(|x| x == "png")).collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

#[test]
fn walk_screenshot_and_quit_under_xvfb() {
    let _one = ONE_DISPLAY.lock().unwrap_or_else(|e| e.into_inner());
    need("Xvfb");
    need("xdotool");
    let (_x, display) = xvfb();
    let dir = tempfile::tempdir().unwrap();
    let (config, pictures) = (dir.path().join("config"), dir.path().join("pictures"));
    std::fs::create_dir_all(&pictures).unwrap();
    let log = dir.path().join("viewer.log");
    let viewer = Command::new(env!("CARGO_BIN_EXE_scenery3d"))
        .args(["--size", "640x360"])
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_CONFIG_HOME", &config)
        .env("XDG_PICTURES_DIR", &pictures)
        .current_dir(dir.path())
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&log).unwrap())
        .spawn()
        .expect("starting the viewer");
    let mut viewer = Killed(viewer);
    let said = || std::fs::read_to_string(&log).unwrap_or_default();
    wait_for("the first frame", &log, 240, || {
        if let Ok(Some(s)) = viewer.0.try_wait() {
            panic!("the viewer exited with {s} before its first frame:\n{}", said());
        }
        said().contains("first frame after").then_some(())
    });
    let id = wait_for("the window", &log, 30, || {
        let out =
            Command::new("xdotool").env("DISPLAY", &display).args(["search", "--name", "scenery3d"]).output().ok()?;
        String::from_utf8_lossy(&out.stdout).lines().next().map(str::to_string)
    });
    xdotool(&display, &["windowfocus", "--sync", &id]);
    // Walk forward half a second with Shift (×10), turn by dragging, open the time panel and
    // the debug overlay, speed the clock up, then take the screenshot.
    xdotool(&display, &["keydown", "shift+w"]);
    std::thread::sleep(Duration::from_millis(500));
    xdotool(&display, &["keyup", "shift+w"]);
    xdotool(&display, &["mousemove", "--window", &id, "320", "150", "mousedown", "1"]);
    xdotool(&display, &["mousemove", "--window", &id, "300", "160", "mouseup", "1"]);
    xdotool(&display, &["key", "F5", "F3", "l", "l"]);
    std::thread::sleep(Duration::from_millis(500));
    xdotool(&display, &["key", "F12"]);
    let shot = wait_for("a screenshot in $XDG_PICTURES_DIR", &log, 120, || pngs(&pictures).into_iter().next());

    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&shot).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let texts: Vec<String> = reader.info().utf8_text.iter().map(|t| t.keyword.clone()).collect();
    for k in [
        "Software",
        "scenery3d:scene",
        "scenery3d:time",
        "scenery3d:camera",
        "scenery3d:light",
        "scenery3d:options",
        "scenery3d:adapter",
    ] {
        assert!(texts.iter().any(|t| t == k), "{}: no {k} text chunk (has {texts:?})", shot.display());
    }
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (640, 360), "the screenshot has the window's size");
    let px = &buf[..info.buffer_size()];
    let lum: Vec<f64> =
        px.chunks(4).map(|p| 0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64).collect();
    let mean = lum.iter().sum::<f64>() / lum.len() as f64;
    let sd = (lum.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / lum.len() as f64).sqrt();
    let colours: std::collections::HashSet<&[u8]> = px.chunks(4).collect();
    assert!(
        mean > 5.0 && sd > 5.0 && colours.len() > 200,
        "a blank screenshot: mean {mean:.1}, sd {sd:.1}, {} colours",
        colours.len()
    );

    // Escape closes the open panel (F5) first and does not quit; with no panel open it asks,
    // and a second Escape within 2 s quits. The settings panel's state went to
    // $XDG_CONFIG_HOME (F3 switched the overlay on).
    xdotool(&display, &["key", "Escape"]);
    std::thread::sleep(Duration::from_millis(1500));
    assert!(viewer.0.try_wait().unwrap().is_none(), "Escape with a panel open quit the viewer:\n{}", said());
    xdotool(&display, &["key", "Escape", "Escape"]);
    let status = wait_for("the viewer to quit on a second Escape", &log, 60, || viewer.0.try_wait().ok().flatten());
    assert!(status.success(), "the viewer exited with {status}:\n{}", said());
    let settings = std::fs::read_to_string(config.join("scenery3d").join("viewer.json")).unwrap_or_default();
    assert!(settings.contains("\"debug_overlay\": true"), "settings not saved: {settings}");
    assert!(said().contains("frames per second"), "{}", said());
    // Keep a copy for a person to look at.
    if let Ok(keep) = std::env::var("SCENERY3D_SMOKE_KEEP") {
        let _ = std::fs::copy(&shot, keep);
    }
}

#[test]
fn bench_walk_walks_and_reports_under_xvfb() {
    let _one = ONE_DISPLAY.lock().unwrap_or_else(|e| e.into_inner());
    need("Xvfb");
    let (_x, display) = xvfb();
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_scenery3d"))
        .args(["--size", "320x180", "--bench-walk", "1"])
        .env("DISPLAY", &display)
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_CONFIG_HOME", dir.path().join("config"))
        .current_dir(dir.path())
        .output()
        .expect("starting the viewer");
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "exit {}:\n{stdout}\n{stderr}", out.status);
    // One walk of 3 s measured whole: frames while walking and the stop to full quality.
    for want in ["1 walks of 3 s", "frames per second while walking", "from stopping to the full-quality frame"] {
        assert!(stdout.contains(want), "no '{want}' in:\n{stdout}\n{stderr}");
    }
    assert!(stdout.contains("over 1 stops"), "the stop reached full quality:\n{stdout}");
    assert!(!dir.path().join("config").join("scenery3d").join("viewer.json").exists(), "a measurement saves nothing");
}
