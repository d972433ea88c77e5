//! A scene on the GPU: one upload of the indexed mesh, the tangents, the textures (with mip
//! chains) and one bind group per material.

use crate::device::Gpu;
use crate::mesh_buffers::MeshBuffers;
use scene::light_visibility::{casting, Casting};
use scene::material::Material;
use scene::texture::TextureImage;
use scene::Scene;
use wgpu::util::DeviceExt;

/// Uniform block of one material (matches `Material` in shader.wgsl).
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct MaterialUniform {
    ka: [f32; 4],
    kd: [f32; 4],
    ks: [f32; 4],
    ke: [f32; 4],
    flags: [f32; 4],
    flags2: [f32; 4],
}

/// A material ready to bind.
pub struct GpuMaterial {
    /// Bind group 1 of the main pass.
    pub bind_group: wgpu::BindGroup,
    /// Blended (drawn back to front after the opaque groups).
    pub blended: bool,
    /// Back faces drawn.
    pub two_sided: bool,
    /// Never drawn (d = 0, or faded out).
    pub invisible: bool,
    /// Casts shadows: opaque, or transparent with d · fade ≥ 0.2 (Stellarium's rule).
    pub casts: bool,
    /// Alpha-tested (cuts holes into its shadow too).
    pub alpha_tested: bool,
    /// The tiling variation of its diffuse texture (0 = none).
    variation: f32,
    uniform: wgpu::Buffer,
}

/// The uniform block and the flags (blended, invisible, casts) of `m` at `jd_ut`
/// (vis_fadeIn/vis_fadeOut); which materials cast is the ray caster's rule
/// ([`scene::light_visibility::casting`]).
/// How a material's textures are addressed.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Addressing {
    /// Clamp to the edge rather than repeat: its MTL says `-clamp on` for the diffuse map, or
    /// every texture coordinate of its triangles lies within [0, 1] (to 10⁻³), where repeating
    /// can only blend an edge with the opposite one.
    clamp: bool,
    /// Its coordinates span more than [`TILED_SPAN`] repeats: a ground texture tiled into the
    /// distance, whose repeat the main pass breaks up.
    tiled: bool,
}

/// Repeats of a texture across a material beyond which its tiling is broken up.
const TILED_SPAN: f32 = 4.0;

/// How much of the untiled texture [`Addressing::tiled`] materials show (0 … 1).
const TILE_VARIATION: f32 = 1.0;

fn addressing(scene: &Scene) -> Vec<Addressing> {
    let mesh = &scene.mesh;
    let n = scene.materials.len();
    let (mut lo, mut hi) = (vec![[f32::INFINITY; 2]; n], vec![[f32::NEG_INFINITY; 2]; n]);
    for g in &mesh.groups {
        let (Some(l), Some(h)) = (lo.get_mut(g.material), hi.get_mut(g.material)) else { continue };
        for v in mesh.indices[g.index_range()].iter().filter_map(|&i| mesh.vertices.get(i as usize)) {
            for k in 0..2 {
                l[k] = l[k].min(v.uv[k]);
                h[k] = h[k].max(v.uv[k]);
            }
        }
    }
    scene
        .materials
        .iter()
        .enumerate()
        .map(|(k, m)| {
            let used = lo[k][0].is_finite();
            let inside = used && (0..2).all(|c| lo[k][c] >= -1e-3 && hi[k][c] <= 1.0 + 1e-3);
            let said = m.refs.map_kd.as_ref().and_then(|r| r.options.clamp);
            let clamp = said.unwrap_or(inside);
            let span = (0..2).map(|c| hi[k][c] - lo[k][c]).fold(0.0f32, f32::max);
            Addressing { clamp, tiled: used && !clamp && m.map_kd.is_some() && span.is_finite() && span > TILED_SPAN }
        })
        .collect()
}

/// The uniform and the flags of material `m` at `jd_ut`; `variation` is its tiling variation
/// (0 = none), carried in `ka.w`.
fn material_state(
    m: &Material,
    textures: &[TextureImage],
    jd_ut: f64,
    variation: f32,
) -> (MaterialUniform, bool, bool, bool) {
    let fade = m.fade_at(jd_ut);
    let blended = m.traits.has_transparency || fade < 1.0;
    let u = MaterialUniform {
        ka: [m.ka[0], m.ka[1], m.ka[2], variation],
        kd: [m.kd[0], m.kd[1], m.kd[2], m.d * fade],
        ks: [m.ks[0], m.ks[1], m.ks[2], m.ns],
        ke: [m.ke[0], m.ke[1], m.ke[2], 1.0],
        flags: [
            m.map_kd.is_some() as u8 as f32,
            m.map_bump.is_some() as u8 as f32,
            m.alpha_test as u8 as f32,
            m.alpha_threshold,
        ],
        flags2: [
            m.map_ke.is_some() as u8 as f32,
            m.traits.has_specularity as u8 as f32,
            blended as u8 as f32,
            m.map_height.is_some() as u8 as f32,
        ],
    };
    let invisible = m.traits.fully_transparent || fade <= 0.0;
    let casts = casting(m, textures, jd_ut) != Casting::None;
    (u, blended, invisible, casts)
}

/// The uploaded scene.
pub struct GpuScene {
    /// Vertex, tangent and index buffers (split where the mesh exceeds the device's buffer size).
    pub mesh: MeshBuffers,
    /// Per material of the scene.
    pub materials: Vec<GpuMaterial>,
    /// Layout of group 1.
    pub material_layout: wgpu::BindGroupLayout,
    /// Textures that had to be scaled down to the device's limit.
    pub downscaled: Vec<String>,
    /// Changes with every upload and every [`GpuScene::set_time`] that changes which materials
    /// are drawn or cast (unique in the process): shadow maps drawn for an earlier generation
    /// are stale.
    pub generation: u64,
}

/// The next [`GpuScene::generation`].
fn next_generation() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// Averages 2×2 blocks; `srgb` averages in linear light.
fn half(w: u32, h: u32, px: &[u8], srgb: bool) -> (u32, u32, Vec<u8>) {
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let to_lin = |v: u8| {
        let c = v as f32 / 255.0;
        if srgb {
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        } else {
            c
        }
    };
    let to_byte = |c: f32| {
        let c = if srgb {
            if c <= 0.0031308 {
                c * 12.92
            } else {
                1.055 * c.powf(1.0 / 2.4) - 0.055
            }
        } else {
            c
        };
        (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
    };
    let mut out = vec![0u8; (nw * nh * 4) as usize];
    for y in 0..nh {
        for x in 0..nw {
            for ch in 0..4 {
                let mut s = 0.0;
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let sx = (2 * x + dx).min(w - 1);
                    let sy = (2 * y + dy).min(h - 1);
                    let v = px[((sy * w + sx) * 4 + ch) as usize];
                    s += if ch == 3 { v as f32 / 255.0 } else { to_lin(v) };
                }
                let avg = s / 4.0;
                out[((y * nw + x) * 4 + ch) as usize] = if ch == 3 { (avg * 255.0 + 0.5) as u8 } else { to_byte(avg) };
            }
        }
    }
    (nw, nh, out)
}

fn upload_texture(gpu: &Gpu, img: &TextureImage, srgb: bool, downscaled: &mut Vec<String>) -> wgpu::TextureView {
    let max = gpu.device.limits().max_texture_dimension_2d;
    let (mut w, mut h, mut px) = (img.width.max(1), img.height.max(1), img.rgba.clone());
    if px.len() != (w * h * 4) as usize {
        (w, h, px) = (1, 1, vec![255; 4]);
    }
    while w > max || h > max {
        (w, h, px) = half(w, h, &px, srgb);
        if !downscaled.contains(&img.path) {
            downscaled.push(img.path.clone());
        }
    }
    let levels = 32 - w.max(h).leading_zeros();
    let format = if srgb { wgpu::TextureFormat::Rgba8UnormSrgb } else { wgpu::TextureFormat::Rgba8Unorm };
    let tex = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(&img.path),
        size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        mip_level_count: levels,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for level in 0..levels {
        gpu.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &tex,
                mip_level: level,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &px,
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * w), rows_per_image: Some(h) },
            wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        );
        if level + 1 < levels {
            (w, h, px) = half(w, h, &px, srgb);
        }
    }
    tex.create_view(&wgpu::TextureViewDescriptor::default())
}

fn white(gpu: &Gpu) -> wgpu::TextureView {
    let img = TextureImage {
        path: "white".into(),
        width: 1,
        height: 1,
        rgba: vec![255, 255, 255, 255],
        has_alpha: false,
        source_size: [1, 1],
        downscaled: None,
    };
    upload_texture(gpu, &img, false, &mut Vec::new())
}

/// The anisotropic filtering of textures: 16× on a GPU, none on a software rasteriser. Mesa
/// 22.3's llvmpipe hangs in its anisotropic sampling code for some views (found with the
/// built-in scene's start view at 320×180: any anisotropy above 1 never finishes the frame).
fn anisotropy(gpu: &Gpu) -> u16 {
    if gpu.summary.device_type == "Cpu" {
        1
    } else {
        16
    }
}

impl GpuScene {
    /// Uploads `scene`: mesh, tangents (default +x where the scene has none), textures and
    /// materials. `jd_ut` sets the vis_fadeIn/vis_fadeOut fades.
    pub fn upload(gpu: &Gpu, scene: &Scene, jd_ut: f64) -> GpuScene {
        let d = &gpu.device;
        let mesh = &scene.mesh;
        let tangents: Vec<[f32; 4]> = if mesh.tangents.len() == mesh.vertices.len() {
            mesh.tangents.clone()
        } else {
            vec![[1.0, 0.0, 0.0, 1.0]; mesh.vertices.len()]
        };
        let mesh_buffers = MeshBuffers::upload(gpu, mesh, &tangents, &scene.vertex_colors);
        let tex_entry = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let material_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("material"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                tex_entry(1),
                tex_entry(2),
                tex_entry(3),
                wgpu::BindGroupLayoutEntry {
                    binding: 4,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
                tex_entry(5),
            ],
        });
        let sampler = d.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("repeat"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            anisotropy_clamp: anisotropy(gpu),
            ..Default::default()
        });
        // Edge texels of a texture whose coordinates stay inside [0, 1] are not blended with
        // the opposite edge (an alpha-tested leaf would show a sliver of its other side there).
        let clamp_sampler = d.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("clamp"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            anisotropy_clamp: anisotropy(gpu),
            ..Default::default()
        });
        let addressed = addressing(scene);
        let mut downscaled = Vec::new();
        // Each texture is uploaded once per use (sRGB for colour maps, linear for normal maps).
        let mut views: std::collections::HashMap<(usize, bool), wgpu::TextureView> = std::collections::HashMap::new();
        let white = white(gpu);
        let mut view_of = |id: Option<usize>, srgb: bool| -> wgpu::TextureView {
            match id.and_then(|i| scene.textures.get(i).map(|t| (i, t))) {
                Some((i, t)) => {
                    views.entry((i, srgb)).or_insert_with(|| upload_texture(gpu, t, srgb, &mut downscaled)).clone()
                }
                None => white.clone(),
            }
        };
        let materials = scene
            .materials
            .iter()
            .enumerate()
            .map(|(mi, m): (usize, &Material)| {
                let a = addressed.get(mi).copied().unwrap_or_default();
                let sampler = if a.clamp { &clamp_sampler } else { &sampler };
                let variation = if a.tiled { TILE_VARIATION } else { 0.0 };
                let (u, blended, invisible, casts) = material_state(m, &scene.textures, jd_ut, variation);
                let ubuf = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(&m.name),
                    contents: bytemuck::bytes_of(&u),
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                });
                let (kd, bump, ke) = (view_of(m.map_kd, true), view_of(m.map_bump, false), view_of(m.map_ke, true));
                let height = view_of(m.map_height, false);
                let bind_group = d.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(&m.name),
                    layout: &material_layout,
                    entries: &[
                        wgpu::BindGroupEntry { binding: 0, resource: ubuf.as_entire_binding() },
                        wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&kd) },
                        wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&bump) },
                        wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::TextureView(&ke) },
                        wgpu::BindGroupEntry { binding: 4, resource: wgpu::BindingResource::Sampler(sampler) },
                        wgpu::BindGroupEntry { binding: 5, resource: wgpu::BindingResource::TextureView(&height) },
                    ],
                });
                GpuMaterial {
                    bind_group,
                    blended,
                    two_sided: m.backface,
                    invisible,
                    casts,
                    alpha_tested: m.alpha_test,
                    variation,
                    uniform: ubuf,
                }
            })
            .collect();
        GpuScene { mesh: mesh_buffers, materials, material_layout, downscaled, generation: next_generation() }
    }

    /// Sets the vis_fadeIn/vis_fadeOut fades of every material for the instant `jd_ut` (for
    /// each frame of a series or of the viewer).
    /// A new [`GpuScene::generation`] only when some material's flags changed (which materials
    /// are drawn and cast shadows; a fade alone changes only the main pass).
    pub fn set_time(&mut self, gpu: &Gpu, scene: &Scene, jd_ut: f64) {
        let mut changed = false;
        for (gm, m) in self.materials.iter_mut().zip(&scene.materials) {
            if !m.traits.has_time_fade {
                continue;
            }
            let (u, blended, invisible, casts) = material_state(m, &scene.textures, jd_ut, gm.variation);
            gpu.queue.write_buffer(&gm.uniform, 0, bytemuck::bytes_of(&u));
            changed |= (gm.blended, gm.invisible, gm.casts) != (blended, invisible, casts);
            (gm.blended, gm.invisible, gm.casts) = (blended, invisible, casts);
        }
        if changed {
            self.generation = next_generation();
        }
    }
}
