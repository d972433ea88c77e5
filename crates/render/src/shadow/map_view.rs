//! The debug view of the shadow maps: each split's depths drawn as grey levels through a small
//! pass (GL cannot copy depth textures to buffers) and read back, contrast-stretched.

use super::pass::ShadowMaps;
use crate::device::Gpu;
use crate::offscreen::Image;
use crate::readback;
use crate::RenderError;
use wgpu::util::DeviceExt;

/// The shadow maps of the last frame as grey images (white at the light's near plane, black
/// at its far plane), one per split: the debug view of the maps. Drawn through a small pass,
/// since GL cannot copy depth textures to buffers.
pub fn read_shadow_maps(gpu: &Gpu, m: &ShadowMaps) -> Result<Vec<Image>, RenderError> {
    let d = &gpu.device;
    let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("map view"),
        source: wgpu::ShaderSource::Wgsl(include_str!("../shaders/map_view.wgsl").into()),
    });
    let layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("map view"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2Array,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            },
        ],
    });
    let pipeline = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("map view"),
        layout: Some(&d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("map view"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        })),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_full"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_map"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: wgpu::TextureFormat::Rgba8Unorm,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    let mut enc = d.create_command_encoder(&Default::default());
    let mut copies = Vec::new();
    let mut keep = Vec::new();
    for l in 0..m.layers {
        let target = d.create_texture(&wgpu::TextureDescriptor {
            label: Some("map view"),
            size: wgpu::Extent3d { width: m.size, height: m.size, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let ubuf = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("layer"),
            contents: bytemuck::cast_slice(&[l, 0, 0, 0]),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bg = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("map view"),
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&m.array_view) },
                wgpu::BindGroupEntry { binding: 1, resource: ubuf.as_entire_binding() },
            ],
        });
        {
            let view = target.create_view(&Default::default());
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("map view"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bg, &[]);
            pass.draw(0..3, 0..1);
        }
        copies.push(readback::copy(gpu, &mut enc, &target, 0, (m.size, m.size), 4));
        keep.push(target);
    }
    gpu.queue.submit([enc.finish()]);
    copies
        .into_iter()
        .map(|c| {
            let mut rgba = c.read(gpu)?;
            // Stretch the grey levels of the casters (the far plane stays black) for contrast.
            let (lo, hi) =
                rgba.chunks(4).filter(|p| p[0] > 0).fold((255u8, 0u8), |(lo, hi), p| (lo.min(p[0]), hi.max(p[0])));
            if hi > lo {
                for p in rgba.chunks_mut(4).filter(|p| p[0] > 0) {
                    let v = (40 + (p[0] - lo) as u32 * 215 / (hi - lo) as u32) as u8;
                    p[..3].fill(v);
                }
            }
            Ok(Image { width: m.size, height: m.size, rgba })
        })
        .collect()
}
