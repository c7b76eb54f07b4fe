//! The window: winit events, the surface ([`WindowSurface`]) and the shared frame path
//! ([`FrameRenderer`]).
//!
//! Robustness: a zero-sized (minimised) window skips rendering; an outdated surface is
//! reconfigured and a lost one recreated; a missing adapter ends the program with the same
//! message as `ballpass render`; the physics and sweeps run off this thread.

use std::path::PathBuf;
use web_time::Instant;

use egui_wgpu::wgpu;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::WindowId;

use super::controller::Controller;
use super::surface::WindowSurface;
#[cfg(not(target_arch = "wasm32"))]
use crate::export::png::write_png;
use crate::frame::FrameRenderer;
#[cfg(not(target_arch = "wasm32"))]
use crate::render::readback::{Readback, target_texture};
use crate::render::renderer::{default_msaa_4x, default_scene_scale};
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
    surface: WindowSurface,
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
    /// The frame rate shown, updated twice a second (a number changing every frame is
    /// unreadable, and redraws the top bar every frame: see `frame::cache`), and when.
    fps_shown: (f32, Instant),
    /// Frame times, for the line printed at the end of a scripted run.
    frame_times: Vec<f32>,
    /// Per frame, ms: tick (the animated simulation), acquire (waits for a free swapchain
    /// image: the GPU), panel data and input, layout, tessellate, encode and submit, present.
    stage_sums: Vec<[f64; 7]>,
    save_state: Box<dyn FnMut(&crate::ui::UiState)>,
    /// The 3D view's internal resolution scale; `None`: the adapter's default
    /// ([`crate::render::renderer::default_scene_scale`]).
    pub scene_scale: Option<f32>,
    /// The browser's device, being created (it cannot be waited for).
    #[cfg(target_arch = "wasm32")]
    pending: std::rc::Rc<std::cell::RefCell<Option<anyhow::Result<Gfx>>>>,
    /// Frames presented.
    frames: u64,
    /// The settings as last saved (the browser saves them when they change).
    #[cfg(target_arch = "wasm32")]
    saved: (String, Instant),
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
            fps_shown: (0.0, Instant::now()),
            frame_times: Vec::new(),
            stage_sums: Vec::new(),
            save_state,
            scene_scale: None,
            #[cfg(target_arch = "wasm32")]
            pending: Default::default(),
            frames: 0,
            #[cfg(target_arch = "wasm32")]
            saved: (String::new(), Instant::now()),
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn init(&mut self, el: &ActiveEventLoop) -> anyhow::Result<Gfx> {
        let surface = WindowSurface::open(el, "ballpass — polymer hybrid ball bearing")?;
        Ok(gfx_for(surface, self.scene_scale))
    }

    /// Starts creating the browser's device for the page's canvas; [`App::poll_pending`]
    /// collects it.
    #[cfg(target_arch = "wasm32")]
    fn init(&mut self, el: &ActiveEventLoop) -> anyhow::Result<()> {
        use winit::platform::web::WindowAttributesExtWebSys;
        let canvas = crate::web::canvas()
            .ok_or_else(|| anyhow::anyhow!("the page has no canvas #{}", crate::web::CANVAS_ID))?;
        let attrs = winit::window::Window::default_attributes()
            .with_canvas(Some(canvas.clone()))
            .with_prevent_default(true)
            .with_focusable(true);
        let window = std::sync::Arc::new(el.create_window(attrs)?);
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL;
        if crate::web::hook::backend_request().as_deref() == Some("webgl2") {
            desc.backends = wgpu::Backends::GL;
        }
        let slot = std::rc::Rc::clone(&self.pending);
        let scene_scale = self.scene_scale;
        wasm_bindgen_futures::spawn_local(async move {
            if desc.backends.contains(wgpu::Backends::BROWSER_WEBGPU)
                && !wgpu::util::is_browser_webgpu_supported().await
            {
                desc.backends.remove(wgpu::Backends::BROWSER_WEBGPU);
            }
            if !desc.backends.contains(wgpu::Backends::BROWSER_WEBGPU) {
                crate::web::prepare_webgl2_context(&canvas);
            }
            let instance = wgpu::Instance::new(desc);
            let r = WindowSurface::with_window(window, instance)
                .await
                .map(|s| gfx_for(s, scene_scale));
            *slot.borrow_mut() = Some(r);
        });
        Ok(())
    }

    /// Takes the browser's device once it exists.
    #[cfg(target_arch = "wasm32")]
    fn poll_pending(&mut self) {
        if self.gfx.is_some() {
            return;
        }
        let Some(r) = self.pending.borrow_mut().take() else {
            return;
        };
        match r {
            Ok(mut g) => {
                // Resizes reported while the device was being created were not applied.
                let size = g.surface.window.inner_size();
                g.surface.resize(size.width, size.height);
                let info = g.surface.gpu.adapter.get_info();
                crate::web::hook::update(|h| {
                    h.backend = match info.backend {
                        wgpu::Backend::BrowserWebGpu => "webgpu".into(),
                        wgpu::Backend::Gl => "webgl2".into(),
                        b => format!("{b:?}").to_lowercase(),
                    };
                    h.adapter = info.name.clone();
                    h.present = if g.surface.draws_into_canvas() {
                        "canvas".into()
                    } else {
                        "copy".into()
                    };
                });
                web_sys::console::log_1(
                    &format!("ballpass: {}", g.surface.gpu.adapter_summary()).into(),
                );
                g.surface.window.request_redraw();
                self.gfx = Some(g);
            }
            Err(e) => {
                let msg = format!("ballpass cannot draw: {e:#}");
                web_sys::console::error_1(&msg.clone().into());
                crate::web::hook::update(|h| h.error = Some(msg));
            }
        }
    }
}

/// The frame renderer and egui's input state for a window's surface.
fn gfx_for(surface: WindowSurface, scene_scale: Option<f32>) -> Gfx {
    {
        let msaa = default_msaa_4x(&surface.gpu.adapter);
        let scene_scale_asked = scene_scale;
        let scene_scale = scene_scale.unwrap_or_else(|| default_scene_scale(&surface.gpu.adapter));
        let mut frame =
            FrameRenderer::new(&surface.gpu.device, surface.format(), msaa, scene_scale);
        frame.set_flip_y(surface.draws_into_canvas());
        frame.set_target_keeps_pixels(surface.draws_into_canvas());
        // The 3D view straight into the canvas, unless a link asked for its internal
        // resolution (`scene_scale`, which only the offscreen view has).
        frame.set_scene_direct(surface.draws_into_canvas() && scene_scale_asked.is_none());
        let egui_state = egui_winit::State::new(
            frame.ctx.clone(),
            egui::ViewportId::ROOT,
            &surface.window,
            Some(surface.window.scale_factor() as f32),
            None,
            Some(surface.gpu.device.limits().max_texture_dimension_2d as usize),
        );
        Gfx {
            surface,
            frame,
            egui_state,
        }
    }
}

impl App {
    /// One frame: advance the simulation, lay out the panels, paint them into the surface's
    /// next texture (and, for a screenshot, into an offscreen one), present, act on the input.
    fn redraw(&mut self, el: &ActiveEventLoop) {
        let dt = self.frame_clock();
        let t_tick = Instant::now();
        #[cfg(target_arch = "wasm32")]
        self.web_inputs();
        self.controller.tick(dt);
        self.run_script();
        let script_shot = self.pending_script_shot();
        let shot_path = self.screenshot_path();
        let Some(g) = &mut self.gfx else { return };
        let t_acquire = Instant::now();
        let texture = match g.surface.acquire() {
            Ok(Some(t)) => t,
            Ok(None) => return,
            Err(e) => {
                self.controller.set_error(e);
                return;
            }
        };
        let t_data = Instant::now();
        let input = g.egui_state.take_egui_input(&g.surface.window);
        if self.fps_shown.1.elapsed().as_secs_f32() >= 0.5 {
            self.fps_shown = (self.fps, Instant::now());
        }
        let data = self.controller.panel_data(Some(self.fps_shown.0));
        let (out, actions) = g.frame.layout(input, &mut self.controller.state, &data);
        g.egui_state
            .handle_platform_output(&g.surface.window, out.platform_output.clone());
        let shot = self.controller.take_screenshot_request()
            || actions.contains(&UiAction::Screenshot)
            || script_shot;
        #[cfg(target_arch = "wasm32")]
        let _ = &shot_path;
        #[cfg(not(target_arch = "wasm32"))]
        if shot {
            let path = shot_path;
            match screenshot(g, &out, &path) {
                Ok(()) => self
                    .controller
                    .set_status(format!("screenshot written to {}", path.display())),
                Err(e) => self
                    .controller
                    .set_error(format!("screenshot failed: {e:#}")),
            }
            if self.script.is_some() {
                println!("screenshot written to {}", path.display());
            }
        }
        let size = g.surface.size();
        // The browser's WebGL2 canvas allows no COPY_DST, so every panel is drawn every frame
        // there. Painting through a copyable stand-in texture (so that the kept panels apply)
        // was tried and measured slower: 7.4-8.0 against 9.8-10.0 frames/s, since at that rate
        // every panel has new data each frame anyway and the copy is one more full-screen pass.
        g.frame.paint(
            &g.surface.gpu.device,
            &g.surface.gpu.queue,
            texture.texture(),
            size,
            out,
            None,
        );
        let t_present = Instant::now();
        g.surface.present(texture);
        self.frames += 1;
        #[cfg(target_arch = "wasm32")]
        if shot {
            // The canvas still holds this frame until the task ends.
            match crate::web::files::download_canvas("ballpass.png") {
                Ok(()) => self
                    .controller
                    .set_status("screenshot: ballpass.png (download)".into()),
                Err(e) => self.controller.set_error(format!("screenshot failed: {e}")),
            }
        }
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        let end = Instant::now();
        let st = g.frame.stages;
        self.stage_sums.push([
            ms(t_tick, t_acquire),
            ms(t_acquire, t_data),
            ms(t_data, t_present) - st.layout_ms - st.tessellate_ms - st.encode_ms,
            st.layout_ms,
            st.tessellate_ms,
            st.encode_ms,
            ms(t_present, end),
        ]);
        g.surface.window.request_redraw();
        #[cfg(target_arch = "wasm32")]
        self.web_outputs(&data);
        if shot && self.script.is_some() {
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

    /// The page's commands (`window.ballpass`) and the files its dialogs have read.
    #[cfg(target_arch = "wasm32")]
    fn web_inputs(&mut self) {
        use crate::web::hook::HookCommand;
        for c in crate::web::hook::take_commands() {
            match c {
                HookCommand::SetTargetRpm(r) => {
                    let (lo, hi) = crate::scenario::params::speed_editor_range_rpm();
                    if r.is_finite() && (lo..=hi).contains(&r) {
                        self.controller.handle(UiAction::SetTargetRpm(r));
                    } else {
                        self.controller
                            .set_error(format!("set_target_rpm({r}): must be in [{lo}, {hi}] rpm"));
                    }
                }
                HookCommand::Diagnose => self.controller.handle(UiAction::DiagnoseSimulation),
                HookCommand::OpenMeasured => self.controller.handle(UiAction::OpenMeasured),
                HookCommand::SetListen(on) => self.controller.state.listen = on,
                HookCommand::RecordClip => self.controller.handle(UiAction::RecordClip),
                HookCommand::StartSweep(from_rpm, to_rpm, step_rpm) => {
                    self.controller.handle(UiAction::StartSweep {
                        from_rpm,
                        to_rpm,
                        step_rpm,
                        mode: crate::ui::SweepMode::Independent,
                    })
                }
            }
        }
        use crate::web::files::Purpose;
        for (purpose, name, bytes) in crate::web::files::take_opened() {
            match (purpose, bytes) {
                (Purpose::Record, Ok(b)) => self.controller.open_measured_bytes(&name, b),
                (Purpose::Scenario, Ok(b)) => match String::from_utf8(b) {
                    Ok(t) => self.controller.open_text(&name, &t),
                    Err(e) => self.controller.set_error(format!(
                        "{name}: not text (not UTF-8 at byte {})",
                        e.utf8_error().valid_up_to()
                    )),
                },
                (_, Err(e)) => self.controller.set_error(e),
            }
        }
    }

    /// Publishes the frame's state to the page and saves the settings when they changed (at
    /// most once a second: the browser gives no reliable moment to save at the end).
    #[cfg(target_arch = "wasm32")]
    fn web_outputs(&mut self, data: &crate::ui::PanelData) {
        let frames = self.frames;
        let fps = f64::from(self.fps);
        let recent = &self.stage_sums[self.stage_sums.len().saturating_sub(60)..];
        let stages: Vec<f64> = (0..7)
            .map(|i| recent.iter().map(|s| s[i]).sum::<f64>() / recent.len().max(1) as f64)
            .collect();
        let cache = self.gfx.as_ref().map_or((false, 0.0), |g| {
            let (redraws, cached) = g.frame.panel_redraws();
            (
                g.surface.usage().contains(wgpu::TextureUsages::COPY_DST)
                    || g.surface.draws_into_canvas(),
                redraws as f64 / cached.max(1) as f64,
            )
        });
        let counts = self.gfx.as_ref().map_or((0, 0, 0), |g| {
            let s = &g.frame.stages;
            (s.primitives, s.vertices, s.indices)
        });
        let state = &self.controller.state;
        crate::web::hook::update(|h| {
            h.preset = state.preset.clone();
            h.rpm = data.rpm_now;
            h.target_rpm = state.target_rpm();
            h.bpf_hz = data.frequencies.map_or(0.0, |f| f.bpf_hz);
            h.frames_drawn = frames;
            h.fps = fps;
            h.error = data.error.clone();
            h.status = data.status.clone();
            h.job_progress = data.sweep_progress.or(data.bifurcation_progress);
            h.waterfall_rows = data.waterfall.rows.len();
            h.stages_ms = stages;
            h.panel_cache = cache;
            h.egui_counts = counts;
            h.recording_s = data.recording_s;
            h.clip = crate::web::record::last_clip().and_then(Result::ok);
            if h.first_frame_ms.is_none() {
                h.first_frame_ms = web_sys::window()
                    .and_then(|w| w.performance())
                    .map(|p| p.now());
            }
        });
        if self.saved.1.elapsed().as_secs_f32() >= 1.0 {
            self.saved.1 = Instant::now();
            if let Ok(text) = serde_json::to_string(&self.controller.state)
                && text != self.saved.0
            {
                (self.save_state)(&self.controller.state);
                self.saved.0 = text;
            }
        }
    }

    /// Seconds since the last frame; updates the frame rate.
    fn frame_clock(&mut self) -> f64 {
        let now = Instant::now();
        let dt = (now - self.last_frame).as_secs_f64();
        self.last_frame = now;
        if dt > 0.0 {
            self.fps = 0.9 * self.fps + 0.1 * (1.0 / dt as f32);
            self.frame_times.push(dt as f32);
        }
        dt
    }

    fn screenshot_path(&self) -> PathBuf {
        match &self.script {
            Some(s) => s.screenshot.clone(),
            None => PathBuf::from(format!(
                "ballpass-{}.png",
                web_time::SystemTime::now()
                    .duration_since(web_time::UNIX_EPOCH)
                    .map(|d| d.as_secs())
                    .unwrap_or(0)
            )),
        }
    }

    fn run_script(&mut self) {
        let Some(s) = &self.script else { return };
        let t0 = *self.started.get_or_insert_with(Instant::now);
        let t = t0.elapsed().as_secs_f64();
        if !self.script_changed && t >= s.after_s {
            self.script_changed = true;
            let rpm = s.rpm;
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
            let k = self.stage_sums.len().saturating_sub(5).max(1) as f64;
            let m: Vec<f64> = (0..7)
                .map(|i| self.stage_sums.iter().skip(5).map(|s| s[i]).sum::<f64>() / k)
                .collect();
            let (redraws, cached) = self
                .gfx
                .as_ref()
                .map_or((0, 0), |g| g.frame.panel_redraws());
            println!(
                "stages (ms): tick {:.1}, acquire {:.1}, data and input {:.1}, layout {:.1}, \
                 tessellate {:.1}, encode and submit {:.1}, present {:.1}; {cached} paints \
                 through the kept panels, {:.2} regions drawn a paint",
                m[0],
                m[1],
                m[2],
                m[3],
                m[4],
                m[5],
                m[6],
                redraws as f64 / cached.max(1) as f64
            );
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
/// A screenshot is the same frame painted a second time into an offscreen texture and read
/// back, the headless path; the surface itself needs no COPY_SRC.
fn screenshot(g: &mut Gfx, out: &egui::FullOutput, path: &std::path::Path) -> anyhow::Result<()> {
    let gpu = &g.surface.gpu;
    let size = g.surface.size();
    let format = g.surface.format();
    let target = target_texture(&gpu.device, size, format);
    let r = Readback::new(&gpu.device, size);
    let mut again = out.clone();
    // Textures are freed by the surface's paint, not twice.
    again.textures_delta.free.clear();
    let mut copy = |enc: &mut wgpu::CommandEncoder| r.copy(enc, &target);
    g.frame.paint(
        &gpu.device,
        &gpu.queue,
        &target,
        size,
        again,
        Some(&mut copy),
    );
    let bgra = matches!(
        format,
        wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
    );
    let mut px = r.read(&gpu.device)?;
    if bgra {
        px.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
    }
    write_png(path, size, &px)
}

impl ApplicationHandler for App {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        #[cfg(target_arch = "wasm32")]
        if let Err(e) = self.init(el) {
            let msg = format!("ballpass cannot start: {e:#}");
            web_sys::console::error_1(&msg.clone().into());
            crate::web::hook::update(|h| h.error = Some(msg));
        }
        #[cfg(not(target_arch = "wasm32"))]
        match self.init(el) {
            Ok(g) => {
                g.surface.window.request_redraw();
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
            let resp = g.egui_state.on_window_event(&g.surface.window, &event);
            if resp.repaint {
                g.surface.window.request_redraw();
            }
        }
        match event {
            WindowEvent::CloseRequested => {
                (self.save_state)(&self.controller.state);
                el.exit();
            }
            WindowEvent::Resized(size) => {
                if let Some(g) = &mut self.gfx {
                    g.surface.resize(size.width, size.height);
                    g.surface.window.request_redraw();
                }
            }
            WindowEvent::RedrawRequested => self.redraw(el),
            _ => {}
        }
    }

    fn about_to_wait(&mut self, el: &ActiveEventLoop) {
        #[cfg(target_arch = "wasm32")]
        self.poll_pending();
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(sig) = crate::export::interrupt::quit_requested() {
            (self.save_state)(&self.controller.state);
            let name = if sig == 2 { "SIGINT" } else { "SIGTERM" };
            println!("ended by {name}: settings saved");
            el.exit();
            return;
        }
        // In the page, frames come from the browser's animation frames (`request_redraw` is a
        // requestAnimationFrame there), so the loop waits between them: `Poll` made winit post
        // a task after each one at once, and that loop of tasks, abort controllers and their
        // garbage took most of the main thread (profiled: of 4.1 s, 0.8 s in `abort`, 0.55 s
        // in the garbage collector, 0.4 s in `postTask`; 11.8 frames/s, 16.4 with `Wait`). It
        // polls until the device, created asynchronously, is there.
        #[cfg(target_arch = "wasm32")]
        let flow = if self.gfx.is_some() {
            ControlFlow::Wait
        } else {
            ControlFlow::Poll
        };
        #[cfg(not(target_arch = "wasm32"))]
        let flow = ControlFlow::Poll;
        el.set_control_flow(flow);
        if let Some(g) = &self.gfx
            && !g.surface.is_minimised()
        {
            g.surface.window.request_redraw();
        }
    }
}

/// Runs the event loop in the page: returns at once, the browser drives the frames.
#[cfg(target_arch = "wasm32")]
pub fn run(app: App) -> anyhow::Result<()> {
    use winit::platform::web::EventLoopExtWebSys;
    let el = EventLoop::new().map_err(|e| anyhow::anyhow!("cannot start the event loop: {e}"))?;
    el.spawn_app(app);
    Ok(())
}

/// Runs the event loop until the window closes.
#[cfg(not(target_arch = "wasm32"))]
pub fn run(mut app: App) -> anyhow::Result<()> {
    let el = EventLoop::new().map_err(|e| {
        anyhow::anyhow!(
            "cannot open a window ({}): is there a display? (set DISPLAY, run under \
             `xvfb-run`, or use `ballpass render` to draw frames without one)",
            without_location(&e.to_string())
        )
    })?;
    el.run_app(&mut app)?;
    if let Some(e) = app.fatal.take() {
        return Err(e);
    }
    Ok(())
}

#[cfg(not(target_arch = "wasm32"))]
/// winit's "os error at /path/to/winit/src/…/mod.rs:765: message" without the source location
/// (a path inside the build machine's cargo registry means nothing to a user).
fn without_location(msg: &str) -> String {
    let Some(i) = msg.find("os error at ") else {
        return msg.trim_end_matches('.').to_string();
    };
    let rest = &msg[i + "os error at ".len()..];
    // The location ends at the first ": " after ".rs:LINE".
    let after = rest
        .find(".rs:")
        .and_then(|j| rest[j..].find(": ").map(|k| j + k + 2))
        .map_or(rest, |k| &rest[k..]);
    format!("{}{}", &msg[..i], after.trim_end_matches('.'))
}

#[cfg(test)]
mod tests {
    #[test]
    fn window_errors_hide_the_source_location() {
        let m = "os error at /root/.cargo/registry/src/index.crates.io-1/winit-0.30.13/src/platform_impl/linux/mod.rs:765: neither WAYLAND_DISPLAY nor WAYLAND_SOCKET nor DISPLAY is set.";
        assert_eq!(
            super::without_location(m),
            "neither WAYLAND_DISPLAY nor WAYLAND_SOCKET nor DISPLAY is set"
        );
    }
}
