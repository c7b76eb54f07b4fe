//! The sound of the bearing: the simulated vibration resampled to an audio rate and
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

/// The resampling kernel (windowed sinc, see the module docs) tabulated at [`KERNEL_PHASES`]
/// points per input sample over its half-width, read by linear interpolation.
#[derive(Debug, Clone)]
pub struct Kernel {
    /// Half-width, input samples.
    half_width: f64,
    /// Values at d = k / KERNEL_PHASES, k = 0 … half_width·KERNEL_PHASES (+1).
    table: Vec<f64>,
    /// Input samples per output sample.
    step: f64,
}

/// Table points per input sample (the interpolation error is below 1e-6 of the peak).
pub const KERNEL_PHASES: usize = 512;

impl Kernel {
    /// For `fs_in` → `fs_out`.
    pub fn new(fs_in: f64, fs_out: f64) -> Self {
        let fc = 0.45 * fs_in.min(fs_out);
        let w = 16.0 * fs_in / (2.0 * fc); // 16 zero crossings
        let beta = 8.6;
        let i0b = bessel_i0(beta);
        let g = 2.0 * fc / fs_in;
        let n = (w * KERNEL_PHASES as f64).ceil() as usize + 2;
        let table = (0..n)
            .map(|k| {
                let d = k as f64 / KERNEL_PHASES as f64;
                if d > w {
                    return 0.0;
                }
                let arg = std::f64::consts::PI * g * d;
                let sinc = if arg.abs() < 1e-12 {
                    1.0
                } else {
                    arg.sin() / arg
                };
                let r = d / w;
                g * sinc * bessel_i0(beta * (1.0 - r * r).max(0.0).sqrt()) / i0b
            })
            .collect();
        Self {
            half_width: w,
            table,
            step: fs_in / fs_out,
        }
    }

    /// The kernel at `d` input samples from its centre.
    #[inline]
    pub fn at(&self, d: f64) -> f64 {
        let x = d.abs() * KERNEL_PHASES as f64;
        let k = x as usize;
        if k + 1 >= self.table.len() {
            return 0.0;
        }
        let u = x - k as f64;
        self.table[k] * (1.0 - u) + self.table[k + 1] * u
    }
}

/// `x` sampled at `fs_in` resampled to `fs_out` (see the module docs): `n_out` samples from
/// t = 0 (the record's ends taken as zero beyond it).
pub fn resample(x: &[f64], fs_in: f64, fs_out: f64, n_out: usize) -> Vec<f64> {
    let k = Kernel::new(fs_in, fs_out);
    let n = x.len() as i64;
    (0..n_out)
        .map(|j| {
            let u = j as f64 * k.step;
            let lo = ((u - k.half_width).ceil() as i64).max(0);
            let hi = ((u + k.half_width).floor() as i64).min(n - 1);
            (lo..=hi).map(|m| x[m as usize] * k.at(u - m as f64)).sum()
        })
        .collect()
}

/// The same resampling while the samples stream in: [`StreamResampler::push`] takes one input
/// and returns the outputs it completes (an output at time t needs the inputs to t + half-width).
#[derive(Debug, Clone)]
pub struct StreamResampler {
    kernel: Kernel,
    buf: std::collections::VecDeque<f64>,
    /// Index of `buf[0]` in the input stream.
    base: u64,
    /// Next output's time, input samples.
    t: f64,
}

impl StreamResampler {
    /// For `fs_in` → `fs_out`, the first output at the first input's time.
    pub fn new(fs_in: f64, fs_out: f64) -> Self {
        Self {
            kernel: Kernel::new(fs_in, fs_out),
            buf: std::collections::VecDeque::new(),
            base: 0,
            t: 0.0,
        }
    }

    /// Takes the next input; appends the completed outputs to `out`.
    pub fn push(&mut self, x: f64, out: &mut Vec<f64>) {
        self.buf.push_back(x);
        let last = self.base + self.buf.len() as u64 - 1;
        let w = self.kernel.half_width;
        while self.t + w <= last as f64 {
            let lo = ((self.t - w).ceil().max(0.0)) as u64;
            let hi = (self.t + w).floor() as u64;
            let mut acc = 0.0;
            for m in lo.max(self.base)..=hi {
                acc += self.buf[(m - self.base) as usize] * self.kernel.at(self.t - m as f64);
            }
            out.push(acc);
            self.t += self.kernel.step;
            // Inputs before t − w are no longer needed.
            let keep_from = (self.t - w).floor().max(0.0) as u64;
            while self.base < keep_from && !self.buf.is_empty() {
                self.buf.pop_front();
                self.base += 1;
            }
        }
    }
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

/// Release time of the live sound's automatic gain, s: after a loud passage (a resonance) the
/// level recovers over about this long, so the volume never jumps.
pub const AGC_RELEASE_S: f64 = 1.5;
/// Peak level the automatic gain aims at (−6 dB of full scale).
pub const AGC_TARGET: f64 = 0.5;

/// The live sound of a running simulation (the app's "listen"): its own simulation at real
/// time, following the target speed with the app's ramp, streamed through the decimator and
/// the [`StreamResampler`] to the audio rate, with an automatic gain (peak follower: instant
/// attack, [`AGC_RELEASE_S`] release) and a smoothed volume, so that neither a speed change nor
/// a resonance makes a step in the sound.
pub struct LiveAudio {
    sim: crate::physics::Simulation,
    chain: SensorChain,
    dec: Decimator,
    res: StreamResampler,
    signal: AudioSignal,
    rate_hz: f64,
    f_static: f64,
    v0: f64,
    f0: f64,
    env: f64,
    gain: f64,
    volume: f64,
    pending: Vec<f64>,
    mean: f64,
}

impl std::fmt::Debug for LiveAudio {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("LiveAudio")
    }
}

impl LiveAudio {
    /// Starts `model` at its static equilibrium at `rpm`, sounding `signal` at `rate_hz`.
    pub fn new(
        model: &Arc<BearingModel>,
        sensor: &Sensor,
        rpm: f64,
        rate_hz: f64,
        signal: AudioSignal,
    ) -> Result<Self, AnalysisError> {
        let dt = model.time_step_s;
        let sim = start_at_equilibrium(model, rpm)?;
        let dec = Decimator::for_bandwidth(dt, 0.5 * rate_hz);
        let fs_dec = 1.0 / (dt * dec.factor() as f64);
        let f0 = sim.contact_force_n()[0] - model.force_x_n;
        let v0 = sim.state()[2];
        Ok(Self {
            chain: SensorChain::new(sensor, dt),
            res: StreamResampler::new(fs_dec, rate_hz),
            dec,
            signal,
            rate_hz,
            f_static: model.force_x_n,
            v0,
            f0,
            env: 0.0,
            gain: 0.0,
            volume: 0.5,
            pending: Vec::new(),
            mean: sim.state()[0],
            sim,
        })
    }

    /// The speed the sound ramps to, rpm (the simulation's ramp, as in the app).
    pub fn set_target_rpm(&mut self, rpm: f64) {
        self.sim.set_target_shaft_speed_rpm(rpm);
    }

    /// The ramp rate, rpm/s.
    pub fn set_ramp_rpm_per_s(&mut self, r: f64) {
        self.sim.set_ramp_rpm_per_s(r);
    }

    /// Volume, 0–1 (reached smoothly).
    pub fn set_volume(&mut self, v: f64) {
        self.volume = v.clamp(0.0, 1.0);
    }

    /// The speed now, rpm.
    pub fn rpm(&self) -> f64 {
        self.sim.shaft_speed_rpm()
    }

    /// The next `n` samples, in [−1, 1].
    pub fn render(&mut self, n: usize) -> Result<Vec<f32>, AnalysisError> {
        let dt = self.sim.model().time_step_s;
        while self.pending.len() < n {
            self.sim.step()?;
            let st = self.sim.state();
            let v = match self.signal {
                AudioSignal::Displacement => st[0],
                AudioSignal::Velocity => st[2],
                AudioSignal::Acceleration => {
                    let a = (st[2] - self.v0) / dt;
                    let f1 = if self.chain.has_housing() {
                        self.sim.contact_force_n()[0] - self.f_static
                    } else {
                        0.0
                    };
                    let y = self.chain.step(self.f0, f1, a);
                    self.f0 = f1;
                    y
                }
            };
            self.v0 = st[2];
            if let Some(y) = self.dec.push(v) {
                self.res.push(y, &mut self.pending);
            }
        }
        let release = (-1.0 / (AGC_RELEASE_S * self.rate_hz)).exp();
        let mean_k = (-1.0 / (0.2 * self.rate_hz)).exp(); // 0.2 s: the static part removed
        let smooth = (-1.0 / (0.02 * self.rate_hz)).exp(); // 20 ms gain smoothing
        let out = self
            .pending
            .drain(..n)
            .map(|x| {
                self.mean = mean_k * self.mean + (1.0 - mean_k) * x;
                let y = x - self.mean;
                self.env = (self.env * release).max(y.abs());
                let target = if self.env > 0.0 {
                    self.volume * AGC_TARGET / self.env
                } else {
                    0.0
                };
                self.gain = smooth * self.gain + (1.0 - smooth) * target;
                (y * self.gain).clamp(-1.0, 1.0) as f32
            })
            .collect();
        Ok(out)
    }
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

    /// The streaming resampler gives the offline one's samples (away from the start, where the
    /// offline one sees zeros before t = 0 as the streaming one does), to 1e-9: the streaming
    /// one accumulates its output times by addition, the offline one multiplies.
    #[test]
    fn streaming_resampler_equals_the_offline_one() {
        let fs = 100_000.0;
        let x: Vec<f64> = (0..20_000)
            .map(|i| {
                (TAU * 440.0 * i as f64 / fs).sin() + 0.3 * (TAU * 5000.0 * i as f64 / fs).cos()
            })
            .collect();
        let off = resample(&x, fs, 48_000.0, 9000);
        let mut r = StreamResampler::new(fs, 48_000.0);
        let mut on = Vec::new();
        for &v in &x {
            r.push(v, &mut on);
        }
        assert!(on.len() >= 9000, "{}", on.len());
        for k in 0..9000 {
            assert!(
                (on[k] - off[k]).abs() < 1e-9,
                "{k}: {} vs {}",
                on[k],
                off[k]
            );
        }
    }

    /// The live sound through a speed change (2000 → 3050 rpm at 4000 rpm/s, the app's ramp):
    /// no sample-to-sample step larger than the steady sound's at the new speed allows (a
    /// glitch would be a jump of the order of the full level), never past ±1, and its spectrum
    /// over the last half second peaks at the new BPF.
    #[test]
    fn live_sound_follows_a_speed_change_without_a_step() {
        let s = crate::scenario::Scenario::from_preset("6203-polymer-hybrid", &[]).unwrap();
        let model = Arc::new(BearingModel::new(&s.assembly).unwrap());
        let mut live = LiveAudio::new(
            &model,
            &s.sensor,
            2000.0,
            48_000.0,
            AudioSignal::Displacement,
        )
        .unwrap();
        live.set_volume(1.0);
        let mut y: Vec<f32> = Vec::new();
        for block in 0..150 {
            if block == 50 {
                live.set_target_rpm(3050.0);
            }
            y.extend(live.render(480).unwrap()); // 10 ms blocks, as an audio callback asks
        }
        assert!(y.iter().all(|v| v.is_finite() && v.abs() <= 1.0));
        let jump = |s: &[f32]| {
            s.windows(2)
                .map(|w| (w[1] - w[0]).abs())
                .fold(0.0f32, f32::max)
        };
        let steady = jump(&y[y.len() - 24_000..]);
        let change = jump(&y[24_000..48_000]);
        // A 212 Hz sine at 0.5 of full scale steps by at most 2π·212/48000·0.5 = 0.014 a sample.
        assert!(
            change < 3.0 * steady.max(0.014),
            "step {change} vs steady {steady}"
        );
        let tail: Vec<f64> = y[y.len() - 24_000..]
            .iter()
            .map(|v| f64::from(*v))
            .collect();
        let sp = super::super::spectrum::SpectrumAnalyzer::new().amplitude_spectrum(
            &tail,
            1.0 / 48_000.0,
            Window::Hann,
            true,
            Some(1000.0),
        );
        let (f, _) = sp.peak_in(20.0, 1000.0).unwrap();
        assert!((f - 212.51).abs() <= 2.0 * sp.resolution_hz(), "peak {f}");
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
