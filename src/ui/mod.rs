//! The egui panels, shared by the window and the headless renderer.
//!
//! [`draw`] lays out one frame from plain state: [`UiState`] (what the user edits, saved between
//! sessions) and [`PanelData`] (what the simulation shows). It returns the user's
//! [`UiAction`]s; the caller (the app, or nothing in headless mode) carries them out. The 3D view
//! is an `egui_wgpu` paint callback ([`crate::render::bridge`]).

mod panels;
mod plots;

use serde::{Deserialize, Serialize};

use crate::live::{Derived, LiveSpectrum, ViewOptions, Waterfall};
use crate::physics::BallContact;
use crate::render::{Camera, SceneSnapshot, View};
use crate::scenario::ScenarioFile;

pub use plots::{PlotCache, waterfall_image};

/// Which axis a waterfall shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Axis {
    /// x (vertical, gravity).
    #[default]
    X,
    /// y (horizontal).
    Y,
}

/// Everything the user edits; saved between sessions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct UiState {
    /// The scenario being edited (applied on every change).
    pub scenario: ScenarioFile,
    /// The preset last chosen.
    pub preset: String,
    /// Target shaft speed, rpm.
    pub target_rpm: f64,
    /// Ramp rate for speed changes, rpm/s.
    pub ramp_rpm_per_s: f64,
    /// Animation speed as a fraction of real time (the physics feeding the spectrum runs at
    /// full rate regardless).
    pub slow_motion: f64,
    /// Animation paused.
    pub paused: bool,
    /// The named view last chosen.
    pub view: View,
    /// The camera.
    pub camera: Camera,
    /// Magnification and colouring.
    pub view_options: ViewOptions,
    /// Which axis the waterfall shows.
    pub waterfall_axis: Axis,
    /// Full-sweep range and step, rpm.
    pub sweep_from_rpm: f64,
    /// Upper end.
    pub sweep_to_rpm: f64,
    /// Step.
    pub sweep_step_rpm: f64,
    /// Path for Open/Save of scenarios.
    pub scenario_path: String,
    /// Path for the sweep CSV export.
    pub export_path: String,
    /// The scenario's defects are switched on (off: the same bearing, healthy).
    pub defects_enabled: bool,
    /// UI scale (pixels per point) for projectors.
    pub ui_scale: f32,
}

impl Default for UiState {
    fn default() -> Self {
        let scenario = ScenarioFile::default_preset().unwrap_or_else(|_| fallback_scenario());
        let od_mm = (scenario.geometry.outside_diameter_m * 1e3) as f32;
        Self {
            target_rpm: scenario.operation.shaft_speed_rpm,
            scenario,
            preset: crate::scenario::DEFAULT_PRESET.to_string(),
            ramp_rpm_per_s: crate::physics::dynamics::DEFAULT_RAMP_RPM_PER_S,
            slow_motion: 0.02,
            paused: false,
            view: View::Front,
            camera: Camera::for_view(View::Front, od_mm),
            view_options: ViewOptions::default(),
            waterfall_axis: Axis::X,
            sweep_from_rpm: 500.0,
            sweep_to_rpm: 5000.0,
            sweep_step_rpm: 50.0,
            scenario_path: "scenario.toml".into(),
            export_path: "waterfall.csv".into(),
            defects_enabled: true,
            ui_scale: 1.0,
        }
    }
}

/// The default preset's text parsed without validation (only if the built-in preset failed,
/// which a test rules out).
fn fallback_scenario() -> ScenarioFile {
    let text = crate::scenario::PRESETS[0].1;
    toml::from_str(text).unwrap_or_else(|_| unreachable!("the default preset parses (tested)"))
}

/// What the user asked for this frame.
#[derive(Debug, Clone, PartialEq)]
pub enum UiAction {
    /// Change the target speed.
    SetTargetRpm(f64),
    /// Change the ramp rate.
    SetRamp(f64),
    /// Validate and run this scenario.
    ApplyScenario(Box<ScenarioFile>),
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
    },
    /// Cancel the running sweep.
    CancelSweep,
    /// Forget the waterfall.
    ClearWaterfall,
    /// Write the waterfall to CSV.
    ExportWaterfall(String),
    /// Write the current frame to PNG.
    Screenshot,
    /// Read a scenario from a TOML file.
    OpenScenario(String),
    /// Write the scenario to a TOML file.
    SaveScenario(String),
}

/// What the simulation shows this frame: plain data.
#[derive(Debug, Clone, Default)]
pub struct PanelData {
    /// Scenario display name.
    pub scenario_name: String,
    /// The live spectrum.
    pub spectrum: Option<LiveSpectrum>,
    /// The same bearing without its defects, for comparison (when defects are on).
    pub healthy_spectrum: Option<LiveSpectrum>,
    /// The waterfall accumulated so far.
    pub waterfall: std::sync::Arc<Waterfall>,
    /// Recent (t, x, y), s and m.
    pub signal: Vec<[f64; 3]>,
    /// Per-ball contacts (of the animated state).
    pub contacts: Vec<BallContact>,
    /// Derived quantities.
    pub derived: Option<Derived>,
    /// The 3D view's snapshot.
    pub scene: Option<SceneSnapshot>,
    /// Simulated time of the physics feeding the spectrum, s.
    pub sim_time_s: f64,
    /// Speed now, rpm.
    pub rpm_now: f64,
    /// Full sweep progress (done, total).
    pub sweep_progress: Option<(usize, usize)>,
    /// Frames per second of the window (None headless).
    pub fps: Option<f32>,
    /// Force at the top of the colour scale, N.
    pub force_scale_n: f64,
    /// Available material names.
    pub materials: Vec<String>,
    /// Available presets.
    pub presets: Vec<String>,
    /// Whether the scenario has defects.
    pub has_defects: bool,
    /// Contact model name.
    pub contact_model: String,
    /// An error to show (invalid scenario, divergence, export failure).
    pub error: Option<String>,
    /// A status message (last export etc.).
    pub status: Option<String>,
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
    panels::right_panel(ui, state, data, cache);
    panels::bottom_panel(ui, state, data);
    panels::central_view(ui, state, data, &mut actions);
    if ui.input(|i| i.key_pressed(egui::Key::F12)) {
        actions.push(UiAction::Screenshot);
    }
    actions
}
