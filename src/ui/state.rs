//! What the user edits in the app, saved between sessions.

use serde::{Deserialize, Serialize};

use crate::render::{Camera, View};
use crate::scenario::ScenarioFile;
use crate::scenario::params::Key;
use crate::view::ViewOptions;

/// Which axis a waterfall shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Axis {
    /// x (vertical, gravity).
    #[default]
    X,
    /// y (horizontal).
    Y,
}

/// How a full sweep starts each speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum SweepMode {
    /// From the static equilibrium (the paper's sweep), speeds in parallel.
    #[default]
    Independent,
    /// Continued upwards, the state carried from one speed to the next.
    Up,
    /// Continued downwards.
    Down,
    /// Both continuations, on two threads: where they differ, the model has two steady states.
    Both,
}

impl SweepMode {
    /// The label in the panel.
    pub fn label(self) -> &'static str {
        match self {
            SweepMode::Independent => "each from rest",
            SweepMode::Up => "continued up",
            SweepMode::Down => "continued down",
            SweepMode::Both => "up and down",
        }
    }
}

/// What the compact layout (phones, tablets) shows beside or under the 3D view: one tap on
/// its tab bar chooses it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum CompactTab {
    /// The live spectrum.
    #[default]
    Spectrum,
    /// The waterfall and its sweep controls.
    Waterfall,
    /// The time signal.
    Signal,
    /// The shaft orbit.
    Orbit,
    /// The contact table.
    Contacts,
    /// The left panel of the desktop layout: speed details, bearing editor, derived quantities,
    /// dynamics, measured record, view.
    Bearing,
    /// Lessons: choose and start one (a running one shows above every tab).
    Lesson,
    /// The simulated sensor signal's diagnosis, and a measured record beside it.
    Diagnosis,
}

impl CompactTab {
    /// Every tab, in the bar's order.
    pub const ALL: [CompactTab; 8] = [
        CompactTab::Spectrum,
        CompactTab::Waterfall,
        CompactTab::Signal,
        CompactTab::Orbit,
        CompactTab::Contacts,
        CompactTab::Bearing,
        CompactTab::Lesson,
        CompactTab::Diagnosis,
    ];

    /// The tab's label.
    pub fn label(self) -> &'static str {
        match self {
            CompactTab::Spectrum => "Spectrum",
            CompactTab::Waterfall => "Waterfall",
            CompactTab::Signal => "Signal",
            CompactTab::Orbit => "Orbit",
            CompactTab::Contacts => "Contacts",
            CompactTab::Bearing => "Bearing",
            CompactTab::Lesson => "Lesson",
            CompactTab::Diagnosis => "Diagnosis",
        }
    }
}

/// Everything the user edits; saved between sessions. The scenario is the one home of every
/// bearing value, the target speed included (`operation.shaft_speed_rpm`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct UiState {
    /// The scenario being edited (applied on every change; shown even when validation refuses
    /// it, while the last valid one runs).
    pub scenario: ScenarioFile,
    /// The preset last chosen.
    pub preset: String,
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
    /// How the full sweep starts each speed.
    pub sweep_direction: SweepMode,
    /// Bifurcation diagram: first speed, rpm.
    pub bifurcation_from_rpm: f64,
    /// Last speed, rpm.
    pub bifurcation_to_rpm: f64,
    /// Number of speeds.
    pub bifurcation_steps: usize,
    /// The key the bifurcation diagram varies (default the speed; any key with an editor).
    pub bifurcation_param: Key,
    /// Its range when it is not the speed, in the editor's display unit (µm for a
    /// clearance); set to the editor's range when the key is picked.
    pub bifurcation_from_value: f64,
    /// The top of that range.
    pub bifurcation_to_value: f64,
    /// Path for Open/Save of scenarios.
    pub scenario_path: String,
    /// Path for the sweep CSV export.
    pub export_path: String,
    /// The scenario's defects are switched on (off: the same bearing, healthy).
    pub defects_enabled: bool,
    /// UI scale (pixels per point) for projectors.
    pub ui_scale: f32,
    /// A measured record to show beside the simulation (MAT, WAV or CSV).
    pub measured_path: String,
    /// Its channel (DE, FE, BA, a variable's name or a WAV channel number).
    pub measured_channel: String,
    /// Its sampling rate where the file does not hold it, Hz.
    pub measured_fs_hz: f64,
    /// The measured window shows envelope spectra (else amplitude spectra).
    pub measured_envelope: bool,
    /// The measured window is open.
    pub measured_open: bool,
    /// The lesson chosen in the Lesson section's selector.
    pub lesson_choice: String,
    /// The simulated diagnosis window is open.
    pub diagnosis_open: bool,
    /// Play the live vibration (not kept between sessions: a sound never starts by itself).
    #[serde(skip)]
    pub listen: bool,
    /// Its volume, 0–1.
    pub volume: f32,
    /// Spectrum lines highlighted by the lesson step (bpf, f_x, f_y, bpfo, bpfi, 2bsf, ftf).
    #[serde(skip)]
    pub highlights: Vec<String>,
    /// Left-panel sections a lesson step asks to be open (the others closed), applied by the
    /// next frame's layout.
    #[serde(skip)]
    pub sections_request: Option<Vec<String>>,
    /// The compact layout's chosen tab.
    pub compact_tab: CompactTab,
    /// Periods of the excitation (ball passes, for a healthy bearing) in the period of the orbits the lab's "branch" follows.
    pub continuation_period: usize,
    /// The screen is a touch screen (the page's `pointer: coarse`, or a touch seen): the speed
    /// slider and the compact layout's buttons are at least 44 points tall.
    #[serde(skip)]
    pub touch: bool,
    /// The lesson step the compact layout last showed (lesson title, step), so that a new step
    /// brings its highlighted panel forward once.
    #[serde(skip)]
    pub compact_lesson_step: Option<(String, usize)>,
}

impl UiState {
    /// The target shaft speed, rpm (the scenario's operating speed).
    pub fn target_rpm(&self) -> f64 {
        self.scenario.operation.shaft_speed_rpm
    }

    /// The state for a scenario file: its camera framing, defaults elsewhere.
    pub fn for_scenario(scenario: ScenarioFile) -> Self {
        let od_mm = (scenario.geometry.outside_or_default_m() * 1e3) as f32;
        Self {
            scenario,
            camera: Camera::for_view(View::Front, od_mm),
            ..Self::default()
        }
    }

    /// Chooses a named view: its camera and the section cut.
    pub fn set_view(&mut self, view: View) {
        self.view = view;
        self.camera = Camera::for_view(
            view,
            (self.scenario.geometry.outside_or_default_m() * 1e3) as f32,
        );
        self.view_options.section = view == View::Section;
    }
}

impl Default for UiState {
    fn default() -> Self {
        let scenario = ScenarioFile::default_preset().unwrap_or_else(|_| fallback_scenario());
        let od_mm = (scenario.geometry.outside_or_default_m() * 1e3) as f32;
        Self {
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
            bifurcation_from_rpm: 1500.0,
            bifurcation_to_rpm: 3500.0,
            bifurcation_steps: 41,
            bifurcation_param: Key::ShaftSpeedRpm,
            bifurcation_from_value: 0.0,
            bifurcation_to_value: 0.0,
            sweep_to_rpm: 5000.0,
            sweep_step_rpm: 50.0,
            sweep_direction: SweepMode::Independent,
            scenario_path: "scenario.toml".into(),
            export_path: "waterfall.csv".into(),
            defects_enabled: true,
            ui_scale: 1.0,
            measured_path: String::new(),
            measured_channel: "DE".into(),
            measured_fs_hz: 12_000.0,
            measured_envelope: true,
            measured_open: true,
            lesson_choice: "ball-pass".into(),
            diagnosis_open: true,
            listen: false,
            volume: 0.5,
            highlights: Vec::new(),
            sections_request: None,
            compact_tab: CompactTab::default(),
            continuation_period: 1,
            touch: false,
            compact_lesson_step: None,
        }
    }
}

/// The default preset's text parsed without validation (only if the built-in preset failed,
/// which a test rules out).
fn fallback_scenario() -> ScenarioFile {
    let text = crate::scenario::PRESETS[0].1;
    toml::from_str(text).unwrap_or_else(|_| unreachable!("the default preset parses (tested)"))
}
