//! The shaft speed read from the record itself: the harmonic comb of the shaft frequency in the
//! record's spectrum (every rotor shows 1×, 2×, 3× … f_s from residual unbalance and
//! misalignment, Randall 2011 ch. 2), searched within ±[`SEARCH`] of the speed given.

use super::*;

/// The relative range searched around the speed given (±5 %: the CWRU motors run between
/// 1720 and 1797 rpm, and a wrong load's speed is 1–4 % away).
pub const SEARCH: f64 = 0.05;

/// Shaft harmonics in the comb.
pub const HARMONICS: usize = 8;

/// What the record says of its shaft speed.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SpeedEstimate {
    /// The speed given (the file's RPM variable, or the user's), rpm.
    pub given_rpm: f64,
    /// The speed of the strongest comb, rpm.
    pub from_signal_rpm: f64,
    /// The comb's prominence, dB: the median over its harmonics of each one's highest bin
    /// within ±1 bin over the median within ±3 Hz (the median, so that two strong lines of
    /// another source cannot make a comb).
    pub prominence_db: f64,
    /// The same at the speed given, dB.
    pub given_prominence_db: f64,
    /// Whether the fault frequencies were computed at `from_signal_rpm`: its comb is clear (at
    /// least [`DiagnoseConfig::speed_comb_db`]), the speed given has none (below it), and the two
    /// differ by more than half the slip tolerance.
    pub used: bool,
}

/// The comb's mean prominence (dB) at shaft frequency `f_hz` in the amplitude spectrum `amp`
/// (bin width `df`).
pub(super) fn comb_db(amp: &[f64], df: f64, f_hz: f64) -> f64 {
    let w = ((3.0 / df).round() as usize).max(4);
    let mut around = Vec::with_capacity(2 * w + 1);
    let mut each = [0.0; HARMONICS];
    for (h, e) in each.iter_mut().enumerate() {
        let i = ((h + 1) as f64 * f_hz / df).round() as usize;
        if i + w >= amp.len() || i < w + 1 {
            return f64::NEG_INFINITY;
        }
        let peak = amp[i - 1..=i + 1].iter().copied().fold(0.0, f64::max);
        around.clear();
        around.extend_from_slice(&amp[i - w..=i + w]);
        around.sort_by(f64::total_cmp);
        let floor = around[around.len() / 2];
        *e = if floor > 0.0 && peak > 0.0 {
            20.0 * (peak / floor).log10()
        } else {
            0.0
        };
    }
    each.sort_by(f64::total_cmp);
    0.5 * (each[HARMONICS / 2 - 1] + each[HARMONICS / 2])
}

/// The shaft frequency of the strongest comb within ±[`SEARCH`] of `shaft_hz` in the
/// Hann-windowed spectrum of `samples` (mean `mean`; bin width `df`; the window keeps a strong
/// line's leakage from raising the floor of its neighbours), searched in steps of a fortieth
/// of a bin of the highest harmonic: (that frequency, its comb's prominence, the comb's at
/// `shaft_hz`), dB.
pub(super) fn estimate(
    samples: &[f64],
    mean: f64,
    df: f64,
    shaft_hz: f64,
    planner: &mut FftPlanner<f64>,
) -> (f64, f64, f64) {
    let n = samples.len();
    let w = Window::Hann.coefficients(n);
    let mut spec: Vec<Complex<f64>> = samples
        .iter()
        .zip(&w)
        .map(|(&x, &wi)| Complex::new((x - mean) * wi, 0.0))
        .collect();
    planner.plan_fft_forward(n).process(&mut spec);
    let half = n.div_ceil(2);
    let amp: Vec<f64> = spec[..half].iter().map(|z| z.norm()).collect();
    let step = df / (40.0 * HARMONICS as f64);
    let (lo, hi) = (shaft_hz * (1.0 - SEARCH), shaft_hz * (1.0 + SEARCH));
    let count = ((hi - lo) / step).ceil() as usize;
    // Coarse: every 8th step; then every step around the best.
    let mut best = (shaft_hz, f64::NEG_INFINITY);
    for k in (0..=count).step_by(8) {
        let f = lo + k as f64 * step;
        let c = comb_db(&amp, df, f);
        if c > best.1 {
            best = (f, c);
        }
    }
    let centre = best.0;
    for k in 0..=16 {
        let f = centre + (k as f64 - 8.0) * step;
        let c = comb_db(&amp, df, f);
        if c > best.1 {
            best = (f, c);
        }
    }
    (best.0, best.1, comb_db(&amp, df, shaft_hz))
}
