//! An offscreen renderer of whole frames (3D view and panels, or the 3D view alone) into a
//! texture read back to the CPU.

use egui_wgpu::wgpu;

use super::FrameRenderer;
use crate::render::readback::{Readback, target_texture};
use crate::render::renderer::{
    COLOR_FORMAT, COLOR_FORMAT_RAW, DrawTarget, Msaa, default_msaa_4x, default_scene_scale,
    supports_msaa_4x,
};
use crate::render::{Gpu, RenderError, SceneRenderer};
use crate::ui::{PanelData, UiState};

/// An offscreen renderer of whole frames.
pub struct Headless {
    gpu: Gpu,
    size: [u32; 2],
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    readback: Readback,
    frame: Option<FrameRenderer>,
    scene: Option<SceneRenderer>,
    msaa_4x: bool,
    /// The 3D view's internal resolution scale with panels.
    scene_scale: f32,
    /// The last frame's stage times (the GPU's in `gpu_ms`).
    pub stages: super::FrameStages,
    /// The last frame's wait for the GPU to finish and the copy back to the CPU, ms.
    pub gpu_ms: f64,
}

impl Headless {
    /// A renderer of `size` pixels, with the panels or the 3D view alone, everything at full
    /// resolution.
    pub fn new(size: [u32; 2], panels: bool, msaa: Msaa) -> Result<Self, RenderError> {
        Self::with_scene_scale(size, panels, msaa, Some(1.0))
    }

    /// The same, with the panels' 3D view at `scene_scale` of its resolution (`None`: the
    /// adapter's default, what the app uses: [`crate::render::renderer::default_scene_scale`]).
    pub fn with_scene_scale(
        size: [u32; 2],
        panels: bool,
        msaa: Msaa,
        scene_scale: Option<f32>,
    ) -> Result<Self, RenderError> {
        let gpu = Gpu::headless()?;
        let msaa = match msaa {
            Msaa::Auto => default_msaa_4x(&gpu.adapter),
            Msaa::Off => false,
            Msaa::X4 => supports_msaa_4x(&gpu.adapter),
        };
        // egui draws into a gamma-space target; the 3D view alone into an sRGB one. Both read
        // back as sRGB-encoded RGBA8, what a PNG holds.
        let format = if panels {
            COLOR_FORMAT_RAW
        } else {
            COLOR_FORMAT
        };
        let texture = target_texture(&gpu.device, size, format);
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let readback = Readback::new(&gpu.device, size);
        let scale = scene_scale.unwrap_or_else(|| default_scene_scale(&gpu.adapter));
        let (frame, scene) = if panels {
            (
                Some(FrameRenderer::new(
                    &gpu.device,
                    COLOR_FORMAT_RAW,
                    msaa,
                    scale,
                )),
                None,
            )
        } else {
            (None, Some(SceneRenderer::new(&gpu.device, msaa)))
        };
        Ok(Self {
            gpu,
            size,
            texture,
            view,
            readback,
            frame,
            scene,
            msaa_4x: msaa,
            scene_scale: scale,
            stages: super::FrameStages::default(),
            gpu_ms: 0.0,
        })
    }

    /// Keep panels between frames and draw them only when they change (on by default; see
    /// [`super::cache`]).
    pub fn set_panel_cache(&mut self, on: bool) {
        if let Some(f) = &mut self.frame {
            f.set_panel_cache(on);
        }
    }

    /// Keep the panels in the target texture itself (it keeps its pixels from one render to
    /// the next), as the browser does in its canvas ([`super::cache::InPlace`]).
    pub fn set_target_keeps_pixels(&mut self, on: bool) {
        if let Some(f) = &mut self.frame {
            f.set_target_keeps_pixels(on);
        }
    }

    /// Draw the 3D view straight into the target, as the browser does in its canvas
    /// ([`super::FrameRenderer::set_scene_direct`]).
    pub fn set_scene_direct(&mut self, on: bool) {
        if let Some(f) = &mut self.frame {
            f.set_scene_direct(on);
        }
    }

    /// The regions (0 top, 1 left, 2 right, 3 contact table, 4 bottom, 5 spectrum) drawn again
    /// in the last frame.
    pub fn last_panel_redraws(&self) -> Vec<usize> {
        self.frame
            .as_ref()
            .map_or_else(Vec::new, |f| f.last_panel_redraws())
    }

    /// Panels drawn again and frames painted through the panel cache so far.
    pub fn panel_redraws(&self) -> (u64, u64) {
        self.frame.as_ref().map_or((0, 0), |f| f.panel_redraws())
    }

    /// The adapter in use.
    pub fn adapter_summary(&self) -> String {
        self.gpu.adapter_summary()
    }

    /// Renders `data` with `state` and returns the RGBA8 pixels (rows top to bottom).
    pub fn render(
        &mut self,
        state: &mut UiState,
        data: &PanelData,
    ) -> Result<Vec<u8>, RenderError> {
        let scope = self
            .gpu
            .device
            .push_error_scope(wgpu::ErrorFilter::Validation);
        if let Some(frame) = &mut self.frame {
            let ppp = state.ui_scale.clamp(0.5, 3.0);
            let input = egui::RawInput {
                time: Some(data.sim_time_s),
                ..frame_input(self.size, ppp)
            };
            let (out, _actions) = frame.layout(input, state, data);
            let target = (&self.texture, self.size);
            paint_for_readback(frame, &self.gpu, target, &self.readback, out);
        } else if let (Some(scene), Some(snapshot)) = (&mut self.scene, &data.scene) {
            let mut enc = self
                .gpu
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("ballpass 3d"),
                });
            scene.render(
                &self.gpu.device,
                &self.gpu.queue,
                &mut enc,
                DrawTarget {
                    view: &self.view,
                    size: self.size,
                },
                snapshot,
                &state.camera,
            );
            self.readback.copy(&mut enc, &self.texture);
            self.gpu.queue.submit(std::iter::once(enc.finish()));
        } else {
            return Err(RenderError::Gpu("nothing to render".into()));
        }
        if let Some(f) = &self.frame {
            self.stages = f.stages;
        }
        let t0 = std::time::Instant::now();
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(RenderError::Gpu(e.to_string()));
        }
        let px = self.readback.read(&self.gpu.device);
        self.gpu_ms = t0.elapsed().as_secs_f64() * 1e3;
        px
    }

    /// Renders a figure: any egui UI `f` filling the frame at `ui_scale` (a renderer made
    /// with panels), and returns the RGBA8 pixels.
    pub fn render_figure(
        &mut self,
        ui_scale: f32,
        f: &mut dyn FnMut(&mut egui::Ui),
    ) -> Result<Vec<u8>, RenderError> {
        let Some(frame) = &mut self.frame else {
            return Err(RenderError::Gpu(
                "a figure needs a renderer with panels".into(),
            ));
        };
        let ppp = ui_scale.clamp(0.5, 3.0);
        let out = frame.layout_ui(frame_input(self.size, ppp), ppp, &mut |ui, _| f(ui));
        frame.set_panel_cache(false);
        let target = (&self.texture, self.size);
        paint_for_readback(frame, &self.gpu, target, &self.readback, out);
        self.readback.read(&self.gpu.device)
    }

    /// Size, pixels.
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// The 3D view's internal resolution scale with panels.
    pub fn scene_scale(&self) -> f32 {
        self.scene_scale
    }

    /// MSAA samples of the 3D view.
    pub fn msaa_samples(&self) -> u32 {
        if self.msaa_4x { 4 } else { 1 }
    }
}

/// egui's input for a frame of `size` pixels at `ppp` pixels per point.
fn frame_input(size: [u32; 2], ppp: f32) -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(size[0] as f32 / ppp, size[1] as f32 / ppp),
        )),
        max_texture_side: Some(8192),
        ..Default::default()
    }
}

/// Paints `out` with `frame` into `texture` (of `size` pixels) and queues its copy into
/// `readback`.
fn paint_for_readback(
    frame: &mut FrameRenderer,
    gpu: &Gpu,
    (texture, size): (&wgpu::Texture, [u32; 2]),
    readback: &Readback,
    out: egui::FullOutput,
) {
    frame.paint(
        &gpu.device,
        &gpu.queue,
        texture,
        size,
        out,
        Some(&mut |enc: &mut wgpu::CommandEncoder| readback.copy(enc, texture)),
    );
}
