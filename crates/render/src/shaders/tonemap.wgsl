// The tone map of physically lit frames: display values (luminance × exposure) to [0, 1], the
// ACES filmic curve as fitted by Narkowicz (2015, "ACES Filmic Tone Mapping Curve"):
// f(x) = x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14), per channel.
fn tone_map(c: vec3<f32>) -> vec3<f32> {
    let x = max(c, vec3<f32>(0.0));
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), vec3<f32>(0.0), vec3<f32>(1.0));
}
