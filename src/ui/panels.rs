//! The panels: top bar, controls (left), spectrum and waterfall (right), time signal, orbit and
//! contact table (bottom), and the 3D view in the centre.

use egui::{Align2, Color32, FontId, RichText, Sense, Stroke};

use super::plots::{self, PlotCache};
use super::{Axis, PanelData, UiAction, UiState};
use crate::live::{BallColoring, force_color, regime_color};
use crate::physics::plastic::Regime;
use crate::render::bridge::SceneCallback;
use crate::render::{Camera, View};
use crate::scenario::{ContactModelKind, MaterialSpec};

fn c32(c: [f32; 4]) -> Color32 {
    Color32::from_rgb(
        (c[0] * 255.0) as u8,
        (c[1] * 255.0) as u8,
        (c[2] * 255.0) as u8,
    )
}

/// Title, status and the current speed.
pub fn top_bar(ui: &mut egui::Ui, state: &UiState, data: &PanelData) {
    egui::Panel::top("top").show(ui, |ui| {
        ui.horizontal(|ui| {
            ui.heading("ballpass");
            ui.label(RichText::new(&data.scenario_name).strong());
            ui.separator();
            let bpf = data.spectrum.as_ref().map(|s| s.bpf_hz).unwrap_or(0.0);
            ui.label(format!(
                "speed {:.0} rpm (target {:.0})  ·  BPF {:.1} Hz  ·  t = {:.2} s",
                data.rpm_now, state.target_rpm, bpf, data.sim_time_s
            ))
            .on_hover_text(
                "Shaft speed now and the target it ramps to; the ball pass frequency \
                 BPF = Z·f_cage (Eq. 6) at that speed; simulated time of the physics that feeds \
                 the spectrum.",
            );
            if let Some(fps) = data.fps {
                ui.separator();
                ui.label(format!("{fps:.0} fps"));
            }
            if let Some((d, t)) = data.sweep_progress {
                ui.separator();
                ui.label(format!("full sweep {d}/{t}"));
            }
        });
    });
}

fn material_combo(
    ui: &mut egui::Ui,
    id: &str,
    spec: &mut MaterialSpec,
    names: &[String],
    tip: &str,
) -> bool {
    let current = spec.to_string();
    let mut changed = false;
    egui::ComboBox::from_id_salt(id)
        .selected_text(current.clone())
        .width(130.0)
        .show_ui(ui, |ui| {
            for n in names {
                if ui.selectable_label(current == *n, n).clicked() && current != *n {
                    *spec = MaterialSpec::Named(n.clone());
                    changed = true;
                }
            }
        })
        .response
        .on_hover_text(tip);
    changed
}

/// The controls and the derived quantities.
pub fn left_panel(
    ui: &mut egui::Ui,
    state: &mut UiState,
    data: &PanelData,
    actions: &mut Vec<UiAction>,
) {
    let w = ui.ctx().content_rect().width();
    egui::Panel::left("controls")
        .exact_size((0.22 * w).clamp(180.0, 360.0))
        .resizable(false)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                controls(ui, state, data, actions);
                ui.separator();
                derived(ui, data);
            });
        });
}

fn controls(ui: &mut egui::Ui, state: &mut UiState, data: &PanelData, actions: &mut Vec<UiAction>) {
    ui.strong("Speed");
    let speed = ui
        .add(
            egui::Slider::new(&mut state.target_rpm, 0.0..=6000.0)
                .text("target speed")
                .suffix(" rpm")
                .step_by(10.0),
        )
        .on_hover_text(
            "Target shaft speed (0–6000 rpm; type a value to set it exactly). The shaft ramps \
             to it smoothly; watch the BPF line in the spectrum move and the amplitude grow as \
             it crosses a natural frequency (x near 3050 rpm, y near 2500 rpm).",
        );
    if speed.changed() {
        actions.push(UiAction::SetTargetRpm(state.target_rpm));
    }
    ui.horizontal(|ui| {
        let r = ui
            .add(
                egui::DragValue::new(&mut state.ramp_rpm_per_s)
                    .range(10.0..=20000.0)
                    .suffix(" rpm/s"),
            )
            .on_hover_text(
                "How fast the speed follows the slider (a ramp, so the balls never jump).",
            );
        if r.changed() {
            actions.push(UiAction::SetRamp(state.ramp_rpm_per_s));
        }
        ui.label("ramp");
    });
    ui.horizontal(|ui| {
        ui.add(
            egui::Slider::new(&mut state.slow_motion, 0.001..=1.0)
                .logarithmic(true)
                .text("slow motion"),
        )
        .on_hover_text(
            "Animation speed as a fraction of real time: at 3050 rpm the shaft turns 50 times a \
             second, too fast to follow. The physics behind the spectrum keeps running at full \
             rate.",
        );
    });
    ui.horizontal(|ui| {
        let label = if state.paused { "run" } else { "pause" };
        if ui
            .button(label)
            .on_hover_text("Pause or resume the animation.")
            .clicked()
        {
            state.paused = !state.paused;
        }
        if ui
            .add_enabled(state.paused, egui::Button::new("step"))
            .on_hover_text("Advance the paused animation by one frame.")
            .clicked()
        {
            actions.push(UiAction::Step);
        }
        if ui
            .button("reset")
            .on_hover_text("Restart from the static equilibrium.")
            .clicked()
        {
            actions.push(UiAction::Reset);
        }
    });

    ui.separator();
    ui.strong("Bearing");
    let mut apply = false;
    ui.horizontal(|ui| {
        ui.label("preset");
        egui::ComboBox::from_id_salt("preset")
            .selected_text(state.preset.clone())
            .width(170.0)
            .show_ui(ui, |ui| {
                for p in &data.presets {
                    if ui.selectable_label(state.preset == *p, p).clicked() {
                        state.preset = p.clone();
                        actions.push(UiAction::LoadPreset(p.clone()));
                    }
                }
            })
            .response
            .on_hover_text("A shipped bearing case (assets/presets).");
    });
    let sc = &mut state.scenario;
    egui::Grid::new("bearing").num_columns(2).show(ui, |ui| {
        ui.label("balls");
        apply |= material_combo(ui, "ball", &mut sc.materials.ball, &data.materials, "Ball material (steel, glass, polymer): its modulus sets the contact stiffness K, its yield strength the critical interference δc.");
        ui.end_row();
        ui.label("inner race");
        apply |= material_combo(ui, "inner", &mut sc.materials.inner_race, &data.materials, "Inner race material.");
        ui.end_row();
        ui.label("outer race");
        apply |= material_combo(ui, "outer", &mut sc.materials.outer_race, &data.materials, "Outer race material.");
        ui.end_row();
        ui.label("clearance");
        let mut c_um = sc.geometry.radial_clearance_m * 1e6;
        let max_um = 0.1 * sc.geometry.ball_diameter_m * 1e6;
        if ui
            .add(egui::DragValue::new(&mut c_um).range(0.0..=max_um.max(0.0)).speed(0.1).suffix(" µm"))
            .on_hover_text("Radial clearance c_r: a ball carries load only when δ_j = x cos θ_j + y sin θ_j − c_r > 0.")
            .changed()
        {
            sc.geometry.radial_clearance_m = c_um * 1e-6;
            apply = true;
        }
        ui.end_row();
        ui.label("load P_x");
        apply |= ui
            .add(egui::DragValue::new(&mut sc.shaft.load_x_n).range(-150.0..=150.0).speed(0.5).suffix(" N"))
            .on_hover_text("External force on the shaft along x (down, with gravity), added to M g.")
            .changed();
        ui.end_row();
        ui.label("load P_y");
        apply |= ui
            .add(egui::DragValue::new(&mut sc.shaft.load_y_n).range(-150.0..=150.0).speed(0.5).suffix(" N"))
            .on_hover_text("External force on the shaft along y (horizontal).")
            .changed();
        ui.end_row();
        ui.label("mass");
        apply |= ui
            .add(egui::DragValue::new(&mut sc.shaft.mass_kg).range(0.01..=100.0).speed(0.005).suffix(" kg"))
            .on_hover_text("Shaft mass M. The natural frequencies scale as (K/M)^(1/3) under gravity alone.")
            .changed();
        ui.end_row();
        ui.label("damping");
        apply |= ui
            .add(egui::DragValue::new(&mut sc.shaft.damping_n_s_per_m).range(0.0..=1000.0).speed(0.5).suffix(" N·s/m"))
            .on_hover_text("Viscous damping c (the paper states none). It sets how high the resonance peaks.")
            .changed();
        ui.end_row();
        ui.label("contact law");
        let before = sc.contact.model;
        egui::ComboBox::from_id_salt("contact")
            .selected_text(before.as_str())
            .show_ui(ui, |ui| {
                for m in ContactModelKind::ALL {
                    ui.selectable_value(&mut sc.contact.model, m, m.as_str());
                }
            })
            .response
            .on_hover_text("hertz: Q = K δ^1.5 (the paper's simulations). jackson-green, kogut-etsion: elasto-plastic laws that soften the contact beyond the critical interference δc.");
        apply |= sc.contact.model != before;
        ui.end_row();
    });
    if data.has_defects
        && ui
            .checkbox(&mut state.defects_enabled, "defects on")
            .on_hover_text("Switch the scenario's localised defects on or off, live: compare the faulty bearing's spectrum with the healthy one's (dotted).")
            .changed()
    {
        apply = true;
    }
    if apply {
        actions.push(UiAction::ApplyScenario(Box::new(state.scenario.clone())));
    }
    ui.horizontal(|ui| {
        let l = ui.label("file");
        ui.add(egui::TextEdit::singleline(&mut state.scenario_path).desired_width(95.0))
            .labelled_by(l.id)
            .on_hover_text("Scenario file (TOML) to open or save.");
        if ui.button("open").clicked() {
            actions.push(UiAction::OpenScenario(state.scenario_path.clone()));
        }
        if ui.button("save").clicked() {
            actions.push(UiAction::SaveScenario(state.scenario_path.clone()));
        }
    });

    ui.separator();
    ui.strong("View");
    ui.horizontal(|ui| {
        for v in View::ALL {
            if ui
                .selectable_label(state.view == v, v.label())
                .on_hover_text(match v {
                    View::Front => {
                        "Along the shaft axis: the ball pass and the orbit are clearest."
                    }
                    View::Iso => "Isometric view.",
                    View::Section => "Rings cut open: the groove profiles and the balls in them.",
                })
                .clicked()
            {
                state.view = v;
                state.camera =
                    Camera::for_view(v, (state.scenario.geometry.outside_diameter_m * 1e3) as f32);
                state.view_options.section = v == View::Section;
            }
        }
    });
    ui.horizontal(|ui| {
        ui.label("balls by");
        ui.selectable_value(&mut state.view_options.coloring, BallColoring::Regime, "regime")
            .on_hover_text("Colour each ball by its contact regime, δ/δc (Kogut–Etsion's thresholds as the paper states them).");
        ui.selectable_value(&mut state.view_options.coloring, BallColoring::Force, "force")
            .on_hover_text("Colour each ball by its contact force.");
    });
    ui.add(
        egui::Slider::new(&mut state.view_options.magnification, 1.0..=2000.0)
            .logarithmic(true)
            .text("displacement ×"),
    )
    .on_hover_text("Visual magnification of the shaft's displacement (micrometres in reality).");
    ui.add(
        egui::Slider::new(&mut state.view_options.orbit_magnification, 10.0..=50000.0)
            .logarithmic(true)
            .text("orbit ×"),
    )
    .on_hover_text("Magnification of the orbit trail about the shaft's mean position.");

    ui.separator();
    ui.strong("Waterfall");
    ui.horizontal(|ui| {
        ui.add(
            egui::DragValue::new(&mut state.sweep_from_rpm)
                .range(0.0..=6000.0)
                .suffix(" rpm"),
        );
        ui.label("to");
        ui.add(
            egui::DragValue::new(&mut state.sweep_to_rpm)
                .range(0.0..=6000.0)
                .suffix(" rpm"),
        );
        ui.label("step");
        ui.add(
            egui::DragValue::new(&mut state.sweep_step_rpm)
                .range(10.0..=1000.0)
                .suffix(" rpm"),
        );
    });
    ui.horizontal(|ui| {
        match data.sweep_progress {
            Some((d, t)) => {
                ui.add(
                    egui::ProgressBar::new(d as f32 / t.max(1) as f32)
                        .desired_width(150.0)
                        .text(format!("{d}/{t}")),
                );
                if ui.button("cancel").on_hover_text("Stop the full sweep.").clicked() {
                    actions.push(UiAction::CancelSweep);
                }
            }
            None => {
                if ui
                    .button("full sweep")
                    .on_hover_text("Compute the whole waterfall in the background, every speed settled 0.5 s and recorded 1 s (the paper's sweep), on all cores. The UI stays responsive; cancel any time.")
                    .clicked()
                {
                    actions.push(UiAction::StartSweep {
                        from_rpm: state.sweep_from_rpm,
                        to_rpm: state.sweep_to_rpm,
                        step_rpm: state.sweep_step_rpm,
                    });
                }
                if ui.button("clear").on_hover_text("Forget the waterfall.").clicked() {
                    actions.push(UiAction::ClearWaterfall);
                }
            }
        }
    });
    ui.horizontal(|ui| {
        let l = ui.label("csv");
        ui.add(egui::TextEdit::singleline(&mut state.export_path).desired_width(95.0))
            .labelled_by(l.id)
            .on_hover_text("CSV file for the waterfall export.");
        if ui
            .button("export CSV")
            .on_hover_text("Write the waterfall as CSV (rpm, freq_hz, amplitude_x_m, amplitude_y_m), as `ballpass sweep --out` does.")
            .clicked()
        {
            actions.push(UiAction::ExportWaterfall(state.export_path.clone()));
        }
        if ui
            .button("screenshot")
            .on_hover_text("Write the current frame to PNG (the headless path); key F12.")
            .clicked()
        {
            actions.push(UiAction::Screenshot);
        }
    });
    if let Some(e) = &data.error {
        ui.colored_label(Color32::from_rgb(255, 110, 110), e);
    }
    if let Some(s) = &data.status {
        ui.label(RichText::new(s).small());
    }
}

fn derived(ui: &mut egui::Ui, data: &PanelData) {
    ui.strong("Derived quantities");
    let Some(d) = &data.derived else {
        ui.label("—");
        return;
    };
    egui::Grid::new("derived").num_columns(2).striped(true).show(ui, |ui| {
        let row = |ui: &mut egui::Ui, k: &str, v: String, tip: &str| {
            ui.label(k).on_hover_text(tip);
            ui.label(v).on_hover_text(tip);
            ui.end_row();
        };
        row(ui, "contact stiffness K", format!("{:.3e} N/m^1.5", d.stiffness_n_per_m1_5), "Series Hertz stiffness of a ball's inner and outer contacts (Harris, exact elliptic integrals): Q = K δ^1.5.");
        row(ui, "natural freq. f_x", format!("{:.2} Hz", d.natural_frequencies_hz.x), "Linearised at the static equilibrium with a ball at the bottom (the paper: 212.40 Hz).");
        row(ui, "natural freq. f_y", format!("{:.2} Hz", d.natural_frequencies_hz.y), "The paper: 179.95 Hz. Lower than f_x: gravity loads the contacts along x, and Hertz contacts stiffen with load.");
        row(ui, "f_y over a ball pass", format!("{:.1}–{:.1} Hz", d.range_hz.0.y, d.range_hz.1.y), "The stiffness varies as the balls move: the range over one ball-pass period.");
        row(ui, "BPF", format!("{:.2} Hz", d.frequencies.bpf_hz), "Ball pass frequency at the target speed, Z·f_cage (Eq. 6–8).");
        row(ui, "critical speeds", format!("x {:.0}, y {:.0} rpm", d.critical_rpm.x, d.critical_rpm.y), "Speeds at which the BPF equals f_x and f_y.");
        row(ui, "static deflection", format!("{:.3} µm", d.static_deflection_m.x * 1e6), "Shaft deflection under M g + P_x at static equilibrium.");
        if let Some(b) = &d.most_loaded {
            row(ui, "most loaded ball", format!("{:.2} N, δ/δc = {:.2}", b.load_n, b.ratio), "Load and δ/δc of the most loaded ball at static equilibrium; δc is the critical interference (Eq. 1) where yield begins.");
            row(ui, "its regime", b.regime.label().to_string(), "≤ 1 elastic; 1–6 a plastic zone below the surface; 6–68 elastic-plastic; > 68 fully plastic (Kogut & Etsion, as the paper states).");
        }
        row(ui, "yield model", format!("inner {}, outer {}", d.plastic_model.0, d.plastic_model.1), "Indentation: a harder ball presses into a softer race (it yields first). Flattening: a softer ball flattens on a harder race.");
        row(ui, "critical loads P_c", format!("{:.1} / {:.1} N", d.critical_load_n.x, d.critical_load_n.y), "Ball load at which the inner / outer contact starts to yield (maximum Hertz pressure = C·S_y).");
    });
}

/// Spectrum and waterfall.
pub fn right_panel(
    ui: &mut egui::Ui,
    state: &mut UiState,
    data: &PanelData,
    cache: &mut PlotCache,
) {
    let w = ui.ctx().content_rect().width();
    egui::Panel::right("plots")
        .exact_size((0.34 * w).clamp(220.0, 640.0))
        .resizable(false)
        .show(ui, |ui| {
            let h = ui.available_height();
            ui.strong("Live spectrum")
                .on_hover_text("The spectrum over the last half second, updated continuously.");
            plots::spectrum(ui, data, (0.48 * h - 30.0).max(80.0));
            ui.horizontal(|ui| {
                ui.strong("Waterfall");
                ui.selectable_value(&mut state.waterfall_axis, Axis::X, "x");
                ui.selectable_value(&mut state.waterfall_axis, Axis::Y, "y");
                ui.label(format!("{} speeds", data.waterfall.rows.len()));
            });
            plots::waterfall(
                ui,
                state,
                data,
                cache,
                (ui.available_height() - 10.0).max(80.0),
            );
        });
}

/// Time signal, orbit and contact table.
pub fn bottom_panel(ui: &mut egui::Ui, _state: &UiState, data: &PanelData) {
    egui::Panel::bottom("bottom")
        .exact_size((0.285 * ui.ctx().content_rect().height()).clamp(150.0, 320.0))
        .resizable(false)
        .show(ui, |ui| {
            let h = (ui.available_height() - 22.0).max(60.0);
            let w = ui.available_width();
            ui.horizontal_top(|ui| {
                for (i, frac) in [0.36f32, 0.26, 0.38].into_iter().enumerate() {
                    ui.allocate_ui(egui::vec2(w * frac - 8.0, h + 20.0), |ui| {
                        ui.vertical(|ui| match i {
                            0 => {
                                ui.strong("Time signal");
                                plots::time_signal(ui, data, h);
                            }
                            1 => {
                                ui.strong("Shaft orbit");
                                plots::orbit(ui, data, h);
                            }
                            _ => {
                                ui.strong("Contacts").on_hover_text(
                                    "Each ball's radial deflection δ, load Q and δ/δc now (the \
                                     animated state); the dot is coloured by its regime.",
                                );
                                contact_table(ui, data);
                            }
                        });
                    });
                }
            });
        });
}

fn contact_table(ui: &mut egui::Ui, data: &PanelData) {
    egui::ScrollArea::vertical()
        .id_salt("contacts")
        .show(ui, |ui| {
            ui.spacing_mut().item_spacing.y = 0.0;
            ui.spacing_mut().interact_size.y = 13.0;
            egui::Grid::new("contacts")
                .striped(true)
                .num_columns(4)
                .spacing(egui::vec2(8.0, 0.0))
                .show(ui, |ui| {
                    for h in ["ball", "δ (µm)", "Q (N)", "δ/δc"] {
                        ui.label(RichText::new(h).small().strong());
                    }
                    ui.end_row();
                    for (j, b) in data.contacts.iter().enumerate() {
                        let color = c32(regime_color(b.regime));
                        ui.horizontal(|ui| {
                            let (r, _) =
                                ui.allocate_exact_size(egui::vec2(10.0, 10.0), Sense::hover());
                            ui.painter().circle_filled(r.center(), 4.5, color);
                            ui.label(RichText::new(format!("{j}")).small());
                        })
                        .response
                        .on_hover_text(format!(
                            "ball {j} at θ = {:.0}° from the bottom: {}",
                            b.angle_rad.to_degrees(),
                            b.regime.label()
                        ));
                        ui.label(
                            RichText::new(format!("{:.2}", b.deflection_m.max(0.0) * 1e6)).small(),
                        );
                        ui.label(RichText::new(format!("{:.2}", b.load_n)).small());
                        ui.label(RichText::new(format!("{:.2}", b.ratio)).small());
                        ui.end_row();
                    }
                });
        });
}

/// The 3D view with its overlay (view name, magnification, legend, gravity) and the camera
/// controls: drag to orbit, right-drag (or shift-drag) to pan, scroll to zoom.
pub fn central_view(
    ui: &mut egui::Ui,
    state: &mut UiState,
    data: &PanelData,
    _actions: &mut [UiAction],
) {
    egui::CentralPanel::no_frame().show(ui, |ui| {
        let rect = ui.available_rect_before_wrap();
        let resp = ui.allocate_rect(rect, Sense::click_and_drag());
        if resp.dragged() {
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
                    snapshot: scene.clone(),
                    camera: state.camera,
                    size_px,
                },
            ));
        }
        overlay(ui, state, data, resp.rect);
        // The explanation sits on a small "?" in the header, not on the whole view.
        let help = egui::Rect::from_min_size(
            resp.rect.left_top() + egui::vec2(280.0, 8.0),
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
                 (x) points down. Drag to orbit, right-drag to pan, scroll to zoom.",
        );
    });
}

fn overlay(ui: &egui::Ui, state: &UiState, data: &PanelData, rect: egui::Rect) {
    let p = ui.painter_at(rect);
    let shade = Color32::from_black_alpha(150);
    p.rect_filled(
        egui::Rect::from_min_size(
            rect.left_top() + egui::vec2(4.0, 4.0),
            egui::vec2(300.0, 40.0),
        ),
        4.0,
        shade,
    );
    p.rect_filled(
        egui::Rect::from_min_max(
            egui::pos2(rect.left() + 4.0, rect.bottom() - 100.0),
            egui::pos2(rect.left() + 168.0, rect.bottom() - 4.0),
        ),
        4.0,
        shade,
    );
    let font = FontId::proportional(14.0);
    let white = Color32::from_gray(230);
    p.text(
        rect.left_top() + egui::vec2(10.0, 8.0),
        Align2::LEFT_TOP,
        format!(
            "{} view · displacement ×{:.0} · orbit ×{:.0}",
            state.view.label(),
            state.view_options.magnification,
            data.scene
                .as_ref()
                .map_or(state.view_options.orbit_magnification, |s| s
                    .orbit_magnification)
        ),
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
    let g0 = rect.right_top() + egui::vec2(-30.0, 14.0);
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
                p.text(
                    egui::pos2(rect.left() + 25.0, y - 5.0),
                    Align2::LEFT_CENTER,
                    r.label(),
                    FontId::proportional(11.5),
                    white,
                );
                y -= 15.0;
            }
            p.text(
                egui::pos2(rect.left() + 10.0, y - 5.0),
                Align2::LEFT_CENTER,
                "ball contact regime, δ/δc",
                FontId::proportional(11.5),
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
