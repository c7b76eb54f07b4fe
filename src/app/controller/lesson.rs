//! A running lesson: each step sets up its scenario, speed, view and highlights.

use super::*;

impl Controller {
    /// Sets up the running lesson's current step: its scenario, speed, view, slow motion,
    /// highlighted lines and open sections, and its diagnosis when it asks for one.
    pub(super) fn apply_lesson_step(&mut self) {
        let Some((lesson, i)) = &self.lesson else {
            return;
        };
        let step = lesson.steps[*i].clone();
        let preset = lesson.preset.clone();
        let file = match lesson.step_file(*i) {
            Ok(f) => f,
            Err(e) => {
                self.error = Some(e.to_string());
                return;
            }
        };
        self.state.scenario = file;
        self.state.preset = preset;
        self.state.defects_enabled = true;
        self.apply_edit("the lesson step");
        // The lesson file says front, iso or section (the validator's words); "iso" is the
        // view labelled "isometric".
        let view = View::ALL
            .into_iter()
            .find(|v| v.label().starts_with(step.view.as_str()))
            .unwrap_or_default();
        self.state.set_view(view);
        if let Some(m) = step.slow_motion {
            self.state.slow_motion = m;
        }
        self.state.highlights = step.highlight.clone();
        if !step.open.is_empty() {
            self.state.sections_request = Some(step.open.clone());
        }
        self.diagnosis_job = None; // dropping a job cancels it
        self.simulated_diagnosis = None;
        if step.diagnose {
            self.state.diagnosis_open = true;
            self.start_diagnosis();
        }
    }

    /// The lesson running and its step (0-based).
    pub fn lesson(&self) -> Option<(&crate::scenario::lesson::Lesson, usize)> {
        self.lesson.as_ref().map(|(l, i)| (l, *i))
    }
}
