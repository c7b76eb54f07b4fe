//! Run-up: one transient run with the speed ramped linearly from A to B over T seconds, shown as
//! a spectrogram (short-time spectra against speed), the way measured run-ups are plotted. The
//! stepped sweep ([`super::sweep`]) waits for steady state at each speed; a run-up sees the
//! resonance slightly late (the response needs about 1/(ζω) to build up) and a little lower.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use super::decimate::Decimator;
use super::spectrum::{SpectrumAnalyzer, SpeedSpectrum, peak_at_bpf};
use super::{AnalysisError, check_range, settle, start_at_equilibrium, steps_for};
use crate::physics::BearingModel;
use crate::physics::modal::Xy;

/// What to run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunupConfig {
    /// Start speed, rpm.
    pub from_rpm: f64,
    /// End speed, rpm.
    pub to_rpm: f64,
    /// Ramp duration, s.
    pub duration_s: f64,
    /// Settling time at the start speed before the ramp, s (default 0.5).
    pub settle_s: f64,
    /// Short-time frame length, s (default 0.1: 10 Hz resolution).
    pub frame_s: f64,
    /// Highest frequency kept, Hz (default 1000).
    pub max_freq_hz: f64,
}

/// A finished run-up.
#[derive(Debug, Clone, PartialEq)]
pub struct RunupResult {
    /// The short-time frames in time order (50 % overlap); each frame's `time_s` is its centre
    /// from the start of the ramp and its `rpm` the speed there.
    pub frames: Vec<SpeedSpectrum>,
    /// Speed of the frame where the amplitude at the BPF is largest (the ridge's maximum), rpm.
    pub ridge_rpm: Xy,
    /// That amplitude, m.
    pub ridge_amplitude_m: Xy,
    /// Speed change between frames (the ramp's speed resolution), rpm.
    pub resolution_rpm: f64,
}

/// Runs the ramp and its short-time analysis.
pub fn run_runup(
    model: &Arc<BearingModel>,
    cfg: &RunupConfig,
    cancel: Option<&AtomicBool>,
) -> Result<RunupResult, AnalysisError> {
    let (lo, hi) = crate::scenario::params::speed_range_rpm();
    check_range("start speed", cfg.from_rpm, lo, hi, "rpm")?;
    check_range("end speed", cfg.to_rpm, lo, hi, "rpm")?;
    if !(cfg.duration_s > 0.0 && cfg.duration_s <= 1000.0) {
        return Err(AnalysisError::OutOfRange {
            quantity: "ramp duration",
            value: cfg.duration_s,
            range: "(0, 1000] s".into(),
        });
    }
    check_range("frame length", cfg.frame_s, 0.01, cfg.duration_s, "s")?;
    check_range("settling time", cfg.settle_s, 0.0, 1000.0, "s")?;
    let dt = model.time_step_s;
    let mut sim = start_at_equilibrium(model, cfg.from_rpm)?;
    // The ramp is recorded at the analysis bandwidth (anti-aliased): a long run-up keeps
    // 4 × max_freq_hz samples a second, not one per step. The filter's delay line fills during
    // the last steps of the settling time.
    let dec = Decimator::for_bandwidth(dt, cfg.max_freq_hz);
    let (mut dx, mut dy) = (dec.fresh(), dec.fresh());
    let r = dec.factor();
    let lead = if dec.is_identity() { 0 } else { dec.len() };
    settle(
        &mut sim,
        steps_for(cfg.settle_s, dt).saturating_sub(lead) as f64 * dt,
        cancel,
    )?;
    let n = steps_for(cfg.duration_s, dt);
    let mut xs = Vec::with_capacity(n / r + 1);
    let mut ys = Vec::with_capacity(n / r + 1);
    let rate = (cfg.to_rpm - cfg.from_rpm) / cfg.duration_s;
    // Output j of the filter is centred on input (lead + (len − 1)/2 + j R) of this stream,
    // counted from the first step fed: step k ends at (k + 1 − lead) dt after the ramp's start.
    let centre = (dec.len() - 1) / 2;
    let mut first_out: Option<usize> = None;
    // Past the ramp's end, at the end speed, until the last ramp step's output is out.
    let flush = if dec.is_identity() {
        0
    } else {
        (dec.len() - 1) / 2 + r
    };
    for k in 0..lead + n + flush {
        if k % 10_000 == 0 && cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(AnalysisError::Cancelled);
        }
        let i = k as isize - lead as isize;
        let speed = if i < 0 {
            cfg.from_rpm
        } else {
            cfg.from_rpm + rate * ((i as f64 + 0.5) * dt).min(cfg.duration_s)
        };
        sim.set_shaft_speed_rpm(speed);
        sim.step()?;
        let [x, y, _, _] = sim.state();
        if let (Some(ox), Some(oy)) = (dx.push(x), dy.push(y)) {
            // The output's centre input, in ramp steps.
            let centre_step = k as isize - (dec.len() - 1 - centre) as isize - lead as isize;
            if centre_step >= 0 && (centre_step as usize) < n {
                first_out.get_or_insert(centre_step as usize);
                xs.push(ox);
                ys.push(oy);
            }
        }
    }
    let dt_out = dt * r as f64;
    let t0 = first_out.map_or(0.0, |k| (k + 1) as f64 * dt);
    let frame = steps_for(cfg.frame_s, dt_out).max(2);
    let hop = (frame / 2).max(1);
    let outer_rpm = model.outer_rpm();
    let mut an = SpectrumAnalyzer::new();
    let mut frames = Vec::new();
    let mut start = 0;
    let kept = xs.len();
    while start + frame <= kept {
        let t_mid = t0 + (start as f64 + 0.5 * frame as f64) * dt_out;
        let rpm = cfg.from_rpm + rate * t_mid;
        let bpf = model.kinematics.frequencies(rpm, outer_rpm).bpf_hz;
        frames.push(SpeedSpectrum::analyse(
            &mut an,
            &xs[start..start + frame],
            &ys[start..start + frame],
            dt_out,
            rpm,
            bpf,
            t_mid,
            cfg.max_freq_hz,
        ));
        start += hop;
    }
    let (ridge_rpm, ridge_amplitude_m) = peak_at_bpf(&frames);
    Ok(RunupResult {
        resolution_rpm: rate.abs() * hop as f64 * dt_out,
        frames,
        ridge_rpm,
        ridge_amplitude_m,
    })
}
