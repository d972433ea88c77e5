//! The shadow pass of a frame (thesis §3.2): the plan of the directional light's cascades for
//! the camera, the maps sized for it, and their drawing by [`crate::shadow::pass::ShadowPass`]
//! (or their reuse when the plan, the scene's generation and the culling are unchanged).

use super::draw_list::DrawList;
use super::{FrameSettings, FrameStats, Renderer};
use crate::device::Gpu;
use crate::shadow::pass::Casters;
use crate::shadow::{self, ShadowPlan, ShadowSettings};
use crate::RenderError;
use glam::DVec3;
use scene::Scene;

impl Renderer {
    /// The shadow plan of frame `s` (`None` when the light is dark or shadows are off), the
    /// shadow settings with the map size capped by the device, and the side of the maps made
    /// for it (1 texel without a plan); the maps are remade when their size or layers change.
    pub(super) fn plan_shadows(
        &mut self,
        gpu: &Gpu,
        scene: &Scene,
        s: &FrameSettings,
        aspect: f64,
    ) -> (Option<ShadowPlan>, ShadowSettings, u32) {
        let to_light = DVec3::from_array(s.light.direction.map(f64::from));
        let mut shadows = s.shadows;
        shadows.map_size = shadows.map_size.clamp(16, gpu.device.limits().max_texture_dimension_2d);
        let lit = s.light.directional.iter().any(|c| *c > 0.0);
        let plan = if lit { shadow::plan(&s.camera, aspect, &scene.mesh.bounds, to_light, &shadows) } else { None };
        let layers = plan.as_ref().map_or(2, |p| p.splits.len().max(2) as u32);
        let size = if plan.is_some() { shadows.map_size } else { 1 };
        if self.maps.as_ref().is_none_or(|m| m.size != size || m.layers != layers) {
            self.maps = Some(self.shadow_pass.maps(gpu, size, layers));
            self.drawn_maps = None;
        }
        (plan, shadows, size)
    }

    /// Records the drawing of `plan`'s maps into `enc` with the casters at the levels of detail
    /// of `list`, or reuses those drawn last for the same plan, scene generation, `culling` and
    /// levels; the pass's statistics go to `stats`.
    pub(super) fn draw_shadows(
        &mut self,
        gpu: &Gpu,
        enc: &mut wgpu::CommandEncoder,
        list: &DrawList<'_>,
        plan: &ShadowPlan,
        culling: bool,
        stats: &mut FrameStats,
    ) -> Result<(), RenderError> {
        let (gs, scene) = (list.gs, list.scene);
        let Some(maps) = self.maps.as_ref() else { return Err(RenderError::Device("no shadow maps".into())) };
        match &self.drawn_maps {
            Some((q, generation, c, levels, st))
                if q == plan && *generation == gs.generation && *c == culling && *levels == list.levels =>
            {
                stats.shadow = *st;
                stats.shadow_maps_reused = 1;
            }
            _ => {
                self.shadow_pass.prepare(gpu, maps, plan);
                let casters = Casters { culling, levels: &list.levels };
                stats.shadow = self.shadow_pass.draw(enc, maps, gs, scene, plan, casters);
                self.drawn_maps = Some((plan.clone(), gs.generation, culling, list.levels.clone(), stats.shadow));
            }
        }
        Ok(())
    }
}
