//! The OBJ text parser: one chunk of the file (a run of whole lines) into flat arrays.
//!
//! Chunks are parsed independently on all cores; [`super::merge`] then resolves indices across
//! chunks. Inside a chunk nothing is allocated per line: numbers are parsed in place
//! ([`crate::number`]), positions and normals go through the model transform in `f64` and are
//! stored as `f32` in the world frame.

use super::corners::Corners;
use super::face_lens::FaceLens;
use super::fast_number::{digits8, fast_float, fast_index};
use super::MAX_FACE_CORNERS;
use crate::coords::ModelTransform;
use crate::diag::quote_bytes;
use crate::number::{parse_f64_lenient, parse_i64, Lenient, NumberError};

/// An index as stored between parsing and merging: either a 0-based global index (high bit
/// clear) or a chunk-local one (high bit set, biased by [`LOCAL_BIAS`]) that came from a
/// negative (relative) index and still needs the chunk's base added.
pub(crate) const LOCAL: u32 = 0x8000_0000;
/// Bias of chunk-local indices, so that references into earlier chunks stay representable.
pub(crate) const LOCAL_BIAS: i64 = 0x4000_0000;
/// "This corner has no texture coordinate / normal".
pub(crate) const MISSING: u32 = u32::MAX;

/// A statement that changes the state applying to the faces after it.
#[derive(Debug, Clone)]
pub(crate) enum Event {
    /// `o NAME`.
    Object(String),
    /// `g NAME...`.
    Group(String),
    /// `usemtl NAME`.
    Material(String),
    /// `s N` (0 = off).
    Smooth(u32),
    /// `mtllib ...`: the raw rest of the line.
    MtlLib(String),
}

/// A message at a chunk-local place (0-based line within the chunk, 1-based column).
#[derive(Debug, Clone)]
pub(crate) struct LocalDiag {
    pub line: u32,
    pub col: u32,
    pub message: String,
    /// Set for warnings given once per file (`l`, `p`, unknown statements): the key that
    /// identifies them, so the merge keeps only the first across chunks.
    pub once: Option<String>,
}

/// What a chunk of OBJ text holds.
#[derive(Debug, Default)]
pub(crate) struct Chunk {
    pub positions: Vec<[f32; 3]>,
    pub texcoords: Vec<[f32; 2]>,
    pub normals: Vec<[f32; 3]>,
    /// (v, vt, vn) per face corner, encoded as described at [`LOCAL`].
    pub corners: Corners,
    /// Corners per face.
    pub face_len: FaceLens,
    /// Chunk-local 0-based lines of the faces as runs (first face, its line): the faces of a
    /// run are on consecutive lines, as in most files, where this list has a few entries instead
    /// of one per face (see [`face_lines`]).
    pub face_line: Vec<(u32, u32)>,
    /// (local face index the event precedes, event, local line).
    pub events: Vec<(u32, Event, u32)>,
    pub warnings: Vec<LocalDiag>,
    pub suppressed: usize,
    /// Keywords already warned about in this chunk (`l`, `p`, unknown ones).
    pub warned: Vec<String>,
    /// The first error, which stops the load.
    pub error: Option<LocalDiag>,
    /// Physical lines in the chunk.
    pub lines: u32,
    /// Positions and normals stored as NaN because the file's value was not finite.
    pub nonfinite: [usize; 2],
    /// Per kind (v, vt, vn): the largest encoded index + 1 over the corners (wrapping, so a
    /// missing one counts 0 and a chunk-local one at least [`LOCAL`] + 1). When each is at most
    /// the file's total of its kind, every index is global and in range, and the merge's
    /// check ([`super::merge::resolve`]) has nothing to do.
    pub max_index: [u32; 3],
    /// Whether some corner has no normal index.
    pub normal_missing: bool,
}

const MAX_CHUNK_WARNINGS: usize = 200;

impl Chunk {
    fn warn(&mut self, line: u32, col: u32, message: String) {
        self.push_warning(LocalDiag { line, col, message, once: None });
    }

    fn push_warning(&mut self, d: LocalDiag) {
        if self.warnings.len() < MAX_CHUNK_WARNINGS {
            self.warnings.push(d);
        } else {
            self.suppressed += 1;
        }
    }

    /// Records the corners from `start` on (a face just kept) in [`Chunk::max_index`] and
    /// [`Chunk::normal_missing`].
    #[inline(always)]
    fn note_face(&mut self, start: usize) {
        let mut m = self.max_index;
        let mut missing = false;
        self.corners.each(start..self.corners.len(), |_, k| {
            for (mk, e) in m.iter_mut().zip(k) {
                *mk = (*mk).max(e.wrapping_add(1));
            }
            missing |= k[2] == MISSING;
        });
        self.max_index = m;
        self.normal_missing |= missing;
    }

    /// Records that the face about to be pushed (number `face_len.len()`) is on `line`.
    #[inline(always)]
    fn note_line(&mut self, line: u32) {
        let face = self.face_len.len() as u32;
        if let Some(&(f, l)) = self.face_line.last() {
            if l.wrapping_add(face - f) == line {
                return;
            }
        }
        self.face_line.push((face, line));
    }

    fn warn_once(&mut self, key: &str, line: u32, col: u32, message: String) {
        if !self.warned.iter().any(|k| k == key) {
            self.warned.push(key.to_string());
            self.push_warning(LocalDiag { line, col, message, once: Some(key.to_string()) });
        }
    }
}

/// The chunk-local line of each of `faces` faces, in order, from [`Chunk::face_line`]'s runs.
pub(crate) fn face_lines(runs: &[(u32, u32)], faces: usize) -> impl Iterator<Item = u32> + '_ {
    let mut r = 0usize;
    (0..faces as u32).map(move |f| {
        while runs.get(r + 1).is_some_and(|&(start, _)| start <= f) {
            r += 1;
        }
        runs.get(r).map_or(0, |&(start, line)| line.wrapping_add(f - start))
    })
}

#[inline]
fn is_ws(b: u8) -> bool {
    b == b' ' || b == b'\t' || b == 0x0b || b == 0x0c || b == 0
}

/// Cursor over the tokens of one logical line.
struct Tokens<'a> {
    line: &'a [u8],
    pos: usize,
}

impl<'a> Tokens<'a> {
    #[inline]
    fn next(&mut self) -> Option<(&'a [u8], usize)> {
        let l = self.line;
        let mut i = self.pos;
        while i < l.len() && is_ws(l[i]) {
            i += 1;
        }
        if i >= l.len() {
            self.pos = i;
            return None;
        }
        let start = i;
        while i < l.len() && !is_ws(l[i]) {
            i += 1;
        }
        self.pos = i;
        Some((&l[start..i], start))
    }

    /// The rest of the line, trimmed.
    fn rest(&self) -> &'a [u8] {
        let mut s = &self.line[self.pos.min(self.line.len())..];
        while let [first, tail @ ..] = s {
            if is_ws(*first) {
                s = tail;
            } else {
                break;
            }
        }
        while let [head @ .., last] = s {
            if is_ws(*last) {
                s = head;
            } else {
                break;
            }
        }
        s
    }
}

/// Parses `data` (whole lines) with `transform` applied to positions and normals. Never
/// inlined: inlined into its caller, the fast paths lose registers (measured: 2 % more
/// instructions under cachegrind).
#[inline(never)]
pub(crate) fn parse_chunk(data: &[u8], transform: &ModelTransform) -> Chunk {
    let mut c = Chunk::default();
    // Rough reservations from the size keep reallocation (and peak memory) low.
    let guess = data.len() / 40;
    c.positions.reserve(guess / 3);
    c.corners.reserve(guess);
    let mut pos = 0usize;
    let mut line_no = 0u32;
    let mut joined: Vec<u8> = Vec::new();
    while pos < data.len() && c.error.is_none() {
        // Fast paths for the lines that make up nearly all of a file; anything unusual on the
        // line (an exponent out of the fast range, a `w`, a continuation, a bad index, ...)
        // returns None and the line is parsed again by the general path below.
        let fast = match data[pos] {
            b'v' => fast_vertex(&mut c, data, pos, transform),
            b'f' => fast_face(&mut c, data, pos, line_no),
            _ => None,
        };
        if let Some(next) = fast {
            pos = next;
            line_no += 1;
            continue;
        }
        let this_line = line_no;
        let (end, next) = line_end(data, pos);
        line_no += 1;
        let mut line = &data[pos..end];
        pos = next;
        if ends_with_backslash(line) {
            // `\` continuation: join physical lines into one logical line.
            joined.clear();
            let mut cur = line;
            loop {
                let body = trim_end_ws(cur);
                if let Some(stripped) = body.strip_suffix(b"\\") {
                    joined.extend_from_slice(stripped);
                    joined.push(b' ');
                    if pos >= data.len() {
                        break;
                    }
                    let (e, n) = line_end(data, pos);
                    cur = &data[pos..e];
                    pos = n;
                    line_no += 1;
                } else {
                    joined.extend_from_slice(cur);
                    break;
                }
            }
            let owned = std::mem::take(&mut joined);
            parse_line(&mut c, &owned, this_line, transform);
            joined = owned;
            continue;
        }
        if let [b'\xEF', b'\xBB', b'\xBF', rest @ ..] = line {
            line = rest;
        }
        parse_line(&mut c, line, this_line, transform);
    }
    c.lines = line_no;
    c
}

#[inline(always)]
pub(super) fn skip_blanks(d: &[u8], mut k: usize) -> usize {
    while k < d.len() && (d[k] == b' ' || d[k] == b'\t') {
        k += 1;
    }
    k
}

#[inline(always)]
fn is_end(d: &[u8], k: usize) -> bool {
    k >= d.len() || d[k] == b'\n' || d[k] == b'\r'
}

#[inline(always)]
pub(super) fn is_sep(d: &[u8], k: usize) -> bool {
    k >= d.len() || matches!(d[k], b' ' | b'\t' | b'\n' | b'\r')
}

/// Start of the next line after a line end at `k` (LF, CRLF, CR or the end of the data).
#[inline(always)]
fn after_end(d: &[u8], k: usize) -> usize {
    if k >= d.len() {
        k
    } else if d[k] == b'\r' && d.get(k + 1) == Some(&b'\n') {
        k + 2
    } else {
        k + 1
    }
}

/// `v x y z`, `vt u [v [w]]` and `vn x y z` lines.
#[inline]
fn fast_vertex(c: &mut Chunk, d: &[u8], pos: usize, t: &ModelTransform) -> Option<usize> {
    let kind = *d.get(pos + 1)?;
    let mut k = match kind {
        b' ' | b'\t' => pos + 1,
        b't' | b'n' if matches!(d.get(pos + 2), Some(b' ' | b'\t')) => pos + 2,
        _ => return None,
    };
    let a = fast_float(d, &mut k)?;
    if kind == b't' {
        let b = if is_end(d, skip_blanks(d, k)) { 0.0 } else { fast_float(d, &mut k)? };
        if !is_end(d, skip_blanks(d, k)) {
            fast_float(d, &mut k)?;
        }
        let e = skip_blanks(d, k);
        if !is_end(d, e) {
            return None;
        }
        let next = after_end(d, e);
        room(&mut c.texcoords, 1, || (d.len() - next) / (next - pos));
        c.texcoords.push([a as f32, b as f32]);
        return Some(next);
    }
    let b = fast_float(d, &mut k)?;
    let z = fast_float(d, &mut k)?;
    let e = skip_blanks(d, k);
    if !is_end(d, e) {
        return None;
    }
    let next = after_end(d, e);
    // The rest of the chunk over this line's length, worked out only when a list must grow.
    let more = || (d.len() - next) / (next - pos);
    if kind == b'n' {
        let w = t.normal([a, b, z]);
        room(&mut c.normals, 1, more);
        c.normals.push([w[0] as f32, w[1] as f32, w[2] as f32]);
    } else {
        let w = t.position([a, b, z]);
        room(&mut c.positions, 1, more);
        c.positions.push([w[0] as f32, w[1] as f32, w[2] as f32]);
    }
    Some(next)
}

/// Makes room for `need` more elements in `v`, and when it must grow, for `more()` beyond them
/// (an estimate of the rest of a block of like lines: the chunk's remaining bytes over this
/// line's length), so that a block is one allocation rather than a series of doublings, each
/// a copy or a remap of what is already there. Unused capacity is address space only. The
/// estimate (a division) is worked out only when the list must grow, not on every line.
#[inline(always)]
pub(super) fn room<T>(v: &mut Vec<T>, need: usize, more: impl FnOnce() -> usize) {
    if v.capacity() - v.len() < need {
        v.reserve(need + more());
    }
}

/// `f` lines in any of the four corner forms with valid indices.
#[inline]
fn fast_face(c: &mut Chunk, d: &[u8], pos: usize, line: u32) -> Option<usize> {
    if !matches!(d.get(pos + 1), Some(b' ' | b'\t')) {
        return None;
    }
    let start = c.corners.len();
    let counts = [c.positions.len(), c.texcoords.len(), c.normals.len()];
    let mut k = pos + 1;
    let fail = |c: &mut Chunk| {
        c.corners.truncate(start);
        None
    };
    // Chunk::note_face, folded into the loop: the largest encoded index + 1 per kind.
    let mut mx = c.max_index;
    let mut missing = false;
    loop {
        k = skip_blanks(d, k);
        if is_end(d, k) {
            break;
        }
        let mut corner = [MISSING; 3];
        let Some(ev) = corner_index(d, &mut k, counts[0]) else { return fail(c) };
        corner[0] = ev;
        if d.get(k) == Some(&b'/') {
            k += 1;
            if d.get(k).is_some_and(|&b| b != b'/') {
                let Some(et) = corner_index(d, &mut k, counts[1]) else { return fail(c) };
                corner[1] = et;
            }
            if d.get(k) == Some(&b'/') {
                k += 1;
                let Some(en) = corner_index(d, &mut k, counts[2]) else { return fail(c) };
                corner[2] = en;
            }
        }
        if !is_sep(d, k) || c.corners.len() - start >= MAX_FACE_CORNERS {
            return fail(c);
        }
        for (m, e) in mx.iter_mut().zip(corner) {
            *m = (*m).max(e.wrapping_add(1));
        }
        missing |= corner[2] == MISSING;
        c.corners.push(corner);
    }
    let n = c.corners.len() - start;
    if n < 3 {
        return fail(c);
    }
    c.max_index = mx;
    c.normal_missing |= missing;
    let next = after_end(d, k);
    let more = || (d.len() - next) / (next - pos);
    c.note_line(line);
    c.face_len.room(more);
    // The next face's corners (this face's count, a guess; a longer face grows the list).
    c.corners.room(n, || more() * n);
    c.face_len.push(n as u32);
    Some(next)
}

/// One index of a face corner, encoded (see [`LOCAL`]), read in place; None for anything
/// the general path must read (and report). A positive index of one to seven digits, nearly
/// every index of a real file, is one eight-byte word ([`digits8`]) and needs no range check
/// (below 10^7, so below [`LOCAL`]); anything else goes through [`fast_index`] and [`encode`].
#[inline(always)]
fn corner_index(d: &[u8], k: &mut usize, local_count: usize) -> Option<u32> {
    if let Some((v, n @ 1..=7)) = digits8(d, *k) {
        *k += n;
        // 0 is not an index.
        return (v as u32).checked_sub(1);
    }
    let v = fast_index(d, k)?;
    encode(v, local_count).ok()
}

/// End of the line starting at `pos` and the start of the next one (LF, CRLF or CR).
#[inline]
pub(crate) fn line_end(data: &[u8], pos: usize) -> (usize, usize) {
    match memchr::memchr2(b'\n', b'\r', &data[pos..]) {
        Some(i) => {
            let e = pos + i;
            if data[e] == b'\r' && data.get(e + 1) == Some(&b'\n') {
                (e, e + 2)
            } else {
                (e, e + 1)
            }
        }
        None => (data.len(), data.len()),
    }
}

#[inline]
fn trim_end_ws(l: &[u8]) -> &[u8] {
    let mut e = l.len();
    while e > 0 && is_ws(l[e - 1]) {
        e -= 1;
    }
    &l[..e]
}

#[inline]
pub(crate) fn ends_with_backslash(l: &[u8]) -> bool {
    trim_end_ws(l).last() == Some(&b'\\')
}

fn parse_line(c: &mut Chunk, line: &[u8], ln: u32, t: &ModelTransform) {
    let mut tk = Tokens { line, pos: 0 };
    let Some((kw, kcol)) = tk.next() else { return };
    let col = kcol as u32 + 1;
    match kw {
        b"v" => {
            let Some((p, finite)) = numbers::<3>(c, &mut tk, ln, Elem::V, 3) else { return };
            let extra = count_rest(&mut tk);
            // x y z [w] or x y z r g b [a] (vertex colours, as MeshLab writes): accepted, ignored.
            if !matches!(extra, 0 | 1 | 3 | 4) {
                c.warn_once("v-extra", ln, col, format!("vertex with {} values; only x y z are used", 3 + extra));
            }
            if !finite {
                // Kept as NaN so that later indices stay right; faces using it are skipped.
                c.nonfinite[0] += 1;
                c.positions.push([f32::NAN; 3]);
                return;
            }
            let w = t.position(p);
            c.positions.push([w[0] as f32, w[1] as f32, w[2] as f32]);
        }
        b"vt" => {
            let Some((u, ucol)) = tk.next() else {
                c.error = Some(LocalDiag {
                    line: ln,
                    col,
                    message: "texture coordinate `vt` without values".into(),
                    once: None,
                });
                return;
            };
            let Some(u) = number(c, u, ln, ucol as u32 + 1, Elem::Vt) else { return };
            let v = match tk.next() {
                None => Some(0.0),
                Some((tok, tcol)) => {
                    let Some(v) = number(c, tok, ln, tcol as u32 + 1, Elem::Vt) else { return };
                    v
                }
            };
            match (u, v) {
                (Some(u), Some(v)) => c.texcoords.push([u as f32, v as f32]),
                _ => c.texcoords.push([0.0, 0.0]),
            }
        }
        b"vn" => {
            let Some((n, finite)) = numbers::<3>(c, &mut tk, ln, Elem::Vn, 3) else { return };
            if !finite {
                c.nonfinite[1] += 1;
                c.normals.push([f32::NAN; 3]);
                return;
            }
            let w = t.normal(n);
            c.normals.push([w[0] as f32, w[1] as f32, w[2] as f32]);
        }
        b"f" | b"fo" => face(c, &mut tk, ln, col),
        b"o" => {
            let name = String::from_utf8_lossy(tk.rest()).into_owned();
            c.events.push((c.face_len.len() as u32, Event::Object(name), ln));
        }
        b"g" => {
            let name = String::from_utf8_lossy(tk.rest()).into_owned();
            c.events.push((c.face_len.len() as u32, Event::Group(name), ln));
        }
        b"usemtl" => {
            let name = String::from_utf8_lossy(tk.rest()).into_owned();
            c.events.push((c.face_len.len() as u32, Event::Material(name), ln));
        }
        b"mtllib" => {
            let rest = String::from_utf8_lossy(tk.rest()).into_owned();
            c.events.push((c.face_len.len() as u32, Event::MtlLib(rest), ln));
        }
        b"s" => {
            let v = tk.rest();
            let s = if v.eq_ignore_ascii_case(b"off") || v.is_empty() {
                Some(0)
            } else {
                parse_i64(v).filter(|n| *n >= 0).map(|n| n.min(u32::MAX as i64 >> 1) as u32)
            };
            match s {
                Some(s) => c.events.push((c.face_len.len() as u32, Event::Smooth(s), ln)),
                None => {
                    c.warn(ln, col, format!("smoothing group `{}` is not `off` or a number; ignored", quote_bytes(v)))
                }
            }
        }
        b"l" | b"p" => {
            let k = String::from_utf8_lossy(kw).into_owned();
            c.warn_once(&k, ln, col, format!("`{k}` elements (lines/points) are not drawn; skipped"));
        }
        _ if kw[0] == b'#' => {}
        b"vp" | b"cstype" | b"deg" | b"bmat" | b"step" | b"curv" | b"curv2" | b"surf" | b"parm" | b"trim" | b"hole"
        | b"scrv" | b"sp" | b"end" | b"con" | b"mg" | b"lod" | b"maplib" | b"usemap" | b"shadow_obj" | b"trace_obj"
        | b"bevel" | b"c_interp" | b"d_interp" | b"ctech" | b"stech" | b"call" | b"csh" => {
            let k = String::from_utf8_lossy(kw).into_owned();
            c.warn_once(
                &k,
                ln,
                col,
                format!("`{k}` statements (free-form geometry and render attributes) are not supported; skipped"),
            );
        }
        _ => {
            let k = String::from_utf8_lossy(&kw[..kw.len().min(40)]).into_owned();
            c.warn_once(&format!("?{k}"), ln, col, format!("unknown statement `{k}`; skipped"));
        }
    }
}

/// Counts (and skips) the remaining tokens.
fn count_rest(tk: &mut Tokens<'_>) -> usize {
    let mut n = 0;
    while tk.next().is_some() {
        n += 1;
    }
    n
}

/// The element a number belongs to, for messages and for what a non-finite value means.
#[derive(Clone, Copy)]
enum Elem {
    V,
    Vt,
    Vn,
}

impl Elem {
    fn what(self) -> &'static str {
        match self {
            Elem::V => "vertex `v`",
            Elem::Vt => "texture coordinate `vt`",
            Elem::Vn => "normal `vn`",
        }
    }
}

/// Reads one number leniently ([`parse_f64_lenient`]) for `what` at line `ln`, column `col`.
/// `Some(Some(v))`: a value (a token with trailing characters gives a once-per-file warning);
/// `Some(None)`: not finite (a once-per-file warning saying what happens to the element);
/// `None`: not a number, which is an error (recorded in the chunk).
fn number(c: &mut Chunk, tok: &[u8], ln: u32, col: u32, elem: Elem) -> Option<Option<f64>> {
    let what = elem.what();
    match parse_f64_lenient(tok) {
        Ok(Lenient::Exact(v)) => Some(Some(v)),
        Ok(Lenient::Prefix(v)) => {
            c.warn_once(
                "number-prefix",
                ln,
                col,
                format!(
                    "{what}: `{}` read as {v}: the characters after the number are ignored (as tinyobjloader and \
                     assimp read it)",
                    quote_bytes(tok)
                ),
            );
            Some(Some(v))
        }
        Err(NumberError::NotFinite) => {
            let (key, then) = match elem {
                Elem::V => ("nonfinite-v", "the vertex is left out and the faces that use it are skipped"),
                Elem::Vn => ("nonfinite-vn", "the faces that use this normal get computed normals"),
                Elem::Vt => ("nonfinite-vt", "read as 0"),
            };
            c.warn_once(key, ln, col, format!("{what}: {}; {then}", NumberError::NotFinite.describe(tok)));
            Some(None)
        }
        Err(e) => {
            c.error = Some(LocalDiag { line: ln, col, message: format!("{what}: {}", e.describe(tok)), once: None });
            None
        }
    }
}

/// Reads N numbers, and whether all of them are finite; a missing or malformed one is an error
/// (the rest of the file would be misindexed).
#[inline]
fn numbers<const N: usize>(
    c: &mut Chunk,
    tk: &mut Tokens<'_>,
    ln: u32,
    elem: Elem,
    need: usize,
) -> Option<([f64; N], bool)> {
    let what = elem.what();
    let mut out = [0.0f64; N];
    let mut finite = true;
    for (k, slot) in out.iter_mut().enumerate() {
        match tk.next() {
            Some((tok, tcol)) => match number(c, tok, ln, tcol as u32 + 1, elem)? {
                Some(v) => *slot = v,
                None => finite = false,
            },
            None => {
                c.error = Some(LocalDiag {
                    line: ln,
                    col: tk.line.len() as u32 + 1,
                    message: format!("{what} has {k} values, needs {need}"),
                    once: None,
                });
                return None;
            }
        }
    }
    Some((out, finite))
}

/// Encodes a 1-based (positive) or relative (negative) OBJ index given how many elements of
/// its kind this chunk has seen so far.
#[inline]
fn encode(idx: i64, local_count: usize) -> Result<u32, &'static str> {
    if idx > 0 {
        let g = idx - 1;
        if g >= LOCAL as i64 {
            Err("is too large")
        } else {
            Ok(g as u32)
        }
    } else if idx == 0 {
        Err("is 0 (OBJ indices start at 1; negative ones count back)")
    } else {
        let r = local_count as i64 + idx;
        if r < -LOCAL_BIAS {
            Err("points before the first element")
        } else {
            Ok(LOCAL | (r + LOCAL_BIAS) as u32)
        }
    }
}

fn face(c: &mut Chunk, tk: &mut Tokens<'_>, ln: u32, fcol: u32) {
    let start = c.corners.len();
    let (nv, nt, nn) = (c.positions.len(), c.texcoords.len(), c.normals.len());
    let mut bad: Option<(u32, String)> = None;
    while let Some((tok, tcol)) = tk.next() {
        if bad.is_some() {
            continue;
        }
        let col = tcol as u32 + 1;
        if c.corners.len() - start >= MAX_FACE_CORNERS {
            c.corners.truncate(start);
            c.error = Some(LocalDiag {
                line: ln,
                col,
                message: format!(
                    "face with more than {MAX_FACE_CORNERS} corners, the most one face may have; split it into smaller faces"
                ),
                once: None,
            });
            return;
        }
        let mut parts = tok.splitn(4, |b| *b == b'/');
        let pv = parts.next().unwrap_or(b"");
        let pt = parts.next();
        let pn = parts.next();
        if parts.next().is_some() {
            bad = Some((col, format!("face corner `{}` has too many `/` parts", quote_bytes(tok))));
            continue;
        }
        let mut corner = [MISSING; 3];
        let fields = [(Some(pv), nv, "vertex"), (pt, nt, "texture coordinate"), (pn, nn, "normal")];
        for (k, (part, count, name)) in fields.into_iter().enumerate() {
            let Some(part) = part else { continue };
            if part.is_empty() {
                if k == 0 {
                    bad = Some((col, format!("face corner `{}` has no vertex index", quote_bytes(tok))));
                }
                continue;
            }
            match parse_i64(part) {
                None => {
                    let what = if part.iter().all(|b| b.is_ascii_digit() || *b == b'-' || *b == b'+') {
                        "is too large"
                    } else {
                        "is not an integer"
                    };
                    bad = Some((col, format!("{name} index `{}` {what}", quote_bytes(part))));
                }
                Some(i) => match encode(i, count) {
                    Ok(e) => corner[k] = e,
                    Err(why) => bad = Some((col, format!("{name} index `{i}` {why}"))),
                },
            }
            if bad.is_some() {
                break;
            }
        }
        if bad.is_none() {
            c.corners.push(corner);
        }
    }
    let n = c.corners.len() - start;
    if let Some((col, msg)) = bad {
        c.corners.truncate(start);
        c.warn(ln, col, format!("{msg}; face skipped"));
        return;
    }
    if n < 3 {
        c.corners.truncate(start);
        c.warn(ln, fcol, format!("face with {n} vertices (needs at least 3); skipped"));
        return;
    }
    c.note_face(start);
    c.note_line(ln);
    c.face_len.push(n as u32);
}
