//! Textures on the CPU side: decoded in parallel under explicit limits, so that a hostile file
//! cannot exhaust memory, and within one memory budget for all textures of a scene.
//!
//! Before decoding, every file's header is read for its size. A texture larger than the GPU's
//! largest 2D texture ([`TextureLimits::max_dimension`]) is downscaled by a power of two until it
//! fits; then, while the scene's textures together would take more than
//! [`TextureLimits::budget_bytes`] (RGBA, 4 bytes a pixel), the largest of them is halved again.
//! Non-interlaced PNG files (the common large case) are downscaled while decoding, row by row,
//! so the full-size image never exists in memory; other formats are decoded whole (under
//! [`TextureLimits::max_alloc`]), one large file at a time, then downscaled. Downscaling averages
//! each block of `f × f` pixels (a box filter on the stored values).

use crate::source::{Bytes, Located, ReadLimits};
use rayon::prelude::*;
use std::sync::Mutex;

/// Index into [`crate::scene::Scene::textures`].
pub type TextureId = usize;

/// Limits on decoding textures.
#[derive(Debug, Clone, Copy)]
pub struct TextureLimits {
    /// Largest width of a texture file in pixels (default 16384).
    pub max_width: u32,
    /// Largest height of a texture file in pixels (default 16384).
    pub max_height: u32,
    /// Largest allocation a decoder may make, bytes (default 1 GiB).
    pub max_alloc: u64,
    /// Largest side of a decoded texture, pixels: the GPU's largest 2D texture (default 8192,
    /// what every desktop GPU offers). Larger files are downscaled while decoding.
    pub max_dimension: u32,
    /// Bytes all decoded textures of a scene may take together (RGBA, 4 bytes a pixel; default
    /// [`default_budget`]). Past it the largest textures are downscaled.
    pub budget_bytes: u64,
}

impl Default for TextureLimits {
    fn default() -> Self {
        TextureLimits {
            max_width: 16384,
            max_height: 16384,
            max_alloc: 1 << 30,
            max_dimension: 8192,
            budget_bytes: default_budget(),
        }
    }
}

/// The default texture budget, bytes: a quarter of the machine's physical memory (`MemTotal` in
/// `/proc/meminfo`), or 2 GiB where that cannot be read.
pub fn default_budget() -> u64 {
    static BUDGET: std::sync::OnceLock<u64> = std::sync::OnceLock::new();
    *BUDGET.get_or_init(|| {
        let total_kib = std::fs::read_to_string("/proc/meminfo").ok().and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("MemTotal:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        });
        match total_kib {
            Some(k) if k > 0 => k * 1024 / 4,
            _ => 2 << 30,
        }
    })
}

/// Why a texture was decoded smaller than its file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Downscale {
    /// The file is larger than the GPU's largest texture ([`TextureLimits::max_dimension`]).
    GpuLimit,
    /// The scene's textures together exceed the budget ([`TextureLimits::budget_bytes`]).
    Budget,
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
    /// The file's width and height in pixels (larger than `width`, `height` when downscaled).
    pub source_size: [u32; 2],
    /// Why the texture is smaller than its file, if it is.
    pub downscaled: Option<Downscale>,
}

/// One file's header and the size it will be decoded at.
struct Plan {
    bytes: Bytes,
    /// The file, as the user names it.
    name: String,
    size: [u32; 2],
    /// Power-of-two reduction (1 = full size).
    factor: u32,
    reason: Option<Downscale>,
}

impl Plan {
    fn out_size(&self) -> [u32; 2] {
        [self.size[0].div_ceil(self.factor), self.size[1].div_ceil(self.factor)]
    }

    fn out_bytes(&self) -> u64 {
        let [w, h] = self.out_size();
        w as u64 * h as u64 * 4
    }
}

/// Decodes the files in parallel within the limits and the budget (see the module
/// documentation). Each result is the image or a message saying what went wrong (without the
/// file's name, which the caller puts in front).
pub fn decode_all(files: &[Located], limits: TextureLimits) -> Vec<Result<TextureImage, String>> {
    let mut plans: Vec<Result<Plan, String>> = files.par_iter().map(|f| probe(f, limits)).collect();
    fit_budget(&mut plans, limits.budget_bytes);
    // Whole-image decodes that are then downscaled run one at a time: their full size is what
    // the budget does not count.
    let big_decode = Mutex::new(());
    plans
        .into_par_iter()
        .zip(files.par_iter())
        .map(|(plan, f)| decode(f.display(), plan?, limits, &big_decode))
        .collect()
}

/// A reader for the bytes of `name`: the format from the content, else (TGA has no magic
/// number) from the name's extension.
fn reader_for<'a>(bytes: &'a [u8], name: &str) -> Result<image::ImageReader<std::io::Cursor<&'a [u8]>>, String> {
    let mut reader =
        image::ImageReader::new(std::io::Cursor::new(bytes)).with_guessed_format().map_err(|e| e.to_string())?;
    if reader.format().is_none() {
        let ext = std::path::Path::new(name).extension().and_then(|e| e.to_str()).unwrap_or("");
        match image::ImageFormat::from_extension(ext) {
            Some(f) => reader.set_format(f),
            None => return Err("not an image format scenery3d reads (PNG, JPEG, BMP, TGA)".to_string()),
        }
    }
    Ok(reader)
}

/// Reads the file and its header; plans the reduction for the GPU limit.
fn probe(f: &Located, limits: TextureLimits) -> Result<Plan, String> {
    let bytes = f.read(ReadLimits::default()).map_err(|e| e.message())?;
    let reader = reader_for(&bytes, &f.display())?;
    let (w, h) = reader.into_dimensions().map_err(|e| format!("cannot decode: {e}"))?;
    if w == 0 || h == 0 {
        return Err(format!("cannot decode: the image is {w}×{h} pixels"));
    }
    if w > limits.max_width || h > limits.max_height {
        return Err(format!(
            "cannot decode: {w}×{h} pixels is larger than the {}×{} a texture file may have",
            limits.max_width, limits.max_height
        ));
    }
    let max = limits.max_dimension.max(1);
    let mut factor = 1u32;
    while w.div_ceil(factor) > max || h.div_ceil(factor) > max {
        factor *= 2;
    }
    let reason = (factor > 1).then_some(Downscale::GpuLimit);
    Ok(Plan { bytes, name: f.display(), size: [w, h], factor, reason })
}

/// Halves the largest planned texture until all fit in `budget` bytes (or are 1 × 1).
fn fit_budget(plans: &mut [Result<Plan, String>], budget: u64) {
    let mut total: u64 = plans.iter().flatten().map(Plan::out_bytes).sum();
    while total > budget {
        let Some(p) = plans.iter_mut().flatten().filter(|p| p.out_size() != [1, 1]).max_by_key(|p| p.out_bytes())
        else {
            break;
        };
        total -= p.out_bytes();
        p.factor *= 2;
        p.reason = Some(Downscale::Budget);
        total += p.out_bytes();
    }
}

fn decode(name: String, plan: Plan, limits: TextureLimits, big_decode: &Mutex<()>) -> Result<TextureImage, String> {
    let is_png = plan.bytes.starts_with(b"\x89PNG\r\n\x1a\n");
    let (rgba, [width, height]) = match is_png.then(|| decode_png_rows(&plan, limits)).flatten() {
        Some(r) => r?,
        None => decode_whole(&plan, limits, big_decode)?,
    };
    let has_alpha = rgba.chunks_exact(4).any(|p| p[3] < 255);
    Ok(TextureImage { path: name, width, height, rgba, has_alpha, source_size: plan.size, downscaled: plan.reason })
}

type Decoded = Result<(Vec<u8>, [u32; 2]), String>;

/// Decodes a non-interlaced PNG row by row into the planned size (`None` for an interlaced
/// one, whose rows come in passes).
fn decode_png_rows(plan: &Plan, limits: TextureLimits) -> Option<Decoded> {
    let mut dec = png::Decoder::new_with_limits(
        std::io::Cursor::new(&*plan.bytes),
        png::Limits { bytes: usize::try_from(limits.max_alloc).unwrap_or(usize::MAX) },
    );
    dec.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = match dec.read_info() {
        Ok(r) => r,
        Err(e) => return Some(Err(format!("cannot decode: {e}"))),
    };
    if reader.info().interlaced {
        return None;
    }
    let (color, _) = reader.output_color_type();
    let channels = match color {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => return None,
    };
    let [w, h] = plan.size;
    let mut boxer = BoxFilter::new(w, h, plan.factor);
    let mut row = vec![0u8; w as usize * 4];
    for _ in 0..h {
        let data = match reader.next_row() {
            Ok(Some(r)) => r.data(),
            Ok(None) => return Some(Err("cannot decode: the image data ends early".to_string())),
            Err(e) => return Some(Err(format!("cannot decode: {e}"))),
        };
        for (px, src) in row.chunks_exact_mut(4).zip(data.chunks_exact(channels)) {
            px.copy_from_slice(&match *src {
                [g] => [g, g, g, 255],
                [g, a] => [g, g, g, a],
                [r, g, b] => [r, g, b, 255],
                [r, g, b, a] => [r, g, b, a],
                _ => [0, 0, 0, 255],
            });
        }
        boxer.push_row(&row);
    }
    Some(Ok(boxer.finish()))
}

/// Decodes the whole image with the `image` crate under the limits, then downscales it.
fn decode_whole(plan: &Plan, limits: TextureLimits, big_decode: &Mutex<()>) -> Decoded {
    let _one_at_a_time = (plan.factor > 1).then(|| big_decode.lock().unwrap_or_else(|p| p.into_inner()));
    let mut reader = reader_for(&plan.bytes, &plan.name)?;
    let mut l = image::Limits::default();
    l.max_image_width = Some(limits.max_width);
    l.max_image_height = Some(limits.max_height);
    l.max_alloc = Some(limits.max_alloc);
    reader.limits(l);
    let img = reader.decode().map_err(|e| format!("cannot decode: {e}"))?.into_rgba8();
    let (w, h) = img.dimensions();
    if plan.factor == 1 {
        return Ok((img.into_raw(), [w, h]));
    }
    let mut boxer = BoxFilter::new(w, h, plan.factor);
    for row in img.as_raw().chunks_exact(w as usize * 4) {
        boxer.push_row(row);
    }
    Ok(boxer.finish())
}

/// Averages blocks of `factor × factor` RGBA pixels, fed one input row at a time (blocks at the
/// right and bottom edges may be smaller).
struct BoxFilter {
    w: u32,
    h: u32,
    factor: u32,
    out_w: u32,
    /// Per output pixel of the current block row: channel sums.
    acc: Vec<u64>,
    rows_in_block: u32,
    rows_seen: u32,
    out: Vec<u8>,
}

impl BoxFilter {
    fn new(w: u32, h: u32, factor: u32) -> BoxFilter {
        let out_w = w.div_ceil(factor);
        let out_h = h.div_ceil(factor);
        BoxFilter {
            w,
            h,
            factor,
            out_w,
            acc: vec![0; out_w as usize * 4],
            rows_in_block: 0,
            rows_seen: 0,
            out: Vec::with_capacity(out_w as usize * out_h as usize * 4),
        }
    }

    fn push_row(&mut self, row: &[u8]) {
        if self.factor == 1 {
            self.out.extend_from_slice(row);
            self.rows_seen += 1;
            return;
        }
        let f = self.factor as usize;
        for (x, px) in row.chunks_exact(4).enumerate() {
            let o = (x / f) * 4;
            for (a, &v) in self.acc[o..o + 4].iter_mut().zip(px) {
                *a += v as u64;
            }
        }
        self.rows_in_block += 1;
        self.rows_seen += 1;
        if self.rows_in_block == self.factor || self.rows_seen == self.h {
            for ox in 0..self.out_w as usize {
                let bw = (self.w as usize - ox * f).min(f) as u64;
                let n = bw * self.rows_in_block as u64;
                for c in 0..4 {
                    let v = &mut self.acc[ox * 4 + c];
                    self.out.push(((*v + n / 2) / n) as u8);
                    *v = 0;
                }
            }
            self.rows_in_block = 0;
        }
    }

    fn finish(self) -> (Vec<u8>, [u32; 2]) {
        (self.out, [self.out_w, self.h.div_ceil(self.factor)])
    }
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
        assert!(r[0].as_ref().is_err_and(|e| e.contains("larger than the 256×16384")), "{:?}", r[0].as_ref().err());
        assert!(r[1].as_ref().is_err_and(|e| e.starts_with("cannot decode")), "{:?}", r[1].as_ref().err());
        let ok = decode_all(&files[..1], TextureLimits::default());
        let t = ok[0].as_ref().expect("decodes");
        assert_eq!((t.width, t.height), (300, 10));
        assert!(t.has_alpha);
        assert_eq!(&t.rgba[..4], &[1, 2, 3, 128]);
        assert_eq!((t.source_size, t.downscaled), ([300, 10], None));
    }

    #[test]
    fn downscaled_past_the_gpu_limit_and_the_budget() {
        let d = tempfile::tempdir().expect("tempdir");
        // A 100 × 60 PNG with a 2 × 2 checker of (0, 100) grey, a BMP, a grey TGA (a format with
        // no magic number: known by its extension).
        let png = d.path().join("checker.png");
        image::RgbImage::from_fn(100, 60, |x, y| image::Rgb([if (x + y) % 2 == 0 { 0 } else { 100 }; 3]))
            .save(&png)
            .expect("save");
        let bmp = d.path().join("flat.bmp");
        image::RgbImage::from_pixel(64, 64, image::Rgb([10, 20, 30])).save(&bmp).expect("save");
        let grey = d.path().join("grey.tga");
        image::GrayImage::from_pixel(40, 40, image::Luma([77])).save(&grey).expect("save");
        let files = [Located::Disk(png), Located::Disk(bmp), Located::Disk(grey)];
        // GPU limit 32: the 100-wide PNG goes down 4× (25 × 15), the 64² BMP 2×, the 40² TGA 2×.
        let lim = TextureLimits { max_dimension: 32, ..Default::default() };
        let r: Vec<TextureImage> = decode_all(&files, lim).into_iter().map(|t| t.expect("decodes")).collect();
        assert_eq!([r[0].width, r[0].height, r[1].width, r[1].height, r[2].width], [25, 15, 32, 32, 20]);
        assert!(r.iter().all(|t| t.downscaled == Some(Downscale::GpuLimit)));
        assert_eq!(r[0].source_size, [100, 60]);
        assert_eq!(&r[0].rgba[..4], &[50, 50, 50, 255], "the checker averages to mid grey");
        assert_eq!(&r[1].rgba[..4], &[10, 20, 30, 255]);
        assert_eq!(&r[2].rgba[..4], &[77, 77, 77, 255]);
        for t in &r {
            assert_eq!(t.rgba.len(), (t.width * t.height * 4) as usize);
        }
        // A budget of 3 000 bytes: the largest are halved until the total fits.
        let lim = TextureLimits { budget_bytes: 3000, ..Default::default() };
        let r: Vec<TextureImage> = decode_all(&files, lim).into_iter().map(|t| t.expect("decodes")).collect();
        let total: usize = r.iter().map(|t| t.rgba.len()).sum();
        assert!(total <= 3000, "{total}");
        assert!(r.iter().all(|t| t.downscaled == Some(Downscale::Budget)), "{:?}", r.iter().map(|t| t.downscaled));
    }

    #[test]
    fn the_default_budget_is_a_fraction_of_memory() {
        let b = default_budget();
        assert!(b >= 64 << 20, "{b}");
    }
}
