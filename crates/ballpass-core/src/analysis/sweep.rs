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
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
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
    Ok(analyse_record(
        model,
        &rec,
        rpm,
        settle_s + record_s,
        max_freq_hz,
        analyzer,
    ))
}

/// The spectra of one speed's record (`time_s` into the run), its BPF marked.
fn analyse_record(
    model: &BearingModel,
    rec: &super::Record,
    rpm: f64,
    time_s: f64,
    max_freq_hz: f64,
    analyzer: &mut SpectrumAnalyzer,
) -> SpeedSpectrum {
    let bpf = model.kinematics.frequencies(rpm, model.outer_rpm()).bpf_hz;
    SpeedSpectrum::analyse(
        analyzer,
        &rec.x_m,
        &rec.y_m,
        rec.dt_s,
        rpm,
        bpf,
        time_s,
        max_freq_hz,
    )
}

/// Simulates several speeds together on the batched integrator (at most
/// [`crate::physics::batch::MAX_LANES`]) and analyses each: the spectra [`sweep_point`] gives
/// at each speed (to the bit without AVX-512; see [`super::record_lanes`]).
pub fn sweep_lanes(
    model: &Arc<BearingModel>,
    rpms: &[f64],
    settle_s: f64,
    record_s: f64,
    max_freq_hz: f64,
    analyzer: &mut SpectrumAnalyzer,
    cancel: Option<&AtomicBool>,
) -> Result<Vec<SpeedSpectrum>, AnalysisError> {
    let sims = rpms
        .iter()
        .map(|&rpm| super::start_at_equilibrium(model, rpm))
        .collect::<Result<Vec<_>, _>>()?;
    let (recs, _) = super::record_lanes(
        sims,
        settle_s,
        record_s,
        RecordSpec::displacement(max_freq_hz),
        cancel,
    )?;
    Ok(recs
        .iter()
        .zip(rpms)
        .map(|(rec, &rpm)| {
            analyse_record(model, rec, rpm, settle_s + record_s, max_freq_hz, analyzer)
        })
        .collect())
}

/// Runs a sweep on `cfg.threads` threads, each taking batches of up to eight speeds for the
/// batched integrator (fewer when there are few speeds per thread, so that both stay busy).
/// `progress(done, total)` is called from the workers after each batch; setting `cancel` stops
/// every worker within about a millisecond and returns [`AnalysisError::Cancelled`].
pub fn run_sweep(
    model: &Arc<BearingModel>,
    cfg: &SweepConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Result<SweepResult, AnalysisError> {
    check_range("settling time", cfg.settle_s, 0.0, 1000.0, "s")?;
    check_range("recorded time", cfg.record_s, 0.01, 1000.0, "s")?;
    let total = cfg.speeds_rpm.len();
    let threads = cfg.threads.clamp(1, total.max(1));
    let chunk = total
        .div_ceil(threads)
        .clamp(1, crate::physics::batch::MAX_LANES);
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<SpeedSpectrum>>> = Mutex::new(vec![None; total]);
    let first_error: Mutex<Option<AnalysisError>> = Mutex::new(None);
    let failed = AtomicBool::new(false);
    super::on_workers(threads, || {
        let mut analyzer = SpectrumAnalyzer::new();
        loop {
            let i = next.fetch_add(chunk, Ordering::Relaxed);
            if i >= total || cancel.load(Ordering::Relaxed) || failed.load(Ordering::Relaxed) {
                break;
            }
            let end = (i + chunk).min(total);
            let r = sweep_lanes(
                model,
                &cfg.speeds_rpm[i..end],
                cfg.settle_s,
                cfg.record_s,
                cfg.max_freq_hz,
                &mut analyzer,
                Some(cancel),
            );
            match r {
                Ok(v) => {
                    let k = v.len();
                    if let Ok(mut s) = slots.lock() {
                        for (j, p) in v.into_iter().enumerate() {
                            s[i + j] = Some(p);
                        }
                    }
                    let d = done.fetch_add(k, Ordering::Relaxed) + k;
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

/// Which way a continuation sweep goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// From the lowest speed to the highest.
    Up,
    /// From the highest speed to the lowest.
    Down,
}

impl Direction {
    /// "up" or "down".
    pub fn name(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }
}

/// A continuation sweep: one trajectory through all the speeds in `direction`, each speed
/// starting from where the previous one ended (the speed set at once: the balls keep their
/// places, only their speed changes) instead of from the static equilibrium, so that where the
/// model has two coexisting steady states (a jump, a hysteresis band) the sweep stays on the
/// branch it is on and the up and down sweeps differ there. The first speed starts at the
/// static equilibrium. Points are returned in ascending speed order whatever the direction.
pub fn run_continuation(
    model: &Arc<BearingModel>,
    cfg: &SweepConfig,
    direction: Direction,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Result<SweepResult, AnalysisError> {
    check_range("settling time", cfg.settle_s, 0.0, 1000.0, "s")?;
    check_range("recorded time", cfg.record_s, 0.01, 1000.0, "s")?;
    let mut order: Vec<f64> = cfg.speeds_rpm.clone();
    if direction == Direction::Down {
        order.reverse();
    }
    let total = order.len();
    let Some(&first) = order.first() else {
        return Ok(SweepResult::from_points(Vec::new()));
    };
    let mut sim = super::start_at_equilibrium(model, first)?;
    let mut analyzer = SpectrumAnalyzer::new();
    let mut points = Vec::with_capacity(total);
    for (i, &rpm) in order.iter().enumerate() {
        sim.set_shaft_speed_rpm(rpm);
        let (recs, mut sims) = super::record_lanes(
            vec![sim],
            cfg.settle_s,
            cfg.record_s,
            RecordSpec::displacement(cfg.max_freq_hz),
            Some(cancel),
        )?;
        sim = sims
            .pop()
            .ok_or_else(|| AnalysisError::Invalid("a continuation lost its trajectory".into()))?;
        points.push(analyse_record(
            model,
            &recs[0],
            rpm,
            cfg.settle_s + cfg.record_s,
            cfg.max_freq_hz,
            &mut analyzer,
        ));
        progress(i + 1, total);
    }
    if direction == Direction::Down {
        points.reverse();
    }
    Ok(SweepResult::from_points(points))
}

/// Continuation sweeps in both directions, up and down, on two threads (when `cfg.threads`
/// allows): (up, down).
pub fn run_both_directions(
    model: &Arc<BearingModel>,
    cfg: &SweepConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
    cancel: &AtomicBool,
) -> Result<(SweepResult, SweepResult), AnalysisError> {
    let total = 2 * cfg.speeds_rpm.len();
    let done = [AtomicUsize::new(0), AtomicUsize::new(0)];
    let report = |k: usize, d: usize| {
        done[k].store(d, Ordering::Relaxed);
        progress(
            done[0].load(Ordering::Relaxed) + done[1].load(Ordering::Relaxed),
            total,
        );
    };
    if cfg.threads < 2 || cfg!(target_arch = "wasm32") {
        let up = run_continuation(model, cfg, Direction::Up, &|d, _| report(0, d), cancel)?;
        let down = run_continuation(model, cfg, Direction::Down, &|d, _| report(1, d), cancel)?;
        return Ok((up, down));
    }
    let (up, down) = std::thread::scope(|scope| {
        let h = scope
            .spawn(|| run_continuation(model, cfg, Direction::Down, &|d, _| report(1, d), cancel));
        let up = run_continuation(model, cfg, Direction::Up, &|d, _| report(0, d), cancel);
        let down = h
            .join()
            .unwrap_or_else(|_| Err(AnalysisError::Invalid("a sweep worker panicked".into())));
        (up, down)
    });
    Ok((up?, down?))
}

/// The default number of worker threads: the machine's cores.
pub fn default_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    /// The batched sweep gives every speed's spectra as the one-speed path does: equal on the
    /// AVX2 and baseline kernels (they repeat the scalar arithmetic); on AVX-512 the fast square
    /// root (each contact force within about 2⁻⁵⁰ of the exact one) moves every bin by at most
    /// 10⁻⁹ of the spectrum's largest line after 0.15 s — far below anything drawn or printed.
    /// Eight speeds across both resonances, and an outer-race fault (the lanes leave the steady
    /// path).
    #[test]
    fn batched_sweep_points_equal_single_speed_points() {
        for preset in ["6203-polymer-hybrid", "6203-outer-race-fault"] {
            let s = Scenario::from_preset(preset, &[]).expect("preset");
            let model = Arc::new(BearingModel::new(&s.assembly).expect("model"));
            let rpms = [
                1200.0, 1900.0, 2500.0, 2800.0, 3050.0, 3300.0, 4100.0, 4900.0,
            ];
            let mut an = SpectrumAnalyzer::new();
            let batched =
                sweep_lanes(&model, &rpms, 0.05, 0.1, 1000.0, &mut an, None).expect("batched");
            assert_eq!(batched.len(), rpms.len());
            let fast = crate::physics::batch::Isa::detect() == crate::physics::batch::Isa::Avx512;
            for (&rpm, b) in rpms.iter().zip(&batched) {
                let one = sweep_point(&model, rpm, 0.05, 0.1, 1000.0, &mut an, None).expect("one");
                if !fast {
                    assert_eq!(&one, b, "{preset} at {rpm} rpm");
                    continue;
                }
                assert_eq!(one.rpm, b.rpm);
                for (u, v) in [(&one.x_m, &b.x_m), (&one.y_m, &b.y_m)] {
                    let top = u.iter().copied().fold(0.0, f64::max);
                    let worst = u
                        .iter()
                        .zip(v)
                        .map(|(p, q)| (p - q).abs())
                        .fold(0.0, f64::max);
                    assert!(
                        worst <= 1e-9 * top,
                        "{preset} at {rpm} rpm: {worst:e} of {top:e}"
                    );
                }
            }
        }
    }
}
