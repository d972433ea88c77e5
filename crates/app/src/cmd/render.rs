//! `scenery3d render`: the scene as the camera sees it at an instant, written as PNG (sRGB)
//! with every parameter in the file's text chunks so a figure can be reproduced.

use crate::frame::{frame_settings, light_diameter, lighting, options_text, png_text, Look, Metadata, SkyMode};
use crate::output::{write_exr, write_png};
use crate::place::{find_viewpoint, instant_at, scene_observer, InstantArgs, ModelArgs};
use crate::shadow_args::{ShadowArgs, ShadowDebug};
use crate::size::parse_size;
use anyhow::{anyhow, bail, Result};
use astro::sky::{sky_at, SkyOptions};
use astro::topocentric::Observer;
use glam::DVec3;
use render::camera::Camera;
use render::device::Gpu;
use render::gpu_scene::GpuScene;
use render::offscreen::{FrameSettings, FrameStats, Renderer, Torch};
use render::projection::Projection;
use render::shadow::ShadowSettings;
use render::sky::compose::Exposure;
use scene::discover::resolve_scene_arg;
use scene::{load_scene, Scene};
use std::path::{Path, PathBuf};

/// Arguments of `render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// Scene folder, scenery3d.ini, .obj file or scene id (default: the built-in scene).
    pub scene: Option<String>,
    #[command(flatten)]
    pub time: InstantArgs,
    #[command(flatten)]
    pub load: crate::load_args::LoadArgs,
    /// Start of a series of frames (with --to and --step): numbered PNGs `OUT_0000.png`, …
    #[arg(long, allow_hyphen_values = true, requires_all = ["to", "step"], conflicts_with_all = ["at", "jd", "jd_tt"])]
    pub from: Option<String>,
    /// End of the series (inclusive).
    #[arg(long, allow_hyphen_values = true, requires = "from")]
    pub to: Option<String>,
    /// Time between frames: a number with s, m, h or d (e.g. `10m`).
    #[arg(long, requires = "from")]
    pub step: Option<String>,
    /// A viewpoint of the scene's viewpoints.ini, by label or 1-based number.
    #[arg(long, conflicts_with = "camera")]
    pub viewpoint: Option<String>,
    /// Camera as grid E,N,H,AZ,ALT,FOV: H is the absolute eye height, FOV the angle across the
    /// image width (degrees).
    #[arg(long, allow_hyphen_values = true)]
    pub camera: Option<String>,
    /// Image size WxH in pixels.
    #[arg(long, default_value = "1280x720")]
    pub size: String,
    /// Projection: perspective, fisheye (equidistant, FOV up to 360°), stereographic, equirect
    /// (360° × 180°), cylindrical, or domemaster (180° square fisheye about the zenith). All but
    /// perspective are drawn through six cube faces and remapped per pixel.
    #[arg(long, value_enum, default_value_t = Projection::Perspective)]
    pub projection: Projection,
    /// Side of the cube faces in pixels for the non-perspective projections (default: as sharp
    /// at the centre as the output).
    #[arg(long)]
    pub face_size: Option<u32>,
    /// Output PNG.
    #[arg(long, default_value = "render.png")]
    pub out: PathBuf,
    /// MSAA samples, 1 or 4 (default 4: thin posts and wires shimmer in moiré at one sample;
    /// on a software rasteriser, lavapipe at 1280×720, 4 samples cost about 1.5× the time of
    /// one, measured for the whole command).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=4))]
    pub samples: Option<u32>,
    /// Use the first graphics adapter whose name contains this (see `WGPU_BACKEND` too).
    #[arg(long)]
    pub adapter: Option<String>,
    /// Switch normal mapping off.
    #[arg(long)]
    pub no_normal_maps: bool,
    /// Switch parallax occlusion mapping (materials with map_height) off.
    #[arg(long)]
    pub no_parallax: bool,
    /// Light the scene with the torch, a point light at the eye (Stellarium's Scenery3d torch).
    #[arg(long)]
    pub torch: bool,
    /// The torch's brightness (Stellarium's default 0.5).
    #[arg(long, default_value_t = 0.5)]
    pub torch_brightness: f32,
    /// The torch's range, metres: its light falls off as (1 − d²/range²)².
    #[arg(long, default_value_t = 5.0)]
    pub torch_range: f32,
    /// Switch frustum culling off (for measurements).
    #[arg(long)]
    pub no_culling: bool,
    /// Levels of detail of large meshes (render::lod): `on` draws far clusters of a scan at a
    /// coarser level (error under a pixel), `off` every triangle (for measurements).
    #[arg(long, value_name = "on|off", default_value = "on", action = clap::ArgAction::Set, value_parser = clap::builder::BoolishValueParser::new())]
    pub lod: bool,
    /// AOVs to write beside the PNG as 32-bit float OpenEXR `OUT.<aov>.exr`: a comma list of
    /// depth, position, normal, albedo, shadow (of the first surface, glass too; with the cube
    /// projections the depth is the distance along each pixel's ray).
    #[arg(long, value_delimiter = ',')]
    pub aov: Vec<String>,
    /// The sky and the light: `atmosphere` (a physically based sky with the Sun, the Moon,
    /// the planets and the stars, the scene lit in the same units, exposed and tone-mapped) or
    /// `stellarium` (Stellarium's light model over a plain background).
    #[arg(long, value_enum, default_value_t = SkyMode::Atmosphere)]
    pub sky: SkyMode,
    /// With `--sky atmosphere`: a fixed exposure value at ISO 100 (15 sunny day, 8 dusk, −4 full
    /// Moon) instead of the automatic one, the same for every frame of a series.
    #[arg(long, allow_hyphen_values = true)]
    pub ev100: Option<f64>,
    /// With `--sky atmosphere`: stops added to the exposure (+1 twice as bright, −1 half).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub exposure_compensation: f64,
    #[command(flatten)]
    pub shadows: ShadowArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub site: crate::site::SiteArgs,
}

/// A duration like `30s`, `10m`, `1.5h`, `2d`, in days.
fn parse_step(s: &str) -> Result<f64> {
    let t = s.trim();
    let (num, unit) = t.split_at(t.find(|c: char| c.is_ascii_alphabetic()).unwrap_or(t.len()));
    let v: f64 =
        num.trim().parse().map_err(|_| anyhow!("--step `{s}`: expected a number with s, m, h or d, e.g. 10m"))?;
    let days = match unit {
        "s" => v / 86_400.0,
        "m" | "min" => v / 1440.0,
        "h" => v / 24.0,
        "d" => v,
        _ => bail!("--step `{s}`: expected a number with s, m, h or d, e.g. 10m"),
    };
    if !(days.is_finite() && days > 0.0) {
        bail!("--step `{s}` must be positive");
    }
    Ok(days)
}

/// The camera from the arguments or the scene's start view (world frame, eye position).
fn camera(a: &RenderArgs, sc: &Scene) -> Result<(Camera, String)> {
    let frame = sc.info.grid_frame();
    let (near, far) = (sc.info.cam_near_z, sc.info.cam_far_z);
    if let Some(c) = &a.camera {
        let v: Vec<f64> = c
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| anyhow!("--camera `{c}`: expected six numbers E,N,H,AZ,ALT,FOV"))?;
        if v.len() != 6 || v.iter().any(|x| !x.is_finite()) {
            bail!("--camera `{c}`: expected six numbers E,N,H,AZ,ALT,FOV");
        }
        let eye = frame.grid_to_world(DVec3::new(v[0], v[1], v[2]));
        return Ok((
            Camera { eye, azimuth_deg: v[3], altitude_deg: v[4], fov_deg: v[5], near, far },
            format!("camera {c}"),
        ));
    }
    if let Some(name) = &a.viewpoint {
        let vp = find_viewpoint(sc, name)?;
        let g = vp.grid_position;
        let feet = frame.grid_to_world(DVec3::new(g[0], g[1], g[2]));
        let eye = feet + DVec3::Z * vp.eye_height;
        let [az, alt, fov] = vp.az_alt_fov;
        return Ok((
            Camera { eye, azimuth_deg: az, altitude_deg: alt, fov_deg: fov, near, far },
            format!("viewpoint {}", vp.label),
        ));
    }
    let [x, y, z] = sc.start.feet_world;
    let [az, alt, fov] = sc.start.az_alt_fov;
    Ok((
        Camera {
            eye: DVec3::new(x, y, z + sc.start.eye_height),
            azimuth_deg: az,
            altitude_deg: alt,
            fov_deg: fov,
            near,
            far,
        },
        "start view".into(),
    ))
}

pub fn run(a: RenderArgs) -> Result<()> {
    let t0 = std::time::Instant::now();
    let (w, h) = parse_size(&a.size)?;
    if a.ev100.is_some_and(|e| !e.is_finite() || e.abs() > 40.0) || !a.exposure_compensation.is_finite() {
        bail!("--ev100 must be a number from -40 to 40 and --exposure-compensation a number of stops");
    }
    if a.samples.is_some_and(|s| s != 1 && s != 4) {
        bail!("--samples {}: use 1 or 4", a.samples.unwrap_or(1));
    }
    crate::progress::stage("render", "loading the scene");
    let sc = load_scene(resolve_scene_arg(a.scene.as_deref())?, &a.load.options()?)?;
    for warn in sc.warnings.to_strings() {
        eprintln!("warning: {warn}");
    }
    let obs = scene_observer(&sc)?;
    let times: Vec<f64> = match (&a.from, &a.to, &a.step) {
        (Some(f), Some(t), Some(st)) => {
            let (t0, t1, dt) = (instant_at(f, &obs, &a.model)?, instant_at(t, &obs, &a.model)?, parse_step(st)?);
            if t1 < t0 {
                bail!("--to ({t}) is before --from ({f})");
            }
            let n = ((t1 - t0) / dt).floor() as usize + 1;
            if n > 100_000 {
                bail!("{n} frames: use a larger --step (at most 100 000 frames)");
            }
            (0..n).map(|i| t0 + i as f64 * dt).collect()
        }
        _ => vec![a.time.jd_ut_or_start(&obs, &a.model, Some(&sc.id))?],
    };
    let (cam, cam_desc) = camera(&a, &sc)?;
    let gpu = Gpu::open(a.adapter.as_deref())?;
    eprintln!("adapter: {}", gpu.summary);
    for name in &a.aov {
        if !render::aov::NAMES.contains(&name.as_str()) {
            bail!("--aov `{name}`: expected a comma list of {}", render::aov::NAMES.join(", "));
        }
    }
    let shadows = a.shadows.settings(&sc)?;
    if !(a.torch_brightness.is_finite()
        && a.torch_brightness >= 0.0
        && a.torch_range.is_finite()
        && a.torch_range > 0.0)
    {
        bail!("--torch-brightness must be 0 or more and --torch-range more than 0 m");
    }
    crate::progress::stage("render", "uploading the scene to the adapter");
    let mut gs = GpuScene::upload(&gpu, &sc, times[0]);
    for t in &gs.downscaled {
        eprintln!("warning: {t}: larger than the device allows; scaled down");
    }
    let asked = a.samples.unwrap_or(4);
    let samples = gpu.msaa_samples(render::main_pass::COLOR, asked);
    if samples < asked {
        eprintln!("note: {} cannot render {asked} samples per pixel here; drawing with {samples}", gpu.summary);
    }
    let mut renderer = Renderer::new(&gpu, &gs, samples);
    renderer.set_lod(a.lod);
    let site = crate::site::Site::load(&a.site, Some(&sc))?;
    if site.dem.is_some() {
        crate::progress::stage("render", "computing the terrain's horizon");
    }
    let terrain = site.terrain_at(&sc, cam.eye, crate::site::eye_height_over_ground(&sc, cam.eye) as f64)?;
    renderer.set_landscape(&gpu, site.layer(&sc, cam.eye, terrain.as_ref()).as_ref())?;
    let light_horizon = site.combined(terrain.as_ref());
    let series = times.len() > 1;
    let bar = series.then(|| crate::progress::Progress::new("render", times.len() as u64));
    if !series {
        crate::progress::stage(
            "render",
            &format!("drawing {w}×{h} ({samples} sample{})", if samples > 1 { "s" } else { "" }),
        );
    }
    let mut last = (a.out.clone(), Default::default());
    for (k, &jd_ut) in times.iter().enumerate() {
        let out = if series { numbered(&a.out, k) } else { a.out.clone() };
        gs.set_time(&gpu, &sc, jd_ut);
        let view = View {
            cam,
            cam_desc: &cam_desc,
            size: (w, h, samples),
            shadows,
            light_horizon: light_horizon.as_ref(),
            site: &site,
        };
        let stats = frame(&a, &sc, &gpu, &gs, &mut renderer, &obs, jd_ut, &view, &out)?;
        if let Some(b) = &bar {
            b.set(k as u64 + 1, times.len() as u64, &out.display().to_string());
        }
        last = (out, stats);
    }
    if let Some(b) = bar {
        b.finish();
    }
    let (out, stats): (PathBuf, FrameStats) = last;
    eprintln!(
        "wrote {}{} ({}×{}; {} groups drawn, {} culled, {} triangles; shadows: {} maps, {} casters drawn, {} culled) in {:.0} ms",
        if series { format!("{} frames, the last ", times.len()) } else { String::new() },
        out.display(),
        w,
        h,
        stats.groups_drawn,
        stats.groups_culled,
        stats.triangles,
        stats.shadow.splits,
        stats.shadow.casters_drawn,
        stats.shadow.casters_culled,
        t0.elapsed().as_secs_f64() * 1000.0
    );
    Ok(())
}

/// The file of frame `k` of a series: `out` with `_NNNN` before its extension.
fn numbered(out: &Path, k: usize) -> PathBuf {
    let stem = out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "frame".into());
    let ext = out.extension().map(|e| e.to_string_lossy().into_owned()).unwrap_or_else(|| "png".into());
    out.with_file_name(format!("{stem}_{k:04}.{ext}"))
}

/// Renders and writes one frame at `jd_ut`.
#[allow(clippy::too_many_arguments)]
fn frame(
    a: &RenderArgs,
    sc: &Scene,
    gpu: &Gpu,
    gs: &GpuScene,
    renderer: &mut Renderer,
    obs: &Observer,
    jd_ut: f64,
    view: &View,
    out: &Path,
) -> Result<FrameStats> {
    let (cam, cam_desc, size) = (view.cam, view.cam_desc, view.size);
    let sky = sky_at(obs, jd_ut, &SkyOptions { atmosphere: a.model.atmosphere(), delta_t: a.model.delta_t() })?;
    let look = Look {
        normal_maps: !a.no_normal_maps,
        parallax: !a.no_parallax,
        torch: a.torch.then_some(Torch { brightness: a.torch_brightness, range: a.torch_range }),
        culling: !a.no_culling,
    };
    let exposure = Exposure { ev100: a.ev100, compensation_ev: a.exposure_compensation };
    let lit = lighting(&sky, &a.model.atmosphere(), a.sky, &exposure);
    renderer.set_sky(gpu, lit.sky.as_ref());
    let mut settings = FrameSettings {
        aovs: !a.aov.is_empty(),
        ..lit.apply(frame_settings(cam, (size.0, size.1), &look, view.shadows))
    };
    if let Some(h) = view.light_horizon {
        settings.light = crate::site::light_over(settings.light, h);
    }
    settings.light = view.site.light_on_ground(sc, settings.light);
    let f = renderer.render_projected(gpu, gs, sc, &settings, a.projection, a.face_size)?;
    let (img, stats) = (&f.image, f.stats);
    let refraction = if a.model.no_refraction {
        "off".to_string()
    } else {
        format!("{} hPa {} °C", a.model.pressure, a.model.temperature)
    };
    let text = png_text(&Metadata {
        scene: sc,
        sky: &sky,
        calendar: a.model.calendar(),
        cam_desc,
        camera: &cam,
        options: format!(
            "projection {}, {}, {}",
            a.projection.name(),
            options_text(size, &look, &view.shadows, light_diameter(&sky), &refraction),
            lit.description
        ),
        adapter: gpu.summary.to_string(),
    });
    write_png(out, img, &text)?;
    if let Some(aovs) = &f.aovs {
        for name in &a.aov {
            let Some((channels, values)) = aovs.channel(name) else { continue };
            write_exr(&beside(out, &format!("{name}.exr")), img.width, img.height, channels, &values)?;
        }
    }
    if view.shadows.enabled && a.shadows.shadow_debug == Some(ShadowDebug::Maps) {
        for (k, m) in renderer.read_shadow_maps(gpu)?.iter().enumerate() {
            write_png(&beside(out, &format!("shadowmap{k}.png")), m, &text)?;
        }
    }
    Ok(stats)
}

/// What one frame is drawn with, besides the time.
struct View<'a> {
    cam: Camera,
    cam_desc: &'a str,
    size: (u32, u32, u32),
    shadows: ShadowSettings,
    /// The landscape's and terrain's horizon, which hides the light behind it.
    light_horizon: Option<&'a scene::horizon_line::HorizonLine>,
    /// The site (its ground's colour for the light the ground reflects).
    site: &'a crate::site::Site,
}

/// `out` with its extension replaced by `suffix` (`render.png` → `render.depth.exr`).
fn beside(out: &Path, suffix: &str) -> PathBuf {
    let stem = out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "render".into());
    out.with_file_name(format!("{stem}.{suffix}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::{CommandFactory, Parser, ValueEnum};
    use render::shadow::ShadowFilter;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        render: RenderArgs,
    }

    fn names<T: ValueEnum>() -> Vec<String> {
        T::value_variants().iter().filter_map(|v| v.to_possible_value()).map(|p| p.get_name().to_string()).collect()
    }

    #[test]
    fn option_enums_keep_the_command_line_names() {
        // The names of CONVENTIONS.md (`--projection`) and of the renderer's tables.
        let want = ["perspective", "fisheye", "stereographic", "equirect", "cylindrical", "domemaster"];
        assert_eq!(names::<Projection>(), want);
        assert_eq!(Projection::ALL.map(|(n, _)| n), want);
        let want = ["hard", "pcf", "poisson16", "poisson64", "pcss"];
        assert_eq!(names::<ShadowFilter>(), want);
        assert_eq!(ShadowFilter::ALL.map(|(n, _)| n), want);
        assert_eq!(names::<SkyMode>(), ["atmosphere", "stellarium"]);
        assert_eq!(SkyMode::ALL.map(|(n, _)| n), ["atmosphere", "stellarium"]);
        assert_eq!(names::<ShadowDebug>(), ["splits", "maps"]);
    }

    #[test]
    fn option_enums_parse_default_and_refuse() {
        let parse = |args: &[&str]| Cli::try_parse_from([&["render"], args].concat());
        let d = parse(&[]).unwrap_or_else(|e| panic!("{e}")).render;
        assert_eq!(
            (d.projection, d.sky, d.shadows.shadow_filter),
            (Projection::Perspective, SkyMode::Atmosphere, ShadowFilter::Pcss)
        );
        assert_eq!(d.shadows.shadow_debug, None);
        let a = parse(&[
            "--projection",
            "domemaster",
            "--sky",
            "stellarium",
            "--shadow-filter",
            "poisson16",
            "--shadow-debug",
            "maps",
        ])
        .unwrap_or_else(|e| panic!("{e}"))
        .render;
        assert_eq!(a.projection, Projection::Domemaster);
        assert_eq!(a.sky, SkyMode::Stellarium);
        assert_eq!(a.shadows.shadow_filter, ShadowFilter::Poisson16);
        assert_eq!(a.shadows.shadow_debug, Some(ShadowDebug::Maps));
        let e = parse(&["--projection", "mercator"]).map(|_| ()).expect_err("an unknown projection is refused");
        let msg = e.to_string();
        assert!(msg.contains("mercator") && msg.contains("equirect"), "names the value and the choices: {msg}");
        let e = parse(&["--shadow-filter", "blur"]).map(|_| ()).expect_err("an unknown filter is refused");
        assert!(e.to_string().contains("poisson64"), "{e}");
    }

    #[test]
    fn help_lists_the_choices() {
        let help = Cli::command().render_long_help().to_string();
        for n in ["domemaster", "stereographic", "poisson64", "pcss", "stellarium", "maps"] {
            assert!(help.contains(n), "--help names `{n}`");
        }
        assert!(!help.contains("[`"), "no rustdoc links leak into --help from the variants' docs");
    }
}
