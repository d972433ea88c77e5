//! OBJ loading benchmark: our loader against `tobj` 4 (and rapidobj) on the same generated file,
//! in one run.
//!
//! `cargo bench -p scenery3d-scene --bench obj_load [-- --mb 80 --rounds 5 --flat]`
//!
//! Writes a textured OBJ of at least the given size (a terrain grid cut into 16 objects with
//! their own materials: `v`, `vt`, `vn`, quads `f v/t/n`; with `--flat` a normal a face, as
//! exporters write flat shading) to the system's temporary folder,
//! then loads it alternately with both loaders, each in a fresh child process so that peak
//! memory (VmHWM, resident set high-water mark) is measured per loader. Both produce a
//! deduplicated, triangulated, single-index mesh (tobj with `GPU_LOAD_OPTIONS`). Reports
//! medians of wall time, throughput (file MB / s) and peak memory, and their ratios.
//!
//! Then the whole process as a user meets it, timed from outside (start to exit, peak RSS from
//! `wait4`), in alternating rounds: `scenery3d info FILE --json` (the release binary next to
//! this bench, or `SCENERY3D_BIN`; `cargo build --release` first; `SCENERY3D_BASE_BIN` adds
//! another build, such as an earlier commit's, to the same rounds), tobj (this bench's child),
//! and rapidobj's parse + triangulate (benches/rapidobj_load.cpp, built with g++ when
//! `RAPIDOBJ_INCLUDE` names the folder holding `rapidobj/rapidobj.hpp`). The `scene` child also
//! reports what building the walking heightmap costs (deferred to the first walk since issue 14).

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

/// Grid side of the generated terrain for about `min_bytes` (~176 bytes per grid point: v +
/// vt + vn + one quad; the file comes out about 1 % smaller).
fn side_for(min_bytes: u64) -> usize {
    ((min_bytes as f64 / 176.0).sqrt().ceil() as usize).max(64)
}

/// The first line [`generate`] writes for a grid of `side` points a side.
fn header(side: usize, flat: bool) -> String {
    let shading = if flat { ", flat-shaded" } else { "" };
    format!("# scenery3d benchmark terrain, {side}x{side} vertices{shading}")
}

/// Whether `path` is the terrain [`generate`] writes for `min_bytes` (by its first line), so
/// that it is not written again on every run.
fn is_generated(path: &Path, min_bytes: u64, flat: bool) -> bool {
    use std::io::BufRead;
    let Ok(f) = std::fs::File::open(path) else { return false };
    let mut first = String::new();
    std::io::BufReader::new(f).read_line(&mut first).is_ok() && first.trim_end() == header(side_for(min_bytes), flat)
}

/// Writes the terrain: smooth (a normal a vertex, `f a/a/a`), or with `flat` a normal a face
/// (`f a/a/n`, as exporters write flat shading: every corner of a position but its first then
/// has another normal, the deduplication's hardest common case).
fn generate(path: &Path, min_bytes: u64, flat: bool) -> std::io::Result<u64> {
    let side = side_for(min_bytes);
    let f = std::fs::File::create(path)?;
    let mut w = std::io::BufWriter::with_capacity(1 << 20, f);
    writeln!(w, "{}\nmtllib bench.mtl", header(side, flat))?;
    let h = |x: usize, y: usize| {
        let (fx, fy) = (x as f64 * 0.5, y as f64 * 0.5);
        3.0 * (fx * 0.013).sin() * (fy * 0.017).cos() + 0.7 * (fx * 0.11 + fy * 0.07).sin()
    };
    for y in 0..side {
        for x in 0..side {
            writeln!(w, "v {:.6} {:.6} {:.6}", x as f64 * 0.5 - 1000.0, y as f64 * 0.5 - 1000.0, h(x, y) + 150.0)?;
        }
    }
    for y in 0..side {
        for x in 0..side {
            writeln!(w, "vt {:.6} {:.6}", x as f64 / 16.0, y as f64 / 16.0)?;
        }
    }
    // A normal a grid point (the heights' central differences), or a face (its own slope).
    let normals = if flat { side - 1 } else { side };
    for y in 0..normals {
        for x in 0..normals {
            let (dx, dy) = if flat {
                (h(x + 1, y) - h(x, y), h(x, y + 1) - h(x, y))
            } else {
                (h(x + 1, y) - h(x.saturating_sub(1), y), h(x, y + 1) - h(x, y.saturating_sub(1)))
            };
            let l = (dx * dx + dy * dy + 1.0).sqrt();
            writeln!(w, "vn {:.6} {:.6} {:.6}", -dx / l, -dy / l, 1.0 / l)?;
        }
    }
    let band = (side - 1).div_ceil(16);
    for y in 0..side - 1 {
        if y % band == 0 {
            let k = y / band;
            writeln!(w, "o tile{k}\nusemtl ground{}\ns 1", k % 4)?;
        }
        for x in 0..side - 1 {
            let a = y * side + x + 1;
            let (b, c, d) = (a + 1, a + side + 1, a + side);
            if flat {
                let n = y * (side - 1) + x + 1;
                writeln!(w, "f {a}/{a}/{n} {b}/{b}/{n} {c}/{c}/{n} {d}/{d}/{n}")?;
            } else {
                writeln!(w, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c} {d}/{d}/{d}")?;
            }
        }
    }
    w.flush()?;
    drop(w);
    let mut m = std::fs::File::create(path.with_file_name("bench.mtl"))?;
    for k in 0..4 {
        writeln!(m, "newmtl ground{k}\nKd 0.6 0.5 0.3\nmap_Kd grass{k}.png\n")?;
    }
    Ok(std::fs::metadata(path)?.len())
}

fn peak_rss_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("VmHWM:")).map(|l| l.to_string()))
        .and_then(|l| l.split_whitespace().nth(1).and_then(|v| v.parse().ok()))
        .unwrap_or(0)
}

/// FNV-1a over bytes, for [`dump`].
fn fnv(h: &mut u64, bytes: &[u8]) {
    for b in bytes {
        *h = (*h ^ *b as u64).wrapping_mul(0x100_0000_01b3);
    }
}

/// `--child dump FILE...`: per file, a hash of the whole loaded mesh (vertices, indices, groups,
/// objects, bounds, counts, warnings) or the error, to compare the loader before and after a
/// change bit for bit.
fn dump(paths: &[String]) {
    // As loaded by default, in chunks of 61 bytes (many chunks: the parallel deduplication
    // across chunk edges), and with generated normals in such chunks (the sequential pass).
    let opts = [
        scene::obj::ObjOptions::default(),
        scene::obj::ObjOptions { chunk_bytes: 61, ..Default::default() },
        scene::obj::ObjOptions { generate_normals: true, chunk_bytes: 61, ..Default::default() },
    ];
    for (p, o) in paths.iter().flat_map(|p| opts.iter().map(move |o| (p, o))) {
        let loc = scene::source::Located::Disk(PathBuf::from(p));
        let mut w = scene::Warnings::default();
        let r = loc.read(Default::default()).and_then(|b| scene::obj::load_obj(&loc.display(), &b, o, &mut w));
        let mut h = 0xcbf2_9ce4_8422_2325u64;
        match r {
            Ok(m) => {
                let me = &m.mesh;
                for v in &me.vertices {
                    for x in v.position.iter().chain(&v.normal).chain(&v.uv) {
                        fnv(&mut h, &x.to_bits().to_le_bytes());
                    }
                }
                for i in &me.indices {
                    fnv(&mut h, &i.to_le_bytes());
                }
                fnv(&mut h, format!("{:?}{:?}{:?}{:?}", me.groups, me.objects, me.bounds, m.counts).as_bytes());
                fnv(&mut h, format!("{:?}{:?}", m.material_names, m.mtllibs).as_bytes());
            }
            Err(e) => fnv(&mut h, e.to_string().as_bytes()),
        }
        fnv(&mut h, w.to_strings().join("\n").as_bytes());
        println!("{h:016x} {p} (normals generated: {}, chunk bytes: {})", o.generate_normals, o.chunk_bytes);
    }
}

fn child(which: &str, path: &Path) {
    let t = Instant::now();
    let (verts, tris) = match which {
        "ours" => {
            // Read (memory-map) the file, parse and build the indexed mesh; the MTL file is
            // read too, as tobj does.
            let loc = scene::source::Located::Disk(path.to_path_buf());
            let bytes = loc.read(Default::default()).unwrap_or_else(|e| {
                eprintln!("error: {e}");
                std::process::exit(1)
            });
            let mut w = scene::Warnings::default();
            let m = scene::obj::load_obj(&loc.display(), &bytes, &Default::default(), &mut w).unwrap_or_else(|e| {
                eprintln!("error: {e}");
                std::process::exit(1)
            });
            if let Ok(mtl) = std::fs::read(path.with_file_name("bench.mtl")) {
                let _ = scene::mtl::parse_mtl("bench.mtl", &mtl, &mut w);
            }
            (m.mesh.vertices.len(), m.mesh.triangle_count())
        }
        "scene" => {
            let root = scene::source::SceneRoot::Dir(path.parent().unwrap_or(Path::new(".")).to_path_buf());
            let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            let s = scene::load_scene(
                scene::SceneSource::ModelFile(root, name),
                &scene::LoadOptions { skip_textures: true, ..Default::default() },
            )
            .unwrap_or_else(|e| {
                eprintln!("error: {e}");
                std::process::exit(1)
            });
            // The load's time ends here; the heightmap's build is reported on its own.
            let load_ms = t.elapsed().as_secs_f64() * 1000.0;
            let th = Instant::now();
            s.heightmap.prepare();
            eprintln!("heightmap index (built on the first walk): {:.1} ms", th.elapsed().as_secs_f64() * 1000.0);
            println!("{load_ms} {} {} {}", peak_rss_kb(), s.mesh.vertices.len(), s.mesh.triangle_count());
            return;
        }
        _ => {
            let (models, _mats) = tobj::load_obj(path, &tobj::GPU_LOAD_OPTIONS).unwrap_or_else(|e| {
                eprintln!("error: {e}");
                std::process::exit(1)
            });
            let v: usize = models.iter().map(|m| m.mesh.positions.len() / 3).sum();
            let t: usize = models.iter().map(|m| m.mesh.indices.len() / 3).sum();
            (v, t)
        }
    };
    let ms = t.elapsed().as_secs_f64() * 1000.0;
    println!("{ms} {} {verts} {tris}", peak_rss_kb());
}

/// Runs a whole process to its exit: (wall ms from spawn to exit, peak RSS KiB, stdout, stderr).
fn whole_process(cmd: &mut Command) -> Option<(f64, f64, String, String)> {
    let t = Instant::now();
    let mut child = cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().ok()?;
    let (mut out, mut err) = (String::new(), String::new());
    child.stdout.take()?.read_to_string(&mut out).ok()?;
    child.stderr.take()?.read_to_string(&mut err).ok()?;
    let mut status = 0;
    // SAFETY: rusage is plain data; wait4 reaps our own child (std's Child is not waited on
    // after this, so the pid is not reused under it).
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    let r = unsafe { libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut ru) };
    let ms = t.elapsed().as_secs_f64() * 1000.0;
    (r > 0 && libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0).then_some((ms, ru.ru_maxrss as f64, out, err))
}

/// Builds benches/rapidobj_load.cpp when g++ and RAPIDOBJ_INCLUDE are there.
fn rapidobj_harness(dir: &Path) -> Option<PathBuf> {
    let inc = std::env::var_os("RAPIDOBJ_INCLUDE")?;
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("benches/rapidobj_load.cpp");
    let exe = dir.join("rapidobj_load");
    let ok = Command::new("g++")
        .args(["-O3", "-std=c++17", "-pthread", "-I"])
        .arg(&inc)
        .arg(&src)
        .arg("-o")
        .arg(&exe)
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        println!("rapidobj: g++ could not build {} (RAPIDOBJ_INCLUDE={inc:?}); left out", src.display());
    }
    ok.then_some(exe)
}

/// Alternating whole-process rounds of `scenery3d info --json`, tobj and rapidobj.
fn whole_process_comparison(exe: &Path, path: &Path, dir: &Path, rounds: usize, size: u64) {
    let ours = std::env::var_os("SCENERY3D_BIN")
        .map(PathBuf::from)
        .or_else(|| exe.parent().and_then(|d| d.parent()).map(|d| d.join("scenery3d")))
        .filter(|p| p.is_file());
    let rapid = rapidobj_harness(dir);
    let mut progs: Vec<(&str, Command)> = Vec::new();
    match &ours {
        Some(b) => {
            let mut c = Command::new(b);
            c.arg("info").arg(path).arg("--json");
            progs.push(("scenery3d info --json", c));
        }
        None => println!("scenery3d info: no release binary (cargo build --release, or set SCENERY3D_BIN); left out"),
    }
    // Another build (an earlier commit) in the same rounds, for a before/after comparison.
    if let Some(base) = std::env::var_os("SCENERY3D_BASE_BIN").map(PathBuf::from).filter(|p| p.is_file()) {
        let mut c = Command::new(base);
        c.arg("info").arg(path).arg("--json");
        progs.push(("SCENERY3D_BASE_BIN info --json", c));
    }
    let mut c = Command::new(exe);
    c.args(["--child", "tobj"]).arg(path);
    progs.push(("tobj 4 (GPU_LOAD_OPTIONS)", c));
    if let Some(r) = &rapid {
        let mut c = Command::new(r);
        c.arg(path);
        progs.push(("rapidobj (parse+triangulate)", c));
    } else if std::env::var_os("RAPIDOBJ_INCLUDE").is_none() {
        println!("rapidobj: set RAPIDOBJ_INCLUDE to the folder holding rapidobj/rapidobj.hpp to compare; left out");
    }
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); progs.len()];
    let mut rss: Vec<Vec<f64>> = vec![Vec::new(); progs.len()];
    for round in 0..=rounds {
        for (k, (name, cmd)) in progs.iter_mut().enumerate() {
            let Some((ms, kb, _, err)) = whole_process(cmd) else {
                println!("{name}: failed");
                continue;
            };
            if round > 0 {
                // Round 0 warms the page cache.
                times[k].push(ms);
                rss[k].push(kb);
            } else if !err.is_empty() && k == 0 {
                eprint!("{err}");
            }
        }
    }
    println!("whole process, {rounds} alternating rounds (median wall time from spawn to exit, peak RSS):");
    let med: Vec<f64> = times.iter_mut().map(|t| if t.is_empty() { f64::NAN } else { median(t) }).collect();
    for (k, (name, _)) in progs.iter().enumerate() {
        let m = median(&mut rss[k].clone());
        println!(
            "  {name:<30} {:>8.1} ms {:>8.1} MB/s {:>8.1} MiB   all: {:.0?}",
            med[k],
            size as f64 / 1e6 / (med[k] / 1000.0),
            m / 1024.0,
            times[k]
        );
    }
    if ours.is_some() {
        for (k, (name, _)) in progs.iter().enumerate().skip(1) {
            println!("  scenery3d info is {:.2}x {name}", med[k] / med[0]);
        }
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--child") {
        if args.get(i + 1).map(String::as_str) == Some("dump") {
            dump(&args[i + 2..]);
            return;
        }
        child(&args[i + 1], Path::new(&args[i + 2]));
        return;
    }
    let get = |flag: &str, def: u64| {
        args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).and_then(|v| v.parse().ok()).unwrap_or(def)
    };
    let mb = get("--mb", 80);
    let rounds = get("--rounds", 5) as usize;
    let dir = std::env::temp_dir().join("scenery3d-bench");
    let _ = std::fs::create_dir_all(&dir);
    let flat = args.iter().any(|a| a == "--flat");
    let path: PathBuf = dir.join(format!("terrain_{mb}mb{}.obj", if flat { "_flat" } else { "" }));
    let size = match std::fs::metadata(&path) {
        Ok(m) if is_generated(&path, mb << 20, flat) && path.with_file_name("bench.mtl").is_file() => m.len(),
        _ => generate(&path, mb << 20, flat).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display())),
    };
    let exe = std::env::current_exe().unwrap_or_else(|e| panic!("current_exe: {e}"));
    let run = |which: &str| -> (f64, f64, usize, usize) {
        let out =
            Command::new(&exe).args(["--child", which]).arg(&path).output().unwrap_or_else(|e| panic!("spawn: {e}"));
        let s = String::from_utf8_lossy(&out.stdout);
        let v: Vec<f64> = s.split_whitespace().filter_map(|x| x.parse().ok()).collect();
        if v.len() != 4 {
            panic!("{which} failed: {s} {}", String::from_utf8_lossy(&out.stderr));
        }
        (v[0], v[1], v[2] as usize, v[3] as usize)
    };
    println!(
        "file: {} ({:.1} MB), {} rounds, {} threads",
        path.display(),
        size as f64 / 1e6,
        rounds,
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    // Warm the page cache (both loaders read the same file).
    let _ = run("ours");
    let _ = run("tobj");
    let (mut ot, mut om, mut tt, mut tm) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut counts = ((0, 0), (0, 0));
    for _ in 0..rounds {
        let o = run("ours");
        let t = run("tobj");
        ot.push(o.0);
        om.push(o.1);
        tt.push(t.0);
        tm.push(t.1);
        counts = ((o.2, o.3), (t.2, t.3));
    }
    let (o_ms, o_kb, t_ms, t_kb) = (median(&mut ot), median(&mut om), median(&mut tt), median(&mut tm));
    let mbs = |ms: f64| size as f64 / 1e6 / (ms / 1000.0);
    println!(
        "{:<10} {:>10} {:>12} {:>14} {:>12} {:>12}",
        "loader", "wall ms", "MB/s", "peak RSS MiB", "vertices", "triangles"
    );
    println!(
        "{:<10} {:>10.1} {:>12.1} {:>14.1} {:>12} {:>12}",
        "scenery3d",
        o_ms,
        mbs(o_ms),
        o_kb / 1024.0,
        counts.0 .0,
        counts.0 .1
    );
    println!(
        "{:<10} {:>10.1} {:>12.1} {:>14.1} {:>12} {:>12}",
        "tobj 4",
        t_ms,
        mbs(t_ms),
        t_kb / 1024.0,
        counts.1 .0,
        counts.1 .1
    );
    println!("throughput ratio (scenery3d / tobj): {:.2}x; peak memory ratio: {:.2}", t_ms / o_ms, o_kb / t_kb);
    println!("all rounds, scenery3d ms: {ot:.0?}; tobj ms: {tt:.0?}");
    let sc = run("scene");
    println!(
        "whole scene load in one process (model + MTL, as `scenery3d info`): {:.1} ms, peak RSS {:.1} MiB \
         (with the heightmap index)",
        sc.0,
        sc.1 / 1024.0
    );
    let mut c = Command::new(&exe);
    c.args(["--child", "scene"]).arg(&path);
    if let Some((_, _, _, err)) = whole_process(&mut c) {
        print!("  {err}");
    }
    whole_process_comparison(&exe, &path, &dir, rounds, size);
}
