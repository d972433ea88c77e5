//! `scenery3d info [SCENE] [--json]`.

use crate::load_args::LoadArgs;
use anyhow::Result;
use scene::aabb::Aabb;
use scene::discover::resolve_scene_arg;
use scene::scene_info::ConvergenceSpec;
use scene::{load_scene, LoadOptions, Scene};
use serde_json::json;

/// Arguments of `info`.
#[derive(Debug, clap::Args)]
pub struct InfoArgs {
    /// Scene folder, scenery3d.ini, model file (.obj, .obj.gz, .gltf, .glb, .ply, .ply.gz) or scene id
    /// (default: the built-in scene).
    pub scene: Option<String>,
    /// Print JSON (the format of CONVENTIONS.md) instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Do not decode textures (they are still looked up and reported when missing).
    #[arg(long)]
    pub no_textures: bool,
    #[command(flatten)]
    pub load: LoadArgs,
}

pub fn run(a: InfoArgs) -> Result<()> {
    let source = resolve_scene_arg(a.scene.as_deref())?;
    // The JSON reports no ground (the text does: its triangle count), so it loads without one.
    let opts = LoadOptions { skip_textures: a.no_textures, no_walking: a.json, ..a.load.options()? };
    let scene = load_scene(source, &opts)?;
    let budget = opts.texture_limits.budget_bytes;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&to_json_with_budget(&scene, budget))?);
    } else {
        print!("{}", to_text_with_budget(&scene, budget));
    }
    Ok(())
}

/// What the textures take and which were downscaled: the `textures` object's extra fields.
fn texture_report(s: &Scene, budget: u64) -> serde_json::Value {
    let down: Vec<serde_json::Value> = s
        .textures
        .iter()
        .filter_map(|t| {
            let why = t.downscaled?;
            Some(json!({"path": t.path, "from": t.source_size, "to": [t.width, t.height], "reason": why}))
        })
        .collect();
    let bytes: usize = s.textures.iter().map(|t| t.rgba.len()).sum();
    json!({"downscaled": down, "bytes": bytes, "budget_bytes": budget})
}

/// [`to_json`] with the texture budget the scene was loaded under.
pub fn to_json_with_budget(s: &Scene, budget: u64) -> serde_json::Value {
    let mut v = to_json(s);
    if let (Some(t), serde_json::Value::Object(extra)) = (v["textures"].as_object_mut(), texture_report(s, budget)) {
        t.extend(extra);
    }
    v
}

/// [`to_text`] with a line on the texture memory and what was downscaled.
pub fn to_text_with_budget(s: &Scene, budget: u64) -> String {
    let mut text = to_text(s);
    let bytes: usize = s.textures.iter().map(|t| t.rgba.len()).sum();
    let mib = |b: f64| b / f64::from(1 << 20);
    let mut line =
        format!("            {:.1} MiB decoded of a {:.0} MiB budget", mib(bytes as f64), mib(budget as f64));
    let down: Vec<String> = s
        .textures
        .iter()
        .filter_map(|t| {
            let why = match t.downscaled? {
                scene::texture::Downscale::GpuLimit => "GPU limit",
                scene::texture::Downscale::Budget => "budget",
            };
            let name = std::path::Path::new(&t.path).file_name().map(|n| n.to_string_lossy().into_owned());
            let [w, h] = t.source_size;
            Some(format!("{} {w}×{h} → {}×{} ({why})", name.unwrap_or_default(), t.width, t.height))
        })
        .collect();
    if !down.is_empty() {
        line.push_str(&format!("; {} downscaled: {}", down.len(), down.join(", ")));
    }
    if let Some(i) = text.find("Textures    ").and_then(|i| text[i..].find('\n').map(|j| i + j + 1)) {
        text.insert_str(i, &format!("{line}\n"));
    }
    text
}

fn bounds_json(b: &Aabb) -> serde_json::Value {
    if b.is_empty() {
        json!({"min": [0.0, 0.0, 0.0], "max": [0.0, 0.0, 0.0]})
    } else {
        json!({"min": b.min, "max": b.max})
    }
}

/// The `info --json` object, exactly as CONVENTIONS.md lists it.
pub fn to_json(s: &Scene) -> serde_json::Value {
    let loc = s.info.location.as_ref().map(|l| {
        json!({"lat_deg": l.lat_deg, "lon_deg": l.lon_deg, "height_m": s.altitude_m.unwrap_or(s.info.coord.origin[2])})
    });
    json!({
        "name": s.info.name,
        "path": s.path,
        "objects": s.mesh.objects.len(),
        "material_groups": s.mesh.groups.len(),
        "materials": s.materials.len(),
        "vertices": s.mesh.vertices.len(),
        "triangles": s.mesh.triangle_count(),
        "textures": {"loaded": s.textures.len(), "missing": s.missing_textures},
        "bounds_world": bounds_json(&s.mesh.bounds),
        "location": loc,
        "convergence_angle_deg": s.info.coord.convergence_deg,
        "warnings": s.warnings.to_strings(),
        "timings_ms": {"parse": s.timings.parse, "textures": s.timings.textures, "total": s.timings.total},
    })
}

fn thousands(n: usize) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

/// The readable report.
pub fn to_text(s: &Scene) -> String {
    use std::fmt::Write;
    let i = &s.info;
    let mut o = String::new();
    let _ = writeln!(o, "Scene       {}  ({})", if i.name.is_empty() { &s.id } else { &i.name }, s.path);
    if !i.author.is_empty() {
        let _ = writeln!(o, "Author      {}", i.author);
    }
    if !i.copyright.is_empty() {
        let _ = writeln!(o, "Copyright   {}", i.copyright);
    }
    let _ = writeln!(
        o,
        "Model       {}: {} objects, {} material groups, {} materials",
        i.scenery,
        s.mesh.objects.len(),
        s.mesh.groups.len(),
        s.materials.len()
    );
    let _ = writeln!(
        o,
        "Geometry    {} vertices, {} triangles (file: {} v, {} vt, {} vn, {} faces, {} lines)",
        thousands(s.mesh.vertices.len()),
        thousands(s.mesh.triangle_count()),
        thousands(s.counts.positions),
        thousands(s.counts.texcoords),
        thousands(s.counts.normals),
        thousands(s.counts.faces),
        thousands(s.counts.lines)
    );
    if !s.vertex_colors.is_empty() {
        let _ = writeln!(
            o,
            "Colours     per vertex (glTF COLOR_0 / PLY red, green, blue), {} vertices",
            thousands(s.vertex_colors.len())
        );
    }
    let _ = writeln!(o, "Textures    {} loaded, {} missing", s.textures.len(), s.missing_textures.len());
    let b = &s.mesh.bounds;
    if !b.is_empty() {
        let _ = writeln!(
            o,
            "Bounds      x {:.2} … {:.2} m, y {:.2} … {:.2} m, z {:.2} … {:.2} m (world)",
            b.min[0], b.max[0], b.min[1], b.max[1], b.min[2], b.max[2]
        );
    }
    let ground = match &i.ground {
        scene::scene_info::GroundSpec::Scenery => "the scenery itself".to_string(),
        scene::scene_info::GroundSpec::Flat => format!("flat at z = {:.2} m", s.heightmap.null_height()),
        scene::scene_info::GroundSpec::File(f) => {
            format!(
                "{f} ({} triangles; {:.2} m outside)",
                thousands(s.heightmap.triangle_count()),
                s.heightmap.null_height()
            )
        }
    };
    let _ = writeln!(o, "Ground      {ground}");
    match &i.location {
        Some(l) => {
            let ns = if l.lat_deg >= 0.0 { 'N' } else { 'S' };
            let ew = if l.lon_deg >= 0.0 { 'E' } else { 'W' };
            let h = s.altitude_m.map(|h| format!(", {h:.0} m")).unwrap_or_default();
            let tz = l.timezone.as_ref().map(|t| format!(", {t}")).unwrap_or_default();
            let _ = writeln!(
                o,
                "Location    {} — {:.5}° {ns}, {:.5}° {ew}{h}{tz}",
                l.name,
                l.lat_deg.abs(),
                l.lon_deg.abs()
            );
        }
        None => {
            let _ = writeln!(o, "Location    none given");
        }
    }
    let how = match i.coord.convergence_spec {
        ConvergenceSpec::Degrees(_) => "given",
        ConvergenceSpec::FromGrid => "from_grid",
        ConvergenceSpec::FromUtm => "from_utm",
    };
    let _ = writeln!(
        o,
        "Grid        {}: origin E {:.3}, N {:.3}, H {:.3}; convergence {:+.4}° ({how})",
        i.coord.grid_name, i.coord.origin[0], i.coord.origin[1], i.coord.origin[2], i.coord.convergence_deg
    );
    let frame = i.grid_frame();
    let g = frame.world_to_grid(glam::DVec3::from_array(s.start.feet_world));
    let [az, alt, fov] = s.start.az_alt_fov;
    let _ = writeln!(
        o,
        "Start       E {:.2}, N {:.2}, ground H {:.2}, eye {:.2} m; view az {az:.1}°, alt {alt:.1}°, fov {fov:.0}°",
        g.x, g.y, g.z, s.start.eye_height
    );
    let _ = writeln!(
        o,
        "Camera      near {} m, far {} m; shadows to {} m, split weight {}",
        i.cam_near_z,
        i.cam_far_z,
        i.shadow_distance,
        s.shadow_split_weight()
    );
    let _ = writeln!(o, "Viewpoints  {}", s.viewpoints.len());
    for v in &s.viewpoints {
        let _ = writeln!(o, "            · {}", v.label);
    }
    let _ = writeln!(
        o,
        "Timings     parse {:.1} ms, textures {:.1} ms, total {:.1} ms",
        s.timings.parse, s.timings.textures, s.timings.total
    );
    let w = s.warnings.to_strings();
    if !w.is_empty() {
        let _ = writeln!(o, "Warnings    {}", w.len());
        for line in w {
            let _ = writeln!(o, "  warning: {line}");
        }
    }
    o
}
