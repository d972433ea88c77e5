//! Loading binary PLY and GLB models of a displaced terrain with vertex colours: wall time and
//! the process's peak resident memory per triangle (`ru_maxrss`), as `scenery3d info FILE`
//! loads them (load_scene: parse, mesh, heightmap, start view). One size per process, so that
//! each peak is its own; the files are written by this bench (a grid of `N × N` quads) before
//! the measurement starts, streamed to disk.
//!
//! `cargo bench -p scenery3d-scene --bench model_load -- [N] [ply|glb]` (default 1000, both).

use std::io::Write;
use std::time::Instant;

fn peak_rss_bytes() -> u64 {
    // SAFETY: getrusage writes into the struct we pass; RUSAGE_SELF is always valid.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) };
    u.ru_maxrss as u64 * 1024
}

fn height(i: usize, j: usize) -> f32 {
    ((i as f32) * 0.05).sin() * ((j as f32) * 0.07).cos() * 3.0
}

fn write_ply(path: &std::path::Path, n: usize) {
    let f = std::fs::File::create(path).unwrap_or_else(|e| panic!("{e}"));
    let mut w = std::io::BufWriter::new(f);
    let v = (n + 1) * (n + 1);
    let header = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {v}\nproperty float x\nproperty float y\n\
         property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        2 * n * n
    );
    w.write_all(header.as_bytes()).unwrap_or_else(|e| panic!("{e}"));
    for j in 0..=n {
        for i in 0..=n {
            for c in [i as f32, j as f32, height(i, j)] {
                w.write_all(&c.to_le_bytes()).unwrap_or_else(|e| panic!("{e}"));
            }
            w.write_all(&[(i % 256) as u8, (j % 256) as u8, 90]).unwrap_or_else(|e| panic!("{e}"));
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = (j * (n + 1) + i) as i32;
            let s = (n + 1) as i32;
            for t in [[a, a + 1, a + s + 1], [a, a + s + 1, a + s]] {
                w.write_all(&[3]).unwrap_or_else(|e| panic!("{e}"));
                for k in t {
                    w.write_all(&k.to_le_bytes()).unwrap_or_else(|e| panic!("{e}"));
                }
            }
        }
    }
    w.flush().unwrap_or_else(|e| panic!("{e}"));
}

fn write_glb(path: &std::path::Path, n: usize) {
    let v = (n + 1) * (n + 1);
    let t = 2 * n * n;
    let (pos_len, col_len, idx_len) = (v * 12, v * 4, t * 12);
    let bin_len = pos_len + col_len + idx_len;
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"COLOR_0":1}},"indices":2}}]}}],
"buffers":[{{"byteLength":{bin_len}}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{pos_len}}},{{"buffer":0,"byteOffset":{pos_len},"byteLength":{col_len}}},
{{"buffer":0,"byteOffset":{},"byteLength":{idx_len}}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":{v},"type":"VEC3","min":[0,-3,-{n}],"max":[{n},3,0]}},
{{"bufferView":1,"componentType":5121,"normalized":true,"count":{v},"type":"VEC4"}},
{{"bufferView":2,"componentType":5125,"count":{},"type":"SCALAR"}}]}}"#,
        pos_len + col_len,
        3 * t
    );
    let mut json = json.into_bytes();
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    let f = std::fs::File::create(path).unwrap_or_else(|e| panic!("{e}"));
    let mut w = std::io::BufWriter::new(f);
    let total = 12 + 8 + json.len() + 8 + bin_len;
    let mut put = |b: &[u8]| w.write_all(b).unwrap_or_else(|e| panic!("{e}"));
    put(b"glTF");
    put(&2u32.to_le_bytes());
    put(&(total as u32).to_le_bytes());
    put(&(json.len() as u32).to_le_bytes());
    put(b"JSON");
    put(&json);
    put(&(bin_len as u32).to_le_bytes());
    put(b"BIN\0");
    // glTF is y-up: (x, y, z)_glTF = (x_world, z_world, −y_world).
    for j in 0..=n {
        for i in 0..=n {
            for c in [i as f32, height(i, j), -(j as f32)] {
                put(&c.to_le_bytes());
            }
        }
    }
    for j in 0..=n {
        for i in 0..=n {
            put(&[(i % 256) as u8, (j % 256) as u8, 90, 255]);
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = (j * (n + 1) + i) as u32;
            let s = (n + 1) as u32;
            for k in [a, a + 1, a + s + 1, a, a + s + 1, a + s] {
                put(&k.to_le_bytes());
            }
        }
    }
    w.flush().unwrap_or_else(|e| panic!("{e}"));
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let n: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(1000);
    let which: Vec<&str> = match args.get(1).map(String::as_str) {
        Some(w) => vec![w],
        None => vec!["ply", "glb"],
    };
    if which.len() > 1 {
        // One process per format, so each peak is its own.
        for w in which {
            let exe = std::env::current_exe().unwrap_or_else(|e| panic!("{e}"));
            let st = std::process::Command::new(exe).arg(n.to_string()).arg(w).status();
            assert!(st.is_ok_and(|s| s.success()), "{w} failed");
        }
        return;
    }
    let d = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let name = format!("terrain.{}", which[0]);
    let path = d.path().join(&name);
    if which[0] == "ply" {
        write_ply(&path, n)
    } else {
        write_glb(&path, n)
    }
    let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let before = peak_rss_bytes();
    let t = Instant::now();
    let src = scene::SceneSource::ModelFile(scene::source::SceneRoot::Dir(d.path().to_path_buf()), name.clone());
    let s = scene::load_scene(src, &scene::LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let secs = t.elapsed().as_secs_f64();
    let peak = peak_rss_bytes();
    let tris = s.mesh.triangle_count();
    assert_eq!(tris, 2 * n * n);
    println!(
        "{name}: {tris} triangles, {} vertices, file {:.1} MiB: load {:.2} s ({:.1} M triangles/s), peak RSS {:.0} MiB \
         ({:.0} bytes/triangle; {:.0} MiB before loading); colours {}",
        s.mesh.vertices.len(),
        size as f64 / 1048576.0,
        secs,
        tris as f64 / secs / 1e6,
        peak as f64 / 1048576.0,
        peak as f64 / tris as f64,
        before as f64 / 1048576.0,
        s.vertex_colors.len()
    );
}
