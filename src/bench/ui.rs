//! The app's UI thread while a slider is dragged: time per frame and the physics work (model
//! builds, static equilibria) each frame causes, counted on every thread.

use std::time::Instant;

use anyhow::Result;
use serde::Serialize;

/// What one kind of slider drag costs on the UI thread.
#[derive(Debug, Clone, Serialize)]
pub struct DragCost {
    /// What was dragged.
    pub case: String,
    /// Frames driven.
    pub frames: usize,
    /// Mean UI-thread time per frame (handling the change, advancing the animation, assembling
    /// the panel data and laying out every panel with egui; no GPU work), ms.
    pub mean_ms: f64,
    /// The slowest frame, ms.
    pub max_ms: f64,
    /// Bearing models built per frame (all threads, the analysis worker included).
    pub model_builds_per_frame: f64,
    /// Static equilibria solved per frame (all threads).
    pub equilibria_per_frame: f64,
}

/// Drives the app's controller (threaded analysis, as in the app) through `frames` frames of a
/// speed drag and of a mass drag, timing the UI thread and counting the physics work each frame
/// causes.
pub fn ui_drag(frames: usize) -> Result<Vec<DragCost>> {
    use crate::app::controller::Controller;
    use crate::physics::counters;
    use crate::ui::{PlotCache, UiAction, UiState};
    let mut out = Vec::new();
    for case in ["speed slider", "mass"] {
        let mut c = Controller::new(UiState::default(), true);
        let ctx = egui::Context::default();
        let mut cache = PlotCache::default();
        let input = super::window_input;
        // Warm up: the first frames measure text.
        for _ in 0..3 {
            c.tick(1.0 / 60.0);
            let _ = ctx.run_ui(input(), |ui| c.ui(ui, &mut cache, None));
        }
        std::thread::sleep(std::time::Duration::from_millis(300));
        let (b0, e0) = counters::snapshot();
        let mut times = Vec::with_capacity(frames);
        for i in 0..frames {
            let t0 = Instant::now();
            if case == "mass" {
                c.state.scenario.shaft.mass_kg = 0.61458 * (1.0 + 0.002 * (i % 50) as f64);
                c.handle(UiAction::ScenarioEdited);
            } else {
                let rpm = 2000.0 + 10.0 * (i % 200) as f64;
                c.handle(UiAction::SetTargetRpm(rpm));
            }
            c.tick(1.0 / 60.0);
            let _ = ctx.run_ui(input(), |ui| c.ui(ui, &mut cache, None));
            times.push(t0.elapsed().as_secs_f64() * 1e3);
        }
        // Let the worker finish what the frames sent it.
        std::thread::sleep(std::time::Duration::from_millis(500));
        let (b1, e1) = counters::snapshot();
        let n = frames.max(1) as f64;
        out.push(DragCost {
            case: case.to_string(),
            frames,
            mean_ms: times.iter().sum::<f64>() / n,
            max_ms: times.iter().copied().fold(0.0, f64::max),
            model_builds_per_frame: (b1 - b0) as f64 / n,
            equilibria_per_frame: (e1 - e0) as f64 / n,
        });
    }
    Ok(out)
}
