//! Loading a whole scene: scenery3d.ini, the model and its materials and textures, the ground
//! for walking, the viewpoints and the start view.

use crate::aabb::Aabb;
use crate::coords::ModelTransform;
use crate::diag::quote;
use crate::diag::{Diagnostic, Error, Result, Warnings};
use crate::heightmap::Heightmap;
use crate::ini::Ini;
use crate::material::{LoadedMaps, Material};
use crate::mesh::Mesh;
use crate::model_file::scene_load::{load_ground, load_scenery};
use crate::mtl::{parse_mtl, MaterialDef, TextureRef};
use crate::obj::{load_obj, ObjCounts, ObjModel, ObjOptions};
use crate::scene_info::{Altitude, GroundSpec, SceneInfo};
use crate::source::{parent_of, Located, Lookup, ReadLimits, Resolver, SceneRoot, OUTSIDE};
use crate::texture::{decode_all, Downscale, TextureImage, TextureLimits};
use crate::viewpoints::{parse_viewpoints, Viewpoint};
use std::collections::HashMap;
use std::time::Instant;

/// Where a scene comes from.
#[derive(Debug)]
pub enum SceneSource {
    /// A folder with a scenery3d.ini, or the ini file itself.
    Folder(SceneRoot),
    /// A bare model file (`.obj`, `.obj.gz`, `.gltf`, `.glb`, `.ply`, `.ply.gz`) with
    /// Stellarium's defaults: (root folder, file name in it).
    ModelFile(SceneRoot, String),
}

impl SceneSource {
    /// The id the scene has once loaded ([`Scene::id`]): the folder's name, the embedded
    /// scene's id, or the model file's stem (without `.obj`, `.obj.gz`, `.gltf`, `.glb`, `.ply`,
    /// `.ply.gz`).
    pub fn id(&self) -> String {
        match self {
            SceneSource::Folder(SceneRoot::Dir(p)) => {
                p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
            }
            SceneSource::Folder(SceneRoot::Embedded(e)) => e.id.to_string(),
            SceneSource::ModelFile(_, file) => crate::scene_info::model_file_stem(file),
        }
    }
}

/// Options for [`load_scene`].
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    /// Language for the description file (`de`, `pt_BR`, ...); `None` = from `LC_ALL`/`LANG`.
    pub language: Option<String>,
    /// Limits on reading compressed files.
    pub read_limits: ReadLimits,
    /// Limits on decoding textures.
    pub texture_limits: TextureLimits,
    /// Skip decoding textures (they are still looked up and reported when missing).
    pub skip_textures: bool,
    /// Follow names that lead outside the scene folder (absolute paths, `..` above it, links
    /// out of it) in scenery3d.ini, `mtllib` and `map_*`; off by default, since scenes are shared
    /// (`--allow-outside-paths`).
    pub allow_outside_paths: bool,
    /// The scene will not be walked on (`scenery3d info --json`): where the scenery itself is
    /// the ground, no heightmap is made of it (which would copy the mesh's positions and indices,
    /// 17 MB for a million triangles), so [`Scene::heightmap`] is flat at the null height; the
    /// start view's height is the same as without (a scan of the scenery near the point).
    pub no_walking: bool,
}

/// The vertex positions of a mesh (copied in parallel), for its heightmap.
fn positions_of(mesh: &Mesh) -> Vec<[f32; 3]> {
    use rayon::prelude::*;
    mesh.vertices.par_iter().map(|v| v.position).collect()
}

fn resolver_for(root: SceneRoot, opts: &LoadOptions) -> Resolver {
    Resolver::new(root).allow_outside(opts.allow_outside_paths)
}

/// Looks up a file the ini names (the model, the ground): missing or outside the folder is an
/// error at the ini's line.
fn ini_file(resolver: &Resolver, info: &SceneInfo, line: Option<u32>, what: &str, name: &str) -> Result<Located> {
    match resolver.locate("", name) {
        Lookup::Found(l) => Ok(l),
        Lookup::Missing => Err(Error::at(
            &info.ini_file,
            line,
            None,
            format!("{what} `{}` not found (looked for {})", quote(name), quote(&resolver.display_of(name))),
        )),
        Lookup::Outside => Err(Error::at(&info.ini_file, line, None, format!("{what} `{}` {OUTSIDE}", quote(name)))),
    }
}

/// Where the viewer starts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StartView {
    /// Feet position, world frame, metres (on the ground).
    pub feet_world: [f64; 3],
    /// Eye height above the feet, metres.
    pub eye_height: f64,
    /// View azimuth (true, degrees), altitude (degrees), field of view (degrees).
    pub az_alt_fov: [f64; 3],
}

/// Milliseconds spent in each phase of a load.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Timings {
    /// Reading and parsing the ini, OBJ and MTL files and building the meshes.
    pub parse: f64,
    /// Finding and decoding textures.
    pub textures: f64,
    /// Everything.
    pub total: f64,
}

/// A loaded scene.
#[derive(Debug)]
pub struct Scene {
    /// The scene id (its folder name, or the model file's stem).
    pub id: String,
    /// The folder (or `builtin:ID`), as the user names it.
    pub path: String,
    /// What scenery3d.ini says.
    pub info: SceneInfo,
    /// The description to show (HTML): `description.<lang>.utf8`, else
    /// `description.en.utf8`, else the ini's `description`.
    pub description_html: String,
    /// The model in the world frame.
    pub mesh: Mesh,
    /// Vertex colours, one per vertex of [`Scene::mesh`] (sRGB-encoded RGBA8, alpha linear;
    /// the renderer multiplies the base colour by them), or empty when the model has none
    /// (OBJ; glTF without COLOR_0; PLY without red/green/blue).
    pub vertex_colors: Vec<[u8; 4]>,
    /// Materials, indexed by `MeshGroup::material`.
    pub materials: Vec<Material>,
    /// Decoded textures, indexed by the materials' `TextureId`s.
    pub textures: Vec<TextureImage>,
    /// Texture files that were named but are missing or unreadable, as written.
    pub missing_textures: Vec<String>,
    /// Ground heights for walking.
    pub heightmap: Heightmap,
    /// The scene's own viewpoints (viewpoints.ini).
    pub viewpoints: Vec<Viewpoint>,
    /// Where the viewer starts.
    pub start: StartView,
    /// The location's height above sea level, metres, once `from_model` is resolved.
    pub altitude_m: Option<f64>,
    /// What the model file held.
    pub counts: ObjCounts,
    /// Everything worth telling the user that did not stop the load.
    pub warnings: Warnings,
    /// Time spent.
    pub timings: Timings,
}

impl Scene {
    /// The shadow split weight λ: the ini's `shadowSplitWeight`, or Stellarium's heuristic
    /// from the larger of the maximum world x and y of the scene's bounding box
    /// (`Scenery3d::loadScene`: `max(bbox.max.x, bbox.max.y)`), through
    /// [`SceneInfo::split_weight_for_bounds`]. One rule for `info`, `render` and the viewer.
    pub fn shadow_split_weight(&self) -> f64 {
        let b = &self.mesh.bounds;
        let max_xy = if b.is_empty() { 0.0 } else { b.max[0].max(b.max[1]) as f64 };
        self.info.split_weight_for_bounds(max_xy)
    }
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1000.0
}

/// Reads only what a scene says about itself (scenery3d.ini), without its model: for commands
/// that need the location or grid of a scene, not its geometry. A bare model file gives
/// Stellarium's defaults.
pub fn load_info(source: SceneSource, opts: &LoadOptions) -> Result<(SceneInfo, Warnings)> {
    let mut warnings = Warnings::default();
    let info = match source {
        SceneSource::Folder(root) => read_ini(&resolver_for(root, opts), opts, &mut warnings)?,
        SceneSource::ModelFile(_, file) => SceneInfo::for_model_file(&file),
    };
    Ok((info, warnings))
}

/// The description a scene shows (HTML), without loading its model: `description.<lang>.utf8`,
/// else `description.en.utf8`, else scenery3d.ini's `description` (as [`Scene::description_html`];
/// empty for a bare model file). For scene lists.
pub fn load_description(source: SceneSource, opts: &LoadOptions) -> Result<String> {
    match source {
        SceneSource::Folder(root) => {
            let resolver = resolver_for(root, opts);
            let info = read_ini(&resolver, opts, &mut Warnings::default())?;
            Ok(description(&resolver, &info, opts))
        }
        SceneSource::ModelFile(..) => Ok(String::new()),
    }
}

/// Reads and interprets the root's scenery3d.ini.
fn read_ini(resolver: &Resolver, opts: &LoadOptions, warnings: &mut Warnings) -> Result<SceneInfo> {
    let ini_loc = resolver.find("", "scenery3d.ini").ok_or_else(|| {
        // A folder that cannot be listed (no permission, gone) says why, not "no ini".
        if let SceneRoot::Dir(dir) = resolver.root() {
            if let Err(error) = std::fs::read_dir(dir) {
                return Error::Io { path: dir.display().to_string(), error };
            }
        }
        Error::at(resolver.display_of("scenery3d.ini"), None, None, "no scenery3d.ini in this scene folder")
    })?;
    let bytes = ini_loc.read(opts.read_limits)?;
    if let Some(kind) = crate::text::utf16_kind(&bytes) {
        return Err(Error::at(ini_loc.display(), None, None, crate::text::utf16_message(kind)));
    }
    let ini = Ini::parse(&ini_loc.display(), &bytes, warnings);
    SceneInfo::from_ini(&ini, warnings).map_err(Error::At)
}

/// Loads a scene. Missing textures, unknown keys and bad faces are warnings; a missing or
/// unreadable model is an error naming the file (and the ini line that names it).
pub fn load_scene(source: SceneSource, opts: &LoadOptions) -> Result<Scene> {
    let t0 = Instant::now();
    let mut warnings = Warnings::default();
    let bare_model = matches!(source, SceneSource::ModelFile(..));
    let id = source.id();
    let (resolver, info) = match source {
        SceneSource::Folder(root) => {
            let resolver = resolver_for(root, opts);
            let info = read_ini(&resolver, opts, &mut warnings)?;
            (resolver, info)
        }
        SceneSource::ModelFile(root, file) => (resolver_for(root, opts), SceneInfo::for_model_file(&file)),
    };
    let path = resolver.root_display();
    let frame = info.grid_frame();
    let transform = ModelTransform::new(info.obj_order, info.obj2grid, frame.convergence_rad);

    // The model.
    let model_loc = ini_file(&resolver, &info, info.scenery_line, "scenery file", &info.scenery)?;
    let threshold = info.transparency_threshold as f32;
    let generate = info.scenery_generate_normals;
    // glTF and PLY (model_file/), else OBJ with its MTL files.
    let other =
        load_scenery(&resolver, &model_loc, &info.scenery, transform, generate, threshold, opts, &mut warnings)?;
    let (model_mesh, materials, textures, missing_textures, counts, vertex_colors, t_parse_done, textures_ms) =
        match other {
            Some(m) => {
                (m.mesh, m.materials, m.textures, m.missing_textures, m.counts, m.colors, m.parse_done, m.textures_ms)
            }
            None => obj_model(&resolver, &info, &model_loc, transform, opts, &mut warnings)?,
        };

    // Tangents where a normal or height map is drawn.
    let mut mesh = model_mesh;
    let need: Vec<usize> = mesh
        .groups
        .iter()
        .enumerate()
        .filter(|(_, g)| materials[g.material].traits.needs_tangents)
        .map(|(i, _)| i)
        .collect();
    crate::tangents::generate(&mut mesh, &need);

    // Ground for walking.
    let (ground_tris, ground_bounds): (Option<Heightmap>, Aabb) = match &info.ground {
        GroundSpec::Flat => (None, Aabb::EMPTY),
        GroundSpec::Scenery if opts.no_walking => (None, mesh.bounds),
        GroundSpec::Scenery => (Some(Heightmap::new(positions_of(&mesh), &mesh.indices, 0.0)), mesh.bounds),
        GroundSpec::File(f) => {
            let loc = ini_file(&resolver, &info, info.ground_line, "ground file", f)?;
            let g = load_ground(&resolver, &loc, f, transform, opts, &mut warnings)?;
            let hm = Heightmap::new(positions_of(&g), &g.indices, 0.0);
            (Some(hm), g.bounds)
        }
    };
    let lowest = |b: &Aabb| if b.is_empty() { 0.0 } else { b.min[2] as f64 };
    let null_height = info.coord.zero_ground_height.unwrap_or_else(|| {
        if ground_bounds.is_empty() {
            lowest(&mesh.bounds)
        } else {
            lowest(&ground_bounds)
        }
    });
    let heightmap = match ground_tris {
        Some(mut h) => {
            h.set_null_height(null_height as f32);
            h
        }
        None => Heightmap::flat(null_height as f32),
    };

    // Start view.
    let (sx, sy) = match info.coord.start_en {
        Some([e, n]) => {
            let w = frame.grid_to_world_xy(e, n);
            (w.x, w.y)
        }
        None if !mesh.bounds.is_empty() => {
            let c = mesh.bounds.center();
            (c[0] as f64, c[1] as f64)
        }
        None => (0.0, 0.0),
    };
    // One query: a scan of the triangles, so the walking index is built only when walked on;
    // on the scenery, only of the groups near the point.
    let sz = match info.ground {
        GroundSpec::Scenery if opts.no_walking => {
            crate::heightmap::mesh_height_scan_groups(&mesh, sx as f32, sy as f32, null_height as f32)
        }
        GroundSpec::Scenery => heightmap.height_scan_groups(sx as f32, sy as f32, &mesh.groups),
        _ => heightmap.height_scan(sx as f32, sy as f32),
    } as f64;
    let start = StartView {
        feet_world: [sx, sy, sz],
        eye_height: info.coord.start_eye,
        az_alt_fov: info.coord.start_az_alt_fov.unwrap_or([0.0, 0.0, 60.0]),
    };
    let altitude_m = info.location.as_ref().and_then(|l| match l.altitude {
        Some(Altitude::Metres(m)) => Some(m),
        Some(Altitude::FromModel) if !mesh.bounds.is_empty() => {
            Some(0.5 * (mesh.bounds.min[2] + mesh.bounds.max[2]) as f64 + info.coord.origin[2])
        }
        _ => None,
    });

    // Viewpoints and description (a bare model file has neither: the folder's files belong to
    // the scene there, with its own grid).
    let viewpoints = match resolver.find("", "viewpoints.ini").filter(|_| !bare_model) {
        Some(loc) => {
            let bytes = loc.read(opts.read_limits)?;
            let ini = Ini::parse(&loc.display(), &bytes, &mut warnings);
            parse_viewpoints(&ini, &mut warnings)
        }
        None => Vec::new(),
    };
    let description_html = if bare_model { String::new() } else { description(&resolver, &info, opts) };

    Ok(Scene {
        id,
        path,
        description_html,
        mesh,
        vertex_colors,
        materials,
        textures,
        missing_textures,
        heightmap,
        viewpoints,
        start,
        altitude_m,
        counts,
        warnings,
        timings: Timings { parse: (t_parse_done - t0).as_secs_f64() * 1000.0, textures: textures_ms, total: ms(t0) },
        info,
    })
}

/// What [`load_scene`] takes from a model: mesh, materials, textures, missing textures, counts,
/// vertex colours, when parsing ended, milliseconds spent on textures.
type ModelParts = (Mesh, Vec<Material>, Vec<TextureImage>, Vec<String>, ObjCounts, Vec<[u8; 4]>, Instant, f64);

/// The scene's OBJ model with its MTL materials and textures.
fn obj_model(
    resolver: &Resolver,
    info: &SceneInfo,
    model_loc: &Located,
    transform: ModelTransform,
    opts: &LoadOptions,
    warnings: &mut Warnings,
) -> Result<ModelParts> {
    let model_name = model_loc.display();
    let threshold = info.transparency_threshold as f32;
    let bytes = model_loc.read(opts.read_limits)?;
    let obj_opts = ObjOptions { transform, generate_normals: info.scenery_generate_normals, chunk_bytes: 0 };
    let model = load_obj(&model_name, &bytes, &obj_opts, warnings)?;
    drop(bytes);
    if model.mesh.indices.is_empty() {
        warnings.push(Diagnostic::warning(&model_name, None, None, "the model has no faces; nothing will be drawn"));
    }
    let model_dir = parent_of(&info.scenery);

    // Materials.
    let defs = load_material_libraries(resolver, &model_dir, &model_name, &model, opts, warnings);
    let t_parse_done = Instant::now();

    // Textures: find every map of every used material, decode each file once.
    let t_tex = Instant::now();
    let mut files: Vec<Located> = Vec::new();
    let mut file_index: HashMap<String, usize> = HashMap::new();
    let mut missing_textures: Vec<String> = Vec::new();
    let mut material_maps: Vec<[Option<usize>; 4]> = Vec::with_capacity(defs.len());
    for def in defs.iter().flatten() {
        let mut slots = [None; 4];
        let refs: [&Option<TextureRef>; 4] = [&def.def.map_kd, &def.def.map_ke, &def.def.map_bump, &def.def.map_height];
        for (k, r) in refs.iter().enumerate() {
            let Some(r) = r else { continue };
            let base = parent_of(&def.file_rel);
            let why = match resolver.locate(&base, &r.path) {
                Lookup::Found(loc) => {
                    let key = loc.display();
                    let i = *file_index.entry(key).or_insert_with(|| {
                        files.push(loc);
                        files.len() - 1
                    });
                    slots[k] = Some(i);
                    continue;
                }
                Lookup::Missing => "not found",
                Lookup::Outside => OUTSIDE,
            };
            if !missing_textures.contains(&r.path) {
                missing_textures.push(r.path.clone());
            }
            warnings.push(Diagnostic::warning(
                &def.def.file,
                Some(r.line),
                None,
                format!(
                    "texture `{}` {why}; material `{}` falls back to its colours",
                    quote(&r.path),
                    quote(&def.def.name)
                ),
            ));
        }
        material_maps.push(slots);
    }
    let decoded = if opts.skip_textures { Vec::new() } else { decode_all(&files, opts.texture_limits) };
    let mut textures: Vec<TextureImage> = Vec::new();
    let mut texture_of_file: Vec<Option<usize>> = vec![None; files.len()];
    for (i, r) in decoded.into_iter().enumerate() {
        match r {
            Ok(img) => {
                if let Some(why) = img.downscaled {
                    let why = match why {
                        Downscale::GpuLimit => {
                            format!("the GPU's largest texture is {}", opts.texture_limits.max_dimension)
                        }
                        Downscale::Budget => format!(
                            "the scene's textures would exceed the texture budget of {} MiB",
                            opts.texture_limits.budget_bytes >> 20
                        ),
                    };
                    let [w, h] = img.source_size;
                    let msg = format!("{w}×{h} texture downscaled to {}×{} ({why})", img.width, img.height);
                    warnings.push(Diagnostic::warning(&img.path, None, None, msg));
                }
                texture_of_file[i] = Some(textures.len());
                textures.push(img);
            }
            Err(msg) => {
                missing_textures.push(files[i].display());
                warnings.push(Diagnostic::warning(
                    files[i].display(),
                    None,
                    None,
                    format!("{msg}; the material falls back to its colours"),
                ));
            }
        }
    }
    let textures_ms = ms(t_tex);

    // Fix-up rules, one material per `usemtl` name.
    let mut materials = Vec::with_capacity(model.material_names.len());
    let mut slot_iter = material_maps.into_iter();
    for (name, def) in model.material_names.iter().zip(&defs) {
        match def {
            Some(d) => {
                let slots = slot_iter.next().unwrap_or([None; 4]);
                let tex = |k: usize| slots[k].and_then(|f| texture_of_file[f]);
                let kd = tex(0);
                let maps = LoadedMaps {
                    kd,
                    kd_has_alpha: kd.is_some_and(|t| textures[t].has_alpha),
                    ke: tex(1),
                    bump: tex(2),
                    height: tex(3),
                };
                let (m, msgs) = Material::fix_up(&d.def, maps, threshold);
                for msg in msgs {
                    warnings.push(Diagnostic::warning(&d.def.file, Some(d.def.line), None, msg));
                }
                materials.push(m);
            }
            None => materials.push(Material::default_named(name, threshold)),
        }
    }
    Ok((model.mesh, materials, textures, missing_textures, model.counts, Vec::new(), t_parse_done, textures_ms))
}

/// A material definition with the file it came from, relative to the scene root.
struct FoundDef {
    def: MaterialDef,
    file_rel: String,
}

/// Reads the `mtllib` files and returns, for each `usemtl` name of the model, its definition.
fn load_material_libraries(
    resolver: &Resolver,
    model_dir: &str,
    model_name: &str,
    model: &ObjModel,
    opts: &LoadOptions,
    warnings: &mut Warnings,
) -> Vec<Option<FoundDef>> {
    let mut by_name: HashMap<String, FoundDef> = HashMap::new();
    let mut seen_files: Vec<String> = Vec::new();
    for lib in &model.mtllibs {
        // "mtllib a b.mtl": one file with a space, or two files. Try the whole text first.
        let candidates: Vec<String> = if resolver.find(model_dir, &lib.text).is_some() {
            vec![lib.text.clone()]
        } else {
            lib.text.split_whitespace().map(str::to_string).collect()
        };
        for name in candidates {
            let why = match resolver.locate(model_dir, &name) {
                Lookup::Found(loc) => Some(loc),
                Lookup::Missing => {
                    let msg =
                        format!("material library `{}` not found; its materials fall back to defaults", quote(&name));
                    warnings.push(Diagnostic::warning(model_name, Some(lib.line), None, msg));
                    None
                }
                Lookup::Outside => {
                    let msg =
                        format!("material library `{}` {OUTSIDE}; its materials fall back to defaults", quote(&name));
                    warnings.push(Diagnostic::warning(model_name, Some(lib.line), None, msg));
                    None
                }
            };
            let Some(loc) = why else { continue };
            let display = loc.display();
            if seen_files.contains(&display) {
                continue;
            }
            seen_files.push(display.clone());
            let bytes = match loc.read(opts.read_limits) {
                Ok(b) => b,
                Err(e) => {
                    warnings.push(Diagnostic::warning(model_name, Some(lib.line), None, e.to_string()));
                    continue;
                }
            };
            let rel = if model_dir.is_empty() { name.clone() } else { format!("{model_dir}/{}", name) };
            for def in parse_mtl(&display, &bytes, warnings) {
                if let Some(prev) = by_name.get(&def.name) {
                    warnings.push(Diagnostic::warning(
                        &def.file,
                        Some(def.line),
                        None,
                        format!(
                            "material `{}` is defined again (first at {}:{}); the first is used",
                            quote(&def.name),
                            prev.def.file,
                            prev.def.line
                        ),
                    ));
                    continue;
                }
                by_name.insert(def.name.clone(), FoundDef { def, file_rel: rel.clone() });
            }
        }
    }
    model
        .material_names
        .iter()
        .map(|n| {
            if n.is_empty() {
                return None;
            }
            let found = by_name.remove(n);
            if found.is_none() {
                warnings.push(Diagnostic::warning(
                    model_name,
                    None,
                    None,
                    format!(
                        "material `{}` is used but not defined in any material library; default colours are used",
                        quote(n)
                    ),
                ));
            }
            found
        })
        .collect()
}

/// The description in the user's language (from `LANG`), as Stellarium picks it.
fn description(resolver: &Resolver, info: &SceneInfo, opts: &LoadOptions) -> String {
    let lang = opts.language.clone().unwrap_or_else(|| {
        std::env::var("LC_ALL")
            .ok()
            .filter(|s| !s.is_empty())
            .or_else(|| std::env::var("LANG").ok())
            .unwrap_or_default()
    });
    let lang = lang.split('.').next().unwrap_or("").to_string();
    let lang = if ["pt_BR", "zh_CN", "zh_HK", "zh_TW"].contains(&lang.as_str()) {
        lang
    } else {
        lang.split('_').next().unwrap_or("").to_string()
    };
    let mut names = Vec::new();
    if !lang.is_empty() && lang != "C" && lang != "POSIX" {
        names.push(format!("description.{lang}.utf8"));
    }
    names.push("description.en.utf8".to_string());
    for n in names {
        if let Some(loc) = resolver.find("", &n) {
            if let Ok(b) = loc.read(opts.read_limits) {
                return String::from_utf8_lossy(&b).into_owned();
            }
        }
    }
    info.description.clone()
}
