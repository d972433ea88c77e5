//! A chunk's corners per face, in face order.
//!
//! Most files are all triangles or all quads, and then a chunk keeps one length and a count
//! instead of a word a face (2 MB of fresh pages on an 83 MB terrain, read again by every pass
//! over the faces); the first face of another length, or a face the merge marks skipped,
//! turns it into a list.

use super::merge::SKIPPED;
use super::parse::room;

/// The corners of each face of a chunk: the low 31 bits of an entry; the high bit is the
/// merge's skip flag ([`SKIPPED`]), only ever set in a list.
#[derive(Debug, Clone)]
pub(crate) enum FaceLens {
    /// `count` faces of `n` corners each.
    Same { n: u32, count: usize },
    /// One entry a face.
    List(Vec<u32>),
}

impl Default for FaceLens {
    fn default() -> Self {
        FaceLens::Same { n: 0, count: 0 }
    }
}

impl From<Vec<u32>> for FaceLens {
    /// The entries `list`, kept as one length and a count when they are all equal.
    fn from(list: Vec<u32>) -> Self {
        let mut f = FaceLens::default();
        for n in list {
            f.push(n);
        }
        f
    }
}

impl FaceLens {
    /// How many faces.
    #[inline]
    pub(crate) fn len(&self) -> usize {
        match self {
            FaceLens::Same { count, .. } => *count,
            FaceLens::List(l) => l.len(),
        }
    }

    /// Appends a face of `n` corners.
    #[inline(always)]
    pub(crate) fn push(&mut self, n: u32) {
        match self {
            FaceLens::Same { n: m, count } if *m == n || *count == 0 => {
                *m = n;
                *count += 1;
            }
            FaceLens::List(l) => l.push(n),
            FaceLens::Same { .. } => self.list().push(n),
        }
    }

    /// Room for one more face, and when the list must grow, for `more()` beyond it
    /// ([`room`]); nothing to do while the faces have one length.
    #[inline(always)]
    pub(crate) fn room(&mut self, more: impl FnOnce() -> usize) {
        if let FaceLens::List(l) = self {
            room(l, 1, more);
        }
    }

    /// The entries as a list, converting one length and a count into one.
    pub(crate) fn list(&mut self) -> &mut Vec<u32> {
        if let FaceLens::Same { n, count } = *self {
            *self = FaceLens::List(vec![n; count]);
        }
        match self {
            FaceLens::List(l) => l,
            FaceLens::Same { .. } => unreachable!("converted above"),
        }
    }

    /// The corner numbers of each face not marked skipped, in face order.
    #[inline]
    pub(crate) fn kept(&self) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        let mut start = 0usize;
        self.iter().filter_map(move |len| {
            let n = (len & !SKIPPED) as usize;
            let range = start..start + n;
            start += n;
            (len & SKIPPED == 0).then_some(range)
        })
    }

    /// The entries in face order.
    #[inline]
    pub(crate) fn iter(&self) -> Iter<'_> {
        match self {
            FaceLens::Same { n, count } => Iter::Same { n: *n, left: *count },
            FaceLens::List(l) => Iter::List(l.iter()),
        }
    }
}

/// [`FaceLens::iter`].
pub(crate) enum Iter<'a> {
    Same { n: u32, left: usize },
    List(std::slice::Iter<'a, u32>),
}

impl Iterator for Iter<'_> {
    type Item = u32;

    #[inline(always)]
    fn next(&mut self) -> Option<u32> {
        match self {
            Iter::Same { n, left } => {
                if *left == 0 {
                    return None;
                }
                *left -= 1;
                Some(*n)
            }
            Iter::List(l) => l.next().copied(),
        }
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = match self {
            Iter::Same { left, .. } => *left,
            Iter::List(l) => l.len(),
        };
        (n, Some(n))
    }
}

#[cfg(test)]
mod tests {
    use super::FaceLens;

    /// Equal lengths stay a count; another length at any place, or a list asked for, gives the
    /// entries pushed, in order.
    #[test]
    fn lengths_read_back_as_pushed() {
        let mut f = FaceLens::default();
        assert_eq!(f.iter().count(), 0);
        for _ in 0..5 {
            f.push(4);
        }
        assert!(matches!(f, FaceLens::Same { n: 4, count: 5 }));
        assert_eq!(f.iter().collect::<Vec<_>>(), [4; 5]);
        assert_eq!(f.iter().size_hint(), (5, Some(5)));
        let mut g = f.clone();
        g.push(3);
        g.push(4);
        assert_eq!(g.iter().collect::<Vec<_>>(), [4, 4, 4, 4, 4, 3, 4]);
        assert_eq!(g.len(), 7);
        f.list()[1] |= 0x8000_0000;
        assert_eq!(f.iter().collect::<Vec<_>>(), [4, 0x8000_0004, 4, 4, 4]);
        assert_eq!(FaceLens::from(vec![3, 3]).iter().collect::<Vec<_>>(), [3, 3]);
        assert!(matches!(FaceLens::from(vec![3, 3]), FaceLens::Same { n: 3, count: 2 }));
    }
}
