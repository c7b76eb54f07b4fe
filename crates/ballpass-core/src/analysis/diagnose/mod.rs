//! Bearing fault diagnosis of one vibration record: the demodulation band chosen by
//! the kurtogram, the squared envelope spectrum of that band, the fault lines searched in it
//! with a tolerance for slip, a score per fault and a verdict. The same function diagnoses a
//! measured record (the CWRU data) and a simulated one.
//!
//! **Band (the fast kurtogram, Antoni 2007, MSSP 21:108).** The spectral kurtosis of a band is
//! the kurtosis of its complex envelope c, K = ⟨|c|⁴⟩/⟨|c|²⟩² − 2: zero for stationary Gaussian
//! noise, large where impacts excite the structure. The bands are Antoni's 1/3-binary tree:
//! level k (k = 0, 1, 2, …) splits [0, f_s/2] into 2^k bands and level k + 0.6 (k ≥ 1) into
//! 3·2^(k−1). Antoni computes the tree with quasi-analytic filters; here each band is cut from
//! one FFT of the record with ideal (brick-wall) edges, the FFT-based variant of the same
//! estimator, which costs one forward transform and about one inverse transform per level.
//! Bands narrower than [`DiagnoseConfig::min_band_hz`] (default three times the highest fault
//! frequency plus the shaft frequency, so the envelope holds the first three harmonics and
//! their sidebands) are not considered; the band of highest K among the rest is chosen.
//!
//! **Envelope spectrum.** The squared envelope |c|² of the chosen band (Randall & Antoni 2011,
//! MSSP 25:485, recommend the squared envelope), sampled at twice the band's width so that
//! |c|² does not alias, mean removed, and its amplitude spectrum averaged over Hann segments
//! with half overlap (Welch; [`DiagnoseConfig::segment_s`], default 2 s: 0.5 Hz lines and,
//! for a 10 s record, nine averages, which keeps the noise's maxima within about 4 dB of its
//! median). Unit: the record's unit squared (g² for the CWRU accelerometers).
//!
//! **Bands tried.** One band cannot serve every record: the most impulsive band may hold a
//! neighbouring machine's impacts or electrical spikes, and a spall's lines can stand out best
//! in a band of lower kurtosis (Smith & Randall 2015 found no one band right for the whole CWRU
//! set). So the [`DiagnoseConfig::candidate_bands`] most impulsive bands of the kurtogram (default
//! 5, none overlapping a more impulsive one by more than half the narrower's width) are tried,
//! and, as a second route, the whole band of the cepstrally pre-whitened record (every bin's
//! magnitude set to one, the phase kept: the real cepstrum's every quefrency but zero removed,
//! Randall & Sawalhi 2011; Borghesani et al. 2013, MSSP 36:370; [`DiagnoseConfig::whiten`]). Each fault's evidence is its best score
//! over the tried bands whose kurtosis reaches the gate — the band that maximises the fault
//! indicator itself, as the protrugram does (Barszcz & Jabłoński 2011).
//!
//! **Lines.** For each fault rate f (BPFO, BPFI, 2·BSF — a ball defect strikes both races once
//! per spin revolution — and FTF for reference) the fundamental is the highest line within
//! ±[`DiagnoseConfig::slip_tolerance`] (default 2 %: rolling elements slip by 1–2 %, Randall &
//! Antoni 2011) of f, the window cut half-way to another scored fault's rate inside it (a line is
//! the nearer rate's); a window's highest bin on its edge, below its neighbour outside, is the
//! flank of a line outside the window and counts 0 dB. Harmonic h is then searched at h times
//! the fundamental found, within ±(0.5 % + one line). Sidebands are marked at ±f_s around the
//! inner-race lines (the defect turns with the shaft through the load zone) and at ±FTF around
//! the ball lines (the ball turns with the cage). A line's prominence is its height over the
//! local floor, the median of the envelope spectrum within ±f/2 of it, in dB (20 log₁₀ of the
//! amplitude ratio).
//!
//! **Score and verdict.** A fault's score is the mean over its first
//! [`DiagnoseConfig::harmonics`] harmonics of the prominence, negative values counted as 0, dB.
//! A fault passes when, in its best band, that score and the prominence of its fundamental both
//! reach [`DiagnoseConfig::threshold_db`] (default 15 dB) and the band is impulsive, its spectral
//! kurtosis at least [`DiagnoseConfig::min_kurtosis`] (default 0.5). A passing fault whose
//! fundamental is a line of another passing fault's family (a harmonic or a sideband, within
//! 0.5 % + one line) while the other's fundamental is no line of its own is set aside
//! ([`Diagnosis::explained_away`]): the 6203's BPFI − f_s lies 1.1 % from its 2·BSF, so an
//! inner-race fault's lower sideband scores as a ball line. The verdict is the remaining fault of
//! highest score, "none" where none passes; its [`Diagnosis::confidence_db`] is the margin of its
//! score over the best other fault not set aside. Where another fault passes too and its
//! fundamental's search window overlaps the verdict's, the method cannot tell the two apart: the
//! diagnosis names it in [`Diagnosis::ambiguous_with`] rather than letting a fraction of a dB
//! decide. Both thresholds were set on the four shared CWRU records and the simulated 6205
//! (docs/diagnosis.md): the healthy record's best score is 13 dB, in a band of kurtosis 0.24,
//! against 29–34 dB and kurtosis 1.6–3.9 for the inner and outer race faults. A localised defect
//! makes its band impulsive; lines in a nearly Gaussian band are reported, with their scores,
//! but give no verdict.
//!
//! **Speed.** The shaft speed given (a file's RPM variable) can be wrong: the CWRU fan-end
//! record 279 says 1732 rpm where its shaft harmonics and its BPFI lines both say 1772. The
//! speed is read from the record too, as the strongest comb of eight shaft harmonics within
//! ±5 % of the speed given ([`SpeedEstimate`]); where the comb is clear
//! ([`DiagnoseConfig::speed_comb_db`]) and disagrees by more than half the slip tolerance, the
//! fault frequencies are scaled to it (all are proportional to f_s when the outer race stands
//! still).
//!
//! **Measured rates.** Each fault's rate is also estimated from the lines found, the
//! least-squares slope Σ h f_h / Σ h² of the harmonics' frequencies (each refined by a parabola
//! through the log amplitudes of its three highest bins), which resolves a shift of the rate
//! far below the line spacing: slip and the contact angle put the CWRU record 130's BPFO 0.4 %
//! above the kinematic value.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::AnalysisError;
use super::spectrum::{Spectrum, Window};
use crate::physics::kinematics::CharacteristicFrequencies;

mod kurtogram;
pub use kurtogram::*;
mod speed;
pub use speed::SpeedEstimate;

/// The choices of a diagnosis; [`Default`] gives the documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct DiagnoseConfig {
    /// Deepest kurtogram level (bands of f_s/2^(level+1)); default 6.
    pub max_level: u32,
    /// Narrowest band considered, Hz (None: 3 × the highest fault frequency + f_s).
    pub min_band_hz: Option<f64>,
    /// A demodulation band given by the user, Hz (None: the kurtogram chooses).
    pub band_hz: Option<(f64, f64)>,
    /// Relative tolerance of the fundamentals' search, for slip (default 0.02).
    pub slip_tolerance: f64,
    /// Harmonics per fault (default 3).
    pub harmonics: usize,
    /// Score and fundamental prominence needed for a verdict, dB (default 15).
    pub threshold_db: f64,
    /// Spectral kurtosis the band needs for a verdict (default 0.5).
    pub min_kurtosis: f64,
    /// Highest frequency of the envelope spectrum kept, Hz (None: 3.5 × the highest fault
    /// frequency, within the band's width).
    pub max_freq_hz: Option<f64>,
    /// Welch segment length, s (default 2; at most a quarter of the record).
    pub segment_s: f64,
    /// How many of the kurtogram's most impulsive bands are tried (default 5; at least 1),
    /// none overlapping a more impulsive one by more than half the narrower's width.
    pub candidate_bands: usize,
    /// Whether the whole band of the cepstrally pre-whitened record is tried too (default
    /// true).
    pub whiten: bool,
    /// Whether the shaft speed is read from the record's shaft harmonics too (default true).
    pub speed_from_signal: bool,
    /// The shaft-harmonic comb's prominence for its speed to replace the speed given, dB
    /// (default 15), where the speed given has less than half of it. On the 98 CWRU 12 kHz
    /// records the comb at the speed found has 18.8–39.9 dB; at the speed given 16.7 dB or more
    /// on all but two, whose RPM variables are wrong (records 158 and 279: 1.9 and −0.3 dB).
    pub speed_comb_db: f64,
}

impl Default for DiagnoseConfig {
    fn default() -> Self {
        Self {
            max_level: 6,
            min_band_hz: None,
            band_hz: None,
            slip_tolerance: 0.02,
            harmonics: 3,
            threshold_db: 15.0,
            min_kurtosis: 0.5,
            max_freq_hz: None,
            segment_s: 2.0,
            candidate_bands: 5,
            whiten: true,
            speed_from_signal: true,
            speed_comb_db: 15.0,
        }
    }
}

/// A fault kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Fault {
    /// Outer race: lines at BPFO.
    Outer,
    /// Inner race: BPFI, sidebands ±f_s.
    Inner,
    /// Ball: 2·BSF, sidebands ±FTF.
    Ball,
    /// Cage: FTF (marked, not scored).
    Cage,
}

impl Fault {
    /// "outer", "inner", "ball", "cage".
    pub fn name(self) -> &'static str {
        match self {
            Fault::Outer => "outer",
            Fault::Inner => "inner",
            Fault::Ball => "ball",
            Fault::Cage => "cage",
        }
    }

    /// The label of its rate: "BPFO", "BPFI", "2·BSF", "FTF".
    pub fn rate_label(self) -> &'static str {
        match self {
            Fault::Outer => "BPFO",
            Fault::Inner => "BPFI",
            Fault::Ball => "2·BSF",
            Fault::Cage => "FTF",
        }
    }
}

/// One line found in the envelope spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Line {
    /// Whose line.
    pub fault: Fault,
    /// Harmonic number (1: the fault rate).
    pub harmonic: usize,
    /// Sideband order: −1, 0 (the harmonic itself) or +1 (± f_s for inner, ± FTF for ball).
    pub sideband: i32,
    /// Where the kinematics put it, Hz.
    pub expected_hz: f64,
    /// Where the highest line of its search window is, Hz.
    pub freq_hz: f64,
    /// Its amplitude, the record's unit squared.
    pub amplitude: f64,
    /// Its height over the local median, dB.
    pub prominence_db: f64,
}

/// One fault's score, dB.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Scores {
    /// Inner race.
    pub inner: f64,
    /// Outer race.
    pub outer: f64,
    /// Ball.
    pub ball: f64,
}

/// A band of the kurtogram.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// Kurtogram level (0, 1, 1.6, 2, 2.6, …; 0 for the pre-whitened record's whole band, NaN
    /// for a band given, which JSON writes as null).
    #[serde(deserialize_with = "null_as_nan")]
    pub level: f64,
    /// Low edge, Hz.
    pub lo_hz: f64,
    /// High edge, Hz.
    pub hi_hz: f64,
    /// Spectral kurtosis of the band (0 for Gaussian noise).
    pub kurtosis: f64,
}

/// A number that JSON may hold as null (serde_json writes NaN so), null read as NaN.
fn null_as_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// A kurtogram level: its bands' kurtosis, low to high frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Level {
    /// Level (0, 1, 1.6, …).
    pub level: f64,
    /// Band width, Hz.
    pub band_width_hz: f64,
    /// Kurtosis of each band.
    pub kurtosis: Vec<f64>,
    /// Whether its bands were wide enough to be chosen.
    pub eligible: bool,
}

/// The diagnosis of a record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diagnosis {
    /// "inner", "outer", "ball" or "none".
    pub verdict: &'static str,
    /// The other faults that pass the verdict's rule too and whose lines the method cannot tell
    /// from the verdict's: their fundamentals' search windows (± the slip tolerance) overlap, as
    /// BPFI and 2·BSF do for the 6203 (174.6 and 178.1 Hz at 1800 rpm). Empty when the verdict
    /// stands alone.
    pub ambiguous_with: Vec<&'static str>,
    /// The passing faults set aside because their fundamental is a line of another passing
    /// fault's family (a harmonic or a sideband) and not the other way round.
    pub explained_away: Vec<&'static str>,
    /// How many dB the verdict's score beats the best other fault not explained away by (at
    /// most the score itself); 0 for "none".
    pub confidence_db: f64,
    /// Each fault's score, dB: its best over the impulsive bands tried.
    pub scores: Scores,
    /// The demodulation band reported: the verdict's, or for "none" the most impulsive.
    pub band: Band,
    /// How that band was found.
    pub route: Route,
    /// Whether the bands were chosen by the method (false: given).
    pub band_from_kurtogram: bool,
    /// The kurtogram (empty when the band was given).
    pub kurtogram: Vec<Level>,
    /// Sampling rate, Hz.
    pub fs_hz: f64,
    /// Shaft speed the fault frequencies are computed at, rpm.
    pub rpm: f64,
    /// The speed given and the speed read from the record.
    pub speed: SpeedEstimate,
    /// The fault frequencies used, Hz.
    pub frequencies_hz: CharacteristicFrequencies,
    /// The lines found (fault harmonics and sidebands).
    pub lines: Vec<Line>,
    /// The squared envelope spectrum.
    #[serde(skip)]
    pub envelope_spectrum: Spectrum,
    /// The record's length, s.
    pub duration_s: f64,
    /// The verdict threshold used, dB.
    pub threshold_db: f64,
    /// The band's kurtosis needed for a verdict.
    pub min_kurtosis: f64,
    /// Each fault's rate estimated from its harmonics found, Hz.
    pub measured_rates_hz: Rates,
    /// Every band tried, in order (the kurtogram's by kurtosis, then the pre-whitened one).
    pub trials: Vec<TrialSummary>,
}

/// How a trial's band was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Route {
    /// One of the kurtogram's most impulsive bands.
    #[default]
    Kurtogram,
    /// The whole band of the cepstrally pre-whitened record.
    Whitened,
    /// The band the user gave.
    Given,
}

impl Route {
    /// "kurtogram level 2, ", "pre-whitened, ", "given, ": how the band was chosen, for a
    /// sentence about it.
    pub fn words(self, band: &Band) -> String {
        match self {
            Route::Kurtogram => format!("kurtogram level {}, ", band.level),
            Route::Whitened => "the whole band of the pre-whitened record, ".into(),
            Route::Given => "given, ".into(),
        }
    }
}

/// One candidate band and what its envelope spectrum says.
struct Trial {
    route: Route,
    band: Band,
    scores: Scores,
    fundamental_db: Scores,
    lines: Vec<Line>,
    envelope_spectrum: Spectrum,
    measured_rates_hz: Rates,
}

/// One candidate band tried, as reported.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialSummary {
    /// How the band was found.
    pub route: Route,
    /// The band.
    pub band: Band,
    /// Each fault's score in it, dB.
    pub scores: Scores,
    /// Each fault's fundamental's prominence in it, dB.
    pub fundamental_db: Scores,
}

impl TrialSummary {
    fn of(t: &Trial) -> Self {
        Self {
            route: t.route,
            band: t.band,
            scores: t.scores,
            fundamental_db: t.fundamental_db,
        }
    }
}

impl Scores {
    /// `fault`'s score (0 for the cage, which is not scored).
    pub fn get(&self, fault: Fault) -> f64 {
        match fault {
            Fault::Inner => self.inner,
            Fault::Outer => self.outer,
            Fault::Ball => self.ball,
            Fault::Cage => 0.0,
        }
    }

    fn set(&mut self, fault: Fault, v: f64) {
        match fault {
            Fault::Inner => self.inner = v,
            Fault::Outer => self.outer = v,
            Fault::Ball => self.ball = v,
            Fault::Cage => {}
        }
    }
}

/// [`Diagnosis`] as read back (a Web Worker's result): the verdict as text.
#[derive(Deserialize)]
struct DiagnosisRead {
    verdict: String,
    #[serde(default)]
    ambiguous_with: Vec<String>,
    #[serde(default)]
    explained_away: Vec<String>,
    #[serde(default)]
    confidence_db: f64,
    scores: Scores,
    band: Band,
    #[serde(default)]
    route: Route,
    band_from_kurtogram: bool,
    kurtogram: Vec<Level>,
    fs_hz: f64,
    rpm: f64,
    #[serde(default)]
    speed: SpeedEstimate,
    frequencies_hz: CharacteristicFrequencies,
    lines: Vec<Line>,
    #[serde(skip)]
    envelope_spectrum: Spectrum,
    duration_s: f64,
    threshold_db: f64,
    min_kurtosis: f64,
    measured_rates_hz: Rates,
    #[serde(default)]
    trials: Vec<TrialSummary>,
}

// By hand: a derived impl would borrow the `&'static str` verdict from the input.
impl<'de> Deserialize<'de> for Diagnosis {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        DiagnosisRead::deserialize(d)?
            .try_into()
            .map_err(serde::de::Error::custom)
    }
}

impl TryFrom<DiagnosisRead> for Diagnosis {
    type Error = String;

    fn try_from(r: DiagnosisRead) -> Result<Self, String> {
        let name = |text: &str| {
            ["inner", "outer", "ball", "none"]
                .into_iter()
                .find(|v| *v == text)
                .ok_or_else(|| format!("unknown verdict {text:?}"))
        };
        let verdict = name(&r.verdict)?;
        let ambiguous_with = r
            .ambiguous_with
            .iter()
            .map(|a| name(a))
            .collect::<Result<_, _>>()?;
        let explained_away = r
            .explained_away
            .iter()
            .map(|a| name(a))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            verdict,
            ambiguous_with,
            explained_away,
            confidence_db: r.confidence_db,
            scores: r.scores,
            band: r.band,
            route: r.route,
            band_from_kurtogram: r.band_from_kurtogram,
            kurtogram: r.kurtogram,
            fs_hz: r.fs_hz,
            rpm: r.rpm,
            speed: r.speed,
            frequencies_hz: r.frequencies_hz,
            lines: r.lines,
            envelope_spectrum: r.envelope_spectrum,
            duration_s: r.duration_s,
            threshold_db: r.threshold_db,
            min_kurtosis: r.min_kurtosis,
            measured_rates_hz: r.measured_rates_hz,
            trials: r.trials,
        })
    }
}

/// A rate per scored fault, Hz.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Rates {
    /// BPFI.
    pub inner: f64,
    /// BPFO.
    pub outer: f64,
    /// 2·BSF.
    pub ball: f64,
}

impl Diagnosis {
    /// The verdict's fault, if any.
    pub fn fault(&self) -> Option<Fault> {
        match self.verdict {
            "inner" => Some(Fault::Inner),
            "outer" => Some(Fault::Outer),
            "ball" => Some(Fault::Ball),
            _ => None,
        }
    }

    /// The line of `fault`'s harmonic `h` (sideband 0), if searched.
    pub fn line(&self, fault: Fault, h: usize) -> Option<&Line> {
        self.lines
            .iter()
            .find(|l| l.fault == fault && l.harmonic == h && l.sideband == 0)
    }
}

/// The fault rates of `freqs`: (fault, rate Hz, sideband spacing Hz).
fn rates(freqs: &CharacteristicFrequencies) -> [(Fault, f64, f64); 4] {
    [
        (Fault::Outer, freqs.bpfo_hz, 0.0),
        (Fault::Inner, freqs.bpfi_hz, freqs.shaft_hz),
        (Fault::Ball, 2.0 * freqs.bsf_hz, freqs.ftf_hz),
        (Fault::Cage, freqs.ftf_hz, 0.0),
    ]
}

/// Diagnoses `samples` taken at `fs_hz` from a bearing whose fault frequencies at its speed
/// `rpm` are `freqs`.
pub fn diagnose(
    samples: &[f64],
    fs_hz: f64,
    rpm: f64,
    freqs: &CharacteristicFrequencies,
    cfg: &DiagnoseConfig,
) -> Result<Diagnosis, AnalysisError> {
    if !(fs_hz > 0.0 && fs_hz.is_finite()) {
        return Err(AnalysisError::Invalid(format!(
            "sampling rate {fs_hz} Hz: must be positive"
        )));
    }
    let n = samples.len();
    let duration_s = n as f64 / fs_hz;
    let highest = freqs.bpfo_hz.max(freqs.bpfi_hz).max(2.0 * freqs.bsf_hz);
    if !(highest > 0.0) {
        return Err(AnalysisError::Invalid(
            "the bearing does not turn (no fault frequency): give a speed".into(),
        ));
    }
    // At least ten periods of the slowest scored fault rate and 64 samples.
    let slowest = freqs.bpfo_hz.min(freqs.bpfi_hz).min(2.0 * freqs.bsf_hz);
    let need_s = (10.0 / slowest).max(64.0 / fs_hz);
    if duration_s < need_s {
        return Err(AnalysisError::Invalid(format!(
            "the record is {duration_s:.3} s long: at least {need_s:.3} s (ten periods of the \
             slowest fault frequency, {slowest:.2} Hz) are needed"
        )));
    }
    let nyquist = fs_hz / 2.0;
    if highest * 1.5 > nyquist {
        return Err(AnalysisError::Invalid(format!(
            "sampling rate {fs_hz} Hz: too low for the fault frequencies (up to {highest:.1} Hz); \
             at least {:.0} Hz is needed",
            highest * 3.0
        )));
    }
    if samples.iter().any(|v| !v.is_finite()) {
        return Err(AnalysisError::Invalid(
            "the record has a sample that is not a finite number".into(),
        ));
    }

    // One FFT of the whole record, mean removed.
    let mean = samples.iter().sum::<f64>() / n as f64;
    let mut planner = FftPlanner::<f64>::new();
    let mut spec: Vec<Complex<f64>> = samples
        .iter()
        .map(|&x| Complex::new(x - mean, 0.0))
        .collect();
    planner.plan_fft_forward(n).process(&mut spec);
    let df = fs_hz / n as f64;

    // The shaft speed from the record's own shaft harmonics; where it is clear and disagrees
    // with the speed given, the fault frequencies follow it (all scale with f_s when the outer
    // race stands still).
    let mut speed = SpeedEstimate {
        given_rpm: rpm,
        from_signal_rpm: rpm,
        prominence_db: 0.0,
        given_prominence_db: 0.0,
        used: false,
    };
    let scaled;
    let freqs = if cfg.speed_from_signal && freqs.shaft_hz > 0.0 {
        let (f, db, at_given) = speed::estimate(samples, mean, df, freqs.shaft_hz, &mut planner);
        speed.from_signal_rpm = 60.0 * f;
        speed.prominence_db = db;
        speed.given_prominence_db = at_given;
        let ratio = f / freqs.shaft_hz;
        speed.used = db >= cfg.speed_comb_db
            && at_given < 0.5 * cfg.speed_comb_db
            && (ratio - 1.0).abs() > 0.5 * cfg.slip_tolerance;
        if speed.used {
            scaled = CharacteristicFrequencies {
                shaft_hz: freqs.shaft_hz * ratio,
                ftf_hz: freqs.ftf_hz * ratio,
                bpf_hz: freqs.bpf_hz * ratio,
                bpfo_hz: freqs.bpfo_hz * ratio,
                bpfi_hz: freqs.bpfi_hz * ratio,
                bsf_hz: freqs.bsf_hz * ratio,
            };
            &scaled
        } else {
            freqs
        }
    } else {
        freqs
    };
    let rpm = if speed.used {
        speed.from_signal_rpm
    } else {
        rpm
    };

    let min_band = cfg
        .min_band_hz
        .unwrap_or(3.0 * highest + freqs.shaft_hz)
        .min(nyquist);
    let (band, kurtogram, from_kurtogram) = match cfg.band_hz {
        Some((lo, hi)) => {
            if !(lo >= 0.0 && hi > lo && hi <= nyquist) {
                return Err(AnalysisError::Invalid(format!(
                    "band [{lo}, {hi}] Hz: must lie within [0, {nyquist}] Hz with lo < hi"
                )));
            }
            if hi - lo < highest {
                return Err(AnalysisError::Invalid(format!(
                    "band [{lo}, {hi}] Hz: narrower than the highest fault frequency \
                     ({highest:.1} Hz), whose lines it could not hold"
                )));
            }
            let c = complex_envelope(&spec, df, lo, hi, 1, &mut planner);
            let band = Band {
                level: f64::NAN,
                lo_hz: lo,
                hi_hz: hi,
                kurtosis: kurtosis(&c),
            };
            (band, Vec::new(), false)
        }
        None => {
            let (band, levels) =
                kurtogram(&spec, df, nyquist, cfg.max_level, min_band, &mut planner);
            (band, levels, true)
        }
    };

    // The trials: the given band, or the kurtogram's most impulsive bands and the pre-whitened
    // record's whole band, each with its envelope spectrum's lines and scores.
    let mut trials = Vec::new();
    let mut trial = |route, band, spec: &[Complex<f64>], planner: &mut FftPlanner<f64>| {
        let e = evaluate(spec, df, band, duration_s, freqs, cfg, planner);
        trials.push(Trial {
            route,
            band,
            scores: e.scores,
            fundamental_db: e.fundamental_db,
            lines: e.lines,
            envelope_spectrum: e.ses,
            measured_rates_hz: e.measured,
        });
    };
    if from_kurtogram {
        // The most impulsive band first (the "none" verdict reports it).
        for b in ranked_bands(&kurtogram, cfg.candidate_bands.max(1)) {
            trial(Route::Kurtogram, b, &spec, &mut planner);
        }
        if cfg.whiten {
            let w = whiten(&spec);
            let c = complex_envelope(&w, df, 0.0, nyquist, 1, &mut planner);
            let b = Band {
                level: 0.0,
                lo_hz: 0.0,
                hi_hz: nyquist,
                kurtosis: kurtosis(&c),
            };
            trial(Route::Whitened, b, &w, &mut planner);
        }
    } else {
        trial(Route::Given, band, &spec, &mut planner);
    }
    let decision = decide(&trials, freqs, cfg);
    let chosen = trials.remove(decision.trial);
    let mut summaries: Vec<TrialSummary> = trials.iter().map(TrialSummary::of).collect();
    summaries.insert(
        decision.trial.min(summaries.len()),
        TrialSummary::of(&chosen),
    );
    Ok(Diagnosis {
        verdict: decision.verdict,
        ambiguous_with: decision.ambiguous_with,
        explained_away: decision.explained_away,
        confidence_db: decision.confidence_db,
        scores: decision.scores,
        band: chosen.band,
        route: chosen.route,
        band_from_kurtogram: from_kurtogram,
        kurtogram,
        fs_hz,
        rpm,
        speed,
        frequencies_hz: *freqs,
        lines: chosen.lines,
        envelope_spectrum: chosen.envelope_spectrum,
        duration_s,
        threshold_db: cfg.threshold_db,
        min_kurtosis: cfg.min_kurtosis,
        measured_rates_hz: chosen.measured_rates_hz,
        trials: summaries,
    })
}

/// The verdict drawn from the trials.
struct Decision {
    verdict: &'static str,
    ambiguous_with: Vec<&'static str>,
    explained_away: Vec<&'static str>,
    confidence_db: f64,
    scores: Scores,
    /// The trial reported: the verdict's, or the first (the most impulsive band) for "none".
    trial: usize,
}

/// Each fault's evidence is its best trial among the impulsive bands (band kurtosis at least
/// the gate; all trials where none is). A fault passes when its score and its fundamental's
/// prominence there reach the threshold. A passing fault whose fundamental is a line of a
/// passing rival's family (a harmonic or a sideband, within 0.5 % + one line) while the
/// rival's fundamental is not one of its own is explained away: the 6203's BPFI − f_s lies
/// 1.1 % from its 2·BSF, so an inner-race fault's lower sideband looks like a ball line. The
/// verdict is the remaining fault of highest score; its confidence the margin over the best
/// other fault not explained away.
fn decide(trials: &[Trial], freqs: &CharacteristicFrequencies, cfg: &DiagnoseConfig) -> Decision {
    let faults = [Fault::Inner, Fault::Outer, Fault::Ball];
    let gated = |t: &Trial| t.band.kurtosis >= cfg.min_kurtosis;
    let any_gated = trials.iter().any(gated);
    let best: Vec<Option<usize>> = faults
        .iter()
        .map(|&f| {
            (0..trials.len())
                .filter(|&i| !any_gated || gated(&trials[i]))
                .max_by(|&i, &j| trials[i].scores.get(f).total_cmp(&trials[j].scores.get(f)))
        })
        .collect();
    let mut scores = Scores::default();
    for (k, &f) in faults.iter().enumerate() {
        if let Some(i) = best[k] {
            scores.set(f, trials[i].scores.get(f));
        }
    }
    let passes = |k: usize| {
        best[k].is_some_and(|i| {
            let t = &trials[i];
            gated(t)
                && t.scores.get(faults[k]) >= cfg.threshold_db
                && t.fundamental_db.get(faults[k]) >= cfg.threshold_db
        })
    };
    let passing: Vec<usize> = (0..3).filter(|&k| passes(k)).collect();
    // Whether fault k's fundamental, in its best trial, is a line of fault j's family there.
    let explained = |k: usize, j: usize| {
        let Some(t) = best[k].map(|i| &trials[i]) else {
            return false;
        };
        let res = t.envelope_spectrum.resolution_hz();
        let Some(f1) = t
            .lines
            .iter()
            .find(|l| l.fault == faults[k] && l.harmonic == 1 && l.sideband == 0)
            .map(|l| l.freq_hz)
        else {
            return false;
        };
        t.lines
            .iter()
            .any(|l| l.fault == faults[j] && (l.freq_hz - f1).abs() <= 0.005 * f1 + res)
    };
    let explained_away: Vec<usize> = passing
        .iter()
        .copied()
        .filter(|&k| {
            passing
                .iter()
                .any(|&j| j != k && explained(k, j) && !explained(j, k))
        })
        .collect();
    let kept: Vec<usize> = passing
        .iter()
        .copied()
        .filter(|k| !explained_away.contains(k))
        .collect();
    let Some(&v) = kept
        .iter()
        .max_by(|&&a, &&b| scores.get(faults[a]).total_cmp(&scores.get(faults[b])))
    else {
        return Decision {
            verdict: "none",
            ambiguous_with: Vec::new(),
            explained_away: Vec::new(),
            confidence_db: 0.0,
            scores,
            trial: 0,
        };
    };
    // A kept rival with a fundamental whose search window overlaps the verdict's:
    // |f₁ − f₂| ≤ tol·(f₁ + f₂). Its lines may be the verdict's own, so the scores cannot tell
    // the two apart, whatever their difference.
    let rate = |f: Fault| {
        rates(freqs)
            .into_iter()
            .find(|r| r.0 == f)
            .map_or(f64::NAN, |r| r.1)
    };
    let (fv, sv) = (faults[v], scores.get(faults[v]));
    let ambiguous_with = kept
        .iter()
        .filter(|&&k| k != v)
        .filter(|&&k| {
            (rate(faults[k]) - rate(fv)).abs() <= cfg.slip_tolerance * (rate(faults[k]) + rate(fv))
        })
        .map(|&k| faults[k].name())
        .collect();
    let confidence_db = (0..3)
        .filter(|&k| k != v && !explained_away.contains(&k))
        .map(|k| sv - scores.get(faults[k]))
        .fold(f64::INFINITY, f64::min)
        .min(sv);
    Decision {
        verdict: fv.name(),
        ambiguous_with,
        explained_away: explained_away.iter().map(|&k| faults[k].name()).collect(),
        confidence_db,
        scores,
        trial: best[v].unwrap_or(0),
    }
}

/// What one band's envelope spectrum says: the spectrum, the lines found, each fault's score,
/// its fundamental's prominence and its rate measured from the harmonics found.
struct Evaluation {
    ses: Spectrum,
    lines: Vec<Line>,
    scores: Scores,
    fundamental_db: Scores,
    measured: Rates,
}

/// The squared envelope spectrum of `band` cut from `spec`, and the fault lines in it.
fn evaluate(
    spec: &[Complex<f64>],
    df: f64,
    band: Band,
    duration_s: f64,
    freqs: &CharacteristicFrequencies,
    cfg: &DiagnoseConfig,
    planner: &mut FftPlanner<f64>,
) -> Evaluation {
    let highest = freqs.bpfo_hz.max(freqs.bpfi_hz).max(2.0 * freqs.bsf_hz);
    let slowest = freqs.bpfo_hz.min(freqs.bpfi_hz).min(2.0 * freqs.bsf_hz);
    // The squared envelope at twice the band's width, and its averaged spectrum.
    let c = complex_envelope(spec, df, band.lo_hz, band.hi_hz, 2, planner);
    let env_rate_hz = c.len() as f64 / duration_s;
    let sq: Vec<f64> = c.iter().map(|z| z.norm_sqr()).collect();
    let width = band.hi_hz - band.lo_hz;
    let max_freq = cfg
        .max_freq_hz
        .unwrap_or(3.5 * highest)
        .min(width)
        .min(env_rate_hz / 2.0);
    let segment_s = cfg
        .segment_s
        .min(duration_s / 4.0)
        .max(4.0 / slowest.max(1e-9))
        .min(duration_s);
    let ses = welch(&sq, 1.0 / env_rate_hz, segment_s, max_freq, planner);

    // Lines and scores.
    let res = ses.resolution_hz();
    let mut lines = Vec::new();
    let mut scores = Scores::default();
    let mut fundamental_db = Scores::default();
    let mut measured = Rates::default();
    for (fault, rate, side) in rates(freqs) {
        let mut sum = 0.0;
        let (mut hf, mut hh) = (0.0, 0.0);
        let mut f1 = rate;
        for h in 1..=cfg.harmonics.max(1) {
            let (centre, half) = if h == 1 {
                // ± the slip tolerance, cut half-way to another fault's rate inside it: a
                // line is the nearer rate's (the 6203's BPFI and 2·BSF are 2 % apart).
                let half = (cfg.slip_tolerance * rate).max(1.5 * res);
                let (mut lo, mut hi) = (rate - half, rate + half);
                for (other, r2, _) in rates(freqs) {
                    if other == fault || other == Fault::Cage || fault == Fault::Cage {
                        continue;
                    }
                    let mid = 0.5 * (rate + r2);
                    if r2 > rate && mid < hi {
                        hi = mid.max(rate + res);
                    } else if r2 < rate && mid > lo {
                        lo = mid.min(rate - res);
                    }
                }
                (0.5 * (lo + hi), 0.5 * (hi - lo))
            } else {
                let c = h as f64 * f1;
                (c, 0.005 * c + h as f64 * res)
            };
            if centre + half > max_freq {
                break;
            }
            let Some(line) = find_line(&ses, fault, h, 0, h as f64 * rate, centre, half, rate)
            else {
                break;
            };
            if h == 1 {
                f1 = line.freq_hz;
                match fault {
                    Fault::Inner => fundamental_db.inner = line.prominence_db,
                    Fault::Outer => fundamental_db.outer = line.prominence_db,
                    Fault::Ball => fundamental_db.ball = line.prominence_db,
                    Fault::Cage => {}
                }
            }
            sum += line.prominence_db.max(0.0);
            hf += h as f64 * line.freq_hz;
            hh += (h * h) as f64;
            lines.push(line);
            if side > 0.0 {
                for sb in [-1, 1] {
                    let c = line.freq_hz + sb as f64 * side;
                    let half = cfg.slip_tolerance * side + res;
                    if c - half > 2.0 * res
                        && c + half <= max_freq
                        && let Some(l) = find_line(
                            &ses,
                            fault,
                            h,
                            sb,
                            h as f64 * rate + sb as f64 * side,
                            c,
                            half,
                            rate,
                        )
                    {
                        lines.push(l);
                    }
                }
            }
        }
        let score = sum / cfg.harmonics.max(1) as f64;
        let est = if hh > 0.0 { hf / hh } else { 0.0 };
        match fault {
            Fault::Inner => (scores.inner, measured.inner) = (score, est),
            Fault::Outer => (scores.outer, measured.outer) = (score, est),
            Fault::Ball => (scores.ball, measured.ball) = (score, est),
            Fault::Cage => {}
        }
    }
    Evaluation {
        ses,
        lines,
        scores,
        fundamental_db,
        measured,
    }
}

/// The highest line of `ses` within `centre ± half`, with its prominence over the median within
/// ±`rate`/2 (at least ten lines each side).
#[allow(clippy::too_many_arguments)]
fn find_line(
    ses: &Spectrum,
    fault: Fault,
    harmonic: usize,
    sideband: i32,
    expected_hz: f64,
    centre: f64,
    half: f64,
    rate: f64,
) -> Option<Line> {
    let res = ses.resolution_hz();
    let idx = |f: f64| ((f / res).round().max(1.0) as usize).min(ses.amplitude.len() - 1);
    let (a, b) = (idx(centre - half), idx(centre + half));
    let k = (a..=b).max_by(|&i, &j| ses.amplitude[i].total_cmp(&ses.amplitude[j]))?;
    let w = (rate / 2.0).max(10.0 * res);
    let (lo, hi) = (idx(ses.freq_hz[k] - w), idx(ses.freq_hz[k] + w));
    let mut around: Vec<f64> = ses.amplitude[lo..=hi].to_vec();
    around.sort_by(f64::total_cmp);
    let floor = around[around.len() / 2];
    let amplitude = ses.amplitude[k];
    // The peak between bins: a parabola through the log amplitudes of the bin and its two
    // neighbours (for a Hann window within about 1 % of a bin).
    let mut freq_hz = ses.freq_hz[k];
    if k > 0 && k + 1 < ses.amplitude.len() {
        let (l, c, r) = (
            ses.amplitude[k - 1].max(1e-300).ln(),
            amplitude.max(1e-300).ln(),
            ses.amplitude[k + 1].max(1e-300).ln(),
        );
        let den = l - 2.0 * c + r;
        if den < 0.0 {
            freq_hz += (0.5 * (l - r) / den).clamp(-0.5, 0.5) * res;
        }
    }
    // The window's highest bin on its edge, below its neighbour outside: the flank of a line
    // outside the window (a neighbouring fault's, or this one's beyond the slip allowed), not
    // a line of its own.
    let flank = (k == a && k > 0 && ses.amplitude[k - 1] > amplitude)
        || (k == b && k + 1 < ses.amplitude.len() && ses.amplitude[k + 1] > amplitude);
    let prominence_db = if flank {
        0.0
    } else if floor > 0.0 && amplitude > 0.0 {
        20.0 * (amplitude / floor).log10()
    } else {
        0.0
    };
    Some(Line {
        fault,
        harmonic,
        sideband,
        expected_hz,
        freq_hz,
        amplitude,
        prominence_db,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// A CWRU-like bearing at 1797 rpm: f_s 29.95 Hz, BPFO 107.4, BPFI 162.2, BSF 70.6, FTF 11.9.
    fn freqs() -> CharacteristicFrequencies {
        let fs = 1797.0 / 60.0;
        CharacteristicFrequencies {
            shaft_hz: fs,
            ftf_hz: 0.39828 * fs,
            bpf_hz: 3.5848 * fs,
            bpfo_hz: 3.5848 * fs,
            bpfi_hz: 5.4152 * fs,
            bsf_hz: 2.3567 * fs,
        }
    }

    /// A small deterministic generator (xorshift) for the tests' noise.
    struct Noise(u64);
    impl Noise {
        fn uniform(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn gauss(&mut self) -> f64 {
            let (u, v) = (self.uniform().max(1e-300), self.uniform());
            (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
        }
    }

    /// Impacts every 1/`rate` s, each ringing a 3.5 kHz resonance (ζ = 3 %) for a few ms, in
    /// white noise: the textbook signal of a localised fault (Randall & Antoni 2011, Fig. 3),
    /// 12 kHz, 10 s.
    fn impacts(rate_hz: f64, amp: f64, modulation_hz: f64, seed: u64) -> Vec<f64> {
        impacts_with(rate_hz, seed, |t| {
            amp * (1.0 + 0.5 * (TAU * modulation_hz * t).cos())
        })
    }

    /// [`impacts`] with each impact's amplitude `amp(t)` at its time t, s.
    fn impacts_with(rate_hz: f64, seed: u64, amp: impl Fn(f64) -> f64) -> Vec<f64> {
        let fs = 12_000.0;
        let n = 120_000;
        let mut noise = Noise(seed);
        let mut x: Vec<f64> = (0..n).map(|_| noise.gauss()).collect();
        let (fr, zeta) = (3500.0, 0.03);
        let wr = TAU * fr;
        let mut t_imp = 0.013;
        while t_imp < n as f64 / fs {
            let a = amp(t_imp);
            let k0 = (t_imp * fs).ceil() as usize;
            for (k, v) in x.iter_mut().enumerate().skip(k0).take(120) {
                let t = k as f64 / fs - t_imp;
                *v += a * (-zeta * wr * t).exp() * (wr * t).sin();
            }
            t_imp += 1.0 / rate_hz;
        }
        x
    }

    #[test]
    fn gaussian_noise_has_zero_spectral_kurtosis_and_no_fault() {
        let mut noise = Noise(7);
        let x: Vec<f64> = (0..120_000).map(|_| noise.gauss()).collect();
        let d = diagnose(&x, 12_000.0, 1797.0, &freqs(), &DiagnoseConfig::default()).unwrap();
        assert_eq!(d.verdict, "none", "{:?}", d.scores);
        // The kurtosis estimate of n samples of Gaussian noise has a standard deviation of about
        // √(4/n_band); the largest of the ~100 bands stays below 0.3.
        for l in &d.kurtogram {
            for k in &l.kurtosis {
                assert!(k.abs() < 0.3, "level {} K = {k}", l.level);
            }
        }
    }

    #[test]
    fn finds_the_resonance_band_and_an_outer_race_fault() {
        let f = freqs();
        let x = impacts(f.bpfo_hz, 6.0, 0.0, 3);
        let d = diagnose(&x, 12_000.0, 1797.0, &f, &DiagnoseConfig::default()).unwrap();
        assert_eq!(d.verdict, "outer", "{:?}", d.scores);
        assert!(
            d.band.lo_hz <= 3500.0 && d.band.hi_hz >= 3500.0,
            "{:?}",
            d.band
        );
        let l = d.line(Fault::Outer, 1).unwrap();
        // Within one line (0.5 Hz) of the impact rate.
        assert!((l.freq_hz - f.bpfo_hz).abs() <= d.envelope_spectrum.resolution_hz());
        assert!(d.line(Fault::Outer, 3).unwrap().prominence_db > 10.0);
    }

    #[test]
    fn inner_race_fault_with_shaft_sidebands() {
        let f = freqs();
        let x = impacts(f.bpfi_hz, 6.0, f.shaft_hz, 5);
        let d = diagnose(&x, 12_000.0, 1797.0, &f, &DiagnoseConfig::default()).unwrap();
        assert_eq!(d.verdict, "inner", "{:?}", d.scores);
        let sb = d
            .lines
            .iter()
            .find(|l| l.fault == Fault::Inner && l.harmonic == 1 && l.sideband == 1)
            .unwrap();
        assert!((sb.freq_hz - (f.bpfi_hz + f.shaft_hz)).abs() < 1.0);
        assert!(sb.prominence_db > 6.0, "{sb:?}");
    }

    #[test]
    fn slip_within_the_tolerance_is_found() {
        // Impacts 1.5 % slower than the kinematics (the cage slipping): still "outer".
        let f = freqs();
        let x = impacts(f.bpfo_hz * 0.985, 6.0, 0.0, 9);
        let d = diagnose(&x, 12_000.0, 1797.0, &f, &DiagnoseConfig::default()).unwrap();
        assert_eq!(d.verdict, "outer", "{:?}", d.scores);
    }

    /// Impacts at two rates 2 % apart (a compound fault of a 6203, BPFI and 2·BSF): both
    /// pass, their windows overlap within the slip tolerance, so the verdict names both.
    #[test]
    fn two_faults_within_the_tolerance_are_named_together() {
        let mut f = freqs();
        f.bsf_hz = 0.5 * f.bpfi_hz * 1.02;
        let a = impacts(f.bpfi_hz, 6.0, 0.0, 11);
        let b = impacts(2.0 * f.bsf_hz, 6.0, 0.0, 12);
        let x: Vec<f64> = a.iter().zip(&b).map(|(p, q)| p + q).collect();
        let d = diagnose(&x, 12_000.0, 1797.0, &f, &DiagnoseConfig::default()).unwrap();
        let mut named = d.ambiguous_with.clone();
        named.push(d.verdict);
        named.sort();
        assert_eq!(named, ["ball", "inner"], "{:?}", d.scores);
    }

    /// An inner-race fault whose lower shaft sideband BPFI − f_s falls on 2·BSF (the 6203's
    /// are 1.1 % apart): the ball "fundamental" is the inner fault's sideband, the inner
    /// fundamental no ball line, so ball is set aside and the verdict is inner alone.
    #[test]
    fn a_sideband_on_another_rate_is_explained_away() {
        let mut f = freqs();
        f.bsf_hz = 0.5 * (f.bpfi_hz - f.shaft_hz);
        // The defect passes through the load zone once a shaft turn: impacts weighted by the
        // Stribeck load distribution's shape max(0, cos θ)^1.5, whose harmonics put lines at
        // h·BPFI ± k·f_s for several k (2·(BPFI − f_s) among them).
        let fs_hz = f.shaft_hz;
        let x = impacts_with(f.bpfi_hz, 13, |t| {
            1.0 + 8.0 * (TAU * fs_hz * t).cos().max(0.0).powf(1.5)
        });
        let d = diagnose(&x, 12_000.0, 1797.0, &f, &DiagnoseConfig::default()).unwrap();
        assert_eq!(d.verdict, "inner", "{:?}", d.scores);
        assert!(d.ambiguous_with.is_empty());
        assert!(
            d.scores.ball >= 15.0,
            "the sideband scores as ball: {:?}",
            d.scores
        );
        assert_eq!(d.explained_away, ["ball"]);
    }

    /// Impacts at a BPFO 3 % above the kinematics of the speed given (a wrong RPM variable,
    /// beyond the 2 % slip tolerance), with the shaft's harmonics at the true speed: the
    /// comb gives the speed within 0.05 %, the fault frequencies follow, "outer"; without
    /// reading the speed the fault is missed, since the window's top bin is the flank of the
    /// line outside it.
    #[test]
    fn the_speed_is_read_from_the_shaft_harmonics() {
        let f = freqs();
        let true_rpm = 1797.0 * 1.03;
        let fs_true = true_rpm / 60.0;
        let mut x = impacts(f.bpfo_hz * 1.03, 6.0, 0.0, 15);
        for (k, v) in x.iter_mut().enumerate() {
            let t = k as f64 / 12_000.0;
            for h in 1..=8 {
                *v += 0.3 / h as f64 * (TAU * h as f64 * fs_true * t + h as f64).sin();
            }
        }
        let d = diagnose(&x, 12_000.0, 1797.0, &f, &DiagnoseConfig::default()).unwrap();
        assert!(d.speed.used, "{:?}", d.speed);
        assert!(
            (d.speed.from_signal_rpm / true_rpm - 1.0).abs() < 5e-4,
            "{:?}",
            d.speed
        );
        assert_eq!(d.speed.given_rpm, 1797.0);
        assert!((d.frequencies_hz.bpfo_hz / (f.bpfo_hz * 1.03) - 1.0).abs() < 5e-4);
        assert_eq!(d.verdict, "outer", "{:?}", d.scores);
        let cfg = DiagnoseConfig {
            speed_from_signal: false,
            ..Default::default()
        };
        let d = diagnose(&x, 12_000.0, 1797.0, &f, &cfg).unwrap();
        assert!(!d.speed.used);
        assert_eq!(d.verdict, "none", "{:?}", d.scores);
    }

    /// Gaussian noise has no shaft comb: the speed given is kept.
    #[test]
    fn no_comb_keeps_the_speed_given() {
        let mut noise = Noise(21);
        let x: Vec<f64> = (0..120_000).map(|_| noise.gauss()).collect();
        let d = diagnose(&x, 12_000.0, 1797.0, &freqs(), &DiagnoseConfig::default()).unwrap();
        assert!(
            !d.speed.used && d.speed.prominence_db < 10.0,
            "{:?}",
            d.speed
        );
        assert_eq!(d.rpm, 1797.0);
    }

    #[test]
    fn bad_inputs_are_refused() {
        let f = freqs();
        let x = vec![0.0; 1000];
        assert!(diagnose(&x, 12_000.0, 1797.0, &f, &DiagnoseConfig::default()).is_err());
        let x = vec![0.0; 120_000];
        assert!(diagnose(&x, 200.0, 1797.0, &f, &DiagnoseConfig::default()).is_err());
        let cfg = DiagnoseConfig {
            band_hz: Some((3000.0, 3050.0)),
            ..Default::default()
        };
        assert!(diagnose(&x, 12_000.0, 1797.0, &f, &cfg).is_err());
    }
}
