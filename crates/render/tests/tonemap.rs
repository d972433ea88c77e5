//! The tone map on the GPU (the lit passes' own WGSL, `render::TONEMAP_WGSL`), checked against
//! what a user expects of it, not against its formula: mid-tones keep their hue and saturation
//! (issue 15: orange (1, 0.5, 0) came out yellow), the curve's level is the ACES fit's for a
//! grey, black stays black and very bright light goes to white.

use render::device::Gpu;
use render::fullscreen::FullscreenPass;

/// The adapter; a machine without one fails loudly (Mesa's llvmpipe/lavapipe will do).
fn gpu() -> Gpu {
    Gpu::open(None).unwrap_or_else(|e| panic!("no graphics adapter for the render tests ({e}); install Mesa"))
}

/// Display values (luminance × exposure, linear RGB) tone-mapped by the pass, one per pixel.
const INPUTS: [[f32; 3]; 11] = [
    [1.0, 0.5, 0.0],       // orange
    [0.5, 0.25, 0.05],     // a darker orange
    [0.2, 0.1, 0.6],       // violet
    [0.05, 0.3, 0.08],     // grass green
    [0.18, 0.18, 0.18],    // mid grey
    [0.0, 0.0, 0.0],       // black
    [40.0, 20.0, 10.0],    // a blinding orange light
    [0.9, 0.1, 0.1],       // red
    [6.9, 3.2, 0.76],      // the sky 3° above a rising Sun (the sky model's ratios), 2.8 stops over
    [400.0, 200.0, 100.0], // a blinding light, 8 stops over in every channel
    [200.0, 20.0, 0.2],    // a bright red light (the Sun's disc at the horizon)
];

/// Hue angle (degrees) of a linear RGB colour (the hexagonal hue of HSV).
fn hue(c: [f64; 3]) -> f64 {
    let (r, g, b) = (c[0], c[1], c[2]);
    let max = r.max(g).max(b);
    let min = r.min(g).min(b);
    let d = max - min;
    if d <= 0.0 {
        return 0.0;
    }
    let h = if max == r {
        60.0 * (((g - b) / d).rem_euclid(6.0))
    } else if max == g {
        60.0 * ((b - r) / d + 2.0)
    } else {
        60.0 * ((r - g) / d + 4.0)
    };
    h.rem_euclid(360.0)
}

fn tone_mapped() -> Vec<[f64; 3]> {
    let g = gpu();
    let table: Vec<String> = INPUTS.iter().map(|c| format!("vec3<f32>({:?}, {:?}, {:?})", c[0], c[1], c[2])).collect();
    let source = format!(
        "{}\nconst INPUTS = array<vec3<f32>, {}>({});\n@fragment\nfn fs_test(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {{\n    return vec4<f32>(tone_map(INPUTS[u32(p.x)]), 1.0);\n}}\n",
        render::TONEMAP_WGSL,
        INPUTS.len(),
        table.join(", ")
    );
    // A linear 8-bit target: the tone map's own output (steps of 1/255), no sRGB encode.
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let pass = FullscreenPass::new(&g, "tone map test", &source, "fs_test", &[], format);
    let bind =
        g.device.create_bind_group(&wgpu::BindGroupDescriptor { label: None, layout: &pass.layout, entries: &[] });
    let bytes = pass.draw(&g, &bind, format, (INPUTS.len() as u32, 1)).unwrap_or_else(|e| panic!("{e}"));
    bytes.chunks(4).map(|px| [px[0] as f64 / 255.0, px[1] as f64 / 255.0, px[2] as f64 / 255.0]).collect()
}

#[test]
fn mid_tones_keep_their_hue_and_light_goes_to_white() {
    let out = tone_mapped();
    for (k, (i, o)) in INPUTS.iter().zip(&out).enumerate() {
        eprintln!("{i:?} → [{:.3}, {:.3}, {:.3}]", o[0], o[1], o[2]);
        assert!(o.iter().all(|v| (0.0..=1.0).contains(v)), "#{k}: {o:?} out of [0, 1]");
    }
    // Mid-tones (largest channel at most 1): the hue within 1°, the channel ratios kept.
    for k in [0, 1, 2, 3, 7] {
        let i = INPUTS[k].map(|v| v as f64);
        let dh = (hue(out[k]) - hue(i) + 540.0).rem_euclid(360.0) - 180.0;
        assert!(dh.abs() < 1.0, "#{k} {i:?}: hue {:.1}° became {:.1}°", hue(i), hue(out[k]));
    }
    // Orange stays orange: green at half of red (sRGB about 232, 170, 0), not 0.77 of it.
    assert!((out[0][1] / out[0][0] - 0.5).abs() < 0.02, "orange: {:?}", out[0]);
    // A grey follows the ACES fit (Narkowicz 2015): f(0.18) = 0.2669 (computed by hand from
    // x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14)).
    for c in out[4] {
        assert!((c - 0.2669).abs() < 0.003, "grey: {:?}", out[4]);
    }
    assert_eq!(out[5], [0.0, 0.0, 0.0], "black");
    // A light 5 stops over keeps some colour (lighter than its mid-tone, still orange).
    assert!(out[6][1] > 0.6 && out[6][2] > 0.4 && out[6][2] < 0.9, "bright orange light: {:?}", out[6]);
    // A blinding light desaturates to white: every channel above 0.97.
    assert!(out[9].iter().all(|&v| v > 0.97), "blinding light: {:?}", out[9]);
    // The sunrise sky next to the Sun stays orange (issue 15: it came out near white, sRGB 248,
    // 241, 219): an HSV hue of orange (20°–45°) and a saturation above 0.7.
    let sat = |c: [f64; 3]| 1.0 - c[0].min(c[1]).min(c[2]) / c[0].max(c[1]).max(c[2]);
    assert!((20.0..45.0).contains(&hue(out[8])) && sat(out[8]) > 0.7, "sunrise sky: {:?}", out[8]);
    // A bright red light goes toward yellow as on film (hue 20°–60°), not toward pink (blue
    // stays below green).
    assert!((20.0..60.0).contains(&hue(out[10])) && out[10][2] < out[10][1], "bright red light: {:?}", out[10]);
}
