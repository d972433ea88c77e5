//! Full-screen passes: one triangle over a new target, a fragment shader per pixel, read back.
//! Used by the projections' remap and the shadow maps' debug view. The WGSL module is the
//! pass's own source after `shaders/fullscreen.wgsl` (the vertex stage `vs_full`).

use crate::device::Gpu;
use crate::readback;
use crate::RenderError;

/// A compiled full-screen pass: its pipeline and the layout of its bind group 0.
pub struct FullscreenPass {
    /// Layout of group 0.
    pub layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
}

impl FullscreenPass {
    /// Compiles `source` (WGSL, after the shared vertex stage) with the fragment entry point
    /// `fragment`, the group-0 `entries` (fragment stage) and a target of `format`.
    pub fn new(
        gpu: &Gpu,
        label: &str,
        source: &str,
        fragment: &str,
        entries: &[wgpu::BindingType],
        format: wgpu::TextureFormat,
    ) -> FullscreenPass {
        let d = &gpu.device;
        let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(format!("{}\n{source}", include_str!("shaders/fullscreen.wgsl")).into()),
        });
        let entries: Vec<wgpu::BindGroupLayoutEntry> = entries
            .iter()
            .enumerate()
            .map(|(k, ty)| wgpu::BindGroupLayoutEntry {
                binding: k as u32,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: *ty,
                count: None,
            })
            .collect();
        let layout =
            d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries: &entries });
        let pipeline = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(&d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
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
                entry_point: Some(fragment),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })],
            }),
            multiview_mask: None,
            cache: None,
        });
        FullscreenPass { layout, pipeline }
    }

    /// Draws the pass with `bind_group` into a new `w`×`h` target of `format` (the pass's) and
    /// reads its bytes back (4 a pixel, rows top to bottom).
    pub fn draw(
        &self,
        gpu: &Gpu,
        bind_group: &wgpu::BindGroup,
        format: wgpu::TextureFormat,
        (w, h): (u32, u32),
    ) -> Result<Vec<u8>, RenderError> {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        let target = gpu.texture_2d("full-screen pass", (w, h), 1, format, usage);
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        self.record(&mut enc, bind_group, &target.create_view(&Default::default()));
        let copy = readback::copy(gpu, &mut enc, &target, 0, (w, h), format.block_copy_size(None).unwrap_or(4));
        gpu.queue.submit([enc.finish()]);
        copy.read(gpu)
    }

    /// Draws the pass with `bind_group` into `view` (a texture of the pass's format, e.g. a
    /// window's surface) and submits.
    pub fn draw_into(&self, gpu: &Gpu, bind_group: &wgpu::BindGroup, view: &wgpu::TextureView) {
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        self.record(&mut enc, bind_group, view);
        gpu.queue.submit([enc.finish()]);
    }

    fn record(&self, enc: &mut wgpu::CommandEncoder, bind_group: &wgpu::BindGroup, view: &wgpu::TextureView) {
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("full-screen pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::BLACK), store: wgpu::StoreOp::Store },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}

/// A uniform-buffer binding type.
pub const UNIFORM: wgpu::BindingType = wgpu::BindingType::Buffer {
    ty: wgpu::BufferBindingType::Uniform,
    has_dynamic_offset: false,
    min_binding_size: None,
};
