//! Run-up: one transient run with the speed ramped linearly from A to B over T seconds, shown as
//! a spectrogram (short-time spectra against speed), the way measured run-ups are plotted. The
//! stepped sweep ([`super::sweep`]) waits for steady state at each speed; a run-up sees the
//! resonance slightly late (the response needs about 1/(ζω) to build up) and a little lower.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use serde::Serialize;

use super::spectrum::{SpectrumAnalyzer, Window, amplitude_at};
use super::{AnalysisError, start_at_equilibrium, steps_for};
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

/// One short-time frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunupFrame {
    /// Frame centre time from the start of the ramp, s.
    pub time_s: f64,
    /// Speed at the frame centre, rpm.
    pub rpm: f64,
    /// BPF at the frame centre, Hz.
    pub bpf_hz: f64,
    /// Amplitude at the BPF, m.
    pub amplitude_at_bpf_m: Xy,
    /// x spectrum on the result's grid, m.
    #[serde(skip)]
    pub spectrum_x_m: Vec<f64>,
    /// y spectrum, m.
    #[serde(skip)]
    pub spectrum_y_m: Vec<f64>,
}

/// A finished run-up.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunupResult {
    /// Frequency grid of every frame's spectrum, Hz.
    #[serde(skip)]
    pub freq_hz: Vec<f64>,
    /// The frames in time order (50 % overlap).
    pub frames: Vec<RunupFrame>,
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
    let bad = |m: String| Err(AnalysisError::Invalid(m));
    for (name, v) in [("--from", cfg.from_rpm), ("--to", cfg.to_rpm)] {
        if !(0.0..=100_000.0).contains(&v) {
            return bad(format!("{name} = {v}: must be in [0, 100000] rpm"));
        }
    }
    if !(cfg.duration_s > 0.0 && cfg.duration_s <= 1000.0) {
        return bad(format!(
            "--duration = {}: must be in (0, 1000] s",
            cfg.duration_s
        ));
    }
    if !(cfg.frame_s >= 0.01 && cfg.frame_s <= cfg.duration_s) {
        return bad(format!(
            "--frame = {}: must be in [0.01, duration = {}] s",
            cfg.frame_s, cfg.duration_s
        ));
    }
    if !(cfg.settle_s >= 0.0 && cfg.settle_s <= 1000.0) {
        return bad(format!(
            "--settle = {}: must be in [0, 1000] s",
            cfg.settle_s
        ));
    }
    let dt = model.time_step_s;
    let mut sim = start_at_equilibrium(model, cfg.from_rpm)?;
    let settle = steps_for(cfg.settle_s, dt);
    let mut left = settle;
    while left > 0 {
        if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(AnalysisError::Cancelled);
        }
        let k = left.min(10_000);
        sim.run(k, |_| {})?;
        left -= k;
    }
    let n = steps_for(cfg.duration_s, dt);
    let mut xs = Vec::with_capacity(n);
    let mut ys = Vec::with_capacity(n);
    let rate = (cfg.to_rpm - cfg.from_rpm) / cfg.duration_s;
    for i in 0..n {
        if i % 10_000 == 0 && cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(AnalysisError::Cancelled);
        }
        sim.set_shaft_speed_rpm(cfg.from_rpm + rate * (i as f64 + 0.5) * dt);
        sim.step()?;
        let [x, y, _, _] = sim.state();
        xs.push(x);
        ys.push(y);
    }
    let frame = steps_for(cfg.frame_s, dt).max(2);
    let hop = (frame / 2).max(1);
    let outer_rpm = model.outer_speed_rad_s * 60.0 / std::f64::consts::TAU;
    let mut an = SpectrumAnalyzer::new();
    let mut frames = Vec::new();
    let mut freq = Vec::new();
    let mut start = 0;
    while start + frame <= n {
        let t_mid = (start as f64 + 0.5 * frame as f64) * dt;
        let rpm = cfg.from_rpm + rate * t_mid;
        let bpf = model.kinematics.frequencies(rpm, outer_rpm).bpf_hz;
        let fx = &xs[start..start + frame];
        let fy = &ys[start..start + frame];
        let sx = an.amplitude_spectrum(fx, dt, Window::Hann, true, Some(cfg.max_freq_hz));
        let sy = an.amplitude_spectrum(fy, dt, Window::Hann, true, Some(cfg.max_freq_hz));
        if freq.is_empty() {
            freq = sx.freq_hz.clone();
        }
        frames.push(RunupFrame {
            time_s: t_mid,
            rpm,
            bpf_hz: bpf,
            amplitude_at_bpf_m: Xy {
                x: amplitude_at(fx, dt, bpf, Window::Hann),
                y: amplitude_at(fy, dt, bpf, Window::Hann),
            },
            spectrum_x_m: sx.amplitude,
            spectrum_y_m: sy.amplitude,
        });
        start += hop;
    }
    let pick = |f: &dyn Fn(&RunupFrame) -> f64| {
        frames
            .iter()
            .max_by(|a, b| f(a).total_cmp(&f(b)))
            .map(|p| (p.rpm, f(p)))
            .unwrap_or((0.0, 0.0))
    };
    let (rx, ax) = pick(&|p| p.amplitude_at_bpf_m.x);
    let (ry, ay) = pick(&|p| p.amplitude_at_bpf_m.y);
    Ok(RunupResult {
        freq_hz: freq,
        resolution_rpm: rate.abs() * hop as f64 * dt,
        frames,
        ridge_rpm: Xy { x: rx, y: ry },
        ridge_amplitude_m: Xy { x: ax, y: ay },
    })
}
