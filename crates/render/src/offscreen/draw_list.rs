//! What the passes of one frame draw: the material groups in view, opaque ones by material,
//! blended ones far to near by the distance of their bounding-box centres (the painter's
//! order for transparency), after frustum culling per group.

use super::{FrameSettings, FrameStats};
use crate::culling::{frustum_planes, outside};
use crate::gpu_scene::GpuScene;
use glam::Mat4;
use scene::Scene;

/// The groups of one frame in drawing order, with the scene they index.
pub(super) struct DrawList<'a> {
    /// The uploaded scene.
    pub gs: &'a GpuScene,
    /// The scene (its groups' bounds and triangle counts).
    pub scene: &'a Scene,
    /// Visible opaque groups, sorted by material.
    pub opaque: Vec<usize>,
    /// Visible blended groups with their squared distance from the eye (m²), far to near.
    pub blended: Vec<(usize, f32)>,
}

impl<'a> DrawList<'a> {
    /// The groups of `scene` that frame `s` sees through `vp` (world → clip); the culled ones
    /// are counted in `stats`. Invisible materials and empty groups are left out.
    pub(super) fn new(
        gs: &'a GpuScene,
        scene: &'a Scene,
        s: &FrameSettings,
        vp: &Mat4,
        stats: &mut FrameStats,
    ) -> DrawList<'a> {
        let e = s.camera.eye.as_vec3();
        let planes = frustum_planes(vp);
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
        DrawList { gs, scene, opaque, blended }
    }
}
