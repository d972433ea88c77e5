//! The reduced-resolution target of dynamic resolution ([`crate::viewer::dynres`]) and its
//! bilinear upscaling into the window's surface texture, before the panels are drawn over it.

use render::device::Gpu;

/// A texture of the surface's format the 3D view is drawn into at a reduced size.
pub struct LowRes {
    size: (u32, u32),
    view: wgpu::TextureView,
    blitter: wgpu::util::TextureBlitter,
    format: wgpu::TextureFormat,
}

impl LowRes {
    /// The target of `size` pixels and `format` in `slot`, made anew when either changed.
    pub fn target<'a>(
        slot: &'a mut Option<LowRes>,
        gpu: &Gpu,
        format: wgpu::TextureFormat,
        size: (u32, u32),
    ) -> &'a LowRes {
        let stale = slot.as_ref().is_some_and(|l| l.size != size || l.format != format);
        let old = if stale { slot.take() } else { None };
        slot.get_or_insert_with(|| {
            let blitter = match old {
                Some(l) if l.format == format => l.blitter,
                _ => wgpu::util::TextureBlitterBuilder::new(&gpu.device, format)
                    .sample_type(wgpu::FilterMode::Linear)
                    .build(),
            };
            let texture = gpu.texture_2d(
                "reduced view",
                size,
                1,
                format,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            );
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            LowRes { size, view, blitter, format }
        })
    }

    /// The view to draw the reduced 3D view into.
    pub fn view(&self) -> &wgpu::TextureView {
        &self.view
    }

    /// Records the upscaling of the reduced view into `target` (the whole surface texture).
    pub fn upscale(&self, gpu: &Gpu, encoder: &mut wgpu::CommandEncoder, target: &wgpu::TextureView) {
        self.blitter.copy(&gpu.device, encoder, &self.view, target);
    }
}
