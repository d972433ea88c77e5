// The tone map of physically lit frames: display values (luminance × exposure) to [0, 1] with
// the ACES filmic curve as fitted by Narkowicz (2015, "ACES Filmic Tone Mapping Curve"),
// f(x) = x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14).
//
// Applied to each channel alone the curve compresses the larger channels more and turns hues
// toward the primaries' mixtures: orange (1, 0.5, 0) came out yellow (232, 206, 4 in sRGB), a
// low Sun's orange sky white. So the curve maps the largest channel and the others keep their
// ratios to it (the hue and saturation of the light). Only a channel that is itself brighter
// than the display's white (display value 1) moves toward 1, over PATH_TO_WHITE_STOPS stops
// (quadratically in stops): a light that overexposes all three channels ends white, as film
// and the eye see the Sun's disc, and a bright red or orange light goes through orange and
// yellow on its way, as it does on film, instead of turning pink as a mix with white would. A
// sunrise sky two or three stops over white stays orange; the aureole next to a low Sun, four
// stops over in green, turns gold.
const PATH_TO_WHITE_STOPS: f32 = 5.0;

fn aces_curve(x: vec3<f32>) -> vec3<f32> {
    return (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14);
}

fn tone_map(c: vec3<f32>) -> vec3<f32> {
    let x = max(c, vec3<f32>(0.0));
    let m = max(x.r, max(x.g, x.b));
    if (m <= 0.0) {
        return vec3<f32>(0.0);
    }
    let fm = aces_curve(vec3<f32>(m)).r;
    let hue_kept = x * (fm / m);
    if (m <= 1.0) {
        // No channel over the display's white (most pixels): no path to white to take.
        return hue_kept;
    }
    let stops = clamp(log2(max(x, vec3<f32>(1.0))) / PATH_TO_WHITE_STOPS, vec3<f32>(0.0), vec3<f32>(1.0));
    let toward_white = stops * stops;
    return clamp(mix(hue_kept, vec3<f32>(fm), toward_white), vec3<f32>(0.0), vec3<f32>(1.0));
}

// Night vision: as the eye adapts to the dark the rods take over from the cones, colours fade
// and the scene looks bluish (the Purkinje shift). `s` is the adaptation, 0 (photopic) … 1
// (scotopic). The rods' luminance is Larson, Rushmeier & Piatko's (1997) approximation of the
// scotopic response from CIE XYZ, V = Y (1.33 (1 + (Y + Z)/X) − 1.68), normalised to 1 for
// white (2.573); it is shown in the blue of chromaticity (0.25, 0.25) that Jensen et al. (2000,
// "A physically-based night sky model") give night scenes, taken half way from white.
fn night_vision(c: vec3<f32>, s: f32) -> vec3<f32> {
    if (s <= 0.0) {
        return c;
    }
    let x = max(c, vec3<f32>(0.0));
    let X = dot(x, vec3<f32>(0.4124, 0.3576, 0.1805));
    let Y = dot(x, vec3<f32>(0.2126, 0.7152, 0.0722));
    let Z = dot(x, vec3<f32>(0.0193, 0.1192, 0.9505));
    let v = select(0.0, Y * (1.33 * (1.0 + (Y + Z) / X) - 1.68) / 2.573, X > 1e-9);
    let blue = vec3<f32>(0.853, 0.995, 1.483);
    return mix(x, blue * max(v, 0.0), clamp(s, 0.0, 1.0));
}

// sRGB transfer functions (IEC 61966-2-1), linear ↔ encoded, per channel.
fn srgb_encode(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3<f32>(0.0031308)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

fn srgb_decode(s: vec3<f32>) -> vec3<f32> {
    let lo = s / 12.92;
    let hi = pow((max(s, vec3<f32>(0.04045)) + 0.055) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, s <= vec3<f32>(0.04045));
}

// The quantisation dither of the 8-bit sRGB target: ±half an sRGB step of interleaved gradient
// noise (Jimenez 2014, "Next Generation Post Processing in Call of Duty: Advanced Warfare") at
// framebuffer pixel `pixel`, added in the encoded space and converted back to linear for the
// target's own encoding, so that a smooth dark sky shows its true mean level instead of bands.
fn dither(c: vec3<f32>, pixel: vec2<f32>) -> vec3<f32> {
    let n = fract(52.9829189 * fract(dot(floor(pixel), vec2<f32>(0.06711056, 0.00583715)))) - 0.5;
    let s = clamp(srgb_encode(c) + vec3<f32>(n / 255.0), vec3<f32>(0.0), vec3<f32>(1.0));
    return srgb_decode(s);
}
