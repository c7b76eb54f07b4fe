//! The interactive app: `cargo run --release` opens it on the default preset.
//!
//! [`controller`] holds the logic (testable without a window, as the egui_kittest tests do),
//! [`changes`] decides what an edit requires, [`worker`] the analysis thread that feeds the
//! spectrum, [`surface`] the window's wgpu surface and its lifecycle, [`window`] the winit
//! shell, [`platform`] what differs between the native app and the browser (files, jobs,
//! settings, sound). The command line hands it a plain [`AppConfig`].

pub mod background;
pub mod changes;
pub mod controller;
pub mod jobs;
pub mod platform;
pub mod surface;
pub mod window;
pub mod worker;

use crate::scenario::ScenarioFile;
use crate::ui::UiState;
#[cfg(not(target_arch = "wasm32"))]
use controller::Controller;

pub use window::Script;

/// How to start the app.
#[derive(Debug, Clone, Default)]
pub struct AppConfig {
    /// A scenario named on the command line, replacing the saved one: its file and, for a
    /// preset, its name; or the message of why it could not be read (shown in the window while
    /// the default preset runs).
    pub scenario: Option<Result<(ScenarioFile, Option<String>), String>>,
    /// Start at this target speed, rpm (already checked against the editor's range).
    pub rpm: Option<f64>,
    /// A scripted run (smoke tests).
    pub script: Option<Script>,
    /// Restore and save the last session's settings.
    pub persist: bool,
    /// UI scale (pixels per point over the window's own), replacing the saved one.
    pub ui_scale: Option<f32>,
    /// Linear scale of the 3D view's internal resolution; `None`: 1 on a hardware GPU,
    /// [`crate::render::renderer::CPU_SCENE_SCALE`] on a software rasteriser.
    pub scene_scale: Option<f32>,
    /// A lesson to start with (checked by the command line).
    pub lesson: Option<String>,
}

/// The app's starting state for `config`: the saved settings (if persisting), the command
/// line's scenario and speed over them. Returns the state and an error to show.
pub fn initial_state(config: &AppConfig) -> (UiState, Option<String>) {
    let mut state = if config.persist {
        platform::load_state()
    } else {
        None
    }
    .unwrap_or_default();
    let mut error = None;
    match &config.scenario {
        Some(Ok((file, preset))) => {
            state.scenario = file.clone();
            if let Some(p) = preset {
                state.preset = p.clone();
            }
        }
        Some(Err(e)) => error = Some(e.clone()),
        None => {}
    }
    if let Some(rpm) = config.rpm {
        state.scenario.operation.shaft_speed_rpm = rpm;
    }
    if let Some(s) = config.ui_scale {
        state.ui_scale = s;
    }
    (state, error)
}

/// Runs the app until its window closes.
#[cfg(not(target_arch = "wasm32"))]
pub fn run(config: AppConfig) -> anyhow::Result<()> {
    // SIGTERM and SIGINT end the app through its event loop, which saves the settings first.
    crate::export::interrupt::set_graceful(true);
    let (state, error) = initial_state(&config);
    let mut controller = Controller::new(state, true);
    if let Some(e) = error {
        controller.set_error(e);
    }
    if let Some(l) = &config.lesson {
        controller.handle(crate::ui::UiAction::StartLesson(l.clone()));
    }
    let persist = config.persist;
    let saver: Box<dyn FnMut(&UiState)> = Box::new(move |s| {
        if persist {
            platform::save_state(s);
        }
    });
    let mut app = window::App::new(controller, config.script, saver);
    app.scene_scale = config.scene_scale;
    window::run(app)
}

/// Starts the app in the page's canvas: reads the URL's parameters, restores the settings of
/// localStorage under them, and runs the event loop (it returns at once; the browser drives
/// the frames). Called by `web/index.html`.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen]
pub fn start() -> Result<(), wasm_bindgen::JsValue> {
    std::panic::set_hook(Box::new(|info| {
        web_sys::console::error_1(&format!("ballpass panicked: {info}").into());
    }));
    let params = crate::web::link::from_location();
    let config = crate::app::AppConfig {
        scenario: params.scenario.clone(),
        rpm: params.rpm,
        script: None,
        persist: true,
        ui_scale: None,
        scene_scale: params.scene_scale,
        lesson: None,
    };
    let (mut state, error) = crate::app::initial_state(&config);
    if let Some(v) = params.view {
        state.set_view(v);
    }
    let mut controller = crate::app::controller::Controller::new(state, false);
    let mut errors: Vec<String> = params.errors.clone();
    errors.extend(error);
    if !errors.is_empty() {
        controller.set_error(errors.join("\n"));
    }
    crate::web::hook::install(params.backend.clone());
    crate::web::hook::set_present_request(params.present.clone());
    let app =
        crate::app::window::App::new(controller, None, Box::new(crate::app::platform::save_state));
    crate::app::window::run(app).map_err(|e| wasm_bindgen::JsValue::from_str(&format!("{e:#}")))
}
