//! A chunk's face corners: the (v, vt, vn) indices of every corner, encoded as the parser
//! stores them ([`super::parse::LOCAL`], [`MISSING`]).
//!
//! Most files name the same index for a corner's position, texture coordinate and normal
//! (`f 7/7/7 …`, as exporters write a mesh whose vertices are already split), or give only
//! one or two kinds (`f 7 …`, `f 7/7 …`, `f 7//7 …`). While every corner of a chunk has one such
//! shape the list keeps one word a corner instead of three; the first corner of another shape
//! turns it into triples. On an 83 MB terrain that is 8 MB of corners instead of 23 MB: fewer
//! fresh pages for the kernel to clear and charge (a fifth of a whole `info` is page faults),
//! and a third of the bytes for every later pass over the corners to read.

use super::parse::{room, MISSING};

/// Which kinds a one-word corner names besides its position: the texture coordinate and the
/// normal are either missing or the position's index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Shape {
    /// The texture coordinate is the position's index (else missing).
    pub texcoord: bool,
    /// The normal is the position's index (else missing).
    pub normal: bool,
}

impl Shape {
    /// The shape of corner `k` when it is one word, None when it needs three.
    #[inline(always)]
    fn of(k: [u32; 3]) -> Option<Shape> {
        let t = k[1] == k[0];
        let n = k[2] == k[0];
        ((t || k[1] == MISSING) && (n || k[2] == MISSING)).then_some(Shape { texcoord: t, normal: n })
    }

    /// Corner `v` of this shape as a triple.
    #[inline(always)]
    pub(crate) fn expand(self, v: u32) -> [u32; 3] {
        [v, if self.texcoord { v } else { MISSING }, if self.normal { v } else { MISSING }]
    }
}

/// The corners of one chunk's faces, in order.
#[derive(Debug, Clone)]
pub(crate) enum Corners {
    /// One word a corner: the position's index; the other two follow from the shape.
    Words { v: Vec<u32>, shape: Shape },
    /// (v, vt, vn) a corner.
    Triples(Vec<[u32; 3]>),
}

impl Default for Corners {
    fn default() -> Self {
        Corners::Words { v: Vec::new(), shape: Shape { texcoord: false, normal: false } }
    }
}

impl From<Vec<[u32; 3]>> for Corners {
    /// The corners `list`, kept as words when they all have one shape.
    fn from(list: Vec<[u32; 3]>) -> Self {
        let mut c = Corners::default();
        c.reserve(list.len());
        for k in list {
            c.push(k);
        }
        c
    }
}

impl Corners {
    /// How many corners.
    #[inline]
    pub(crate) fn len(&self) -> usize {
        match self {
            Corners::Words { v, .. } => v.len(),
            Corners::Triples(t) => t.len(),
        }
    }

    /// Corner `i` as a triple; None past the end.
    #[inline(always)]
    pub(crate) fn get(&self, i: usize) -> Option<[u32; 3]> {
        match self {
            Corners::Words { v, shape } => v.get(i).map(|&v| shape.expand(v)),
            Corners::Triples(t) => t.get(i).copied(),
        }
    }

    /// The one shape of all corners when they are words.
    pub(crate) fn shape(&self) -> Option<Shape> {
        match self {
            Corners::Words { shape, .. } => Some(*shape),
            Corners::Triples(_) => None,
        }
    }

    /// Appends corner `k`.
    #[inline(always)]
    pub(crate) fn push(&mut self, k: [u32; 3]) {
        match self {
            Corners::Words { v, shape } if Shape::of(k) == Some(*shape) => v.push(k[0]),
            Corners::Triples(t) => t.push(k),
            _ => self.push_other(k),
        }
    }

    /// [`Corners::push`] of a corner whose shape is not the list's: the list's first corner
    /// sets the shape, any later one makes the list triples.
    #[inline(never)]
    fn push_other(&mut self, k: [u32; 3]) {
        if let Corners::Words { v, shape } = self {
            if let (true, Some(s)) = (v.is_empty(), Shape::of(k)) {
                *shape = s;
                v.push(k[0]);
                return;
            }
        }
        let t = self.triples();
        t.push(k);
    }

    /// The corners as triples, converting the list if it is words (its capacity is kept).
    pub(crate) fn triples(&mut self) -> &mut Vec<[u32; 3]> {
        if let Corners::Words { v, shape } = self {
            let mut t = Vec::with_capacity(v.capacity().max(v.len() + 1));
            t.extend(v.iter().map(|&i| shape.expand(i)));
            *self = Corners::Triples(t);
        }
        match self {
            Corners::Triples(t) => t,
            Corners::Words { .. } => unreachable!("converted above"),
        }
    }

    /// Keeps the first `len` corners.
    #[inline]
    pub(crate) fn truncate(&mut self, len: usize) {
        match self {
            Corners::Words { v, .. } => v.truncate(len),
            Corners::Triples(t) => t.truncate(len),
        }
    }

    /// Room for `additional` more corners without growing.
    #[inline]
    pub(crate) fn reserve(&mut self, additional: usize) {
        match self {
            Corners::Words { v, .. } => v.reserve(additional),
            Corners::Triples(t) => t.reserve(additional),
        }
    }

    /// Room for `need` more corners, and when the list must grow, for `more()` beyond them
    /// ([`room`]).
    #[inline(always)]
    pub(crate) fn room(&mut self, need: usize, more: impl FnOnce() -> usize) {
        match self {
            Corners::Words { v, .. } => room(v, need, more),
            Corners::Triples(t) => room(t, need, more),
        }
    }

    /// Reverses the order of the corners in `range` (a face's, for a mirroring transform).
    #[inline]
    pub(crate) fn reverse(&mut self, range: std::ops::Range<usize>) {
        match self {
            Corners::Words { v, .. } => v[range].reverse(),
            Corners::Triples(t) => t[range].reverse(),
        }
    }

    /// Calls `f(corner number, corner)` for the corners in `range`, in order.
    #[inline(always)]
    pub(crate) fn each(&self, range: std::ops::Range<usize>, mut f: impl FnMut(usize, [u32; 3])) {
        let start = range.start;
        match self {
            Corners::Words { v, shape } => {
                for (j, &i) in v[range].iter().enumerate() {
                    f(start + j, shape.expand(i));
                }
            }
            Corners::Triples(t) => {
                for (j, &k) in t[range].iter().enumerate() {
                    f(start + j, k);
                }
            }
        }
    }
}

/// Read access to one chunk's corners in either representation, for the loops that visit
/// every corner: written once over this trait and compiled for each representation
/// ([`with_corners!`]), they pay no match per corner (which cost 9 % more instructions on a
/// whole `info` of a file of triples).
pub(crate) trait CornerList: Copy {
    /// The position index of corner `i` (`u32::MAX` past the end).
    fn position(self, i: usize) -> u32;
    /// Corner `i` as a triple (`[u32::MAX; 3]` past the end).
    fn corner(self, i: usize) -> [u32; 3];
}

/// [`Corners::Words`] borrowed.
#[derive(Clone, Copy)]
pub(crate) struct Words<'a> {
    pub v: &'a [u32],
    pub shape: Shape,
}

impl CornerList for Words<'_> {
    #[inline(always)]
    fn position(self, i: usize) -> u32 {
        self.v.get(i).copied().unwrap_or(MISSING)
    }
    #[inline(always)]
    fn corner(self, i: usize) -> [u32; 3] {
        self.v.get(i).map_or([MISSING; 3], |&v| self.shape.expand(v))
    }
}

impl CornerList for &[[u32; 3]] {
    #[inline(always)]
    fn position(self, i: usize) -> u32 {
        self.get(i).map_or(MISSING, |k| k[0])
    }
    #[inline(always)]
    fn corner(self, i: usize) -> [u32; 3] {
        self.get(i).copied().unwrap_or([MISSING; 3])
    }
}

/// Evaluates `$body` with `$l` bound to the corners `$corners` (a `&Corners`) as a
/// [`CornerList`], the body compiled once for each representation.
macro_rules! with_corners {
    ($corners:expr, $l:ident => $body:expr) => {
        match $corners {
            $crate::obj::corners::Corners::Words { v, shape } => {
                let $l = $crate::obj::corners::Words { v, shape: *shape };
                $body
            }
            $crate::obj::corners::Corners::Triples(t) => {
                let $l: &[[u32; 3]] = t;
                $body
            }
        }
    };
}
pub(crate) use with_corners;

#[cfg(test)]
mod tests {
    use super::{CornerList, Corners, Shape};
    use crate::obj::parse::MISSING;

    const M: u32 = MISSING;

    fn all(c: &Corners) -> Vec<[u32; 3]> {
        (0..c.len()).filter_map(|i| c.get(i)).collect()
    }

    /// Corners of one shape stay words, in each of the four shapes; a corner of another shape,
    /// at any place, turns them into triples that still read back as pushed.
    #[test]
    fn corners_read_back_as_pushed_in_words_and_after_conversion() {
        for (first, texcoord, normal) in
            [([4, M, M], false, false), ([4, 4, M], true, false), ([4, M, 4], false, true), ([4, 4, 4], true, true)]
        {
            let mut c = Corners::default();
            let same: Vec<[u32; 3]> = (0..5u32).map(|i| Shape { texcoord, normal }.expand(first[0] + i)).collect();
            for &k in &same {
                c.push(k);
            }
            assert_eq!(c.shape(), Some(Shape { texcoord, normal }));
            assert_eq!(all(&c), same);
            assert_eq!(
                with_corners!(&c, l => (l.position(2), l.position(99), l.corner(99))),
                (6, MISSING, [MISSING; 3])
            );
            for other in [[9, 8, 9], [9, 9, 8], [9, M, 8], [9, 8, M], [9, 9, 9], [9, M, M]] {
                if Shape::of(other) == c.shape() {
                    continue;
                }
                let mut d = c.clone();
                d.push(other);
                d.push(same[0]);
                assert_eq!(d.shape(), None, "{other:?} after {first:?}");
                let mut want = same.clone();
                want.extend([other, same[0]]);
                assert_eq!(all(&d), want);
            }
        }
        // Converted at the first corner, reversed and truncated.
        let mut c = Corners::from(vec![[1, 2, 3], [4, 4, 4], [5, 5, 5]]);
        assert_eq!(c.shape(), None);
        c.reverse(0..3);
        assert_eq!(all(&c), [[5, 5, 5], [4, 4, 4], [1, 2, 3]]);
        c.truncate(1);
        assert_eq!(all(&c), [[5, 5, 5]]);
        let mut w = Corners::from(vec![[1, 1, 1], [2, 2, 2], [3, 3, 3]]);
        w.reverse(1..3);
        let mut seen = Vec::new();
        w.each(1..3, |i, k| seen.push((i, k)));
        assert_eq!(seen, [(1, [3, 3, 3]), (2, [2, 2, 2])]);
        // Emptied by a failed face, the list takes the next corner's shape.
        w.truncate(0);
        w.push([7, M, 7]);
        assert_eq!(w.shape(), Some(Shape { texcoord: false, normal: true }));
    }
}
