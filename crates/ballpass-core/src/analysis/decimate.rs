//! Anti-aliased decimation, so that a record's memory follows the analysis bandwidth rather than
//! the number of RK4 steps: a linear-phase FIR low-pass (a Kaiser-windowed sinc, Kaiser 1974;
//! Oppenheim & Schafer, Discrete-Time Signal Processing, §7.6) applied while the samples stream
//! in, one output kept every R inputs (a polyphase decimator computes only those outputs).
//!
//! For a bandwidth B (the highest frequency analysed) the factor is R = ⌊f_s / (4B)⌋, so the
//! output rate f_s/R is at least 4B. The filter passes [0, B] and stops from f_s/R − B, the
//! lowest frequency that would alias into [0, B]; the cut-off is midway. The Kaiser window is
//! designed for 100 dB: passband ripple and stopband leakage below 1e-5, far below the
//! amplitudes the analyses read. R = 1 (a bandwidth above f_s/8) passes the samples unchanged.

use std::f64::consts::PI;
use std::sync::Arc;

/// Stopband attenuation of the design, dB (ripple 10^(−100/20) = 1e-5).
pub const ATTENUATION_DB: f64 = 100.0;

/// The decimation factor for input interval `dt_s` and bandwidth `bandwidth_hz`.
pub fn factor_for(dt_s: f64, bandwidth_hz: f64) -> usize {
    if !(dt_s > 0.0 && bandwidth_hz > 0.0) {
        return 1;
    }
    let r = (1.0 / (dt_s * 4.0 * bandwidth_hz)).floor();
    if r.is_finite() && r >= 2.0 {
        r.min(1e9) as usize
    } else {
        1
    }
}

/// I₀, the modified Bessel function of the first kind of order 0, by its power series (it
/// converges for every argument; 1e-17 relative within 60 terms for x ≤ 30).
pub(crate) fn bessel_i0(x: f64) -> f64 {
    let q = 0.25 * x * x;
    let mut term = 1.0;
    let mut sum = 1.0;
    for k in 1..200 {
        term *= q / (k * k) as f64;
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

/// The low-pass taps for factor `r` and bandwidth `bandwidth_hz` at interval `dt_s`, DC gain 1.
pub fn design_taps(r: usize, dt_s: f64, bandwidth_hz: f64) -> Vec<f64> {
    let fs = 1.0 / dt_s;
    let fs_out = fs / r as f64;
    let f_stop = fs_out - bandwidth_hz;
    let fc = 0.5 * (bandwidth_hz + f_stop);
    // Kaiser's formulas: β for the attenuation, length for the transition width.
    let a = ATTENUATION_DB;
    let beta = 0.1102 * (a - 8.7);
    let transition = 2.0 * PI * (f_stop - bandwidth_hz) / fs;
    let mut n = ((a - 8.0) / (2.285 * transition)).ceil() as usize + 1;
    if n.is_multiple_of(2) {
        n += 1;
    }
    let m = (n - 1) as f64;
    let i0b = bessel_i0(beta);
    let mut taps: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 - 0.5 * m;
            let sinc = if t == 0.0 {
                2.0 * fc / fs
            } else {
                (2.0 * PI * fc / fs * t).sin() / (PI * t)
            };
            let u = 2.0 * i as f64 / m - 1.0;
            let w = bessel_i0(beta * (1.0 - u * u).max(0.0).sqrt()) / i0b;
            sinc * w
        })
        .collect();
    let sum: f64 = taps.iter().sum();
    taps.iter_mut().for_each(|t| *t /= sum);
    taps
}

/// A streaming decimator of one signal.
#[derive(Debug, Clone)]
pub struct Decimator {
    factor: usize,
    taps: Arc<[f64]>,
    ring: DelayLine<f64>,
}

/// The delay line of a decimator (of single values or of lane arrays): the last n inputs,
/// stored twice (at i and i + n) so that the window is always one contiguous slice, and the
/// count that says when an output is due (every R inputs once full).
#[derive(Debug, Clone)]
struct DelayLine<T> {
    data: Vec<T>,
    pos: usize,
    filled: usize,
    phase: usize,
}

impl<T: Copy> DelayLine<T> {
    fn new(n: usize, zero: T) -> Self {
        Self {
            data: vec![zero; 2 * n],
            pos: 0,
            filled: 0,
            phase: 0,
        }
    }

    /// Takes one input; every `factor` inputs once full, the window of the last n inputs,
    /// oldest first.
    #[inline]
    fn push(&mut self, x: T, factor: usize) -> Option<&[T]> {
        let n = self.data.len() / 2;
        self.data[self.pos] = x;
        self.data[self.pos + n] = x;
        self.pos += 1;
        if self.pos == n {
            self.pos = 0;
        }
        if self.filled < n {
            self.filled += 1;
            if self.filled < n {
                return None;
            }
            self.phase = 0;
        }
        let out = self.phase == 0;
        self.phase += 1;
        if self.phase == factor {
            self.phase = 0;
        }
        // The oldest input sits at `pos`, the newest at pos + n − 1.
        out.then(|| &self.data[self.pos..self.pos + n])
    }
}

impl Decimator {
    /// For input interval `dt_s`, keeping content up to `bandwidth_hz`.
    pub fn for_bandwidth(dt_s: f64, bandwidth_hz: f64) -> Self {
        let r = factor_for(dt_s, bandwidth_hz);
        let taps: Arc<[f64]> = if r == 1 {
            Arc::from(vec![1.0])
        } else {
            Arc::from(design_taps(r, dt_s, bandwidth_hz))
        };
        Self::with_taps(r, taps)
    }

    /// A decimator by factor `r` (≥ 1) passing content up to `bandwidth_hz`, which must lie
    /// below a quarter of the output rate for the design to hold; the identity for r = 1.
    pub fn with_factor(r: usize, dt_s: f64, bandwidth_hz: f64) -> Self {
        let r = r.max(1);
        let taps: Arc<[f64]> = if r == 1 {
            Arc::from(vec![1.0])
        } else {
            Arc::from(design_taps(r, dt_s, bandwidth_hz))
        };
        Self::with_taps(r, taps)
    }

    /// Another decimator with the same design (for a second channel).
    pub fn with_taps(factor: usize, taps: Arc<[f64]>) -> Self {
        Self {
            factor,
            ring: DelayLine::new(taps.len(), 0.0),
            taps,
        }
    }

    /// A fresh decimator of the same design.
    pub fn fresh(&self) -> Self {
        Self::with_taps(self.factor, Arc::clone(&self.taps))
    }

    /// The factor R.
    pub fn factor(&self) -> usize {
        self.factor
    }

    /// The number of taps (inputs needed before the first output).
    pub fn len(&self) -> usize {
        self.taps.len()
    }

    /// Whether the filter is the identity (R = 1).
    pub fn is_identity(&self) -> bool {
        self.factor == 1
    }

    /// Never empty: at least one tap.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Takes one input; returns an output every R inputs once the delay line is full.
    #[inline]
    pub fn push(&mut self, x: f64) -> Option<f64> {
        if self.factor == 1 {
            return Some(x);
        }
        // (The taps are symmetric: the window's order does not matter to them.)
        let taps = &self.taps;
        self.ring
            .push(x, self.factor)
            .map(|w| w.iter().zip(taps.iter()).map(|(a, b)| a * b).sum())
    }
}

/// [`Decimator`] for W signals sampled together (the lanes of a batched run): one delay line of
/// lane arrays, the outputs of all lanes computed at once. Each lane's output is summed in the
/// same order as [`Decimator::push`] sums, so it is that decimator's output to the bit.
#[derive(Debug, Clone)]
pub struct LaneDecimator<const W: usize> {
    factor: usize,
    taps: Arc<[f64]>,
    ring: DelayLine<[f64; W]>,
}

impl<const W: usize> LaneDecimator<W> {
    /// The design of `d` for W signals.
    pub fn like(d: &Decimator) -> Self {
        Self {
            factor: d.factor,
            taps: Arc::clone(&d.taps),
            ring: DelayLine::new(d.taps.len(), [0.0; W]),
        }
    }

    /// Takes one input per lane; returns one output per lane every R inputs once the delay line
    /// is full.
    #[inline]
    pub fn push(&mut self, x: &[f64; W]) -> Option<[f64; W]> {
        if self.factor == 1 {
            return Some(*x);
        }
        let taps = &self.taps;
        self.ring.push(*x, self.factor).map(|w| {
            // As `Iterator::sum` of f64 does: from -0.0, in order.
            let mut acc = [-0.0f64; W];
            for (a, &t) in w.iter().zip(taps.iter()) {
                for l in 0..W {
                    acc[l] += a[l] * t;
                }
            }
            acc
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::spectrum::{Window, amplitude_at};
    use std::f64::consts::TAU;

    fn run(d: &mut Decimator, f_hz: f64, dt: f64, n: usize) -> Vec<f64> {
        (0..n)
            .filter_map(|i| d.push((TAU * f_hz * i as f64 * dt).sin()))
            .collect()
    }

    /// The power series of I₀ against tabulated values (Abramowitz & Stegun, table 9.8):
    /// I₀(1) = 1.2660658777520082, I₀(10) = 2815.716628466254.
    #[test]
    fn bessel_i0_values() {
        assert!((bessel_i0(1.0) - 1.266_065_877_752_008_2).abs() < 1e-15);
        assert!((bessel_i0(10.0) / 2_815.716_628_466_254 - 1.0).abs() < 1e-14);
    }

    /// A line inside the band keeps its amplitude within the design's 1e-5 ripple (read by the
    /// exact-frequency DFT at the output rate), and a line that would alias into the band is
    /// attenuated below 1e-5.
    #[test]
    fn passes_the_band_and_stops_the_aliases() {
        let dt = 1e-5; // 100 kHz
        let bw = 1000.0;
        let mut d = Decimator::for_bandwidth(dt, bw);
        assert_eq!(d.factor(), 25);
        let n = 400_000; // 4 s
        let dt_out = dt * d.factor() as f64;
        for f in [10.0, 212.5, 700.0, 1000.0] {
            let y = run(&mut d.fresh(), f, dt, n);
            let a = amplitude_at(&y, dt_out, f, Window::Hann);
            assert!((a - 1.0).abs() < 2e-5, "{f} Hz: amplitude {a}");
        }
        // 3400 Hz aliases to 600 Hz at 4 kHz output.
        let y = run(&mut d, 3400.0, dt, n);
        let a = amplitude_at(&y, dt_out, 600.0, Window::Hann);
        assert!(a < 1e-5, "alias {a}");
    }

    #[test]
    fn identity_below_the_threshold() {
        let mut d = Decimator::for_bandwidth(1e-5, 20_000.0);
        assert!(d.is_identity());
        assert_eq!(d.push(3.5), Some(3.5));
    }
}
