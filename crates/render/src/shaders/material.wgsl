// One material of the scene (bind group 1 of the main and shadow passes), as Stellarium's
// Scenery3d interprets an MTL material.

struct Material {
    ka: vec4<f32>,           // w: > 0: the diffuse map is sampled untiled
    kd: vec4<f32>,           // w: opacity d (× fade)
    ks: vec4<f32>,           // w: Blinn–Phong exponent Ns
    ke: vec4<f32>,
    flags: vec4<f32>,        // x: has diffuse map, y: has normal map, z: alpha test, w: threshold
    flags2: vec4<f32>,       // x: has emissive map, y: specular on, z: blended, w: has height map
};

@group(1) @binding(0) var<uniform> mat: Material;
@group(1) @binding(1) var tex_kd: texture_2d<f32>;
@group(1) @binding(2) var tex_bump: texture_2d<f32>;
@group(1) @binding(3) var tex_ke: texture_2d<f32>;
@group(1) @binding(4) var samp: sampler;
@group(1) @binding(5) var tex_height: texture_2d<f32>;

// OBJ texture coordinates have v = 0 at the bottom of the image.
fn image_uv(uv: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(uv.x, 1.0 - uv.y);
}

// The sampled diffuse colour and the opacity of a fragment (d × fade × the diffuse map's alpha),
// with the texture-coordinate derivatives `ddx`, `ddy` of the undisplaced coordinates.
fn material_diffuse(uv: vec2<f32>, ddx: vec2<f32>, ddy: vec2<f32>) -> vec4<f32> {
    var tex = vec4<f32>(1.0);
    if (mat.flags.x > 0.5) {
        if (mat.ka.w > 0.0) {
            tex = untiled(uv, ddx, ddy);
        } else {
            tex = textureSampleGrad(tex_kd, samp, uv, ddx, ddy);
        }
    }
    return vec4<f32>(tex.rgb, mat.kd.w * tex.a);
}

// Breaking up a texture repeated into the distance (a lawn of one grass tile), after Quilez's
// "texture repetition" (2017, technique 3): a smooth value noise of about a tile picks one
// of eight offsets of the texture and blends to the next, so neighbouring regions show the tile
// shifted by different amounts and the repeat no longer adds up to a checkerboard; every sample
// is the texture itself, so its colours and mean stay as they were. (Quilez blends by the
// colours' difference too; a plain smoothstep over the middle of each step keeps it to one
// texture sample over 60 % of the surface.)
fn untiled(uv: vec2<f32>, ddx: vec2<f32>, ddy: vec2<f32>) -> vec4<f32> {
    let l = value_noise(uv * 1.3) * 8.0;
    let ia = floor(l);
    let t = smoothstep(0.3, 0.7, l - ia);
    // One sample where the noise sits on one offset, two only across the blend.
    if (t <= 0.0) {
        return textureSampleGrad(tex_kd, samp, uv + sin(vec2<f32>(3.0, 7.0) * ia), ddx, ddy);
    }
    let b = textureSampleGrad(tex_kd, samp, uv + sin(vec2<f32>(3.0, 7.0) * (ia + 1.0)), ddx, ddy);
    if (t >= 1.0) {
        return b;
    }
    let a = textureSampleGrad(tex_kd, samp, uv + sin(vec2<f32>(3.0, 7.0) * ia), ddx, ddy);
    return mix(a, b, t);
}

// A hash of a lattice point in [0, 1) (the integer-lattice sine hash; inputs stay below 10⁴
// here, where its precision holds).
fn lattice_hash(p: vec2<f32>) -> f32 {
    let q = p - 1024.0 * floor(p / 1024.0);
    return fract(sin(dot(q, vec2<f32>(127.1, 311.7))) * 43758.5453);
}

// Value noise: the lattice hashes interpolated with the smoothstep, in [0, 1].
fn value_noise(p: vec2<f32>) -> f32 {
    let i = floor(p);
    let f = p - i;
    let u = f * f * (3.0 - 2.0 * f);
    let a = mix(lattice_hash(i), lattice_hash(i + vec2<f32>(1.0, 0.0)), u.x);
    let b = mix(lattice_hash(i + vec2<f32>(0.0, 1.0)), lattice_hash(i + vec2<f32>(1.0, 1.0)), u.x);
    return mix(a, b, u.y);
}
