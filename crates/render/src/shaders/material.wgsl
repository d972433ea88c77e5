// One material of the scene (bind group 1 of the main and shadow passes), as Stellarium's
// Scenery3d interprets an MTL material.

struct Material {
    ka: vec4<f32>,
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
        tex = textureSampleGrad(tex_kd, samp, uv, ddx, ddy);
    }
    return vec4<f32>(tex.rgb, mat.kd.w * tex.a);
}
