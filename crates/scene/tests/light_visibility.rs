//! Shadow rays against scene casters: the Sun's partial disc behind a wall edge against the
//! analytic circular-segment area, the penumbra width, alpha-tested holes, which materials
//! cast, and bad input.

use glam::Vec3;
use scene::aabb::Aabb;
use scene::light_visibility::{casting, Casting, SceneOccluder};
use scene::material::Material;
use scene::mesh::{Mesh, MeshGroup, MeshObject, Vertex};
use scene::texture::TextureImage;

/// The Sun's mean angular radius, 0.2666°.
const SUN_RADIUS: f32 = 0.2666 * std::f32::consts::PI / 180.0;
const JD: f64 = 2_451_545.0;

/// A quad: corners (counter-clockwise), their texture coordinates, its material.
type Quad = ([[f32; 3]; 4], [[f32; 2]; 4], usize);

/// A mesh of quads, one group each.
fn mesh(quads: &[Quad]) -> Mesh {
    let mut m = Mesh::default();
    for (k, (p, uv, material)) in quads.iter().enumerate() {
        let base = m.vertices.len() as u32;
        for c in 0..4 {
            m.vertices.push(Vertex { position: p[c], normal: [0.0, 0.0, 1.0], uv: uv[c] });
        }
        let bounds = Aabb::of_points(p);
        m.groups.push(MeshGroup {
            object: k,
            material: *material,
            first_index: m.indices.len() as u32,
            triangles: 2,
            bounds,
        });
        m.objects.push(MeshObject { name: format!("quad{k}"), bounds });
        m.indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        m.bounds = m.bounds.union(&bounds);
    }
    m
}

const UV: [[f32; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

/// Fraction of a disc of radius `r` on the far side of a straight line at signed distance
/// `delta` from its centre (positive: the centre is on the visible side): the circular
/// segment area `r² acos(d/r) − d √(r² − d²)` over `π r²`.
fn visible_fraction(delta: f64, r: f64) -> f64 {
    let seg = |d: f64| {
        let d = d.clamp(-r, r);
        (r * r * (d / r).acos() - d * (r * r - d * d).sqrt()) / (std::f64::consts::PI * r * r)
    };
    if delta >= 0.0 {
        1.0 - seg(delta)
    } else {
        seg(-delta)
    }
}

/// A 400 m long wall in the plane y = 0 with its top edge at `h`, on a ground plane.
fn wall_scene(h: f32) -> SceneOccluder {
    let wall = [[-200.0, 0.0, -1.0], [200.0, 0.0, -1.0], [200.0, 0.0, h], [-200.0, 0.0, h]];
    let ground = [[-200.0, -200.0, 0.0], [200.0, -200.0, 0.0], [200.0, 200.0, 0.0], [-200.0, 200.0, 0.0]];
    let m = mesh(&[(wall, UV, 0), (ground, UV, 0)]);
    SceneOccluder::new(&m, &[Material::default_named("stone", 0.5)], &[], JD)
}

#[test]
fn solar_disc_behind_a_wall_edge_is_a_circular_segment() {
    let h = 2.0f32;
    let occ = wall_scene(h);
    // The Sun due south (−y) at 20° altitude; ground points north of the wall at y = D.
    let alt = 20f64.to_radians();
    let sun = Vec3::new(0.0, -alt.cos() as f32, alt.sin() as f32);
    // Rays start `offset` above the ground (normal +z), so the edge is H above their origin.
    let big_h = (h - occ.offset()) as f64;
    let r = SUN_RADIUS as f64;
    let d0 = big_h / alt.tan();
    let lit = |d: f64| occ.lit_fraction(Vec3::new(3.0, d as f32, 0.0), Some(Vec3::Z), sun, SUN_RADIUS, 256) as f64;
    let mut worst = 0.0f64;
    let mut partial = 0;
    for k in -15..=15 {
        let d = d0 + k as f64 * 0.01;
        // The edge is a horizontal line perpendicular to the view: seen from the point it is
        // a great circle whose highest point (toward the Sun's azimuth) is at elevation
        // atan(H / D); the Sun's centre is α − that above it.
        let delta = alt - (big_h / d).atan();
        let want = visible_fraction(delta, r);
        let got = lit(d);
        worst = worst.max((got - want).abs());
        assert!((got - want).abs() < 0.02, "D = {d:.3} m: lit {got:.4}, analytic {want:.4} (δ = {delta:.2e} rad)");
        if want > 0.05 && want < 0.95 {
            partial += 1;
        }
    }
    assert!(partial >= 8, "only {partial} points in the penumbra");
    println!("worst error over the penumbra {worst:.4}");
    // Penumbra width: from the last point in full shadow to the first fully lit one.
    let edge = |pred: &dyn Fn(f64) -> bool| {
        let (mut a, mut b) = (d0 - 0.5, d0 + 0.5);
        for _ in 0..40 {
            let m = 0.5 * (a + b);
            if pred(m) {
                b = m;
            } else {
                a = m;
            }
        }
        b
    };
    // More samples here: the width is set by the outermost ones, which 256 spiral points
    // reach only to about 0.98 r in a given direction.
    let fine = |d: f64| occ.lit_fraction(Vec3::new(3.0, d as f32, 0.0), Some(Vec3::Z), sun, SUN_RADIUS, 2048) as f64;
    let start = edge(&|d| fine(d) > 0.0);
    let end = edge(&|d| fine(d) >= 1.0);
    let width = end - start;
    // Exactly: the Sun's upper limb meets the edge at D = H / tan(α + r), the lower at
    // H / tan(α − r). To first order, across the rays at distance L from the edge the width is
    // L · 2r, stretched on the ground by 1 / sin α.
    let exact = big_h / (alt - r).tan() - big_h / (alt + r).tan();
    assert!((width - exact).abs() < 0.01 * exact, "penumbra {width:.5} m, want {exact:.5} m");
    let l = (d0 * d0 + big_h * big_h).sqrt();
    let per_metre = width * alt.sin() / l;
    println!("penumbra {:.1} mm on the ground, {:.3} mm per metre across the rays", width * 1e3, per_metre * 1e3);
    assert!((per_metre - 2.0 * r).abs() < 0.015 * 2.0 * r, "{:.3} mm per metre, want {:.3}", per_metre * 1e3, 2e3 * r);
    assert!((per_metre * 1e3 - 9.3).abs() < 0.15);
    // Point-light answers at the centre line, and the batch API agrees with single calls.
    assert!(occ.is_lit(Vec3::new(0.0, (d0 + 0.01) as f32, 0.0), Some(Vec3::Z), sun));
    assert!(!occ.is_lit(Vec3::new(0.0, (d0 - 0.01) as f32, 0.0), Some(Vec3::Z), sun));
    let pts: Vec<(Vec3, Option<Vec3>)> =
        (0..50).map(|k| (Vec3::new(k as f32, (d0 - 0.1 + 0.004 * k as f64) as f32, 0.0), Some(Vec3::Z))).collect();
    let batch = occ.lit_fractions(&pts, sun, SUN_RADIUS, 64);
    for (p, b) in pts.iter().zip(&batch) {
        assert_eq!(*b, occ.lit_fraction(p.0, p.1, sun, SUN_RADIUS, 64));
    }
    assert!(batch[0] == 0.0 && batch[49] == 1.0);
}

#[test]
fn surfaces_do_not_shadow_themselves_and_back_faces_are_dark() {
    let occ = wall_scene(2.0);
    let sun = Vec3::new(0.0, -1.0, 0.3).normalize();
    // The wall's sunlit face, at grazing and steep incidence; the ground in front of it.
    let south = Some(Vec3::NEG_Y);
    assert_eq!(occ.lit_fraction(Vec3::new(5.0, 0.0, 1.0), south, sun, SUN_RADIUS, 64), 1.0);
    assert_eq!(occ.lit_fraction(Vec3::new(-50.0, -30.0, 0.0), Some(Vec3::Z), sun, SUN_RADIUS, 64), 1.0);
    let grazing = Vec3::new(0.0, -1.0, 0.002).normalize();
    assert_eq!(occ.lit_fraction(Vec3::new(5.0, -20.0, 0.0), Some(Vec3::Z), grazing, 0.0, 1), 1.0);
    // The back face: 0 from the normal test, whatever the rays would say.
    assert_eq!(occ.lit_fraction(Vec3::new(5.0, 0.0, 1.0), Some(Vec3::Y), sun, SUN_RADIUS, 64), 0.0);
    // Without a normal the offset is along the light: the point behind the wall is dark.
    assert!(!occ.is_lit(Vec3::new(5.0, 0.5, 1.0), None, sun));
    assert!(occ.is_lit(Vec3::new(5.0, -0.5, 1.0), None, sun));
}

/// A 4×4 texture whose left half is transparent, with one transparent texel at the top right.
fn holes() -> TextureImage {
    let mut rgba = vec![200u8; 64];
    for row in 0..4 {
        for col in 0..4 {
            let hole = col < 2 || (row == 0 && col == 3);
            rgba[(row * 4 + col) * 4 + 3] = if hole { 0 } else { 255 };
        }
    }
    TextureImage {
        path: "holes.png".into(),
        width: 4,
        height: 4,
        rgba,
        has_alpha: true,
        source_size: [4, 4],
        downscaled: None,
    }
}

fn leaves(alpha_test: bool) -> Material {
    let mut m = Material::default_named("leaves", 0.5);
    m.map_kd = Some(0);
    m.alpha_test = alpha_test;
    m.traits.has_transparency = true;
    m
}

#[test]
fn alpha_tested_holes_let_light_through() {
    // A 1 m square at z = 1 over [0, 1]², uv = (x, y).
    let sq = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 1.0], [0.0, 1.0, 1.0]];
    let m = mesh(&[(sq, UV, 0)]);
    let up = Vec3::Z;
    let at = |occ: &SceneOccluder, x: f32, y: f32| occ.is_lit(Vec3::new(x, y, 0.0), Some(up), up);
    let occ = SceneOccluder::new(&m, &[leaves(true)], &[holes()], JD);
    for y in [0.1, 0.4, 0.6] {
        assert!(at(&occ, 0.25, y), "left half at y = {y} should be a hole");
        assert!(!at(&occ, 0.75, y), "right half at y = {y} should block");
    }
    // v = 0 is the image's bottom: the hole in the top row is at y near 1, not near 0.
    assert!(at(&occ, 0.875, 0.875));
    assert!(!at(&occ, 0.875, 0.125));
    // Texture coordinates repeat: the same square with uv shifted by whole units.
    let shifted = UV.map(|[u, v]| [u + 3.0, v - 2.0]);
    let occ2 = SceneOccluder::new(&mesh(&[(sq, shifted, 0)]), &[leaves(true)], &[holes()], JD);
    assert!(at(&occ2, 0.25, 0.5) && !at(&occ2, 0.75, 0.5) && at(&occ2, 0.875, 0.875));
    // The threshold: alpha 255 ≥ 1.0 blocks; nothing passes a threshold of 0.
    let mut strict = leaves(true);
    strict.alpha_threshold = 0.0;
    let occ3 = SceneOccluder::new(&m, &[strict], &[holes()], JD);
    assert!(!at(&occ3, 0.25, 0.5));
    // Without alpha testing the whole square blocks.
    let occ4 = SceneOccluder::new(&m, &[leaves(false)], &[holes()], JD);
    assert!(!at(&occ4, 0.25, 0.5) && !at(&occ4, 0.75, 0.5));
    // A hole in front of an opaque square still shadows through the second one.
    let low = [[0.0, 0.0, 0.5], [1.0, 0.0, 0.5], [1.0, 1.0, 0.5], [0.0, 1.0, 0.5]];
    let two = mesh(&[(sq, UV, 0), (low, UV, 1)]);
    let occ5 = SceneOccluder::new(&two, &[leaves(true), Material::default_named("stone", 0.5)], &[holes()], JD);
    assert!(!at(&occ5, 0.25, 0.5));
    // Partial disc through the hole edge at x = 0.5: about half lit at the edge.
    let f = occ.lit_fraction(Vec3::new(0.5, 0.5, 1.0 - 100.0), Some(up), up, 0.002, 256);
    assert!((f - 0.5).abs() < 0.1, "{f}");
}

#[test]
fn which_materials_cast() {
    let tex = [holes()];
    let stone = Material::default_named("stone", 0.5);
    assert_eq!(casting(&stone, &tex, JD), Casting::Opaque);
    assert_eq!(casting(&leaves(true), &tex, JD), Casting::AlphaTested);
    // Alpha testing a texture without alpha: opaque.
    let opaque_tex = [TextureImage { has_alpha: false, ..holes() }];
    assert_eq!(casting(&leaves(true), &opaque_tex, JD), Casting::Opaque);
    let mut glass = stone.clone();
    glass.traits.has_transparency = true;
    glass.d = 0.19;
    assert_eq!(casting(&glass, &tex, JD), Casting::None);
    glass.d = 0.25;
    assert_eq!(casting(&glass, &tex, JD), Casting::Opaque);
    // Fading: d · fade < 0.2 casts none; outside the visible range nothing casts.
    glass.vis_fade_in = [JD - 10.0, JD + 10.0];
    assert_eq!(casting(&glass, &tex, JD), Casting::None); // 0.25 · 0.5
    assert_eq!(casting(&glass, &tex, JD + 9.0), Casting::Opaque); // 0.25 · 0.95
    let mut ghost = stone.clone();
    ghost.vis_fade_out = [JD - 2.0, JD - 1.0];
    assert_eq!(casting(&ghost, &tex, JD), Casting::None);
    let mut invisible = stone.clone();
    invisible.d = 0.0;
    invisible.traits.fully_transparent = true;
    assert_eq!(casting(&invisible, &tex, JD), Casting::None);
    // In a scene: the square with a non-casting material lets the light through.
    let sq = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 1.0], [0.0, 1.0, 1.0]];
    let m = mesh(&[(sq, UV, 0)]);
    let occ = SceneOccluder::new(&m, &[invisible], &[], JD);
    assert!(occ.bvh().is_empty());
    assert!(occ.is_lit(Vec3::new(0.5, 0.5, 0.0), Some(Vec3::Z), Vec3::Z));
}

#[test]
fn bad_input_is_lit_or_dark_without_panics() {
    // Nothing casts: every valid query is lit.
    let empty = SceneOccluder::new(&Mesh::default(), &[], &[], JD);
    assert_eq!(empty.lit_fraction(Vec3::ZERO, Some(Vec3::Z), Vec3::Z, SUN_RADIUS, 64), 1.0);
    assert!(empty.is_lit(Vec3::new(1e6, -1e6, 3.0), None, Vec3::new(0.3, 0.1, 0.2)));
    assert_eq!(empty.lit_fractions(&[], Vec3::Z, SUN_RADIUS, 16), Vec::<f32>::new());
    // Degenerate and NaN triangles, bad indices, a material index past the list, a texture
    // index past the list.
    let nan = f32::NAN;
    let mut m = mesh(&[([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 1.0], [0.0, 1.0, 1.0]], UV, 5)]);
    m.vertices.push(Vertex { position: [nan, 0.0, 2.0], ..Default::default() });
    m.indices.extend_from_slice(&[0, 1, 4, 0, 0, 1, 0, 1, 77]);
    m.groups.push(MeshGroup { object: 0, material: 0, first_index: 6, triangles: 9, bounds: Aabb::EMPTY });
    let occ = SceneOccluder::new(&m, &[leaves(true)], &[], JD);
    assert_eq!(occ.bvh().triangle_count(), 2);
    assert!(!occ.is_lit(Vec3::new(0.5, 0.5, 0.0), Some(Vec3::Z), Vec3::Z));
    // Bad queries: dark (0), never NaN.
    for (p, n, l) in [
        (Vec3::new(nan, 0.0, 0.0), None, Vec3::Z),
        (Vec3::ZERO, None, Vec3::ZERO),
        (Vec3::ZERO, None, Vec3::new(nan, 0.0, 1.0)),
        (Vec3::new(f32::INFINITY, 0.0, 0.0), Some(Vec3::Z), Vec3::Z),
    ] {
        assert_eq!(occ.lit_fraction(p, n, l, SUN_RADIUS, 16), 0.0);
    }
    // A zero or NaN normal counts as none; a huge radius or sample count is fine.
    assert_eq!(occ.lit_fraction(Vec3::new(3.0, 0.0, 0.0), Some(Vec3::ZERO), Vec3::Z, SUN_RADIUS, 16), 1.0);
    assert_eq!(occ.lit_fraction(Vec3::new(3.0, 0.0, 0.0), Some(Vec3::splat(nan)), Vec3::Z, 0.0, 1), 1.0);
    let f = occ.lit_fraction(Vec3::new(3.0, 0.0, 0.0), None, Vec3::Z, 10.0, 1000);
    assert!((0.0..=1.0).contains(&f));
    assert_eq!(occ.lit_fraction(Vec3::new(0.5, 0.5, 0.0), None, Vec3::Z, nan, 16), 0.0);
}
