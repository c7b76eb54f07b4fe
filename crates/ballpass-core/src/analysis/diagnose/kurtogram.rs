//! The band the fault's impacts ring in, found by the kurtogram (spectral kurtosis over a
//! dyadic tree of bands), and the complex envelope of a band; Welch's averaged spectrum.

use super::*;

/// The complex envelope of [`lo_hz`, `hi_hz`] cut from the record's spectrum `spec` (bin width
/// `df`), shifted to 0 Hz and sampled at `oversample` times the band's width.
pub(super) fn complex_envelope(
    spec: &[Complex<f64>],
    df: f64,
    lo_hz: f64,
    hi_hz: f64,
    oversample: usize,
    planner: &mut FftPlanner<f64>,
) -> Vec<Complex<f64>> {
    let n = spec.len();
    let half = n.div_ceil(2); // bins 1..half are the positive frequencies
    let k_lo = ((lo_hz / df).ceil() as usize).clamp(1, half);
    let k_hi = ((hi_hz / df).ceil() as usize).clamp(k_lo + 1, half.max(k_lo + 1));
    let m = (k_hi - k_lo).max(2) * oversample;
    let mut buf = vec![Complex::new(0.0, 0.0); m];
    for (i, k) in (k_lo..k_hi.min(n)).enumerate() {
        buf[i] = spec[k];
    }
    planner.plan_fft_inverse(m).process(&mut buf);
    // Scaled so that |c| is the band-passed signal's envelope: 2/n (one-sided, doubled).
    let s = 2.0 / n as f64;
    buf.iter_mut().for_each(|z| *z *= s);
    buf
}

/// K = ⟨|c|⁴⟩/⟨|c|²⟩² − 2.
pub(super) fn kurtosis(c: &[Complex<f64>]) -> f64 {
    let (mut s2, mut s4) = (0.0, 0.0);
    for z in c {
        let p = z.norm_sqr();
        s2 += p;
        s4 += p * p;
    }
    let m = c.len() as f64;
    if s2 > 0.0 {
        (s4 / m) / (s2 / m).powi(2) - 2.0
    } else {
        0.0
    }
}

/// The 1/3-binary kurtogram up to `max_level`, and the band of highest kurtosis among those at
/// least `min_band_hz` wide.
pub(super) fn kurtogram(
    spec: &[Complex<f64>],
    df: f64,
    nyquist: f64,
    max_level: u32,
    min_band_hz: f64,
    planner: &mut FftPlanner<f64>,
) -> (Band, Vec<Level>) {
    let mut levels = Vec::new();
    let mut best: Option<Band> = None;
    let mut split = |level: f64, nb: usize, levels: &mut Vec<Level>| {
        let w = nyquist / nb as f64;
        let eligible = w >= min_band_hz * (1.0 - 1e-9);
        let kurt: Vec<f64> = (0..nb)
            .map(|b| {
                let (lo, hi) = (b as f64 * w, (b + 1) as f64 * w);
                let c = complex_envelope(spec, df, lo, hi, 1, planner);
                let k = kurtosis(&c);
                if eligible && best.is_none_or(|bb| k > bb.kurtosis) {
                    best = Some(Band {
                        level,
                        lo_hz: lo,
                        hi_hz: hi,
                        kurtosis: k,
                    });
                }
                k
            })
            .collect();
        levels.push(Level {
            level,
            band_width_hz: w,
            kurtosis: kurt,
            eligible,
        });
    };
    split(0.0, 1, &mut levels);
    for k in 1..=max_level {
        split(k as f64, 1 << k, &mut levels);
        if k < max_level {
            split(k as f64 + 0.6, 3 << (k - 1), &mut levels);
        }
    }
    let band = best.unwrap_or(Band {
        level: 0.0,
        lo_hz: 0.0,
        hi_hz: nyquist,
        kurtosis: levels
            .first()
            .and_then(|l| l.kurtosis.first().copied())
            .unwrap_or(0.0),
    });
    (band, levels)
}

/// Welch's averaged amplitude spectrum of `x` (Hann segments of `segment_s`, half overlap,
/// each segment's mean removed) up to `max_freq_hz`.
pub fn welch(
    x: &[f64],
    dt_s: f64,
    segment_s: f64,
    max_freq_hz: f64,
    planner: &mut FftPlanner<f64>,
) -> Spectrum {
    let n = x.len();
    let l = ((segment_s / dt_s).round() as usize).clamp(8, n.max(8));
    if n < l {
        return Spectrum::default();
    }
    let w = Window::Hann.coefficients(l);
    let wsum: f64 = w.iter().sum();
    let fft = planner.plan_fft_forward(l);
    let df = 1.0 / (l as f64 * dt_s);
    let kmax = ((max_freq_hz / df).floor() as usize).min(l / 2);
    let mut power = vec![0.0; kmax + 1];
    let step = (l / 2).max(1);
    let mut count = 0usize;
    let mut buf = vec![Complex::new(0.0, 0.0); l];
    let mut start = 0;
    while start + l <= n {
        let seg = &x[start..start + l];
        let mean = seg.iter().sum::<f64>() / l as f64;
        for ((b, &v), &wi) in buf.iter_mut().zip(seg).zip(&w) {
            *b = Complex::new((v - mean) * wi, 0.0);
        }
        fft.process(&mut buf);
        for (p, b) in power.iter_mut().zip(&buf) {
            *p += b.norm_sqr();
        }
        count += 1;
        start += step;
    }
    let scale = 2.0 / wsum;
    Spectrum {
        freq_hz: (0..=kmax).map(|k| k as f64 * df).collect(),
        amplitude: power
            .iter()
            .enumerate()
            .map(|(k, p)| (p / count as f64).sqrt() * if k == 0 { 1.0 } else { scale })
            .collect(),
    }
}

/// The `n` eligible bands of highest kurtosis, none overlapping a band of higher kurtosis by
/// more than half of the narrower.
pub(super) fn ranked_bands(levels: &[Level], n: usize) -> Vec<Band> {
    let mut all: Vec<Band> = levels
        .iter()
        .filter(|l| l.eligible)
        .flat_map(|l| {
            l.kurtosis.iter().enumerate().map(move |(b, &k)| Band {
                level: l.level,
                lo_hz: b as f64 * l.band_width_hz,
                hi_hz: (b + 1) as f64 * l.band_width_hz,
                kurtosis: k,
            })
        })
        .collect();
    all.sort_by(|a, b| b.kurtosis.total_cmp(&a.kurtosis));
    let mut out: Vec<Band> = Vec::new();
    for b in all {
        if out.len() >= n {
            break;
        }
        let clash = out.iter().any(|o| {
            let overlap = (o.hi_hz.min(b.hi_hz) - o.lo_hz.max(b.lo_hz)).max(0.0);
            overlap > 0.5 * (o.hi_hz - o.lo_hz).min(b.hi_hz - b.lo_hz)
        });
        if !clash {
            out.push(b);
        }
    }
    out
}

/// The spectrum with every bin's magnitude set to one (cepstral pre-whitening: the real
/// cepstrum's every quefrency but zero removed: Randall & Sawalhi 2011; Borghesani et al. 2013), the phase kept.
pub(super) fn whiten(spec: &[Complex<f64>]) -> Vec<Complex<f64>> {
    spec.iter()
        .map(|z| {
            let m = z.norm();
            if m > 0.0 {
                z / m
            } else {
                Complex::new(0.0, 0.0)
            }
        })
        .collect()
}
