//! Textures on the CPU side: decoded in parallel with the `image` crate under explicit limits,
//! so that a hostile file cannot exhaust memory.

use crate::source::{Located, ReadLimits};
use rayon::prelude::*;

/// Index into [`crate::scene::Scene::textures`].
pub type TextureId = usize;

/// Limits on decoding one texture.
#[derive(Debug, Clone, Copy)]
pub struct TextureLimits {
    /// Largest width in pixels (default 16384).
    pub max_width: u32,
    /// Largest height in pixels (default 16384).
    pub max_height: u32,
    /// Largest allocation the decoder may make, bytes (default 1 GiB).
    pub max_alloc: u64,
}

impl Default for TextureLimits {
    fn default() -> Self {
        TextureLimits { max_width: 16384, max_height: 16384, max_alloc: 1 << 30 }
    }
}

/// A decoded texture: 8-bit RGBA, rows top to bottom, not premultiplied. Whether the bytes are
/// sRGB or linear depends on the use (diffuse and emissive maps are sRGB; normal and height
/// maps are linear): the renderer decides from the material slot.
#[derive(Debug, Clone)]
pub struct TextureImage {
    /// The file, as the user names it.
    pub path: String,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width · height · 4` bytes.
    pub rgba: Vec<u8>,
    /// True when some pixel is not fully opaque (so blending can matter).
    pub has_alpha: bool,
}

/// Decodes the files in parallel. Each result is the image or a message saying what went wrong
/// (without the file's name, which the caller puts in front).
pub fn decode_all(files: &[Located], limits: TextureLimits) -> Vec<Result<TextureImage, String>> {
    files.par_iter().map(|f| decode(f, limits)).collect()
}

fn decode(f: &Located, limits: TextureLimits) -> Result<TextureImage, String> {
    let name = f.display();
    let bytes = f.read(ReadLimits::default()).map_err(|e| e.message())?;
    let mut reader =
        image::ImageReader::new(std::io::Cursor::new(&*bytes)).with_guessed_format().map_err(|e| e.to_string())?;
    let mut l = image::Limits::default();
    l.max_image_width = Some(limits.max_width);
    l.max_image_height = Some(limits.max_height);
    l.max_alloc = Some(limits.max_alloc);
    reader.limits(l);
    if reader.format().is_none() {
        return Err("not an image format scenery3d reads (PNG, JPEG, BMP, TGA)".to_string());
    }
    let img = reader.decode().map_err(|e| format!("cannot decode: {e}"))?;
    let channel_alpha = img.color().has_alpha();
    let rgba = img.into_rgba8();
    let (width, height) = rgba.dimensions();
    let data = rgba.into_raw();
    let has_alpha = channel_alpha && data.chunks_exact(4).any(|p| p[3] < 255);
    Ok(TextureImage { path: name, width, height, rgba: data, has_alpha })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_and_bad_files() {
        let d = tempfile::tempdir().expect("tempdir");
        let big = d.path().join("big.png");
        image::RgbaImage::from_pixel(300, 10, image::Rgba([1, 2, 3, 128])).save(&big).expect("save");
        let junk = d.path().join("junk.png");
        std::fs::write(&junk, b"\x89PNG\r\n\x1a\nnot really").expect("write");
        let files = [Located::Disk(big.clone()), Located::Disk(junk)];
        let small = TextureLimits { max_width: 256, ..Default::default() };
        let r = decode_all(&files, small);
        assert!(r[0].as_ref().is_err_and(|e| e.contains("cannot decode")), "{:?}", r[0].as_ref().err());
        assert!(r[1].as_ref().is_err_and(|e| e.starts_with("cannot decode")), "{:?}", r[1].as_ref().err());
        let ok = decode_all(&files[..1], TextureLimits::default());
        let t = ok[0].as_ref().expect("decodes");
        assert_eq!((t.width, t.height), (300, 10));
        assert!(t.has_alpha);
        assert_eq!(&t.rgba[..4], &[1, 2, 3, 128]);
    }
}
