//! Windowed amplitude spectra with rustfft, calibrated so that a sine of amplitude A reads A.
//!
//! For a record x_n, n = 0..N−1, window w_n and DFT X_k = Σ w_n x_n e^{−2πi kn/N}, the one-sided
//! amplitude is A_k = 2|X_k| / Σw_n for 0 < k < N/2 and |X_k| / Σw_n at k = 0 and k = N/2: a sine
//! of amplitude A at a bin frequency reads exactly A whatever the window (the window's coherent
//! gain Σw/N is divided out). Between bins a Hann window reads up to 15 % low (scalloping); where
//! the frequency is known (the BPF), [`amplitude_at`] evaluates the DFT at that exact frequency
//! instead, which has no scalloping loss.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

use crate::physics::modal::Xy;

/// Window applied before the FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Window {
    /// No window (w = 1): exact Parseval relation, most leakage.
    Rectangular,
    /// Hann, w_n = sin²(πn/N): the default; leakage falls as 1/f³.
    #[default]
    Hann,
}

impl Window {
    /// w_n for a record of `n` samples (periodic form).
    pub fn coefficients(self, n: usize) -> Vec<f64> {
        match self {
            Window::Rectangular => vec![1.0; n],
            Window::Hann => (0..n)
                .map(|i| {
                    let s = (PI * i as f64 / n as f64).sin();
                    s * s
                })
                .collect(),
        }
    }
}

/// A one-sided amplitude spectrum.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Spectrum {
    /// Bin frequencies, Hz (k / (N dt)).
    pub freq_hz: Vec<f64>,
    /// Amplitude per bin, in the signal's unit (m for displacement).
    pub amplitude: Vec<f64>,
}

impl Spectrum {
    /// Bin spacing, Hz.
    pub fn resolution_hz(&self) -> f64 {
        if self.freq_hz.len() > 1 {
            self.freq_hz[1] - self.freq_hz[0]
        } else {
            0.0
        }
    }

    /// The largest bin in [lo, hi] Hz, its frequency refined by a parabola through the log
    /// amplitudes of it and its neighbours (exact for a Gaussian peak; for Hann the bias is below
    /// 2 % of a bin). Returns (frequency Hz, amplitude of the bin).
    pub fn peak_in(&self, lo_hz: f64, hi_hz: f64) -> Option<(f64, f64)> {
        let mut best: Option<usize> = None;
        for (i, (&f, &a)) in self.freq_hz.iter().zip(&self.amplitude).enumerate() {
            if f < lo_hz || f > hi_hz {
                continue;
            }
            if best.is_none_or(|b| a > self.amplitude[b]) {
                best = Some(i);
            }
        }
        let i = best?;
        let a = self.amplitude[i];
        if i == 0 || i + 1 >= self.amplitude.len() {
            return Some((self.freq_hz[i], a));
        }
        let (l, c, r) = (
            self.amplitude[i - 1].max(1e-300).ln(),
            a.max(1e-300).ln(),
            self.amplitude[i + 1].max(1e-300).ln(),
        );
        let denom = l - 2.0 * c + r;
        let offset = if denom < 0.0 {
            (0.5 * (l - r) / denom).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        Some((self.freq_hz[i] + offset * self.resolution_hz(), a))
    }

    /// Amplitude of the bin nearest `freq_hz`.
    pub fn at(&self, freq_hz: f64) -> f64 {
        let df = self.resolution_hz();
        if df <= 0.0 {
            return 0.0;
        }
        let i = (freq_hz / df).round();
        if i < 0.0 {
            return 0.0;
        }
        self.amplitude.get(i as usize).copied().unwrap_or(0.0)
    }
}

/// The x and y amplitude spectra of one record at one shaft speed, on a uniform grid from 0 Hz,
/// with the amplitude at exactly the BPF. The one spectrum type of the live spectrum, the
/// waterfall's rows, a sweep's points and a run-up's frames.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct SpeedSpectrum {
    /// Shaft speed, rpm (at the end of the record, or at a run-up frame's centre).
    pub rpm: f64,
    /// Ball pass frequency at that speed, Hz.
    pub bpf_hz: f64,
    /// Simulated time of the record (its end; a run-up frame's centre from the ramp's start), s.
    pub time_s: f64,
    /// Bin spacing, Hz; bin k is at k · resolution_hz.
    pub resolution_hz: f64,
    /// Amplitude of x per bin, m.
    pub x_m: Vec<f64>,
    /// Amplitude of y per bin, m.
    pub y_m: Vec<f64>,
    /// Amplitude at exactly the BPF (no scalloping loss), m.
    pub amplitude_at_bpf_m: Xy,
}

impl SpeedSpectrum {
    /// The Hann spectra of the records `x_m`, `y_m` sampled every `dt_s` (means removed) up to
    /// `max_freq_hz`, and their amplitude at `bpf_hz`.
    #[allow(clippy::too_many_arguments)]
    pub fn analyse(
        analyzer: &mut SpectrumAnalyzer,
        x_m: &[f64],
        y_m: &[f64],
        dt_s: f64,
        rpm: f64,
        bpf_hz: f64,
        time_s: f64,
        max_freq_hz: f64,
    ) -> Self {
        let sx = analyzer.amplitude_spectrum(x_m, dt_s, Window::Hann, true, Some(max_freq_hz));
        let sy = analyzer.amplitude_spectrum(y_m, dt_s, Window::Hann, true, Some(max_freq_hz));
        Self {
            rpm,
            bpf_hz,
            time_s,
            resolution_hz: sx.resolution_hz(),
            x_m: sx.amplitude,
            y_m: sy.amplitude,
            amplitude_at_bpf_m: Xy {
                x: amplitude_at(x_m, dt_s, bpf_hz, Window::Hann),
                y: amplitude_at(y_m, dt_s, bpf_hz, Window::Hann),
            },
        }
    }

    /// Number of bins.
    pub fn len(&self) -> usize {
        self.x_m.len()
    }

    /// Whether there are no bins.
    pub fn is_empty(&self) -> bool {
        self.x_m.is_empty()
    }

    /// Frequency of bin `k`, Hz.
    pub fn freq_hz(&self, k: usize) -> f64 {
        k as f64 * self.resolution_hz
    }

    /// The highest bin's frequency, Hz.
    pub fn max_freq_hz(&self) -> f64 {
        self.freq_hz(self.len().saturating_sub(1))
    }

    /// Whether `other` is on the same frequency grid.
    pub fn same_grid(&self, other: &SpeedSpectrum) -> bool {
        self.len() == other.len() && self.resolution_hz == other.resolution_hz
    }

    /// Frequency of the strongest line of x above 5 Hz, Hz.
    pub fn strongest_x_hz(&self) -> Option<f64> {
        self.x_m
            .iter()
            .enumerate()
            .filter(|(k, _)| self.freq_hz(*k) > 5.0)
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, _)| self.freq_hz(k))
    }

    /// This spectrum on the grid of `grid` (`len` bins of `resolution_hz`): each target bin takes
    /// the largest source bin within half a target bin of it (or the nearest source bin when the
    /// source is coarser), so that lines keep their amplitude.
    pub fn resampled(&self, resolution_hz: f64, len: usize) -> Self {
        let from = if self.resolution_hz > 0.0 {
            self.resolution_hz
        } else {
            1.0
        };
        let to = if resolution_hz > 0.0 {
            resolution_hz
        } else {
            1.0
        };
        let resample = |values: &[f64]| -> Vec<f64> {
            (0..len)
                .map(|k| {
                    let f = k as f64 * to;
                    let lo = ((f - 0.5 * to) / from).ceil().max(0.0) as usize;
                    let hi = ((f + 0.5 * to) / from).floor().max(0.0) as usize;
                    let hi = hi.min(values.len().saturating_sub(1));
                    if lo <= hi {
                        values[lo..=hi].iter().copied().fold(0.0, f64::max)
                    } else {
                        let i = ((f / from).round().max(0.0) as usize)
                            .min(values.len().saturating_sub(1));
                        values.get(i).copied().unwrap_or(0.0)
                    }
                })
                .collect()
        };
        Self {
            resolution_hz,
            x_m: resample(&self.x_m),
            y_m: resample(&self.y_m),
            ..self.clone()
        }
    }
}

/// The speeds at which the amplitude at the BPF peaks in x and in y, and those peaks, m, over
/// spectra in speed (or time) order; zeros when there are none.
pub fn peak_at_bpf(spectra: &[SpeedSpectrum]) -> (Xy, Xy) {
    let arg = |f: &dyn Fn(&SpeedSpectrum) -> f64| {
        spectra
            .iter()
            .max_by(|a, b| f(a).total_cmp(&f(b)))
            .map(|p| (p.rpm, f(p)))
            .unwrap_or((0.0, 0.0))
    };
    let (rx, ax) = arg(&|p| p.amplitude_at_bpf_m.x);
    let (ry, ay) = arg(&|p| p.amplitude_at_bpf_m.y);
    (Xy { x: rx, y: ry }, Xy { x: ax, y: ay })
}

/// Holds FFT plans and buffers between calls (the app computes a spectrum every frame).
pub struct SpectrumAnalyzer {
    planner: FftPlanner<f64>,
    plan: Option<(usize, Arc<dyn Fft<f64>>)>,
    window: Option<(usize, Window, Vec<f64>)>,
    buffer: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl Default for SpectrumAnalyzer {
    fn default() -> Self {
        Self::new()
    }
}

impl std::fmt::Debug for SpectrumAnalyzer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("SpectrumAnalyzer")
    }
}

impl SpectrumAnalyzer {
    /// An analyzer with no plans yet.
    pub fn new() -> Self {
        Self {
            planner: FftPlanner::new(),
            plan: None,
            window: None,
            buffer: Vec::new(),
            scratch: Vec::new(),
        }
    }

    fn plan(&mut self, n: usize) -> Arc<dyn Fft<f64>> {
        match &self.plan {
            Some((m, p)) if *m == n => Arc::clone(p),
            _ => {
                // A planner keeps every plan it has made, and a live spectrum filling its window
                // asks for a new length each time (found by the soak run: 0.5–1 MB of plans in
                // a 2.5 MB heap): one plan is kept, the planner starts afresh.
                self.planner = FftPlanner::new();
                let p = self.planner.plan_fft_forward(n);
                self.plan = Some((n, Arc::clone(&p)));
                p
            }
        }
    }

    fn window(&mut self, n: usize, w: Window) -> &[f64] {
        let fresh = !matches!(&self.window, Some((m, ww, _)) if *m == n && *ww == w);
        if fresh {
            self.window = Some((n, w, w.coefficients(n)));
        }
        match &self.window {
            Some((_, _, c)) => c,
            None => &[],
        }
    }

    /// The one-sided amplitude spectrum of `signal` sampled every `dt_s`, up to `max_freq_hz`
    /// (all bins when `None`). With `remove_mean`, the record's mean (the static deflection) is
    /// subtracted first so that its leakage does not hide the vibration.
    pub fn amplitude_spectrum(
        &mut self,
        signal: &[f64],
        dt_s: f64,
        window: Window,
        remove_mean: bool,
        max_freq_hz: Option<f64>,
    ) -> Spectrum {
        let n = signal.len();
        if n < 2 || !(dt_s > 0.0) {
            return Spectrum::default();
        }
        let mean = if remove_mean {
            signal.iter().sum::<f64>() / n as f64
        } else {
            0.0
        };
        let plan = self.plan(n);
        let w: Vec<f64> = self.window(n, window).to_vec();
        let wsum: f64 = w.iter().sum();
        self.buffer.clear();
        self.buffer.extend(
            signal
                .iter()
                .zip(&w)
                .map(|(&x, &wi)| Complex::new((x - mean) * wi, 0.0)),
        );
        let scratch_len = plan.get_inplace_scratch_len();
        if self.scratch.len() < scratch_len {
            self.scratch.resize(scratch_len, Complex::new(0.0, 0.0));
        }
        plan.process_with_scratch(&mut self.buffer, &mut self.scratch[..scratch_len]);
        let df = 1.0 / (n as f64 * dt_s);
        let half = n / 2;
        let kmax = match max_freq_hz {
            Some(f) => ((f / df).floor() as usize).min(half),
            None => half,
        };
        let mut out = Spectrum {
            freq_hz: Vec::with_capacity(kmax + 1),
            amplitude: Vec::with_capacity(kmax + 1),
        };
        for k in 0..=kmax {
            let unpaired = k == 0 || (n.is_multiple_of(2) && k == half);
            let scale = if unpaired { 1.0 } else { 2.0 } / wsum;
            out.freq_hz.push(k as f64 * df);
            out.amplitude.push(self.buffer[k].norm() * scale);
        }
        out
    }
}

/// Amplitude of `signal` at exactly `freq_hz`: the windowed DFT evaluated at that frequency,
/// 2|Σ w_n (x_n − x̄) e^{−2πi f n dt}| / Σ w_n. No scalloping loss; leakage from other lines as for
/// the window.
pub fn amplitude_at(signal: &[f64], dt_s: f64, freq_hz: f64, window: Window) -> f64 {
    let n = signal.len();
    if n < 2 {
        return 0.0;
    }
    let mean = signal.iter().sum::<f64>() / n as f64;
    let w = window.coefficients(n);
    let step = Complex::from_polar(1.0, -TAU * freq_hz * dt_s);
    let mut rot = Complex::new(1.0, 0.0);
    let mut acc = Complex::new(0.0, 0.0);
    let mut wsum = 0.0;
    for (i, (&x, &wi)) in signal.iter().zip(&w).enumerate() {
        acc += rot * ((x - mean) * wi);
        wsum += wi;
        rot *= step;
        if i % 1024 == 1023 {
            rot /= rot.norm();
        }
    }
    2.0 * acc.norm() / wsum
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(a: f64, f: f64, dt: f64, n: usize, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|i| a * (TAU * f * i as f64 * dt + phase).sin())
            .collect()
    }

    /// A pure sine on a bin reads its amplitude exactly (rounding: 1e-9 relative) and its
    /// frequency to within a bin, for both windows.
    #[test]
    fn pure_sine_on_a_bin() {
        let dt = 1e-4;
        let n = 10_000; // 1 Hz bins
        let x = sine(3e-6, 212.0, dt, n, 0.3);
        let mut an = SpectrumAnalyzer::new();
        for w in [Window::Rectangular, Window::Hann] {
            let s = an.amplitude_spectrum(&x, dt, w, true, Some(1000.0));
            let (f, a) = s.peak_in(1.0, 1000.0).expect("peak");
            assert!((f - 212.0).abs() < s.resolution_hz(), "{w:?}: f = {f}");
            assert!((a / 3e-6 - 1.0).abs() < 1e-9, "{w:?}: a = {a}");
        }
    }

    /// Between bins (212.4 Hz with 1 Hz bins): the peak frequency is found within a bin, the
    /// refined frequency within 0.05 bin, and `amplitude_at` recovers the amplitude within 0.1 %
    /// (the residual is the Hann window's leakage from the negative-frequency image, about
    /// 1/(π² f T)² here).
    #[test]
    fn sine_between_bins() {
        let dt = 1e-4;
        let n = 10_000;
        let x = sine(1.0, 212.4, dt, n, 1.0);
        let mut an = SpectrumAnalyzer::new();
        let s = an.amplitude_spectrum(&x, dt, Window::Hann, true, None);
        let (f, _) = s.peak_in(100.0, 400.0).expect("peak");
        assert!((f - 212.4).abs() < 0.05, "refined f = {f}");
        let a = amplitude_at(&x, dt, 212.4, Window::Hann);
        assert!((a - 1.0).abs() < 1e-3, "a = {a}");
    }

    /// Parseval's relation with the rectangular window and the calibration above:
    /// mean(x²) = A_0² + Σ_{0<k<N/2} A_k²/2 + A_{N/2}² for even N. Random-looking data (a
    /// deterministic LCG) exercise every bin; the identity is exact, so the tolerance is rounding.
    #[test]
    fn parseval() {
        let n = 4096;
        let mut state: u64 = 12345;
        let x: Vec<f64> = (0..n)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.3
            })
            .collect();
        let mean_sq = x.iter().map(|v| v * v).sum::<f64>() / n as f64;
        let mut an = SpectrumAnalyzer::new();
        let s = an.amplitude_spectrum(&x, 1e-3, Window::Rectangular, false, None);
        let last = s.amplitude.len() - 1;
        let sum: f64 = s
            .amplitude
            .iter()
            .enumerate()
            .map(|(k, a)| {
                if k == 0 || k == last {
                    a * a
                } else {
                    a * a / 2.0
                }
            })
            .sum();
        assert!((sum / mean_sq - 1.0).abs() < 1e-10, "{sum} vs {mean_sq}");
    }

    /// A spectrum on 2.5 Hz bins resampled onto 1 Hz bins keeps its line's amplitude.
    #[test]
    fn resampling_keeps_lines() {
        let mut a = vec![0.0; 41];
        a[20] = 7.0; // 50 Hz
        let s = SpeedSpectrum {
            resolution_hz: 2.5,
            x_m: a.clone(),
            y_m: a,
            ..Default::default()
        };
        let r = s.resampled(1.0, 101);
        assert_eq!(r.len(), 101);
        assert_eq!(r.x_m[50], 7.0);
        assert_eq!(r.x_m[45], 0.0);
    }

    /// Two tones are separated and read at their amplitudes (Hann leakage between lines 100 bins
    /// apart is below 1e-6 of the larger).
    #[test]
    fn two_tones() {
        let dt = 1e-4;
        let n = 10_000;
        let x: Vec<f64> = sine(2.0, 100.0, dt, n, 0.0)
            .iter()
            .zip(sine(0.5, 200.0, dt, n, 0.7))
            .map(|(a, b)| a + b)
            .collect();
        let mut an = SpectrumAnalyzer::new();
        let s = an.amplitude_spectrum(&x, dt, Window::Hann, true, Some(500.0));
        assert!((s.at(100.0) - 2.0).abs() < 1e-6);
        assert!((s.at(200.0) - 0.5).abs() < 1e-6);
        assert!(s.at(150.0) < 1e-6);
    }
}
