//! Rendering a scenario's frames offscreen: the frame the app would show at simulated time T (3D
//! view and panels), alone or as a sequence; the pixels go to a sink the caller provides (PNG
//! files, an animation encoder).

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use thiserror::Error;

use super::Headless;
use crate::analysis::AnalysisError;
use crate::analysis::sweep::{SweepConfig, default_threads, run_sweep};
use crate::physics::{BearingModel, PhysicsError};
use crate::render::renderer::Msaa;
use crate::render::{RenderError, View};
use crate::scenario::{Scenario, ScenarioFile};
use crate::sim::{LiveSettings, LiveSim, ModalSummary, Waterfall};
use crate::ui::{PanelData, UiState};
use crate::view::BallColoring;

/// What to render.
#[derive(Debug, Clone)]
pub struct RenderJob {
    /// The scenario's file form (the editors show it).
    pub file: ScenarioFile,
    /// The validated scenario (its speed is the speed rendered).
    pub scenario: Scenario,
    /// What the preset selector shows.
    pub preset_label: String,
    /// Image size, pixels.
    pub size: [u32; 2],
    /// Simulated time of the first frame, s.
    pub time_s: f64,
    /// Number of frames (1: a single frame).
    pub frames: usize,
    /// Frames per second of simulated time in a sequence.
    pub fps: f64,
    /// Camera.
    pub view: View,
    /// With the panels, or the 3D view alone.
    pub panels: bool,
    /// Ball colouring.
    pub coloring: BallColoring,
    /// Displacement magnification.
    pub magnification: f32,
    /// Fill the waterfall first with a sweep 500–5000 rpm in steps of this many rpm (0.3 s
    /// settle, 0.5 s record each); None: only the current speed.
    pub waterfall_step_rpm: Option<f64>,
    /// UI scale (pixels per point).
    pub ui_scale: f32,
    /// Multisampling of the 3D view.
    pub msaa: Msaa,
    /// Internal resolution of the 3D view with panels, a fraction of its panel (1: full).
    pub scene_scale: f32,
}

/// What a finished job reports.
#[derive(Debug, Clone)]
pub struct RenderStats {
    /// Shaft speed of the first frame, rpm.
    pub rpm: f64,
    /// The adapter, "name (backend, type)".
    pub adapter: String,
    /// MSAA samples of the 3D view.
    pub msaa_samples: u32,
    /// Time to render the first frame (pipelines included), ms.
    pub first_ms: f64,
    /// Time from the device's creation to the last frame handed to the sink, s.
    pub total_s: f64,
}

/// A failed render.
#[derive(Debug, Error)]
pub enum JobError {
    /// The simulation failed.
    #[error(transparent)]
    Physics(#[from] PhysicsError),
    /// The waterfall sweep failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// Rendering failed (or there is no adapter).
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The sink refused a frame.
    #[error(transparent)]
    Output(Box<dyn std::error::Error + Send + Sync>),
}

/// The UI state of a headless render: the scenario's defaults, the requested view, colouring
/// and magnification.
pub fn ui_state_for(
    file: &ScenarioFile,
    view: View,
    coloring: BallColoring,
    magnification: f32,
) -> UiState {
    let mut state = UiState::for_scenario(file.clone());
    state.set_view(view);
    state.view_options.coloring = coloring;
    state.view_options.magnification = magnification;
    state
}

/// A waterfall from a quick sweep 500–5000 rpm in steps of `step_rpm` (for the panel of a
/// rendered frame).
pub fn quick_waterfall(
    model: &Arc<BearingModel>,
    step_rpm: f64,
    max_freq_hz: f64,
) -> Result<Waterfall, AnalysisError> {
    let cfg = SweepConfig {
        speeds_rpm: SweepConfig::speeds(500.0, 5000.0, step_rpm)?,
        settle_s: 0.3,
        record_s: 0.5,
        max_freq_hz,
        threads: default_threads(),
    };
    let r = run_sweep(model, &cfg, &|_, _| {}, &AtomicBool::new(false))?;
    let mut w = Waterfall::default();
    w.replace(r.points);
    Ok(w)
}

/// Renders the job's frames, handing each (index, RGBA8 pixels) to `sink` in order.
pub fn render(
    job: &RenderJob,
    sink: &mut dyn FnMut(usize, Vec<u8>) -> Result<(), Box<dyn std::error::Error + Send + Sync>>,
) -> Result<RenderStats, JobError> {
    let settings = LiveSettings::default();
    let model = Arc::new(BearingModel::new(&job.scenario.assembly)?);
    let mut waterfall = match job.waterfall_step_rpm {
        Some(step) => quick_waterfall(&model, step, settings.max_freq_hz)?,
        None => Waterfall::default(),
    };
    let mut live =
        LiveSim::at_equilibrium(Arc::clone(&model), job.scenario.shaft_speed_rpm, settings)?;
    live.advance(job.time_s)?;
    if waterfall.rows.is_empty()
        && let Some(row) = live.waterfall_row()
    {
        waterfall.insert(row);
    }
    let waterfall = Arc::new(waterfall);
    let summary = ModalSummary::compute(&model)
        .ok()
        .map(|s| s.with_range(&model));
    let mut state = ui_state_for(&job.file, job.view, job.coloring, job.magnification);
    state.ui_scale = job.ui_scale;
    let rpm = live.sim().shaft_speed_rpm();
    let t_gpu = Instant::now();
    let mut hl = Headless::with_scene_scale(job.size, job.panels, job.msaa, Some(job.scene_scale))?;
    let mut first_ms = 0.0;
    for i in 0..job.frames.max(1) {
        if i > 0 {
            live.advance(1.0 / job.fps)?;
        }
        let data = PanelData::of_single(
            &mut live,
            Arc::clone(&waterfall),
            summary.as_ref(),
            &state,
            &job.scenario.name,
            &job.preset_label,
        );
        let t = Instant::now();
        let px = hl.render(&mut state, &data)?;
        if i == 0 {
            first_ms = t.elapsed().as_secs_f64() * 1e3;
        }
        sink(i, px).map_err(JobError::Output)?;
    }
    Ok(RenderStats {
        rpm,
        adapter: hl.adapter_summary(),
        msaa_samples: hl.msaa_samples(),
        first_ms,
        total_s: t_gpu.elapsed().as_secs_f64(),
    })
}
