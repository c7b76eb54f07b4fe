//! The Dynamics section: the live Poincaré section, the bifurcation diagram's key, range and
//! button, and its result.

use super::*;

/// The Dynamics section: the live Poincaré section of the running simulation with its class,
/// and a bifurcation diagram against the speed computed in the background (progress, cancel),
/// the current speed marked on it.
pub(super) fn dynamics(
    ui: &mut egui::Ui,
    state: &mut UiState,
    data: &PanelData,
    actions: &mut Vec<UiAction>,
) {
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
        Some(p) => job_progress(
            ui,
            p,
            "",
            "Stop the bifurcation diagram.",
            UiAction::CancelBifurcation,
            actions,
        ),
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
                let (from, to) = lab_range(state);
                actions.push(UiAction::StartBifurcation {
                    param: state.bifurcation_param,
                    from,
                    to,
                    steps: state.bifurcation_steps,
                });
            }
        }
    });
    continuation_row(ui, state, data, actions);
    let overlay = crate::ui::lab::continued_curves(data, data.bifurcation_param);
    if data.bifurcation.is_some() || !overlay.is_empty() {
        let none = Vec::new();
        let b = data.bifurcation.as_deref().unwrap_or(&none);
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
            &overlay,
        );
    }
}

/// The continuation's row: the period and "branch" (or its progress and cancel), on the
/// bifurcation diagram's key and range.
fn continuation_row(
    ui: &mut egui::Ui,
    state: &mut UiState,
    data: &PanelData,
    actions: &mut Vec<UiAction>,
) {
    ui.horizontal(|ui| match data.continuation_progress {
        Some(p) => job_progress(
            ui,
            p,
            "branch ",
            "Stop following the branch.",
            UiAction::CancelContinuation,
            actions,
        ),
        None => {
            let l = ui.label("period");
            ui.add(egui::DragValue::new(&mut state.continuation_period).range(1..=8))
                .labelled_by(l.id)
                .on_hover_text("Periods of the excitation in the period of the orbits followed (ball passes, for a healthy bearing).");
            if ui
                .button("branch")
                .on_hover_text(
                    "Periodic orbits solved for directly and followed through the same key and \
                     range (pseudo-arclength continuation), also through their folds: solid \
                     where stable, dashed where unstable (the saddle between two jumps, which no \
                     simulation settles on), F fold, PD period doubling (the period-doubled \
                     branch is followed too, orange), NS Neimark–Sacker. Drawn over the \
                     bifurcation diagram and, through the speed, the resonance curves. In the \
                     background; cancel any time.",
                )
                .clicked()
            {
                let (from, to) = lab_range(state);
                actions.push(UiAction::StartContinuation {
                    param: state.bifurcation_param,
                    from,
                    to,
                    period: state.continuation_period,
                });
            }
        }
    });
}

/// The lab's range in the key's own unit: the speed's from and to, or another key's editor
/// values over its scale.
fn lab_range(state: &UiState) -> (f64, f64) {
    match state.bifurcation_param.param().editor {
        Some(e) if state.bifurcation_param != Key::ShaftSpeedRpm => (
            state.bifurcation_from_value / e.scale,
            state.bifurcation_to_value / e.scale,
        ),
        _ => (state.bifurcation_from_rpm, state.bifurcation_to_rpm),
    }
}

/// A running job's row: its progress bar (`label` before "done/total") and cancel.
fn job_progress(
    ui: &mut egui::Ui,
    (d, t): (usize, usize),
    label: &str,
    tip: &str,
    cancel: UiAction,
    actions: &mut Vec<UiAction>,
) {
    ui.add(
        egui::ProgressBar::new(d as f32 / t.max(1) as f32)
            .desired_width((ui.available_width() - 70.0).max(60.0))
            .text(format!("{label}{d}/{t}")),
    );
    if ui.button("cancel").on_hover_text(tip).clicked() {
        actions.push(cancel);
    }
}
