//! The egui panels, shared by the window and the headless renderer.
//!
//! [`draw`] lays out one frame from plain state: [`UiState`] (what the user edits, saved between
//! sessions) and [`PanelData`] (what the simulation shows). It returns the user's
//! [`UiAction`]s; the caller (the app, or nothing in headless mode) carries them out. The 3D view
//! is an `egui_wgpu` paint callback ([`crate::render::bridge`]).

mod data;
pub mod lab;
pub mod labels;
pub mod link;
mod panels;
mod plots;
mod state;

pub use data::{LessonView, PanelData, SimulatedDiagnosis};
pub use panels::layout_ids;
pub use plots::{
    DIAGNOSIS_LABELS, MEASURED_COLOR, PlotCache, SIMULATED_COLOR, SPECTRUM_LABELS,
    WATERFALL_LABELS, comparison, comparison_header, diagnosis, diagnosis_figure, fault_color,
    waterfall_image,
};
pub use state::{Axis, SweepMode, UiState};

/// What the user asked for this frame.
#[derive(Debug, Clone, PartialEq)]
pub enum UiAction {
    /// Change the target speed (also written into the edited scenario).
    SetTargetRpm(f64),
    /// Change the ramp rate.
    SetRamp(f64),
    /// The edited scenario ([`UiState::scenario`]) changed: validate and run it.
    ScenarioEdited,
    /// Load a preset by name.
    LoadPreset(String),
    /// Restart from the static equilibrium.
    Reset,
    /// Advance the animation by one frame's worth while paused.
    Step,
    /// Compute the whole waterfall in the background.
    StartSweep {
        /// From, rpm.
        from_rpm: f64,
        /// To, rpm.
        to_rpm: f64,
        /// Step, rpm.
        step_rpm: f64,
        /// From rest at each speed, or continued up, down or both ways.
        mode: SweepMode,
    },
    /// Cancel the running sweep.
    CancelSweep,
    /// Show run `n` of the last full sweep (0: the first; up and down sweeps have two) in the
    /// waterfall.
    ShowSweepRun(usize),
    /// Compute a bifurcation diagram in the background (up and down) against a numeric
    /// scenario key (`operation.shaft_speed_rpm`: the speed).
    StartBifurcation {
        /// The key.
        param: crate::scenario::params::Key,
        /// From, in the key's unit (rpm for the speed, m for a clearance, …).
        from: f64,
        /// To, in the key's unit.
        to: f64,
        /// Number of values.
        steps: usize,
    },
    /// Cancel it.
    CancelBifurcation,
    /// Forget the waterfall.
    ClearWaterfall,
    /// Write the waterfall to CSV.
    ExportWaterfall(String),
    /// Write the current frame to PNG.
    Screenshot,
    /// Write the running state as a link (`?preset=…&rpm=…`): in the browser to the clipboard
    /// and the address bar, natively to the status line.
    CopyLink,
    /// Start or stop recording the page's canvas as a video clip (the browser build).
    RecordClip,
    /// Read a scenario from a TOML file.
    OpenScenario(String),
    /// Write the running scenario to a TOML file.
    SaveScenario(String),
    /// Read the measured record of [`UiState::measured_path`] and compare it with the running
    /// scenario at the record's speed (in the background).
    OpenMeasured,
    /// Forget the measured record.
    CloseMeasured,
    /// Start a lesson (a shipped name or a file).
    StartLesson(String),
    /// Go to the lesson's next (+1) or previous (−1) step.
    LessonStep(i32),
    /// End the lesson.
    EndLesson,
    /// Diagnose the running scenario's simulated sensor signal (in the background).
    DiagnoseSimulation,
    /// Forget the simulated diagnosis.
    CloseDiagnosis,
}

/// Draws one frame of the whole UI into `ui` (the root). Returns the user's actions.
pub fn draw(
    ui: &mut egui::Ui,
    state: &mut UiState,
    data: &PanelData,
    cache: &mut PlotCache,
) -> Vec<UiAction> {
    let mut actions = Vec::new();
    panels::top_bar(ui, state, data);
    panels::left_panel(ui, state, data, &mut actions);
    panels::right_panel(ui, state, data, cache, &mut actions);
    panels::bottom_panel(ui, state, data);
    panels::central_view(ui, state, data);
    panels::measured_window(ui, state, data, &mut actions);
    panels::diagnosis_window(ui, state, data);
    if ui.input(|i| i.key_pressed(egui::Key::F12)) {
        actions.push(UiAction::Screenshot);
    }
    actions
}
