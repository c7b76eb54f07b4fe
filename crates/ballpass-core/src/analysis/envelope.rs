//! Envelope spectrum (amplitude demodulation), the standard tool for finding bearing faults
//! (Randall & Antoni 2011, Mech. Syst. Signal Process. 25:485): band-pass the signal around a
//! band the defect impacts excite, take the Hilbert envelope |x + i H[x]|, and look at the
//! envelope's spectrum, where the impact rate (BPFO, BPFI, 2·BSF) and its modulation (±f_s for an
//! inner-race defect turning through the load zone, ±FTF for a ball defect) appear as lines.
//!
//! The band-pass and the Hilbert transform are one FFT step: keep the positive-frequency bins
//! inside the band, doubled, zero the rest, and transform back; the magnitude of the result is
//! the envelope of the band-passed signal.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

use super::spectrum::{Spectrum, SpectrumAnalyzer, Window};

/// The acceleration of a sampled velocity by central differences (one-sided at the ends), in
/// the velocity's unit per second. Accelerometers measure this, and above the shaft's natural
/// frequencies it follows the contact force directly.
pub fn acceleration(velocity: &[f64], dt_s: f64) -> Vec<f64> {
    let n = velocity.len();
    if n < 2 {
        return vec![0.0; n];
    }
    (0..n)
        .map(|i| {
            if i == 0 {
                (velocity[1] - velocity[0]) / dt_s
            } else if i == n - 1 {
                (velocity[n - 1] - velocity[n - 2]) / dt_s
            } else {
                (velocity[i + 1] - velocity[i - 1]) / (2.0 * dt_s)
            }
        })
        .collect()
}

/// The Hilbert envelope of `signal` band-passed to [`band_lo_hz`, `band_hi_hz`].
pub fn envelope(signal: &[f64], dt_s: f64, band_lo_hz: f64, band_hi_hz: f64) -> Vec<f64> {
    let n = signal.len();
    if n < 4 {
        return vec![0.0; n];
    }
    let mut planner = FftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(n);
    let inv = planner.plan_fft_inverse(n);
    let mean = signal.iter().sum::<f64>() / n as f64;
    let mut buf: Vec<Complex<f64>> = signal
        .iter()
        .map(|&x| Complex::new(x - mean, 0.0))
        .collect();
    fwd.process(&mut buf);
    let df = 1.0 / (n as f64 * dt_s);
    for (k, c) in buf.iter_mut().enumerate() {
        let f = k as f64 * df;
        let positive = k > 0 && k < n.div_ceil(2);
        *c = if positive && f >= band_lo_hz && f <= band_hi_hz {
            *c * 2.0
        } else {
            Complex::new(0.0, 0.0)
        };
    }
    inv.process(&mut buf);
    let scale = 1.0 / n as f64;
    buf.iter().map(|c| c.norm() * scale).collect()
}

/// The amplitude spectrum of the envelope (mean removed, Hann), up to `max_freq_hz`.
pub fn envelope_spectrum(
    signal: &[f64],
    dt_s: f64,
    band_lo_hz: f64,
    band_hi_hz: f64,
    max_freq_hz: f64,
) -> Spectrum {
    let env = envelope(signal, dt_s, band_lo_hz, band_hi_hz);
    SpectrumAnalyzer::new().amplitude_spectrum(&env, dt_s, Window::Hann, true, Some(max_freq_hz))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// An amplitude-modulated carrier, (1 + m cos 2πf_m t) cos 2πf_c t, has the envelope
    /// 1 + m cos 2πf_m t: its envelope spectrum reads m at f_m (within 1 %: Hann on a bin is
    /// exact, the residual is the band edges' ripple).
    #[test]
    fn demodulates_an_am_signal() {
        let dt = 1e-4;
        let n = 20_000; // 2 s, 0.5 Hz bins
        let (fc, fm, m) = (2000.0, 37.0, 0.4);
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                (1.0 + m * (TAU * fm * t).cos()) * (TAU * fc * t).cos()
            })
            .collect();
        let s = envelope_spectrum(&x, dt, 1500.0, 2500.0, 200.0);
        let (f, a) = s.peak_in(5.0, 200.0).expect("peak");
        assert!((f - fm).abs() < s.resolution_hz(), "f = {f}");
        assert!((a / m - 1.0).abs() < 0.01, "a = {a}");
    }

    #[test]
    fn acceleration_of_a_ramp_is_constant() {
        let v: Vec<f64> = (0..10).map(|i| 3.0 * i as f64 * 0.01).collect();
        for a in acceleration(&v, 0.01) {
            assert!((a - 3.0).abs() < 1e-12);
        }
    }
}
