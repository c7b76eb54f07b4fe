//! Headless frame times and the live spectrum's latency after a speed change.

use std::sync::Arc;
use std::time::Instant;

use anyhow::Result;
use serde::Serialize;

use crate::frame::Headless;
use crate::frame::job::ui_state_for;
use crate::physics::BearingModel;
use crate::render::renderer::Msaa;
use crate::scenario::{DEFAULT_PRESET, Scenario, ScenarioFile};
use crate::sim::{LiveSettings, LiveSim, ModalSummary};
use crate::ui::{PanelData, UiState};
use crate::view::BallColoring;

/// One rendering measurement.
#[derive(Debug, Clone, Serialize)]
pub struct FrameTiming {
    /// What was rendered.
    pub case: String,
    /// The first frame (pipeline and shader compilation included), ms.
    pub first_ms: f64,
    /// Mean of the following frames, ms.
    pub steady_ms: f64,
    /// Mean CPU stage times of the following frames (with panels), ms.
    pub stages: crate::frame::FrameStages,
    /// Mean wait for the GPU (lavapipe rasterising) and the read back, ms.
    pub gpu_ms: f64,
    /// Regions of the panels drawn again per frame (of 6: top, left, right, contact table,
    /// bottom, spectrum; `frame::cache`), after the first frame.
    pub panel_redraws_per_frame: f64,
}

/// Times `frames` headless frames of the default preset at `size` (physics advanced 1/60 s
/// between frames and the analysis published every 40 ms as in the app, frames read back to the
/// CPU as `render` does, PNG encoding not included),
/// the 3D view with panels at `scene_scale` of its resolution (`None`: the app's default).
pub fn frame_timing(
    case: &str,
    size: [u32; 2],
    panels: bool,
    msaa: Msaa,
    scene_scale: Option<f32>,
    frames: usize,
) -> Result<FrameTiming> {
    let file = ScenarioFile::default_preset()?;
    let s = Scenario::from_file(file.clone(), "the default preset")?;
    let model = Arc::new(BearingModel::new(&s.assembly)?);
    let mut live = LiveSim::at_equilibrium(
        Arc::clone(&model),
        s.shaft_speed_rpm,
        LiveSettings::default(),
    )?;
    live.advance(0.6)?;
    let summary = ModalSummary::compute(&model)
        .ok()
        .map(|m| m.with_range(&model));
    let mut state = ui_state_for(
        &file,
        crate::render::View::Front,
        BallColoring::Regime,
        40.0,
    );
    let waterfall: Arc<crate::sim::Waterfall> = Arc::default();
    let mut hl = Headless::with_scene_scale(size, panels, msaa, scene_scale)?;
    let panels_of = |live: &mut LiveSim, state: &UiState| {
        PanelData::of_single(
            live,
            Arc::clone(&waterfall),
            summary.as_ref(),
            state,
            &s.name,
            DEFAULT_PRESET,
        )
    };
    let mut data = panels_of(&mut live, &state);
    let mut first_ms = 0.0;
    let mut total = 0.0;
    let mut stages = crate::frame::FrameStages::default();
    let mut gpu_ms = 0.0;
    let mut redraws_before = 0;
    // As in the app at 60 frames/s: the animation advances every frame (3D view, contact
    // table), the analysis publishes every 40 ms (spectrum, signal, time).
    let mut published_at = live.sim().time_s();
    for i in 0..frames.max(2) {
        live.advance(1.0 / 60.0)?;
        let fresh = panels_of(&mut live, &state);
        if live.sim().time_s() - published_at >= crate::app::worker::PUBLISH.as_secs_f64() - 1e-9 {
            published_at = live.sim().time_s();
            data = fresh;
        } else {
            data.scene = fresh.scene;
            data.contacts = fresh.contacts;
            data.rpm_now = fresh.rpm_now;
        }
        let t0 = Instant::now();
        std::hint::black_box(hl.render(&mut state, &data)?);
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        if i == 0 {
            first_ms = ms;
        } else {
            total += ms;
            stages.layout_ms += hl.stages.layout_ms;
            stages.tessellate_ms += hl.stages.tessellate_ms;
            stages.encode_ms += hl.stages.encode_ms;
            gpu_ms += hl.gpu_ms;
        }
        if i == 0 {
            redraws_before = hl.panel_redraws().0;
        }
    }
    let redraws = hl.panel_redraws().0 - redraws_before;
    let n = (frames.max(2) - 1) as f64;
    let case = if panels && scene_scale.is_none() {
        format!(
            "{case}, MSAA {}×, 3D at {}",
            hl.msaa_samples(),
            hl.scene_scale()
        )
    } else {
        format!("{case}, MSAA {}×", hl.msaa_samples())
    };
    Ok(FrameTiming {
        case,
        first_ms,
        steady_ms: total / n,
        stages: crate::frame::FrameStages {
            layout_ms: stages.layout_ms / n,
            tessellate_ms: stages.tessellate_ms / n,
            encode_ms: stages.encode_ms / n,
            ..hl.stages
        },
        gpu_ms: gpu_ms / n,
        panel_redraws_per_frame: redraws as f64 / n,
    })
}

/// The headless cases of `ballpass bench --render` at 1280×720, `frames` frames each: the app's
/// frame (panels, MSAA and the 3D view's resolution as the app picks them for this adapter),
/// the same with the 3D view at full resolution and with 4× MSAA, and the 3D view alone.
pub fn frames(frames: usize) -> Result<Vec<FrameTiming>> {
    let size = [1280, 720];
    let mut t = Vec::new();
    for (case, panels, msaa, scale) in [
        (
            "1280x720, 3D and panels, app default",
            true,
            Msaa::Auto,
            None,
        ),
        (
            "1280x720, 3D and panels, 3D full res.",
            true,
            Msaa::Off,
            Some(1.0),
        ),
        (
            "1280x720, 3D and panels, 3D full res.",
            true,
            Msaa::X4,
            Some(1.0),
        ),
        ("1280x720, 3D only", false, Msaa::Off, Some(1.0)),
        ("1280x720, 3D only", false, Msaa::X4, Some(1.0)),
    ] {
        t.push(frame_timing(case, size, panels, msaa, scale, frames)?);
    }
    Ok(t)
}

/// Time from a speed change (3050 → 2500 rpm) until the live spectrum's strongest x line is
/// within 2 Hz of the new BPF: (from the change, from the end of the ramp), s of simulated time,
/// which the app's analysis thread runs in real time.
pub fn spectrum_latency_s() -> Result<(f64, f64)> {
    let s = Scenario::from_preset(DEFAULT_PRESET, &[])?;
    let model = Arc::new(BearingModel::new(&s.assembly)?);
    let mut live = LiveSim::at_equilibrium(model, s.shaft_speed_rpm, LiveSettings::default())?;
    live.advance(1.0)?;
    live.set_target_rpm(2500.0);
    let t0 = live.sim().time_s();
    let bpf = live.model().kinematics.frequencies(2500.0, 0.0).bpf_hz;
    let mut ramp_end = None;
    for _ in 0..300 {
        live.advance(0.01)?;
        let t = live.sim().time_s();
        if ramp_end.is_none() && (live.sim().shaft_speed_rpm() - 2500.0).abs() < 0.5 {
            ramp_end = Some(t);
        }
        if let Some(te) = ramp_end
            && live
                .spectrum()
                .strongest_x_hz()
                .is_some_and(|f| (f - bpf).abs() <= 2.0)
        {
            return Ok((t - t0, t - te));
        }
    }
    anyhow::bail!("the spectrum did not follow the speed change within 3 s")
}
