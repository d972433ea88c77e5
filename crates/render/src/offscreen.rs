//! Drawing a frame into an offscreen image: the shadow maps of the directional light, then the
//! main pass with frustum culling per material group, opaque groups first (grouped by
//! material), then blended groups back to front by the distance of their bounding-box centres,
//! with a reversed-Z depth buffer and optional MSAA; optionally the AOVs of CONVENTIONS.md.

use crate::aov::Aovs;
use crate::camera::Camera;
use crate::culling::{frustum_planes, outside};
use crate::device::Gpu;
use crate::gpu_scene::GpuScene;
use crate::main_pass::{MainPipelines, AOV_FORMATS, COLOR, DEPTH};
use crate::readback;
use crate::shadow::pass::{ShadowMaps, ShadowPass, ShadowStats};
use crate::shadow::{self, ShadowPlan, ShadowSettings};
use crate::sky::landscape::LandscapeLayer;
use crate::sky::pass::{SkyPass, SkyView};
use crate::sky::SkyFrame;
use crate::RenderError;
use glam::{DVec3, Mat4};
use scene::Scene;
use wgpu::util::DeviceExt;

/// The light and the look of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameLight {
    /// Unit vector toward the light, world frame.
    pub direction: [f32; 3],
    /// Colour × directional intensity (linear RGB).
    pub directional: [f32; 3],
    /// Ambient intensity (linear RGB).
    pub ambient: [f32; 3],
    /// Specular factor.
    pub specular: f32,
    /// Emission factor.
    pub emissive: f32,
    /// Angular radius of the light's disc, radians (0 for a point such as Venus): the size of
    /// the PCSS penumbra.
    pub angular_radius: f32,
}

impl FrameLight {
    /// No light at all.
    pub const DARK: FrameLight = FrameLight {
        direction: [0.0, 0.0, 1.0],
        directional: [0.0; 3],
        ambient: [0.0; 3],
        specular: 0.0,
        emissive: 0.0,
        angular_radius: 0.0,
    };

    /// The renderer's light from the astronomy engine's light model and the apparent angular
    /// diameter (radians) of the body that casts it.
    pub fn from_astro(l: &astro::light::Light, angular_diameter: f64) -> FrameLight {
        let c = l.color.map(|x| x as f32);
        let d = l.directional as f32;
        let a = l.ambient as f32;
        FrameLight {
            direction: l.direction_enu.map(|x| x as f32),
            directional: [c[0] * d, c[1] * d, c[2] * d],
            ambient: [a, a, a],
            specular: l.specular as f32,
            emissive: l.emissive as f32,
            angular_radius: (angular_diameter / 2.0).max(0.0) as f32,
        }
    }
}

/// Everything that decides a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSettings {
    /// The camera.
    pub camera: Camera,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// The light.
    pub light: FrameLight,
    /// Background colour (linear RGB) where no geometry is drawn.
    pub background: [f32; 3],
    /// Normal mapping on or off.
    pub normal_maps: bool,
    /// Frustum culling of material groups (and of shadow casters per split) on or off.
    pub culling: bool,
    /// Shadows.
    pub shadows: ShadowSettings,
    /// Also render the AOVs (depth, position, normal, albedo, shadow).
    pub aovs: bool,
    /// The torch, a point light at the eye (`None` = off).
    pub torch: Option<Torch>,
    /// Parallax occlusion mapping of materials with map_height: the depth of the height field in
    /// texture units (Stellarium's parallaxScale, [`PARALLAX_SCALE`]); 0 = off.
    pub parallax_scale: f32,
    /// Draw the sky of [`Renderer::set_sky`] where no geometry is (else the background colour).
    pub sky: bool,
    /// The light is in display units (luminance × exposure, [`crate::sky::compose`]): tone-map
    /// the frame ([`crate::sky`]'s ACES curve). Off for Stellarium's light model, whose values
    /// are already in [0, 1].
    pub tone_map: bool,
    /// How far the eye has adapted to the dark, 0 (cones: daylight) … 1 (rods only: a moonless
    /// night), for the Purkinje shift of tone-mapped frames ([`crate::sky::compose::night_vision`]).
    pub night_vision: f32,
}

impl FrameSettings {
    /// A `width`×`height` frame from `camera` lit by `light` with the defaults: a black
    /// background, normal maps and culling on, default shadows, no AOVs, no torch,
    /// Stellarium's parallax scale, no sky, no tone map (Stellarium's light model).
    pub fn new(camera: Camera, (width, height): (u32, u32), light: FrameLight) -> FrameSettings {
        FrameSettings {
            camera,
            width,
            height,
            light,
            background: [0.0; 3],
            normal_maps: true,
            culling: true,
            shadows: ShadowSettings::default(),
            aovs: false,
            torch: None,
            parallax_scale: PARALLAX_SCALE,
            sky: false,
            tone_map: false,
            night_vision: 0.0,
        }
    }
}

/// Stellarium's default parallax scale (texture units per unit of height).
pub const PARALLAX_SCALE: f32 = 0.015;

/// The torch of Stellarium's Scenery3d: a point light at the eye whose diffuse light falls off
/// as (1 − d²/range²)² with the distance d, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torch {
    /// Diffuse intensity at the eye (Stellarium's default 0.5).
    pub brightness: f32,
    /// Distance where the light ends, metres (default 5).
    pub range: f32,
}

impl Default for Torch {
    fn default() -> Self {
        Torch { brightness: 0.5, range: 5.0 }
    }
}

/// What the frame drew.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Material groups drawn.
    pub groups_drawn: usize,
    /// Groups skipped by frustum culling.
    pub groups_culled: usize,
    /// Triangles submitted.
    pub triangles: u64,
    /// The shadow pass.
    pub shadow: ShadowStats,
    /// Views whose shadow maps were reused from the previous draw instead of drawn (the same
    /// plan, scene and time: the faces of an unfocused map, a still frame).
    pub shadow_maps_reused: u32,
}

/// An 8-bit sRGB RGBA image, rows top to bottom.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width · height · 4` bytes.
    pub rgba: Vec<u8>,
}

/// A rendered frame.
#[derive(Debug, Clone)]
pub struct Frame {
    /// The picture.
    pub image: Image,
    /// The AOVs, when asked for.
    pub aovs: Option<Aovs>,
    /// What was drawn.
    pub stats: FrameStats,
    /// The shadow maps used (`None` with shadows off).
    pub shadow_plan: Option<ShadowPlan>,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct FrameUniform {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light_dir: [f32; 4],
    light: [f32; 4],
    ambient: [f32; 4],
    factors: [f32; 4],
    torch: [f32; 4],
}

/// Matches `Shadow` in shadow_sample.wgsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ShadowUniform {
    light_vp: [[[f32; 4]; 4]; 4],
    split_far: [f32; 4],
    texel_m: [f32; 4],
    depth_m: [f32; 4],
    params: [f32; 4],
    params2: [f32; 4],
    view_dir: [f32; 4],
    eye: [f32; 4],
    to_light: [f32; 4],
    bias: [f32; 4],
    light_right: [f32; 4],
    light_up: [f32; 4],
}

/// The renderer of offscreen frames for one uploaded scene and sample count.
pub struct Renderer {
    main: MainPipelines,
    shadow_pass: ShadowPass,
    maps: Option<ShadowMaps>,
    /// What the maps hold: the plan, the scene generation and culling they were drawn for,
    /// and that pass's statistics. A frame with the same plan reuses them (the six faces of an
    /// unfocused map, a still camera under a still sky).
    drawn_maps: Option<(ShadowPlan, u64, bool, ShadowStats)>,
    compare_sampler: wgpu::Sampler,
    max_tile: u32,
    sky: SkyPass,
}

/// The largest image `render` makes, pixels (a 400-megapixel RGBA image is 1.6 GB).
pub const MAX_PIXELS: u64 = 400_000_000;

/// A rectangle of the full image drawn on its own (pixels from the top left).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Tile {
    x: u32,
    y: u32,
    w: u32,
    h: u32,
}

impl Tile {
    /// The clip-space transform that makes this tile of a `width`×`height` image fill the
    /// viewport: NDC x from [2x/W − 1, 2(x + w)/W − 1] and y (up) from [1 − 2(y + h)/H, 1 − 2y/H]
    /// to [−1, 1]; depth untouched.
    fn clip_matrix(&self, width: u32, height: u32) -> Mat4 {
        let (fw, fh) = (width as f32, height as f32);
        let (x0, x1) = (2.0 * self.x as f32 / fw - 1.0, 2.0 * (self.x + self.w) as f32 / fw - 1.0);
        let (y0, y1) = (1.0 - 2.0 * (self.y + self.h) as f32 / fh, 1.0 - 2.0 * self.y as f32 / fh);
        let (sx, sy) = (2.0 / (x1 - x0), 2.0 / (y1 - y0));
        Mat4::from_cols(
            glam::Vec4::new(sx, 0.0, 0.0, 0.0),
            glam::Vec4::new(0.0, sy, 0.0, 0.0),
            glam::Vec4::new(0.0, 0.0, 1.0, 0.0),
            glam::Vec4::new(-(x0 + x1) / (x1 - x0), -(y0 + y1) / (y1 - y0), 0.0, 1.0),
        )
    }
}

impl Renderer {
    /// Builds the pipelines for `samples` (1 or 4) and the material layout of `scene`, for
    /// offscreen images (sRGB RGBA).
    pub fn new(gpu: &Gpu, scene: &GpuScene, samples: u32) -> Renderer {
        Renderer::with_format(gpu, scene, samples, COLOR)
    }

    /// The same for targets of `format` (a window surface's sRGB format).
    pub fn with_format(gpu: &Gpu, scene: &GpuScene, samples: u32, format: wgpu::TextureFormat) -> Renderer {
        let compare_sampler = gpu.device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow compare"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        Renderer {
            main: MainPipelines::new(gpu, &scene.material_layout, samples, format),
            shadow_pass: ShadowPass::new(gpu, &scene.material_layout),
            maps: None,
            drawn_maps: None,
            compare_sampler,
            max_tile: u32::MAX,
            sky: SkyPass::new(gpu, samples, format, DEPTH),
        }
    }

    /// Uploads the sky that frames with [`FrameSettings::sky`] draw (kept until the next call;
    /// `None` forgets it, and such frames show their background colour).
    pub fn set_sky(&mut self, gpu: &Gpu, sky: Option<&SkyFrame>) {
        self.sky.upload(gpu, sky);
    }

    /// Uploads the landscape drawn behind the model and over the sky with it (kept until the
    /// next call; `None` removes it). See [`crate::sky::landscape`].
    pub fn set_landscape(&mut self, gpu: &Gpu, layer: Option<&LandscapeLayer>) -> Result<(), RenderError> {
        self.sky.set_landscape(gpu, layer)
    }

    /// Draws the uploaded landscape or not (the viewer's switch), keeping it uploaded.
    pub fn show_landscape(&mut self, on: bool) {
        self.sky.landscape_on = on;
    }

    /// Forgets what the shadow maps hold, so the next frame draws them (benchmarks time whole
    /// frames this way, as a viewer sees them while the light moves).
    pub fn forget_shadow_maps(&mut self) {
        self.drawn_maps = None;
    }

    /// The colour format the renderer draws.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.main.format
    }

    /// The shadow map textures of the last frame (for debug views).
    pub fn shadow_maps(&self) -> Option<&ShadowMaps> {
        self.maps.as_ref()
    }

    /// The shadow maps of the last frame as grey images, one per split (the debug view of the
    /// maps, [`crate::shadow::map_view`]).
    pub fn read_shadow_maps(&self, gpu: &Gpu) -> Result<Vec<Image>, RenderError> {
        match &self.maps {
            Some(m) => crate::shadow::map_view::read_shadow_maps(gpu, m),
            None => Ok(Vec::new()),
        }
    }

    /// Draws `scene` (uploaded as `gs`) with `s` and reads the image (and the AOVs) back.
    /// Images larger than the device's texture limit (or [`Renderer::set_max_tile`]) are drawn
    /// in tiles of an off-axis projection of the same camera, with the shadow maps of the whole
    /// view, and stitched.
    pub fn render(&mut self, gpu: &Gpu, gs: &GpuScene, scene: &Scene, s: &FrameSettings) -> Result<Frame, RenderError> {
        let max = gpu.device.limits().max_texture_dimension_2d.min(self.max_tile).max(16);
        if s.width == 0 || s.height == 0 {
            return Err(RenderError::Size(format!("{}×{}: both sides must be at least 1 pixel", s.width, s.height)));
        }
        let (w, h) = (s.width as u64, s.height as u64);
        if w * h > MAX_PIXELS {
            return Err(RenderError::Size(format!(
                "{}×{} is more than {} megapixels",
                s.width,
                s.height,
                MAX_PIXELS / 1_000_000
            )));
        }
        if s.width <= max && s.height <= max {
            return self.checked(gpu, |r| r.record(gpu, gs, scene, s, None, None));
        }
        let (nx, ny) = (s.width.div_ceil(max), s.height.div_ceil(max));
        let mut rgba = vec![0u8; (w * h * 4) as usize];
        let mut aovs = s.aovs.then(|| Aovs::empty(s.width, s.height));
        let mut stats = FrameStats::default();
        let mut plan = None;
        for ty in 0..ny {
            for tx in 0..nx {
                let t =
                    Tile { x: tx * max, y: ty * max, w: max.min(s.width - tx * max), h: max.min(s.height - ty * max) };
                let f = self.checked(gpu, |r| r.record(gpu, gs, scene, s, None, Some(t)))?;
                for row in 0..t.h as usize {
                    let src = row * t.w as usize * 4;
                    let dst = ((t.y as usize + row) * s.width as usize + t.x as usize) * 4;
                    rgba[dst..dst + t.w as usize * 4].copy_from_slice(&f.image.rgba[src..src + t.w as usize * 4]);
                }
                if let (Some(all), Some(part)) = (aovs.as_mut(), f.aovs.as_ref()) {
                    all.paste(part, t.x, t.y);
                }
                stats.groups_drawn += f.stats.groups_drawn;
                stats.groups_culled += f.stats.groups_culled;
                stats.triangles += f.stats.triangles;
                stats.shadow = f.stats.shadow;
                stats.shadow_maps_reused += f.stats.shadow_maps_reused;
                plan = f.shadow_plan;
            }
        }
        Ok(Frame { image: Image { width: s.width, height: s.height, rgba }, aovs, stats, shadow_plan: plan })
    }

    /// The largest tile side (default: the device's limit); smaller values force tiling (for
    /// tests and for devices that run out of memory on large targets).
    pub fn set_max_tile(&mut self, side: u32) {
        self.max_tile = side.max(16);
    }

    /// Runs `f` inside error scopes: validation errors and out-of-memory become errors.
    fn checked<T>(
        &mut self,
        gpu: &Gpu,
        f: impl FnOnce(&mut Renderer) -> Result<T, RenderError>,
    ) -> Result<T, RenderError> {
        let d = &gpu.device;
        let oom_scope = d.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation_scope = d.push_error_scope(wgpu::ErrorFilter::Validation);
        let result = f(self);
        let validation = pollster::block_on(validation_scope.pop());
        let oom = pollster::block_on(oom_scope.pop());
        if let Some(e) = oom {
            return Err(RenderError::Device(format!("out of GPU memory: {e}")));
        }
        if let Some(e) = validation {
            return Err(RenderError::Device(e.to_string()));
        }
        result
    }

    /// Draws `scene` into `target` (a window's surface texture: `s.width`×`s.height`, the format
    /// the renderer was built for, RENDER_ATTACHMENT) and submits, without reading back. AOVs
    /// are not drawn.
    pub fn render_into(
        &mut self,
        gpu: &Gpu,
        gs: &GpuScene,
        scene: &Scene,
        s: &FrameSettings,
        target: &wgpu::Texture,
    ) -> Result<FrameStats, RenderError> {
        self.render_into_view(gpu, gs, scene, s, &target.create_view(&Default::default()))
    }

    /// [`Renderer::render_into`] for a view (e.g. one layer of an array texture).
    pub fn render_into_view(
        &mut self,
        gpu: &Gpu,
        gs: &GpuScene,
        scene: &Scene,
        s: &FrameSettings,
        target: &wgpu::TextureView,
    ) -> Result<FrameStats, RenderError> {
        let s = FrameSettings { aovs: false, ..*s };
        self.checked(gpu, |r| r.record(gpu, gs, scene, &s, Some(target), None)).map(|f| f.stats)
    }

    fn record(
        &mut self,
        gpu: &Gpu,
        gs: &GpuScene,
        scene: &Scene,
        s: &FrameSettings,
        external: Option<&wgpu::TextureView>,
        tile: Option<Tile>,
    ) -> Result<Frame, RenderError> {
        let d = &gpu.device;
        let aspect = s.width as f64 / s.height as f64;
        let full_vp = s.camera.view_proj(aspect);
        let (tw, th) = tile.map_or((s.width, s.height), |t| (t.w, t.h));
        let vp = match tile {
            Some(t) => t.clip_matrix(s.width, s.height) * full_vp,
            None => full_vp,
        };
        let e = s.camera.eye.as_vec3();
        let to_light = DVec3::from_array(s.light.direction.map(f64::from));
        let mut shadows = s.shadows;
        shadows.map_size = shadows.map_size.clamp(16, d.limits().max_texture_dimension_2d);
        let lit = s.light.directional.iter().any(|c| *c > 0.0);
        let plan = if lit { shadow::plan(&s.camera, aspect, &scene.mesh.bounds, to_light, &shadows) } else { None };
        let layers = plan.as_ref().map_or(2, |p| p.splits.len().max(2) as u32);
        let size = if plan.is_some() { shadows.map_size } else { 1 };
        if self.maps.as_ref().is_none_or(|m| m.size != size || m.layers != layers) {
            self.maps = Some(self.shadow_pass.maps(gpu, size, layers));
            self.drawn_maps = None;
        }
        let Some(maps) = self.maps.as_ref() else { return Err(RenderError::Device("no shadow maps".into())) };

        let u = FrameUniform {
            view_proj: vp.to_cols_array_2d(),
            eye: [e.x, e.y, e.z, 1.0],
            light_dir: [s.light.direction[0], s.light.direction[1], s.light.direction[2], 0.0],
            light: [s.light.directional[0], s.light.directional[1], s.light.directional[2], 0.0],
            ambient: [s.light.ambient[0], s.light.ambient[1], s.light.ambient[2], 0.0],
            factors: [s.light.specular, s.light.emissive, s.normal_maps as u8 as f32, s.parallax_scale.max(0.0)],
            torch: [
                s.torch.filter(|t| t.range > 0.0).map_or(0.0, |t| t.brightness.max(0.0)),
                s.torch.filter(|t| t.range > 0.0).map_or(0.0, |t| 1.0 / (t.range * t.range)),
                s.tone_map as u8 as f32,
                s.night_vision.clamp(0.0, 1.0),
            ],
        };
        let sky_bg = if s.sky {
            let rot = camera_rotation_vp(&s.camera, aspect);
            let rot_vp = match tile {
                Some(t) => t.clip_matrix(s.width, s.height) * rot,
                None => rot,
            };
            let px = 2.0 * (s.camera.fov_deg.clamp(0.1, 179.0).to_radians() / 2.0).tan() / s.width as f64;
            let light = (s.light.direction, s.light.directional, s.light.ambient);
            let view = SkyView {
                rot_vp,
                size: (tw, th),
                pixel_solid_angle: (px * px) as f32,
                light,
                night_vision: s.night_vision.clamp(0.0, 1.0),
            };
            self.sky.bind_group(gpu, &view)
        } else {
            None
        };
        let su = shadow_uniform(&s.camera, plan.as_ref(), &shadows, &s.light, size);
        let buffer = |label, contents: &[u8]| {
            d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: wgpu::BufferUsages::UNIFORM,
            })
        };
        let (ubuf, sbuf) = (buffer("frame", bytemuck::bytes_of(&u)), buffer("shadow", bytemuck::bytes_of(&su)));
        let frame_bg = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout: &self.main.frame_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: ubuf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: sbuf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&maps.array_view) },
                wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::Sampler(&self.compare_sampler) },
                wgpu::BindGroupEntry { binding: 4, resource: wgpu::BindingResource::TextureView(&maps.array_view) },
            ],
        });
        let target = |samples: u32, format, usage| gpu.texture_2d("frame target", (tw, th), samples, format, usage);
        let samples = self.main.samples;
        let format = self.main.format;
        let own = external
            .is_none()
            .then(|| target(1, format, wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC));
        let msaa = (samples > 1).then(|| target(samples, format, wgpu::TextureUsages::RENDER_ATTACHMENT));
        let depth = target(samples, DEPTH, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let resolved_view = match (external, &own) {
            (Some(v), _) => v.clone(),
            (None, Some(t)) => t.create_view(&Default::default()),
            (None, None) => return Err(RenderError::Device("no colour target".into())),
        };
        let msaa_view = msaa.as_ref().map(|t| t.create_view(&Default::default()));
        let depth_view = depth.create_view(&Default::default());

        // Order: visible opaque groups by material, then blended ones far to near.
        let planes = frustum_planes(&vp);
        let mut stats = FrameStats::default();
        let mut opaque = Vec::new();
        let mut blended = Vec::new();
        for (gi, g) in scene.mesh.groups.iter().enumerate() {
            let Some(m) = gs.materials.get(g.material) else { continue };
            if m.invisible || g.triangles == 0 {
                continue;
            }
            if s.culling && !g.bounds.is_empty() && outside(&planes, g.bounds.min, g.bounds.max) {
                stats.groups_culled += 1;
                continue;
            }
            if m.blended {
                let c = g.bounds.center();
                let dist = (glam::Vec3::from_array(c) - e).length_squared();
                blended.push((gi, dist));
            } else {
                opaque.push(gi);
            }
        }
        opaque.sort_by_key(|&gi| scene.mesh.groups[gi].material);
        blended.sort_by(|a, b| b.1.total_cmp(&a.1));

        let mut enc = d.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
        if let Some(p) = &plan {
            match &self.drawn_maps {
                Some((q, generation, culling, st))
                    if q == p && *generation == gs.generation && *culling == s.culling =>
                {
                    stats.shadow = *st;
                    stats.shadow_maps_reused = 1;
                }
                _ => {
                    self.shadow_pass.prepare(gpu, maps, p);
                    stats.shadow = self.shadow_pass.draw(&mut enc, maps, gs, scene, p, s.culling);
                    self.drawn_maps = Some((p.clone(), gs.generation, s.culling, stats.shadow));
                }
            }
        }
        {
            let bg = s.background;
            let (view, resolve) = match &msaa_view {
                Some(v) => (v, Some(&resolved_view)),
                None => (&resolved_view, None),
            };
            let clear = wgpu::Color { r: bg[0] as f64, g: bg[1] as f64, b: bg[2] as f64, a: 1.0 };
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("main"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: resolve,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Clear(clear), store: wgpu::StoreOp::Store },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth_view,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(0.0), store: wgpu::StoreOp::Discard }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &frame_bg, &[]);
            let mut bound = None;
            let main = &self.main;
            let mut draw = |pass: &mut wgpu::RenderPass<'_>, bound: &mut Option<usize>, gi: usize, blend: bool| {
                let g = &scene.mesh.groups[gi];
                let m = &gs.materials[g.material];
                pass.set_pipeline(&main.color[m.two_sided as usize | if blend { 2 } else { 0 }]);
                pass.set_bind_group(1, &m.bind_group, &[]);
                gs.mesh.draw_group(pass, gi, bound, true);
                stats.groups_drawn += 1;
                stats.triangles += g.triangles as u64;
            };
            for &gi in &opaque {
                draw(&mut pass, &mut bound, gi, false);
            }
            // The sky where nothing opaque was drawn, before the blended groups that show it.
            if let Some(bg) = &sky_bg {
                self.sky.draw(&mut pass, bg);
                pass.set_bind_group(0, &frame_bg, &[]);
                bound = None;
            }
            for &(gi, _) in &blended {
                draw(&mut pass, &mut bound, gi, true);
            }
        }
        let image_copy = own.as_ref().map(|t| readback::copy(gpu, &mut enc, t, 0, (tw, th), 4));
        let aov_copies = s.aovs.then(|| {
            let textures: Vec<wgpu::Texture> = AOV_FORMATS
                .iter()
                .map(|&f| target(1, f, wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC))
                .collect();
            let views: Vec<wgpu::TextureView> = textures.iter().map(|t| t.create_view(&Default::default())).collect();
            let aov_depth = target(1, DEPTH, wgpu::TextureUsages::RENDER_ATTACHMENT);
            let aov_depth_view = aov_depth.create_view(&Default::default());
            {
                // Sky pixels keep the cleared zeros (no surface has a view depth of 0).
                let sky = wgpu::Color::TRANSPARENT;
                let attachments: Vec<Option<wgpu::RenderPassColorAttachment>> = views
                    .iter()
                    .map(|v| {
                        Some(wgpu::RenderPassColorAttachment {
                            view: v,
                            depth_slice: None,
                            resolve_target: None,
                            ops: wgpu::Operations { load: wgpu::LoadOp::Clear(sky), store: wgpu::StoreOp::Store },
                        })
                    })
                    .collect();
                let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("aov"),
                    color_attachments: &attachments,
                    depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                        view: &aov_depth_view,
                        depth_ops: Some(wgpu::Operations {
                            load: wgpu::LoadOp::Clear(0.0),
                            store: wgpu::StoreOp::Discard,
                        }),
                        stencil_ops: None,
                    }),
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_bind_group(0, &frame_bg, &[]);
                let mut bound = None;
                // The first opaque surface; blended groups (glass, fading objects) are left out.
                for &gi in &opaque {
                    let g = &scene.mesh.groups[gi];
                    let m = &gs.materials[g.material];
                    pass.set_pipeline(&self.main.aov[m.two_sided as usize]);
                    pass.set_bind_group(1, &m.bind_group, &[]);
                    gs.mesh.draw_group(&mut pass, gi, &mut bound, true);
                }
            }
            std::array::from_fn::<_, 2, _>(|k| readback::copy(gpu, &mut enc, &textures[k], 0, (tw, th), 16))
        });
        gpu.queue.submit([enc.finish()]);
        let rgba = match image_copy {
            Some(c) => c.read(gpu)?,
            None => Vec::new(),
        };
        let aovs = match aov_copies {
            Some(copies) => {
                let [a, b] = copies;
                Some(Aovs::from_targets(tw, th, &a.read(gpu)?, &b.read(gpu)?))
            }
            None => None,
        };
        Ok(Frame { image: Image { width: tw, height: th, rgba }, aovs, stats, shadow_plan: plan })
    }
}

/// The camera's world-direction → clip matrix: its view and projection about the eye, without
/// the translation.
fn camera_rotation_vp(cam: &Camera, aspect: f64) -> Mat4 {
    Camera { eye: DVec3::ZERO, ..*cam }.view_proj(aspect)
}

/// The shadow uniform of a frame (all zero splits when there are no shadows).
fn shadow_uniform(
    cam: &Camera,
    plan: Option<&ShadowPlan>,
    s: &ShadowSettings,
    light: &FrameLight,
    size: u32,
) -> ShadowUniform {
    let dir = cam.direction().as_vec3();
    let e = cam.eye.as_vec3();
    let mut u = ShadowUniform {
        light_vp: [[[0.0; 4]; 4]; 4],
        split_far: [0.0; 4],
        texel_m: [1.0; 4],
        depth_m: [1.0; 4],
        params: [0.0, 0.0, 0.0, size as f32],
        params2: [s.show_splits as u8 as f32, s.blend_band, 0.0, s.pcf_radius],
        view_dir: [dir.x, dir.y, dir.z, 0.0],
        eye: [e.x, e.y, e.z, 1.0],
        to_light: [light.direction[0], light.direction[1], light.direction[2], 0.0],
        bias: [s.normal_offset, s.depth_bias, 0.0, 0.0],
        light_right: [0.0; 4],
        light_up: [0.0; 4],
    };
    let Some(p) = plan else { return u };
    let (r, up) = (p.basis.right.as_vec3(), p.basis.up.as_vec3());
    u.light_right = [r.x, r.y, r.z, 0.0];
    u.light_up = [up.x, up.y, up.z, 0.0];
    for (k, sp) in p.splits.iter().enumerate().take(4) {
        u.split_far[k] = sp.far.min(f32::MAX as f64) as f32;
        if let Some(c) = sp.crop {
            u.light_vp[k] = c.matrix.as_mat4().to_cols_array_2d();
            u.texel_m[k] = c.texel_m as f32;
            u.depth_m[k] = c.depth_range_m as f32;
        } else {
            // No receiver in this split: a matrix that sends everything outside the map (lit).
            u.light_vp[k] = Mat4::from_translation(glam::Vec3::new(10.0, 10.0, 0.0)).to_cols_array_2d();
        }
    }
    u.params[0] = p.splits.len().min(4) as f32;
    u.params[1] = s.filter.shader_id();
    u.params[2] = light.angular_radius.tan();
    u.params2[2] = p.fade_at_end as u8 as f32;
    u
}
