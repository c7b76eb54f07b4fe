//! The native side: files on this machine, a thread per background job, settings in
//! `$XDG_CONFIG_HOME/ballpass/state.json` (else `$HOME/.config/ballpass/state.json`).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use crate::analysis::AnalysisError;
use crate::analysis::jobs::RecordSource;
use crate::app::jobs::{Job, JobOutput, run_job};
use crate::export::write_atomic;
use crate::physics::BearingModel;
use crate::scenario::{Scenario, ScenarioFile};
use crate::ui::UiState;

/// Whether the inline analysis publishes at the worker's pace (the browser: no threads).
pub const PACED_ANALYSIS: bool = false;

/// The scenario file at `path` (None: it arrives later, from the browser's dialog).
pub fn open_scenario(path: &str) -> Result<Option<ScenarioFile>, String> {
    ScenarioFile::from_path(Path::new(path), &[])
        .map(Some)
        .map_err(|e| e.to_string())
}

/// The measured record the panel's `path` names (None: it arrives later, from the browser's
/// dialog).
pub fn open_record(path: &str) -> Result<Option<RecordSource>, String> {
    let path = path.trim();
    if path.is_empty() {
        return Err("measured record: type the path of a .mat, .wav or .csv file".into());
    }
    Ok(Some(RecordSource::Path(path.to_string())))
}

/// Writes `bytes` to `path` completely or not at all (the browser offers a download named after
/// its file name). Returns what happened, for the status line.
pub fn deliver(path: &Path, _mime: &str, bytes: &[u8]) -> Result<String, String> {
    write_atomic(path, bytes).map_err(|e| e.to_string())?;
    Ok(path.display().to_string())
}

/// The link `query` as the status line shows it (the browser also copies the page's address).
pub fn share_link(query: String) -> String {
    query
}

/// Starts or stops recording a clip: the browser records its canvas; natively the command
/// line writes clips.
pub fn toggle_clip() -> Result<String, String> {
    Err(
        "record clip: the browser build's button; here `ballpass render --gif FILE` or \
         `--mp4 FILE` writes a clip"
            .into(),
    )
}

/// The clip being recorded (seconds so far) and a clip that has just finished (its status
/// line, or its error): none natively.
pub fn clip_news() -> (Option<f64>, Option<Result<String, String>>) {
    (None, None)
}

/// A background job on a thread of its own.
pub struct JobRunner {
    handle: Option<std::thread::JoinHandle<Result<JobOutput, AnalysisError>>>,
}

impl JobRunner {
    /// Starts `job` on `model` of `scenario` (whose file is `_scenario_toml`, which the
    /// browser's worker needs), counting progress in `done`, stopping when `cancel` is set.
    pub fn start(
        model: &Arc<BearingModel>,
        scenario: &Scenario,
        _scenario_toml: &str,
        job: Job,
        done: Arc<AtomicUsize>,
        cancel: Arc<AtomicBool>,
    ) -> Result<Self, String> {
        let (model, scenario) = (Arc::clone(model), scenario.clone());
        let threads = crate::analysis::sweep::default_threads();
        let handle = std::thread::Builder::new()
            .name("ballpass-job".into())
            .spawn(move || {
                run_job(
                    &model,
                    &scenario,
                    &job,
                    threads,
                    &|d, _| done.store(d, Ordering::Relaxed),
                    &cancel,
                )
            })
            .map_err(|e| format!("cannot start a thread: {e}"))?;
        Ok(Self {
            handle: Some(handle),
        })
    }

    /// Stops the job at once where it can (a thread stops by its cancel flag).
    pub fn stop(&mut self) {}

    /// Whether the job has ended.
    pub fn is_finished(&self) -> bool {
        self.handle.as_ref().is_none_or(|h| h.is_finished())
    }

    /// The job's result, waiting if it has not ended.
    pub fn join(mut self, _cancelled: bool) -> Result<JobOutput, AnalysisError> {
        match self.handle.take().map(|h| h.join()) {
            Some(Ok(r)) => r,
            Some(Err(_)) | None => Err(AnalysisError::Invalid("the job's thread stopped".into())),
        }
    }
}

/// Where the settings are kept.
pub fn state_path() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_CONFIG_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(base.join("ballpass").join("state.json"))
}

/// The saved settings, if there are usable ones; a file that cannot be read or used is said
/// on stderr (the app then starts with the defaults and replaces it when it next saves).
pub fn load_state() -> Option<UiState> {
    let path = state_path()?;
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return None,
        Err(e) => {
            eprintln!(
                "warning: {}: {e}; the default settings are used",
                path.display()
            );
            return None;
        }
    };
    super::parse_state(&text, &path.display().to_string())
        .map_err(|e| eprintln!("warning: {e}"))
        .ok()
}

/// Saves the settings, completely or not at all; failures are reported on stderr, not fatal.
pub fn save_state(state: &UiState) {
    let Some(path) = state_path() else { return };
    if let Some(dir) = path.parent()
        && std::fs::create_dir_all(dir).is_err()
    {
        return;
    }
    match serde_json::to_vec_pretty(state) {
        Ok(bytes) => {
            if let Err(e) = write_atomic(&path, &bytes) {
                eprintln!("warning: settings not saved: {e}");
            }
        }
        Err(e) => eprintln!("warning: settings not saved: {e}"),
    }
}

/// The native loop paces itself (the present mode decides).
pub const BROWSER_PACES_FRAMES: bool = false;

/// Usages a surface's texture takes beyond what its capabilities report: natively the
/// capabilities are the whole truth.
pub fn surface_usages_beyond_caps(_gpu: &crate::render::Gpu) -> egui_wgpu::wgpu::TextureUsages {
    egui_wgpu::wgpu::TextureUsages::empty()
}

/// A window's frames go to its surface: there is no page canvas natively.
pub fn canvas_texture(
    _gpu: &crate::render::Gpu,
    _format: egui_wgpu::wgpu::TextureFormat,
    _width: u32,
    _height: u32,
) -> Option<egui_wgpu::wgpu::Texture> {
    None
}
