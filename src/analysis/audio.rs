//! The sound of the bearing (issue #13): the simulated vibration resampled to an audio rate and
//! normalised, so that a lecture hall hears the hum of the ball pass and the knock of a spall.
//!
//! The signal (the shaft's x displacement or velocity, or the acceleration the sensor chain of
//! the scenario's `[signal]` gives — the shaft's own ẍ when it has none; no noise is added) is
//! taken at every RK4 step, decimated by a whole factor while it streams in
//! ([`super::decimate`], passing the audio band), then resampled to the audio rate by a
//! windowed-sinc interpolator: y(t) = Σ x_n g sinc(2 f_c (t − t_n)) w(t − t_n), cut-off
//! f_c = 0.45 × the lower of the two rates, a Kaiser window (β = 8.6, about 90 dB stopband;
//! Kaiser 1974) over ±16 zero crossings, DC gain 1 — the anti-aliasing filter and the
//! interpolation in one (Smith, "Digital Audio Resampling", CCRMA). The mean (the static
//! deflection) is removed, 10 ms raised-cosine fades keep the ends from clicking, and the peak
//! is scaled to [`HEADROOM_DB`] below full scale; 16-bit PCM.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use super::decimate::{Decimator, bessel_i0};
use super::sensor::SensorChain;
use super::{AnalysisError, check_cancel, start_at_equilibrium, steps_for};
use crate::bearing::Sensor;
use crate::physics::BearingModel;

/// Peak level below full scale, dB (1 dB: 0.891 of full scale).
pub const HEADROOM_DB: f64 = 1.0;
/// Fade at each end, s.
pub const FADE_S: f64 = 0.01;
/// Settling before the sound starts, s (at the first speed).
pub const SETTLE_S: f64 = 0.3;

/// Which quantity is heard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AudioSignal {
    /// Acceleration (the sensor chain's; high frequencies loud: impacts knock).
    Acceleration,
    /// Shaft velocity.
    Velocity,
    /// Shaft displacement (the ball pass hum).
    Displacement,
}

impl AudioSignal {
    /// "acceleration", "velocity", "displacement".
    pub fn name(self) -> &'static str {
        match self {
            AudioSignal::Acceleration => "acceleration",
            AudioSignal::Velocity => "velocity",
            AudioSignal::Displacement => "displacement",
        }
    }

    /// Its SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            AudioSignal::Acceleration => "m/s²",
            AudioSignal::Velocity => "m/s",
            AudioSignal::Displacement => "m",
        }
    }
}

/// What to make.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AudioConfig {
    /// Speed at the start, rpm.
    pub from_rpm: f64,
    /// Speed at the end, rpm (equal to `from_rpm`: a steady hum; else a linear run-up).
    pub to_rpm: f64,
    /// Length, s.
    pub duration_s: f64,
    /// Audio sampling rate, Hz.
    pub rate_hz: f64,
    /// The quantity.
    pub signal: AudioSignal,
    /// Along y instead of x.
    pub y_axis: bool,
}

/// A sound, normalised.
#[derive(Debug, Clone, PartialEq)]
pub struct Audio {
    /// Samples in [−1, 1].
    pub samples: Vec<f64>,
    /// Rate, Hz.
    pub rate_hz: f64,
    /// The signal's value at full scale (1.0), in its unit.
    pub full_scale: f64,
}

/// `x` sampled at `fs_in` resampled to `fs_out` (see the module docs): `n_out` samples from
/// t = 0.
pub fn resample(x: &[f64], fs_in: f64, fs_out: f64, n_out: usize) -> Vec<f64> {
    let fc = 0.45 * fs_in.min(fs_out);
    let step = fs_in / fs_out; // input samples per output sample
    let w = 16.0 * fs_in / (2.0 * fc); // half-width in input samples: 16 zero crossings
    let beta = 8.6;
    let i0b = bessel_i0(beta);
    let g = 2.0 * fc / fs_in;
    let n = x.len() as i64;
    (0..n_out)
        .map(|k| {
            let u = k as f64 * step;
            let lo = ((u - w).ceil() as i64).max(0);
            let hi = ((u + w).floor() as i64).min(n - 1);
            let mut acc = 0.0;
            for m in lo..=hi {
                let d = u - m as f64;
                let arg = std::f64::consts::PI * g * d;
                let sinc = if arg.abs() < 1e-12 {
                    1.0
                } else {
                    arg.sin() / arg
                };
                let r = d / w;
                let win = bessel_i0(beta * (1.0 - r * r).max(0.0).sqrt()) / i0b;
                acc += x[m as usize] * g * sinc * win;
            }
            acc
        })
        .collect()
}

/// Removes the mean, fades the ends ([`FADE_S`]) and scales the peak to [`HEADROOM_DB`] below
/// full scale; returns the signal's value at full scale (0 for silence).
pub fn normalise(x: &mut [f64], rate_hz: f64) -> f64 {
    let n = x.len();
    if n == 0 {
        return 0.0;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    x.iter_mut().for_each(|v| *v -= mean);
    let fade = ((FADE_S * rate_hz) as usize).min(n / 2);
    for i in 0..fade {
        let g = 0.5 * (1.0 - (std::f64::consts::PI * i as f64 / fade as f64).cos());
        x[i] *= g;
        x[n - 1 - i] *= g;
    }
    let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !(peak > 0.0 && peak.is_finite()) {
        x.iter_mut().for_each(|v| *v = 0.0);
        return 0.0;
    }
    let target = 10f64.powf(-HEADROOM_DB / 20.0);
    let gain = target / peak;
    x.iter_mut().for_each(|v| *v *= gain);
    1.0 / gain
}

/// Simulates `model` (with the sensor chain of `sensor` for the acceleration) as `cfg` says and
/// returns the normalised sound; `progress` gets the fraction done.
pub fn render_audio(
    model: &Arc<BearingModel>,
    sensor: &Sensor,
    cfg: &AudioConfig,
    progress: &dyn Fn(f64),
    cancel: Option<&AtomicBool>,
) -> Result<Audio, AnalysisError> {
    let dt = model.time_step_s;
    let mut sim = start_at_equilibrium(model, cfg.from_rpm)?;
    super::settle(&mut sim, SETTLE_S, cancel)?;
    if cfg.to_rpm != cfg.from_rpm {
        let rate = (cfg.to_rpm - cfg.from_rpm).abs() / cfg.duration_s;
        sim.set_ramp_rpm_per_s(rate);
        sim.set_target_shaft_speed_rpm(cfg.to_rpm);
    }
    let mut dec = Decimator::for_bandwidth(dt, 0.5 * cfg.rate_hz);
    let fs_dec = 1.0 / (dt * dec.factor() as f64);
    let axis = usize::from(cfg.y_axis);
    let mut chain = SensorChain::new(sensor, dt);
    let f_static = if cfg.y_axis {
        model.force_y_n
    } else {
        model.force_x_n
    };
    let steps = steps_for(cfg.duration_s, dt) + dec.len();
    let mut kept = Vec::with_capacity((cfg.duration_s * fs_dec) as usize + 16);
    let mut v0 = sim.state()[2 + axis];
    let mut f0 = sim.contact_force_n()[axis] - f_static;
    let report = (steps / 100).max(1);
    for i in 0..steps {
        if i % super::CANCEL_CHECK_STEPS == 0 {
            check_cancel(cancel)?;
        }
        if i % report == 0 {
            progress(i as f64 / steps as f64);
        }
        sim.step()?;
        let st = sim.state();
        let v = match cfg.signal {
            AudioSignal::Displacement => st[axis],
            AudioSignal::Velocity => st[2 + axis],
            AudioSignal::Acceleration => {
                let a_shaft = (st[2 + axis] - v0) / dt;
                let f1 = sim.contact_force_n()[axis] - f_static;
                let y = chain.step(f0, f1, a_shaft);
                f0 = f1;
                y
            }
        };
        v0 = st[2 + axis];
        if let Some(y) = dec.push(v) {
            kept.push(y);
        }
    }
    progress(1.0);
    let n_out = (cfg.duration_s * cfg.rate_hz).round() as usize;
    let mut samples = resample(&kept, fs_dec, cfg.rate_hz, n_out);
    let full_scale = normalise(&mut samples, cfg.rate_hz);
    Ok(Audio {
        samples,
        rate_hz: cfg.rate_hz,
        full_scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::spectrum::{Window, amplitude_at};
    use std::f64::consts::TAU;

    /// A 1 kHz sine at 100 kHz resampled to 48 kHz keeps its amplitude (0.1 %: the Kaiser
    /// design's passband ripple is far below) and frequency; a 30 kHz sine, above the new
    /// Nyquist frequency, is stopped (below 1e-3 of its amplitude at its 18 kHz alias).
    #[test]
    fn resampling_keeps_the_band_and_stops_aliases() {
        let fs = 100_000.0;
        let sine = |f: f64| -> Vec<f64> {
            (0..100_000)
                .map(|i| (TAU * f * i as f64 / fs).sin())
                .collect()
        };
        let y = resample(&sine(1000.0), fs, 48_000.0, 48_000);
        let inner = &y[2000..46_000];
        let a = amplitude_at(inner, 1.0 / 48_000.0, 1000.0, Window::Hann);
        assert!((a - 1.0).abs() < 1e-3, "{a}");
        let y = resample(&sine(30_000.0), fs, 48_000.0, 48_000);
        let a = amplitude_at(&y[2000..46_000], 1.0 / 48_000.0, 18_000.0, Window::Hann);
        assert!(a < 1e-3, "alias {a}");
    }

    #[test]
    fn normalise_leaves_headroom_and_fades() {
        let mut x: Vec<f64> = (0..4800)
            .map(|i| 5.0 + 2.0 * (i as f64 * 0.3).sin())
            .collect();
        let fs = normalise(&mut x, 48_000.0);
        let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((peak - 10f64.powf(-HEADROOM_DB / 20.0)).abs() < 1e-12);
        assert!((fs - 2.0 / peak).abs() / fs < 0.01, "full scale {fs}");
        assert_eq!(x[0], 0.0);
        assert!(x[4799].abs() < 1e-3);
    }
}
