//! Wavefront OBJ loading: memory-mapped text cut into chunks of whole lines, parsed on all
//! cores ([`parse`]), merged ([`merge`]) and built into a deduplicated, indexed, GPU-ready
//! [`Mesh`] ([`build`]).
//!
//! Accepted: `v` (a `w` or vertex colours are ignored), `vt`, `vn`, `f` in the forms `v`,
//! `v/t`, `v/t/n`, `v//n` with positive or negative indices, polygons of any size (concave
//! ones too), `o`, `g`, `usemtl`, `mtllib`, `s`, `\` line continuation, LF/CRLF/CR line ends,
//! a UTF-8 byte-order mark. A face may have at most [`MAX_FACE_CORNERS`] corners; a longer one
//! is an error naming its line and the column where the limit is passed. `l` and `p` are
//! skipped with one warning; so are free-form geometry statements. Faces with bad vertex indices are skipped with a warning naming the
//! line; a bad texture coordinate or normal index only drops that attribute (UV 0, computed
//! normal). Numbers are read as tinyobjloader and assimp read them: a token with characters
//! after a decimal (`3.1+e2`) gives that decimal and a warning; `nan`, `inf` and values past the
//! `f64` range are warnings (the vertex is left out with the faces that use it, a normal is
//! computed, a texture coordinate reads 0); a token that is no number at all is an error, and so
//! is UTF-16 text.

mod build;
mod corners;
mod dedup;
mod face_lens;
mod fast_number;
mod merge;
pub(crate) mod parse;
mod parts;
pub mod triangulate;

use crate::coords::ModelTransform;
use crate::diag::{Result, Warnings};
use crate::mesh::Mesh;
use crate::source::Bytes;
use rayon::prelude::*;

/// The most corners one face may have (4 194 304): enough for any real polygon, and a bound on
/// what one line of a hostile file can make the triangulator do.
pub const MAX_FACE_CORNERS: usize = 1 << 22;

/// How to load an OBJ file.
#[derive(Debug, Clone, Copy)]
pub struct ObjOptions {
    /// Model → world transform applied to positions and normals.
    pub transform: ModelTransform,
    /// Ignore the file's normals and compute area-weighted ones (scenery3d.ini's
    /// `scenery_generate_normals` / `ground_generate_normals`).
    pub generate_normals: bool,
    /// Target chunk size in bytes (0 = automatic: sixteen chunks per core, 1–8 MiB each).
    pub chunk_bytes: usize,
}

impl Default for ObjOptions {
    fn default() -> Self {
        ObjOptions { transform: ModelTransform::identity(), generate_normals: false, chunk_bytes: 0 }
    }
}

/// An `mtllib` statement: the raw rest of its line and the 1-based line number.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MtlLibRef {
    /// Everything after `mtllib`, trimmed (one or several file names).
    pub text: String,
    /// 1-based line in the OBJ file.
    pub line: u32,
}

/// How many elements the file held before building.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ObjCounts {
    /// `v` lines.
    pub positions: usize,
    /// `vt` lines.
    pub texcoords: usize,
    /// `vn` lines.
    pub normals: usize,
    /// Faces kept.
    pub faces: usize,
    /// Physical lines.
    pub lines: usize,
}

/// A loaded OBJ model.
#[derive(Debug, Clone, Default)]
pub struct ObjModel {
    /// The indexed mesh; each group's `material` indexes [`ObjModel::material_names`].
    pub mesh: Mesh,
    /// The `usemtl` names in order of first use ("" for faces before any `usemtl`).
    pub material_names: Vec<String>,
    /// The `mtllib` statements in file order.
    pub mtllibs: Vec<MtlLibRef>,
    /// What the file held.
    pub counts: ObjCounts,
}

/// Loads the OBJ text `data` (the content of `file`, used in messages). Warnings go to
/// `warnings`; an unusable file gives an error `FILE:LINE:COL: message`.
pub fn load_obj(file: &str, data: &Bytes, opts: &ObjOptions, warnings: &mut Warnings) -> Result<ObjModel> {
    if let Some(kind) = crate::text::utf16_kind(data) {
        return Err(crate::diag::Error::at(file, None, None, crate::text::utf16_message(kind)));
    }
    let ranges = split_chunks(data, opts.chunk_bytes);
    let chunks: Vec<parse::Chunk> = ranges
        .par_iter()
        .map(|r| {
            let c = parse::parse_chunk(&data[r.clone()], &opts.transform);
            data.release(r.clone());
            c
        })
        .collect();
    let merged = merge::merge(file, chunks, warnings)?;
    Ok(build::build(file, merged, opts, warnings))
}

/// Cuts `data` into ranges of whole logical lines (never inside a `\` continuation).
pub(crate) fn split_chunks(data: &[u8], chunk_bytes: usize) -> Vec<std::ops::Range<usize>> {
    let len = data.len();
    let target = if chunk_bytes > 0 {
        chunk_bytes
    } else {
        let threads = rayon::current_num_threads().max(1);
        // Small chunks keep few mapped pages resident at once (each is released after parsing).
        (len / (threads * 16)).clamp(1 << 20, 8 << 20)
    };
    let mut out = Vec::new();
    let mut start = 0usize;
    while start < len {
        let mut cut = (start + target).min(len);
        if cut < len {
            // Move to the start of the next line that does not continue the previous one.
            loop {
                let Some(i) = memchr::memchr2(b'\n', b'\r', &data[cut..]) else {
                    cut = len;
                    break;
                };
                let e = cut + i;
                let next = if data[e] == b'\r' && data.get(e + 1) == Some(&b'\n') { e + 2 } else { e + 1 };
                // The line ending at e: find its start to check for a trailing backslash.
                let line_start = data[..e].iter().rposition(|b| *b == b'\n' || *b == b'\r').map_or(0, |p| p + 1);
                if data[e] == b'\n' && e > 0 && data[e - 1] == b'\r' {
                    // CRLF: the line ends before the CR.
                    if !parse::ends_with_backslash(&data[line_start.min(e - 1)..e - 1]) {
                        cut = next;
                        break;
                    }
                } else if !parse::ends_with_backslash(&data[line_start..e]) {
                    cut = next;
                    break;
                }
                cut = next;
                if cut >= len {
                    cut = len;
                    break;
                }
            }
        }
        out.push(start..cut);
        start = cut;
    }
    out
}

#[cfg(test)]
mod tests;
