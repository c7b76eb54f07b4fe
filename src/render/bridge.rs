//! The one place where egui meets the renderer: an `egui_wgpu` paint callback that draws the 3D
//! view into an offscreen texture in `prepare` and copies it into egui's pass in `paint`.
//!
//! The [`SceneRenderer`] lives in egui-wgpu's `callback_resources`; each frame the UI creates a
//! [`SceneCallback`] carrying a copy of the snapshot and camera.

use egui_wgpu::wgpu;

use super::camera::Camera;
use super::renderer::SceneRenderer;
use super::scene::SceneSnapshot;

/// Stored beside the renderer in `callback_resources`: egui's target format, for the blit.
#[derive(Debug, Clone, Copy)]
pub struct TargetFormat(pub wgpu::TextureFormat);

/// One frame's 3D view.
pub struct SceneCallback {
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
        _screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let format = resources.get::<TargetFormat>().copied();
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
