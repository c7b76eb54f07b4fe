//! Benchmarks, shared by `ballpass bench` and `cargo bench --bench core` (which also builds and
//! times the C reference in `benches/reference/rk4_step.c`): the numeric core here, headless
//! frames in [`render`], the app's UI thread in [`ui`]. They return figures; the command line
//! prints them.
//!
//! Timings are wall-clock, best of several repetitions, on whatever the machine is doing: they
//! are reported, never asserted by tests.

pub mod render;
pub mod soak;
pub mod ui;
pub mod window;

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use anyhow::Result;
use serde::Serialize;

use crate::analysis::start_at_equilibrium;
use crate::analysis::sweep::{SweepConfig, default_threads, run_sweep};
use crate::physics::BearingModel;
use crate::scenario::{DEFAULT_PRESET, Scenario};

/// Reference figures stated for this kind of machine (docs/performance.md) (steps per second on one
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

/// egui's input for the app's 1280×720-point window: what the UI benchmarks and the soak
/// run lay out.
pub(crate) fn window_input() -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(1280.0, 720.0),
        )),
        ..Default::default()
    }
}

/// Steps per second of one trajectory of `scenario` at its speed: the best of `repeats` runs of
/// `steps` steps, started from the static equilibrium.
pub fn step_rate(
    case: &str,
    scenario: &Scenario,
    steps: usize,
    repeats: usize,
) -> Result<StepRate> {
    let model = Arc::new(BearingModel::new(&scenario.assembly)?);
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
    let model = Arc::new(BearingModel::new(&s.assembly)?);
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

/// One batched-step measurement: trajectory-steps per second of a batch of `width` lanes of the
/// default preset (eight speeds, 1500–5000 rpm, healthy Hertz) on one thread.
#[derive(Debug, Clone, Serialize)]
pub struct BatchRate {
    /// Lanes per batch.
    pub width: usize,
    /// The kernel's instruction set.
    pub isa: &'static str,
    /// Trajectory-steps per second (lanes × steps / s).
    pub trajectory_steps_per_s: f64,
}

/// The batched step's throughput for each width in `widths` with the best kernel of this CPU
/// (and the baseline kernel at the widest width, to show what SIMD adds), `steps` steps per
/// lane, best of `repeats`.
pub fn batch_rates(widths: &[usize], steps: usize, repeats: usize) -> Result<Vec<BatchRate>> {
    use crate::physics::batch::{Batch, Isa};
    let s = Scenario::from_preset(DEFAULT_PRESET, &[])?;
    let model = Arc::new(BearingModel::new(&s.assembly)?);
    let mut cases: Vec<(usize, Isa, bool)> =
        widths.iter().map(|&w| (w, Isa::detect(), false)).collect();
    if let Some(&w) = widths.iter().max() {
        if Isa::detect() == Isa::Avx512 && w == 8 {
            cases.push((w, Isa::Avx512, true));
        }
        if Isa::detect() != Isa::Baseline {
            cases.push((w, Isa::Baseline, false));
        }
    }
    let mut out = Vec::new();
    for (width, isa, fast) in cases {
        let mut best = f64::INFINITY;
        for _ in 0..repeats.max(1) {
            let sims = (0..width)
                .map(|i| start_at_equilibrium(&model, 1500.0 + 500.0 * i as f64))
                .collect::<Result<Vec<_>, _>>()?;
            let mut b = Batch::with_isa(sims, width, isa)?;
            b.set_fast(fast);
            let t0 = Instant::now();
            b.run(steps, |_| true).map_err(|e| e.error)?;
            best = best.min(t0.elapsed().as_secs_f64());
            std::hint::black_box(b.lanes()[0].state());
        }
        out.push(BatchRate {
            width,
            isa: if fast { "avx512, fast √" } else { isa.name() },
            trajectory_steps_per_s: (width * steps) as f64 / best,
        });
    }
    Ok(out)
}

/// The core benchmark's figures.
#[derive(Debug, Clone, Serialize)]
pub struct CoreReport {
    /// Step rates of [`step_cases`], the reference (healthy Hertz) first.
    pub step: Vec<StepRate>,
    /// Repetitions and steps per case.
    pub repeats: usize,
    /// Steps per repetition.
    pub steps: usize,
    /// The paper sweep: seconds.
    pub sweep_s: f64,
    /// Its RK4 steps.
    pub sweep_steps: usize,
    /// Its threads.
    pub threads: usize,
    /// Its resonance speeds, rpm.
    pub resonance_rpm: crate::physics::modal::Xy,
    /// A shorter run (450 rpm sweep steps, fewer steps per case).
    pub quick: bool,
}

/// Runs the core benchmark.
pub fn core(quick: bool) -> Result<CoreReport> {
    let steps = if quick { 200_000 } else { 3_000_000 };
    let repeats = if quick { 1 } else { 5 };
    let mut rates = Vec::new();
    for (name, s) in step_cases()? {
        rates.push(step_rate(&name, &s, steps, repeats)?);
    }
    let threads = default_threads();
    let (sweep_s, sweep_steps, res) = paper_sweep(threads, if quick { 450.0 } else { 50.0 })?;
    Ok(CoreReport {
        step: rates,
        repeats,
        steps,
        sweep_s,
        sweep_steps,
        threads,
        resonance_rpm: res,
        quick,
    })
}
