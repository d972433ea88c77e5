//! The GPU: choosing an adapter (discrete, then integrated, then virtual, then software, or by
//! name) and opening a device on it.

use crate::RenderError;

/// What the chosen adapter is, as reported to the user and written into images.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AdapterSummary {
    /// The adapter's name (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
    pub name: String,
    /// The backend ("Vulkan", "Gl", "Metal", "Dx12").
    pub backend: String,
    /// The device type ("DiscreteGpu", "Cpu", ...).
    pub device_type: String,
    /// The driver and its version, where the backend says.
    pub driver: String,
}

impl std::fmt::Display for AdapterSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({}, {}", self.name, self.backend, self.device_type)?;
        if !self.driver.is_empty() {
            write!(f, ", {}", self.driver)?;
        }
        write!(f, ")")
    }
}

/// An open device.
pub struct Gpu {
    /// The adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What was chosen.
    pub summary: AdapterSummary,
}

fn rank(t: wgpu::DeviceType) -> u8 {
    match t {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Cpu => 3,
        wgpu::DeviceType::Other => 4,
    }
}

fn summary(a: &wgpu::Adapter) -> AdapterSummary {
    let i = a.get_info();
    let driver =
        [i.driver.trim(), i.driver_info.trim()].iter().filter(|s| !s.is_empty()).copied().collect::<Vec<_>>().join(" ");
    AdapterSummary {
        name: i.name,
        backend: format!("{:?}", i.backend),
        device_type: format!("{:?}", i.device_type),
        driver,
    }
}

/// Every adapter of every backend enabled by `WGPU_BACKEND` (default: all).
pub fn adapters() -> Vec<AdapterSummary> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all());
    pollster::block_on(instance.enumerate_adapters(backends)).iter().map(summary).collect()
}

impl Gpu {
    /// `asked` samples per pixel (1 or 4) if the adapter can render the colour `format` and the
    /// main pass's depth buffer ([`crate::main_pass::DEPTH`]) with that many, else 1.
    pub fn msaa_samples(&self, format: wgpu::TextureFormat, asked: u32) -> u32 {
        let ok =
            |f: wgpu::TextureFormat| self.adapter.get_texture_format_features(f).flags.sample_count_supported(asked);
        if asked > 1 && ok(format) && ok(crate::main_pass::DEPTH) {
            asked
        } else {
            1
        }
    }

    /// A 2D texture of `w`×`h` pixels, one mip level, `samples` per pixel.
    pub fn texture_2d(
        &self,
        label: &str,
        (w, h): (u32, u32),
        samples: u32,
        format: wgpu::TextureFormat,
        usage: wgpu::TextureUsages,
    ) -> wgpu::Texture {
        self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: samples,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    }

    /// Opens the best adapter, or the first whose name contains `name` (case-insensitive; also
    /// `WGPU_ADAPTER_NAME`). Backends follow `WGPU_BACKEND` (e.g. `vulkan`, `gl`).
    pub fn open(name: Option<&str>) -> Result<Gpu, RenderError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all());
        let list = pollster::block_on(instance.enumerate_adapters(backends));
        open_from(list, name)
    }

    /// The same choice among the adapters of `instance` that can present to `surface` (a
    /// window's surface made by that instance; for GL the instance needs the window system's
    /// display handle). The viewer's constructor.
    pub fn open_for_surface(
        instance: &wgpu::Instance,
        surface: &wgpu::Surface<'_>,
        name: Option<&str>,
    ) -> Result<Gpu, RenderError> {
        let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all());
        let mut list = pollster::block_on(instance.enumerate_adapters(backends));
        list.retain(|a| a.is_surface_supported(surface));
        open_from(list, name)
    }
}

/// Chooses from `list` (see [`Gpu::open`]) and opens a device on it.
fn open_from(mut list: Vec<wgpu::Adapter>, name: Option<&str>) -> Result<Gpu, RenderError> {
    let wanted = name.map(str::to_string).or_else(|| std::env::var("WGPU_ADAPTER_NAME").ok()).map(|s| s.to_lowercase());
    if list.is_empty() {
        return Err(RenderError::NoAdapter(
            "no graphics adapter found (install Mesa's llvmpipe or lavapipe for software rendering)".into(),
        ));
    }
    let adapter = match &wanted {
        Some(w) => {
            let names: Vec<String> = list.iter().map(|a| summary(a).to_string()).collect();
            let i =
                list.iter().position(|a| a.get_info().name.to_lowercase().contains(w.as_str())).ok_or_else(|| {
                    RenderError::NoAdapter(format!("no adapter named like `{w}`; available: {}", names.join("; ")))
                })?;
            list.swap_remove(i)
        }
        None => {
            // Vulkan before GL on the same kind of device (GL on Mesa is the slower path).
            list.sort_by_key(|a| {
                let i = a.get_info();
                (rank(i.device_type), if i.backend == wgpu::Backend::Gl { 1 } else { 0 })
            });
            list.remove(0)
        }
    };
    let limits = adapter.limits();
    let features = adapter.features() & wgpu::Features::DEPTH_CLIP_CONTROL;
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("scenery3d"),
        required_features: features,
        required_limits: limits,
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
    }))
    .map_err(|e| RenderError::Device(e.to_string()))?;
    let summary = summary(&adapter);
    Ok(Gpu { adapter, device, queue, summary })
}
