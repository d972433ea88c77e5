//! The AOV pass of a frame (CONVENTIONS.md AOVs, decoded by [`crate::aov::Aovs`]): the first
//! surface of each pixel (blended ones too, with their opacity) into the float targets of [`AOV_FORMATS`], single-sampled,
//! with its own depth buffer; sky pixels keep the cleared zeros.

use super::draw_list::DrawList;
use super::Renderer;
use crate::device::Gpu;
use crate::main_pass::{AOV_FORMATS, DEPTH};
use crate::readback::{self, Pending};

impl Renderer {
    /// Records the AOV pass of a `(tw, th)` pixel frame into `enc` with the frame's bind group
    /// 0 `frame_bg`, and the copies of its two targets for reading back. Blended groups (glass,
    /// fading objects) are drawn as surfaces like the opaque ones.
    pub(super) fn draw_aovs(
        &self,
        gpu: &Gpu,
        enc: &mut wgpu::CommandEncoder,
        list: &DrawList<'_>,
        frame_bg: &wgpu::BindGroup,
        (tw, th): (u32, u32),
    ) -> [Pending; 2] {
        let (gs, scene) = (list.gs, list.scene);
        let target = |format, usage| gpu.texture_2d("frame target", (tw, th), 1, format, usage);
        let textures: Vec<wgpu::Texture> = AOV_FORMATS
            .iter()
            .map(|&f| target(f, wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC))
            .collect();
        let views: Vec<wgpu::TextureView> = textures.iter().map(|t| t.create_view(&Default::default())).collect();
        let aov_depth = target(DEPTH, wgpu::TextureUsages::RENDER_ATTACHMENT);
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
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(0.0), store: wgpu::StoreOp::Discard }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, frame_bg, &[]);
            let mut bound = None;
            // The first surface, opaque or blended (glass, a fading object: its own position,
            // normal and shadow, its opacity in the albedo's alpha), by the depth test.
            for d in list.opaque.iter().chain(list.blended.iter().map(|(d, _)| d)) {
                let g = &scene.mesh.groups[d.group];
                let m = &gs.materials[g.material];
                pass.set_pipeline(&self.main.aov[m.two_sided as usize]);
                pass.set_bind_group(1, &m.bind_group, &[]);
                gs.mesh.draw_cluster(&mut pass, d.cluster, d.level, &mut bound, true);
            }
        }
        std::array::from_fn::<_, 2, _>(|k| readback::copy(gpu, &mut *enc, &textures[k], 0, (tw, th), 16))
    }
}
