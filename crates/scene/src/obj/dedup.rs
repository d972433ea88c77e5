//! Vertex deduplication on all cores, for the common case where every corner of every kept
//! face names its normal in the file (so a vertex is the triple (v, vt, vn) and no normal is
//! accumulated). It gives the same vertices in the same order and the same index list as the
//! sequential pass in [`super::build`], which handles every other case.
//!
//! The sequential pass numbers vertices in order of first use, keeping per position the first
//! (vt, vn) pair seen with it in a dense table and any other pair in a hash map. Here:
//!
//! 1. (during [`super::build`]'s parallel pass over chunks) every kept corner lowers `first[v]`
//!    to its global corner number: the *owner* of position v is its first corner in file order,
//!    the corner that fills the dense slot in the sequential pass. The lowering is a load and a
//!    store, not an atomic read-modify-write (a locked instruction per position, 2 ms of a
//!    whole `info` of an 83 MB file), so two threads lowering the same entry at once may leave
//!    the larger number; step 2 finds that (some corner then comes before its recorded owner)
//!    and the entries are then worked out again with `fetch_min` ([`exact_first_use`]);
//! 2. in parallel, each chunk marks its owners (one bit per corner), and each corner that is
//!    not its position's owner is compared with the owner's (vt, vn): equal means the owner's
//!    vertex, different means the corner goes to the overflow list (rare: positions used with
//!    several texture coordinates or normals); a corner kept as a word
//!    ([`super::corners::Corners::Words`]) whose owner is a word of the same shape is the same
//!    triple and is not compared;
//! 3. the overflow corners, in shards of the positions worked on in parallel, are grouped by
//!    position (a counting sort) and compared within their group, which decides which of them
//!    start a vertex; a prefix sum over the chunks numbers those ([`overflow_entries`]);
//! 4. a prefix sum over the chunks' new vertices gives each chunk its first vertex id; in
//!    parallel, each chunk numbers its owners and new overflow vertices in corner order (a merge
//!    of the owner bits and the overflow list, not another walk over the corners) and writes
//!    the vertices themselves (not keys gathered into vertices in a later pass, as the
//!    sequential pass does: a list of keys is 6 MB of fresh pages on an 83 MB file);
//! 5. in parallel, each chunk writes its triangles' indices into its ranges of each group.

use super::build::{Segment, Shapes, TRI_FAN, TRI_QUAD_ALT};
use super::corners::{with_corners, CornerList};
use super::merge::SKIPPED;
use super::parse::{Chunk, MISSING};
use super::parts::VertexSource;
use crate::mesh::Vertex;
use rayon::prelude::*;
use rustc_hash::FxHashMap;
use std::sync::atomic::{AtomicU32, Ordering::Relaxed};

/// Set in an overflow corner's entry number when the corner starts a new vertex.
const NEW: u32 = 0x8000_0000;

/// The most corners the parallel pass numbers (global corner numbers and entries stay below
/// [`NEW`]); larger files take the sequential pass.
pub(crate) const MAX_CORNERS: usize = (NEW - 1) as usize;

/// Step 1 for one corner: position `v` is used by the corner numbered `g`. A load and a store:
/// a concurrent lowering of the same entry may win with a larger number, which step 2 detects.
#[inline(always)]
pub(crate) fn note_use(first: &[AtomicU32], v: u32, g: u32) {
    if let Some(a) = first.get(v as usize) {
        if g < a.load(Relaxed) {
            a.store(g, Relaxed);
        }
    }
}

/// Step 1 again, exactly (`fetch_min`), after step 2 found an entry that lost a race.
fn exact_first_use(chunks: &[Chunk], corner_base: &[u32], first: &[AtomicU32]) {
    first.par_iter().for_each(|a| a.store(u32::MAX, Relaxed));
    chunks.par_iter().zip(corner_base.par_iter()).for_each(|(c, &base)| {
        kept_corners(c, |i, k| {
            if let Some(a) = first.get(k[0] as usize) {
                a.fetch_min(base + i as u32, Relaxed);
            }
        })
    });
}

/// Step 2: each chunk's owners and overflow corners, and whether some corner comes before the
/// owner recorded for its position (a lost race in step 1: see [`exact_first_use`]).
fn classify(chunks: &[Chunk], corner_base: &[u32], first: &[AtomicU32]) -> (Vec<Classified>, bool) {
    // The corner with global number g.
    let corner_at = |g: u32| -> [u32; 3] {
        let ci = corner_base.partition_point(|&b| b <= g).saturating_sub(1);
        chunks[ci].corners.get((g - corner_base[ci]) as usize).unwrap_or([MISSING; 3])
    };
    // When every chunk's corners are words of one shape, a corner and its position's owner
    // are the same triple: no corner overflows, and no owner need be looked up.
    // (Chunks without corners, such as those of the `v` lines, have none to look up.)
    let mut seen = chunks.iter().filter(|c| c.corners.len() > 0).map(|c| c.corners.shape());
    let first_shape = seen.next().flatten();
    let uniform = first_shape.is_some() && seen.all(|s| s == first_shape);
    let out: Vec<(Classified, bool)> = chunks
        .par_iter()
        .zip(corner_base.par_iter())
        .map(|(c, &base)| with_corners!(&c.corners, l => classify_chunk(c, l, base, first, uniform, &corner_at)))
        .collect();
    let stale = out.iter().any(|o| o.1);
    (out.into_iter().map(|o| o.0).collect(), stale)
}

/// Step 2 for chunk `c` (its corners `l`, its first corner the file's corner `base`):
/// its owners and overflow corners, and whether some corner comes before its recorded owner.
/// `uniform`: every chunk's corners are words of one shape; `corner_at`: the corner with a
/// global number.
fn classify_chunk(
    c: &Chunk,
    l: impl CornerList,
    base: u32,
    first: &[AtomicU32],
    uniform: bool,
    corner_at: &impl Fn(u32) -> [u32; 3],
) -> (Classified, bool) {
    let len = c.corners.len();
    let mut out = Classified { owner_bits: vec![0; len.div_ceil(64)], owners: 0, overflow: Vec::new() };
    let mut stale = false;
    let end = base + len as u32;
    let words = c.corners.shape().is_some();
    for range in c.face_len.kept() {
        for i in range {
            let k = l.corner(i);
            let g = base + i as u32;
            let o = first.get(k[0] as usize).map_or(g, |a| a.load(Relaxed));
            if o == g {
                if let Some(w) = out.owner_bits.get_mut(i / 64) {
                    *w |= 1 << (i % 64);
                    out.owners += 1;
                }
                continue;
            }
            stale |= g < o;
            let local = o >= base && o < end;
            if words && (uniform || local) {
                // The owner's corner is a word of this shape too: the same triple.
                continue;
            }
            let ok = if local { l.corner((o - base) as usize) } else { corner_at(o) };
            if ok[1] != k[1] || ok[2] != k[2] {
                out.overflow.push(i as u32);
            }
        }
    }
    (out, stale)
}

/// Calls `f(local corner number, corner)` for the corners of the kept faces of `c`, in order.
#[inline(always)]
fn kept_corners(c: &Chunk, mut f: impl FnMut(usize, [u32; 3])) {
    with_corners!(&c.corners, l => {
        for range in c.face_len.kept() {
            for i in range {
                f(i, l.corner(i));
            }
        }
    })
}

/// Per chunk after step 2: its owners (new dense vertices) and overflow corners.
struct Classified {
    /// Bit i (of word i / 64) is set when the chunk's corner i owns its position.
    owner_bits: Vec<u64>,
    owners: u32,
    /// The overflow corners' local numbers, in order.
    overflow: Vec<u32>,
}

impl Classified {
    /// The owners' local corner numbers, in order.
    fn owners_in_order(&self) -> impl Iterator<Item = u32> + '_ {
        self.owner_bits.iter().enumerate().flat_map(|(w, &bits)| {
            let mut b = bits;
            std::iter::from_fn(move || {
                (b != 0).then(|| {
                    let i = b.trailing_zeros();
                    b &= b - 1;
                    (w * 64) as u32 + i
                })
            })
        })
    }
}

/// Steps 2 to 5. `corner_base[i]` is the global number of chunk i's first corner; `first` is
/// filled by step 1 (one entry per position; steps 4 and 5 reuse it for the positions' vertex
/// ids); `group_first[g]` is where group g's indices start in `indices`. Returns the vertices,
/// in order, gathered from `source`.
pub(crate) fn parallel(
    chunks: &[Chunk],
    shapes: &[Shapes],
    corner_base: &[u32],
    first: &[AtomicU32],
    group_first: &[u64],
    indices: &mut [u32],
    source: VertexSource<'_>,
) -> Vec<Vertex> {
    // Step 2, and step 1 again where it lost a race.
    let (mut classified, stale) = classify(chunks, corner_base, first);
    if stale {
        exact_first_use(chunks, corner_base, first);
        classified = classify(chunks, corner_base, first).0;
    }
    // Step 3: which overflow corners start a vertex, in file order.
    let overflow: usize = classified.iter().map(|cl| cl.overflow.len()).sum();
    let shards = if overflow < 4096 { 1 } else { rayon::current_num_threads().clamp(1, 64) };
    let (entries, fresh) = overflow_entries(chunks, &classified, shards);
    let new_per_chunk: Vec<(u32, u32)> = classified.iter().zip(&fresh).map(|(cl, &f)| (cl.owners + f, f)).collect();
    // Step 4: vertex ids. Each chunk writes its own range of `vertices` and of `entry_ids`.
    let total: usize = new_per_chunk.iter().map(|n| n.0 as usize).sum();
    // Zeroed pages from the allocator; each chunk's job writes (and first touches) its range.
    let mut vertices: Vec<Vertex> = bytemuck::zeroed_vec(total);
    let entry_total: usize = new_per_chunk.iter().map(|n| n.1 as usize).sum();
    let mut entry_ids: Vec<u32> = vec![0; entry_total];
    // Step 2 was the last to read the owners' corners: `first` now takes each owned position's
    // vertex id (a position no kept corner uses is never looked up).
    let id_of_pos = first;
    {
        let mut krest: &mut [Vertex] = &mut vertices;
        let mut erest: &mut [u32] = &mut entry_ids;
        let mut jobs = Vec::with_capacity(chunks.len());
        let (mut id_base, mut entry_base) = (0u32, 0u32);
        for (ci, &(n, fresh)) in new_per_chunk.iter().enumerate() {
            let (k, kt) = std::mem::take(&mut krest).split_at_mut(n as usize);
            let (e, et) = std::mem::take(&mut erest).split_at_mut(fresh as usize);
            krest = kt;
            erest = et;
            jobs.push((ci, k, e, id_base, entry_base));
            id_base += n;
            entry_base += fresh;
        }
        jobs.into_par_iter().for_each(|(ci, kout, eout, id_base, entry_base)| {
            let c = &chunks[ci];
            let cl = &classified[ci];
            let (over, ent) = (&cl.overflow, &entries[ci]);
            let count = c.corners.len();
            with_corners!(&c.corners, l => {
                let mut cur = source.cursors();
                // Owners and new overflow vertices in corner order (both lists are sorted); an
                // overflow vertex does not take its position's slot in `id_of_pos`.
                let mut written = 0usize;
                let mut put = |i: u32, owner: bool| {
                    if let (Some(slot), true) = (kout.get_mut(written), (i as usize) < count) {
                        let k = l.corner(i as usize);
                        if let Some(a) = id_of_pos.get(k[0] as usize).filter(|_| owner) {
                            a.store(id_base + written as u32, Relaxed);
                        }
                        // Every corner here has a file normal (the parallel pass's condition).
                        *slot = cur.vertex(k, [0.0; 3]);
                        written += 1;
                        return Some(id_base + written as u32 - 1);
                    }
                    None
                };
                let mut owners = cl.owners_in_order().peekable();
                for (&i, &e) in over.iter().zip(ent) {
                    while let Some(o) = owners.next_if(|&o| o < i) {
                        put(o, true);
                    }
                    if e & NEW != 0 {
                        if let (Some(id), Some(slot)) = (put(i, false), eout.get_mut(((e & !NEW) - entry_base) as usize)) {
                            *slot = id;
                        }
                    }
                }
                for o in owners {
                    put(o, true);
                }
            });
        });
    }
    // Step 5: indices. Each (chunk, segment) has its own range of `indices`: per group, the
    // chunks' segments follow each other in file order.
    let mut cursor: Vec<u64> = group_first.to_vec();
    let mut ranges: Vec<(u64, u64, usize, usize)> = Vec::new();
    for (ci, sh) in shapes.iter().enumerate() {
        for (si, seg) in sh.segments.iter().enumerate() {
            let start = cursor[seg.group];
            cursor[seg.group] += seg.triangles * 3;
            ranges.push((start, seg.triangles * 3, ci, si));
        }
    }
    ranges.sort_unstable_by_key(|r| (r.0, r.1));
    let mut slots: Vec<Vec<Option<&mut [u32]>>> =
        shapes.iter().map(|sh| (0..sh.segments.len()).map(|_| None).collect()).collect();
    let mut rest: &mut [u32] = indices;
    let mut at = 0u64;
    for &(start, len, ci, si) in &ranges {
        if start < at || (start - at) as usize > rest.len() {
            continue;
        }
        let skip = (start - at) as usize;
        let tail = std::mem::take(&mut rest).split_at_mut(skip).1;
        let len = (len as usize).min(tail.len());
        let (mine, tail) = tail.split_at_mut(len);
        rest = tail;
        at = start + len as u64;
        slots[ci][si] = Some(mine);
    }
    let outs: Vec<Vec<&mut [u32]>> =
        slots.into_iter().map(|s| s.into_iter().map(Option::unwrap_or_default).collect()).collect();
    let entry_ids = &entry_ids;
    chunks.par_iter().zip(shapes.par_iter()).zip(classified.par_iter().zip(&entries).zip(outs)).for_each(
        |((c, sh), ((cl, ent), mut outs))| {
            with_corners!(&c.corners, l => write_indices(c, l, sh, &cl.overflow, ent, entry_ids, id_of_pos, &mut outs))
        },
    );
    vertices
}

/// Step 3: for each chunk, an entry per overflow corner (in the order of
/// [`Classified::overflow`]): the number of the vertex it starts (with [`NEW`]) or takes,
/// numbered over the file's overflow corners that start one, in file order; and how many start
/// one per chunk.
///
/// The corners are split into shards of the positions (`v` modulo `shards`, 1 to 256), worked
/// on in parallel ([`first_of_each`]): a corner and every corner equal to it fall in one shard,
/// so a shard's first corner with a key, walking the file in order, is the file's first. The
/// new vertices are then numbered per chunk from a prefix sum of their counts, and the other
/// corners take their first corner's number, both on all cores. A flat-shaded model
/// (a normal a face) sends three of every four corners here: 1.4 million on an 83 MB file,
/// where one hash map with the standard library's hasher cost 240 ns a corner.
fn overflow_entries(chunks: &[Chunk], classified: &[Classified], shards: usize) -> (Vec<Vec<u32>>, Vec<u32>) {
    let shards = shards.clamp(1, 256);
    let shard_of = |k: [u32; 3]| k[0] as usize % shards;
    let key = |c: &Chunk, i: u32| c.corners.get(i as usize).unwrap_or([MISSING; 3]);
    // Per chunk, in parallel: each overflow corner's shard, and how many each shard has.
    let which: Vec<(Vec<u8>, Vec<u32>)> = chunks
        .par_iter()
        .zip(classified.par_iter())
        .map(|(c, cl)| {
            let mut count = vec![0u32; shards];
            let w = cl
                .overflow
                .iter()
                .map(|&i| {
                    let s = shard_of(key(c, i));
                    count[s] += 1;
                    s as u8
                })
                .collect();
            (w, count)
        })
        .collect();
    // offset[ci][s]: where chunk ci's corners start in shard s's list.
    let mut offset = Vec::with_capacity(chunks.len());
    let mut acc = vec![0u32; shards];
    for (_, count) in &which {
        offset.push(acc.clone());
        for (a, n) in acc.iter_mut().zip(count) {
            *a += n;
        }
    }
    // Per shard, in parallel: its keys in file order; for each the index (in the shard's list)
    // of the first corner with its key, with NEW where that is the corner itself; and how many
    // start a vertex in each chunk.
    let local: Vec<(Vec<u32>, Vec<u32>)> = (0..shards)
        .into_par_iter()
        .map(|s| {
            let mut keys = Vec::with_capacity(acc[s] as usize);
            for ((c, cl), (w, _)) in chunks.iter().zip(classified).zip(&which) {
                keys.extend(cl.overflow.iter().zip(w).filter(|(_, &ws)| ws as usize == s).map(|(&i, _)| key(c, i)));
            }
            let first = first_of_each(&keys, shards);
            let fresh: Vec<u32> = offset
                .iter()
                .zip(&which)
                .map(|(off, (_, count))| {
                    let range = off[s] as usize..(off[s] + count[s]) as usize;
                    first.get(range).map_or(0, |r| r.iter().filter(|&&l| l & NEW != 0).count() as u32)
                })
                .collect();
            (first, fresh)
        })
        .collect();
    let fresh: Vec<u32> = (0..chunks.len()).map(|ci| local.iter().map(|(_, f)| f[ci]).sum()).collect();
    // The new vertices numbered in file order: chunk ci's from new_base[ci] on.
    let mut new_base = Vec::with_capacity(chunks.len());
    let mut next = 0u32;
    for f in &fresh {
        new_base.push(next);
        next += f;
    }
    // Each shard's corners' numbers, written by the corner that starts the vertex and read by
    // the later ones (after all are written).
    let global: Vec<Vec<AtomicU32>> =
        local.iter().map(|(l, _)| (0..l.len()).map(|_| AtomicU32::new(0)).collect()).collect();
    let mut entries: Vec<Vec<u32>> = (0..chunks.len())
        .into_par_iter()
        .map(|ci| {
            let mut e = Vec::with_capacity(which[ci].0.len());
            let mut n = new_base[ci];
            walk_overflow(&which[ci].0, &offset[ci], &local, |s, j, l| {
                if l & NEW != 0 {
                    if let Some(g) = global[s].get(j) {
                        g.store(n, Relaxed);
                    }
                    e.push(n | NEW);
                    n += 1;
                } else {
                    e.push(0);
                }
            });
            e
        })
        .collect();
    entries.par_iter_mut().enumerate().for_each(|(ci, e)| {
        let mut k = 0usize;
        walk_overflow(&which[ci].0, &offset[ci], &local, |s, _, l| {
            if l & NEW == 0 {
                if let Some(slot) = e.get_mut(k) {
                    *slot = global[s].get(l as usize).map_or(0, |g| g.load(Relaxed));
                }
            }
            k += 1;
        });
    });
    (entries, fresh)
}

/// Calls `f(shard, index in the shard's list, first_of_each's entry)` for one chunk's overflow
/// corners in order, given their shards (`which`) and where the chunk starts in each shard's
/// list (`offset`).
#[inline(always)]
fn walk_overflow(which: &[u8], offset: &[u32], local: &[(Vec<u32>, Vec<u32>)], mut f: impl FnMut(usize, usize, u32)) {
    let mut at = offset.to_vec();
    for &s in which {
        let s = s as usize;
        let j = at.get(s).copied().unwrap_or(0) as usize;
        if let Some(a) = at.get_mut(s) {
            *a += 1;
        }
        f(s, j, local.get(s).and_then(|l| l.0.get(j)).copied().unwrap_or(NEW));
    }
}

/// For each of `keys` (one shard's overflow corners in file order, positions `v` with one
/// remainder modulo `shards`): the index of the first key equal to it, with [`NEW`] where that
/// is the key itself. The keys are grouped by position with a stable counting sort (so each
/// group is in file order and the groups follow the positions), and each group is searched
/// linearly, or through a hash map when it has more than [`LINEAR_GROUP`] keys (a position
/// shared by many faces with their own normals: a cone's apex), so the work stays linear. One
/// hash map over all keys cost twice as much: a cache miss a key in a table of 17 MB.
fn first_of_each(keys: &[[u32; 3]], shards: usize) -> Vec<u32> {
    let bucket = |k: &[u32; 3]| k[0] as usize / shards.max(1);
    let buckets = keys.iter().map(|k| bucket(k) + 1).max().unwrap_or(0);
    // start[b]..start[b + 1]: group b's place in `order`.
    let mut start = vec![0u32; buckets + 1];
    for k in keys {
        start[bucket(k) + 1] += 1;
    }
    for b in 0..buckets {
        start[b + 1] += start[b];
    }
    let mut fill = start.clone();
    let mut order = vec![0u32; keys.len()];
    for (j, k) in keys.iter().enumerate() {
        let b = bucket(k);
        order[fill[b] as usize] = j as u32;
        fill[b] += 1;
    }
    drop(fill);
    let mut out = vec![0u32; keys.len()];
    let mut seen: Vec<(u32, u32, u32)> = Vec::with_capacity(LINEAR_GROUP);
    let mut many: FxHashMap<(u32, u32), u32> = FxHashMap::default();
    for b in 0..buckets {
        let group = &order[start[b] as usize..start[b + 1] as usize];
        if group.len() <= LINEAR_GROUP {
            seen.clear();
            for &j in group {
                let k = keys[j as usize];
                out[j as usize] = match seen.iter().find(|s| s.0 == k[1] && s.1 == k[2]) {
                    Some(s) => s.2,
                    None => {
                        seen.push((k[1], k[2], j));
                        j | NEW
                    }
                };
            }
        } else {
            many.clear();
            for &j in group {
                let k = keys[j as usize];
                let first = *many.entry((k[1], k[2])).or_insert(j);
                out[j as usize] = if first == j { j | NEW } else { first };
            }
        }
    }
    out
}

/// The most keys of one position [`first_of_each`] compares one by one.
const LINEAR_GROUP: usize = 16;

/// Step 5 for one chunk: the vertex id of every kept corner, and its triangles into `outs`
/// (one slice per segment of `sh`).
#[allow(clippy::too_many_arguments)]
fn write_indices(
    c: &Chunk,
    corners: impl CornerList,
    sh: &Shapes,
    over: &[u32],
    ent: &[u32],
    entry_ids: &[u32],
    id_of_pos: &[AtomicU32],
    outs: &mut [&mut [u32]],
) {
    let segs: &[Segment] = &sh.segments;
    let mut si = 0usize;
    let mut pos_in_seg = 0usize;
    let mut big = sh.big.iter();
    let mut p = 0usize;
    let mut start = 0usize;
    let mut ids: Vec<u32> = Vec::new();
    for (f, len) in c.face_len.iter().enumerate() {
        while si + 1 < segs.len() && segs[si + 1].first_face <= f {
            si += 1;
            pos_in_seg = 0;
        }
        let n = (len & !SKIPPED) as usize;
        let range = start..start + n;
        start += n;
        if len & SKIPPED != 0 {
            continue;
        }
        ids.clear();
        for i in range {
            let id = if p < over.len() && over[p] as usize == i {
                let e = ent[p];
                p += 1;
                entry_ids.get((e & !NEW) as usize).copied().unwrap_or(0)
            } else {
                id_of_pos.get(corners.position(i) as usize).map_or(0, |a| a.load(Relaxed))
            };
            ids.push(id);
        }
        let Some(out) = outs.get_mut(si).and_then(|o| o.get_mut(pos_in_seg..pos_in_seg + (n - 2) * 3)) else {
            continue;
        };
        pos_in_seg += (n - 2) * 3;
        write_face(out, &ids, sh.code.get(f).copied().unwrap_or(TRI_FAN), &mut big);
    }
}

/// One face's triangles (`ids`: its corners' vertex ids) by its triangulation `code`.
#[inline(always)]
pub(crate) fn write_face<'a>(out: &mut [u32], ids: &[u32], code: u8, big: &mut impl Iterator<Item = &'a [u32; 3]>) {
    match code {
        TRI_FAN => {
            for (j, slot) in out.chunks_exact_mut(3).enumerate() {
                slot.copy_from_slice(&[ids[0], ids[j + 1], ids[j + 2]]);
            }
        }
        TRI_QUAD_ALT => out.copy_from_slice(&[ids[1], ids[2], ids[3], ids[1], ids[3], ids[0]]),
        _ => {
            for slot in out.chunks_exact_mut(3) {
                let t = big.next().copied().unwrap_or([0, 1, 2]);
                slot.copy_from_slice(&[ids[t[0] as usize], ids[t[1] as usize], ids[t[2] as usize]]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{classify, exact_first_use, note_use, overflow_entries, Classified, NEW};
    use crate::obj::parse::Chunk;
    use std::sync::atomic::{AtomicU32, Ordering::Relaxed};

    /// A first-use entry left too large (as a lost race in step 1 leaves it) is found by step 2
    /// and worked out again; entries lowered without a race are taken as they are.
    #[test]
    fn a_lost_race_in_step_one_is_found_and_redone() {
        let chunk = |corners: Vec<[u32; 3]>| Chunk {
            face_len: vec![corners.len() as u32].into(),
            corners: corners.into(),
            ..Default::default()
        };
        let chunks = [chunk(vec![[0, 0, 0], [1, 1, 0], [2, 2, 0]]), chunk(vec![[0, 0, 0], [2, 2, 0], [3, 3, 0]])];
        let base = [0u32, 3];
        let first: Vec<AtomicU32> = (0..4).map(|_| AtomicU32::new(u32::MAX)).collect();
        for (c, &b) in chunks.iter().zip(&base) {
            c.corners.each(0..c.corners.len(), |i, k| note_use(&first, k[0], b + i as u32));
        }
        let exact = [0, 1, 2, 5];
        assert_eq!(first.iter().map(|a| a.load(Relaxed)).collect::<Vec<_>>(), exact);
        let (cl, stale) = classify(&chunks, &base, &first);
        assert!(!stale);
        assert_eq!((cl[0].owners, cl[1].owners), (3, 1));
        // Position 0 recorded as first used by the second chunk's corner (number 3).
        first[0].store(3, Relaxed);
        let (_, stale) = classify(&chunks, &base, &first);
        assert!(stale, "corner 0 comes before its recorded owner");
        exact_first_use(&chunks, &base, &first);
        assert_eq!(first.iter().map(|a| a.load(Relaxed)).collect::<Vec<_>>(), exact);
        let (cl, stale) = classify(&chunks, &base, &first);
        assert!(!stale);
        assert_eq!((cl[0].owners, cl[1].owners), (3, 1));
        assert!(cl.iter().all(|c| c.overflow.is_empty()));
    }

    /// Step 3 in any number of shards gives what one map walked in file order gives, written
    /// out here with the standard library's map: keys repeated within and across chunks, in
    /// chunks of several sizes (one empty), numbered in order of first appearance.
    #[test]
    fn overflow_numbering_is_the_same_in_any_number_of_shards() {
        let mut next = crate::test_rng::xorshift64(0x2545_F491);
        let sizes = [700usize, 0, 1, 333, 2048];
        let chunks: Vec<Chunk> = sizes
            .iter()
            .map(|&n| {
                let corners: Vec<[u32; 3]> =
                    (0..n).map(|_| [(next() % 97) as u32, (next() % 3) as u32, (next() % 2) as u32]).collect();
                Chunk { face_len: vec![1; n].into(), corners: corners.into(), ..Default::default() }
            })
            .collect();
        // Every other corner overflows.
        let classified: Vec<Classified> = sizes
            .iter()
            .map(|&n| Classified { owner_bits: Vec::new(), owners: 0, overflow: (0..n as u32).step_by(2).collect() })
            .collect();
        let mut seen = std::collections::HashMap::new();
        let mut want_entries = Vec::new();
        let mut want_fresh = Vec::new();
        for (c, cl) in chunks.iter().zip(&classified) {
            let mut e = Vec::new();
            let mut f = 0;
            for &i in &cl.overflow {
                let k = c.corners.get(i as usize).expect("in range");
                let n = seen.len() as u32;
                match seen.entry(k) {
                    std::collections::hash_map::Entry::Occupied(o) => e.push(*o.get()),
                    std::collections::hash_map::Entry::Vacant(v) => {
                        v.insert(n);
                        e.push(n | NEW);
                        f += 1;
                    }
                }
            }
            want_entries.push(e);
            want_fresh.push(f);
        }
        assert!(seen.len() > 100 && seen.len() < 582, "keys repeat: {}", seen.len());
        for shards in [0, 1, 2, 3, 7, 64] {
            let (entries, fresh) = overflow_entries(&chunks, &classified, shards);
            assert_eq!(entries, want_entries, "{shards} shards");
            assert_eq!(fresh, want_fresh, "{shards} shards");
        }
    }

    #[test]
    fn owners_come_out_in_corner_order_across_words() {
        for set in [vec![], vec![0], vec![63], vec![64], vec![0, 1, 62, 63, 64, 65, 127, 128, 200, 255]] {
            let mut bits = vec![0u64; 4];
            for &i in &set {
                bits[i / 64] |= 1 << (i % 64);
            }
            let c = Classified { owner_bits: bits, owners: set.len() as u32, overflow: Vec::new() };
            let got: Vec<u32> = c.owners_in_order().collect();
            assert_eq!(got, set.iter().map(|&i| i as u32).collect::<Vec<_>>());
        }
    }
}
