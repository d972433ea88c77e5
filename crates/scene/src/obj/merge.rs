//! Merging parsed chunks: line numbers and element counts become global, chunk-local
//! (relative) indices are resolved, and every index is checked against the file's totals.

use super::parse::{face_lines, Chunk, Event, LOCAL, LOCAL_BIAS, MISSING};
use super::parts::Parts;
use crate::diag::{Diagnostic, Error, Result, Warnings};

/// Flag in `face_len` marking a face skipped for a bad index.
pub(crate) const SKIPPED: u32 = 0x8000_0000;

/// The parsed file with global indices.
pub(crate) struct Merged {
    pub chunks: Vec<Chunk>,
    /// Global 1-based line of each chunk's first line, minus one.
    pub line_base: Vec<u32>,
    /// Per chunk: how many positions, texture coordinates and normals come before it.
    pub bases: Vec<[usize; 3]>,
    /// Positions, texture coordinates and normals in the file.
    pub totals: [usize; 3],
    /// The chunks' elements, indexed by the file's 0-based index (moved out of the chunks).
    pub positions: Parts<[f32; 3]>,
    pub texcoords: Parts<[f32; 2]>,
    pub normals: Parts<[f32; 3]>,
    pub lines: usize,
}

pub(crate) fn merge(file: &str, mut chunks: Vec<Chunk>, warnings: &mut Warnings) -> Result<Merged> {
    let mut line_base = Vec::with_capacity(chunks.len());
    let mut bases = Vec::with_capacity(chunks.len());
    let (mut lb, mut vb, mut tb, mut nb) = (0u32, 0usize, 0usize, 0usize);
    for c in &chunks {
        line_base.push(lb);
        bases.push([vb, tb, nb]);
        lb = lb.saturating_add(c.lines);
        vb += c.positions.len();
        tb += c.texcoords.len();
        nb += c.normals.len();
    }
    let totals = [vb, tb, nb];
    // Warnings and the first error, in file order; once-per-file warnings only where first seen.
    let mut once_seen: Vec<String> = Vec::new();
    for (ci, c) in chunks.iter_mut().enumerate() {
        for d in c.warnings.drain(..) {
            if let Some(key) = d.once {
                if once_seen.contains(&key) {
                    continue;
                }
                once_seen.push(key);
            }
            warnings.push(Diagnostic::warning(file, Some(line_base[ci] + d.line + 1), Some(d.col), d.message));
        }
        for _ in 0..c.suppressed {
            warnings.count_suppressed();
        }
        if let Some(e) = c.error.take() {
            return Err(Error::At(Diagnostic::error(file, Some(line_base[ci] + e.line + 1), Some(e.col), e.message)));
        }
    }
    // The element lists stay where the chunks put them.
    let positions = Parts::new(chunks.iter_mut().map(|c| std::mem::take(&mut c.positions)));
    let texcoords = Parts::new(chunks.iter_mut().map(|c| std::mem::take(&mut c.texcoords)));
    let normals = Parts::new(chunks.iter_mut().map(|c| std::mem::take(&mut c.normals)));
    Ok(Merged { chunks, line_base, bases, totals, positions, texcoords, normals, lines: lb as usize })
}

/// Faces that lost a texture coordinate ([0]) or a normal ([1]) reference (outside the file,
/// or a normal that is not finite), and faces skipped for a vertex whose coordinates are not
/// finite ([2]): how many, and the first one's (chunk-local line, message).
#[derive(Debug, Default)]
pub(crate) struct Dropped {
    /// Faces per kind.
    pub faces: [usize; 3],
    /// The first such face per kind: (chunk-local line, message).
    pub first: [Option<(u32, String)>; 3],
}

impl Dropped {
    fn count(&mut self, kind: usize, line: u32, what: impl FnOnce() -> String) {
        self.faces[kind] += 1;
        if self.first[kind].is_none() {
            self.first[kind] = Some((line, what()));
        }
    }
}

/// Positions and normals that were not finite in the file (stored as NaN), when there are any:
/// faces using such a position are skipped, such a normal is computed instead.
#[derive(Clone, Copy, Default)]
pub(crate) struct NonFinite<'a> {
    pub positions: Option<&'a Parts<[f32; 3]>>,
    pub normals: Option<&'a Parts<[f32; 3]>>,
}

/// Turns the chunk's encoded indices into global 0-based ones. A face with a vertex index
/// outside the file is flagged [`SKIPPED`] and reported as (local line, message); a texture
/// coordinate or normal index outside the file is dropped from the corner (the UV becomes 0, the
/// normal is computed) and counted in [`Dropped`].
pub(crate) fn resolve(
    c: &mut Chunk,
    base: [usize; 3],
    totals: [usize; 3],
    nonfinite: NonFinite<'_>,
) -> (Vec<(u32, String)>, Dropped) {
    const NAMES: [&str; 3] = ["vertex", "texture coordinate", "normal"];
    let mut problems = Vec::new();
    let mut dropped = Dropped::default();
    let mut lost_normal = false;
    let mut start = 0usize;
    let mut pos = nonfinite.positions.map(Parts::cursor);
    let mut nrm = nonfinite.normals.map(Parts::cursor);
    // Not finite: stored as NaN by the parser.
    let nan = |c: &mut Option<super::parts::Cursor<'_, [f32; 3]>>, g: usize| {
        c.as_mut().is_some_and(|c| c.get(g).is_some_and(|p| p[0].is_nan()))
    };
    let lines = face_lines(&c.face_line, c.face_len.len());
    // Resolving changes indices kind by kind: the corners become triples.
    let corners = c.corners.triples();
    for (len, line) in c.face_len.list().iter_mut().zip(lines) {
        let n = *len as usize;
        let mut bad: Option<String> = None;
        let mut lost = [false; 3];
        for corner in &mut corners[start..start + n] {
            for k in 0..3 {
                let e = corner[k];
                if e == MISSING {
                    continue;
                }
                let g: i64 =
                    if e & LOCAL != 0 { base[k] as i64 + ((e & !LOCAL) as i64 - LOCAL_BIAS) } else { e as i64 };
                if g < 0 || g as usize >= totals[k] {
                    let what = if g < 0 {
                        format!("face refers to a {} before the first one", NAMES[k])
                    } else {
                        format!("face refers to {} {} but the file has {}", NAMES[k], g + 1, totals[k])
                    };
                    if k == 0 {
                        if bad.is_none() {
                            bad = Some(format!("{what}; face skipped"));
                        }
                    } else if !lost[k - 1] {
                        lost[k - 1] = true;
                        dropped.count(k - 1, line, || what);
                    }
                    corner[k] = MISSING;
                    lost_normal |= k == 2;
                    continue;
                }
                corner[k] = g as u32;
                let g = g as usize;
                if k == 0 && nan(&mut pos, g) {
                    if bad.is_none() && !lost[2] {
                        lost[2] = true;
                        dropped
                            .count(2, line, || format!("face uses vertex {}, whose coordinates are not finite", g + 1));
                    }
                } else if k == 2 && nan(&mut nrm, g) {
                    corner[k] = MISSING;
                    lost_normal = true;
                    if !lost[1] {
                        lost[1] = true;
                        dropped.count(1, line, || format!("face uses normal {}, which is not finite", g + 1));
                    }
                }
            }
        }
        if let Some(msg) = bad {
            *len |= SKIPPED;
            if problems.len() < 200 {
                problems.push((line, msg));
            }
        } else if lost[2] {
            *len |= SKIPPED;
        }
        start += n;
    }
    c.normal_missing |= lost_normal;
    // Face lines are only needed for these messages.
    c.face_line = Vec::new();
    (problems, dropped)
}

/// Whether [`resolve`] would change anything in `c`: some index is chunk-local or past the
/// file's totals ([`Chunk::max_index`]), or some position or normal is not finite. When not,
/// every index is already global and in range.
pub(crate) fn needs_resolve(c: &Chunk, totals: [usize; 3], nonfinite: NonFinite<'_>) -> bool {
    nonfinite.positions.is_some()
        || nonfinite.normals.is_some()
        || (0..3).any(|k| c.max_index[k] as usize > totals[k] || totals[k] >= LOCAL as usize)
}

/// Iterates the events of all chunks with global face numbers (used by the builder).
pub(crate) fn events(m: &Merged) -> impl Iterator<Item = (usize, &Event, u32)> {
    let mut face_base = 0usize;
    m.chunks.iter().enumerate().flat_map(move |(ci, c)| {
        let fb = face_base;
        face_base += c.face_len.len();
        let lb = m.line_base[ci];
        c.events.iter().map(move |(f, e, l)| (fb + *f as usize, e, lb + l + 1))
    })
}
