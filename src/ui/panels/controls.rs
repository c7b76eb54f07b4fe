//! The left panel's controls (speed, bearing, view, waterfall) and the derived quantities. The
//! bearing editors take their labels, ranges, steps and tooltips from the parameter table
//! ([`crate::scenario::params`]).

use egui::{Color32, RichText};

use super::super::{PanelData, UiAction, UiState};
use crate::bearing::{ContactModelKind, MaterialTable};
use crate::render::View;
use crate::scenario::params::{self, Key};
use crate::scenario::{MaterialSpec, PRESETS, ScenarioFile};
use crate::view::BallColoring;

/// Ids under which the panels record where they put things, for the layout tests (egui's
/// temporary data; nothing reads them back in the app).
pub mod layout_ids {
    /// The top bar's rect (points).
    pub const TOP_PANEL: &str = "ballpass.layout.top_panel";
    /// The left panel's rect (points).
    pub const LEFT_PANEL: &str = "ballpass.layout.left_panel";
    /// The right panel's rect (points).
    pub const RIGHT_PANEL: &str = "ballpass.layout.right_panel";
    /// The contact table's column in the bottom panel (points).
    pub const CONTACTS: &str = "ballpass.layout.contacts";
    /// The bottom panel's rect (points).
    pub const BOTTOM_PANEL: &str = "ballpass.layout.bottom_panel";
    /// The live spectrum's place in the right panel, its heading included (points).
    pub const SPECTRUM: &str = "ballpass.layout.spectrum";
}

/// Width of a section's value column: what is left beside a label column of `label_w` points.
fn value_width(ui: &egui::Ui, label_w: f32) -> f32 {
    (ui.available_width() - label_w - ui.spacing().item_spacing.x).max(40.0)
}

/// A slider whose track takes the width left beside its value box and text, so that it never
/// runs past the panel's edge (egui's default track is a fixed 100 points).
/// `widest_value` is the longest text its value box shows (with the suffix).
fn fitted_slider(
    ui: &mut egui::Ui,
    slider: egui::Slider<'_>,
    text: &str,
    widest_value: &str,
) -> egui::Response {
    let width = |t: &str| {
        ui.painter()
            .layout_no_wrap(
                t.to_owned(),
                egui::TextStyle::Body.resolve(ui.style()),
                Color32::WHITE,
            )
            .size()
            .x
    };
    let value_w = (width(widest_value) + 2.0 * ui.spacing().button_padding.x)
        .max(ui.spacing().interact_size.x);
    let spacing = ui.spacing().item_spacing.x;
    let text_w = width(text);
    let beside = ui.available_width() - text_w - value_w - 2.0 * spacing - 2.0;
    if beside >= 60.0 {
        ui.scope(|ui| {
            ui.spacing_mut().slider_width = beside;
            ui.add(slider.text(text))
        })
        .inner
    } else {
        // Too narrow for the text beside the track (a large UI scale): the text goes above,
        // and still names the slider for screen readers and tests.
        ui.vertical(|ui| {
            let l = ui.label(text);
            ui.spacing_mut().slider_width =
                (ui.available_width() - value_w - spacing - 2.0).max(30.0);
            ui.add(slider).labelled_by(l.id)
        })
        .inner
    }
}

/// A section with a header that opens and closes it (open at first); the body is not indented,
/// so that a narrow panel keeps its width for the controls.
fn section(ui: &mut egui::Ui, title: &str, body: impl FnOnce(&mut egui::Ui)) {
    let id = ui.make_persistent_id(("section", title));
    egui::collapsing_header::CollapsingState::load_with_default_open(ui.ctx(), id, true)
        .show_header(ui, |ui| {
            ui.strong(title);
        })
        .body_unindented(|ui| {
            body(ui);
            ui.add_space(4.0);
        });
}

/// The left panel's contents, in sections: messages first (an error must be seen), then Speed,
/// Bearing, the derived quantities (what the speed slider is for: BPF against f_x and f_y) and
/// the view.
pub fn controls(
    ui: &mut egui::Ui,
    state: &mut UiState,
    data: &PanelData,
    actions: &mut Vec<UiAction>,
) {
    if let Some(e) = &data.error {
        ui.add(egui::Label::new(RichText::new(e).color(Color32::from_rgb(255, 110, 110))).wrap());
    }
    if let Some(s) = &data.status {
        ui.add(egui::Label::new(RichText::new(s).small()).wrap());
    }
    if let Some(open) = state.sections_request.take() {
        for title in crate::scenario::lesson::SECTIONS {
            let id = ui.make_persistent_id(("section", *title));
            let mut st = egui::collapsing_header::CollapsingState::load_with_default_open(
                ui.ctx(),
                id,
                true,
            );
            st.set_open(open.iter().any(|o| o == title));
            st.store(ui.ctx());
        }
    }
    super::lesson::lesson_section(ui, state, data, actions);
    section(ui, "Speed", |ui| speed(ui, state, actions));
    section(ui, "Bearing", |ui| bearing(ui, state, data, actions));
    section(ui, "Derived quantities", |ui| derived(ui, data));
    section(ui, "Dynamics", |ui| dynamics(ui, state, data, actions));
    section(ui, "Measured record", |ui| {
        super::measured::measured_controls(ui, state, data, actions)
    });
    section(ui, "View", |ui| view(ui, state, actions));
}

fn speed(ui: &mut egui::Ui, state: &mut UiState, actions: &mut Vec<UiAction>) {
    let p = Key::ShaftSpeedRpm.param();
    if let Some(e) = p.editor {
        let widest = format!("{:.0} {}", e.hi, e.unit);
        let speed = fitted_slider(
            ui,
            // No step grid and clamping on edits only: egui snaps the stored value to a step
            // and the range on every frame otherwise, so `--rpm 1234`, a typed value or an
            // opened file's 3048 rpm would silently become 1230 or 3050 (found by the SIGTERM
            // test). Dragging still lands on round numbers (egui's smart aim).
            egui::Slider::new(&mut state.scenario.operation.shaft_speed_rpm, e.lo..=e.hi)
                .suffix(format!(" {}", e.unit))
                .clamping(egui::SliderClamping::Edits),
            e.label,
            &widest,
        )
        .on_hover_text(format!(
            "{} ({}–{} rpm; type a value to set it exactly.)",
            p.tip, e.lo, e.hi
        ));
        if speed.changed() {
            actions.push(UiAction::SetTargetRpm(state.target_rpm()));
        }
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
        fitted_slider(
            ui,
            egui::Slider::new(&mut state.slow_motion, 0.001..=1.0).logarithmic(true),
            "slow motion",
            "0.0010",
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
    ui.checkbox(&mut state.listen, "listen")
        .on_hover_text("Play the live vibration (the acceleration the scenario's sensor chain gives, at real time) through the sound card: the ball-pass hum, a spall's knock. Its level follows an automatic gain, so a resonance does not blast; a speed change sweeps it smoothly.");
    fitted_slider(
        ui,
        egui::Slider::new(&mut state.volume, 0.0..=1.0).fixed_decimals(2),
        "volume",
        "0.00",
    )
    .on_hover_text("Volume of the listened vibration.");
}

fn material_combo(
    ui: &mut egui::Ui,
    id: &str,
    spec: &mut MaterialSpec,
    tip: &str,
    width: f32,
) -> bool {
    let current = spec.to_string();
    let mut changed = false;
    egui::ComboBox::from_id_salt(id)
        .selected_text(current.clone())
        .width(width)
        .show_ui(ui, |ui| {
            if let Ok(table) = MaterialTable::builtin() {
                for m in table.all() {
                    let n = &m.name;
                    if ui.selectable_label(current == *n, n).clicked() && current != *n {
                        *spec = MaterialSpec::Named(n.clone());
                        changed = true;
                    }
                }
            }
        })
        .response
        .on_hover_text(tip);
    changed
}

/// The keys the bearing section edits, in its order (each has an editor: a test checks).
const BEARING_ROWS: [Key; 5] = [
    Key::RadialClearanceM,
    Key::LoadXN,
    Key::LoadYN,
    Key::ShaftMassKg,
    Key::ShaftDampingNSPerM,
];

/// A drag value for the scenario key `key`, as its table entry describes it; one grid row.
fn param_row(ui: &mut egui::Ui, file: &mut ScenarioFile, key: Key) -> bool {
    let p = key.param();
    let Some(e) = p.editor else { return false };
    let (lo, hi) = e.range(file.geometry.ball_diameter_m);
    let mut v = (p.get)(file).unwrap_or(0.0) * e.scale;
    ui.label(e.label);
    let changed = ui
        .add(
            egui::DragValue::new(&mut v)
                .range(lo..=hi)
                .speed(e.speed)
                .suffix(format!(" {}", e.unit)),
        )
        .on_hover_text(p.tip)
        .changed();
    ui.end_row();
    if changed {
        (p.set)(file, v / e.scale);
    }
    changed
}

fn bearing(ui: &mut egui::Ui, state: &mut UiState, data: &PanelData, actions: &mut Vec<UiAction>) {
    let mut apply = false;
    // The preset's name is long: the selector takes the whole width, under its label.
    ui.label("preset");
    egui::ComboBox::from_id_salt("preset")
        .selected_text(data.preset_label.clone())
        .width(ui.available_width() - 2.0)
        .show_ui(ui, |ui| {
            for (p, _) in PRESETS {
                if ui.selectable_label(data.preset_label == *p, *p).clicked() {
                    state.preset = (*p).to_string();
                    actions.push(UiAction::LoadPreset((*p).to_string()));
                }
            }
        })
        .response
        .on_hover_text(
            "A shipped bearing case (assets/presets); \"custom\" once a value other than \
             the speed has been edited.",
        );
    // The grid's label column is as wide as its widest label; the combos take the rest.
    let label_w = ui
        .painter()
        .layout_no_wrap(
            "contact law".to_owned(),
            egui::TextStyle::Body.resolve(ui.style()),
            Color32::WHITE,
        )
        .size()
        .x;
    let combo_w = value_width(ui, label_w) - ui.spacing().item_spacing.x - 2.0;
    let sc = &mut state.scenario;
    egui::Grid::new("bearing").num_columns(2).show(ui, |ui| {
        ui.label("balls");
        apply |= material_combo(ui, "ball", &mut sc.materials.ball, "Ball material (steel, glass, polymer): its modulus sets the contact stiffness K, its yield strength the critical interference δc.", combo_w);
        ui.end_row();
        ui.label("inner race");
        apply |= material_combo(ui, "inner", &mut sc.materials.inner_race, "Inner race material.", combo_w);
        ui.end_row();
        ui.label("outer race");
        apply |= material_combo(ui, "outer", &mut sc.materials.outer_race, "Outer race material.", combo_w);
        ui.end_row();
        for key in BEARING_ROWS {
            apply |= param_row(ui, sc, key);
        }
        ui.label("contact law");
        let before = sc.contact.model;
        egui::ComboBox::from_id_salt("contact")
            .selected_text(before.as_str())
            .width(combo_w)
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
        actions.push(UiAction::ScenarioEdited);
    }
    if cfg!(target_arch = "wasm32") {
        // The browser has no paths: a file dialog and downloads.
        ui.horizontal_wrapped(|ui| {
            if ui
                .button("open…")
                .on_hover_text("Open a scenario file (TOML) from your disk.")
                .clicked()
            {
                actions.push(UiAction::OpenScenario(String::new()));
            }
            if ui
                .button("download")
                .on_hover_text("Download the running scenario as TOML, its target speed included.")
                .clicked()
            {
                actions.push(UiAction::SaveScenario(state.scenario_path.clone()));
            }
            copy_link_button(ui, actions);
            let label = match data.recording_s {
                Some(s) => format!("stop ({s:.0} s)"),
                None => "record clip".into(),
            };
            if ui
                .button(label)
                .on_hover_text(
                    "Record the page as a video clip (WebM, 30 frames/s, at most 10 minutes);                      press again to stop and download it (ballpass.webm). For a lecture's                      slides; the command line's `ballpass render --gif/--mp4` does the same                      offscreen.",
                )
                .clicked()
            {
                actions.push(UiAction::RecordClip);
            }
        });
        return;
    }
    let l = ui.label("scenario file");
    ui.add(egui::TextEdit::singleline(&mut state.scenario_path).desired_width(f32::INFINITY))
        .labelled_by(l.id)
        .on_hover_text("Scenario file (TOML) to open or save.");
    ui.horizontal(|ui| {
        if ui.button("open").clicked() {
            actions.push(UiAction::OpenScenario(state.scenario_path.clone()));
        }
        if ui
            .button("save")
            .on_hover_text("Write the running scenario, its current target speed included.")
            .clicked()
        {
            actions.push(UiAction::SaveScenario(state.scenario_path.clone()));
        }
        copy_link_button(ui, actions);
    });
}

/// The "copy link" button: the running state as a link for the browser build.
fn copy_link_button(ui: &mut egui::Ui, actions: &mut Vec<UiAction>) {
    if ui
        .button("copy link")
        .on_hover_text(
            "The running state (preset, speed, view, every changed value) as a link: \
             ?preset=…&rpm=…&view=…&set=KEY=VALUE. In the browser it goes to the clipboard \
             and the address bar.",
        )
        .clicked()
    {
        actions.push(UiAction::CopyLink);
    }
}

fn view(ui: &mut egui::Ui, state: &mut UiState, actions: &mut Vec<UiAction>) {
    ui.horizontal_wrapped(|ui| {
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
                state.set_view(v);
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
    fitted_slider(
        ui,
        egui::Slider::new(&mut state.view_options.magnification, 1.0..=2000.0).logarithmic(true),
        "displacement ×",
        "2000",
    )
    .on_hover_text("Visual magnification of the shaft's displacement (micrometres in reality).");
    fitted_slider(
        ui,
        egui::Slider::new(&mut state.view_options.orbit_magnification, 10.0..=50000.0)
            .logarithmic(true),
        "orbit ×",
        "50000",
    )
    .on_hover_text("Magnification of the orbit trail about the shaft's mean position.");
    ui.horizontal(|ui| {
        ui.label("UI scale");
        egui::ComboBox::from_id_salt("ui scale")
            .selected_text(format!("{:.2}×", state.ui_scale))
            .show_ui(ui, |ui| {
                for s in [1.0f32, 1.25, 1.5, 1.75, 2.0] {
                    ui.selectable_value(&mut state.ui_scale, s, format!("{s:.2}×"));
                }
            })
            .response
            .on_hover_text(
                "Size of text and controls, for a projector (also `ballpass app --ui-scale`); \
                 kept for the next session.",
            );
    });
    if ui
        .button("screenshot")
        .on_hover_text("Write the current frame to PNG (the headless path); key F12.")
        .clicked()
    {
        actions.push(UiAction::Screenshot);
    }
}

/// The waterfall's controls (right panel, under its header): the sweep's range and step, full
/// sweep or its progress and cancel, clear, and the CSV export.
pub fn waterfall_controls(
    ui: &mut egui::Ui,
    state: &mut UiState,
    data: &PanelData,
    actions: &mut Vec<UiAction>,
) {
    let (lo, hi) = params::speed_editor_range_rpm();
    ui.horizontal_wrapped(|ui| {
        ui.label("from");
        ui.add(
            egui::DragValue::new(&mut state.sweep_from_rpm)
                .range(lo..=hi)
                .suffix(" rpm"),
        );
        ui.label("to");
        ui.add(
            egui::DragValue::new(&mut state.sweep_to_rpm)
                .range(lo..=hi)
                .suffix(" rpm"),
        );
        ui.label("step");
        ui.add(
            egui::DragValue::new(&mut state.sweep_step_rpm)
                .range(10.0..=1000.0)
                .suffix(" rpm"),
        );
        egui::ComboBox::from_id_salt("sweep-mode")
            .selected_text(state.sweep_direction.label())
            .show_ui(ui, |ui| {
                for m in [
                    crate::ui::SweepMode::Independent,
                    crate::ui::SweepMode::Up,
                    crate::ui::SweepMode::Down,
                    crate::ui::SweepMode::Both,
                ] {
                    ui.selectable_value(&mut state.sweep_direction, m, m.label());
                }
            })
            .response
            .on_hover_text(
                "Each speed from rest (the paper's sweep), or one trajectory continued through \
                 the speeds up, down, or both ways: where up and down differ, the bearing has two \
                 steady motions there (a jump, hysteresis).",
            );
    });
    ui.horizontal(|ui| {
        match data.sweep_progress {
            Some((d, t)) => {
                ui.add(
                    egui::ProgressBar::new(d as f32 / t.max(1) as f32)
                        .desired_width((ui.available_width() - 70.0).max(60.0))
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
                        mode: state.sweep_direction,
                    });
                }
                if ui.button("clear").on_hover_text("Forget the waterfall.").clicked() {
                    actions.push(UiAction::ClearWaterfall);
                }
            }
        }
    });
    if let Some(runs) = data.sweep_curves.as_ref().filter(|r| r.len() > 1)
        && data.sweep_progress.is_none()
    {
        ui.horizontal_wrapped(|ui| {
            ui.label("waterfall of the run").on_hover_text(
                "An up and down sweep has two runs; the waterfall shows one of them at a \
                     time (the resonance curves show both). Where they differ, the bearing has \
                     two steady motions at that speed.",
            );
            for (i, (label, _)) in runs.iter().enumerate() {
                if ui
                    .selectable_label(data.sweep_run_shown == i, label.as_str())
                    .clicked()
                    && data.sweep_run_shown != i
                {
                    actions.push(UiAction::ShowSweepRun(i));
                }
            }
        });
    }
    ui.horizontal(|ui| {
        let l = ui.label("csv");
        let export_w = ui
            .painter()
            .layout_no_wrap(
                "export CSV".to_owned(),
                egui::TextStyle::Button.resolve(ui.style()),
                Color32::WHITE,
            )
            .size()
            .x
            + 2.0 * ui.spacing().button_padding.x;
        let field_w = (ui.available_width()
            - export_w
            - 2.0 * ui.spacing().item_spacing.x
            - 2.0 * ui.spacing().button_padding.x
            - 4.0)
            .max(60.0);
        if !cfg!(target_arch = "wasm32") {
            ui.add(egui::TextEdit::singleline(&mut state.export_path).desired_width(field_w))
                .labelled_by(l.id)
                .on_hover_text("CSV file for the waterfall export.");
        }
        if ui
            .button("export CSV")
            .on_hover_text("Write the waterfall as CSV (rpm, freq_hz, amplitude_x_m, amplitude_y_m), as `ballpass sweep --out` does.")
            .clicked()
        {
            actions.push(UiAction::ExportWaterfall(state.export_path.clone()));
        }
    });
}

/// The derived quantities of the running model and speed: first what the speed slider is for
/// (BPF against the natural frequencies, the critical speeds), then the contact. Each row wraps
/// its value under its name when the panel is narrow.
pub fn derived(ui: &mut egui::Ui, data: &PanelData) {
    let (Some(d), Some(f)) = (&data.summary, &data.frequencies) else {
        ui.label("—");
        return;
    };
    let row = |ui: &mut egui::Ui, k: &str, v: String, tip: &str| {
        ui.horizontal_wrapped(|ui| {
            ui.label(RichText::new(format!("{k}:")).weak())
                .on_hover_text(tip);
            ui.label(RichText::new(v).strong()).on_hover_text(tip);
        });
    };
    row(
        ui,
        "BPF",
        format!("{:.2} Hz", f.bpf_hz),
        "Ball pass frequency at the target speed, Z·f_cage (Eq. 6–8).",
    );
    if d.axis_modes() {
        row(
            ui,
            "natural freq. f_x",
            format!("{:.2} Hz", d.natural_frequencies_hz.x),
            "Linearised at the static equilibrium with a ball at the bottom (the paper: 212.40 Hz).",
        );
        row(
            ui,
            "natural freq. f_y",
            format!("{:.2} Hz", d.natural_frequencies_hz.y),
            "The paper: 179.95 Hz. Lower than f_x: gravity loads the contacts along x, and Hertz contacts stiffen with load.",
        );
    } else {
        for (k, (m, label)) in d.modes.iter().zip(d.mode_labels).enumerate().rev() {
            let range = d.range.map_or_else(String::new, |r| {
                format!(
                    " ({:.0}–{:.0} over a ball pass)",
                    r.modes_hz[k].0, r.modes_hz[k].1
                )
            });
            row(
                ui,
                &format!("mode {label}"),
                format!(
                    "{:.1} Hz at {:.0}°{range}",
                    m.frequency_hz,
                    m.direction_rad.to_degrees()
                ),
                "The load is not along x: the modes lie along and across it (the tangent stiffness's principal directions, angle from x).",
            );
        }
    }
    row(
        ui,
        "critical speeds",
        format!("x {:.0}, y {:.0} rpm", d.critical_rpm.x, d.critical_rpm.y),
        "Speeds at which the BPF equals f_x and f_y.",
    );
    if d.axis_modes() {
        let range = match d.range {
            Some(r) => format!("{:.1}–{:.1} Hz", r.lo.y, r.hi.y),
            None => "…".into(),
        };
        row(
            ui,
            "f_y over a ball pass",
            range,
            "The stiffness varies as the balls move: the range over one ball-pass period.",
        );
    }
    row(
        ui,
        "contact stiffness K",
        format!("{:.3e} N/m^1.5", d.stiffness_n_per_m1_5),
        "Series Hertz stiffness of a ball's inner and outer contacts (Harris, exact elliptic integrals): Q = K δ^1.5.",
    );
    row(
        ui,
        "static deflection",
        format!("{:.3} µm", d.static_deflection_m.x * 1e6),
        "Shaft deflection under M g + P_x at static equilibrium.",
    );
    if let Some(b) = &d.most_loaded {
        row(
            ui,
            "most loaded ball",
            format!("{:.2} N, δ/δc = {:.2}", b.load_n, b.ratio),
            "Load and δ/δc of the most loaded ball at static equilibrium; δc is the critical interference (Eq. 1) where yield begins.",
        );
        row(
            ui,
            "its regime",
            b.regime.label().to_string(),
            "≤ 1 elastic; 1–6 a plastic zone below the surface; 6–68 elastic-plastic; > 68 fully plastic (Kogut & Etsion, as the paper states).",
        );
    }
    row(
        ui,
        "yield model",
        format!("inner {}, outer {}", d.plastic_model.0, d.plastic_model.1),
        "Indentation: a harder ball presses into a softer race (it yields first). Flattening: a softer ball flattens on a harder race.",
    );
    row(
        ui,
        "critical loads P_c",
        format!("{:.1} / {:.1} N", d.critical_load_n.x, d.critical_load_n.y),
        "Ball load at which the inner / outer contact starts to yield (maximum Hertz pressure = C·S_y).",
    );
}

/// The Dynamics section: the live Poincaré section of the running simulation with its class,
/// and a bifurcation diagram against the speed computed in the background (progress, cancel),
/// the current speed marked on it.
fn dynamics(ui: &mut egui::Ui, state: &mut UiState, data: &PanelData, actions: &mut Vec<UiAction>) {
    let class = data
        .section_class
        .clone()
        .unwrap_or_else(|| "collecting points (the speed must be steady)".into());
    ui.add(
        egui::Label::new(
            RichText::new(format!(
                "One point per ball pass (1/BPF), the cage at the same phase: one point is a \
                 period-1 motion, two a period-2 (a subharmonic), a closed curve \
                 quasi-periodic, a cloud chaos. Now: {class}."
            ))
            .small(),
        )
        .wrap(),
    );
    let w = ui.available_width();
    crate::ui::lab::section(
        ui,
        "live-section",
        &data.section,
        &class,
        (0.75 * w).clamp(90.0, 220.0),
    );
    let speed_key = Key::ShaftSpeedRpm;
    let d_m = state.scenario.geometry.ball_diameter_m;
    let editor = |key: Key| key.param().editor;
    ui.horizontal_wrapped(|ui| {
        let l = ui.label("against");
        let current = editor(state.bifurcation_param).map_or("shaft speed", |e| e.label);
        egui::ComboBox::from_id_salt("bifurcation-param")
            .selected_text(current)
            .show_ui(ui, |ui| {
                for &key in Key::ALL {
                    let Some(e) = editor(key) else { continue };
                    if ui
                        .selectable_label(state.bifurcation_param == key, e.label)
                        .on_hover_text(key.name())
                        .clicked()
                        && state.bifurcation_param != key
                    {
                        state.bifurcation_param = key;
                        let (lo, hi) = e.range(d_m);
                        state.bifurcation_from_value = lo;
                        state.bifurcation_to_value = hi;
                    }
                }
            })
            .response
            .labelled_by(l.id)
            .on_hover_text(
                "The scenario key the diagram varies: the speed, or any key of the bearing \
                 editor (a clearance, a load, the damping…), the others as they are now and \
                 the shaft at the current speed.",
            );
    });
    let speed = state.bifurcation_param == speed_key;
    ui.horizontal_wrapped(|ui| {
        if speed {
            let (lo, hi) = params::speed_editor_range_rpm();
            for (name, v) in [
                ("from", &mut state.bifurcation_from_rpm),
                ("to", &mut state.bifurcation_to_rpm),
            ] {
                let l = ui.label(name);
                ui.add(
                    egui::DragValue::new(v)
                        .range(lo.max(100.0)..=hi)
                        .suffix(" rpm"),
                )
                .labelled_by(l.id);
            }
        } else if let Some(e) = editor(state.bifurcation_param) {
            let (lo, hi) = e.range(d_m);
            for (name, v) in [
                ("from", &mut state.bifurcation_from_value),
                ("to", &mut state.bifurcation_to_value),
            ] {
                let l = ui.label(name);
                ui.add(
                    egui::DragValue::new(v)
                        .range(lo..=hi)
                        .speed(e.speed)
                        .suffix(format!(" {}", e.unit)),
                )
                .labelled_by(l.id);
            }
        }
        let l = ui.label(if speed { "speeds" } else { "values" });
        ui.add(egui::DragValue::new(&mut state.bifurcation_steps).range(2..=400))
            .labelled_by(l.id);
    });
    ui.horizontal(|ui| match data.bifurcation_progress {
        Some((d, t)) => {
            ui.add(
                egui::ProgressBar::new(d as f32 / t.max(1) as f32)
                    .desired_width((ui.available_width() - 70.0).max(60.0))
                    .text(format!("{d}/{t}")),
            );
            if ui
                .button("cancel")
                .on_hover_text("Stop the bifurcation diagram.")
                .clicked()
            {
                actions.push(UiAction::CancelBifurcation);
            }
        }
        None => {
            if ui
                .button("bifurcation diagram")
                .on_hover_text(
                    "Poincaré points against the speed, continued up (blue) and down (orange) so \
                     that coexisting motions show as branches that differ: in the background, \
                     one direction per core; cancel any time.",
                )
                .clicked()
            {
                let (from, to) = match editor(state.bifurcation_param) {
                    Some(e) if !speed => (
                        state.bifurcation_from_value / e.scale,
                        state.bifurcation_to_value / e.scale,
                    ),
                    _ => (state.bifurcation_from_rpm, state.bifurcation_to_rpm),
                };
                actions.push(UiAction::StartBifurcation {
                    param: state.bifurcation_param,
                    from,
                    to,
                    steps: state.bifurcation_steps,
                });
            }
        }
    });
    if let Some(b) = &data.bifurcation {
        let (label, scale) = match editor(data.bifurcation_param) {
            Some(e) if data.bifurcation_param != speed_key => {
                (format!("{} ({})", e.label, e.unit), e.scale)
            }
            _ => ("shaft speed (rpm)".to_string(), 1.0),
        };
        crate::ui::lab::bifurcation(
            ui,
            "live-bifurcation",
            b,
            &label,
            1,
            data.bifurcation_mark,
            scale,
            (0.8 * w).clamp(100.0, 240.0),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every key the bearing section lists has an editor: without one its row would be left
    /// out silently.
    #[test]
    fn every_bearing_row_has_an_editor() {
        for key in BEARING_ROWS {
            assert!(key.param().editor.is_some(), "{key} has no editor");
        }
    }
}
