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
pub use panels::SizeClass;
pub use panels::layout_ids;
pub use plots::{
    DIAGNOSIS_LABELS, MEASURED_COLOR, PlotCache, SIMULATED_COLOR, SPECTRUM_LABELS, SPECTRUM_PICK,
    WATERFALL_LABELS, comparison, comparison_header, diagnosis, diagnosis_figure, fault_color,
    waterfall_image,
};
pub use state::{Axis, CompactTab, SweepMode, UiState};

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
    /// Follow the branch of period-`period` orbits through `param` from `from` to `to` in the
    /// background (pseudo-arclength continuation, switched onto the period-doubled branches).
    StartContinuation {
        /// The key.
        param: crate::scenario::params::Key,
        /// From, in the key's unit.
        from: f64,
        /// To.
        to: f64,
        /// Periods of the excitation in the period.
        period: usize,
    },
    /// Cancel it.
    CancelContinuation,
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
    if ui.input(|i| i.any_touches()) {
        state.touch = true;
    }
    let css = ui.ctx().content_rect().size() * state.ui_scale.clamp(0.5, 3.0);
    let class = SizeClass::of(css);
    ui.ctx().data_mut(|d| {
        // What this frame draws records itself again: nothing of a layout left behind stays.
        for k in [
            layout_ids::VIEW3D,
            layout_ids::SPEED_SLIDER,
            layout_ids::TAB_BAR,
            layout_ids::TAB_PANEL,
            layout_ids::LESSON_CARD,
        ] {
            d.remove::<egui::Rect>(egui::Id::unique(k));
        }
        d.insert_temp(egui::Id::unique(layout_ids::SIZE_CLASS), class);
    });
    if class != SizeClass::Desktop {
        panels::compact::draw(ui, state, data, cache, &mut actions);
        if ui.input(|i| i.key_pressed(egui::Key::F12)) {
            actions.push(UiAction::Screenshot);
        }
        return actions;
    }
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

/// Where the last frame put things, in CSS px (logical pixels natively): what the page's
/// `window.ballpass.layout()` returns and the layout tests read.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LayoutReport {
    /// The size class the layout was chosen for.
    pub class: SizeClass,
    /// The window's size, CSS px.
    pub css_size: [f32; 2],
    /// The compact layout's tab (none in the desktop layout).
    pub tab: Option<CompactTab>,
    /// Rectangles `[x, y, w, h]`, CSS px from the window's top left: `view3d`,
    /// `speed_slider` and `spectrum` in every layout; `tab_bar`, `tab_panel` and, while a
    /// lesson runs, `lesson_card` in the compact one; `top_panel`, `left_panel`,
    /// `right_panel`, `bottom_panel` and `contacts` in the desktop one.
    pub rects: std::collections::BTreeMap<&'static str, [f32; 4]>,
}

/// The report of the frame `ctx` laid out last at UI scale `ui_scale` (points to CSS px).
pub fn layout_report(ctx: &egui::Context, state: &UiState) -> LayoutReport {
    use layout_ids as ids;
    let scale = state.ui_scale.clamp(0.5, 3.0);
    let class = ctx
        .data(|d| d.get_temp::<SizeClass>(egui::Id::unique(ids::SIZE_CLASS)))
        .unwrap_or(SizeClass::Desktop);
    let mut rects = std::collections::BTreeMap::new();
    let mut names = vec![
        ("view3d", ids::VIEW3D),
        ("speed_slider", ids::SPEED_SLIDER),
        ("spectrum", ids::SPECTRUM),
    ];
    if class == SizeClass::Desktop {
        names.extend([
            ("top_panel", ids::TOP_PANEL),
            ("left_panel", ids::LEFT_PANEL),
            ("right_panel", ids::RIGHT_PANEL),
            ("bottom_panel", ids::BOTTOM_PANEL),
            ("contacts", ids::CONTACTS),
        ]);
    } else {
        names.extend([
            ("tab_bar", ids::TAB_BAR),
            ("tab_panel", ids::TAB_PANEL),
            ("lesson_card", ids::LESSON_CARD),
        ]);
    }
    for (name, key) in names {
        if let Some(r) = ctx.data(|d| d.get_temp::<egui::Rect>(egui::Id::unique(key))) {
            rects.insert(
                name,
                [
                    r.min.x * scale,
                    r.min.y * scale,
                    r.width() * scale,
                    r.height() * scale,
                ],
            );
        }
    }
    let size = ctx.content_rect().size() * scale;
    LayoutReport {
        class,
        css_size: [size.x, size.y],
        tab: (class != SizeClass::Desktop).then_some(state.compact_tab),
        rects,
    }
}
