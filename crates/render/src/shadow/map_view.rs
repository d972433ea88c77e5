//! The debug view of the shadow maps: each split's depths drawn as grey levels through a small
//! pass (GL cannot copy depth textures to buffers) and read back, contrast-stretched.

use super::pass::ShadowMaps;
use crate::device::Gpu;
use crate::fullscreen::{FullscreenPass, UNIFORM};
use crate::offscreen::Image;
use crate::RenderError;
use wgpu::util::DeviceExt;

/// The shadow maps of the last frame as grey images (white at the light's near plane, black
/// at its far plane), one per split: the debug view of the maps.
pub fn read_shadow_maps(gpu: &Gpu, m: &ShadowMaps) -> Result<Vec<Image>, RenderError> {
    let d = &gpu.device;
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let depths = wgpu::BindingType::Texture {
        sample_type: wgpu::TextureSampleType::Float { filterable: false },
        view_dimension: wgpu::TextureViewDimension::D2Array,
        multisampled: false,
    };
    let pass = FullscreenPass::new(
        gpu,
        "map view",
        include_str!("../shaders/map_view.wgsl"),
        "fs_map",
        &[depths, UNIFORM],
        format,
    );
    (0..m.layers)
        .map(|l| {
            let ubuf = d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("layer"),
                contents: bytemuck::cast_slice(&[l, 0, 0, 0]),
                usage: wgpu::BufferUsages::UNIFORM,
            });
            let bg = d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("map view"),
                layout: &pass.layout,
                entries: &[
                    wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&m.array_view) },
                    wgpu::BindGroupEntry { binding: 1, resource: ubuf.as_entire_binding() },
                ],
            });
            let mut rgba = pass.draw(gpu, &bg, format, (m.size, m.size))?;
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
