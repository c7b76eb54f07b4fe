//! Benchmarks of the numeric core, shared by `ballpass bench` and `cargo bench --bench core`
//! (which also builds and times the C reference in `benches/reference/rk4_step.c`).
//!
//! Timings are wall-clock, best of several repetitions, on whatever the machine is doing: they
//! are reported, never asserted by tests.

use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use anyhow::Result;
use serde::Serialize;
use serde_json::json;

use crate::analysis::start_at_equilibrium;
use crate::analysis::sweep::{SweepConfig, default_threads, run_sweep};
use crate::physics::BearingModel;
use crate::scenario::{DEFAULT_PRESET, Scenario};

/// Reference figures quoted in the issue for this kind of machine (steps per second on one
/// core): a tight scalar C step, a vectorised NumPy RK4 over all speeds, SciPy's solve_ivp.
pub mod reference {
    /// Scalar C, one core.
    pub const C_STEPS_PER_S: f64 = 7.0e6;
    /// NumPy, vectorised over speeds.
    pub const NUMPY_STEPS_PER_S: f64 = 0.3e6;
    /// SciPy solve_ivp, equivalent steps.
    pub const SCIPY_STEPS_PER_S: f64 = 0.08e6;
}

/// One step-rate measurement.
#[derive(Debug, Clone, Serialize)]
pub struct StepRate {
    /// What was measured.
    pub case: String,
    /// RK4 steps per second on one thread.
    pub steps_per_s: f64,
    /// Nanoseconds per step.
    pub ns_per_step: f64,
}

/// Steps per second of one trajectory of `scenario` at its speed: the best of `repeats` runs of
/// `steps` steps, started from the static equilibrium.
pub fn step_rate(
    case: &str,
    scenario: &Scenario,
    steps: usize,
    repeats: usize,
) -> Result<StepRate> {
    let model = Arc::new(BearingModel::new(scenario)?);
    let mut best = f64::INFINITY;
    for _ in 0..repeats.max(1) {
        let mut sim = start_at_equilibrium(&model, scenario.shaft_speed_rpm)?;
        let t0 = Instant::now();
        sim.run(steps, |_| {})?;
        let dt = t0.elapsed().as_secs_f64();
        std::hint::black_box(sim.state());
        best = best.min(dt);
    }
    let rate = steps as f64 / best;
    Ok(StepRate {
        case: case.to_string(),
        steps_per_s: rate,
        ns_per_step: 1e9 / rate,
    })
}

/// The cases compared. The first is the reference (healthy Hertz on the default preset); each
/// defect and contact-law case changes one thing. "100 N" adds P_x = 100 N, which takes the most
/// loaded balls past the Jackson–Green elastic limit (δ/δc ≈ 2.8), so the tabulated law is
/// evaluated in the step; it is compared with Hertz under the same load.
pub fn step_cases() -> Result<Vec<(String, Scenario)>> {
    let d = |set: &[&str]| {
        Scenario::from_preset(
            DEFAULT_PRESET,
            &set.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
        )
    };
    let outer = [
        "defect.0.kind=outer",
        "defect.0.width_deg=2",
        "defect.0.depth_m=20e-6",
    ];
    let inner = [
        "defect.0.kind=inner",
        "defect.0.width_deg=2",
        "defect.0.depth_m=20e-6",
    ];
    let ball = [
        "defect.0.kind=ball",
        "defect.0.width_deg=10",
        "defect.0.depth_m=20e-6",
    ];
    let jg = ["contact.model=jackson-green"];
    let ke = ["contact.model=kogut-etsion"];
    let load = ["shaft.load_x_n=100"];
    fn cat<'a>(parts: &[&[&'a str]]) -> Vec<&'a str> {
        parts.concat()
    }
    Ok(vec![
        ("healthy, Hertz".into(), d(&[])?),
        ("outer-race defect, Hertz".into(), d(&outer)?),
        ("inner-race defect, Hertz".into(), d(&inner)?),
        ("ball defect, Hertz".into(), d(&ball)?),
        ("healthy, Jackson-Green (elastic range)".into(), d(&jg)?),
        ("100 N, Hertz".into(), d(&load)?),
        ("100 N, Jackson-Green".into(), d(&cat(&[&load, &jg]))?),
        ("100 N, Kogut-Etsion".into(), d(&cat(&[&load, &ke]))?),
        (
            "100 N, Jackson-Green, outer-race defect".into(),
            d(&cat(&[&load, &jg, &outer]))?,
        ),
    ])
}

/// The paper sweep (500–5000 rpm in 50 rpm steps, 0.5 s settle + 1 s record each at
/// dt = 1e-5 s) on `threads` threads: (seconds, total RK4 steps).
pub fn paper_sweep(
    threads: usize,
    step_rpm: f64,
) -> Result<(f64, usize, crate::physics::modal::Xy)> {
    let s = Scenario::from_preset(DEFAULT_PRESET, &[])?;
    let model = Arc::new(BearingModel::new(&s)?);
    let cfg = SweepConfig {
        speeds_rpm: SweepConfig::speeds(500.0, 5000.0, step_rpm)?,
        settle_s: 0.5,
        record_s: 1.0,
        max_freq_hz: 1000.0,
        threads,
    };
    let steps = cfg.speeds_rpm.len() * crate::analysis::steps_for(cfg.settle_s, model.time_step_s)
        + cfg.speeds_rpm.len() * crate::analysis::steps_for(cfg.record_s, model.time_step_s);
    let t0 = Instant::now();
    let r = run_sweep(&model, &cfg, &|_, _| {}, &AtomicBool::new(false))?;
    Ok((t0.elapsed().as_secs_f64(), steps, r.resonance_rpm))
}

/// `ballpass bench --render`: headless frame times.
pub fn run_render(json_out: bool, quick: bool) -> Result<ExitCode> {
    use crate::render::renderer::Msaa;
    let n = if quick { 5 } else { 40 };
    let size = [1280, 720];
    let mut t = Vec::new();
    for (case, panels, msaa) in [
        ("1280x720, 3D and panels", true, Msaa::Off),
        ("1280x720, 3D and panels", true, Msaa::X4),
        ("1280x720, 3D only", false, Msaa::Off),
        ("1280x720, 3D only", false, Msaa::X4),
    ] {
        t.push(frame_timing(case, size, panels, msaa, n)?);
    }
    let latency = spectrum_latency_s()?;
    if json_out {
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({ "frames": t, "spectrum_latency_s": latency }))?
        );
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "Speed change 3050 → 2500 rpm (default ramp, {:.0} rpm/s): the live spectrum's strongest line is at \
         the new BPF {:.2} s after the change, {:.2} s after the ramp ends (simulated time, which \
         the app's analysis thread runs in real time; the app adds at most one 40 ms publishing \
         interval and one frame)",
        crate::physics::dynamics::DEFAULT_RAMP_RPM_PER_S,
        latency.0,
        latency.1
    );
    println!(
        "Headless frames of the default preset, read back to the CPU (no PNG encoding), {n} frames each:"
    );
    for f in &t {
        println!(
            "  {:<40} first {:>6.1} ms   steady {:>6.1} ms ({:.1} frames/s)",
            f.case,
            f.first_ms,
            f.steady_ms,
            1e3 / f.steady_ms
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// Time from a speed change (3050 → 2500 rpm) until the live spectrum's strongest x line is
/// within 2 Hz of the new BPF: (from the change, from the end of the ramp), s of simulated time,
/// which the app's analysis thread runs in real time.
pub fn spectrum_latency_s() -> Result<(f64, f64)> {
    use crate::live::{LiveSettings, LiveSim};
    let s = Scenario::from_preset(DEFAULT_PRESET, &[])?;
    let mut live = LiveSim::new(s, LiveSettings::default())?;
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

/// `ballpass bench`.
pub fn run(json_out: bool, quick: bool) -> Result<ExitCode> {
    let steps = if quick { 200_000 } else { 3_000_000 };
    let repeats = if quick { 1 } else { 5 };
    let mut rates = Vec::new();
    for (name, s) in step_cases()? {
        rates.push(step_rate(&name, &s, steps, repeats)?);
    }
    let threads = default_threads();
    let (sweep_s, sweep_steps, res) = paper_sweep(threads, if quick { 450.0 } else { 50.0 })?;
    let base = rates[0].steps_per_s;
    if json_out {
        let v = json!({
            "step": rates,
            "slowdown_vs_healthy_hertz": rates.iter().map(|r| base / r.steps_per_s - 1.0).collect::<Vec<_>>(),
            "ratio_to_c_reference": base / reference::C_STEPS_PER_S,
            "paper_sweep": {
                "seconds": sweep_s,
                "threads": threads,
                "rk4_steps": sweep_steps,
                "steps_per_s": sweep_steps as f64 / sweep_s,
                "resonance_rpm": res,
                "quick": quick,
            },
            "reference_steps_per_s": {
                "c_scalar_one_core": reference::C_STEPS_PER_S,
                "numpy_vectorised": reference::NUMPY_STEPS_PER_S,
                "scipy_solve_ivp": reference::SCIPY_STEPS_PER_S,
            },
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!("RK4 step, one trajectory, one thread (best of {repeats} × {steps} steps):");
    for r in &rates {
        println!(
            "  {:<40} {:>7.2} M steps/s  {:>6.1} ns/step  {:+.1} % vs healthy Hertz",
            r.case,
            r.steps_per_s / 1e6,
            r.ns_per_step,
            100.0 * (base / r.steps_per_s - 1.0)
        );
    }
    println!(
        "  reference points (issue): scalar C {:.1} M/s, NumPy {:.2} M/s, SciPy {:.2} M/s; healthy Hertz here = {:.2} × the C figure",
        reference::C_STEPS_PER_S / 1e6,
        reference::NUMPY_STEPS_PER_S / 1e6,
        reference::SCIPY_STEPS_PER_S / 1e6,
        base / reference::C_STEPS_PER_S
    );
    println!(
        "  (`cargo bench --bench core` builds the C reference step and times it in the same run)"
    );
    println!(
        "Paper sweep{}: {} RK4 steps in {sweep_s:.2} s on {threads} threads ({:.2} M steps/s); resonance x {:.0} rpm, y {:.0} rpm",
        if quick {
            " (quick: 450 rpm steps)"
        } else {
            " (500–5000 rpm, 50 rpm steps, 0.5 + 1 s)"
        },
        sweep_steps,
        sweep_steps as f64 / sweep_s / 1e6,
        res.x,
        res.y
    );
    Ok(ExitCode::SUCCESS)
}

/// One rendering measurement.
#[derive(Debug, Clone, Serialize)]
pub struct FrameTiming {
    /// What was rendered.
    pub case: String,
    /// The first frame (pipeline and shader compilation included), ms.
    pub first_ms: f64,
    /// Mean of the following frames, ms.
    pub steady_ms: f64,
}

/// Times `frames` headless frames of the default preset at `size` (physics advanced 1/30 s
/// between frames, frames read back to the CPU as `render` does, PNG encoding not included).
pub fn frame_timing(
    case: &str,
    size: [u32; 2],
    panels: bool,
    msaa: crate::render::renderer::Msaa,
    frames: usize,
) -> Result<FrameTiming> {
    use crate::headless::{Headless, ui_state_for};
    use crate::live::{BallColoring, Derived, LiveSettings, LiveSim};
    let s = Scenario::from_preset(DEFAULT_PRESET, &[])?;
    let mut live = LiveSim::new(s.clone(), LiveSettings::default())?;
    live.advance(0.6)?;
    let derived = Derived::compute(live.model(), s.shaft_speed_rpm, 0.0).ok();
    let mut state = ui_state_for(&s, crate::render::View::Front, BallColoring::Regime, 40.0);
    let waterfall = Arc::default();
    let mut hl = Headless::new(size, panels, msaa)?;
    let mut first_ms = 0.0;
    let mut total = 0.0;
    for i in 0..frames.max(2) {
        live.advance(1.0 / 30.0)?;
        let data = crate::ui::PanelData::from_live(&mut live, &state, derived.clone(), &waterfall);
        let t0 = Instant::now();
        std::hint::black_box(hl.render(&mut state, &data)?);
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        if i == 0 {
            first_ms = ms;
        } else {
            total += ms;
        }
    }
    Ok(FrameTiming {
        case: format!("{case}, MSAA {}×", hl.msaa_samples()),
        first_ms,
        steady_ms: total / (frames.max(2) - 1) as f64,
    })
}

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
        let input = || egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(1280.0, 720.0),
            )),
            ..Default::default()
        };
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
                let mut f = c.state.scenario.clone();
                f.shaft.mass_kg = 0.61458 * (1.0 + 0.002 * (i % 50) as f64);
                c.state.scenario = f.clone();
                c.handle(UiAction::ApplyScenario(Box::new(f)));
            } else {
                let rpm = 2000.0 + 10.0 * (i % 200) as f64;
                c.state.target_rpm = rpm;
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

/// `ballpass bench --ui`.
pub fn run_ui(json_out: bool, quick: bool) -> Result<ExitCode> {
    let r = ui_drag(if quick { 20 } else { 120 })?;
    if json_out {
        println!("{}", serde_json::to_string_pretty(&json!({ "drag": r }))?);
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "Dragging a slider in the app (controller with its analysis thread, egui layout, no GPU):"
    );
    for d in &r {
        println!(
            "  {:<14} {:>6.2} ms/frame (max {:>6.2})  {:.2} model builds and {:.2} equilibria per frame",
            d.case, d.mean_ms, d.max_ms, d.model_builds_per_frame, d.equilibria_per_frame
        );
    }
    Ok(ExitCode::SUCCESS)
}
