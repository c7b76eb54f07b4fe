//! Speed sweeps: each speed settled from the static equilibrium and recorded, in parallel across
//! cores; the spectra form the waterfall diagram (the seed's Figs. 6 and 7) and the amplitude at
//! the BPF against speed locates the resonances.

use std::sync::Arc;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use serde::Serialize;

use super::spectrum::{SpectrumAnalyzer, Window, amplitude_at};
use super::{AnalysisError, steady_record};
use crate::physics::BearingModel;
use crate::physics::modal::Xy;

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepConfig {
    /// Shaft speeds, rpm.
    pub speeds_rpm: Vec<f64>,
    /// Settling time at each speed before recording, s (default 0.5).
    pub settle_s: f64,
    /// Recorded time at each speed, s (default 1; sets the 1/record_s Hz resolution).
    pub record_s: f64,
    /// Highest frequency kept in the waterfall, Hz (default 1000).
    pub max_freq_hz: f64,
    /// Worker threads (default: all cores).
    pub threads: usize,
}

impl SweepConfig {
    /// Speeds from `from` to `to` (inclusive, within rounding) in steps of `step` rpm.
    pub fn speeds(from_rpm: f64, to_rpm: f64, step_rpm: f64) -> Result<Vec<f64>, AnalysisError> {
        if !(from_rpm.is_finite() && to_rpm.is_finite() && step_rpm.is_finite()) {
            return Err(AnalysisError::Invalid(
                "--from, --to and --step must be finite numbers of rpm".into(),
            ));
        }
        if !(step_rpm > 0.0) {
            return Err(AnalysisError::Invalid(format!(
                "--step = {step_rpm}: must be positive (rpm)"
            )));
        }
        if !(0.0..=100_000.0).contains(&from_rpm) || !(0.0..=100_000.0).contains(&to_rpm) {
            return Err(AnalysisError::Invalid(format!(
                "--from = {from_rpm}, --to = {to_rpm}: speeds must be in [0, 100000] rpm"
            )));
        }
        if to_rpm < from_rpm {
            return Err(AnalysisError::Invalid(format!(
                "--to = {to_rpm} must be at least --from = {from_rpm}"
            )));
        }
        let n = ((to_rpm - from_rpm) / step_rpm + 1e-9).floor() as usize + 1;
        if n > 10_000 {
            return Err(AnalysisError::Invalid(format!(
                "--from/--to/--step give {n} speeds: at most 10000"
            )));
        }
        Ok((0..n).map(|i| from_rpm + step_rpm * i as f64).collect())
    }
}

/// One speed of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPoint {
    /// Shaft speed, rpm.
    pub rpm: f64,
    /// Ball pass frequency at this speed, Hz.
    pub bpf_hz: f64,
    /// Vibration amplitude at exactly the BPF, m.
    pub amplitude_at_bpf_m: Xy,
    /// Amplitude spectrum of x on the sweep's frequency grid, m.
    #[serde(skip)]
    pub spectrum_x_m: Vec<f64>,
    /// Amplitude spectrum of y, m.
    #[serde(skip)]
    pub spectrum_y_m: Vec<f64>,
}

/// A finished sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepResult {
    /// The frequency grid of every spectrum, Hz.
    #[serde(skip)]
    pub freq_hz: Vec<f64>,
    /// The speeds in order.
    pub points: Vec<SweepPoint>,
    /// Speed at which the amplitude at the BPF peaks, rpm.
    pub resonance_rpm: Xy,
    /// That peak amplitude, m.
    pub peak_amplitude_m: Xy,
}

impl SweepResult {
    /// Builds the result from points in speed order and locates the resonances.
    pub fn from_points(freq_hz: Vec<f64>, points: Vec<SweepPoint>) -> Self {
        let arg = |f: &dyn Fn(&SweepPoint) -> f64| {
            points
                .iter()
                .max_by(|a, b| f(a).total_cmp(&f(b)))
                .map(|p| (p.rpm, f(p)))
                .unwrap_or((0.0, 0.0))
        };
        let (rx, ax) = arg(&|p| p.amplitude_at_bpf_m.x);
        let (ry, ay) = arg(&|p| p.amplitude_at_bpf_m.y);
        Self {
            freq_hz,
            points,
            resonance_rpm: Xy { x: rx, y: ry },
            peak_amplitude_m: Xy { x: ax, y: ay },
        }
    }
}

/// Simulates one speed and analyses it.
pub fn sweep_point(
    model: &Arc<BearingModel>,
    rpm: f64,
    settle_s: f64,
    record_s: f64,
    max_freq_hz: f64,
    analyzer: &mut SpectrumAnalyzer,
    cancel: Option<&AtomicBool>,
) -> Result<(Vec<f64>, SweepPoint), AnalysisError> {
    let rec = steady_record(model, rpm, settle_s, record_s, cancel)?;
    let bpf = model
        .kinematics
        .frequencies(rpm, model.outer_speed_rad_s * 60.0 / std::f64::consts::TAU)
        .bpf_hz;
    let sx = analyzer.amplitude_spectrum(&rec.x_m, rec.dt_s, Window::Hann, true, Some(max_freq_hz));
    let sy = analyzer.amplitude_spectrum(&rec.y_m, rec.dt_s, Window::Hann, true, Some(max_freq_hz));
    let point = SweepPoint {
        rpm,
        bpf_hz: bpf,
        amplitude_at_bpf_m: Xy {
            x: amplitude_at(&rec.x_m, rec.dt_s, bpf, Window::Hann),
            y: amplitude_at(&rec.y_m, rec.dt_s, bpf, Window::Hann),
        },
        spectrum_x_m: sx.amplitude,
        spectrum_y_m: sy.amplitude,
    };
    Ok((sx.freq_hz, point))
}

/// A speed's frequency grid and its analysis.
type Analysed = (Vec<f64>, SweepPoint);

/// Runs a sweep on `cfg.threads` threads. `progress(done, total)` is called from the workers
/// after each speed; setting `cancel` stops every worker within about a millisecond and returns
/// [`AnalysisError::Cancelled`].
pub fn run_sweep(
    model: &Arc<BearingModel>,
    cfg: &SweepConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Result<SweepResult, AnalysisError> {
    if !(cfg.settle_s >= 0.0 && cfg.settle_s <= 1000.0) {
        return Err(AnalysisError::Invalid(format!(
            "--settle = {}: must be in [0, 1000] s",
            cfg.settle_s
        )));
    }
    if !(cfg.record_s >= 0.01 && cfg.record_s <= 1000.0) {
        return Err(AnalysisError::Invalid(format!(
            "--record = {}: must be in [0.01, 1000] s",
            cfg.record_s
        )));
    }
    let total = cfg.speeds_rpm.len();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<Analysed>>> = Mutex::new(vec![None; total]);
    let first_error: Mutex<Option<AnalysisError>> = Mutex::new(None);
    let failed = AtomicBool::new(false);
    let threads = cfg.threads.clamp(1, total.max(1));
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                let mut analyzer = SpectrumAnalyzer::new();
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= total
                        || cancel.load(Ordering::Relaxed)
                        || failed.load(Ordering::Relaxed)
                    {
                        break;
                    }
                    let r = sweep_point(
                        model,
                        cfg.speeds_rpm[i],
                        cfg.settle_s,
                        cfg.record_s,
                        cfg.max_freq_hz,
                        &mut analyzer,
                        Some(cancel),
                    );
                    match r {
                        Ok(v) => {
                            if let Ok(mut s) = slots.lock() {
                                s[i] = Some(v);
                            }
                            let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                            progress(d, total);
                        }
                        Err(e) => {
                            if let Ok(mut fe) = first_error.lock()
                                && fe.is_none()
                            {
                                *fe = Some(e);
                            }
                            failed.store(true, Ordering::Relaxed);
                            break;
                        }
                    }
                }
            });
        }
    });
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    if cancel.load(Ordering::Relaxed) {
        return Err(AnalysisError::Cancelled);
    }
    let slots = slots
        .into_inner()
        .map_err(|_| AnalysisError::Invalid("a sweep worker panicked".into()))?;
    let mut freq = Vec::new();
    let mut points = Vec::with_capacity(total);
    for s in slots.into_iter() {
        let (f, p) = s.ok_or(AnalysisError::Cancelled)?;
        if freq.is_empty() {
            freq = f;
        }
        points.push(p);
    }
    Ok(SweepResult::from_points(freq, points))
}

/// The default number of worker threads: the machine's cores.
pub fn default_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}
