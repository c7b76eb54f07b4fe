//! The window: winit events, a wgpu surface, and the shared frame path ([`FrameRenderer`]).
//!
//! Robustness: a zero-sized (minimised) window skips rendering; an outdated surface is
//! reconfigured and a lost one recreated; a missing adapter ends the program with the same
//! message as `ballpass render`; the physics and sweeps run off this thread.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use egui_wgpu::wgpu;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

use super::controller::Controller;
use crate::frame::FrameRenderer;
use crate::headless::write_png;
use crate::render::readback::{Readback, target_texture};
use crate::render::renderer::default_msaa_4x;
use crate::render::{Gpu, RenderError};
use crate::ui::UiAction;

/// A scripted run for smoke tests: change the speed after a delay, then screenshot and exit.
#[derive(Debug, Clone)]
pub struct Script {
    /// Seconds after the first frame at which to change the speed.
    pub after_s: f64,
    /// The new speed, rpm.
    pub rpm: f64,
    /// Seconds after the change at which to write the screenshot and exit.
    pub then_s: f64,
    /// Where.
    pub screenshot: PathBuf,
}

struct Gfx {
    window: Arc<Window>,
    gpu: Gpu,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    frame: FrameRenderer,
    egui_state: egui_winit::State,
}

/// The winit application.
pub struct App {
    controller: Controller,
    gfx: Option<Gfx>,
    /// A fatal error (no adapter, no window) that ends the run.
    pub fatal: Option<anyhow::Error>,
    script: Option<Script>,
    started: Option<Instant>,
    script_changed: bool,
    last_frame: Instant,
    fps: f32,
    /// Frame times of the last second, for the benchmark line printed on exit.
    frame_times: Vec<f32>,
    save_state: Box<dyn FnMut(&crate::ui::UiState)>,
}

impl App {
    /// An app around `controller`; `save_state` is called on exit.
    pub fn new(
        controller: Controller,
        script: Option<Script>,
        save_state: Box<dyn FnMut(&crate::ui::UiState)>,
    ) -> Self {
        Self {
            controller,
            gfx: None,
            fatal: None,
            script,
            started: None,
            script_changed: false,
            last_frame: Instant::now(),
            fps: 0.0,
            frame_times: Vec::new(),
            save_state,
        }
    }

    fn init(&mut self, el: &ActiveEventLoop) -> anyhow::Result<Gfx> {
        let attrs = Window::default_attributes()
            .with_title("ballpass — polymer hybrid ball bearing")
            .with_inner_size(winit::dpi::LogicalSize::new(1280.0, 720.0));
        let window = Arc::new(el.create_window(attrs)?);
        let instance = wgpu::Instance::new(
            wgpu::InstanceDescriptor::new_with_display_handle(Box::new(el.owned_display_handle()))
                .with_env(),
        );
        let surface = instance
            .create_surface(Arc::clone(&window))
            .map_err(|e| RenderError::NoAdapter(format!("cannot create a surface: {e}")))?;
        let gpu = Gpu::from_instance(instance, Some(&surface))?;
        let caps = surface.get_capabilities(&gpu.adapter);
        // egui wants a gamma-space (non-sRGB) target.
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| RenderError::NoAdapter("the surface supports no format".into()))?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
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
        let msaa = default_msaa_4x(&gpu.adapter);
        let frame = FrameRenderer::new(&gpu.device, format, msaa);
        let egui_state = egui_winit::State::new(
            frame.ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(gpu.device.limits().max_texture_dimension_2d as usize),
        );
        Ok(Gfx {
            window,
            gpu,
            surface,
            config,
            frame,
            egui_state,
        })
    }

    fn redraw(&mut self, el: &ActiveEventLoop) {
        let now = Instant::now();
        let dt = (now - self.last_frame).as_secs_f64();
        self.last_frame = now;
        if dt > 0.0 {
            self.fps = 0.9 * self.fps + 0.1 * (1.0 / dt as f32);
            self.frame_times.push(dt as f32);
        }
        self.controller.tick(dt);
        self.run_script(el);
        let shot_path = self.screenshot_path();
        let script_shot = self.pending_script_shot();
        let Some(g) = &mut self.gfx else { return };
        if g.config.width == 0 || g.config.height == 0 {
            return; // minimised
        }
        let texture = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated => {
                g.surface.configure(&g.gpu.device, &g.config);
                return;
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                match g.gpu.instance.create_surface(Arc::clone(&g.window)) {
                    Ok(s) => {
                        s.configure(&g.gpu.device, &g.config);
                        g.surface = s;
                    }
                    Err(e) => self
                        .controller
                        .set_error(format!("the window surface was lost: {e}")),
                }
                return;
            }
            _ => return, // timeout, occluded, validation: skip this frame
        };
        let input = g.egui_state.take_egui_input(&g.window);
        let data = self.controller.panel_data(Some(self.fps));
        let (out, actions) = g.frame.layout(input, &mut self.controller.state, &data);
        g.egui_state
            .handle_platform_output(&g.window, out.platform_output.clone());
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let size = [g.config.width, g.config.height];
        let shot = self.controller.take_screenshot_request()
            || actions.contains(&UiAction::Screenshot)
            || script_shot;
        // A screenshot is the same frame painted a second time into an offscreen texture and
        // read back, the headless path; the surface itself needs no COPY_SRC.
        let mut exit_after = false;
        if shot {
            let path = shot_path;
            let target = target_texture(&g.gpu.device, size, g.config.format);
            let target_view = target.create_view(&wgpu::TextureViewDescriptor::default());
            let r = Readback::new(&g.gpu.device, size);
            let mut again = out.clone();
            // Textures are freed by the surface's paint below, not twice.
            again.textures_delta.free.clear();
            let mut copy = |enc: &mut wgpu::CommandEncoder| r.copy(enc, &target);
            g.frame.paint(
                &g.gpu.device,
                &g.gpu.queue,
                &target_view,
                size,
                again,
                Some(&mut copy),
            );
            let bgra = matches!(
                g.config.format,
                wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
            );
            match r
                .read(&g.gpu.device)
                .map_err(anyhow::Error::from)
                .and_then(|mut px| {
                    if bgra {
                        px.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
                    }
                    write_png(&path, size, &px)
                }) {
                Ok(()) => self
                    .controller
                    .set_status(format!("screenshot written to {}", path.display())),
                Err(e) => self
                    .controller
                    .set_error(format!("screenshot failed: {e:#}")),
            }
            if self.script.is_some() {
                println!("screenshot written to {}", path.display());
                exit_after = true;
            }
        }
        g.frame
            .paint(&g.gpu.device, &g.gpu.queue, &view, size, out, None);
        g.gpu.queue.present(texture);
        g.window.request_redraw();
        if exit_after {
            self.print_frame_stats();
            (self.save_state)(&self.controller.state);
            el.exit();
        }
        for a in actions {
            if a != UiAction::Screenshot {
                self.controller.handle(a);
            }
        }
    }

    fn screenshot_path(&self) -> PathBuf {
        match &self.script {
            Some(s) => s.screenshot.clone(),
            None => PathBuf::from(format!(
                "ballpass-{}.png",
                std::time::SystemTime::now()
                    .duration_since(std::time::UNIX_EPOCH)
                    .map(|d| d.as_secs())
                    .unwrap_or(0)
            )),
        }
    }

    fn run_script(&mut self, _el: &ActiveEventLoop) {
        let Some(s) = &self.script else { return };
        let t0 = *self.started.get_or_insert_with(Instant::now);
        let t = t0.elapsed().as_secs_f64();
        if !self.script_changed && t >= s.after_s {
            self.script_changed = true;
            let rpm = s.rpm;
            self.controller.state.target_rpm = rpm;
            self.controller.handle(UiAction::SetTargetRpm(rpm));
        }
    }

    fn pending_script_shot(&self) -> bool {
        match (&self.script, self.started) {
            (Some(s), Some(t0)) => {
                self.script_changed && t0.elapsed().as_secs_f64() >= s.after_s + s.then_s
            }
            _ => false,
        }
    }

    fn print_frame_stats(&self) {
        let n = self.frame_times.len();
        if n > 10 {
            // Skip the first frames (shader compilation).
            let steady = &self.frame_times[5..];
            let mean = steady.iter().sum::<f32>() / steady.len() as f32;
            println!(
                "frames: {n}, mean frame time {:.1} ms ({:.1} frames/s) after the first 5",
                mean * 1e3,
                1.0 / mean
            );
        }
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        match self.init(el) {
            Ok(g) => {
                g.window.request_redraw();
                self.gfx = Some(g);
            }
            Err(e) => {
                self.fatal = Some(e);
                el.exit();
            }
        }
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if let Some(g) = &mut self.gfx {
            let resp = g.egui_state.on_window_event(&g.window, &event);
            if resp.repaint {
                g.window.request_redraw();
            }
        }
        match event {
            WindowEvent::CloseRequested => {
                (self.save_state)(&self.controller.state);
                el.exit();
            }
            WindowEvent::Resized(size) => {
                if let Some(g) = &mut self.gfx {
                    g.config.width = size.width;
                    g.config.height = size.height;
                    if size.width > 0 && size.height > 0 {
                        g.surface.configure(&g.gpu.device, &g.config);
                        g.window.request_redraw();
                    }
                }
            }
            WindowEvent::RedrawRequested => self.redraw(el),
            _ => {}
        }
    }

    fn about_to_wait(&mut self, el: &ActiveEventLoop) {
        el.set_control_flow(ControlFlow::Poll);
        if let Some(g) = &self.gfx
            && g.config.width > 0
            && g.config.height > 0
        {
            g.window.request_redraw();
        }
    }
}

/// Runs the event loop until the window closes.
pub fn run(mut app: App) -> anyhow::Result<()> {
    let el = EventLoop::new().map_err(|e| {
        anyhow::anyhow!(
            "cannot open a window ({e}): is there a display? (set DISPLAY, run under \
             `xvfb-run`, or use `ballpass render` to draw frames without one)"
        )
    })?;
    el.run_app(&mut app)?;
    if let Some(e) = app.fatal.take() {
        return Err(e);
    }
    Ok(())
}

/// AutoNoVsync unless `BALLPASS_VSYNC=1`: on a software rasteriser, vsync rounds a 25 ms
/// frame up to 33 ms and a 35 ms one to 50 ms.
fn present_mode() -> wgpu::PresentMode {
    if std::env::var("BALLPASS_VSYNC").as_deref() == Ok("1") {
        wgpu::PresentMode::AutoVsync
    } else {
        wgpu::PresentMode::AutoNoVsync
    }
}
