//! Building the indexed mesh from merged OBJ data: objects and material groups, polygon
//! triangulation, vertex deduplication and normals.
//!
//! Deduplication keys a vertex by (position, texture coordinate, normal key). The common case
//! (each position used with one (vt, vn) pair) is answered from a dense table indexed by the
//! position, without hashing; only the positions used with several pairs go to a hash map.
//! The normal key is the file's normal index, or, when normals are generated, the smoothing
//! group (so faces in one group share vertices and average their normals) or the face itself
//! (flat shading for `s off`).

use super::corners::{with_corners, CornerList};
use super::merge::{events, needs_resolve, resolve, Dropped, Merged, NonFinite, SKIPPED};
use super::parse::{Event, MISSING};
use super::parts::{Parts, VertexSource};
use super::triangulate::{is_convex, newell_normal, triangulate};
use super::{MtlLibRef, ObjCounts, ObjModel, ObjOptions};
use crate::aabb::Aabb;
use crate::diag::{Diagnostic, Warnings};
use crate::mesh::{Mesh, MeshGroup, MeshObject, Vertex};
use rustc_hash::FxHashMap;
use std::collections::HashMap;
use std::sync::atomic::AtomicU32;

/// Normal key of a vertex in a smoothing group (the file's normal indices stay below 2^31).
const NK_SMOOTH: u32 = 0x8000_0000;

struct Dedup {
    /// Per position: (vertex id + 1, or 0 for none; texture coordinate; normal key).
    slots: Vec<[u32; 3]>,
    overflow: FxHashMap<(u32, u32, u32), u32>,
}

impl Dedup {
    fn new(positions: usize) -> Dedup {
        Dedup { slots: vec![[0; 3]; positions], overflow: FxHashMap::default() }
    }

    /// The vertex id for (v, t, nk), and whether it is new.
    #[inline]
    fn get(&mut self, v: u32, t: u32, nk: u32, next_id: u32) -> (u32, bool) {
        // (Every kept corner's position was checked against the file's positions.)
        let Some(slot) = self.slots.get_mut(v as usize) else { return (next_id, true) };
        if slot[0] == 0 {
            *slot = [next_id + 1, t, nk];
            return (next_id, true);
        }
        if slot[1] == t && slot[2] == nk {
            return (slot[0] - 1, false);
        }
        match self.overflow.entry((v, t, nk)) {
            std::collections::hash_map::Entry::Occupied(e) => (*e.get(), false),
            std::collections::hash_map::Entry::Vacant(e) => {
                e.insert(next_id);
                (next_id, true)
            }
        }
    }
}

/// Which object and material every face belongs to, as a run-length list over faces.
struct Runs {
    /// (first face, group index) in face order.
    runs: Vec<(usize, usize, u32)>,
    objects: Vec<String>,
    /// (object, material) per group.
    groups: Vec<(usize, usize)>,
    materials: Vec<String>,
    mtllibs: Vec<MtlLibRef>,
}

fn runs(m: &Merged, file_stem: &str) -> Runs {
    let has_o = events(m).any(|(_, e, _)| matches!(e, Event::Object(_)));
    let has_s = events(m).any(|(_, e, _)| matches!(e, Event::Smooth(_)));
    let mut objects: Vec<String> = Vec::new();
    let mut materials: Vec<String> = Vec::new();
    let mut groups: Vec<(usize, usize)> = Vec::new();
    let mut group_of: HashMap<(usize, usize), usize> = HashMap::new();
    let mut obj_of: HashMap<String, usize> = HashMap::new();
    let mut mat_of: HashMap<String, usize> = HashMap::new();
    let mut mtllibs = Vec::new();
    let mut cur_obj = file_stem.to_string();
    let mut cur_mat = String::new();
    // Smoothing: without any `s` statement all faces are smooth (group 1); with them, faces
    // before the first `s` are flat.
    let mut cur_s: u32 = if has_s { 0 } else { 1 };
    let mut out: Vec<(usize, usize, u32)> = Vec::new();
    let intern = |name: &str, map: &mut HashMap<String, usize>, list: &mut Vec<String>| -> usize {
        if let Some(&i) = map.get(name) {
            return i;
        }
        list.push(name.to_string());
        map.insert(name.to_string(), list.len() - 1);
        list.len() - 1
    };
    let mut push = |face: usize, obj: &str, mat: &str, s: u32, out: &mut Vec<(usize, usize, u32)>| {
        let o = intern(obj, &mut obj_of, &mut objects);
        let mt = intern(mat, &mut mat_of, &mut materials);
        let g = *group_of.entry((o, mt)).or_insert_with(|| {
            groups.push((o, mt));
            groups.len() - 1
        });
        if out.last().is_some_and(|last: &(usize, usize, u32)| last.1 == g && last.2 == s) {
            return;
        }
        out.push((face, g, s));
    };
    let evs: Vec<(usize, &Event, u32)> = events(m).collect();
    let mut k = 0usize;
    let mut face = 0usize;
    loop {
        while k < evs.len() && evs[k].0 <= face {
            match evs[k].1 {
                Event::Object(n) => cur_obj = if n.is_empty() { "unnamed".into() } else { n.clone() },
                Event::Group(n) if !has_o => cur_obj = if n.is_empty() { "default".into() } else { n.clone() },
                Event::Group(_) => {}
                Event::Material(n) => cur_mat = n.clone(),
                Event::Smooth(s) => cur_s = *s,
                Event::MtlLib(t) => mtllibs.push(MtlLibRef { text: t.clone(), line: evs[k].2 }),
            }
            k += 1;
        }
        push(face, &cur_obj, &cur_mat, cur_s, &mut out);
        match evs.get(k) {
            Some(e) => face = e.0,
            None => break,
        }
    }
    Runs { runs: out, objects, groups, materials, mtllibs }
}

/// How a face is cut into triangles, decided in parallel before the sequential pass.
pub(crate) const TRI_FAN: u8 = 0; // (0,1,2), (0,2,3), ... : triangles and convex quads
pub(crate) const TRI_QUAD_ALT: u8 = 1; // (1,2,3), (1,3,0): a quad concave at corner 0 or 2
const TRI_LIST: u8 = 2; // triangles listed in the chunk's `big` list (n ≥ 5)

/// A run of a chunk's faces in one group: the group, its triangles and kept faces, and the
/// bounds of their corners.
pub(crate) struct Segment {
    pub group: usize,
    /// The chunk's face (local number) where the segment starts.
    pub first_face: usize,
    pub triangles: u64,
    pub faces: usize,
    pub bounds: Aabb,
}

/// Per-chunk results of the parallel geometric pass.
#[derive(Default)]
pub(crate) struct Shapes {
    pub code: Vec<u8>,
    pub big: Vec<[u32; 3]>,
    /// Face normals (Newell, area-weighted), only for chunks with faces needing generated ones.
    pub normals: Vec<[f32; 3]>,
    /// The chunk's faces by group, in order.
    pub segments: Vec<Segment>,
}

/// Reverses the corners of every kept face of `c` (for a transform that mirrors).
fn flip_faces(c: &mut super::parse::Chunk) {
    for range in c.face_len.kept() {
        c.corners.reverse(range);
    }
}

/// Triangulation pattern, face normals and per-group counts and bounds of the faces of chunk
/// `c` (its corners `corners`, faces already reversed where the transform mirrors), whose first
/// face is the file's face `face_base` (`runs` as in [`Runs::runs`]).
fn shapes(
    c: &super::parse::Chunk,
    corners: impl CornerList,
    positions: &Parts<[f32; 3]>,
    want_normals: bool,
    runs: &[(usize, usize, u32)],
    face_base: usize,
    first_use: Option<(&[AtomicU32], u32)>,
) -> Shapes {
    let mut sh = Shapes { code: Vec::with_capacity(c.face_len.len()), ..Default::default() };
    let any_generated = want_normals || c.normal_missing;
    if any_generated {
        sh.normals.reserve(c.face_len.len());
    }
    let mut big_pts: Vec<[f32; 3]> = Vec::new();
    let mut pos = positions.cursor();
    let mut start = 0usize;
    // The run of the chunk's first face (runs[0] starts at face 0).
    let mut run_i = runs.partition_point(|r| r.0 <= face_base).saturating_sub(1);
    let mut seg = Segment {
        group: runs.get(run_i).map_or(0, |r| r.1),
        first_face: 0,
        triangles: 0,
        faces: 0,
        bounds: Aabb::EMPTY,
    };
    for (f, len) in c.face_len.iter().enumerate() {
        let face = face_base + f;
        if run_i + 1 < runs.len() && runs[run_i + 1].0 <= face {
            while run_i + 1 < runs.len() && runs[run_i + 1].0 <= face {
                run_i += 1;
            }
            let next = Segment { group: runs[run_i].1, first_face: f, triangles: 0, faces: 0, bounds: Aabb::EMPTY };
            sh.segments.push(std::mem::replace(&mut seg, next));
        }
        let n = (len & !SKIPPED) as usize;
        let range = start..start + n;
        start += n;
        if len & SKIPPED != 0 {
            sh.code.push(TRI_FAN);
            if any_generated {
                sh.normals.push([0.0; 3]);
            }
            continue;
        }
        seg.triangles += n as u64 - 2;
        seg.faces += 1;
        if let Some((first, base)) = first_use {
            for i in range.clone() {
                super::dedup::note_use(first, corners.position(i), base + i as u32);
            }
        }
        // The corners' positions, looked up once (the indices were checked): triangles and
        // quads in an array, longer faces in a list.
        let mut small = [[0.0f32; 3]; 4];
        let pts: &[[f32; 3]] = if n <= 4 {
            for (q, i) in small.iter_mut().zip(range.clone()) {
                *q = pos.get(corners.position(i) as usize).unwrap_or([0.0; 3]);
            }
            &small[..n]
        } else {
            big_pts.clear();
            big_pts.extend(range.clone().map(|i| pos.get(corners.position(i) as usize).unwrap_or([0.0; 3])));
            &big_pts
        };
        for p in pts {
            grow(&mut seg.bounds, *p);
        }
        let p = |i: usize| pts[i];
        let mut big_normal = [0.0f32; 3];
        let code = match n {
            3 => TRI_FAN,
            4 => {
                let (a, b, cc, d) = (p(0), p(1), p(2), p(3));
                // The quad's normal is the cross product of its diagonals.
                let nrm = cross(sub(cc, a), sub(d, b));
                let ok = |x: [f32; 3], y: [f32; 3], z: [f32; 3]| dot(cross(sub(y, x), sub(z, x)), nrm) > 0.0;
                if (ok(a, b, cc) && ok(a, cc, d)) || !(ok(b, cc, d) && ok(b, d, a)) {
                    TRI_FAN
                } else {
                    TRI_QUAD_ALT
                }
            }
            _ => {
                big_normal = newell_normal(pts);
                if is_convex(pts, big_normal) {
                    TRI_FAN
                } else {
                    let before = sh.big.len();
                    triangulate(pts, big_normal, &mut sh.big);
                    debug_assert_eq!(sh.big.len() - before, n - 2);
                    TRI_LIST
                }
            }
        };
        sh.code.push(code);
        if any_generated {
            let needs = want_normals || range.clone().any(|i| corners.corner(i)[2] == MISSING);
            sh.normals.push(if needs {
                match n {
                    3 => cross(sub(p(1), p(0)), sub(p(2), p(0))),
                    4 => newell_normal(pts),
                    _ => big_normal,
                }
            } else {
                [0.0; 3]
            });
        }
    }
    sh.segments.push(seg);
    sh
}

/// [`Aabb::add`] as one compare per coordinate (`minss`, `maxss`) instead of `f32::min`'s and
/// `max`'s handling of NaN, with the same result for a box that starts empty: a NaN coordinate
/// compares false and is left out, as `f32::min` leaves it out, so the box never holds one.
#[inline(always)]
fn grow(b: &mut Aabb, p: [f32; 3]) {
    for ((lo, hi), c) in b.min.iter_mut().zip(b.max.iter_mut()).zip(p) {
        if c < *lo {
            *lo = c;
        }
        if c > *hi {
            *hi = c;
        }
    }
}

#[inline(always)]
fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline(always)]
fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
#[inline(always)]
fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn build(file: &str, mut m: Merged, opts: &ObjOptions, warnings: &mut Warnings) -> ObjModel {
    use rayon::prelude::*;
    let stem = std::path::Path::new(file)
        .file_name()
        .map(|n| n.to_string_lossy().trim_end_matches(".gz").trim_end_matches(".obj").to_string())
        .unwrap_or_else(|| "model".into());
    let r = runs(&m, &stem);
    let total_faces: usize = m.chunks.iter().map(|c| c.face_len.len()).sum();
    let use_file_normals = !opts.generate_normals && !m.normals.is_empty();
    let flip = opts.transform.flips_winding;

    // Parallel, per chunk: resolve and check indices, then winding, triangulation pattern and
    // face normals.
    let positions = &m.positions;
    let totals = m.totals;
    let any = |k: usize| m.chunks.iter().any(|c| c.nonfinite[k] > 0);
    let nonfinite = NonFinite { positions: any(0).then_some(&m.positions), normals: any(1).then_some(&m.normals) };
    let mut face_bases = Vec::with_capacity(m.chunks.len());
    let mut fb = 0usize;
    for c in &m.chunks {
        face_bases.push(fb);
        fb += c.face_len.len();
    }
    // Step 1 of the parallel deduplication (dedup.rs) rides on this pass when every corner
    // should carry a file normal.
    let mut corner_bases = Vec::with_capacity(m.chunks.len());
    let mut cb = 0usize;
    for c in &m.chunks {
        corner_bases.push(cb.min(u32::MAX as usize) as u32);
        cb += c.corners.len();
    }
    let try_parallel = use_file_normals
        && nonfinite.normals.is_none()
        && cb <= super::dedup::MAX_CORNERS
        && !m.chunks.iter().any(|c| c.normal_missing);
    let first_use: Vec<AtomicU32> = if try_parallel {
        (0..m.positions.len()).into_par_iter().map(|_| AtomicU32::new(u32::MAX)).collect()
    } else {
        Vec::new()
    };
    type Resolved = (Vec<(u32, String)>, Dropped, Shapes);
    let runs_list = &r.runs;
    let results: Vec<Resolved> = m
        .chunks
        .par_iter_mut()
        .zip(m.bases.par_iter().zip(face_bases.par_iter().zip(corner_bases.par_iter())))
        .map(|(c, (base, (&face_base, &corner_base)))| {
            let (problems, dropped) = if needs_resolve(c, totals, nonfinite) {
                resolve(c, *base, totals, nonfinite)
            } else {
                c.face_line = Vec::new();
                (Vec::new(), Dropped::default())
            };
            let first = try_parallel.then_some((first_use.as_slice(), corner_base));
            if flip {
                flip_faces(c);
            }
            let c = &*c;
            let sh =
                with_corners!(&c.corners, l => shapes(c, l, positions, !use_file_normals, runs_list, face_base, first));
            (problems, dropped, sh)
        })
        .collect();
    let mut shapes = Vec::with_capacity(results.len());
    // Dropped attributes: one warning per kind, at the first face, with the count.
    let mut lost_faces = [0usize; 3];
    let mut lost_first: [Option<(u32, String)>; 3] = [None, None, None];
    for (ci, (problems, dropped, sh)) in results.into_iter().enumerate() {
        for (line, msg) in problems {
            warnings.push(Diagnostic::warning(file, Some(m.line_base[ci] + line + 1), None, msg));
        }
        for k in 0..3 {
            lost_faces[k] += dropped.faces[k];
            if lost_first[k].is_none() {
                lost_first[k] = dropped.first[k].clone().map(|(l, msg)| (m.line_base[ci] + l + 1, msg));
            }
        }
        shapes.push(sh);
    }
    for (k, first) in lost_first.into_iter().enumerate() {
        let Some((line, what)) = first else { continue };
        let then = [
            "the face is kept without texture coordinates (UV 0)",
            "the face is kept with computed normals",
            "face skipped",
        ][k];
        let n = lost_faces[k];
        let all = if n > 1 { format!(" ({n} faces like this in all)") } else { String::new() };
        warnings.push(Diagnostic::warning(file, Some(line), None, format!("{what}; {then}{all}")));
    }

    // Triangles, kept faces and bounds per group.
    let mut tri_count = vec![0u64; r.groups.len()];
    let mut group_bounds = vec![Aabb::EMPTY; r.groups.len()];
    let mut kept_faces = 0usize;
    for seg in shapes.iter().flat_map(|sh| &sh.segments) {
        tri_count[seg.group] += seg.triangles;
        group_bounds[seg.group] = group_bounds[seg.group].union(&seg.bounds);
        kept_faces += seg.faces;
    }
    // Group order: by object, then first appearance (stable), so objects are contiguous.
    let mut order: Vec<usize> = (0..r.groups.len()).filter(|&g| tri_count[g] > 0).collect();
    order.sort_by_key(|&g| r.groups[g].0);
    let mut first = vec![0u64; r.groups.len()];
    let mut acc = 0u64;
    for &g in &order {
        first[g] = acc;
        acc += tri_count[g] * 3;
    }
    let mut indices = vec![0u32; acc as usize];

    let parallel = try_parallel && !m.chunks.iter().any(|c| c.normal_missing);
    let source = VertexSource { positions: &m.positions, texcoords: &m.texcoords, normals: &m.normals };
    let vertices: Vec<Vertex> = if parallel {
        let vertices =
            super::dedup::parallel(&m.chunks, &shapes, &corner_bases, &first_use, &first, &mut indices, source);
        drop(first_use);
        drop(shapes);
        // The corners are done: freed on both threads (8 MB on an 83 MB file).
        m.chunks.par_iter_mut().for_each(|c| {
            c.corners = Default::default();
            c.face_len = Default::default();
        });
        vertices
    } else {
        let mut cursor: Vec<usize> = first.iter().map(|&f| f as usize).collect();
        // Sequential: deduplicate corners into vertex keys and write the indices.
        let mut dedup = Dedup::new(m.positions.len());
        let mut keys: Vec<[u32; 3]> = Vec::with_capacity(m.positions.len() + m.positions.len() / 8);
        // Generated normals are summed per vertex (only when some face needs them).
        let need_acc = shapes.iter().any(|sh| !sh.normals.is_empty());
        let mut normal_acc: Vec<[f32; 3]> = if need_acc { Vec::with_capacity(keys.capacity()) } else { Vec::new() };
        let mut big_ids: Vec<u32> = Vec::new();
        let mut run_i = 0usize;
        let mut face = 0usize;
        for (c, sh) in m.chunks.iter_mut().zip(&shapes) {
            with_corners!(&c.corners, l => {
                let mut cstart = 0usize;
                let mut big = sh.big.iter();
                for (f, len) in c.face_len.iter().enumerate() {
                    let n = (len & !SKIPPED) as usize;
                    let range = cstart..cstart + n;
                    cstart += n;
                    while run_i + 1 < r.runs.len() && r.runs[run_i + 1].0 <= face {
                        run_i += 1;
                    }
                    face += 1;
                    if len & SKIPPED != 0 {
                        continue;
                    }
                    let (_, g, smooth) = r.runs[run_i];
                    let mut small = [0u32; 4];
                    if n > 4 {
                        big_ids.clear();
                        big_ids.resize(n, 0);
                    }
                    let ids: &mut [u32] = if n > 4 { &mut big_ids } else { &mut small[..n] };
                    for (slot, i) in ids.iter_mut().zip(range) {
                        let [v, t, nn] = l.corner(i);
                        let file_n = use_file_normals && nn != MISSING;
                        // Flat faces (smoothing off, normals generated) share no vertices.
                        let (id, new) = if !file_n && smooth == 0 {
                            (keys.len() as u32, true)
                        } else {
                            let nk = if file_n { nn } else { NK_SMOOTH | smooth.min(0x7FFF_FFFF) };
                            dedup.get(v, t, nk, keys.len() as u32)
                        };
                        if new {
                            // keys[2] == MISSING marks a vertex whose normal is generated.
                            keys.push([v, t, if file_n { nn } else { MISSING }]);
                            if need_acc {
                                normal_acc.push([0.0; 3]);
                            }
                        }
                        if !file_n {
                            let fnormal = sh.normals[f];
                            let a = &mut normal_acc[id as usize];
                            a[0] += fnormal[0];
                            a[1] += fnormal[1];
                            a[2] += fnormal[2];
                        }
                        *slot = id;
                    }
                    let out = &mut indices[cursor[g]..cursor[g] + (n - 2) * 3];
                    cursor[g] += (n - 2) * 3;
                    super::dedup::write_face(out, ids, sh.code[f], &mut big);
                }
            });
            // This chunk's corners are done: give their memory back before the next chunk.
            c.corners = Default::default();
            c.face_len = Default::default();
        }
        drop(dedup);
        drop(shapes);
        // Vertices from their keys, in parallel.
        let vertices: Vec<Vertex> = keys
            .par_iter()
            .enumerate()
            .map_init(|| source.cursors(), |cur, (i, k)| cur.vertex(*k, normal_acc.get(i).copied().unwrap_or([0.0; 3])))
            .collect();
        if use_file_normals && keys.iter().any(|k| k[2] == MISSING) && keys.iter().any(|k| k[2] != MISSING) {
            warnings.push(Diagnostic::warning(
                file,
                None,
                None,
                "some faces have no normals; normals were generated for them",
            ));
        }
        vertices
    };

    let bounds: Vec<Aabb> = order.iter().map(|&g| group_bounds[g]).collect();
    let mut mesh_objects: Vec<MeshObject> =
        r.objects.iter().map(|n| MeshObject { name: n.clone(), bounds: Aabb::EMPTY }).collect();
    let mut groups = Vec::with_capacity(order.len());
    let mut scene_bounds = Aabb::EMPTY;
    for (&g, b) in order.iter().zip(&bounds) {
        let (o, mt) = r.groups[g];
        mesh_objects[o].bounds = mesh_objects[o].bounds.union(b);
        scene_bounds = scene_bounds.union(b);
        groups.push(MeshGroup {
            object: o,
            material: mt,
            first_index: first[g] as u32,
            triangles: tri_count[g] as u32,
            bounds: *b,
        });
    }
    // Objects without triangles are dropped and the rest renumbered.
    let mut remap = vec![usize::MAX; mesh_objects.len()];
    let mut objects = Vec::new();
    for g in &mut groups {
        if remap[g.object] == usize::MAX {
            remap[g.object] = objects.len();
            objects.push(mesh_objects[g.object].clone());
        }
        g.object = remap[g.object];
    }
    let counts = ObjCounts {
        positions: m.positions.len(),
        texcoords: m.texcoords.len(),
        normals: m.normals.len(),
        faces: kept_faces.min(total_faces),
        lines: m.lines,
    };
    // The file's elements (15 MB on an 83 MB file), freed on both threads.
    let Merged { positions, texcoords, normals, chunks, .. } = m;
    rayon::join(|| drop((positions, chunks)), || drop((texcoords, normals)));
    ObjModel {
        mesh: Mesh { vertices, tangents: Vec::new(), indices, groups, objects, bounds: scene_bounds },
        material_names: r.materials,
        mtllibs: r.mtllibs,
        counts,
    }
}
