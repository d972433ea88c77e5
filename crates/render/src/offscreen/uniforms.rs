//! The uniforms of a frame as the shaders read them (`Frame` in main.wgsl, `Shadow` in
//! shadow_sample.wgsl), and the bind group of the main and AOV passes that holds them with the
//! shadow maps.

use super::FrameLight;
use super::FrameSettings;
use crate::camera::Camera;
use crate::device::Gpu;
use crate::main_pass::MainPipelines;
use crate::shadow::pass::ShadowMaps;
use crate::shadow::{ShadowPlan, ShadowSettings};
use glam::Mat4;
use wgpu::util::DeviceExt;

/// Matches `Frame` in main.wgsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(super) struct FrameUniform {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light_dir: [f32; 4],
    light: [f32; 4],
    ambient: [f32; 4],
    factors: [f32; 4],
    torch: [f32; 4],
    bounce: [f32; 4],
}

/// Matches `Shadow` in shadow_sample.wgsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(super) struct ShadowUniform {
    light_vp: [[[f32; 4]; 4]; 4],
    split_far: [f32; 4],
    texel_m: [f32; 4],
    depth_m: [f32; 4],
    params: [f32; 4],
    params2: [f32; 4],
    view_dir: [f32; 4],
    eye: [f32; 4],
    to_light: [f32; 4],
    bias: [f32; 4],
    light_right: [f32; 4],
    light_up: [f32; 4],
}

impl FrameUniform {
    /// The frame uniform of `s` seen through `vp` (world → clip, of the tile when tiled).
    pub(super) fn new(s: &FrameSettings, vp: Mat4) -> FrameUniform {
        let e = s.camera.eye.as_vec3();
        FrameUniform {
            view_proj: vp.to_cols_array_2d(),
            eye: [e.x, e.y, e.z, 1.0],
            light_dir: [s.light.direction[0], s.light.direction[1], s.light.direction[2], 0.0],
            light: [s.light.directional[0], s.light.directional[1], s.light.directional[2], 0.0],
            ambient: [s.light.ambient[0], s.light.ambient[1], s.light.ambient[2], 0.0],
            factors: [s.light.specular, s.light.emissive, s.normal_maps as u8 as f32, s.parallax_scale.max(0.0)],
            torch: [
                s.torch.filter(|t| t.range > 0.0).map_or(0.0, |t| t.brightness.max(0.0)),
                s.torch.filter(|t| t.range > 0.0).map_or(0.0, |t| 1.0 / (t.range * t.range)),
                s.tone_map as u8 as f32,
                s.night_vision.clamp(0.0, 1.0),
            ],
            bounce: match s.light.ground_albedo {
                Some(a) => [a[0].clamp(0.0, 1.0), a[1].clamp(0.0, 1.0), a[2].clamp(0.0, 1.0), 1.0],
                None => [0.0; 4],
            },
        }
    }
}

/// The bind group 0 of the main and AOV passes: the frame and shadow uniforms, the shadow
/// maps (compared and raw) and the compare sampler.
pub(super) fn frame_bind_group(
    gpu: &Gpu,
    main: &MainPipelines,
    u: &FrameUniform,
    su: &ShadowUniform,
    maps: &ShadowMaps,
    compare_sampler: &wgpu::Sampler,
) -> wgpu::BindGroup {
    let d = &gpu.device;
    let buffer = |label, contents: &[u8]| {
        d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage: wgpu::BufferUsages::UNIFORM,
        })
    };
    let (ubuf, sbuf) = (buffer("frame", bytemuck::bytes_of(u)), buffer("shadow", bytemuck::bytes_of(su)));
    d.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("frame"),
        layout: &main.frame_layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: ubuf.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: sbuf.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&maps.array_view) },
            wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::Sampler(compare_sampler) },
            wgpu::BindGroupEntry { binding: 4, resource: wgpu::BindingResource::TextureView(&maps.array_view) },
        ],
    })
}

/// The shadow uniform of a frame (all zero splits when there are no shadows).
pub(super) fn shadow_uniform(
    cam: &Camera,
    plan: Option<&ShadowPlan>,
    s: &ShadowSettings,
    light: &FrameLight,
    size: u32,
) -> ShadowUniform {
    let dir = cam.direction().as_vec3();
    let e = cam.eye.as_vec3();
    let mut u = ShadowUniform {
        light_vp: [[[0.0; 4]; 4]; 4],
        split_far: [0.0; 4],
        texel_m: [1.0; 4],
        depth_m: [1.0; 4],
        params: [0.0, 0.0, 0.0, size as f32],
        params2: [s.show_splits as u8 as f32, s.blend_band, 0.0, s.pcf_radius],
        view_dir: [dir.x, dir.y, dir.z, 0.0],
        eye: [e.x, e.y, e.z, 1.0],
        to_light: [light.direction[0], light.direction[1], light.direction[2], 0.0],
        bias: [s.normal_offset, s.depth_bias, 0.0, 0.0],
        light_right: [0.0; 4],
        light_up: [0.0; 4],
    };
    let Some(p) = plan else { return u };
    let (r, up) = (p.basis.right.as_vec3(), p.basis.up.as_vec3());
    u.light_right = [r.x, r.y, r.z, 0.0];
    u.light_up = [up.x, up.y, up.z, 0.0];
    for (k, sp) in p.splits.iter().enumerate().take(4) {
        u.split_far[k] = sp.far.min(f32::MAX as f64) as f32;
        if let Some(c) = sp.crop {
            u.light_vp[k] = c.matrix.as_mat4().to_cols_array_2d();
            u.texel_m[k] = c.texel_m as f32;
            u.depth_m[k] = c.depth_range_m as f32;
        } else {
            // No receiver in this split: a matrix that sends everything outside the map (lit).
            u.light_vp[k] = Mat4::from_translation(glam::Vec3::new(10.0, 10.0, 0.0)).to_cols_array_2d();
        }
    }
    u.params[0] = p.splits.len().min(4) as f32;
    u.params[1] = s.filter.shader_id();
    u.params[2] = light.angular_radius.tan();
    u.params2[2] = p.fade_at_end as u8 as f32;
    u
}
