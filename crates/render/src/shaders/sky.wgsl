// The sky pass: the atmosphere around the Sun and the Moon (two sky-view tables stacked in one
// texture, rows from the nadir), the Sun's limb-darkened disc, the Moon's disc with its phase,
// bright limb and earthshine (Lommel–Seeliger shading), and the stars and planets as points.
// Everything arrives in display units and leaves tone-mapped. Drawn at depth 0 (reversed Z:
// the far end), with the depth test GreaterEqual, so only where no geometry was drawn.
//
// Prefixed at build time with tonemap.wgsl.

struct SkyCamera {
    rot_vp: mat4x4<f32>,      // world direction → clip (the camera's rotation and projection)
    inv_rot_vp: mat4x4<f32>,  // its inverse
    viewport: vec4<f32>,      // x, y: target size in pixels; z: solid angle of a pixel, sr
};

struct SkyLights {
    sun_dir: vec4<f32>,       // xyz: toward the Sun's disc; w: its angular radius
    sun_radiance: vec4<f32>,  // rgb: centre radiance; w: the Sun's azimuth (table origin)
    sun_limb: vec4<f32>,      // rgb: limb-darkening u; w: the horizon's dip
    moon_dir: vec4<f32>,      // xyz: toward the Moon; w: its angular radius
    moon_radiance: vec4<f32>, // rgb: radiance of the surface at full phase; w: the Moon's azimuth
    moon_sun: vec4<f32>,      // xyz: from the Moon toward the Sun
    earthshine: vec4<f32>,    // rgb: the dark side's radiance
};

@group(0) @binding(0) var<uniform> cam: SkyCamera;
@group(0) @binding(1) var<uniform> lights: SkyLights;
@group(0) @binding(2) var table: texture_2d<f32>;
@group(0) @binding(3) var table_sampler: sampler;

const PI: f32 = 3.14159265;

struct BgOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) ndc: vec2<f32>,
};

@vertex
fn vs_sky(@builtin(vertex_index) i: u32) -> BgOut {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var o: BgOut;
    o.ndc = uv * 2.0 - 1.0;
    o.clip = vec4<f32>(o.ndc, 0.0, 1.0);
    return o;
}

// One of the two sky-view tables (0: the Sun's, 1: the Moon's) toward `dir`, whose light is at
// azimuth `light_az`: u = |Δazimuth|/π, v = ½ + ½ sign(h) √(|h|/(π/2)) (astro's sky_view_uv).
fn sky_table(which: f32, dir: vec3<f32>, light_az: f32) -> vec3<f32> {
    let dims = vec2<f32>(textureDimensions(table));
    let rows = dims.y * 0.5;
    let az = atan2(dir.x, dir.y);
    let da = az - light_az;
    let d = abs(atan2(sin(da), cos(da)));
    let h = asin(clamp(dir.z, -1.0, 1.0));
    let v = 0.5 + 0.5 * sign(h) * sqrt(min(abs(h) / (0.5 * PI), 1.0));
    let u = clamp(d / PI, 0.5 / dims.x, 1.0 - 0.5 / dims.x);
    let row = clamp(v * rows, 0.5, rows - 0.5) + which * rows;
    return textureSampleLevel(table, table_sampler, vec2<f32>(u, row / dims.y), 0.0).rgb;
}

@fragment
fn fs_sky(i: BgOut) -> @location(0) vec4<f32> {
    let p = cam.inv_rot_vp * vec4<f32>(i.ndc, 1.0, 1.0);
    let dir = normalize(p.xyz / p.w);
    var c = sky_table(0.0, dir, lights.sun_radiance.w) + sky_table(1.0, dir, lights.moon_radiance.w);
    if (dir.z > -sin(lights.sun_limb.w)) {
        // The Sun: I(μ) = I(1)(1 − u(1 − μ)), μ = √(1 − (θ/R)²).
        let rs = lights.sun_dir.w;
        let ts = length(dir - lights.sun_dir.xyz);
        if (rs > 0.0 && ts < rs) {
            let mu = sqrt(max(0.0, 1.0 - (ts / rs) * (ts / rs)));
            c += lights.sun_radiance.rgb * (vec3<f32>(1.0) - lights.sun_limb.rgb * (1.0 - mu));
        }
        // The Moon: a sphere seen from outside, its normal from the offset on the disc.
        let rm = lights.moon_dir.w;
        let m = lights.moon_dir.xyz;
        let off = dir - m * dot(dir, m);
        if (rm > 0.0 && length(off) < rm) {
            let q = off / rm;
            let z = sqrt(max(0.0, 1.0 - dot(q, q)));
            let n = q - m * z;
            let cos_i = dot(n, lights.moon_sun.xyz);
            var l = lights.earthshine.rgb;
            if (cos_i > 0.0) {
                l += lights.moon_radiance.rgb * (2.0 * cos_i / (cos_i + z));
            }
            c += l;
        }
    }
    return vec4<f32>(dither(tone_map(c), i.clip.xy), 1.0);
}

// Stars and planets: a quad of POINT_RADIUS pixels around each, a Gaussian of σ = SIGMA pixels
// whose sum over the pixels is the point's illuminance; a pixel's value is the illuminance
// falling on it over its solid angle. Added to the sky.
const POINT_RADIUS: f32 = 3.0;
const SIGMA: f32 = 0.75;

struct PointIn {
    @location(0) dir: vec3<f32>,
    @location(1) flux: vec3<f32>,
};

struct PointOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) offset: vec2<f32>,
    @location(1) flux: vec3<f32>,
};

@vertex
fn vs_point(@builtin(vertex_index) vi: u32, p: PointIn) -> PointOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let k = corners[vi % 6u];
    var o: PointOut;
    let clip = cam.rot_vp * vec4<f32>(p.dir, 0.0);
    if (clip.w <= 0.0) {
        // Behind the camera: outside the clip volume.
        o.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        o.offset = vec2<f32>(0.0);
        o.flux = vec3<f32>(0.0);
        return o;
    }
    let ndc = clip.xy / clip.w + k * POINT_RADIUS * 2.0 / cam.viewport.xy;
    o.clip = vec4<f32>(ndc, 0.0, 1.0);
    o.offset = k * POINT_RADIUS;
    o.flux = p.flux;
    return o;
}

@fragment
fn fs_point(i: PointOut) -> @location(0) vec4<f32> {
    let r2 = dot(i.offset, i.offset);
    let w = exp(-r2 / (2.0 * SIGMA * SIGMA)) / (2.0 * PI * SIGMA * SIGMA);
    return vec4<f32>(tone_map(i.flux * w / cam.viewport.z), 1.0);
}
