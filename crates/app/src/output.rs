//! Writing images atomically (a temporary file beside the target, then a rename), so a crash
//! never leaves a half-written file: PNG with text chunks, and single- or three-channel 32-bit
//! float OpenEXR for the AOVs.

use anyhow::{Context, Result};
use render::offscreen::Image;
use std::path::{Path, PathBuf};

/// The temporary file beside `path`.
fn temporary(path: &Path) -> PathBuf {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    dir.join(format!(".{}.tmp", path.file_name().map(|n| n.to_string_lossy()).unwrap_or_default()))
}

/// Writes through `write` into a temporary file, then renames it to `path`.
pub fn atomically(path: &Path, write: impl FnOnce(std::fs::File) -> Result<()>) -> Result<()> {
    let tmp = temporary(path);
    let f = std::fs::File::create(&tmp).with_context(|| format!("{}", tmp.display()))?;
    if let Err(e) = write(f) {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path).with_context(|| format!("{}", path.display()))
}

/// Writes `img` as PNG with `text` chunks (iTXt, UTF-8), atomically.
pub fn write_png(path: &Path, img: &Image, text: &[(&str, String)]) -> Result<()> {
    atomically(path, |f| {
        let mut enc = png::Encoder::new(std::io::BufWriter::new(f), img.width, img.height);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        for (k, v) in text {
            enc.add_itxt_chunk(k.to_string(), v.clone())
                .with_context(|| format!("{}: text chunk {k}", path.display()))?;
        }
        let mut w = enc.write_header().with_context(|| format!("{}", path.display()))?;
        w.write_image_data(&img.rgba).with_context(|| format!("{}", path.display()))?;
        w.finish().with_context(|| format!("{}", path.display()))?;
        Ok(())
    })
}

/// Writes `values` (`channels` = 1 or 3 floats a pixel, rows top to bottom) as a 32-bit float
/// OpenEXR image with the channel Y or R, G, B, atomically.
pub fn write_exr(path: &Path, width: u32, height: u32, channels: usize, values: &[f32]) -> Result<()> {
    use exr::prelude::*;
    let w = width as usize;
    atomically(path, |f| {
        let buffered = std::io::BufWriter::new(f);
        let result = if channels == 1 {
            let px = SpecificChannels::build()
                .with_channel("Y")
                .with_pixel_fn(|p: Vec2<usize>| (values[p.y() * w + p.x()],));
            Image::from_channels((w, height as usize), px).write().to_buffered(buffered)
        } else {
            let px = SpecificChannels::rgb(|p: Vec2<usize>| {
                let i = 3 * (p.y() * w + p.x());
                (values[i], values[i + 1], values[i + 2])
            });
            Image::from_channels((w, height as usize), px).write().to_buffered(buffered)
        };
        result.with_context(|| format!("{}", path.display()))
    })
}
