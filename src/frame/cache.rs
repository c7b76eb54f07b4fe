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

use std::borrow::Cow;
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
/// mesh whose clip rectangle lies within it; the smallest such, so a region nested in a panel
/// takes what is clipped to it), `None` for the rest (the 3D view and its paint callback, the
/// overlay, popups, tooltips).
pub fn partition(jobs: &[ClippedPrimitive], panels: &[egui::Rect]) -> Vec<Option<usize>> {
    jobs.iter()
        .map(|j| match j.primitive {
            Primitive::Mesh(_) => panels
                .iter()
                .enumerate()
                .filter(|(_, p)| p.expand(0.5).contains_rect(j.clip_rect))
                .min_by(|(_, a), (_, b)| a.area().total_cmp(&b.area()))
                .map(|(g, _)| g),
            Primitive::Callback(_) => None,
        })
        .collect()
}

/// The hash of each panel's primitives (with the panel's rectangle and the scale), in order.
pub fn group_hashes<'a>(
    jobs: impl IntoIterator<Item = &'a ClippedPrimitive>,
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
    for (j, g) in jobs.into_iter().zip(groups) {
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

/// The panels to draw again, larger first: those whose rectangle or hash differs from what
/// was `drawn`, those in `dirty` (something else was drawn over them), and the regions nested
/// in any of them (a panel drawn again is filled first, which erases what lies inside it).
fn changed_panels(
    drawn: &[(egui::Rect, u64)],
    panels: &[egui::Rect],
    hashes: &[u64],
    dirty: &[usize],
) -> Vec<usize> {
    let mut changed: Vec<usize> = (0..panels.len())
        .filter(|&g| drawn.get(g) != Some(&(panels[g], hashes[g])) || dirty.contains(&g))
        .collect();
    for g in changed.clone() {
        for (h, r) in panels.iter().enumerate() {
            if h != g && panels[g].contains_rect(*r) && !changed.contains(&h) {
                changed.push(h);
            }
        }
    }
    changed.sort_by(|a, b| panels[*b].area().total_cmp(&panels[*a].area()));
    changed
}

/// Appends to `list` each panel of `changed` in order: a fill of `fill` over its rectangle,
/// then its primitives in egui's order.
fn push_panels<J: std::borrow::Borrow<ClippedPrimitive>>(
    list: &mut Vec<ClippedPrimitive>,
    changed: &[usize],
    jobs: &[J],
    groups: &[Option<usize>],
    panels: &[egui::Rect],
    fill: egui::Color32,
) {
    for &g in changed {
        list.push(fill_job(panels[g], fill));
        list.extend(
            jobs.iter()
                .zip(groups)
                .filter(|(_, gg)| **gg == Some(g))
                .map(|(j, _)| j.borrow().clone()),
        );
    }
}

/// A rectangle of `fill`, clipped to itself.
fn fill_job(rect: egui::Rect, fill: egui::Color32) -> ClippedPrimitive {
    let mut m = egui::epaint::Mesh::default();
    m.add_colored_rect(rect, fill);
    ClippedPrimitive {
        clip_rect: rect,
        primitive: Primitive::Mesh(m),
    }
}

/// Where a primitive can have drawn (points): its vertices' bounds, or a callback's rectangle,
/// within its clip rectangle; None for an empty mesh.
fn drawn_bounds(job: &ClippedPrimitive) -> Option<egui::Rect> {
    let r = match &job.primitive {
        Primitive::Mesh(m) => {
            if m.indices.is_empty() {
                return None;
            }
            m.calc_bounds()
        }
        Primitive::Callback(c) => c.rect,
    };
    let r = r.intersect(job.clip_rect);
    (r.width() > 0.0 && r.height() > 0.0).then_some(r)
}

/// Whether `a` and `b` share an area (not only an edge).
fn overlap(a: egui::Rect, b: egui::Rect) -> bool {
    let r = a.intersect(b);
    r.width() > 0.0 && r.height() > 0.0
}

/// The panels kept in the target itself, for a target that keeps its pixels from one frame to
/// the next (the browser's canvas, created with `preserveDrawingBuffer`; any offscreen
/// texture): no texture of their own and no copy, which a WebGL canvas cannot take.
///
/// The screen is the panels and the centre between them (the 3D view's place). Each primitive
/// outside the panels (the 3D view, its overlay, panel edges, popups, tooltips) is split along
/// them: its part over a panel joins that panel (so it is drawn, and hashed, with it), its
/// part in the centre is drawn every frame. A frame then draws, over what the target holds,
/// the panels whose primitives changed (each over a fill of its own) and the centre: a fill
/// where the 3D view does not cover it, then its primitives in egui's order. So nothing drawn
/// in one frame and gone in the next can leave a trace. A frame is drawn whole — cleared,
/// every primitive — when nothing is kept yet, the target's size, the scale or a panel's
/// rectangle changed, egui replaced a texture, or something lies outside both the panels and
/// the centre.
#[derive(Default)]
pub struct InPlace {
    /// The panels' rectangles and hashes as the target holds them.
    drawn: Vec<(egui::Rect, u64)>,
    /// The target size and scale they were drawn at; None: nothing kept.
    kept: Option<([u32; 2], u32)>,
    /// Panels drawn again over the frames so far.
    pub redraws: u64,
    /// Frames painted.
    pub frames: u64,
    /// Frames drawn whole.
    pub whole: u64,
    /// The regions drawn again in the last frame, in drawing order (all of them when it was
    /// drawn whole).
    pub last_redrawn: Vec<usize>,
}

/// What [`InPlace::plan`] says to draw.
pub enum Plan {
    /// Clear the target and draw every primitive.
    Whole,
    /// Load the target and draw these primitives over it.
    Over(Vec<ClippedPrimitive>),
}

/// `job` clipped to `rect` as well.
fn clipped(job: &ClippedPrimitive, rect: egui::Rect) -> ClippedPrimitive {
    ClippedPrimitive {
        clip_rect: job.clip_rect.intersect(rect),
        primitive: job.primitive.clone(),
    }
}

/// `r` (points) in whole pixels as egui-wgpu's scissor rounds a clip rectangle.
fn pixels(r: egui::Rect, ppp: f32) -> egui::Rect {
    egui::Rect::from_min_max((r.min * ppp).round(), (r.max * ppp).round())
}

/// The whole pixels `r` (points) touches.
fn pixels_out(r: egui::Rect, ppp: f32) -> egui::Rect {
    egui::Rect::from_min_max((r.min * ppp).floor(), (r.max * ppp).ceil())
}

/// The area of `r`, 0 when it is empty.
fn area(r: egui::Rect) -> f32 {
    r.width().max(0.0) * r.height().max(0.0)
}

/// `outer` less `inner`: at most four rectangles (above, below, left, right of it).
fn minus(outer: egui::Rect, inner: egui::Rect) -> Vec<egui::Rect> {
    let i = outer.intersect(inner);
    if i.width() <= 0.0 || i.height() <= 0.0 {
        return vec![outer];
    }
    [
        egui::Rect::from_min_max(outer.min, egui::pos2(outer.max.x, i.min.y)),
        egui::Rect::from_min_max(egui::pos2(outer.min.x, i.max.y), outer.max),
        egui::Rect::from_min_max(
            egui::pos2(outer.min.x, i.min.y),
            egui::pos2(i.min.x, i.max.y),
        ),
        egui::Rect::from_min_max(
            egui::pos2(i.max.x, i.min.y),
            egui::pos2(outer.max.x, i.max.y),
        ),
    ]
    .into_iter()
    .filter(|r| r.width() > 0.0 && r.height() > 0.0)
    .collect()
}

impl InPlace {
    /// Forgets what the target holds (egui's textures changed, or the target).
    pub fn invalidate(&mut self) {
        self.kept = None;
    }

    /// What to draw this frame for `jobs` (split among `panels` by `groups`; `centre` the
    /// screen between the panels, all in points) at `screen`, filled with `fill` where nothing
    /// else is drawn; records it as what the target will hold.
    pub fn plan(
        &mut self,
        jobs: &[ClippedPrimitive],
        groups: &[Option<usize>],
        panels: &[egui::Rect],
        centre: egui::Rect,
        screen: &egui_wgpu::ScreenDescriptor,
        fill: egui::Color32,
    ) -> Plan {
        self.frames += 1;
        let ppp = screen.pixels_per_point;
        let [w, h] = screen.size_in_pixels;
        let whole_screen = egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(w as f32 / ppp.max(1e-3), h as f32 / ppp.max(1e-3)),
        );
        // The panels not nested in another: they and the centre tile the screen.
        let outer: Vec<usize> = (0..panels.len())
            .filter(|&g| !(0..panels.len()).any(|h| h != g && panels[h].contains_rect(panels[g])))
            .collect();
        // The panels' own primitives borrowed (most of them, hashed every frame and drawn only
        // when their panel changed), the pieces split off owned.
        let mut split: Vec<Cow<'_, ClippedPrimitive>> = Vec::with_capacity(jobs.len() + 8);
        let mut split_groups: Vec<Option<usize>> = Vec::with_capacity(jobs.len() + 8);
        let mut views: Vec<egui::Rect> = Vec::new();
        let mut outside = false;
        for (j, g) in jobs.iter().zip(groups) {
            if g.is_some() {
                split.push(Cow::Borrowed(j));
                split_groups.push(*g);
                continue;
            }
            let Some(b) = drawn_bounds(j).map(|b| b.intersect(whole_screen)) else {
                continue;
            };
            if b.width() <= 0.0 || b.height() <= 0.0 {
                continue;
            }
            if let Primitive::Callback(c) = &j.primitive {
                // The 3D view: in the centre, covering its rectangle (an opaque blit).
                if !centre.contains_rect(b) {
                    outside = true;
                }
                views.push(c.rect.intersect(j.clip_rect));
                split.push(Cow::Borrowed(j));
                split_groups.push(None);
                continue;
            }
            // What it can have drawn, in pixels (as the scissor rounds its clip rectangle), must
            // lie in the panels and the centre (which tile the screen), or nothing is kept.
            let drawn = pixels_out(b, ppp).intersect(pixels(j.clip_rect, ppp));
            let mut covered = 0.0;
            for (h, p) in panels.iter().enumerate() {
                if overlap(b, *p) {
                    split.push(Cow::Owned(clipped(j, *p)));
                    split_groups.push(Some(h));
                }
                if outer.contains(&h) {
                    covered += area(drawn.intersect(pixels(*p, ppp)));
                }
            }
            if overlap(b, centre) {
                split.push(Cow::Owned(clipped(j, centre)));
                split_groups.push(None);
            }
            covered += area(drawn.intersect(pixels(centre, ppp)));
            if covered < area(drawn) {
                outside = true;
            }
        }
        let hashes = group_hashes(split.iter().map(|j| j.as_ref()), &split_groups, panels, ppp);
        let kept = Some((screen.size_in_pixels, ppp.to_bits()));
        let same_rects = self.drawn.len() == panels.len()
            && self.drawn.iter().zip(panels).all(|((a, _), b)| a == b);
        let whole = self.kept != kept || !same_rects || outside;
        self.kept = kept;
        if whole {
            self.whole += 1;
            self.redraws += panels.len() as u64;
            self.last_redrawn = (0..panels.len()).collect();
            self.drawn = panels.iter().copied().zip(hashes).collect();
            return Plan::Whole;
        }
        let changed = changed_panels(&self.drawn, panels, &hashes, &[]);
        self.redraws += changed.len() as u64;
        self.last_redrawn.clone_from(&changed);
        self.drawn = panels.iter().copied().zip(hashes).collect();
        let mut list = Vec::with_capacity(split.len());
        push_panels(&mut list, &changed, &split, &split_groups, panels, fill);
        // The centre: filled where no 3D view covers it, then its primitives.
        let mut bare = vec![centre];
        for v in &views {
            bare = bare.into_iter().flat_map(|r| minus(r, *v)).collect();
        }
        list.extend(bare.into_iter().map(|r| fill_job(r, fill)));
        list.extend(
            split
                .into_iter()
                .zip(split_groups)
                .filter(|(_, g)| g.is_none())
                .map(|(j, _)| j.into_owned()),
        );
        Plan::Over(list)
    }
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
        let changed = changed_panels(&self.drawn, panels, &hashes, &[]);
        self.last_redrawn.clone_from(&changed);
        let mut user = Vec::new();
        if !changed.is_empty() {
            self.redraws += changed.len() as u64;
            let mut list = Vec::new();
            push_panels(&mut list, &changed, jobs, groups, panels, fill);
            user = self
                .renderer
                .update_buffers(device, queue, encoder, &list, screen);
            let fill_f = fill.to_normalized_gamma_f32();
            let load = if fresh {
                wgpu::LoadOp::Clear(wgpu::Color {
                    r: f64::from(fill_f[0]),
                    g: f64::from(fill_f[1]),
                    b: f64::from(fill_f[2]),
                    a: 1.0,
                })
            } else {
                wgpu::LoadOp::Load
            };
            let mut pass = super::color_pass(encoder, "ballpass kept panels", view, load);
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

    fn rect(x0: f32, y0: f32, x1: f32, y1: f32) -> egui::Rect {
        egui::Rect::from_min_max(egui::pos2(x0, y0), egui::pos2(x1, y1))
    }

    fn filled(r: egui::Rect, clip: egui::Rect) -> ClippedPrimitive {
        let mut m = egui::epaint::Mesh::default();
        m.add_colored_rect(r, egui::Color32::WHITE);
        ClippedPrimitive {
            clip_rect: clip,
            primitive: Primitive::Mesh(m),
        }
    }

    /// A nested region takes what is clipped to it, not the panel around it.
    #[test]
    fn a_nested_region_takes_its_own_primitives() {
        let bottom = rect(20.0, 60.0, 100.0, 100.0);
        let table = rect(60.0, 60.0, 100.0, 100.0);
        let jobs = [filled(table, table), filled(bottom, bottom)];
        assert_eq!(partition(&jobs, &[bottom, table]), [Some(1), Some(0)]);
        assert_eq!(partition(&jobs, &[table, bottom]), [Some(0), Some(1)]);
    }

    /// The panels kept in the target: a tooltip crossing the left panel and the centre is
    /// split along them; the panel is drawn again when it appears and when it is gone (so it
    /// leaves no trace), and not in between; the centre is filled where the 3D view does not
    /// cover it and drawn every frame; a primitive over neither, or a moved panel, draws the
    /// frame whole.
    #[test]
    fn kept_in_the_target_redraws_what_a_tooltip_crossed() {
        // 100×100 points: top, left, right, contact table, bottom, spectrum (in the right).
        let panels = [
            rect(0.0, 0.0, 100.0, 10.0),
            rect(0.0, 10.0, 20.0, 100.0),
            rect(80.0, 10.0, 100.0, 100.0),
            rect(60.0, 60.0, 80.0, 100.0),
            rect(20.0, 60.0, 80.0, 100.0),
            rect(80.0, 10.0, 100.0, 40.0),
        ];
        let centre = rect(20.0, 10.0, 80.0, 60.0);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [100, 100],
            pixels_per_point: 1.0,
        };
        let whole = rect(0.0, 0.0, 100.0, 100.0);
        let view = ClippedPrimitive {
            clip_rect: whole,
            primitive: Primitive::Callback(egui::PaintCallback {
                rect: rect(20.0, 10.0, 80.0, 55.0),
                callback: std::sync::Arc::new(0u8),
            }),
        };
        let base = vec![
            filled(rect(2.0, 12.0, 18.0, 20.0), panels[1]),
            filled(rect(82.0, 12.0, 98.0, 20.0), panels[5]),
            view,
        ];
        let mut with_tip = base.clone();
        with_tip.push(filled(rect(10.0, 30.0, 40.0, 40.0), whole));
        let mut c = InPlace::default();
        let fill = egui::Color32::BLACK;
        let plan = |c: &mut InPlace, jobs: &[ClippedPrimitive], panels: &[egui::Rect]| {
            let groups = partition(jobs, panels);
            c.plan(jobs, &groups, panels, centre, &screen, fill)
        };
        assert!(
            matches!(plan(&mut c, &base, &panels), Plan::Whole),
            "nothing kept yet"
        );
        let Plan::Over(list) = plan(&mut c, &base, &panels) else {
            panic!("kept");
        };
        assert!(c.last_redrawn.is_empty(), "{:?}", c.last_redrawn);
        // The centre's fill below the 3D view, then the view.
        assert_eq!(list.len(), 2);
        assert_eq!(list[0].clip_rect, rect(20.0, 55.0, 80.0, 60.0));
        assert!(matches!(list[1].primitive, Primitive::Callback(_)));
        let Plan::Over(list) = plan(&mut c, &with_tip, &panels) else {
            panic!("kept");
        };
        assert_eq!(c.last_redrawn, [1], "the tooltip's panel");
        let clips: Vec<egui::Rect> = list.iter().map(|j| j.clip_rect).collect();
        assert!(clips.contains(&rect(0.0, 10.0, 20.0, 100.0)), "{clips:?}");
        assert!(clips.contains(&centre), "its part in the centre: {clips:?}");
        assert!(matches!(plan(&mut c, &with_tip, &panels), Plan::Over(_)));
        assert!(c.last_redrawn.is_empty(), "unchanged: {:?}", c.last_redrawn);
        assert!(matches!(plan(&mut c, &base, &panels), Plan::Over(_)));
        assert_eq!(c.last_redrawn, [1], "the tooltip gone: its panel again");
        // Beside every panel and outside the centre (the gap left by a narrower left panel).
        let mut narrow = panels;
        narrow[1] = rect(0.0, 10.0, 15.0, 100.0);
        assert!(
            matches!(plan(&mut c, &base, &narrow), Plan::Whole),
            "a panel moved"
        );
        let mut stray = base.clone();
        stray.push(filled(rect(15.0, 50.0, 19.0, 52.0), whole));
        assert!(
            matches!(plan(&mut c, &stray, &narrow), Plan::Whole),
            "drawn outside the panels and the centre"
        );
        assert_eq!(c.frames, 7);
        assert_eq!(c.whole, 3);
    }

    /// A rectangle less one inside it: the four around it, which with it cover the outer.
    #[test]
    fn minus_leaves_the_four_sides() {
        let outer = rect(0.0, 0.0, 10.0, 10.0);
        let parts = minus(outer, rect(2.0, 3.0, 7.0, 8.0));
        assert_eq!(parts.len(), 4);
        let a: f32 = parts.iter().map(|r| area(*r)).sum();
        assert!((a - (100.0 - 25.0)).abs() < 1e-4, "{a}");
        assert_eq!(minus(outer, rect(20.0, 20.0, 30.0, 30.0)), [outer]);
        assert!(minus(outer, outer).is_empty());
    }
}
