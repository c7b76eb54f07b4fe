//! The window's wgpu surface and its lifecycle, as wgpu's example framework keeps it: created
//! with the device, reconfigured on resize, skipped while minimised, reconfigured when outdated
//! and recreated when lost, so that a frame asks only for the next texture.

use std::sync::Arc;

use egui_wgpu::wgpu;
use winit::window::Window;

use super::platform;
use crate::render::{Gpu, RenderError};

/// A window, its device and its configured surface.
pub struct WindowSurface {
    /// The window.
    pub window: Arc<Window>,
    /// Adapter, device and queue.
    pub gpu: Gpu,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// The browser build on WebGL2: the canvas's own drawing buffer (WebGL's default
    /// framebuffer) as a texture, drawn into directly instead of the surface's texture, which
    /// wgpu's GL backend copies into the canvas at `present` (see [`canvas_texture`]).
    /// The page's WebGL canvas as a texture, drawn into directly (natively always None).
    canvas: Option<wgpu::Texture>,
}

/// What a frame draws into.
pub enum FrameTarget {
    /// The surface's next texture, shown by [`WindowSurface::present`].
    Surface(wgpu::SurfaceTexture),
    /// The page's canvas itself (WebGL2), which the browser shows when the frame's task ends;
    /// its rows count from the bottom ([`crate::frame::FrameRenderer::set_flip_y`]).
    /// The page's canvas (never natively).
    Canvas(wgpu::Texture),
}

impl FrameTarget {
    /// The texture to draw into.
    pub fn texture(&self) -> &wgpu::Texture {
        match self {
            Self::Surface(t) => &t.texture,
            Self::Canvas(t) => t,
        }
    }
}

impl WindowSurface {
    /// The surface, device and configuration for `window` on `instance` (the browser's
    /// path: WebGPU where the browser has it, else WebGL2).
    pub async fn with_window(
        window: Arc<Window>,
        instance: wgpu::Instance,
    ) -> anyhow::Result<Self> {
        let surface = instance
            .create_surface(Arc::clone(&window))
            .map_err(|e| RenderError::NoAdapter(format!("cannot create a surface: {e}")))?;
        let gpu = Gpu::from_instance_async(instance, Some(&surface)).await?;
        let caps = surface.get_capabilities(&gpu.adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| RenderError::NoAdapter("the surface supports no format".into()))?;
        let size = window.inner_size();
        let max = gpu.device.limits().max_texture_dimension_2d;
        // COPY_DST where the surface allows it: the kept panels are copied into each frame
        // (`frame::cache`); without it every panel is drawn every frame.
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
            | ((caps.usages | platform::surface_usages_beyond_caps(&gpu))
                & wgpu::TextureUsages::COPY_DST);
        let config = wgpu::SurfaceConfiguration {
            usage,
            format,
            width: size.width.clamp(1, max),
            height: size.height.clamp(1, max),
            present_mode: present_mode(),
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&gpu.device, &config);
        let canvas = platform::canvas_texture(&gpu, format, config.width, config.height);
        Ok(Self {
            window,
            gpu,
            surface,
            config,
            canvas,
        })
    }

    /// Whether frames draw into the page's canvas directly ([`FrameTarget::Canvas`]).
    pub fn draws_into_canvas(&self) -> bool {
        self.canvas.is_some()
    }

    /// The surface's texture usages.
    pub fn usage(&self) -> wgpu::TextureUsages {
        self.config.usage
    }

    /// The surface's texture format.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.config.format
    }

    /// The surface's size, pixels.
    pub fn size(&self) -> [u32; 2] {
        [self.config.width, self.config.height]
    }

    /// Whether the window has no area (minimised): nothing is drawn.
    pub fn is_minimised(&self) -> bool {
        self.config.width == 0 || self.config.height == 0
    }

    /// Follows a window resize (a zero size pauses drawing).
    pub fn resize(&mut self, width: u32, height: u32) {
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        self.config.width = width.min(max);
        self.config.height = height.min(max);
        if !self.is_minimised() {
            self.surface.configure(&self.gpu.device, &self.config);
            if self.canvas.is_some() {
                self.canvas = platform::canvas_texture(
                    &self.gpu,
                    self.config.format,
                    self.config.width,
                    self.config.height,
                );
            }
        }
    }

    /// The next texture to draw into; None when this frame is to be skipped (minimised, the
    /// surface outdated and now reconfigured, lost and now recreated, a timeout). An error is a
    /// surface that could not be recreated.
    pub fn acquire(&mut self) -> Result<Option<FrameTarget>, String> {
        if self.is_minimised() {
            return Ok(None);
        }
        if let Some(t) = &self.canvas {
            return Ok(Some(FrameTarget::Canvas(t.clone())));
        }
        match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => Ok(Some(FrameTarget::Surface(t))),
            wgpu::CurrentSurfaceTexture::Outdated => {
                self.surface.configure(&self.gpu.device, &self.config);
                Ok(None)
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                let s = self
                    .gpu
                    .instance
                    .create_surface(Arc::clone(&self.window))
                    .map_err(|e| format!("the window surface was lost: {e}"))?;
                s.configure(&self.gpu.device, &self.config);
                self.surface = s;
                Ok(None)
            }
            _ => Ok(None),
        }
    }

    /// Shows a drawn frame (the canvas shows itself when the frame's task ends).
    pub fn present(&self, target: FrameTarget) {
        match target {
            FrameTarget::Surface(t) => self.gpu.queue.present(t),
            FrameTarget::Canvas(_) => {}
        }
    }
}

/// AutoNoVsync unless `BALLPASS_VSYNC=1`: on a software rasteriser, vsync rounds a 25 ms
/// frame up to 33 ms and a 35 ms one to 50 ms.
fn present_mode() -> wgpu::PresentMode {
    if platform::BROWSER_PACES_FRAMES {
        // The browser paces the canvas itself.
        wgpu::PresentMode::AutoVsync
    } else if std::env::var("BALLPASS_VSYNC").as_deref() == Ok("1") {
        wgpu::PresentMode::AutoVsync
    } else {
        wgpu::PresentMode::AutoNoVsync
    }
}
