//! The interactive app: `cargo run --release` opens it on the default preset.
//!
//! [`controller`] holds the logic (testable without a window, as the egui_kittest tests do),
//! [`worker`] the analysis thread that feeds the spectrum, [`window`] the winit/wgpu shell.

pub mod controller;
pub mod window;
pub mod worker;

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;

use crate::cli::{AppArgs, ScenarioArgs, check_range};
use crate::ui::UiState;
use controller::Controller;

/// Where the last session's settings are kept: `$XDG_CONFIG_HOME/ballpass/state.json`, else
/// `$HOME/.config/ballpass/state.json`.
pub fn state_path() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_CONFIG_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(base.join("ballpass").join("state.json"))
}

/// The saved state, if there is a readable one.
pub fn load_state() -> Option<UiState> {
    let text = std::fs::read_to_string(state_path()?).ok()?;
    serde_json::from_str(&text).ok()
}

/// Saves the state (written completely or not at all); failures are reported, not fatal.
pub fn save_state(state: &UiState) {
    let Some(path) = state_path() else { return };
    if let Some(dir) = path.parent()
        && std::fs::create_dir_all(dir).is_err()
    {
        return;
    }
    match serde_json::to_vec_pretty(state) {
        Ok(bytes) => {
            if let Err(e) = crate::export::write_atomic(&path, &bytes) {
                eprintln!("warning: settings not saved: {e}");
            }
        }
        Err(e) => eprintln!("warning: settings not saved: {e}"),
    }
}

/// `ballpass` / `ballpass app`.
pub fn run(sargs: &ScenarioArgs, a: &AppArgs) -> Result<ExitCode> {
    let explicit = sargs.preset.is_some() || sargs.scenario.is_some() || !sargs.set.is_empty();
    let mut state = if a.no_persist { None } else { load_state() }.unwrap_or_default();
    let mut startup_error = None;
    if explicit {
        // The command line names a scenario: it replaces the saved one. An invalid one is shown
        // in the window (the default preset runs), not fatal.
        match sargs.load() {
            Ok(s) => {
                state.scenario = s.file.clone();
                state.target_rpm = s.shaft_speed_rpm;
                if let Some(p) = &sargs.preset {
                    state.preset = p.clone();
                }
            }
            Err(e) => startup_error = Some(format!("{e}")),
        }
    }
    if let Some(rpm) = a.rpm {
        check_range("--rpm", rpm, 0.0, 6000.0, "rpm")?;
        state.target_rpm = rpm;
    }
    let script = match (&a.script_after_s, &a.screenshot) {
        (Some(after), Some(shot)) => {
            check_range("--script-after-s", *after, 0.0, 600.0, "s")?;
            let rpm = a.script_rpm.unwrap_or(state.target_rpm);
            check_range("--script-rpm", rpm, 0.0, 6000.0, "rpm")?;
            Some(window::Script {
                after_s: *after,
                rpm,
                then_s: 1.5,
                screenshot: shot.clone(),
            })
        }
        (None, None) => None,
        _ => {
            return Err(crate::cli::UsageError(
                "--script-after-s and --screenshot go together".into(),
            )
            .into());
        }
    };
    let mut controller = Controller::new(state, true);
    if let Some(e) = startup_error {
        controller.set_error(e);
    }
    let persist = !a.no_persist;
    let saver: Box<dyn FnMut(&UiState)> = Box::new(move |s| {
        if persist {
            save_state(s);
        }
    });
    window::run(window::App::new(controller, script, saver))?;
    Ok(ExitCode::SUCCESS)
}
