//! The lesson panel: the running lesson's step — step k of n, its title and text,
//! previous / next — at the top of the left panel, or a selector to start one; and the window
//! with the diagnosis of the simulated sensor signal that a lesson step (or the user) asks for.

use egui::{Color32, RichText};

use super::super::plots;
use super::super::{PanelData, UiAction, UiState};
use crate::scenario::lesson::LESSONS;

/// The Lesson section.
pub fn lesson_section(
    ui: &mut egui::Ui,
    state: &mut UiState,
    data: &PanelData,
    actions: &mut Vec<UiAction>,
) {
    let frame = egui::Frame::group(ui.style()).fill(Color32::from_rgb(28, 36, 48));
    frame.show(ui, |ui| {
        ui.set_width(ui.available_width());
        match &data.lesson {
            Some(l) => {
                ui.label(RichText::new(format!("Lesson: {}", l.title)).strong());
                ui.label(
                    RichText::new(format!("step {} of {}: {}", l.step, l.steps, l.step_title))
                        .color(Color32::from_rgb(140, 200, 255))
                        .strong(),
                );
                ui.add(egui::Label::new(l.text.as_str()).wrap());
                ui.horizontal_wrapped(|ui| {
                    if ui
                        .add_enabled(l.step > 1, egui::Button::new("« previous"))
                        .clicked()
                    {
                        actions.push(UiAction::LessonStep(-1));
                    }
                    if ui
                        .add_enabled(l.step < l.steps, egui::Button::new("next »"))
                        .clicked()
                    {
                        actions.push(UiAction::LessonStep(1));
                    }
                    if ui.button("end lesson").clicked() {
                        actions.push(UiAction::EndLesson);
                    }
                });
            }
            None => {
                ui.horizontal_wrapped(|ui| {
                    ui.label(RichText::new("Lesson").strong());
                    egui::ComboBox::from_id_salt("lesson choice")
                        .selected_text(state.lesson_choice.clone())
                        .show_ui(ui, |ui| {
                            for (n, _) in LESSONS {
                                ui.selectable_value(&mut state.lesson_choice, n.to_string(), *n);
                            }
                        })
                        .response
                        .on_hover_text("Lessons for a first course: the ball pass frequency; resonance; finding a spall. Each step sets up the simulation it explains.");
                    if ui.button("start").clicked() {
                        actions.push(UiAction::StartLesson(state.lesson_choice.clone()));
                    }
                });
            }
        }
        ui.horizontal_wrapped(|ui| {
            let busy = data.diagnosis_busy;
            if ui
                .add_enabled(!busy, egui::Button::new("diagnose the simulation"))
                .on_hover_text("The running scenario's sensor signal (its [signal] chain: slip, housing, resonance, noise) over 5 s, diagnosed as a measured record would be: kurtogram band, envelope spectrum, fault lines, verdict. In the background.")
                .clicked()
            {
                actions.push(UiAction::DiagnoseSimulation);
                state.diagnosis_open = true;
            }
            if busy {
                ui.spinner();
            }
        });
    });
    ui.add_space(4.0);
}

/// The simulated diagnosis window.
pub fn diagnosis_window(ui: &mut egui::Ui, state: &mut UiState, data: &PanelData) {
    let Some(d) = &data.simulated_diagnosis else {
        return;
    };
    let ctx = ui.ctx().clone();
    let screen = ctx.content_rect();
    let mut open = state.diagnosis_open;
    egui::Window::new("Diagnosis of the simulated sensor signal")
        .open(&mut open)
        .default_size([
            (0.5 * screen.width()).clamp(420.0, 900.0),
            (0.5 * screen.height()).clamp(280.0, 600.0),
        ])
        .default_pos(screen.center() - egui::vec2(0.2 * screen.width(), 0.15 * screen.height()))
        .resizable(true)
        .fade_in(false)
        .show(&ctx, |ui| {
            plots::diagnosis_figure(ui, &d.diagnosis, &d.label, "m/s²");
        });
    state.diagnosis_open = open;
}
