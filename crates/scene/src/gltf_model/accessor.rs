//! Reading glTF accessors (glTF 2.0 §3.6 "Binary Data Storage") into `f32` or `u32` arrays, with
//! every byte range checked against the buffer it lies in, so that a hostile file gives an
//! error and never a panic or an allocation its data cannot back.
//!
//! Normalised integers follow §3.11 "Animations"/KHR_mesh_quantization's table: signed
//! `max(c / (2^(b−1) − 1), −1)`, unsigned `c / (2^b − 1)`. Sparse accessors (§3.6.2.3) are
//! applied over their base data (or zeros).

use gltf::accessor::{DataType, Dimensions};

/// A buffer's bytes: a slice of the GLB file (its BIN chunk), decoded from a data URI, or an
/// external file (mapped or read).
pub(crate) enum Buf<'a> {
    /// Borrowed from the model file.
    Slice(&'a [u8]),
    /// Owned bytes.
    Owned(Vec<u8>),
    /// A file read through the resolver.
    File(crate::source::Bytes),
}

impl std::ops::Deref for Buf<'_> {
    type Target = [u8];
    fn deref(&self) -> &[u8] {
        match self {
            Buf::Slice(s) => s,
            Buf::Owned(v) => v,
            Buf::File(b) => b,
        }
    }
}

/// What went wrong reading an accessor (the caller adds the file name).
pub(crate) type AccessorResult<T> = std::result::Result<T, String>;

fn comp_size(t: DataType) -> usize {
    match t {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

fn dims_of(d: Dimensions) -> AccessorResult<usize> {
    Ok(match d {
        Dimensions::Scalar => 1,
        Dimensions::Vec2 => 2,
        Dimensions::Vec3 => 3,
        Dimensions::Vec4 => 4,
        Dimensions::Mat2 | Dimensions::Mat3 | Dimensions::Mat4 => {
            return Err("matrix accessors are not vertex data".to_string())
        }
    })
}

/// The bytes of buffer view `view` and its stride (0 = tightly packed), checked against the
/// buffer's data.
fn view_bytes<'b>(view: &gltf::buffer::View, buffers: &'b [Buf]) -> AccessorResult<(&'b [u8], usize)> {
    let b = view.buffer().index();
    let data = buffers.get(b).ok_or_else(|| format!("buffer {b} is missing"))?;
    let start = view.offset();
    let end = start.checked_add(view.length()).ok_or("buffer view range overflows")?;
    if end > data.len() {
        return Err(format!(
            "buffer view {} (bytes {start}..{end}) runs past the end of buffer {b} ({} bytes)",
            view.index(),
            data.len()
        ));
    }
    Ok((&data[start..end], view.stride().unwrap_or(0)))
}

/// One component at `bytes[0..]`, as `f64` (normalised when asked).
#[inline]
fn component(bytes: &[u8], t: DataType, normalized: bool) -> f64 {
    match t {
        DataType::I8 => {
            let c = bytes[0] as i8 as f64;
            if normalized {
                (c / 127.0).max(-1.0)
            } else {
                c
            }
        }
        DataType::U8 => {
            let c = bytes[0] as f64;
            if normalized {
                c / 255.0
            } else {
                c
            }
        }
        DataType::I16 => {
            let c = i16::from_le_bytes([bytes[0], bytes[1]]) as f64;
            if normalized {
                (c / 32767.0).max(-1.0)
            } else {
                c
            }
        }
        DataType::U16 => {
            let c = u16::from_le_bytes([bytes[0], bytes[1]]) as f64;
            if normalized {
                c / 65535.0
            } else {
                c
            }
        }
        DataType::U32 => {
            let c = u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as f64;
            if normalized {
                c / 4294967295.0
            } else {
                c
            }
        }
        DataType::F32 => f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as f64,
    }
}

/// Reads `count` elements of `dims` components of type `t` from `bytes` at `offset` with
/// `stride` (0 = packed), checking the whole range first; each component goes through `conv`.
#[allow(clippy::too_many_arguments)]
fn read_strided<T>(
    bytes: &[u8],
    offset: usize,
    stride: usize,
    count: usize,
    dims: usize,
    t: DataType,
    normalized: bool,
    conv: fn(f64) -> T,
    out: &mut Vec<T>,
) -> AccessorResult<()> {
    let elem = comp_size(t) * dims;
    let stride = if stride == 0 { elem } else { stride };
    if stride < elem {
        return Err(format!("byte stride {stride} is smaller than one element ({elem} bytes)"));
    }
    if count == 0 {
        return Ok(());
    }
    let last = (count as u64 - 1)
        .checked_mul(stride as u64)
        .and_then(|v| v.checked_add(offset as u64 + elem as u64))
        .ok_or("element range overflows")?;
    if last > bytes.len() as u64 {
        return Err(format!(
            "{count} elements of {elem} bytes (stride {stride}) from byte {offset} need {last} bytes; its buffer view has {}",
            bytes.len()
        ));
    }
    out.reserve(count * dims);
    let cs = comp_size(t);
    for i in 0..count {
        let at = offset + i * stride;
        for c in 0..dims {
            out.push(conv(component(&bytes[at + c * cs..], t, normalized)));
        }
    }
    Ok(())
}

/// All components of the accessor, element after element, as `f32` (normalised integers mapped
/// to [0, 1] or [−1, 1]); `dims` is the number per element.
pub(crate) fn read(acc: &gltf::Accessor, buffers: &[Buf]) -> AccessorResult<(Vec<f32>, usize)> {
    read_typed(acc, buffers, |x| x as f32)
}

/// [`read`] with each component converted from its exact `f64` value by `conv`.
fn read_typed<T: Copy + Default>(
    acc: &gltf::Accessor,
    buffers: &[Buf],
    conv: fn(f64) -> T,
) -> AccessorResult<(Vec<T>, usize)> {
    let dims = dims_of(acc.dimensions())?;
    let t = acc.data_type();
    let count = acc.count();
    let mut out = Vec::new();
    match acc.view() {
        Some(view) => {
            let (bytes, stride) = view_bytes(&view, buffers)?;
            read_strided(bytes, acc.offset(), stride, count, dims, t, acc.normalized(), conv, &mut out)?;
        }
        None => {
            // Zeros under a sparse accessor: bounded by what the sparse data can claim.
            if acc.sparse().is_none() {
                return Err("accessor has neither a buffer view nor sparse data".to_string());
            }
            let sparse_bytes = acc.sparse().map_or(0, |s| s.values().view().length());
            if count.saturating_mul(dims) > sparse_bytes.saturating_mul(64).max(1 << 20) {
                return Err(format!("sparse accessor claims {count} elements, far more than its data backs"));
            }
            out = vec![T::default(); count * dims];
        }
    }
    if let Some(s) = acc.sparse() {
        let n = s.count();
        let it = s.indices();
        let (ib, istride) = view_bytes(&it.view(), buffers)?;
        let itype = match it.index_type() {
            gltf::accessor::sparse::IndexType::U8 => DataType::U8,
            gltf::accessor::sparse::IndexType::U16 => DataType::U16,
            gltf::accessor::sparse::IndexType::U32 => DataType::U32,
        };
        let mut idx: Vec<u32> = Vec::new();
        read_strided(ib, it.offset(), istride, n, 1, itype, false, |x| x as u32, &mut idx)?;
        let vals = s.values();
        let (vb, _) = view_bytes(&vals.view(), buffers)?;
        let mut v = Vec::new();
        read_strided(vb, vals.offset(), 0, n, dims, t, acc.normalized(), conv, &mut v)?;
        for (k, &i) in idx.iter().enumerate() {
            let i = i as usize;
            if i >= count {
                return Err(format!("sparse index {i} is past the accessor's {count} elements"));
            }
            out[i * dims..(i + 1) * dims].copy_from_slice(&v[k * dims..(k + 1) * dims]);
        }
    }
    Ok((out, dims))
}

/// A vertex attribute as `f32` vectors of `N` components (an accessor with more components
/// gives the first `N`, one with fewer is an error).
pub(crate) fn read_vec<const N: usize>(acc: &gltf::Accessor, buffers: &[Buf]) -> AccessorResult<Vec<[f32; N]>> {
    let (v, dims) = read(acc, buffers)?;
    if dims < N {
        return Err(format!("has {dims} components per element, {N} are needed"));
    }
    Ok(v.chunks_exact(dims).map(|c| std::array::from_fn(|i| c[i])).collect())
}

/// An index accessor (unsigned byte, short or int scalars, §3.7.2.1).
pub(crate) fn read_indices(acc: &gltf::Accessor, buffers: &[Buf]) -> AccessorResult<Vec<u32>> {
    if !matches!(acc.data_type(), DataType::U8 | DataType::U16 | DataType::U32)
        || acc.dimensions() != Dimensions::Scalar
    {
        return Err("indices must be unsigned byte, short or int scalars".to_string());
    }
    Ok(read_typed(acc, buffers, |x| x as u32)?.0)
}
