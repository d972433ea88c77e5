//! Unit tests of the OBJ loader on small inline files. The expected meshes are written out by
//! hand from the OBJ specification, not computed by the loader.

use super::*;
use crate::coords::{ModelTransform, ObjOrder};
use glam::DMat4;

fn load_with(text: &str, opts: &ObjOptions) -> (Result<ObjModel>, Warnings) {
    let mut w = Warnings::default();
    let bytes = Bytes::Owned(text.as_bytes().to_vec());
    (load_obj("t.obj", &bytes, opts, &mut w), w)
}

fn load(text: &str) -> (ObjModel, Warnings) {
    let (r, w) = load_with(text, &ObjOptions::default());
    (r.unwrap_or_else(|e| panic!("{e}")), w)
}

/// Triangles as position triples, for comparisons independent of vertex numbering.
fn tris(m: &ObjModel) -> Vec<[[f32; 3]; 3]> {
    m.mesh.indices.chunks(3).map(|t| [0, 1, 2].map(|k| m.mesh.vertices[t[k] as usize].position)).collect()
}

const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n";

#[test]
fn all_four_face_forms() {
    for f in ["f 1 2 3 4", "f 1/1 2/2 3/3 4/4", "f 1/1/1 2/2/1 3/3/1 4/4/1", "f 1//1 2//1 3//1 4//1"] {
        let (m, w) = load(&format!("{QUAD}{f}\n"));
        assert!(w.is_empty(), "{f}: {:?}", w.to_strings());
        assert_eq!(m.mesh.triangle_count(), 2, "{f}");
        assert_eq!(m.mesh.vertices.len(), 4, "{f}: shared corners are deduplicated");
        for v in &m.mesh.vertices {
            assert_eq!(v.normal, [0.0, 0.0, 1.0], "{f}: counter-clockwise quad faces +z");
        }
    }
    let (m, _) = load(&format!("{QUAD}f 1/1 2/2 3/3 4/4\n"));
    let uv: Vec<[f32; 2]> = m.mesh.vertices.iter().map(|v| v.uv).collect();
    assert!(uv.contains(&[1.0, 1.0]) && uv.contains(&[0.0, 1.0]));
}

#[test]
fn negative_indices_match_positive_ones() {
    let (a, _) = load(&format!("{QUAD}f 1/1/1 2/2/1 3/3/1 4/4/1\n"));
    let (b, _) = load(&format!("{QUAD}f -4/-4/-1 -3/-3/-1 -2/-2/-1 -1/-1/-1\n"));
    assert_eq!(tris(&a), tris(&b));
    assert_eq!(a.mesh.vertices, b.mesh.vertices);
}

#[test]
fn chunking_does_not_change_the_result() {
    // Many small quads, relative indices, groups and materials, CRLF: parsed as one chunk and
    // as chunks of 64 bytes must give identical meshes.
    let mut s = String::from("mtllib a.mtl\r\n");
    for i in 0..300 {
        let (x, y) = ((i % 20) as f32, (i / 20) as f32);
        if i % 37 == 0 {
            s += &format!("o obj{}\r\nusemtl m{}\r\n", i / 100, i % 3);
        }
        s += &format!(
            "v {x} {y} 0\r\nv {} {y} 0\r\nv {} {} 0.5\r\nv {x} {} 0\r\nvt 0 0\r\n",
            x + 1.0,
            x + 1.0,
            y + 1.0,
            y + 1.0
        );
        s += "f -4/-1 -3/-1 -2/-1 -1/-1\r\n";
    }
    let one = load_with(&s, &ObjOptions { chunk_bytes: 1 << 30, ..Default::default() }).0.expect("loads");
    let many = load_with(&s, &ObjOptions { chunk_bytes: 64, ..Default::default() }).0.expect("loads");
    assert_eq!(one.mesh.indices, many.mesh.indices);
    assert_eq!(one.mesh.vertices, many.mesh.vertices);
    assert_eq!(one.mesh.groups, many.mesh.groups);
    assert_eq!(one.material_names, many.material_names);
    assert_eq!(one.counts.faces, 300);
    assert_eq!(one.counts.lines, many.counts.lines);
}

#[test]
fn objects_and_material_groups() {
    let text = format!("{QUAD}o A\nusemtl red\nf 1 2 3\nusemtl blue\nf 1 3 4\nusemtl red\nf 2 3 4\no B\nf 1 2 4\n");
    let (m, _) = load(&text);
    assert_eq!(m.mesh.objects.iter().map(|o| o.name.as_str()).collect::<Vec<_>>(), ["A", "B"]);
    let names: Vec<&str> = m.mesh.groups.iter().map(|g| m.material_names[g.material].as_str()).collect();
    // A/red (2 faces, merged), A/blue, B/red.
    assert_eq!(names, ["red", "blue", "red"]);
    assert_eq!(m.mesh.groups.iter().map(|g| g.triangles).collect::<Vec<_>>(), [2, 1, 1]);
    assert_eq!(m.mesh.groups[2].object, 1);
    // Groups (g) act as objects where there is no `o`.
    let (m, _) = load(&format!("{QUAD}g wall\nf 1 2 3\ng roof\nf 1 3 4\n"));
    assert_eq!(m.mesh.objects.iter().map(|o| o.name.as_str()).collect::<Vec<_>>(), ["wall", "roof"]);
}

#[test]
fn concave_polygon_is_triangulated_inside() {
    // An L-shaped hexagon (area 3) in the plane z = 0.
    let text = "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n";
    let (m, _) = load(text);
    assert_eq!(m.mesh.triangle_count(), 4);
    let area: f32 = tris(&m)
        .iter()
        .map(|[a, b, c]| 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])))
        .inspect(|a| assert!(*a >= -1e-6, "inverted triangle"))
        .sum();
    assert!((area - 3.0).abs() < 1e-5, "{area}");
}

#[test]
fn smoothing_groups_when_normals_are_generated() {
    // Two faces of a roof meeting at a ridge along y at x = 1.
    let geo = "v 0 0 0\nv 1 0 1\nv 1 1 1\nv 0 1 0\nv 2 0 0\nv 2 1 0\n";
    // Smooth (one group): the ridge vertices are shared and their normal points straight up.
    let (m, _) = load(&format!("{geo}s 1\nf 1 2 3 4\nf 2 5 6 3\n"));
    assert_eq!(m.mesh.vertices.len(), 6);
    let ridge: Vec<_> = m.mesh.vertices.iter().filter(|v| v.position[2] == 1.0).collect();
    for v in ridge {
        assert!(v.normal[0].abs() < 1e-6 && (v.normal[2] - 1.0).abs() < 1e-6, "{:?}", v.normal);
    }
    // Flat (s off): each face keeps its own vertices and its own normal (±45° about y).
    let (m, _) = load(&format!("{geo}s off\nf 1 2 3 4\nf 2 5 6 3\n"));
    assert_eq!(m.mesh.vertices.len(), 8);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    for v in &m.mesh.vertices {
        assert!((v.normal[0].abs() - h).abs() < 1e-6 && (v.normal[2] - h).abs() < 1e-6, "{:?}", v.normal);
    }
    // No `s` at all: smooth everywhere (Stellarium's behaviour for files without normals).
    let (m, _) = load(&format!("{geo}f 1 2 3 4\nf 2 5 6 3\n"));
    assert_eq!(m.mesh.vertices.len(), 6);
}

#[test]
fn area_weighting_of_generated_normals() {
    // A big face facing +z and a small one facing +x share vertex 1; the generated normal
    // leans toward the big one in proportion to area (4 : 0.25).
    let text = "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nv 0 0 0.5\nv 0 0.5 0.5\nv 0 0.5 0\nf 1 2 3 4\nf 1 7 6 5\n";
    let (m, _) = load(text);
    let v = m.mesh.vertices.iter().find(|v| v.position == [0.0, 0.0, 0.0]).expect("vertex");
    // Newell normals are twice the areas: (0, 0, 8) for the 2×2 face and (0.5, 0, 0) for the
    // 0.5×0.5 face, which is wound to face +x. Expected: (0.5, 0, 8) normalised.
    let e = [0.5f32, 0.0, 8.0];
    let l = (e[0] * e[0] + e[2] * e[2]).sqrt();
    assert!((v.normal[0] - e[0] / l).abs() < 1e-5 && (v.normal[2] - e[2] / l).abs() < 1e-5, "{:?}", v.normal);
}

#[test]
fn transform_rotates_and_mirroring_keeps_front_faces() {
    let text = format!("{QUAD}f 1//1 2//1 3//1\n");
    // XZY (a y-up model): the file's +y normal... here the file normal +z becomes −y.
    let t = ModelTransform::new(ObjOrder::Xzy, DMat4::IDENTITY, 0.0);
    let (m, _) = load_with(&text, &ObjOptions { transform: t, ..Default::default() });
    let m = m.expect("loads");
    assert_eq!(m.mesh.vertices[0].normal, [0.0, -1.0, 0.0]);
    // YXZ mirrors (swaps x and y): the file's +z normal stays +z, but the mirrored triangle
    // would be wound clockwise seen from +z; the loader reverses it so it still faces +z.
    let t = ModelTransform::new(ObjOrder::Yxz, DMat4::IDENTITY, 0.0);
    let (m, _) = load_with(&format!("{QUAD}f 1 2 3\n"), &ObjOptions { transform: t, ..Default::default() });
    let m = m.expect("loads");
    let [a, b, c] = tris(&m)[0];
    let nz = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    assert!(nz > 0.0, "mirrored triangle still faces +z");
    assert!(m.mesh.vertices.iter().all(|v| v.normal[2] > 0.0));
}

#[test]
fn syntax_variants() {
    // BOM, CR-only line ends, a w component, vertex colours, continuation, tabs, comments,
    // no final newline.
    let text = "\u{feff}# c\rv 0 0 0 1\rv 1 0 0 1 0.5 0.5 0.5\rv 1\t1 0\rv 0 1 0\rf 1 2 \\\r3 4";
    let (m, w) = load(text);
    assert!(w.is_empty(), "{:?}", w.to_strings());
    assert_eq!(m.mesh.triangle_count(), 2);
    assert_eq!(m.counts.lines, 7);
}

#[test]
fn bad_faces_are_skipped_with_places() {
    let text = format!(
        "{QUAD}f 1 2 3\nf 0 1 2\nf 1 2 9\nf 1 2\nf\nf 1/1/1/1 2 3\nf -9 1 2\nf 1 2 99999999999999999999\nf a b c\nf 1//5 2 3\nl 1 2\nl 2 3\np 1\nvp 1 2\n"
    );
    let (m, w) = load(&text);
    // `f 1 2 3`, and `f 1//5 2 3` kept without its bad normal.
    assert_eq!(m.mesh.triangle_count(), 2);
    let s = w.to_strings();
    let find = |needle: &str| s.iter().find(|x| x.contains(needle)).unwrap_or_else(|| panic!("{needle} not in {s:#?}"));
    assert!(find("vertex index `0` is 0").starts_with("t.obj:11:3: "));
    assert!(find("refers to vertex 9 but the file has 4").starts_with("t.obj:12: "));
    assert!(find("face with 2 vertices").starts_with("t.obj:13:1: "));
    assert!(find("face with 0 vertices").starts_with("t.obj:14:1: "));
    assert!(find("has too many `/` parts").starts_with("t.obj:15:3: "));
    assert!(find("before the first one").starts_with("t.obj:16: "));
    assert!(find("`99999999999999999999` is too large").starts_with("t.obj:17:"));
    assert!(find("`a` is not an integer").starts_with("t.obj:18:3: "));
    assert!(
        find("refers to normal 5 but the file has 1; the face is kept with computed normals").starts_with("t.obj:19: ")
    );
    assert_eq!(s.iter().filter(|x| x.contains("`l` elements")).count(), 1, "one warning for all `l`");
    assert!(find("`p` elements").starts_with("t.obj:22:1: "));
    assert!(find("`vp` statements").starts_with("t.obj:23:1: "));
}

#[test]
fn bad_numbers_are_errors_with_places() {
    for (text, want) in [
        ("v 0 0\n", "t.obj:1:6: vertex `v` has 2 values, needs 3"),
        ("vn 1 0 x\n", "t.obj:1:8: normal `vn`: `x` is not a number"),
        ("v 0 0 0\nvt .\n", "t.obj:2:4: texture coordinate `vt`: `.` is not a number"),
    ] {
        let (r, _) = load_with(text, &ObjOptions::default());
        let e = r.expect_err(text).to_string();
        assert!(e.starts_with(want), "{e}\nwanted {want}");
    }
}

#[test]
fn non_finite_and_sloppy_numbers_are_warnings() {
    for (text, want, tris) in [
        ("v 0 0 0\nv 1 nan 0\n", "t.obj:2:5: vertex `v`: `nan` is not a finite number", 0),
        ("v 0 0 1e999\n", "t.obj:1:7: vertex `v`: `1e999` is not a finite number", 0),
        (
            "vt inf\n",
            "t.obj:1:4: texture coordinate `vt`: `inf` is not a finite number (nan, inf or out of range); read as 0",
            0,
        ),
        ("v 1.0.0 0 0\n", "t.obj:1:3: vertex `v`: `1.0.0` read as 1", 0),
        // The NaN vertex keeps its index: the face after it still finds vertices 1, 3, 4.
        (
            "v 0 0 0\nv nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n",
            "t.obj:5: face uses vertex 2, whose coordinates are not finite; face skipped",
            1,
        ),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan 0 1\nf 1//1 2//1 3//1\n",
            "t.obj:5: face uses normal 1, which is not finite; the face is kept with computed normals",
            1,
        ),
    ] {
        let (m, w) = load(text);
        let s = w.to_strings();
        assert!(s.iter().any(|x| x.starts_with(want)), "{s:#?}\nwanted {want}");
        assert_eq!(m.mesh.triangle_count(), tris, "{text}");
        assert!(m.mesh.vertices.iter().all(|v| v.position.iter().chain(&v.normal).all(|c| c.is_finite())));
    }
}

#[test]
fn huge_lines_and_polygons() {
    // A 10 000-gon on a line longer than 64 KiB, and a 100 KiB comment.
    let n = 15_000;
    let mut s = String::new();
    for i in 0..n {
        let a = i as f64 / n as f64 * std::f64::consts::TAU;
        s += &format!("v {:.6} {:.6} 0\n", a.cos(), a.sin());
    }
    s += &format!("# {}\n", "x".repeat(100_000));
    s += "f";
    for i in 1..=n {
        s += &format!(" {i}");
    }
    s += "\n";
    assert!(s.lines().last().map_or(0, str::len) > 65_536);
    let (m, w) = load(&s);
    assert!(w.is_empty());
    assert_eq!(m.mesh.triangle_count(), n - 2);
}

#[test]
fn once_per_file_warnings_stay_once_across_chunks() {
    let mut s = String::from(QUAD);
    for _ in 0..200 {
        s += "l 1 2\nvp 0.5\nf 1 2 3\n";
    }
    let (m, w) = load_with(&s, &ObjOptions { chunk_bytes: 64, ..Default::default() });
    let m = m.expect("loads");
    assert_eq!(m.mesh.triangle_count(), 200);
    let s = w.to_strings();
    assert_eq!(s.len(), 2, "{s:#?}");
    assert!(s[0].starts_with("t.obj:10:1: `l` elements"), "{}", s[0]);
    assert!(s[1].starts_with("t.obj:11:1: `vp` statements"), "{}", s[1]);
}

#[test]
fn fast_number_path_rounds_like_std() {
    // Decimals of 0 to 8 digits before the point and 0 to 9 after it (the fast path reads four
    // digits at a time), checked against Rust's correctly rounded parser: each coordinate is
    // the f64 of its text, then f32.
    let mut next = crate::test_rng::xorshift64(0x2545_F491_4F6C_DD1D);
    let mut text = String::new();
    let mut want = Vec::new();
    for k in 0..3000u32 {
        let x = next();
        let (int_digits, frac_digits) = (k % 9, (k / 9) % 10);
        let frac = format!("{:0w$}", (x >> 20) % 10u64.pow(frac_digits), w = frac_digits as usize);
        let s = match (int_digits, frac_digits) {
            (0, 0) => "0".to_string(),
            (0, _) => format!("-.{frac}"),
            (_, 0) => (x % 10u64.pow(int_digits)).to_string(),
            _ => format!("{}.{frac}", x % 10u64.pow(int_digits)),
        };
        let v: f64 = s.parse().unwrap_or_else(|e| panic!("{s}: {e}"));
        text.push_str(&format!("v {s} {k} {s}\n"));
        want.push(v as f32);
    }
    let n = want.len();
    for i in 0..n {
        text.push_str(&format!("f {} {} {}\n", i + 1, (i + 1) % n + 1, (i + 2) % n + 1));
    }
    let (m, w) = load(&text);
    assert!(w.is_empty(), "{:?}", w.to_strings());
    // The y coordinate is the line's number: each vertex back to its text.
    let mut seen = 0;
    for v in &m.mesh.vertices {
        let k = v.position[1] as usize;
        assert_eq!(v.position[0].to_bits(), want[k].to_bits(), "line {k}: {} vs {}", v.position[0], want[k]);
        assert_eq!(v.position[2].to_bits(), want[k].to_bits());
        seen += 1;
    }
    assert_eq!(seen, n);
}

/// Vertices numbered in order of first use of (v, vt, vn), written out by hand: a position
/// used with a second texture coordinate (corner 3/5/1) becomes a second vertex; a skipped face
/// (vertex 9 past the end) owns nothing. One chunk, and every line a chunk of its own (owners
/// and second uses in other chunks).
#[test]
fn deduplication_numbers_vertices_by_first_use() {
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\nvn 0 0 1\n\
                f 1/1/1 9/1/1 2/2/1\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\nf 3/5/1 4/4/1 2/2/1\nf 3/5/1 1/1/1 2/2/1\n";
    for chunk_bytes in [0, 1] {
        let (m, w) = load_with(text, &ObjOptions { chunk_bytes, ..Default::default() });
        let m = m.unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(w.to_strings().len(), 1, "{:?}", w.to_strings());
        assert_eq!(m.mesh.indices, [0, 1, 2, 0, 2, 3, 4, 3, 1, 4, 0, 1], "chunk_bytes {chunk_bytes}");
        let pv: Vec<([f32; 3], [f32; 2])> = m.mesh.vertices.iter().map(|v| (v.position, v.uv)).collect();
        assert_eq!(
            pv,
            [
                ([0.0, 0.0, 0.0], [0.0, 0.0]),
                ([1.0, 0.0, 0.0], [1.0, 0.0]),
                ([1.0, 1.0, 0.0], [1.0, 1.0]),
                ([0.0, 1.0, 0.0], [0.0, 1.0]),
                ([1.0, 1.0, 0.0], [0.5, 0.5]),
            ]
        );
        assert!(m.mesh.vertices.iter().all(|v| v.normal == [0.0, 0.0, 1.0]));
        assert_eq!(m.counts.faces, 4);
    }
}

/// The parallel deduplication (every corner has a file normal) against the sequential one (taken
/// when some face has none): a file and the same file with one more face without normals, in
/// an object of its own, must agree on everything before that face. The grid has texture seams
/// (positions with two texture coordinates), relative indices, several objects and materials, and
/// is cut into chunks of many sizes.
#[test]
fn parallel_and_sequential_deduplication_agree() {
    let side = 24usize;
    let mut s = String::from("mtllib a.mtl\n");
    for y in 0..side {
        for x in 0..side {
            s += &format!("v {x} {y} {}\nvt {} {}\n", (x * y % 7) as f32 * 0.1, x as f32 / 8.0, y as f32 / 8.0);
        }
    }
    s += "vt 0.5 0.5\nvn 0 0 1\nvn 0 0.6 0.8\n";
    for y in 0..side - 1 {
        if y % 5 == 0 {
            s += &format!("o band{}\nusemtl m{}\n", y / 5, y % 3);
        }
        for x in 0..side - 1 {
            let a = y * side + x + 1;
            let (b, c, d) = (a + 1, a + side + 1, a + side);
            let n = 1 + (x + y) % 2;
            if x % 6 == 3 {
                // A seam: this quad's first corner takes the extra texture coordinate.
                s += &format!("f {a}/{}/{n} {b}/{b}/{n} {c}/{c}/{n} {d}/{d}/{n}\n", side * side + 1);
            } else if x % 6 == 5 {
                s += &format!(
                    "f {a}/{a}/{n} -{}/{b}/-1 {c}/{c}/{n}\nf {a}/{a}/{n} {c}/{c}/{n} {d}/{d}/{n}\n",
                    side * side - b + 1
                );
            } else {
                s += &format!("f {a}/{a}/{n} {b}/{b}/{n} {c}/{c}/{n} {d}/{d}/{n}\n");
            }
        }
    }
    let extra = format!("{s}o extra\nf 1/1 2/2 3/3\n");
    // Yxz mirrors: the corners are reversed before numbering.
    let mirror = ModelTransform::new(ObjOrder::Yxz, DMat4::IDENTITY, 0.0);
    for (chunk_bytes, transform) in [(0, ModelTransform::identity()), (1, mirror), (61, mirror), (4096, mirror)] {
        let opts = ObjOptions { chunk_bytes, transform, ..Default::default() };
        let (a, wa) = load_with(&s, &opts);
        let (b, wb) = load_with(&extra, &opts);
        let (a, b) = (a.expect("loads"), b.expect("loads"));
        assert!(wa.is_empty(), "{:?}", wa.to_strings());
        assert_eq!(wb.to_strings().len(), 1, "{:?}", wb.to_strings());
        let (va, vb) = (&a.mesh.vertices, &b.mesh.vertices);
        assert!(va.len() > side * side, "seams add vertices: {}", va.len());
        assert_eq!(vb.len(), va.len() + 3);
        assert_eq!(&vb[..va.len()], &va[..], "chunk_bytes {chunk_bytes}");
        assert_eq!(&b.mesh.indices[..a.mesh.indices.len()], &a.mesh.indices[..], "chunk_bytes {chunk_bytes}");
        assert_eq!(&b.mesh.groups[..a.mesh.groups.len()], &a.mesh.groups[..]);
        assert_eq!(a.mesh.bounds, b.mesh.bounds);
    }
}

/// The lines of kept faces come from runs of consecutive lines (`Chunk::face_line`): faces
/// separated by other lines, blank lines and continuations, cut into chunks of many sizes,
/// must still be reported at their own lines.
#[test]
fn face_lines_survive_gaps_and_chunking() {
    let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 1 2 9\n\n# gap\nf 1 2 8\nf 1 2 3\nf 1 \\\n2 7\nf 1 2 6\n";
    for chunk_bytes in [0, 1, 9, 17, 40] {
        let (m, w) = load_with(text, &ObjOptions { chunk_bytes, ..Default::default() });
        let m = m.unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(m.mesh.triangle_count(), 2, "chunk_bytes {chunk_bytes}");
        let s = w.to_strings();
        for (line, v) in [(5, 9), (8, 8), (10, 7), (12, 6)] {
            let want = format!("t.obj:{line}: face refers to vertex {v} but the file has 3");
            assert!(s.iter().any(|x| x.starts_with(&want)), "chunk_bytes {chunk_bytes}: {want} not in {s:#?}");
        }
    }
}

/// Face indices of every length (zero-padded to 1 … 12 digits, across the fast path's
/// eight-byte words and past them), in all corner forms, against the positions the generator
/// meant: vertex i is (i, 2i, 3i).
#[test]
fn face_indices_of_every_length_name_the_right_vertices() {
    let n = 300usize;
    let mut text = String::new();
    for i in 1..=n {
        text += &format!("v {i} {} {}\nvt 0.5 0.25\n", 2 * i, 3 * i);
    }
    text += "vn 0 0 1\n";
    let mut want = Vec::new();
    let mut next = crate::test_rng::xorshift64(0x9E37_79B9);
    for f in 0..600usize {
        let mut idx = [0usize; 3];
        let mut corners = Vec::new();
        for (j, slot) in idx.iter_mut().enumerate() {
            let x = next();
            *slot = (x % n as u64) as usize + 1;
            let w = (f + j) % 12 + 1;
            let s = format!("{:0w$}", *slot);
            corners.push(match f % 4 {
                0 => s,
                1 => format!("{s}/{s}"),
                2 => format!("{s}/{s}/{:0w$}", 1),
                _ => format!("{s}//{:0w$}", 1),
            });
        }
        text += &format!("o f{}\nf {}\n", f % 4, corners.join(" "));
        want.push(idx.map(|i| [i as f32, (2 * i) as f32, (3 * i) as f32]));
    }
    let (m, w) = load(&text);
    // Only the note that the faces without normals get computed ones.
    let w = w.to_strings();
    assert!(w.len() == 1 && w[0].contains("normals were generated"), "{w:?}");
    let mut got = tris(&m);
    got.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    want.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    assert_eq!(got, want);
}

/// Corners of the four shapes the chunks keep as one word each (`a`, `a/a`, `a//a`, `a/a/a`)
/// and of two that need three (`a/b/a`, `a/a/b`), band by band over a grid whose bands share
/// their edge positions, cut into chunks of many sizes (so that a position's first corner and
/// its later ones sit in chunks of other shapes): the vertices must be the distinct
/// (v, vt, vn) triples in order of first use and the triangles must name them, both worked out
/// here from the text. With every corner naming a normal the parallel deduplication runs (also
/// with every chunk of one shape, where no corner is compared with its position's first one);
/// with some naming none, the sequential one.
#[test]
fn corners_of_every_shape_across_chunks_give_the_named_vertices() {
    let side = 9usize;
    let n = side * side;
    let mut head = String::new();
    for i in 0..n {
        head += &format!("v {} {} 0\n", i % side, i / side);
    }
    for i in 0..n {
        head += &format!("vt {} 0.5\n", i as f32 / 100.0);
    }
    for i in 0..n {
        let a = i as f64 * 0.37;
        head += &format!("vn {:.6} {:.6} 0.8\n", 0.6 * a.cos(), 0.6 * a.sin());
    }
    // A corner of `form` at position a (1-based): its (v, vt, vn) as the file names them.
    let corner = |form: &str, a: usize| -> (String, [Option<usize>; 3]) {
        let b = a % n + 1;
        match form {
            "a" => (format!("{a}"), [Some(a), None, None]),
            "a/a" => (format!("{a}/{a}"), [Some(a), Some(a), None]),
            "a//a" => (format!("{a}//{a}"), [Some(a), None, Some(a)]),
            "a/a/a" => (format!("{a}/{a}/{a}"), [Some(a), Some(a), Some(a)]),
            "a/b/a" => (format!("{a}/{b}/{a}"), [Some(a), Some(b), Some(a)]),
            _ => (format!("{a}/{a}/{b}"), [Some(a), Some(a), Some(b)]),
        }
    };
    let sets: [&[&str]; 4] = [
        &["a/a/a"],
        &["a/a/a", "a//a", "a/b/a", "a/a/a", "a/a/b"],
        &["a/a/a", "a", "a//a", "a/a", "a/b/a"],
        &["a", "a/a"],
    ];
    for forms in sets {
        let mut text = head.clone();
        let mut keys: Vec<[Option<usize>; 3]> = Vec::new();
        let mut want_indices = Vec::new();
        for y in 0..side - 1 {
            let form = forms[y % forms.len()];
            for x in 0..side - 1 {
                let a = y * side + x + 1;
                let quad = [a, a + 1, a + side + 1, a + side];
                let mut ids = [0u32; 4];
                let mut line = String::from("f");
                for (id, &p) in ids.iter_mut().zip(&quad) {
                    let (s, key) = corner(form, p);
                    line += &format!(" {s}");
                    *id = match keys.iter().position(|k| *k == key) {
                        Some(i) => i as u32,
                        None => {
                            keys.push(key);
                            keys.len() as u32 - 1
                        }
                    };
                }
                text += &format!("{line}\n");
                want_indices.extend([ids[0], ids[1], ids[2], ids[0], ids[2], ids[3]]);
            }
        }
        for chunk_bytes in [0, 1, 37, 200, 4096] {
            let what = format!("{forms:?}, chunk_bytes {chunk_bytes}");
            let (m, _) = load_with(&text, &ObjOptions { chunk_bytes, ..Default::default() });
            let m = m.unwrap_or_else(|e| panic!("{what}: {e}"));
            assert_eq!(m.mesh.indices, want_indices, "{what}");
            assert_eq!(m.mesh.vertices.len(), keys.len(), "{what}");
            for (v, key) in m.mesh.vertices.iter().zip(&keys) {
                let p = key[0].map_or(0, |a| a - 1);
                assert_eq!(v.position, [(p % side) as f32, (p / side) as f32, 0.0], "{what}: {key:?}");
                let uv = key[1].map_or([0.0, 0.0], |t| [(t - 1) as f32 / 100.0, 0.5]);
                assert_eq!(v.uv, uv, "{what}: {key:?}");
                // A named normal is the file's, made unit (the file's is 0.6 cos, 0.6 sin, 0.8);
                // a missing one is the grid's, +z.
                let nrm = key[2].map_or([0.0, 0.0, 1.0], |k| {
                    let a = (k - 1) as f64 * 0.37;
                    [(0.6 * a.cos()) as f32, (0.6 * a.sin()) as f32, 0.8]
                });
                assert!(v.normal.iter().zip(nrm).all(|(g, w)| (g - w).abs() < 1e-5), "{what}: {key:?} {:?}", v.normal);
            }
        }
    }
}

/// A flat-shaded grid (one normal per face, as exporters write flat shading): every corner is
/// a vertex of its own, three of every four go through the overflow numbering (in several
/// shards on a machine of several threads: more than 4096 here), and the vertices must come
/// out in corner order with the face's normal, the indices each quad's fan.
#[test]
fn flat_shaded_faces_give_a_vertex_per_corner_in_order() {
    let side = 48usize;
    let mut text = String::new();
    for i in 0..side * side {
        text += &format!("v {} {} 0\nvt {} 0.25\n", i % side, i / side, i as f32 / 64.0);
    }
    let quads = (side - 1) * (side - 1);
    for f in 0..quads {
        let a = f as f64 * 0.01;
        text += &format!("vn {:.6} {:.6} 0.8\n", 0.6 * a.cos(), 0.6 * a.sin());
    }
    let mut want = Vec::new();
    for y in 0..side - 1 {
        for x in 0..side - 1 {
            let f = y * (side - 1) + x + 1;
            let a = y * side + x + 1;
            let quad = [a, a + 1, a + side + 1, a + side];
            let line: Vec<String> = quad.iter().map(|p| format!("{p}/{p}/{f}")).collect();
            text += &format!("f {}\n", line.join(" "));
            want.extend(quad.map(|p| (p - 1, f - 1)));
        }
    }
    for chunk_bytes in [0, 333] {
        let (m, w) = load_with(&text, &ObjOptions { chunk_bytes, ..Default::default() });
        let m = m.unwrap_or_else(|e| panic!("{e}"));
        assert!(w.is_empty(), "{:?}", w.to_strings());
        assert_eq!(m.mesh.vertices.len(), want.len(), "chunk_bytes {chunk_bytes}");
        for (i, (v, &(p, f))) in m.mesh.vertices.iter().zip(&want).enumerate() {
            assert_eq!(v.position, [(p % side) as f32, (p / side) as f32, 0.0], "vertex {i}");
            assert_eq!(v.uv, [p as f32 / 64.0, 0.25], "vertex {i}");
            let a = f as f64 * 0.01;
            let n = [(0.6 * a.cos()) as f32, (0.6 * a.sin()) as f32, 0.8];
            assert!(v.normal.iter().zip(n).all(|(g, w)| (g - w).abs() < 1e-5), "vertex {i}: {:?}", v.normal);
        }
        let fans: Vec<u32> = (0..quads as u32).flat_map(|q| [0, 1, 2, 0, 2, 3].map(|k| 4 * q + k)).collect();
        assert_eq!(m.mesh.indices, fans, "chunk_bytes {chunk_bytes}");
    }
}
