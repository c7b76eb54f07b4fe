//! The browser's side: downloads and file dialogs for files, a Web Worker per background job
//! (`web/worker.js`, a second instance of this module), the page's canvas recorded for clips,
//! the settings in localStorage.

use std::path::Path;

use egui_wgpu::wgpu;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize};

use crate::analysis::AnalysisError;
use crate::analysis::jobs::RecordSource;
use crate::app::jobs::{Job, JobOutput, JobSpec, run_job};
use crate::physics::BearingModel;
use crate::scenario::{Scenario, ScenarioFile};
use crate::ui::UiState;
use crate::web::{files, record};

/// Whether the inline analysis publishes at the worker's pace (the browser: no threads).
pub const PACED_ANALYSIS: bool = true;

/// Opens the file dialog; the file arrives later ([`crate::app::controller::Controller::open_text`]).
pub fn open_scenario(_path: &str) -> Result<Option<ScenarioFile>, String> {
    files::open_dialog(".toml,text/plain", files::Purpose::Scenario).map(|()| None)
}

/// Opens the file dialog; the record arrives later
/// ([`crate::app::controller::Controller::open_measured_bytes`]).
pub fn open_record(_path: &str) -> Result<Option<RecordSource>, String> {
    files::open_dialog(".mat,.wav,.csv,.txt", files::Purpose::Record).map(|()| None)
}

/// Offers `bytes` as a download named after `path`'s file name.
pub fn deliver(path: &Path, mime: &str, bytes: &[u8]) -> Result<String, String> {
    let name = path
        .file_name()
        .map_or("ballpass.txt".into(), |n| n.to_string_lossy().to_string());
    files::download(&name, mime, bytes)?;
    Ok(format!("{name} (download)"))
}

/// Copies the page's address with `query` to the clipboard; what the status line shows.
pub fn share_link(query: String) -> String {
    crate::web::link::copy_link(&query)
}

/// Starts or stops recording the page's canvas.
pub fn toggle_clip() -> Result<String, String> {
    if record::recording_s().is_some() {
        record::stop().map(|()| "record clip: finishing the clip…".to_string())
    } else {
        record::start().map(|mime| {
            format!(
                "recording a clip ({mime}, at most {} s): press stop to download it",
                record::MAX_CLIP_S
            )
        })
    }
}

/// The clip being recorded (seconds so far) and a clip that has just finished (its status
/// line, or its error).
pub fn clip_news() -> (Option<f64>, Option<Result<String, String>>) {
    let news = record::take_new_clip().map(|r| {
        r.map(|c| {
            format!(
                "clip: {} ({:.1} s, {:.1} MB, {}), downloaded",
                c.name,
                c.seconds,
                c.bytes / 1e6,
                c.mime
            )
        })
    });
    (record::recording_s(), news)
}

/// A background job in a Web Worker.
pub struct JobRunner {
    web: Option<crate::web::jobs::WorkerJob>,
}

impl JobRunner {
    /// Sends `job` with the scenario's TOML to a new worker, which builds the same model;
    /// progress arrives in `done`.
    pub fn start(
        _model: &Arc<BearingModel>,
        _scenario: &Scenario,
        scenario_toml: &str,
        job: Job,
        done: Arc<AtomicUsize>,
        _cancel: Arc<AtomicBool>,
    ) -> Result<Self, String> {
        let spec = JobSpec {
            scenario_toml: scenario_toml.to_string(),
            job,
        };
        let text = serde_json::to_string(&spec).map_err(|e| format!("cannot send the job: {e}"))?;
        Ok(Self {
            web: Some(crate::web::jobs::WorkerJob::start(&text, done)?),
        })
    }

    /// Terminates the worker.
    pub fn stop(&mut self) {
        if let Some(w) = &mut self.web {
            w.terminate();
        }
    }

    /// Whether the worker has posted its end.
    pub fn is_finished(&self) -> bool {
        self.web.as_ref().is_none_or(|w| w.is_finished())
    }

    /// The job's result (`cancelled`: it was stopped, whatever the worker posted).
    pub fn join(mut self, cancelled: bool) -> Result<JobOutput, AnalysisError> {
        match self.web.take() {
            Some(_) if cancelled => Err(AnalysisError::Cancelled),
            Some(w) => w.take().map_err(AnalysisError::Invalid).and_then(|t| {
                serde_json::from_str(&t).map_err(|e| {
                    AnalysisError::Invalid(format!("the job's result cannot be read: {e}"))
                })
            }),
            None => Err(AnalysisError::Invalid("the job's worker stopped".into())),
        }
    }
}

thread_local! {
    static PROGRESS: std::cell::RefCell<Option<js_sys::Function>> =
        const { std::cell::RefCell::new(None) };
}

/// The Web Worker's side (`web/worker.js`): runs the [`JobSpec`] of `spec_json` and returns
/// its [`JobOutput`] as JSON; `progress(done, total)` is called as it goes.
#[wasm_bindgen::prelude::wasm_bindgen]
pub fn worker_run(
    spec_json: &str,
    progress: js_sys::Function,
) -> Result<String, wasm_bindgen::JsValue> {
    let err = |e: String| wasm_bindgen::JsValue::from_str(&e);
    let spec: JobSpec =
        serde_json::from_str(spec_json).map_err(|e| err(format!("the job cannot be read: {e}")))?;
    let file = ScenarioFile::from_toml_str(&spec.scenario_toml, "the job", &[])
        .map_err(|e| err(e.to_string()))?;
    let checked = Scenario::check(&file, "the job").map_err(|e| err(e.to_string()))?;
    let model = Arc::new(checked.model);
    let scenario = checked.scenario;
    PROGRESS.with(|p| *p.borrow_mut() = Some(progress));
    let report = |d: usize, t: usize| {
        PROGRESS.with(|p| {
            if let Some(f) = &*p.borrow() {
                let _ = f.call2(
                    &wasm_bindgen::JsValue::NULL,
                    &(d as f64).into(),
                    &(t as f64).into(),
                );
            }
        })
    };
    let out = run_job(
        &model,
        &scenario,
        &spec.job,
        1,
        &report,
        &AtomicBool::new(false),
    )
    .map_err(|e| err(e.to_string()))?;
    serde_json::to_string(&out).map_err(|e| err(format!("the result cannot be sent: {e}")))
}

fn storage() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok()?
}

/// The saved settings, if there are usable ones; saved ones that cannot be used are said on
/// the console (the page then starts with the defaults and replaces them when it next saves).
pub fn load_state() -> Option<UiState> {
    let text = storage()?.get_item(super::STORAGE_KEY).ok()??;
    super::parse_state(&text, &format!("localStorage[{:?}]", super::STORAGE_KEY))
        .map_err(|e| web_sys::console::warn_1(&format!("ballpass: {e}").into()))
        .ok()
}

/// Saves the settings; failures (storage full or disabled) are reported on the console.
pub fn save_state(state: &UiState) {
    let Some(s) = storage() else { return };
    match serde_json::to_string(state) {
        Ok(text) => {
            if s.set_item(super::STORAGE_KEY, &text).is_err() {
                web_sys::console::warn_1(&"ballpass: settings not saved (localStorage)".into());
            }
        }
        Err(e) => web_sys::console::warn_1(&format!("ballpass: settings not saved: {e}").into()),
    }
}

/// The browser paces the canvas itself: the surface asks for vsync there.
pub const BROWSER_PACES_FRAMES: bool = true;

/// Usages a surface's texture takes beyond what its capabilities report: on WebGPU, COPY_DST.
/// A WebGPU canvas texture takes any usage its format allows (the spec's
/// `GPUCanvasConfiguration.usage`), but wgpu reports RENDER_ATTACHMENT alone for it; without
/// COPY_DST the kept panels cannot be copied into the frame and every panel is drawn every
/// frame (measured: 11.2 frames/s against WebGL2's 16.8 on SwiftShader, the panel cache off).
pub fn surface_usages_beyond_caps(gpu: &crate::render::Gpu) -> wgpu::TextureUsages {
    if gpu.adapter.get_info().backend == wgpu::Backend::BrowserWebGpu {
        wgpu::TextureUsages::COPY_DST
    } else {
        wgpu::TextureUsages::empty()
    }
}

/// The page's canvas as the frame's target, unless the page asked for the copy path
/// (`present=copy`) or the backend is not WebGL; see [`canvas_texture_of`].
pub fn canvas_texture(
    gpu: &crate::render::Gpu,
    format: egui_wgpu::wgpu::TextureFormat,
    width: u32,
    height: u32,
) -> Option<egui_wgpu::wgpu::Texture> {
    if crate::web::hook::present_request().as_deref() == Some("copy") {
        return None;
    }
    canvas_texture_of(gpu, format, width, height)
}

/// WebGL's default framebuffer (the canvas's drawing buffer) as a `width`×`height` wgpu texture
/// of `format`, or None off the GL backend. wgpu's GL backend on the web otherwise draws into a
/// texture of its own and copies it into the canvas with a flipping `glBlitFramebuffer` at
/// `present`: about 12 ms a 1280×720 frame on SwiftShader, measured (README, browser section).
/// The default framebuffer's rows count from the bottom, so what draws into it flips its
/// output (`FrameRenderer::set_flip_y`).
pub fn canvas_texture_of(
    gpu: &crate::render::Gpu,
    format: wgpu::TextureFormat,
    width: u32,
    height: u32,
) -> Option<wgpu::Texture> {
    if gpu.adapter.get_info().backend != wgpu::Backend::Gl {
        return None;
    }
    let hal = wgpu::hal::gles::Texture::default_framebuffer(format);
    let desc = wgpu::TextureDescriptor {
        label: Some("ballpass canvas (WebGL default framebuffer)"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    };
    // SAFETY: the default framebuffer of the context the device was created on (the surface's
    // canvas), alive as long as the canvas; described with the canvas's size and the surface's
    // format, used only as a render attachment, its contents undefined at first (UNINITIALIZED).
    Some(unsafe {
        gpu.device.create_texture_from_hal::<wgpu::hal::api::Gles>(
            hal,
            &desc,
            wgpu::TextureUses::UNINITIALIZED,
        )
    })
}
