//! The shadow pass: a depth-texture array with one layer per split, drawn from the light with
//! the casters of each split (groups outside the split's light volume are culled), alpha-tested
//! materials with their holes, transparent ones when d · fade ≥ 0.2 as in Stellarium.

use super::ShadowPlan;
use crate::culling::{frustum_planes, outside};
use crate::device::Gpu;
use crate::gpu_scene::GpuScene;
use scene::Scene;

/// Depth format of the shadow maps (0 at the light's near plane).
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The shadow map textures of one size and number of splits.
pub struct ShadowMaps {
    /// Side in texels.
    pub size: u32,
    /// Layers (splits).
    pub layers: u32,
    /// The texture array.
    pub texture: wgpu::Texture,
    /// All layers, for sampling.
    pub array_view: wgpu::TextureView,
    layer_views: Vec<wgpu::TextureView>,
    caster_buffers: Vec<wgpu::Buffer>,
    caster_groups: Vec<wgpu::BindGroup>,
}

/// What the shadow pass drew.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ShadowStats {
    /// Splits drawn.
    pub splits: usize,
    /// Caster groups drawn, over all splits.
    pub casters_drawn: usize,
    /// Caster groups culled, over all splits.
    pub casters_culled: usize,
    /// Triangles drawn, over all splits.
    pub triangles: u64,
}

/// Pipelines of the shadow pass.
pub struct ShadowPass {
    caster_layout: wgpu::BindGroupLayout,
    opaque: wgpu::RenderPipeline,
    alpha: wgpu::RenderPipeline,
}

/// Which casters [`ShadowPass::draw`] draws, and how finely.
#[derive(Debug, Clone, Copy)]
pub struct Casters<'a> {
    /// Only the casters inside each split's light volume (else all of them).
    pub culling: bool,
    /// Cluster `ci` at level of detail `levels[ci]` (level 0 past its end): the camera's
    /// choice, so that the receivers are the casters' own surface.
    pub levels: &'a [usize],
}

impl ShadowPass {
    /// Builds the pipelines; `material_layout` is the scene's group-1 layout.
    pub fn new(gpu: &Gpu, material_layout: &wgpu::BindGroupLayout) -> ShadowPass {
        let d = &gpu.device;
        let src = format!("{}\n{}", include_str!("../shaders/material.wgsl"), include_str!("../shaders/caster.wgsl"));
        let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("caster"),
            source: wgpu::ShaderSource::Wgsl(src.into()),
        });
        let caster_layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("caster"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let layout = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("caster"),
            bind_group_layouts: &[Some(&caster_layout), Some(material_layout)],
            immediate_size: 0,
        });
        let attrs = wgpu::vertex_attr_array![0 => Float32x3, 2 => Float32x2];
        let attrs = [attrs[0], wgpu::VertexAttribute { offset: 24, ..attrs[1] }];
        let make = |alpha: bool| {
            d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(if alpha { "caster alpha" } else { "caster" }),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_caster"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: 32,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &attrs,
                    })],
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    // Both faces cast: a wall modelled as a single plane still blocks the light.
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: SHADOW_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: Default::default(),
                    // Slope-scaled bias against acne on surfaces at grazing light (§3.2.2.1);
                    // the receiver adds a normal offset and a constant bias of one texel.
                    bias: wgpu::DepthBiasState { constant: 0, slope_scale: 1.5, clamp: 0.0 },
                }),
                multisample: Default::default(),
                fragment: alpha.then(|| wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_caster_alpha"),
                    compilation_options: Default::default(),
                    targets: &[],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        ShadowPass { opaque: make(false), alpha: make(true), caster_layout }
    }

    /// Textures for `layers` maps of `size`² texels (at least two layers: GL makes a texture of
    /// one layer a plain 2D texture, which cannot be sampled as an array).
    pub fn maps(&self, gpu: &Gpu, size: u32, layers: u32) -> ShadowMaps {
        let d = &gpu.device;
        let (size, layers) = (size.max(1), layers.max(2));
        let texture = d.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow maps"),
            size: wgpu::Extent3d { width: size, height: size, depth_or_array_layers: layers },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SHADOW_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let array_view = texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let layer_views = (0..layers)
            .map(|l| {
                texture.create_view(&wgpu::TextureViewDescriptor {
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: l,
                    array_layer_count: Some(1),
                    ..Default::default()
                })
            })
            .collect();
        let caster_buffers: Vec<wgpu::Buffer> = (0..layers)
            .map(|_| {
                d.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("caster"),
                    size: 64,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            })
            .collect();
        let caster_groups = caster_buffers
            .iter()
            .map(|b| {
                d.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("caster"),
                    layout: &self.caster_layout,
                    entries: &[wgpu::BindGroupEntry { binding: 0, resource: b.as_entire_binding() }],
                })
            })
            .collect();
        ShadowMaps { size, layers, texture, array_view, layer_views, caster_buffers, caster_groups }
    }

    /// Writes the light matrices of `plan` for [`ShadowPass::draw`].
    pub fn prepare(&self, gpu: &Gpu, maps: &ShadowMaps, plan: &ShadowPlan) {
        for (k, split) in plan.splits.iter().enumerate().take(maps.layers as usize) {
            if let Some(crop) = split.crop {
                let m = crop.matrix.as_mat4().to_cols_array();
                gpu.queue.write_buffer(&maps.caster_buffers[k], 0, bytemuck::cast_slice(&m));
            }
        }
    }

    /// Records the shadow maps of `plan` (after [`ShadowPass::prepare`]) into `enc`: each split
    /// cleared to the far plane and drawn with the `casters` inside its light volume.
    pub fn draw(
        &self,
        enc: &mut wgpu::CommandEncoder,
        maps: &ShadowMaps,
        gs: &GpuScene,
        scene: &Scene,
        plan: &ShadowPlan,
        casters: Casters<'_>,
    ) -> ShadowStats {
        let Casters { culling, levels } = casters;
        let mut stats = ShadowStats::default();
        for (k, split) in plan.splits.iter().enumerate().take(maps.layers as usize) {
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &maps.layer_views[k],
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            let Some(crop) = split.crop else { continue };
            stats.splits += 1;
            let planes = frustum_planes(&crop.matrix.as_mat4());
            pass.set_bind_group(0, &maps.caster_groups[k], &[]);
            let mut bound = None;
            let mut current: Option<bool> = None;
            for (gi, g) in scene.mesh.groups.iter().enumerate() {
                let Some(mat) = gs.materials.get(g.material) else { continue };
                if !mat.casts || g.triangles == 0 {
                    continue;
                }
                if culling && !g.bounds.is_empty() && outside(&planes, g.bounds.min, g.bounds.max) {
                    stats.casters_culled += 1;
                    continue;
                }
                if current != Some(mat.alpha_tested) {
                    pass.set_pipeline(if mat.alpha_tested { &self.alpha } else { &self.opaque });
                    current = Some(mat.alpha_tested);
                }
                pass.set_bind_group(1, &mat.bind_group, &[]);
                // Per cluster culled, at the camera's level of detail: a coarser receiver under a
                // finer caster of the same surface would shadow itself.
                let planes = culling.then_some(&planes);
                let drawn = gs.mesh.draw_group_culled(&mut pass, gi, &mut bound, false, planes, levels);
                stats.casters_drawn += 1;
                stats.triangles += drawn.triangles;
            }
        }
        stats
    }
}
