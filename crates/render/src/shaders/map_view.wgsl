// Debug view of one shadow map: its depths as grey levels (white at the light's near plane),
// drawn by one full-screen triangle (after fullscreen.wgsl).

@group(0) @binding(0) var depths: texture_2d_array<f32>;

struct Layer {
    index: vec4<u32>,
};
@group(0) @binding(1) var<uniform> layer: Layer;

@fragment
fn fs_map(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    let d = textureLoad(depths, vec2<i32>(p.xy), i32(layer.index.x), 0).r;
    let g = 1.0 - clamp(d, 0.0, 1.0);
    return vec4<f32>(g, g, g, 1.0);
}
