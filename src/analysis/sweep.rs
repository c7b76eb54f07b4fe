//! Speed sweeps: each speed settled from the static equilibrium and recorded, in parallel across
//! cores; the spectra form the waterfall diagram (the seed's Figs. 6 and 7) and the amplitude at
//! the BPF against speed locates the resonances.

use std::sync::Arc;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use super::spectrum::{SpectrumAnalyzer, SpeedSpectrum, peak_at_bpf};
use super::{AnalysisError, RecordSpec, check_range, steady_record};
use crate::physics::BearingModel;
use crate::physics::modal::Xy;

/// The most speeds a sweep takes.
pub const MAX_SPEEDS: usize = 10_000;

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
        let (lo, hi) = crate::scenario::params::speed_range_rpm();
        check_range("first speed", from_rpm, lo, hi, "rpm")?;
        check_range("last speed", to_rpm, from_rpm.max(lo), hi, "rpm")?;
        if !(step_rpm > 0.0 && step_rpm.is_finite()) {
            return Err(AnalysisError::OutOfRange {
                quantity: "speed step",
                value: step_rpm,
                range: "(0, inf) rpm".into(),
            });
        }
        let n = speed_count(from_rpm, to_rpm, step_rpm);
        if n > MAX_SPEEDS {
            return Err(AnalysisError::Invalid(format!(
                "{n} speeds from {from_rpm} to {to_rpm} rpm in steps of {step_rpm} rpm: at most \
                 {MAX_SPEEDS}"
            )));
        }
        Ok((0..n).map(|i| from_rpm + step_rpm * i as f64).collect())
    }
}

/// How many speeds `from`, `from + step`, … up to `to` (within rounding) are.
pub fn speed_count(from_rpm: f64, to_rpm: f64, step_rpm: f64) -> usize {
    ((to_rpm - from_rpm) / step_rpm + 1e-9).floor().max(0.0) as usize + 1
}

/// A finished sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// The speeds in order, each with its spectra on one frequency grid.
    pub points: Vec<SpeedSpectrum>,
    /// Speed at which the amplitude at the BPF peaks, rpm.
    pub resonance_rpm: Xy,
    /// That peak amplitude, m.
    pub peak_amplitude_m: Xy,
}

impl SweepResult {
    /// Builds the result from points in speed order and locates the resonances.
    pub fn from_points(points: Vec<SpeedSpectrum>) -> Self {
        let (resonance_rpm, peak_amplitude_m) = peak_at_bpf(&points);
        Self {
            points,
            resonance_rpm,
            peak_amplitude_m,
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
) -> Result<SpeedSpectrum, AnalysisError> {
    let rec = steady_record(
        model,
        rpm,
        settle_s,
        record_s,
        RecordSpec::displacement(max_freq_hz),
        cancel,
    )?;
    let bpf = model.kinematics.frequencies(rpm, model.outer_rpm()).bpf_hz;
    Ok(SpeedSpectrum::analyse(
        analyzer,
        &rec.x_m,
        &rec.y_m,
        rec.dt_s,
        rpm,
        bpf,
        settle_s + record_s,
        max_freq_hz,
    ))
}

/// Runs a sweep on `cfg.threads` threads. `progress(done, total)` is called from the workers
/// after each speed; setting `cancel` stops every worker within about a millisecond and returns
/// [`AnalysisError::Cancelled`].
pub fn run_sweep(
    model: &Arc<BearingModel>,
    cfg: &SweepConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Result<SweepResult, AnalysisError> {
    check_range("settling time", cfg.settle_s, 0.0, 1000.0, "s")?;
    check_range("recorded time", cfg.record_s, 0.01, 1000.0, "s")?;
    let total = cfg.speeds_rpm.len();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<SpeedSpectrum>>> = Mutex::new(vec![None; total]);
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
    let points = slots
        .into_iter()
        .map(|s| s.ok_or(AnalysisError::Cancelled))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(SweepResult::from_points(points))
}

/// The default number of worker threads: the machine's cores.
pub fn default_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}
