//! The simulated sensor signal: what an accelerometer on the bearing's housing would
//! record, as opposed to the shaft's own acceleration. The chain, after Sawalhi & Randall's
//! gear–bearing model (MSSP 22, 2008, 1924–1951: a pedestal degree of freedom and a lightly
//! damped high-frequency "sprung mass" standing for the structure's resonance):
//!
//! 1. **Housing** (outer ring and pedestal), mass m_h on a support k_h with damping ratio ζ_h,
//!    per direction: m_h ẍ_h + c_h ẋ_h + k_h x_h = F(t) − F₀, driven by the bearing's contact
//!    force F = Σ Q_j (cos θ_j, sin θ_j) on the outer ring (F₀: its static value, M g + P).
//!    Assumption: the housing is driven one way — its motion is not fed back into the ball
//!    deflections (the shaft model stays the paper's 2-DOF model; valid while the housing's
//!    motion is small beside the shaft's relative displacement, i.e. a housing much stiffer or
//!    heavier than the bearing's contact stiffness at the frequencies of interest).
//! 2. **Resonance**: a structural mode between housing and sensor, natural frequency f_r,
//!    damping ratio ζ_r, base-excited by the housing's acceleration (or the shaft's, when there
//!    is no housing): z̈ + 2ζ_r ω_r ż + ω_r² z = −a_base, and the sensor reads the absolute
//!    acceleration a_base + z̈ = −2ζ_r ω_r ż − ω_r² z. A defect's impacts ring it, giving the
//!    band the kurtogram finds in measurements (the CWRU drive end rings near 3 kHz).
//! 3. **Sampling**: decimated (anti-aliased, [`super::decimate`]) by the whole factor r nearest
//!    1/(f_sensor dt), so the rate is 1/(r dt) (exactly f_sensor when dt divides it: the
//!    `6205-2rs-steel` preset's step is 1/192 kHz, 16 steps a 12 kHz sample), passing 0.4 f_s.
//! 4. **Noise**: white Gaussian noise of standard deviation RMS(signal)/10^(SNR/20), and a
//!    floor of its own (`signal.noise_rms_m_s2`: the machine's other sources, the sensor and
//!    its amplifier, which a measurement of a healthy bearing shows), the two independent.
//!
//! The housing and the resonance are integrated with the shaft, one RK4 step per shaft step
//! (the contact force linearly interpolated within the step). The sensor points along x, the
//! load direction (the CWRU drive-end accelerometer sits at 12 o'clock). All of it is off by
//! default; then the signal is the shaft's acceleration ẍ, sampled the same way.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use super::decimate::Decimator;
use super::{AnalysisError, check_cancel, start_at_equilibrium, steps_for};
use crate::bearing::Sensor;
use crate::physics::BearingModel;
use crate::physics::dynamics::rk4_step;
use crate::physics::rng::SplitMix64;

/// A sensor record.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorSignal {
    /// Sampling rate, Hz.
    pub fs_hz: f64,
    /// Acceleration along x, m/s².
    pub samples_m_s2: Vec<f64>,
    /// What the chain held (for labels): housing, resonance, noise, slip.
    pub sensor: Sensor,
    /// The slip fraction of the model.
    pub slip_fraction: f64,
}

impl SensorSignal {
    /// "housing 1.2 kHz, resonance 3 kHz, SNR 20 dB, slip 1 %, 12 kHz" or "shaft acceleration, 12 kHz".
    pub fn describe(&self) -> String {
        let s = &self.sensor;
        let mut parts = Vec::new();
        if s.housing_mass_kg > 0.0 {
            let f =
                (s.housing_stiffness_n_per_m / s.housing_mass_kg).sqrt() / std::f64::consts::TAU;
            parts.push(format!("housing {:.0} Hz", f));
        }
        if s.resonance_hz > 0.0 {
            parts.push(format!("resonance {:.0} Hz", s.resonance_hz));
        }
        if let Some(snr) = s.noise_snr_db {
            parts.push(format!("SNR {snr} dB"));
        }
        if s.noise_rms_m_s2 > 0.0 {
            parts.push(format!("noise floor {} m/s² RMS", s.noise_rms_m_s2));
        }
        if self.slip_fraction > 0.0 {
            parts.push(format!("slip ±{}%", self.slip_fraction * 100.0));
        }
        if parts.is_empty() {
            parts.push("shaft acceleration".into());
        }
        parts.push(format!("{:.0} Hz sampling", self.fs_hz));
        parts.join(", ")
    }
}

/// What a simulated record is: the scenario, the speed, the sensor chain, the note of a floor
/// added for the diagnosis, and a suffix (the record's length).
pub fn simulated_label(
    name: &str,
    rpm: f64,
    chain: &str,
    note: Option<&str>,
    suffix: &str,
) -> String {
    match note {
        Some(n) => format!("simulated {name} at {rpm} rpm ({chain}){suffix}; {n}"),
        None => format!("simulated {name} at {rpm} rpm ({chain}){suffix}"),
    }
}

/// The housing and the resonance along one direction, stepped with the shaft: state
/// (x_h, ẋ_h, z, ż), m and m/s.
#[derive(Debug, Clone)]
pub struct SensorChain {
    housing: bool,
    resonance: bool,
    mass_kg: f64,
    stiffness_n_per_m: f64,
    damping_n_s_per_m: f64,
    omega_r: f64,
    zeta_r: f64,
    dt_s: f64,
    state: [f64; 4],
}

impl SensorChain {
    /// For `sensor` at step `dt_s`, at rest.
    pub fn new(sensor: &Sensor, dt_s: f64) -> Self {
        let (k, m) = (sensor.housing_stiffness_n_per_m, sensor.housing_mass_kg);
        let housing = m > 0.0 && k > 0.0;
        Self {
            housing,
            resonance: sensor.resonance_hz > 0.0,
            mass_kg: m,
            stiffness_n_per_m: k,
            damping_n_s_per_m: if housing {
                2.0 * sensor.housing_damping_ratio * (k * m).sqrt()
            } else {
                0.0
            },
            omega_r: std::f64::consts::TAU * sensor.resonance_hz,
            zeta_r: sensor.resonance_damping_ratio,
            dt_s,
            state: [0.0; 4],
        }
    }

    /// Whether it has a housing (whose force must be given to [`SensorChain::step`]).
    pub fn has_housing(&self) -> bool {
        self.housing
    }

    /// One step: the dynamic bearing force on the housing goes from `f0_n` to `f1_n` (linearly)
    /// and the shaft's mean acceleration over the step is `a_shaft_m_s2`; returns what the
    /// sensor reads at the step's end, m/s².
    pub fn step(&mut self, f0_n: f64, f1_n: f64, a_shaft_m_s2: f64) -> f64 {
        if !self.housing && !self.resonance {
            return a_shaft_m_s2;
        }
        let (m, k, c) = (self.mass_kg, self.stiffness_n_per_m, self.damping_n_s_per_m);
        let (wr, zr) = (self.omega_r, self.zeta_r);
        let housing = self.housing;
        let resonance = self.resonance;
        let a_h = |s: &[f64; 4], f: f64| (f - c * s[1] - k * s[0]) / m;
        let input = |stage: usize| match stage {
            0 => f0_n,
            1 | 2 => 0.5 * (f0_n + f1_n),
            _ => f1_n,
        };
        self.state = rk4_step(&self.state, self.dt_s, |stage, s| {
            let base = if housing {
                a_h(s, input(stage))
            } else {
                a_shaft_m_s2
            };
            let zdd = if resonance {
                -base - 2.0 * zr * wr * s[3] - wr * wr * s[2]
            } else {
                0.0
            };
            [s[1], if housing { base } else { 0.0 }, s[3], zdd]
        });
        if resonance {
            -2.0 * zr * wr * self.state[3] - wr * wr * self.state[2]
        } else {
            a_h(&self.state, f1_n)
        }
    }
}

/// The decimation factor for the sensor rate `fs_hz` at step `dt_s` (at least 1).
pub fn sensor_factor(dt_s: f64, fs_hz: f64) -> usize {
    let r = (1.0 / (dt_s * fs_hz)).round();
    if r.is_finite() && r >= 1.0 {
        r.min(1e9) as usize
    } else {
        1
    }
}

/// Settles `settle_s` at `rpm` from the static equilibrium, then records `record_s` of the
/// sensor signal of `sensor` (see the module docs).
pub fn sensor_signal(
    model: &Arc<BearingModel>,
    sensor: &Sensor,
    rpm: f64,
    settle_s: f64,
    record_s: f64,
    cancel: Option<&AtomicBool>,
) -> Result<SensorSignal, AnalysisError> {
    let dt = model.time_step_s;
    let r = sensor_factor(dt, sensor.sample_rate_hz);
    let fs = 1.0 / (dt * r as f64);
    let mut dec = if r == 1 {
        Decimator::with_factor(1, dt, fs)
    } else {
        Decimator::with_factor(r, dt, 0.4 * fs)
    };
    let mut sim = start_at_equilibrium(model, rpm)?;
    let mut chain = SensorChain::new(sensor, model.time_step_s);
    let f_static = model.force_x_n;
    let settle_steps = steps_for(settle_s, dt);
    let n_out = steps_for(record_s, dt * r as f64);
    let mut out = Vec::with_capacity(n_out);
    let mut f0 = sim.contact_force_n()[0] - f_static;
    let mut v0 = sim.state()[2];
    let mut step = 0usize;
    while out.len() < n_out {
        if step.is_multiple_of(super::CANCEL_CHECK_STEPS) {
            check_cancel(cancel)?;
        }
        sim.step()?;
        step += 1;
        let v1 = sim.state()[2];
        let a_shaft = (v1 - v0) / dt; // the shaft's mean acceleration over the step
        v0 = v1;
        let f1 = if chain.housing {
            sim.contact_force_n()[0] - f_static
        } else {
            0.0
        };
        let y = chain.step(f0, f1, a_shaft);
        f0 = f1;
        if let Some(v) = dec.push(y)
            && step > settle_steps
        {
            out.push(v);
        }
    }
    if sensor.noise_snr_db.is_some() || sensor.noise_rms_m_s2 > 0.0 {
        let n = out.len().max(1) as f64;
        let mean = out.iter().sum::<f64>() / n;
        let rms = (out.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
        let relative = sensor
            .noise_snr_db
            .map_or(0.0, |snr| rms / 10f64.powf(snr / 20.0));
        let sigma = relative.hypot(sensor.noise_rms_m_s2);
        let mut rng = SplitMix64::new(sensor.seed ^ 0x6e6f_6973_6500_0000);
        for v in &mut out {
            *v += sigma * rng.gauss();
        }
    }
    Ok(SensorSignal {
        fs_hz: fs,
        samples_m_s2: out,
        sensor: *sensor,
        slip_fraction: model.slip.fraction,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn model(set: &[&str]) -> (Arc<BearingModel>, Sensor) {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let s = Scenario::from_preset("6205-2rs-steel", &set).unwrap();
        (Arc::new(BearingModel::new(&s.assembly).unwrap()), s.sensor)
    }

    /// The preset's step is 1/192 kHz: a 12 kHz sensor is 16 steps a sample, exactly.
    #[test]
    fn sensor_rate_is_exact_for_the_cwru_preset() {
        let (m, _) = model(&[]);
        assert_eq!(sensor_factor(m.time_step_s, 12_000.0), 16);
        assert!((1.0 / (16.0 * m.time_step_s) - 12_000.0).abs() < 1e-6);
    }

    /// An undamped-enough resonance rings at its own frequency: the spectrum of a record with
    /// an outer-race defect (impacts) and a 3 kHz resonance peaks within 3 % of 3 kHz above
    /// 1 kHz (ζ = 2 % gives a half-power width of 2ζ f = 120 Hz, 4 %).
    #[test]
    fn impacts_ring_the_resonance() {
        let (m, sensor) = model(&[
            "defect.0.kind=outer",
            "defect.0.width_deg=1",
            "defect.0.depth_m=20e-6",
            "signal.resonance_hz=3000",
            "signal.housing_mass_kg=0",
        ]);
        let sig = sensor_signal(&m, &sensor, 1797.0, 0.1, 0.5, None).unwrap();
        assert_eq!(sig.fs_hz, 12_000.0);
        assert_eq!(sig.samples_m_s2.len(), 6000);
        let s = super::super::spectrum::SpectrumAnalyzer::new().amplitude_spectrum(
            &sig.samples_m_s2,
            1.0 / sig.fs_hz,
            super::super::spectrum::Window::Hann,
            true,
            None,
        );
        let (f, _) = s.peak_in(1000.0, 5000.0).unwrap();
        assert!((f / 3000.0 - 1.0).abs() < 0.03, "peak at {f} Hz");
    }

    /// Noise at 0 dB SNR doubles the variance (signal and noise of equal power), within 2.5 %:
    /// over 6000 samples the noise's variance estimate scatters by √(2/6000) = 1.8 % of its
    /// half (0.9 % of the total) and the signal–noise cross term by about as much.
    /// The chain against its transfer functions, driven by a sine force of 1 N at 800 Hz:
    /// the housing's acceleration amplitude is ω²/|k − mω² + icω| (a 10 kg housing on
    /// 3.95e8 N/m, ζ 5 %: natural frequency 1 kHz), and through a 3.3 kHz resonance (ζ 2 %) the
    /// sensor reads it times the base-excitation transmissibility
    /// |ω_r² + 2iζω_rω| / |ω_r² − ω² + 2iζω_rω|. RK4 at 192 kHz is exact to far below the 0.1 %
    /// allowed (the phase error per step of a 800 Hz sine is (ω dt)⁵/120 ≈ 1e-9).
    #[test]
    fn chain_follows_its_transfer_functions() {
        use std::f64::consts::TAU;
        let dt = 1.0 / 192_000.0;
        let mut sensor = Sensor {
            housing_mass_kg: 10.0,
            housing_stiffness_n_per_m: 3.95e8,
            housing_damping_ratio: 0.05,
            resonance_hz: 0.0,
            ..Sensor::default()
        };
        let f_hz = 800.0;
        let w = TAU * f_hz;
        let run = |sensor: &Sensor| {
            let mut ch = SensorChain::new(sensor, dt);
            let n = (0.2 / dt) as usize; // 0.2 s: the transients (τ ≤ 10 ms) are gone
            let mut peak: f64 = 0.0;
            for i in 0..n {
                let (t0, t1) = (i as f64 * dt, (i + 1) as f64 * dt);
                let y = ch.step((w * t0).sin(), (w * t1).sin(), 0.0);
                if t1 > 0.15 {
                    peak = peak.max(y.abs());
                }
            }
            peak
        };
        let (m, k): (f64, f64) = (10.0, 3.95e8);
        let c = 2.0 * 0.05 * (k * m).sqrt();
        let h = w * w / ((k - m * w * w).powi(2) + (c * w).powi(2)).sqrt();
        let got = run(&sensor);
        assert!((got / h - 1.0).abs() < 1e-3, "housing {got} vs {h}");
        sensor.resonance_hz = 3300.0;
        sensor.resonance_damping_ratio = 0.02;
        let wr = TAU * 3300.0;
        let num = (wr.powi(4) + (2.0 * 0.02 * wr * w).powi(2)).sqrt();
        let den = ((wr * wr - w * w).powi(2) + (2.0 * 0.02 * wr * w).powi(2)).sqrt();
        let got = run(&sensor);
        assert!((got / (h * num / den) - 1.0).abs() < 1e-3, "sensor {got}");
    }

    #[test]
    fn noise_has_the_stated_snr() {
        let (m, sensor) = model(&[
            "signal.resonance_hz=0",
            "signal.housing_mass_kg=0",
            "signal.noise_rms_m_s2=0",
        ]);
        let at_snr = |noise_snr_db| {
            let s = Sensor {
                noise_snr_db,
                ..sensor
            };
            sensor_signal(&m, &s, 1797.0, 0.1, 0.5, None).unwrap()
        };
        let clean = at_snr(None);
        let noisy = at_snr(Some(0.0));
        let var = |x: &[f64]| {
            let n = x.len() as f64;
            let m = x.iter().sum::<f64>() / n;
            x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / n
        };
        let ratio = var(&noisy.samples_m_s2) / var(&clean.samples_m_s2);
        assert!((ratio - 2.0).abs() < 0.05, "{ratio}");
    }
}
