//! Device creation for headless rendering, with errors that say what to install.

use egui_wgpu::wgpu;
use thiserror::Error;

/// The Debian packages that provide a software adapter on a machine without a GPU.
pub const SOFTWARE_ADAPTER_PACKAGES: &str = "`apt-get install mesa-vulkan-drivers libvulkan1` \
     (Vulkan, lavapipe), or `apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri` (GL, llvmpipe; \
     then set WGPU_BACKEND=gl)";

/// Rendering failures.
#[derive(Debug, Error)]
pub enum RenderError {
    /// No adapter: no GPU driver and no software rasteriser.
    #[error(
        "no graphics adapter found ({0}). On a machine without a GPU install a software \
         renderer; on Debian or Ubuntu: {SOFTWARE_ADAPTER_PACKAGES}"
    )]
    NoAdapter(String),
    /// The device could not be created.
    #[error("cannot create the graphics device: {0}")]
    Device(String),
    /// Reading the frame back failed.
    #[error("cannot read the rendered frame back: {0}")]
    Readback(String),
    /// A wgpu validation or out-of-memory error.
    #[error("rendering failed: {0}")]
    Gpu(String),
}

/// An adapter, device and queue.
pub struct Gpu {
    /// The instance (kept for surfaces).
    pub instance: wgpu::Instance,
    /// The adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

impl Gpu {
    /// A device with no surface. Honours `WGPU_BACKEND` and related variables.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn headless() -> Result<Self, RenderError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle().with_env());
        Self::from_instance(instance, None)
    }

    /// A device for `instance`, compatible with `surface` when given (blocks until it exists).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn from_instance(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Self, RenderError> {
        pollster::block_on(Self::from_instance_async(instance, surface))
    }

    /// A device for `instance`, compatible with `surface` when given. The limits are the
    /// downlevel defaults (WebGL2's where the adapter is a WebGL2 context) raised to the
    /// adapter's resolution.
    pub async fn from_instance_async(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Self, RenderError> {
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                compatible_surface: surface,
                force_fallback_adapter: false,
                apply_limit_buckets: false,
            })
            .await
            .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let base =
            if cfg!(target_arch = "wasm32") && adapter.get_info().backend == wgpu::Backend::Gl {
                wgpu::Limits::downlevel_webgl2_defaults()
            } else {
                wgpu::Limits::downlevel_defaults()
            };
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("ballpass"),
                required_features: wgpu::Features::empty(),
                required_limits: base.using_resolution(adapter.limits()),
                experimental_features: wgpu::ExperimentalFeatures::default(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            })
            .await
            .map_err(|e| RenderError::Device(e.to_string()))?;
        Ok(Self {
            instance,
            adapter,
            device,
            queue,
        })
    }

    /// "name (backend, type)" of the adapter.
    pub fn adapter_summary(&self) -> String {
        let i = self.adapter.get_info();
        format!("{} ({:?}, {:?})", i.name, i.backend, i.device_type)
    }
}
