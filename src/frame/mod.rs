//! One frame of the whole program (3D view and panels) drawn into a texture view: the path the
//! window and the headless renderer share. The window feeds it winit's input and a surface
//! texture; the headless renderer ([`headless`]) feeds it a fixed-size input and an offscreen
//! texture; [`job`] renders a scenario's frames offscreen (`ballpass render`).

use egui_wgpu::wgpu;

use crate::render::bridge;
use crate::ui::{self, PanelData, PlotCache, UiAction, UiState};

pub mod cache;
#[cfg(not(target_arch = "wasm32"))]
pub mod headless;
#[cfg(not(target_arch = "wasm32"))]
pub mod job;

#[cfg(not(target_arch = "wasm32"))]
pub use headless::Headless;

/// Where the last frame's CPU time went, ms (for `ballpass bench --render` and the window's
/// frame report).
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
pub struct FrameStages {
    /// egui's layout of every panel (`Context::run`), the plots' data preparation included.
    pub layout_ms: f64,
    /// Tessellating egui's shapes into triangles.
    pub tessellate_ms: f64,
    /// Uploading textures and buffers, recording the 3D view's and egui's passes, submitting.
    pub encode_ms: f64,
    /// egui's clipped primitives drawn this frame (one draw call each).
    pub primitives: usize,
    /// Their vertices.
    pub vertices: usize,
    /// Their indices (three per triangle).
    pub indices: usize,
}

/// egui and its wgpu renderer, with the scene renderer installed as a paint callback resource.
pub struct FrameRenderer {
    /// The egui context.
    pub ctx: egui::Context,
    renderer: egui_wgpu::Renderer,
    cache: PlotCache,
    format: wgpu::TextureFormat,
    /// Frames drawn so far (the first is laid out twice: egui measures text on the first pass).
    frames: u64,
    /// Texture changes of the discarded measuring pass, uploaded with the next paint.
    pending: egui::TexturesDelta,
    /// The last frame's stage times.
    pub stages: FrameStages,
    /// The kept panels, with their own renderer (which gets every texture too).
    panel_cache: Option<cache::PanelCache>,
    /// Whether to keep panels between frames (for targets that can be copied into, or that
    /// keep their pixels: [`FrameRenderer::set_target_keeps_pixels`]).
    use_cache: bool,
    /// The panels kept in the target itself, when the target keeps its pixels between frames.
    in_place: Option<cache::InPlace>,
    /// Whether the 3D view is drawn straight into the target ([`Self::set_scene_direct`]).
    scene_direct: bool,
}

impl FrameRenderer {
    /// For a target of `format` on `device`; `msaa_4x` and `scene_scale` (the internal
    /// resolution's linear scale, [`crate::render::renderer::default_scene_scale`]) for the 3D
    /// view.
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        msaa_4x: bool,
        scene_scale: f32,
    ) -> Self {
        let ctx = egui::Context::default();
        ctx.set_visuals(egui::Visuals::dark());
        let mut renderer = egui_wgpu::Renderer::new(
            device,
            format,
            egui_wgpu::RendererOptions {
                dithering: false,
                ..Default::default()
            },
        );
        bridge::install(&mut renderer, device, format, msaa_4x, scene_scale);
        Self {
            ctx,
            renderer,
            cache: PlotCache::default(),
            format,
            frames: 0,
            pending: egui::TexturesDelta::default(),
            stages: FrameStages::default(),
            panel_cache: Some(cache::PanelCache::new(device, format)),
            use_cache: true,
            in_place: None,
            scene_direct: false,
        }
    }

    /// Whether the target's rows count from the bottom: WebGL's default framebuffer, which the
    /// browser build draws into directly (`app::surface`). egui and the 3D view's blit then
    /// flip their output so the picture is upright. The kept panels' own renderer draws into
    /// ordinary textures and is left as it is.
    pub fn set_flip_y(&mut self, on: bool) {
        self.renderer.set_flip_y(on);
        if let Some(r) = self
            .renderer
            .callback_resources
            .get_mut::<crate::render::renderer::SceneRenderer>()
        {
            r.set_flip_y(on);
        }
    }

    /// Whether every target this renderer paints is one texture that keeps its pixels from one
    /// frame to the next (the browser's canvas with `preserveDrawingBuffer`): then the panels
    /// are kept in it ([`cache::InPlace`]) and only what changed is drawn, where the target
    /// cannot be copied into.
    pub fn set_target_keeps_pixels(&mut self, on: bool) {
        self.in_place = on.then(cache::InPlace::default);
    }

    /// Whether the 3D view is drawn straight into the target, in a pass of its own before
    /// egui's, rather than into an offscreen texture that egui's pass copies
    /// ([`crate::render::renderer::SceneRenderer::render_direct`]; not with MSAA). The browser's
    /// WebGL2 canvas does: SwiftShader spent about as long on the copy as on the scene.
    pub fn set_scene_direct(&mut self, on: bool) {
        self.scene_direct = on;
    }

    /// The target format.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// Lays out the UI for `input` and returns egui's output and the user's actions.
    pub fn layout(
        &mut self,
        input: egui::RawInput,
        state: &mut UiState,
        data: &PanelData,
    ) -> (egui::FullOutput, Vec<UiAction>) {
        let mut cache = std::mem::take(&mut self.cache);
        let mut actions = Vec::new();
        let zoom = state.ui_scale;
        let out = self.layout_ui(input, zoom, &mut |ui, measuring| {
            if measuring {
                let _ = ui::draw(ui, &mut state.clone(), data, &mut cache);
            } else {
                actions = ui::draw(ui, state, data, &mut cache);
            }
        });
        self.cache = cache;
        (out, actions)
    }

    /// Lays out any UI `f` for `input` at `zoom` (points to pixels over the input's): the
    /// app's panels, or a figure (`ballpass diagnose --png`). `f`'s second argument is true
    /// for the first frame's measuring pass, whose output is discarded.
    pub fn layout_ui(
        &mut self,
        input: egui::RawInput,
        zoom: f32,
        f: &mut dyn FnMut(&mut egui::Ui, bool),
    ) -> egui::FullOutput {
        let zoom = zoom.clamp(0.5, 3.0);
        if self.frames == 0 {
            // `set_zoom_factor` takes effect at the end of a pass: the measuring pass would be
            // laid out at scale 1 and leave its rects (plot transforms, panel sizes) in memory.
            self.ctx.options_mut(|o| o.zoom_factor = zoom);
        } else {
            self.ctx.set_zoom_factor(zoom);
        }
        if self.frames == 0 {
            // First frame: a measuring pass, discarded (its textures are kept).
            let mut first = self.ctx.run_ui(input.clone(), |ui| f(ui, true));
            self.upload_textures_later(&mut first);
        }
        self.frames += 1;
        let t0 = web_time::Instant::now();
        let out = self.ctx.run_ui(input, |ui| f(ui, false));
        self.stages.layout_ms = t0.elapsed().as_secs_f64() * 1e3;
        out
    }

    fn upload_textures_later(&mut self, out: &mut egui::FullOutput) {
        self.pending.append(std::mem::take(&mut out.textures_delta));
    }

    /// Whether panels are kept between frames and drawn only when they change ([`cache`]; on
    /// by default, for targets that can be copied into).
    pub fn set_panel_cache(&mut self, on: bool) {
        self.use_cache = on;
    }

    /// The regions (0 top, 1 left, 2 right, 3 contact table, 4 bottom, 5 spectrum) drawn again
    /// in the last frame.
    pub fn last_panel_redraws(&self) -> Vec<usize> {
        if let Some(c) = &self.in_place {
            return c.last_redrawn.clone();
        }
        self.panel_cache
            .as_ref()
            .map_or_else(Vec::new, |c| c.last_redrawn.clone())
    }

    /// Panels drawn again and frames painted through the panel cache so far.
    pub fn panel_redraws(&self) -> (u64, u64) {
        if let Some(c) = &self.in_place {
            return (c.redraws, c.frames);
        }
        self.panel_cache
            .as_ref()
            .map_or((0, 0), |c| (c.redraws, c.frames))
    }

    /// The side panels' rectangles this frame (points), as the panels recorded them; the
    /// contact table's column (inside the bottom panel) is a region of its own.
    fn panel_rects(&self) -> Option<Vec<egui::Rect>> {
        use crate::ui::layout_ids as ids;
        self.ctx.data(|d| {
            [
                ids::TOP_PANEL,
                ids::LEFT_PANEL,
                ids::RIGHT_PANEL,
                ids::CONTACTS,
                ids::BOTTOM_PANEL,
                ids::SPECTRUM,
            ]
            .iter()
            .map(|k| d.get_temp::<egui::Rect>(egui::Id::unique(*k)))
            .collect()
        })
    }

    /// Paints `out` into `target` (`size_px` pixels) and submits.
    pub fn paint(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &wgpu::Texture,
        size_px: [u32; 2],
        mut out: egui::FullOutput,
        extra: Option<&mut dyn FnMut(&mut wgpu::CommandEncoder)>,
    ) -> wgpu::SubmissionIndex {
        let view = &target.create_view(&wgpu::TextureViewDescriptor::default());
        let mut delta = std::mem::take(&mut self.pending);
        delta.append(std::mem::take(&mut out.textures_delta));
        // Panels kept in the target itself where it keeps its pixels, else in a texture of
        // their own copied in where the target can be copied into.
        let in_place = self.use_cache && self.in_place.is_some();
        let cached =
            self.use_cache && !in_place && target.usage().contains(wgpu::TextureUsages::COPY_DST);
        // Both renderers get every texture (egui sends each one once).
        for (id, images) in &delta.set {
            for image in images {
                self.renderer.update_texture(device, queue, *id, image);
                if let Some(c) = &mut self.panel_cache {
                    c.renderer.update_texture(device, queue, *id, image);
                }
            }
        }
        // A texture set whole (new, resized, or replaced under its id) may change what kept
        // panels show; a patch (new glyphs added to the font atlas) leaves what was drawn as it
        // was, and a panel that uses the new glyphs has new vertices anyway.
        if delta
            .set
            .iter()
            .any(|(_, images)| images.iter().any(|i| i.pos.is_none()))
        {
            if let Some(c) = &mut self.panel_cache {
                c.invalidate();
            }
            if let Some(c) = &mut self.in_place {
                c.invalidate();
            }
        }
        let t0 = web_time::Instant::now();
        let ppp = out.pixels_per_point;
        let jobs = self.ctx.tessellate(std::mem::take(&mut out.shapes), ppp);
        let t1 = web_time::Instant::now();
        self.stages.tessellate_ms = (t1 - t0).as_secs_f64() * 1e3;
        self.stages.primitives = jobs.len();
        (self.stages.vertices, self.stages.indices) =
            jobs.iter().fold((0, 0), |(v, i), j| match &j.primitive {
                egui::epaint::Primitive::Mesh(m) => (v + m.vertices.len(), i + m.indices.len()),
                egui::epaint::Primitive::Callback(_) => (v, i),
            });
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: size_px,
            pixels_per_point: ppp,
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("ballpass frame"),
        });
        // The panels' colour: the side panels are drawn without a fill (see
        // `ui::panels::unfilled`); the 3D view covers the centre with its own background.
        let fill = self.ctx.global_style().visuals.panel_fill;
        let mut user = Vec::new();
        let panels = if cached || in_place {
            self.panel_rects()
        } else {
            None
        };
        let (live, load) = match (&mut self.panel_cache, panels) {
            (Some(c), Some(panels)) if cached => {
                let groups = cache::partition(&jobs, &panels);
                user = c.update_and_copy(
                    device,
                    queue,
                    &mut encoder,
                    target,
                    &jobs,
                    &groups,
                    &panels,
                    &screen,
                    fill,
                );
                let live: Vec<egui::ClippedPrimitive> = jobs
                    .iter()
                    .zip(&groups)
                    .filter(|(_, g)| g.is_none())
                    .map(|(j, _)| j.clone())
                    .collect();
                (live, wgpu::LoadOp::Load)
            }
            (_, Some(panels)) if in_place => {
                let groups = cache::partition(&jobs, &panels);
                let centre = centre_of(&panels, screen_points(&screen));
                match self
                    .in_place
                    .as_mut()
                    .map(|c| c.plan(&jobs, &groups, &panels, centre, &screen, fill))
                {
                    Some(cache::Plan::Over(list)) => (list, wgpu::LoadOp::Load),
                    _ => (jobs, clear(fill)),
                }
            }
            _ => (jobs, clear(fill)),
        };
        // The 3D view drawn straight into the target: its pass (in the callback's `prepare`,
        // recorded before egui's) clears the target when the frame is drawn whole, and egui's
        // pass keeps what it drew.
        let direct = self.scene_direct
            && live
                .iter()
                .any(|j| matches!(j.primitive, egui::epaint::Primitive::Callback(_)))
            && self
                .renderer
                .callback_resources
                .get::<crate::render::renderer::SceneRenderer>()
                .is_some_and(crate::render::renderer::SceneRenderer::can_draw_direct);
        let load = if direct {
            self.renderer.callback_resources.insert(bridge::Direct {
                view: view.clone(),
                format: target.format(),
                size: size_px,
                clear: match load {
                    wgpu::LoadOp::Clear(c) => Some(c),
                    _ => None,
                },
            });
            wgpu::LoadOp::Load
        } else {
            self.renderer.callback_resources.remove::<bridge::Direct>();
            load
        };
        user.extend(
            self.renderer
                .update_buffers(device, queue, &mut encoder, &live, &screen),
        );
        {
            let mut pass = color_pass(&mut encoder, "ballpass egui", view, load);
            self.renderer.render(&mut pass, &live, &screen);
        }
        if let Some(f) = extra {
            f(&mut encoder);
        }
        let index = queue.submit(user.into_iter().chain(std::iter::once(encoder.finish())));
        for id in &delta.free {
            self.renderer.free_texture(id);
            if let Some(c) = &mut self.panel_cache {
                c.renderer.free_texture(id);
            }
        }
        self.stages.encode_ms = t1.elapsed().as_secs_f64() * 1e3;
        index
    }
}

/// A clear to egui's panel colour `fill`.
fn clear(fill: egui::Color32) -> wgpu::LoadOp<wgpu::Color> {
    let f = fill.to_normalized_gamma_f32();
    wgpu::LoadOp::Clear(wgpu::Color {
        r: f64::from(f[0]),
        g: f64::from(f[1]),
        b: f64::from(f[2]),
        a: 1.0,
    })
}

/// The screen's rectangle in points.
fn screen_points(screen: &egui_wgpu::ScreenDescriptor) -> egui::Rect {
    let [w, h] = screen.size_in_pixels;
    let ppp = screen.pixels_per_point.max(1e-3);
    egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(w as f32 / ppp, h as f32 / ppp))
}

/// The screen between the panels of [`FrameRenderer::panel_rects`] (top, left, right, contact
/// table, bottom, spectrum): the 3D view's place.
fn centre_of(panels: &[egui::Rect], screen: egui::Rect) -> egui::Rect {
    match panels {
        [top, left, right, _, bottom, _] => egui::Rect::from_min_max(
            egui::pos2(left.max.x, top.max.y),
            egui::pos2(right.min.x, bottom.min.y),
        ),
        _ => screen,
    }
}

/// A pass that draws into `view` alone (no depth), starting from `load`, with the lifetime
/// egui-wgpu's `Renderer::render` takes: what the panels are drawn in, live or kept.
pub(crate) fn color_pass(
    encoder: &mut wgpu::CommandEncoder,
    label: &str,
    view: &wgpu::TextureView,
    load: wgpu::LoadOp<wgpu::Color>,
) -> wgpu::RenderPass<'static> {
    encoder
        .begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                resolve_target: None,
                ops: wgpu::Operations {
                    load,
                    store: wgpu::StoreOp::Store,
                },
                depth_slice: None,
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
        .forget_lifetime()
}
