//! Where scene files come from: a folder on disk or a scene embedded in the program, with
//! Stellarium's path habits (backslashes, names whose case differs on disk) and gzip.

use crate::diag::{Error, Result};
use std::collections::HashMap;
use std::io::Read;
use std::ops::Deref;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// A scene folder compiled into the program (see [`crate::builtin`]).
#[derive(Debug)]
pub struct EmbeddedScene {
    /// The scene id (its folder name).
    pub id: &'static str,
    /// (relative path with `/`, content) for every file.
    pub files: &'static [(&'static str, &'static [u8])],
}

/// The bytes of a file: memory-mapped, read into memory (decompressed), or built in.
pub enum Bytes {
    /// A read-only memory map of a file on disk.
    Mapped(memmap2::Mmap),
    /// Bytes owned in memory (a decompressed `.gz`, a small file).
    Owned(Vec<u8>),
    /// Bytes compiled into the program.
    Static(&'static [u8]),
}

impl Deref for Bytes {
    type Target = [u8];
    fn deref(&self) -> &[u8] {
        match self {
            Bytes::Mapped(m) => m,
            Bytes::Owned(v) => v,
            Bytes::Static(s) => s,
        }
    }
}

impl Bytes {
    /// Tells the kernel it may drop the pages of `range` from memory (they are re-read from
    /// the file if touched again). Used by the OBJ loader after each chunk is parsed, so that a
    /// mapped file does not stay resident. A no-op for bytes that are not mapped.
    pub fn release(&self, range: std::ops::Range<usize>) {
        #[cfg(unix)]
        if let Bytes::Mapped(m) = self {
            let page = 4096;
            let start = range.start.div_ceil(page) * page;
            let end = (range.end / page) * page;
            if end > start {
                // SAFETY: the map is read-only and backed by a file, so MADV_DONTNEED only drops
                // clean pages, which the kernel reads back from the file on the next access; no
                // reference into the map observes different bytes.
                unsafe {
                    let _ = m.unchecked_advise_range(memmap2::UncheckedAdvice::DontNeed, start, end - start);
                }
            }
        }
        #[cfg(not(unix))]
        let _ = range;
    }
}

/// Limits on what reading a file may cost.
///
/// A `.gz` may inflate to at most `max_inflated` bytes, and beyond `ratio_floor` bytes to at
/// most `max_ratio` times its compressed size. Real OBJ files compress 3–10×; a file that
/// inflates a thousandfold is a decompression bomb, not a model.
#[derive(Debug, Clone, Copy)]
pub struct ReadLimits {
    /// Absolute limit on the inflated size, bytes (default 8 GiB).
    pub max_inflated: u64,
    /// Largest inflated/compressed ratio accepted above `ratio_floor` (default 100).
    pub max_ratio: u64,
    /// Size below which the ratio is not checked, bytes (default 256 MiB).
    pub ratio_floor: u64,
}

impl Default for ReadLimits {
    fn default() -> Self {
        ReadLimits { max_inflated: 8 << 30, max_ratio: 100, ratio_floor: 256 << 20 }
    }
}

impl ReadLimits {
    /// The inflated size allowed for `compressed` bytes of gzip data.
    pub fn inflated_limit(&self, compressed: u64) -> u64 {
        self.max_inflated.min(self.ratio_floor.max(compressed.saturating_mul(self.max_ratio)))
    }
}

/// A file found in a scene root.
#[derive(Debug, Clone)]
pub enum Located {
    /// A file on disk.
    Disk(PathBuf),
    /// A built-in file: (display name, bytes).
    Embedded(String, &'static [u8]),
    /// Bytes held in memory under a display name (an image inside a glTF buffer or a data
    /// URI: `model.glb#image0`).
    Memory(String, std::sync::Arc<[u8]>),
}

impl Located {
    /// The name shown to the user: the path, or `builtin:ID/FILE`.
    pub fn display(&self) -> String {
        match self {
            Located::Disk(p) => p.display().to_string(),
            Located::Embedded(name, _) | Located::Memory(name, _) => name.clone(),
        }
    }

    /// The file name's last component, lower-cased.
    fn lower_name(&self) -> String {
        match self {
            Located::Disk(p) => p.file_name().map(|n| n.to_string_lossy().to_lowercase()).unwrap_or_default(),
            Located::Embedded(n, _) | Located::Memory(n, _) => n.rsplit('/').next().unwrap_or("").to_lowercase(),
        }
    }

    /// Reads the file; a name ending in `.gz` (or gzip magic bytes) is inflated, at most to
    /// `limits.max_inflated` bytes. Large plain files are memory-mapped.
    pub fn read(&self, limits: ReadLimits) -> Result<Bytes> {
        let raw = match self {
            Located::Disk(p) => {
                let io = |error| Error::Io { path: p.display().to_string(), error };
                let f = std::fs::File::open(p).map_err(io)?;
                let len = f.metadata().map_err(io)?.len();
                if len == 0 {
                    Bytes::Owned(Vec::new())
                } else if len < 64 * 1024 {
                    let mut v = Vec::with_capacity(len as usize);
                    (&f).read_to_end(&mut v).map_err(io)?;
                    Bytes::Owned(v)
                } else {
                    // SAFETY: the map is read-only. A file truncated by another program while
                    // mapped would raise SIGBUS; scene files are not written while a scene loads,
                    // and scenery3d itself never writes into a scene folder.
                    let m = unsafe { memmap2::Mmap::map(&f) }.map_err(io)?;
                    Bytes::Mapped(m)
                }
            }
            Located::Embedded(_, b) => Bytes::Static(b),
            Located::Memory(_, b) => Bytes::Owned(b.to_vec()),
        };
        let is_gz = self.lower_name().ends_with(".gz") || raw.starts_with(&[0x1f, 0x8b]);
        if !is_gz {
            return Ok(raw);
        }
        inflate(&self.display(), &raw, limits).map(Bytes::Owned)
    }
}

/// Inflates a gzip stream (several members allowed), refusing to grow past the limit.
fn inflate(name: &str, data: &[u8], limits: ReadLimits) -> Result<Vec<u8>> {
    // The gzip trailer stores the size modulo 2^32: a hint for the allocation only.
    let hint = if data.len() >= 4 {
        let t = &data[data.len() - 4..];
        u32::from_le_bytes([t[0], t[1], t[2], t[3]]) as u64
    } else {
        0
    };
    let limit = limits.inflated_limit(data.len() as u64);
    let mut out = Vec::with_capacity(hint.min(limit).min(data.len() as u64 * 20) as usize);
    let dec = flate2::read::MultiGzDecoder::new(data);
    let mut limited = dec.take(limit + 1);
    limited.read_to_end(&mut out).map_err(|e| {
        Error::at(name, None, None, format!("corrupt or truncated gzip data ({e}); the file cannot be read"))
    })?;
    if out.len() as u64 > limit {
        return Err(Error::at(
            name,
            None,
            None,
            format!(
                "inflates beyond {} MiB ({} MiB compressed), the limit for compressed files; refusing to read it",
                limit >> 20,
                data.len() >> 20
            ),
        ));
    }
    Ok(out)
}

/// The root of a scene: a folder, or an embedded scene.
#[derive(Debug)]
pub enum SceneRoot {
    /// A folder on disk (scenery3d never writes into it).
    Dir(PathBuf),
    /// A scene compiled into the program.
    Embedded(&'static EmbeddedScene),
}

/// Turns a path written in a scene file into `/`-separated relative components.
pub fn normalize_rel(path: &str) -> String {
    let p = path.trim().trim_matches('"').replace('\\', "/");
    let p = p.strip_prefix("./").unwrap_or(&p).to_string();
    p
}

/// What looking up a file name in a scene root found.
#[derive(Debug, Clone)]
pub enum Lookup {
    /// The file.
    Found(Located),
    /// No such file (inside the root).
    Missing,
    /// The name leads outside the scene folder (an absolute path, `..` above the root, or a
    /// symbolic link out of it) and outside paths are not allowed: not looked at.
    Outside,
}

/// The message part for a path refused by [`Lookup::Outside`].
pub const OUTSIDE: &str = "is outside the scene folder and was not read (scenes are shared: only files in \
                           the folder and its subfolders are read unless you pass --allow-outside-paths)";

/// Resolves file names against a root, caching folder listings for the case-insensitive
/// fallback (scenes exported on Windows name `Texture.JPG` for `texture.jpg`). Names are
/// confined to the root and its subfolders unless [`Resolver::allow_outside`] is set.
#[derive(Debug)]
pub struct Resolver {
    root: SceneRoot,
    listings: Mutex<HashMap<PathBuf, Vec<std::ffi::OsString>>>,
    allow_outside: bool,
    /// The root folder with symbolic links resolved, once asked for.
    canonical_root: std::sync::OnceLock<Option<PathBuf>>,
}

impl Resolver {
    /// A resolver for `root` that reads only inside it.
    pub fn new(root: SceneRoot) -> Resolver {
        Resolver {
            root,
            listings: Mutex::new(HashMap::new()),
            allow_outside: false,
            canonical_root: std::sync::OnceLock::new(),
        }
    }

    /// Whether names may lead outside the root (absolute paths, `..` above it, links out of
    /// it): the command line's `--allow-outside-paths`.
    pub fn allow_outside(mut self, allow: bool) -> Resolver {
        self.allow_outside = allow;
        self
    }

    /// The root.
    pub fn root(&self) -> &SceneRoot {
        &self.root
    }

    /// How the root is shown: the folder path, or `builtin:ID`.
    pub fn root_display(&self) -> String {
        match &self.root {
            SceneRoot::Dir(p) => p.display().to_string(),
            SceneRoot::Embedded(e) => format!("builtin:{}", e.id),
        }
    }

    /// How `rel` would be shown if it existed (for "missing file" messages).
    pub fn display_of(&self, rel: &str) -> String {
        let rel = normalize_rel(rel);
        match &self.root {
            SceneRoot::Dir(p) => p.join(&rel).display().to_string(),
            SceneRoot::Embedded(e) => format!("builtin:{}/{rel}", e.id),
        }
    }

    /// Finds `rel` (relative to `base`, a folder inside the root given as a relative path, or
    /// ""), exactly or else by a case-insensitive match of each component; `None` when it is
    /// missing or outside the root (see [`Resolver::locate`]).
    pub fn find(&self, base: &str, rel: &str) -> Option<Located> {
        match self.locate(base, rel) {
            Lookup::Found(l) => Some(l),
            Lookup::Missing | Lookup::Outside => None,
        }
    }

    /// Looks `rel` up as [`Resolver::find`] does, saying whether a name that is not found was
    /// refused for leading outside the root.
    pub fn locate(&self, base: &str, rel: &str) -> Lookup {
        let rel = normalize_rel(rel);
        if rel.is_empty() {
            return Lookup::Missing;
        }
        let joined = if base.is_empty() || rel.starts_with('/') { rel.clone() } else { format!("{base}/{rel}") };
        if !self.allow_outside && (is_absolute_name(&joined) || climbs_out(&joined)) {
            return Lookup::Outside;
        }
        let found = self.find_joined(&joined);
        match found {
            Some(Located::Disk(p)) if !self.allow_outside && !self.inside(&p) => Lookup::Outside,
            Some(l) => Lookup::Found(l),
            None => Lookup::Missing,
        }
    }

    /// Whether the file `p` (found under a folder root) lies in the root once symbolic links are
    /// resolved.
    fn inside(&self, p: &Path) -> bool {
        let SceneRoot::Dir(dir) = &self.root else { return true };
        let root = self.canonical_root.get_or_init(|| {
            // An empty folder path (the parent of a bare file name) is the current folder.
            std::fs::canonicalize(if dir.as_os_str().is_empty() { Path::new(".") } else { dir }).ok()
        });
        match (root, std::fs::canonicalize(p)) {
            (Some(root), Ok(real)) => real.starts_with(root),
            // A root that cannot be resolved: the names were checked as written (no absolute
            // path, no `..` above the root) before the file was found.
            (None, _) => true,
            (Some(_), Err(_)) => false,
        }
    }

    fn find_joined(&self, joined: &str) -> Option<Located> {
        let joined = joined.to_string();
        match &self.root {
            SceneRoot::Embedded(e) => {
                let want = collapse_dots(&joined);
                e.files
                    .iter()
                    .find(|(n, _)| *n == want)
                    .or_else(|| e.files.iter().find(|(n, _)| n.eq_ignore_ascii_case(&want)))
                    .map(|(n, b)| Located::Embedded(format!("builtin:{}/{n}", e.id), b))
            }
            SceneRoot::Dir(dir) => {
                let full = if Path::new(&joined).is_absolute() { PathBuf::from(&joined) } else { dir.join(&joined) };
                if full.is_file() {
                    return Some(Located::Disk(full));
                }
                // Case-insensitive walk from the root (or from / for absolute paths).
                let (mut cur, comps) = if Path::new(&joined).is_absolute() {
                    (PathBuf::from("/"), joined.trim_start_matches('/').to_string())
                } else {
                    (dir.clone(), joined.clone())
                };
                let parts: Vec<&str> = comps.split('/').filter(|c| !c.is_empty() && *c != ".").collect();
                for (i, comp) in parts.iter().enumerate() {
                    if *comp == ".." {
                        cur.pop();
                        continue;
                    }
                    let exact = cur.join(comp);
                    let last = i + 1 == parts.len();
                    if (last && exact.is_file()) || (!last && exact.is_dir()) {
                        cur = exact;
                        continue;
                    }
                    let found = self.list(&cur).into_iter().find(|n| n.to_string_lossy().eq_ignore_ascii_case(comp))?;
                    cur = cur.join(found);
                }
                cur.is_file().then_some(Located::Disk(cur))
            }
        }
    }

    fn list(&self, dir: &Path) -> Vec<std::ffi::OsString> {
        let mut cache = match self.listings.lock() {
            Ok(c) => c,
            Err(poisoned) => poisoned.into_inner(),
        };
        cache
            .entry(dir.to_path_buf())
            .or_insert_with(|| {
                std::fs::read_dir(dir)
                    .map(|rd| rd.filter_map(|e| e.ok()).map(|e| e.file_name()).collect())
                    .unwrap_or_default()
            })
            .clone()
    }
}

/// An absolute name: `/…`, or a Windows drive (`C:/…`) or share (`//server/…`).
fn is_absolute_name(p: &str) -> bool {
    let b = p.as_bytes();
    p.starts_with('/') || (b.len() >= 2 && b[0].is_ascii_alphabetic() && b[1] == b':')
}

/// Whether a `/`-separated relative path goes above its starting folder at some point.
fn climbs_out(p: &str) -> bool {
    let mut depth = 0i64;
    for c in p.split('/') {
        match c {
            "" | "." => {}
            ".." => {
                depth -= 1;
                if depth < 0 {
                    return true;
                }
            }
            _ => depth += 1,
        }
    }
    false
}

/// Removes `.` and `a/..` pairs from a `/`-separated relative path.
fn collapse_dots(p: &str) -> String {
    let mut out: Vec<&str> = Vec::new();
    for c in p.split('/') {
        match c {
            "" | "." => {}
            ".." => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out.join("/")
}

/// The folder part of a relative path ("" for a file at the root).
pub fn parent_of(rel: &str) -> String {
    let rel = normalize_rel(rel);
    match rel.rfind('/') {
        Some(i) => rel[..i].to_string(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn case_insensitive_and_backslashes() {
        let d = tempfile::tempdir().expect("tempdir");
        std::fs::create_dir(d.path().join("Tex")).expect("mkdir");
        std::fs::write(d.path().join("Tex/Stone.PNG"), b"x").expect("write");
        let r = Resolver::new(SceneRoot::Dir(d.path().to_path_buf()));
        let f = r.find("", "tex\\stone.png").expect("found");
        assert!(f.display().ends_with("Tex/Stone.PNG"), "{}", f.display());
        assert!(r.find("", "tex/missing.png").is_none());
        assert!(r.find("Tex", "../tex/STONE.png").is_some());
    }

    #[test]
    fn names_stay_inside_the_root_unless_allowed() {
        let top = tempfile::tempdir().expect("tempdir");
        let root = top.path().join("scene");
        std::fs::create_dir_all(root.join("models")).expect("mkdir");
        std::fs::write(root.join("models/a.mtl"), b"x").expect("write");
        std::fs::write(top.path().join("secret.txt"), b"x").expect("write");
        let r = Resolver::new(SceneRoot::Dir(root.clone()));
        assert!(matches!(r.locate("models", "a.mtl"), Lookup::Found(_)));
        assert!(matches!(r.locate("models", "../models/./a.mtl"), Lookup::Found(_)), "subfolders and back");
        assert!(matches!(r.locate("models", "../../secret.txt"), Lookup::Outside));
        assert!(matches!(r.locate("", "..\\secret.txt"), Lookup::Outside));
        assert!(matches!(r.locate("", "models/../../scene/models/a.mtl"), Lookup::Outside), "leaves, then returns");
        let abs = top.path().join("secret.txt").display().to_string();
        assert!(matches!(r.locate("", &abs), Lookup::Outside));
        assert!(matches!(r.locate("", "C:\\Windows\\win.ini"), Lookup::Outside));
        assert!(matches!(r.locate("", "../nothing.txt"), Lookup::Outside), "refused before looking");
        assert!(matches!(r.locate("", "models/none.mtl"), Lookup::Missing));
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(top.path().join("secret.txt"), root.join("link.txt")).expect("symlink");
            assert!(matches!(r.locate("", "link.txt"), Lookup::Outside), "a link out of the folder");
        }
        // The parent of a bare file name is the empty path: the current folder.
        let cwd = Resolver::new(SceneRoot::Dir(PathBuf::new()));
        assert!(matches!(cwd.locate("", "Cargo.toml"), Lookup::Found(_)), "a file in the current folder");
        let open = Resolver::new(SceneRoot::Dir(root)).allow_outside(true);
        assert!(matches!(open.locate("models", "../../secret.txt"), Lookup::Found(_)));
        assert!(matches!(open.locate("", &abs), Lookup::Found(_)));
    }

    #[test]
    fn gzip_limits_and_corruption() {
        let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        enc.write_all(&vec![b'a'; 1 << 20]).expect("compress");
        let gz = enc.finish().expect("finish");
        let small = ReadLimits { max_inflated: 1000, ..Default::default() };
        let e = inflate("bomb.obj.gz", &gz, small).expect_err("limit");
        assert!(e.to_string().starts_with("bomb.obj.gz: inflates beyond"), "{e}");
        let ok = inflate("a.gz", &gz, ReadLimits::default()).expect("inflates");
        assert_eq!(ok.len(), 1 << 20);
        let e = inflate("cut.obj.gz", &gz[..gz.len() / 2], ReadLimits::default()).expect_err("truncated");
        assert!(e.to_string().contains("corrupt or truncated gzip"), "{e}");
    }
}
