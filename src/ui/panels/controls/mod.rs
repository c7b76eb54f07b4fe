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

mod derived;
mod dynamics;
mod waterfall;
use derived::*;
use dynamics::*;
pub(super) use waterfall::waterfall_controls;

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
    /// The 3D view's rect (points).
    pub const VIEW3D: &str = "ballpass.layout.view3d";
    /// The speed slider's rect with its value box (points).
    pub const SPEED_SLIDER: &str = "ballpass.layout.speed_slider";
    /// The compact layout's tab bar (points).
    pub const TAB_BAR: &str = "ballpass.layout.tab_bar";
    /// The compact layout's panel beside or under the 3D view, where the chosen tab shows
    /// (points).
    pub const TAB_PANEL: &str = "ballpass.layout.tab_panel";
    /// The running lesson's card in the compact layout (points).
    pub const LESSON_CARD: &str = "ballpass.layout.lesson_card";
    /// The size class of the last frame ([`crate::ui::SizeClass`]).
    pub const SIZE_CLASS: &str = "ballpass.layout.size_class";

    /// The desktop layout's panel regions, which the frame's kept panels use: the compact
    /// layout forgets them.
    pub const DESKTOP_REGIONS: [&str; 5] =
        [TOP_PANEL, LEFT_PANEL, RIGHT_PANEL, CONTACTS, BOTTOM_PANEL];
}

/// Height of a touch target: the speed slider on a touch screen, the compact layout's tabs and
/// lesson buttons (CSS px, which are points at UI scale 1; Apple's Human Interface Guidelines
/// and WCAG 2.5.5 ask for 44).
pub const TOUCH_TARGET_PT: f32 = 44.0;

/// Width of a section's value column: what is left beside a label column of `label_w` points.
fn value_width(ui: &egui::Ui, label_w: f32) -> f32 {
    (ui.available_width() - label_w - ui.spacing().item_spacing.x).max(40.0)
}

/// A slider whose track takes the width left beside its value box and text, so that it never
/// runs past the panel's edge (egui's default track is a fixed 100 points).
/// `widest_value` is the longest text its value box shows (with the suffix).
pub(super) fn fitted_slider(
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

/// The compact layout's Bearing tab: the same sections, the bearing first (the speed slider
/// and the lesson have places of their own there).
pub fn controls_compact(
    ui: &mut egui::Ui,
    state: &mut UiState,
    data: &PanelData,
    actions: &mut Vec<UiAction>,
) {
    section(ui, "Bearing", |ui| bearing(ui, state, data, actions));
    section(ui, "Derived quantities", |ui| derived(ui, data));
    section(ui, "Speed", |ui| speed(ui, state, actions));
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
        let touch = state.touch;
        let speed = ui
            .scope(|ui| {
                if touch {
                    // A finger's target.
                    ui.spacing_mut().interact_size.y = TOUCH_TARGET_PT;
                }
                fitted_slider(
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
            })
            .inner
            .on_hover_text(format!(
                "{} ({}–{} rpm; type a value to set it exactly.)",
                p.tip, e.lo, e.hi
            ));
        super::record_rect(ui.ctx(), layout_ids::SPEED_SLIDER, speed.rect);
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
const BEARING_ROWS: [Key; 6] = [
    Key::RadialClearanceM,
    Key::LoadXN,
    Key::LoadYN,
    Key::LoadZN,
    Key::ShaftMassKg,
    Key::ShaftDampingNSPerM,
];

/// A drag value for the scenario key `key`, as its table entry describes it; one grid row.
fn param_row(ui: &mut egui::Ui, file: &mut ScenarioFile, key: Key) -> bool {
    let p = key.param();
    let Some(e) = p.editor else { return false };
    let (lo, hi) = e.range(file.geometry.ball_diameter_m);
    // An optional key left out shows the value it defaults to.
    let shown = (p.get)(file).unwrap_or(match key {
        Key::RowSpacingM => file.geometry.row_spacing_or_default_m(),
        _ => 0.0,
    });
    let mut v = shown * e.scale;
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
        // An angular-contact bearing's angle, and a pair's preload (docs/model.md §7).
        if sc.geometry.contact_angle_deg > 0.0 {
            apply |= param_row(ui, sc, Key::ContactAngleDeg);
        }
        if sc.geometry.contact_angle_deg > 0.0 || sc.geometry.arrangement.is_pair() {
            use crate::bearing::Arrangement;
            ui.label("mounting");
            let before = sc.geometry.arrangement;
            egui::ComboBox::from_id_salt("arrangement")
                .selected_text(before.as_str())
                .width(combo_w)
                .show_ui(ui, |ui| {
                    for a in [
                        Arrangement::Single,
                        Arrangement::BackToBack,
                        Arrangement::FaceToFace,
                    ] {
                        ui.selectable_value(&mut sc.geometry.arrangement, a, a.as_str());
                    }
                })
                .response
                .on_hover_text("One bearing, or two of it preloaded against each other: back to back (DB, lines of contact meeting the axis outside the rows: stiff in tilt) or face to face (DF, meeting between them: tolerant of misalignment). A single angular-contact bearing needs an axial load; a pair needs a preload.");
            ui.end_row();
            if sc.geometry.arrangement != before {
                apply = true;
                if !sc.geometry.arrangement.is_pair() {
                    // A single bearing has neither a preload nor a row spacing.
                    sc.shaft.preload_n = 0.0;
                    sc.geometry.row_spacing_m = None;
                }
            }
        }
        if sc.geometry.arrangement.is_pair() {
            apply |= param_row(ui, sc, Key::PreloadN);
            apply |= param_row(ui, sc, Key::RowSpacingM);
        }
        // The two switches of the axial model, where the bearing has one (docs/model.md §7).
        let axial_model = sc.geometry.contact_angle_deg > 0.0
            || sc.shaft.load_z_n != 0.0
            || sc.geometry.arrangement.is_pair()
            || sc.operation.speed_effects
            || sc.operation.axial_freedom;
        if axial_model {
            ui.label("axial");
            ui.horizontal(|ui| {
                apply |= ui
                    .checkbox(&mut sc.operation.axial_freedom, "free")
                    .on_hover_text(
                        "The shaft free along its axis: z is a third degree of freedom of the \
                         dynamics, so under combined load the axial motion couples with x and y \
                         (docs/model.md §7). Off: z held at its static value. Refused with a \
                         defect.",
                    )
                    .changed();
                apply |= ui
                    .checkbox(&mut sc.operation.speed_effects, "speed effects")
                    .on_hover_text(
                        "Each ball's centrifugal force and gyroscopic moment at the target \
                         speed: the inner and outer contact angles split (Jones's race \
                         control), in the static state, the angles and the life.",
                    )
                    .changed();
            });
            ui.end_row();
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
    ui.checkbox(
        &mut state.view_options.contact_lines,
        "lines of contact, load zone",
    )
    .on_hover_text(
        "Draw each loaded ball's line of contact (inner race to outer race, tilted by its \
             contact angle α, thicker with more load; seen through the rings) and the load zone \
             on the outer ring's face: where a ball carries load now, deeper orange with more.",
    );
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Every key the bearing section lists has an editor: without one its row would be left
    /// out silently.
    #[test]
    fn every_bearing_row_has_an_editor() {
        for key in BEARING_ROWS
            .into_iter()
            .chain([Key::ContactAngleDeg, Key::PreloadN])
        {
            assert!(key.param().editor.is_some(), "{key} has no editor");
        }
    }
}
