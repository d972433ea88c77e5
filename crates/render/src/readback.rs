//! Copying a rendered texture back to the CPU.

use crate::device::Gpu;
use crate::RenderError;

/// A texture copy in flight: the buffer it lands in and its padded row length.
pub struct Pending {
    buffer: wgpu::Buffer,
    row: u32,
    width: u32,
    height: u32,
    bytes_per_pixel: u32,
}

/// Records the copy of mip 0, layer `layer` of `texture` (`width`×`height`, `bytes_per_pixel`)
/// into a mappable buffer.
pub fn copy(
    gpu: &Gpu,
    enc: &mut wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    layer: u32,
    (width, height): (u32, u32),
    bytes_per_pixel: u32,
) -> Pending {
    let row = (width * bytes_per_pixel).div_ceil(256) * 256;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: row as u64 * height as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    enc.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d { x: 0, y: 0, z: layer },
            aspect: if texture.format().is_depth_stencil_format() {
                wgpu::TextureAspect::DepthOnly
            } else {
                wgpu::TextureAspect::All
            },
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: Some(height) },
        },
        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
    );
    Pending { buffer, row, width, height, bytes_per_pixel }
}

impl Pending {
    /// Waits for the GPU and returns the rows, top to bottom, without padding. Errors when the
    /// device is lost or runs out of memory.
    pub fn read(self, gpu: &Gpu) -> Result<Vec<u8>, RenderError> {
        let slice = self.buffer.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        gpu.device
            .poll(wgpu::PollType::Wait { submission_index: None, timeout: None })
            .map_err(|e| RenderError::Device(e.to_string()))?;
        rx.recv().map_err(|e| RenderError::Device(e.to_string()))?.map_err(|e| RenderError::Device(e.to_string()))?;
        let data = slice.get_mapped_range().map_err(|e| RenderError::Device(e.to_string()))?;
        let line = (self.width * self.bytes_per_pixel) as usize;
        let mut out = Vec::with_capacity(line * self.height as usize);
        for y in 0..self.height as usize {
            let start = y * self.row as usize;
            out.extend_from_slice(&data[start..start + line]);
        }
        drop(data);
        self.buffer.unmap();
        Ok(out)
    }
}

/// An IEEE 754 half-precision float (its bits) as f32.
pub fn f16_to_f32(h: u16) -> f32 {
    let sign = if h & 0x8000 != 0 { -1.0f32 } else { 1.0 };
    let exp = ((h >> 10) & 0x1f) as i32;
    let frac = (h & 0x3ff) as f32;
    match exp {
        0 => sign * frac * 2f32.powi(-24),
        31 if frac == 0.0 => sign * f32::INFINITY,
        31 => f32::NAN,
        e => sign * (1.0 + frac / 1024.0) * 2f32.powi(e - 15),
    }
}

#[cfg(test)]
mod tests {
    use super::f16_to_f32;

    #[test]
    fn half_floats() {
        // Values from the IEEE 754 binary16 table.
        assert_eq!(f16_to_f32(0x3c00), 1.0);
        assert_eq!(f16_to_f32(0xc000), -2.0);
        assert_eq!(f16_to_f32(0x3555), 0.333_251_95);
        assert_eq!(f16_to_f32(0x7bff), 65504.0);
        assert_eq!(f16_to_f32(0x0001), 5.960_464_5e-8);
        assert!(f16_to_f32(0x7e00).is_nan());
    }
}
