// The shadow pass: depth of the casters seen from the light, one split at a time. Alpha-tested
// materials cast with their holes (thesis §3.2; Stellarium's Scenery3d does the same).

struct Caster {
    light_vp: mat4x4<f32>,   // world → shadow clip of this split
};

@group(0) @binding(0) var<uniform> caster: Caster;

struct CasterIn {
    @location(0) position: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

struct CasterOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_caster(v: CasterIn) -> CasterOut {
    var o: CasterOut;
    o.clip = caster.light_vp * vec4<f32>(v.position, 1.0);
    o.uv = image_uv(v.uv);
    return o;
}

@fragment
fn fs_caster_alpha(i: CasterOut) {
    // textureSampleLevel: derivatives are not needed for a hole test, and it may run in
    // non-uniform control flow.
    var a = mat.kd.w;
    if (mat.flags.x > 0.5) {
        a = a * textureSampleLevel(tex_kd, samp, i.uv, 0.0).a;
    }
    if (a < mat.flags.w) {
        discard;
    }
}
