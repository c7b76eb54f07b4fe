//! The waterfall's controls: the full sweep (range, step, mode), its progress and the
//! run shown.

use super::*;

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
