// Reading the cascaded shadow map in the main pass (thesis §3.2.3–3.2.4): the split chosen by
// view distance with a blend band between splits, normal-offset and depth bias from each
// split's texel size, and the filters: nearest texel, hardware 2×2 PCF, Poisson-disk PCF with 16
// or 64 taps rotated per pixel, and PCSS whose penumbra is the light's true angular size.

struct Shadow {
    light_vp: array<mat4x4<f32>, 4>, // world → shadow clip per split
    split_far: vec4<f32>,            // view distance (m) where each split ends
    texel_m: vec4<f32>,              // world size of one texel per split (m)
    depth_m: vec4<f32>,              // metres of light depth per unit of map depth per split
    params: vec4<f32>,               // x: splits (0 = no shadows), y: filter, z: tan(light radius), w: map size
    params2: vec4<f32>,              // x: colour splits (debug), y: blend band, z: fade out at the end, w: PCF radius (texels)
    view_dir: vec4<f32>,             // camera axis (world); w unused
    eye: vec4<f32>,                  // camera position (world)
    to_light: vec4<f32>,             // unit vector toward the light (world)
    bias: vec4<f32>,                 // x: normal offset, y: depth bias (both in texels of the split)
    light_right: vec4<f32>,          // the light basis (world): map x
    light_up: vec4<f32>,             // map y (up in the map, down in its texture coordinates)
};

// The receiver's plane in the map: its depth change per unit of map uv (receiver-plane depth
// bias, Isidoro 2006, "Shadow mapping: GPU-based tips and techniques"), so that filter taps
// away from the pixel compare against the surface's own depth there, not the pixel's: a sloped
// receiver does not shadow itself across a wide PCF or PCSS disc.
var<private> receiver_slope: vec2<f32>;
// The depth a tap may lie below the receiver's plane and still count as the receiver: the
// plane's depth change over the texels a comparison reads (the map holds each texel's depth at
// its centre, and the 2×2 comparison reads texels up to one texel away in x and y), so a plane
// never shadows itself however steep it is in the map (a low Sun on open ground).
var<private> receiver_tolerance: f32;

@group(0) @binding(1) var<uniform> shadow: Shadow;
@group(0) @binding(2) var shadow_map: texture_depth_2d_array;
@group(0) @binding(3) var shadow_cmp: sampler_comparison;
// The same maps read as plain floats (texel fetches for the blocker search and the hard filter;
// GLSL cannot fetch from a depth texture).
@group(0) @binding(4) var shadow_depths: texture_2d_array<f32>;

const FILTER_HARD: i32 = 0;
const FILTER_PCF: i32 = 1;
const FILTER_POISSON16: i32 = 2;
const FILTER_POISSON64: i32 = 3;
const FILTER_PCSS: i32 = 4;

// Area-uniform points in the unit disc with a minimum spacing (dart throwing, seeds 16 and 64).
var<private> POISSON16: array<vec2<f32>, 16> = array<vec2<f32>, 16>(
    vec2<f32>(-0.5968, 0.0736),
    vec2<f32>(-0.3506, -0.5353),
    vec2<f32>(-0.0323, 0.0953),
    vec2<f32>(0.3635, 0.4505),
    vec2<f32>(-0.3179, 0.8015),
    vec2<f32>(0.8550, -0.2414),
    vec2<f32>(0.3950, -0.3122),
    vec2<f32>(0.4893, -0.8570),
    vec2<f32>(-0.6570, 0.4772),
    vec2<f32>(0.7245, 0.6275),
    vec2<f32>(0.6049, 0.1496),
    vec2<f32>(0.2380, 0.8966),
    vec2<f32>(-0.1244, -0.8893),
    vec2<f32>(-0.8088, -0.2794),
    vec2<f32>(-0.9695, 0.1568),
    vec2<f32>(-0.0200, -0.3132)
);
var<private> POISSON64: array<vec2<f32>, 64> = array<vec2<f32>, 64>(
    vec2<f32>(-0.4717, -0.5037),
    vec2<f32>(0.5570, -0.3061),
    vec2<f32>(0.1294, -0.0101),
    vec2<f32>(0.2792, -0.7913),
    vec2<f32>(0.2696, 0.8546),
    vec2<f32>(-0.5183, -0.7421),
    vec2<f32>(0.2472, -0.2938),
    vec2<f32>(-0.1190, -0.6526),
    vec2<f32>(-0.1240, -0.2613),
    vec2<f32>(0.3114, 0.0920),
    vec2<f32>(-0.7000, 0.5289),
    vec2<f32>(-0.0221, -0.4618),
    vec2<f32>(-0.4683, 0.5747),
    vec2<f32>(0.3012, 0.6293),
    vec2<f32>(-0.2471, -0.4687),
    vec2<f32>(0.8951, 0.1680),
    vec2<f32>(-0.2938, 0.8486),
    vec2<f32>(0.7017, -0.6039),
    vec2<f32>(0.0604, 0.7520),
    vec2<f32>(0.5798, 0.7827),
    vec2<f32>(-0.3819, 0.3933),
    vec2<f32>(0.3808, 0.3912),
    vec2<f32>(0.1152, 0.2071),
    vec2<f32>(-0.5342, -0.2184),
    vec2<f32>(0.8975, -0.1663),
    vec2<f32>(-0.3442, -0.6457),
    vec2<f32>(-0.1311, -0.9820),
    vec2<f32>(-0.1560, 0.2916),
    vec2<f32>(0.5472, 0.5691),
    vec2<f32>(-0.3210, 0.1828),
    vec2<f32>(0.7452, -0.3518),
    vec2<f32>(-0.8530, 0.1608),
    vec2<f32>(0.6702, 0.1977),
    vec2<f32>(-0.8823, -0.0704),
    vec2<f32>(0.7783, 0.4646),
    vec2<f32>(-0.7210, -0.6131),
    vec2<f32>(0.3235, -0.5928),
    vec2<f32>(-0.0277, 0.4547),
    vec2<f32>(0.0173, -0.8094),
    vec2<f32>(0.5309, -0.0892),
    vec2<f32>(-0.6005, 0.7550),
    vec2<f32>(-0.1937, -0.0122),
    vec2<f32>(-0.6423, 0.2265),
    vec2<f32>(-0.9356, -0.3090),
    vec2<f32>(-0.4282, 0.0136),
    vec2<f32>(-0.6887, 0.0052),
    vec2<f32>(-0.3620, -0.9185),
    vec2<f32>(0.5642, -0.7852),
    vec2<f32>(0.4970, -0.4875),
    vec2<f32>(-0.8740, 0.4254),
    vec2<f32>(-0.2575, 0.6373),
    vec2<f32>(-0.7112, -0.4048),
    vec2<f32>(-0.3193, -0.1980),
    vec2<f32>(0.1871, -0.9647),
    vec2<f32>(-0.1113, 0.9316),
    vec2<f32>(0.7113, -0.0282),
    vec2<f32>(0.1973, 0.4529),
    vec2<f32>(0.1187, -0.6330),
    vec2<f32>(-0.7336, -0.2055),
    vec2<f32>(0.5772, 0.3696),
    vec2<f32>(0.7327, 0.6495),
    vec2<f32>(0.1101, 0.9779),
    vec2<f32>(0.4742, 0.2020),
    vec2<f32>(0.0611, -0.1948)
);

// Interleaved gradient noise (Jimenez 2014, "Next generation post processing in Call of Duty:
// Advanced Warfare"): a per-pixel rotation for the Poisson taps that hides their pattern.
fn pixel_rotation(frag: vec2<f32>) -> mat2x2<f32> {
    let a = 6.2831853 * fract(52.9829189 * fract(dot(frag, vec2<f32>(0.06711056, 0.00583715))));
    let c = cos(a);
    let s = sin(a);
    return mat2x2<f32>(c, s, -s, c);
}

// One comparison through the hardware's bilinear 2×2 PCF.
fn cmp(uv: vec2<f32>, layer: i32, z: f32) -> f32 {
    return textureSampleCompareLevel(shadow_map, shadow_cmp, uv, layer, z);
}

// A comparison for a tap offset by `o` (map uv) from the receiver's point at depth `z`: against
// the receiver's plane there, less its tolerance.
fn cmp_tap(uv: vec2<f32>, o: vec2<f32>, layer: i32, z: f32) -> f32 {
    return cmp(uv + o, layer, z + dot(receiver_slope, o) - receiver_tolerance);
}

// Poisson-disk PCF over a disc of radius r (in map uv) around uv.
fn poisson_pcf(uv: vec2<f32>, layer: i32, z: f32, r: f32, taps: i32, rot: mat2x2<f32>) -> f32 {
    var sum = 0.0;
    if (taps == 16) {
        for (var k = 0; k < 16; k++) {
            sum += cmp_tap(uv, rot * POISSON16[k] * r, layer, z);
        }
        return sum / 16.0;
    }
    for (var k = 0; k < 64; k++) {
        sum += cmp_tap(uv, rot * POISSON64[k] * r, layer, z);
    }
    return sum / 64.0;
}

// Percentage-closer soft shadows (Fernando 2005) for a disc-shaped light: the mean depth of the
// blockers in a search disc, then a PCF disc of radius Δ·tan(r) where Δ is the distance from the
// blockers to the receiver along the light. For an orthographic light this disc is exactly the
// part of the map that hides some of the light's disc from the receiver, so the filtered value
// is the visible fraction of the disc (for blockers at one depth).
fn pcss(uv: vec2<f32>, layer: i32, z: f32, rot: mat2x2<f32>) -> f32 {
    let size = shadow.params.w;
    let tan_r = shadow.params.z;
    let texel = shadow.texel_m[layer];
    let depth_m = shadow.depth_m[layer];
    // Search disc: the penumbra a blocker at the light's near plane would make (the near plane
    // is the scene box's side toward the light, so this is bounded by the scene's height).
    let search_m = z * depth_m * tan_r;
    let search = max(search_m / texel, 1.0) / size;
    var blockers = 0.0;
    var depth_sum = 0.0;
    for (var k = 0; k < 16; k++) {
        let o = rot * POISSON16[k] * search;
        let t = vec2<i32>(clamp((uv + o) * size, vec2<f32>(0.0), vec2<f32>(size - 1.0)));
        let d = textureLoad(shadow_depths, t, layer, 0).r;
        if (d < z + dot(receiver_slope, o) - receiver_tolerance) {
            blockers += 1.0;
            depth_sum += d;
        }
    }
    if (blockers == 0.0) {
        return 1.0;
    }
    let delta_m = (z - depth_sum / blockers) * depth_m;
    let radius_texels = clamp(delta_m * tan_r / texel, shadow.params2.w, 1024.0);
    return poisson_pcf(uv, layer, z, radius_texels / size, 64, rot);
}

// Visibility of the light in split `layer` for a surface point `world` with unit normal `n`
// facing the viewer; 1 = lit.
fn split_visibility(layer: i32, world: vec3<f32>, n: vec3<f32>, frag: vec2<f32>) -> f32 {
    let l = shadow.to_light.xyz;
    let texel = shadow.texel_m[layer];
    let ndl = clamp(dot(n, l), 0.0, 1.0);
    let sin_t = sqrt(1.0 - ndl * ndl);
    // Normal offset grows toward grazing light (Holbert 2011), plus a constant depth bias; both
    // in texels of the split, so they follow its resolution.
    let p = world + n * (shadow.bias.x * texel * sin_t);
    let c = shadow.light_vp[layer] * vec4<f32>(p, 1.0);
    let uv = vec2<f32>(0.5 + 0.5 * c.x, 0.5 - 0.5 * c.y);
    let z = c.z - shadow.bias.y * texel / shadow.depth_m[layer];
    if (any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || z > 1.0) {
        return 1.0;
    }
    let kind = i32(shadow.params.y);
    let size = shadow.params.w;
    let rot = pixel_rotation(frag);
    // The plane n·(Δx, Δy, Δz) = 0 in the light basis gives Δz = −(n_x Δx + n_y Δy) / n_z, with
    // n_z = −n·l; uv x runs with the map's x and uv y against its y. Kept finite at grazing light.
    let extent = size * texel / shadow.depth_m[layer];
    // Down to a light 1° over the plane (1/sin 1° = 57 texels of depth per texel).
    let nl = max(ndl, 0.0175);
    receiver_slope = vec2<f32>(dot(n, shadow.light_right.xyz), -dot(n, shadow.light_up.xyz)) / nl * extent;
    receiver_tolerance = (abs(receiver_slope.x) + abs(receiver_slope.y)) / size;
    if (kind == FILTER_HARD) {
        let t = vec2<i32>(clamp(uv * size, vec2<f32>(0.0), vec2<f32>(size - 1.0)));
        return select(0.0, 1.0, z <= textureLoad(shadow_depths, t, layer, 0).r);
    }
    if (kind == FILTER_PCF) {
        return cmp(uv, layer, z);
    }
    if (kind == FILTER_POISSON16) {
        return poisson_pcf(uv, layer, z, shadow.params2.w / size, 16, rot);
    }
    if (kind == FILTER_POISSON64) {
        return poisson_pcf(uv, layer, z, shadow.params2.w / size, 64, rot);
    }
    return pcss(uv, layer, z, rot);
}

// The split that covers view distance `vd` (metres); the number of splits beyond them all.
fn split_index(vd: f32) -> i32 {
    let splits = i32(shadow.params.x);
    var i = 0;
    loop {
        if (i >= splits || vd <= shadow.split_far[i]) {
            break;
        }
        i++;
    }
    return i;
}

// The visibility of the directional light at `world` (1 = lit), choosing the split by view
// distance and blending into the next split over the last part of each.
fn shadow_visibility(world: vec3<f32>, n: vec3<f32>, frag: vec2<f32>) -> f32 {
    let splits = i32(shadow.params.x);
    if (splits == 0) {
        return 1.0;
    }
    if (dot(n, shadow.to_light.xyz) <= 0.0) {
        return 0.0; // turned away from the light: in its own shadow
    }
    let vd = dot(world - shadow.eye.xyz, shadow.view_dir.xyz);
    let i = split_index(vd);
    if (i >= splits) {
        return 1.0; // beyond the shadow distance
    }
    var v = split_visibility(i, world, n, frag);
    let start = select(0.0, shadow.split_far[max(i - 1, 0)], i > 0);
    let band = shadow.params2.y * (shadow.split_far[i] - start);
    let t = (vd - (shadow.split_far[i] - band)) / max(band, 1e-6);
    if (t > 0.0) {
        if (i + 1 < splits) {
            v = mix(v, split_visibility(i + 1, world, n, frag), t);
        } else if (shadow.params2.z > 0.5) {
            v = mix(v, 1.0, t);
        }
    }
    return v;
}

// Debug tint of the split a fragment reads (red, green, blue, yellow).
fn split_tint(world: vec3<f32>) -> vec3<f32> {
    let i = split_index(dot(world - shadow.eye.xyz, shadow.view_dir.xyz));
    var tints = array<vec3<f32>, 5>(
        vec3<f32>(1.0, 0.35, 0.35),
        vec3<f32>(0.35, 1.0, 0.35),
        vec3<f32>(0.35, 0.35, 1.0),
        vec3<f32>(1.0, 1.0, 0.35),
        vec3<f32>(1.0, 1.0, 1.0),
    );
    return tints[min(i, 4)];
}
