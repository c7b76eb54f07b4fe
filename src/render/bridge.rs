//! The one place where egui meets the renderer: an `egui_wgpu` paint callback that draws the 3D
//! view into an offscreen texture in `prepare` and copies it into egui's pass in `paint` — or,
//! where the frame asks ([`Direct`]), straight into egui's target in `prepare`.
//!
//! The [`SceneRenderer`] lives in egui-wgpu's `callback_resources`; each frame the UI creates a
//! [`SceneCallback`] carrying a copy of the snapshot and camera.

use egui_wgpu::wgpu;

use super::camera::Camera;
use super::renderer::{DirectTarget, SceneRenderer};
use super::scene::SceneSnapshot;

/// Stored beside the renderer in `callback_resources`: egui's target format, for the blit.
#[derive(Debug, Clone, Copy)]
pub struct TargetFormat(pub wgpu::TextureFormat);

/// Stored in `callback_resources` for a frame whose 3D view is drawn straight into egui's
/// target ([`SceneRenderer::render_direct`]; the browser's canvas) instead of through the
/// offscreen texture: the target, and the colour to clear it to first when the frame is drawn
/// whole (egui's pass then keeps what is there).
pub struct Direct {
    /// egui's target.
    pub view: wgpu::TextureView,
    /// Its format.
    pub format: wgpu::TextureFormat,
    /// Its size, pixels.
    pub size: [u32; 2],
    /// Clear the target first (taken by the first 3D view drawn).
    pub clear: Option<wgpu::Color>,
}

/// One frame's 3D view.
pub struct SceneCallback {
    /// Where, in points (the callback's rectangle).
    pub rect: egui::Rect,
    /// The painter's clip rectangle, points.
    pub clip: egui::Rect,
    /// What to draw.
    pub snapshot: SceneSnapshot,
    /// From where.
    pub camera: Camera,
    /// The panel's size in physical pixels.
    pub size_px: [u32; 2],
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let format = resources.get::<TargetFormat>().copied();
        let direct = resources
            .get_mut::<Direct>()
            .map(|d| (d.view.clone(), d.format, d.size, d.clear.take()));
        if let Some((view, format, size, clear)) = direct {
            if let Some(r) = resources.get_mut::<SceneRenderer>() {
                let info = egui::PaintCallbackInfo {
                    viewport: self.rect,
                    clip_rect: self.clip,
                    pixels_per_point: screen.pixels_per_point,
                    screen_size_px: size,
                };
                let v = info.viewport_in_pixels();
                let c = info.clip_rect_in_pixels();
                let px = |n: i32| u32::try_from(n.max(0)).unwrap_or(0);
                let (x0, y0) = (v.left_px.max(c.left_px), v.top_px.max(c.top_px));
                let x1 = (v.left_px + v.width_px).min(c.left_px + c.width_px);
                let y1 = (v.top_px + v.height_px).min(c.top_px + c.height_px);
                let target = DirectTarget {
                    view: &view,
                    format,
                    size,
                    viewport: [px(v.left_px), px(v.top_px), px(v.width_px), px(v.height_px)],
                    scissor: [px(x0), px(y0), px(x1 - x0), px(y1 - y0)],
                    clear,
                };
                r.render_direct(
                    device,
                    queue,
                    encoder,
                    &target,
                    &self.snapshot,
                    &self.camera,
                );
            }
            return Vec::new();
        }
        if let Some(r) = resources.get_mut::<SceneRenderer>() {
            if let Some(TargetFormat(f)) = format {
                r.prepare_blit(device, f);
            }
            r.render_offscreen(
                device,
                queue,
                encoder,
                self.size_px,
                &self.snapshot,
                &self.camera,
            );
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        // Drawn into the target already.
        if resources.get::<Direct>().is_some() {
            return;
        }
        if let Some(r) = resources.get::<SceneRenderer>() {
            r.blit(pass);
        }
    }
}

/// Puts a renderer into egui-wgpu's callback resources for a target of `format`, its 3D view
/// drawn at `scene_scale` of the panel's resolution.
pub fn install(
    renderer: &mut egui_wgpu::Renderer,
    device: &wgpu::Device,
    format: wgpu::TextureFormat,
    msaa_4x: bool,
    scene_scale: f32,
) {
    let mut scene = SceneRenderer::new(device, msaa_4x);
    scene.set_internal_scale(scene_scale);
    scene.prepare_blit(device, format);
    renderer.callback_resources.insert(scene);
    renderer.callback_resources.insert(TargetFormat(format));
}
