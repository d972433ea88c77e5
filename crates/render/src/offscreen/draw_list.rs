//! What the passes of one frame draw: the clusters in view ([`crate::lod`]) at the level of
//! detail their distance allows, opaque ones by material, blended ones far to near by the
//! distance of their bounding-box centres (the painter's order for transparency), after frustum
//! culling per group and then per cluster; and the level of every cluster, in view or not, for
//! the shadow casters: the shadow maps draw the surface the camera sees (one cut of the
//! clusters for the view and its shadows, as Nanite does), so a coarse level never lies below a
//! finer caster of itself and shadows itself (acne).

use super::{FrameSettings, FrameStats};
use crate::culling::{frustum_planes, outside};
use crate::gpu_scene::GpuScene;
use crate::lod::{choose_level, LOD_ERROR_PIXELS};
use glam::Mat4;
use scene::Scene;

/// One cluster to draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct ClusterDraw {
    /// Its material group.
    pub group: usize,
    /// The cluster (`gs.mesh.clusters`).
    pub cluster: usize,
    /// Its level of detail (0 = full).
    pub level: usize,
}

/// The clusters of one frame in drawing order, with the scene they index.
pub(super) struct DrawList<'a> {
    /// The uploaded scene.
    pub gs: &'a GpuScene,
    /// The scene (its groups' bounds and triangle counts).
    pub scene: &'a Scene,
    /// Visible opaque clusters, sorted by material.
    pub opaque: Vec<ClusterDraw>,
    /// Visible blended clusters with their squared distance from the eye (m²), far to near.
    pub blended: Vec<(ClusterDraw, f32)>,
    /// Per cluster of `gs.mesh.clusters`, the level this frame draws it at (0 without levels
    /// of detail): the shadow pass draws its casters at these levels.
    pub levels: Vec<usize>,
}

impl<'a> DrawList<'a> {
    /// The clusters of `scene` that frame `s` sees through `vp` (world → clip), at the coarsest
    /// level whose error stays within [`LOD_ERROR_PIXELS`] of the frame's pixels with `lod`
    /// (else level 0), that level chosen for every cluster (`levels`); groups drawn and culled
    /// (all of their clusters) are counted in `stats`.
    /// Invisible materials and empty groups are left out.
    pub(super) fn new(
        gs: &'a GpuScene,
        scene: &'a Scene,
        s: &FrameSettings,
        vp: &Mat4,
        lod: bool,
        stats: &mut FrameStats,
    ) -> DrawList<'a> {
        let e = s.camera.eye.as_vec3();
        // Radians a pixel across the width (the field of view is across the width).
        let pixel_angle = (s.camera.fov_deg.to_radians() / s.width.max(1) as f64) as f32;
        let planes = frustum_planes(vp);
        let mut opaque = Vec::new();
        let mut blended = Vec::new();
        let mesh = &gs.mesh;
        let levels: Vec<usize> = mesh
            .clusters
            .iter()
            .map(|c| if lod { choose_level(&c.levels, &c.bounds, e, pixel_angle, LOD_ERROR_PIXELS) } else { 0 })
            .collect();
        for (gi, g) in scene.mesh.groups.iter().enumerate() {
            let Some(m) = gs.materials.get(g.material) else { continue };
            if m.invisible || g.triangles == 0 {
                continue;
            }
            if s.culling && !g.bounds.is_empty() && outside(&planes, g.bounds.min, g.bounds.max) {
                stats.groups_culled += 1;
                continue;
            }
            let mut any = false;
            for ci in mesh.group_clusters.get(gi).cloned().unwrap_or(0..0) {
                let Some(c) = mesh.clusters.get(ci) else { continue };
                if s.culling && !c.bounds.is_empty() && outside(&planes, c.bounds.min, c.bounds.max) {
                    continue;
                }
                let level = levels.get(ci).copied().unwrap_or(0);
                let d = ClusterDraw { group: gi, cluster: ci, level };
                any = true;
                if m.blended {
                    let b = &c.bounds;
                    let centre = if b.is_empty() { g.bounds.center() } else { b.center() };
                    blended.push((d, (glam::Vec3::from_array(centre) - e).length_squared()));
                } else {
                    opaque.push(d);
                }
            }
            if any {
                stats.groups_drawn += 1;
            } else {
                stats.groups_culled += 1;
            }
        }
        opaque.sort_by_key(|d| scene.mesh.groups[d.group].material);
        blended.sort_by(|a, b| b.1.total_cmp(&a.1));
        DrawList { gs, scene, opaque, blended, levels }
    }
}
