//! A measured record beside the simulation: the record and the scenario's simulated
//! sensor signal at the record's speed ([`super::sensor`]), each analysed the same way — the
//! amplitude spectrum (Welch, Hann, 2 s segments: 0.5 Hz lines) and the diagnosis with its
//! squared envelope spectrum ([`super::diagnose`], each signal in the band its own kurtogram
//! picks, since the rig's structure and the model's resonance ring at different frequencies).
//! The simulated signal is given in the record's unit (g for the CWRU files: m/s² ÷ 9.80665).

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use rustfft::FftPlanner;

use super::AnalysisError;
use super::diagnose::{DiagnoseConfig, Diagnosis, diagnose, welch};
use super::sensor::{SensorSignal, sensor_signal};
use super::spectrum::Spectrum;
use crate::bearing::Sensor;
use crate::physics::BearingModel;
use crate::physics::kinematics::CharacteristicFrequencies;

/// Standard gravity, m/s² (the CWRU accelerometers read g).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// Segment of the amplitude spectra, s (0.5 Hz lines).
pub const SEGMENT_S: f64 = 2.0;

/// One signal's analysis.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Side {
    /// What it is.
    pub label: String,
    /// Its amplitude spectrum up to half its rate, in the record's unit.
    pub spectrum: Spectrum,
    /// Its diagnosis (envelope spectrum in the unit squared).
    pub diagnosis: Diagnosis,
}

/// A record and the simulation side by side.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Comparison {
    /// The measured record.
    pub measured: Side,
    /// The simulated sensor signal at the record's speed.
    pub simulated: Side,
    /// The record's unit ("g" or "unit").
    pub unit: String,
    /// Shaft speed, rpm.
    pub rpm: f64,
}

/// The amplitude spectrum of `x` at `fs_hz` ([`SEGMENT_S`] segments, at most a quarter of the
/// record), up to `max_freq_hz`.
pub fn amplitude_spectrum(x: &[f64], fs_hz: f64, max_freq_hz: f64) -> Spectrum {
    let duration = x.len() as f64 / fs_hz;
    let seg = SEGMENT_S.min(duration / 4.0).max(8.0 / fs_hz);
    welch(
        x,
        1.0 / fs_hz,
        seg,
        max_freq_hz.min(fs_hz / 2.0),
        &mut FftPlanner::new(),
    )
}

/// The record as measured: its samples, rate, speed, unit and label.
#[derive(Debug, Clone, Copy)]
pub struct MeasuredInput<'a> {
    /// Samples.
    pub samples: &'a [f64],
    /// Rate, Hz.
    pub fs_hz: f64,
    /// Shaft speed, rpm.
    pub rpm: f64,
    /// m/s² per unit of the record (9.80665 for g; 1 for m/s² or an unknown unit).
    pub unit_m_s2: f64,
    /// Its unit's name ("g").
    pub unit: &'a str,
    /// What it is (file and channel).
    pub label: &'a str,
}

/// Compares `m` with `model`'s simulated sensor signal (`sensor`, with the default noise floor
/// where it adds none: [`Sensor::for_diagnosis`]) at the same speed (settle 0.5 s, then as long
/// as the record, at most `max_record_s`), fault frequencies `freqs`.
pub fn compare(
    m: MeasuredInput<'_>,
    model: &Arc<BearingModel>,
    sensor: &Sensor,
    freqs: &CharacteristicFrequencies,
    cfg: &DiagnoseConfig,
    max_record_s: f64,
    cancel: Option<&AtomicBool>,
) -> Result<Comparison, AnalysisError> {
    let measured_diag = diagnose(m.samples, m.fs_hz, m.rpm, freqs, cfg)?;
    let duration = (m.samples.len() as f64 / m.fs_hz).min(max_record_s);
    // The simulated side is diagnosed too, so it goes through a chain with a noise floor.
    let (sensor, note) = sensor.for_diagnosis();
    let sim: SensorSignal = sensor_signal(model, &sensor, m.rpm, 0.5, duration, cancel)?;
    let scale = 1.0 / m.unit_m_s2;
    let sim_x: Vec<f64> = sim.samples_m_s2.iter().map(|v| v * scale).collect();
    let simulated_diag = diagnose(&sim_x, sim.fs_hz, m.rpm, freqs, cfg)?;
    let fmax = 0.5 * m.fs_hz.min(sim.fs_hz);
    Ok(Comparison {
        measured: Side {
            label: m.label.to_string(),
            spectrum: amplitude_spectrum(m.samples, m.fs_hz, fmax),
            diagnosis: measured_diag,
        },
        simulated: Side {
            label: match note {
                Some(n) => format!("simulated ({}); {n}", sim.describe()),
                None => format!("simulated ({})", sim.describe()),
            },
            spectrum: amplitude_spectrum(&sim_x, sim.fs_hz, fmax),
            diagnosis: simulated_diag,
        },
        unit: m.unit.to_string(),
        rpm: m.rpm,
    })
}

/// `s` read at `freq_hz` by linear interpolation (0 outside it).
pub fn value_at(s: &Spectrum, freq_hz: f64) -> f64 {
    let res = s.resolution_hz();
    if s.amplitude.is_empty() || !(res > 0.0) || freq_hz < 0.0 {
        return 0.0;
    }
    let x = freq_hz / res;
    let k = x.floor() as usize;
    if k + 1 >= s.amplitude.len() {
        return if k < s.amplitude.len() {
            s.amplitude[k]
        } else {
            0.0
        };
    }
    let u = x - k as f64;
    s.amplitude[k] * (1.0 - u) + s.amplitude[k + 1] * u
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// A sine of amplitude A reads A at its frequency (Hann, a line on a bin), and
    /// interpolation between bins is linear.
    #[test]
    fn amplitude_spectrum_is_calibrated() {
        let fs = 12_000.0;
        let x: Vec<f64> = (0..120_000)
            .map(|i| 0.3 * (TAU * 250.0 * i as f64 / fs).sin())
            .collect();
        let s = amplitude_spectrum(&x, fs, 1000.0);
        assert!((s.resolution_hz() - 0.5).abs() < 1e-12);
        assert!((value_at(&s, 250.0) / 0.3 - 1.0).abs() < 1e-3);
        let mid = value_at(&s, 250.25);
        assert!((mid - 0.5 * (value_at(&s, 250.0) + value_at(&s, 250.5))).abs() < 1e-12);
    }
}
