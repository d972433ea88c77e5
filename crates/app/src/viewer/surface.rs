//! The window's surface: its configuration (the sRGB format the renderer needs, vsync on or
//! off, the window's size in physical pixels) and recovery when it is outdated (resized,
//! moved between screens) or lost, without a restart.

use anyhow::{anyhow, Result};
use std::sync::Arc;
use winit::window::Window;

/// A configured surface of one window.
pub struct WindowSurface {
    /// The surface.
    pub surface: wgpu::Surface<'static>,
    /// Its configuration (format, size in physical pixels, present mode).
    pub config: wgpu::SurfaceConfiguration,
    window: Arc<Window>,
    /// A suboptimal frame asked for a new configuration after it is presented.
    stale: bool,
}

/// What [`WindowSurface::acquire`] got.
pub enum Acquired {
    /// A texture to draw into and present.
    Frame(wgpu::SurfaceTexture),
    /// Nothing to draw now (minimised, occluded, a timeout): try the next frame.
    Skip,
}

/// The surface's sRGB format: the renderer writes linear colour into an sRGB target.
pub fn srgb_format(caps: &wgpu::SurfaceCapabilities) -> Result<wgpu::TextureFormat> {
    caps.formats
        .iter()
        .copied()
        .find(|f| f.is_srgb())
        .ok_or_else(|| anyhow!("the window surface offers no sRGB format (it offers {:?})", caps.formats))
}

/// The present mode for `vsync`: wait for the vertical blank, or not where the surface can.
pub fn present_mode(vsync: bool) -> wgpu::PresentMode {
    if vsync {
        wgpu::PresentMode::AutoVsync
    } else {
        wgpu::PresentMode::AutoNoVsync
    }
}

impl WindowSurface {
    /// Configures `surface` (made by `instance` for `window`) for `gpu`.
    pub fn new(
        surface: wgpu::Surface<'static>,
        window: Arc<Window>,
        gpu: &render::device::Gpu,
        vsync: bool,
    ) -> Result<WindowSurface> {
        let caps = surface.get_capabilities(&gpu.adapter);
        let format = srgb_format(&caps)?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: present_mode(vsync),
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        let s = WindowSurface { surface, config, window, stale: false };
        s.surface.configure(&gpu.device, &s.config);
        Ok(s)
    }

    /// The size in physical pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// Follows the window's new size (physical pixels); a zero size (minimised) is kept for
    /// later.
    pub fn resize(&mut self, gpu: &render::device::Gpu, width: u32, height: u32) {
        if width == 0 || height == 0 || (width, height) == self.size() {
            return;
        }
        self.config.width = width;
        self.config.height = height;
        self.surface.configure(&gpu.device, &self.config);
    }

    /// Switches vsync.
    pub fn set_vsync(&mut self, gpu: &render::device::Gpu, vsync: bool) {
        let mode = present_mode(vsync);
        if mode != self.config.present_mode {
            self.config.present_mode = mode;
            self.surface.configure(&gpu.device, &self.config);
        }
    }

    /// Lets at most `frames` (1 or more) frames wait for the display: 1 shows a key press
    /// one frame sooner where the adapter renders on the CPU.
    pub fn set_frame_latency(&mut self, gpu: &render::device::Gpu, frames: u32) {
        let n = frames.max(1);
        if n != self.config.desired_maximum_frame_latency {
            self.config.desired_maximum_frame_latency = n;
            self.surface.configure(&gpu.device, &self.config);
        }
    }

    /// The next texture to draw into. An outdated surface is configured again (at the window's
    /// present size) and a lost one made anew from `instance`, then tried once more.
    pub fn acquire(&mut self, instance: &wgpu::Instance, gpu: &render::device::Gpu) -> Result<Acquired> {
        let size = self.window.inner_size();
        if size.width == 0 || size.height == 0 {
            return Ok(Acquired::Skip);
        }
        for attempt in 0..2 {
            match self.surface.get_current_texture() {
                wgpu::CurrentSurfaceTexture::Success(t) => return Ok(Acquired::Frame(t)),
                wgpu::CurrentSurfaceTexture::Suboptimal(t) => {
                    // Draw this one; configure again before the next.
                    self.stale = true;
                    return Ok(Acquired::Frame(t));
                }
                wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                    return Ok(Acquired::Skip)
                }
                wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Validation => {
                    self.reconfigure(gpu);
                }
                wgpu::CurrentSurfaceTexture::Lost => {
                    if attempt == 0 {
                        eprintln!("warning: the window surface was lost; making it anew");
                    }
                    self.surface = instance
                        .create_surface(self.window.clone())
                        .map_err(|e| anyhow!("making the window surface anew: {e}"))?;
                    self.reconfigure(gpu);
                }
            }
        }
        Ok(Acquired::Skip)
    }

    /// Configures the surface again at the window's present size.
    fn reconfigure(&mut self, gpu: &render::device::Gpu) {
        let size = self.window.inner_size();
        self.config.width = size.width.max(1);
        self.config.height = size.height.max(1);
        self.surface.configure(&gpu.device, &self.config);
    }

    /// Configures again if a suboptimal frame asked for it.
    pub fn after_present(&mut self, gpu: &render::device::Gpu) {
        if std::mem::take(&mut self.stale) {
            self.reconfigure(gpu);
        }
    }
}
