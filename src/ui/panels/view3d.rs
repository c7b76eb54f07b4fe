//! The 3D view in the centre: the scene as an egui_wgpu paint callback, its overlay (view name,
//! magnification, legend, gravity) and the camera controls.

use egui::{Align2, Color32, FontId, RichText, Sense, Stroke};

use super::super::{PanelData, UiState};
use super::c32;
use crate::physics::plastic::Regime;
use crate::render::bridge::SceneCallback;
use crate::view::{BallColoring, force_color, regime_color};

/// The 3D view with its overlay (view name, magnification, legend, gravity) and the camera
/// controls: drag to orbit, right-drag (or shift-drag) to pan, scroll to zoom.
pub fn central_view(ui: &mut egui::Ui, state: &mut UiState, data: &PanelData) {
    egui::CentralPanel::no_frame().show(ui, |ui| {
        let rect = ui.available_rect_before_wrap();
        scene_view(ui, state, data, rect);
    });
}

/// The 3D view in `rect` (points): the scene, its overlay and the camera controls — drag to
/// orbit, right-drag (or shift-drag) to pan, scroll or pinch (two fingers) to zoom. Records
/// `rect` under [`super::controls::layout_ids::VIEW3D`].
pub fn scene_view(ui: &mut egui::Ui, state: &mut UiState, data: &PanelData, rect: egui::Rect) {
    super::record_rect(ui.ctx(), super::controls::layout_ids::VIEW3D, rect);
    let resp = ui.allocate_rect(rect, Sense::click_and_drag());
    // Two fingers on a touch screen: a pinch zooms (and a two-finger drag pans); one finger
    // orbits as a mouse does.
    let touch = ui.input(|i| i.multi_touch());
    // Where the fingers are now: the gesture's start position is the pointer's when the second
    // finger landed, which egui may still hold from an earlier touch elsewhere (the slider).
    if let Some(t) = touch.filter(|t| rect.contains(t.center_pos)) {
        if t.zoom_delta != 1.0 {
            state.camera.zoom(t.zoom_delta);
        }
        let d = t.translation_delta;
        if d != egui::Vec2::ZERO {
            state.camera.pan(d.x, d.y, rect.height());
        }
    } else if resp.dragged() {
        let d = resp.drag_delta();
        let pan = ui.input(|i| i.pointer.secondary_down() || i.modifiers.shift);
        if pan {
            state.camera.pan(d.x, d.y, rect.height());
        } else {
            state.camera.orbit(d.x, d.y);
        }
    }
    if resp.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            state.camera.zoom((scroll * 0.003).exp());
        }
    }
    let ppp = ui.ctx().pixels_per_point();
    if let Some(scene) = &data.scene {
        let size_px = [
            (rect.width() * ppp).round().max(1.0) as u32,
            (rect.height() * ppp).round().max(1.0) as u32,
        ];
        ui.painter().add(egui_wgpu::Callback::new_paint_callback(
            rect,
            SceneCallback {
                rect,
                clip: ui.clip_rect().intersect(rect),
                snapshot: scene.clone(),
                camera: state.camera,
                size_px,
            },
        ));
    }
    overlay(ui, state, data, resp.rect);
    // The explanation sits on a small "?" in the header, not on the whole view.
    let header_w = header_width(rect);
    let help = egui::Rect::from_min_size(
        resp.rect.left_top() + egui::vec2(header_w - 20.0, 8.0),
        egui::vec2(18.0, 18.0),
    );
    ui.put(
        help,
        egui::Label::new(RichText::new("(?)").color(Color32::from_gray(200))),
    )
    .on_hover_text(
        "The bearing, seen along the shaft in the front view. Balls turn with the cage \
             at f_cage; the shaft and inner ring are displaced by the simulated motion, \
             magnified; the cyan trail is the shaft centre's orbit about its mean. Gravity \
             (x) points down. Drag to orbit, right-drag to pan, scroll to zoom; on a touch \
             screen one finger orbits, two pinch to zoom and drag to pan.",
    );
}

/// Width of the view's header box (points): 300, or the view's width less its margins.
fn header_width(rect: egui::Rect) -> f32 {
    300.0f32.min(rect.width() - 8.0).max(60.0)
}

fn overlay(ui: &egui::Ui, state: &UiState, data: &PanelData, rect: egui::Rect) {
    let p = ui.painter_at(rect);
    let shade = Color32::from_black_alpha(150);
    p.rect_filled(
        egui::Rect::from_min_size(
            rect.left_top() + egui::vec2(4.0, 4.0),
            egui::vec2(header_width(rect), 40.0),
        ),
        4.0,
        shade,
    );
    // A small view (a phone's) gets a short legend: the regimes' names without their ranges,
    // in a smaller box, so that it covers less of the bearing.
    let small = rect.width() < 420.0 || rect.height() < 380.0;
    let (legend_h, legend_w, legend_row, legend_font) = if small {
        (84.0, 118.0, 12.0, 10.5)
    } else {
        (100.0, 168.0, 15.0, 11.5)
    };
    p.rect_filled(
        egui::Rect::from_min_max(
            egui::pos2(rect.left() + 4.0, rect.bottom() - legend_h),
            egui::pos2(rect.left() + legend_w, rect.bottom() - 4.0),
        ),
        4.0,
        shade,
    );
    let font = FontId::proportional(14.0);
    let white = Color32::from_gray(230);
    p.text(
        rect.left_top() + egui::vec2(10.0, 8.0),
        Align2::LEFT_TOP,
        {
            let orbit = data
                .scene
                .as_ref()
                .map_or(state.view_options.orbit_magnification, |s| {
                    s.orbit_magnification
                });
            if header_width(rect) < 300.0 {
                format!(
                    "{} · ×{:.0} · orbit ×{orbit:.0}",
                    state.view.label(),
                    state.view_options.magnification,
                )
            } else {
                format!(
                    "{} view · displacement ×{:.0} · orbit ×{orbit:.0}",
                    state.view.label(),
                    state.view_options.magnification,
                )
            }
        },
        font.clone(),
        white,
    );
    p.text(
        rect.left_top() + egui::vec2(10.0, 28.0),
        Align2::LEFT_TOP,
        format!("contact law: {}", data.contact_model),
        FontId::proportional(12.0),
        Color32::from_gray(180),
    );
    // Gravity arrow.
    // Beside the header, or under it where the view is too narrow for both.
    let under = rect.width() < header_width(rect) + 60.0;
    let g0 = rect.right_top() + egui::vec2(-30.0, if under { 52.0 } else { 14.0 });
    let g1 = g0 + egui::vec2(0.0, 40.0);
    p.arrow(g0, g1 - g0, Stroke::new(2.5, white));
    p.text(
        g0 + egui::vec2(-10.0, 18.0),
        Align2::RIGHT_CENTER,
        "g, x",
        font.clone(),
        white,
    );
    // Legend.
    let mut y = rect.bottom() - 12.0;
    match state.view_options.coloring {
        BallColoring::Regime => {
            for r in Regime::ALL.iter().rev() {
                let c = c32(regime_color(*r));
                p.circle_filled(egui::pos2(rect.left() + 15.0, y - 5.0), 5.0, c);
                let label = r.label();
                let label = if small {
                    label.split(" (").next().unwrap_or(label)
                } else {
                    label
                };
                p.text(
                    egui::pos2(rect.left() + 25.0, y - 5.0),
                    Align2::LEFT_CENTER,
                    label,
                    FontId::proportional(legend_font),
                    white,
                );
                y -= legend_row;
            }
            p.text(
                egui::pos2(rect.left() + 10.0, y - 5.0),
                Align2::LEFT_CENTER,
                if small {
                    "contact regime"
                } else {
                    "ball contact regime, δ/δc"
                },
                FontId::proportional(legend_font),
                white,
            );
        }
        BallColoring::Force => {
            let w = 160.0;
            let x0 = rect.left() + 12.0;
            for i in 0..32 {
                let t = i as f64 / 31.0;
                let r = egui::Rect::from_min_size(
                    egui::pos2(x0 + w * i as f32 / 32.0, y - 14.0),
                    egui::vec2(w / 32.0 + 0.5, 12.0),
                );
                p.rect_filled(r, 0.0, c32(force_color(t)));
            }
            p.text(
                egui::pos2(x0, y - 20.0),
                Align2::LEFT_BOTTOM,
                "0 N",
                FontId::proportional(12.0),
                white,
            );
            p.text(
                egui::pos2(x0 + w, y - 20.0),
                Align2::RIGHT_BOTTOM,
                format!("{:.1} N", data.force_scale_n),
                FontId::proportional(12.0),
                white,
            );
            p.text(
                egui::pos2(x0, y - 36.0),
                Align2::LEFT_BOTTOM,
                "ball contact force",
                FontId::proportional(13.0),
                white,
            );
        }
    }
    // What the lines of contact and the load zone's band are.
    if state.view_options.contact_lines
        && data
            .scene
            .as_ref()
            .is_some_and(|s| !s.contact_lines.is_empty())
    {
        let items = if small {
            ["contact lines", "load zone"]
        } else {
            [
                "line of contact at α (thicker: more load)",
                "load zone (deeper orange: more load)",
            ]
        };
        let galleys: Vec<_> = items
            .iter()
            .map(|t| p.layout_no_wrap(t.to_string(), FontId::proportional(legend_font), white))
            .collect();
        let w = galleys.iter().map(|g| g.size().x).fold(0.0, f32::max) + 38.0;
        let h = 2.0 * legend_row + 12.0;
        let r = egui::Rect::from_min_max(
            egui::pos2(rect.right() - 4.0 - w, rect.bottom() - 4.0 - h),
            egui::pos2(rect.right() - 4.0, rect.bottom() - 4.0),
        );
        p.rect_filled(r, 4.0, shade);
        let swatches = [
            c32(crate::render::scene::palette::CONTACT_LINE),
            c32(crate::render::scene::palette::LOAD_ZONE),
        ];
        for (i, (g, c)) in galleys.into_iter().zip(swatches).enumerate() {
            let yc = r.top() + 6.0 + legend_row * (i as f32 + 0.5);
            let patch = egui::Rect::from_center_size(
                egui::pos2(r.left() + 17.0, yc),
                egui::vec2(20.0, 9.0),
            );
            if i == 0 {
                // The line as it is seen, over the ring.
                p.rect_filled(patch, 0.0, c32(crate::render::scene::palette::OUTER_RING));
                let line = egui::Rect::from_center_size(patch.center(), egui::vec2(20.0, 3.0));
                p.rect_filled(line, 0.0, c);
            } else {
                p.rect_filled(patch, 0.0, c);
            }
            p.galley(egui::pos2(r.left() + 32.0, yc - 0.5 * g.size().y), g, white);
        }
    }
    if data.scene.is_none() {
        p.text(
            rect.center(),
            Align2::CENTER_CENTER,
            "no bearing to show",
            font,
            white,
        );
    }
}
