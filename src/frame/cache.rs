//! Panels drawn only when they change.
//!
//! On a software rasteriser the panels' text, plot lines and widgets cost about as much as the
//! 3D view, though most of them are the same from one frame to the next (the controls, the
//! derived quantities) or change at the analysis' publishing rate (the spectrum, the time
//! signal), not at the frame rate. egui lays out and tessellates every frame as before (input,
//! hover and drags need it); then each side panel's primitives — those whose clip rectangle lies
//! inside the panel — are hashed, and only a panel whose primitives changed is drawn again, into
//! a texture that keeps the panels between frames. Each frame the texture is copied into the
//! target and everything else — the 3D view, its overlay, popups, tooltips, anything crossing a
//! panel's edge — is drawn over it as before, so the result is the frame drawn in full (tested
//! pixel for pixel in `tests/render.rs`).

use std::hash::Hasher;

use egui::epaint::{ClippedPrimitive, Primitive};
use egui_wgpu::wgpu;

/// A fast, non-cryptographic hash of byte streams (FxHash's multiply-rotate), for telling
/// whether a panel's vertices changed: a megabyte of vertices hashes in well under a
/// millisecond.
#[derive(Default)]
pub struct FastHasher(u64);

impl Hasher for FastHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        const K: u64 = 0x51_7c_c1_b7_27_22_0a_95;
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut w = [0u8; 8];
            w.copy_from_slice(c);
            self.0 = (self.0.rotate_left(5) ^ u64::from_le_bytes(w)).wrapping_mul(K);
        }
        for &b in chunks.remainder() {
            self.0 = (self.0.rotate_left(5) ^ u64::from(b)).wrapping_mul(K);
        }
    }
}

/// Which primitives belong to which panel: `Some(g)` for those drawn inside `panels[g]` (a
/// mesh whose clip rectangle lies within it; the first such, so a region nested in a panel
/// comes before the panel), `None` for the rest (the 3D view and its paint
/// callback, the overlay, popups, tooltips).
pub fn partition(jobs: &[ClippedPrimitive], panels: &[egui::Rect]) -> Vec<Option<usize>> {
    jobs.iter()
        .map(|j| match j.primitive {
            Primitive::Mesh(_) => panels
                .iter()
                .position(|p| p.expand(0.5).contains_rect(j.clip_rect)),
            Primitive::Callback(_) => None,
        })
        .collect()
}

/// The hash of each panel's primitives (with the panel's rectangle and the scale), in order.
pub fn group_hashes(
    jobs: &[ClippedPrimitive],
    groups: &[Option<usize>],
    panels: &[egui::Rect],
    pixels_per_point: f32,
) -> Vec<u64> {
    let mut hashers: Vec<FastHasher> = panels
        .iter()
        .map(|r| {
            let mut h = FastHasher::default();
            for v in [r.min.x, r.min.y, r.max.x, r.max.y, pixels_per_point] {
                h.write_u32(v.to_bits());
            }
            h
        })
        .collect();
    for (j, g) in jobs.iter().zip(groups) {
        let (Some(g), Primitive::Mesh(m)) = (g, &j.primitive) else {
            continue;
        };
        let h = &mut hashers[*g];
        let c = j.clip_rect;
        for v in [c.min.x, c.min.y, c.max.x, c.max.y] {
            h.write_u32(v.to_bits());
        }
        std::hash::Hash::hash(&m.texture_id, h);
        h.write(bytemuck::cast_slice(&m.indices));
        h.write(bytemuck::cast_slice(&m.vertices));
    }
    hashers.iter().map(Hasher::finish).collect()
}

/// The kept panels: their texture, the renderer that draws into it (its own buffers and its own
/// copies of egui's textures) and what was drawn.
pub struct PanelCache {
    /// Draws the panels into `texture`.
    pub renderer: egui_wgpu::Renderer,
    texture: Option<(
        wgpu::Texture,
        wgpu::TextureView,
        [u32; 2],
        wgpu::TextureFormat,
    )>,
    /// The panels' rectangles and hashes at their last drawing.
    drawn: Vec<(egui::Rect, u64)>,
    /// Panels drawn again over the frames so far, and frames (for the benchmarks).
    pub redraws: u64,
    /// Frames painted through the cache.
    pub frames: u64,
    /// The regions drawn again in the last frame, in drawing order.
    pub last_redrawn: Vec<usize>,
}

impl PanelCache {
    /// A cache for targets of `format`.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        Self {
            renderer: egui_wgpu::Renderer::new(
                device,
                format,
                egui_wgpu::RendererOptions {
                    dithering: false,
                    ..Default::default()
                },
            ),
            texture: None,
            drawn: Vec::new(),
            redraws: 0,
            frames: 0,
            last_redrawn: Vec::new(),
        }
    }

    /// Forgets what was drawn (egui's textures changed, or the target).
    pub fn invalidate(&mut self) {
        self.drawn.clear();
    }

    /// Brings the kept panels up to date for `jobs` (drawing the panels whose hash changed into
    /// the kept texture, each over a fill of `fill`) and records the copy of the kept texture
    /// into `target`. Returns the command buffers egui-wgpu's buffer upload asks to submit first.
    #[allow(clippy::too_many_arguments)]
    pub fn update_and_copy(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::Texture,
        jobs: &[ClippedPrimitive],
        groups: &[Option<usize>],
        panels: &[egui::Rect],
        screen: &egui_wgpu::ScreenDescriptor,
        fill: egui::Color32,
    ) -> Vec<wgpu::CommandBuffer> {
        let size = screen.size_in_pixels;
        let format = target.format();
        let fresh = !matches!(&self.texture, Some((_, _, s, f)) if *s == size && *f == format);
        if fresh {
            let texture = crate::render::readback::target_texture(device, size, format);
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            self.texture = Some((texture, view, size, format));
            self.drawn.clear();
        }
        let Some((texture, view, _, _)) = &self.texture else {
            return Vec::new();
        };
        self.frames += 1;
        let hashes = group_hashes(jobs, groups, panels, screen.pixels_per_point);
        let mut changed: Vec<usize> = (0..panels.len())
            .filter(|&g| self.drawn.get(g) != Some(&(panels[g], hashes[g])))
            .collect();
        // A panel drawn again is filled first, which erases the regions nested in it: draw them
        // again too, after it (larger regions first).
        for g in changed.clone() {
            for (h, r) in panels.iter().enumerate() {
                if h != g && panels[g].contains_rect(*r) && !changed.contains(&h) {
                    changed.push(h);
                }
            }
        }
        changed.sort_by(|a, b| panels[*b].area().total_cmp(&panels[*a].area()));
        self.last_redrawn.clone_from(&changed);
        let mut user = Vec::new();
        if !changed.is_empty() {
            self.redraws += changed.len() as u64;
            // Each changed panel: a fill over its rectangle, then its primitives in order.
            let mut list: Vec<ClippedPrimitive> = Vec::new();
            for &g in &changed {
                let mut m = egui::epaint::Mesh::default();
                m.add_colored_rect(panels[g], fill);
                list.push(ClippedPrimitive {
                    clip_rect: panels[g],
                    primitive: Primitive::Mesh(m),
                });
                list.extend(
                    jobs.iter()
                        .zip(groups)
                        .filter(|(_, gg)| **gg == Some(g))
                        .map(|(j, _)| j.clone()),
                );
            }
            user = self
                .renderer
                .update_buffers(device, queue, encoder, &list, screen);
            let fill_f = fill.to_normalized_gamma_f32();
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("ballpass kept panels"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: if fresh {
                                wgpu::LoadOp::Clear(wgpu::Color {
                                    r: f64::from(fill_f[0]),
                                    g: f64::from(fill_f[1]),
                                    b: f64::from(fill_f[2]),
                                    a: 1.0,
                                })
                            } else {
                                wgpu::LoadOp::Load
                            },
                            store: wgpu::StoreOp::Store,
                        },
                        depth_slice: None,
                    })],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                })
                .forget_lifetime();
            self.renderer.render(&mut pass, &list, screen);
            drop(pass);
            self.drawn = panels.iter().copied().zip(hashes).collect();
        }
        encoder.copy_texture_to_texture(
            texture.as_image_copy(),
            target.as_image_copy(),
            wgpu::Extent3d {
                width: size[0],
                height: size[1],
                depth_or_array_layers: 1,
            },
        );
        user
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mesh_job(clip: egui::Rect, x: f32) -> ClippedPrimitive {
        let mut m = egui::epaint::Mesh::default();
        m.add_colored_rect(
            egui::Rect::from_min_size(egui::pos2(x, 10.0), egui::vec2(5.0, 5.0)),
            egui::Color32::WHITE,
        );
        ClippedPrimitive {
            clip_rect: clip,
            primitive: Primitive::Mesh(m),
        }
    }

    /// Primitives go to the panel that contains their clip rectangle; one crossing two panels
    /// or outside all goes to neither. A change in one panel changes only its hash.
    #[test]
    fn panels_are_told_apart_and_their_changes_seen() {
        let left = egui::Rect::from_min_max(egui::pos2(0.0, 30.0), egui::pos2(200.0, 720.0));
        let right = egui::Rect::from_min_max(egui::pos2(900.0, 30.0), egui::pos2(1280.0, 720.0));
        let panels = [left, right];
        let screen = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1280.0, 720.0));
        let jobs = vec![
            mesh_job(left, 10.0),
            mesh_job(right.shrink(10.0), 950.0),
            mesh_job(screen, 500.0),
        ];
        let groups = partition(&jobs, &panels);
        assert_eq!(groups, vec![Some(0), Some(1), None]);
        let before = group_hashes(&jobs, &groups, &panels, 1.0);
        let mut moved = jobs.clone();
        moved[1] = mesh_job(right.shrink(10.0), 951.0);
        let after = group_hashes(&moved, &groups, &panels, 1.0);
        assert_eq!(before[0], after[0], "the left panel did not change");
        assert_ne!(before[1], after[1], "the right panel did");
        assert_ne!(
            group_hashes(&jobs, &groups, &panels, 1.5)[0],
            before[0],
            "a new scale redraws"
        );
    }
}
