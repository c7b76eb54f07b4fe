//! The seed paper's headline results, reproduced by the default preset.
//!
//! Only the shaft mass was chosen (so that f_x = 212.40 Hz); f_y and both resonance speeds are
//! consequences of the model. The figures the model gives (f_y, the ball-pass range, the static
//! deflection, Stribeck's ratio) are checked against closed forms that do not go through the
//! program's solvers, with tolerances set by the solver's residual; the published ones against
//! the paper, with tolerances said beside them.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use ballpass_core::analysis::sweep::{SweepConfig, run_sweep};
use ballpass_core::analysis::{calibrate_mass_kg, free_vibration};
use ballpass_core::physics::BearingModel;
use ballpass_core::physics::modal::{analyse_at, range_over_ball_pass};
use ballpass_core::scenario::Scenario;

const PAPER_FX_HZ: f64 = 212.40;
const PAPER_FY_HZ: f64 = 179.95;

/// The closed forms of a symmetric cage position `cage` (a ball at the bottom at 0, two
/// straddling it at π/Z), zero clearance: the balls within ±90° carry δ_j = δ₀ cos θ_j, so
/// F = K δ₀^{3/2} Σ cos^{5/2}θ_j, k_xx = (3/2) K δ₀^{1/2} Σ cos^{5/2}θ_j and
/// k_yy = (3/2) K δ₀^{1/2} Σ cos^{1/2}θ_j sin²θ_j.
struct ClosedForm {
    /// Σ cos^{5/2}θ_j over the loaded balls.
    s52: f64,
    /// Σ cos^{1/2}θ_j sin²θ_j.
    s12: f64,
    /// The static deflection δ₀, m.
    delta0: f64,
    /// The tangent stiffnesses, N/m.
    kxx: f64,
    kyy: f64,
}

impl ClosedForm {
    fn at(m: &BearingModel, cage: f64) -> Self {
        let z = m.ball_count;
        let thetas: Vec<f64> = (0..z)
            .map(|j| cage + std::f64::consts::TAU * j as f64 / z as f64)
            .filter(|t| t.cos() > 0.0)
            .collect();
        let s52: f64 = thetas.iter().map(|t| t.cos().powf(2.5)).sum();
        let s12: f64 = thetas
            .iter()
            .map(|t| t.cos().sqrt() * t.sin().powi(2))
            .sum();
        let k = m.law.radial_stiffness;
        let delta0 = (m.force_x_n / (k * s52)).powf(2.0 / 3.0);
        Self {
            s52,
            s12,
            delta0,
            kxx: 1.5 * k * delta0.sqrt() * s52,
            kyy: 1.5 * k * delta0.sqrt() * s12,
        }
    }
}

fn default_model() -> Arc<BearingModel> {
    let s = Scenario::from_preset("6203-polymer-hybrid", &[]).expect("default preset");
    Arc::new(BearingModel::new(&s.assembly).expect("model"))
}

/// The x natural frequency is the paper's 212.40 Hz within 1 % (the target), both
/// linearised (ball at the bottom) and read the paper's way off a free vibration.
#[test]
fn x_natural_frequency_is_the_papers() {
    let m = default_model();
    let fx = analyse_at(&m, 0.0).expect("modal").natural_frequencies_hz.x;
    assert!(
        (fx / PAPER_FX_HZ - 1.0).abs() < 0.01,
        "linearised f_x = {fx}"
    );
    // The preset's mass is the calibrated one to five figures, so f_x is within 0.01 %.
    assert!(
        (fx / PAPER_FX_HZ - 1.0).abs() < 1e-4,
        "linearised f_x = {fx}"
    );
    let free = free_vibration(&m, 2.0).expect("free vibration");
    let free_x = free.x_hz.expect("an x line");
    assert!(
        (free_x / PAPER_FX_HZ - 1.0).abs() < 0.01,
        "free f_x = {free_x}"
    );
}

/// The y natural frequency the model gives: 179.29 Hz at the ball-at-the-bottom position, 0.37 %
/// below the paper's 179.95 Hz. Pinned to ±0.02 Hz (a regression pin); the free vibration agrees
/// with the linearisation to 0.1 Hz (its 1 % offset makes it slightly nonlinear).
#[test]
fn y_natural_frequency_is_a_consequence() {
    let m = default_model();
    let fy = analyse_at(&m, 0.0).expect("modal").natural_frequencies_hz.y;
    assert!((fy - 179.29).abs() < 0.02, "f_y = {fy}");
    assert!(
        (fy / PAPER_FY_HZ - 1.0).abs() < 0.005,
        "f_y = {fy} vs paper {PAPER_FY_HZ}"
    );
    let free = free_vibration(&m, 2.0).expect("free vibration");
    let free_y = free.y_hz.expect("a y line");
    assert!((free_y - fy).abs() < 0.1, "free f_y = {free_y}");
    // Over one ball-pass period the y stiffness swings widely: 153.2–179.3 Hz, between the
    // two symmetric cage positions, a ball at the bottom (cage angle 0) and two balls
    // straddling it (π/Z), both among the 72 sampled. At each the shaft sinks straight down
    // and the balls within ±90° carry δ_j = δ₀ cos θ_j, so the frequencies have closed forms
    // (as in `pinned_figures_match_closed_forms`, not through the program's solvers); 1e-6
    // relative covers the Newton solver's residual.
    let (lo, hi) = range_over_ball_pass(&m, 72).expect("range");
    let closed = |cage: f64| {
        let c = ClosedForm::at(&m, cage);
        let f = |kk: f64| (kk / m.mass_kg).sqrt() / std::f64::consts::TAU;
        (f(c.kxx), f(c.kyy))
    };
    let (fx0, fy0) = closed(0.0);
    let (fx1, fy1) = closed(std::f64::consts::PI / m.ball_count as f64);
    assert!((hi.y / fy0 - 1.0).abs() < 1e-6, "{hi:?}: closed form {fy0}");
    assert!((lo.y / fy1 - 1.0).abs() < 1e-6, "{lo:?}: closed form {fy1}");
    assert!(
        (fy1 - 153.2).abs() < 0.05 && (fy0 - 179.29).abs() < 0.01,
        "{fy1} {fy0}"
    );
    // x barely varies: the closed forms' two x frequencies bound its range.
    assert!(
        (hi.x - lo.x - (fx0 - fx1).abs()).abs() < 1e-6 * fx0,
        "x range {lo:?}–{hi:?}, closed forms {fx1}–{fx0}"
    );
}

/// The mass was found by `calibrate`, not typed: calibration from another starting mass lands
/// on the preset's 0.61458 kg (to its five figures).
#[test]
fn preset_mass_is_the_calibrated_one() {
    let s = Scenario::from_preset("6203-polymer-hybrid", &["shaft.mass_kg=1.3".into()])
        .expect("preset");
    let m = calibrate_mass_kg(&s, PAPER_FX_HZ).expect("calibrate");
    assert!((m - 0.61458).abs() < 5e-6, "calibrated mass {m}");
}

/// The sweep's resonance speeds: x at 3050 rpm (paper: 3050), y at 2500 rpm (paper: about 2500).
/// Swept 2200–3300 rpm in 50 rpm steps with the paper sweep's 0.5 s settle and 1 s record; the
/// grid is the paper's, so the peaks are pinned exactly (their neighbours are 25 % lower).
#[test]
fn sweep_resonances_are_the_papers() {
    let m = default_model();
    let cfg = SweepConfig {
        speeds_rpm: SweepConfig::speeds(2200.0, 3300.0, 50.0).expect("speeds"),
        settle_s: 0.5,
        record_s: 1.0,
        max_freq_hz: 1000.0,
        threads: 2,
    };
    let r = run_sweep(&m, &cfg, &|_, _| {}, &AtomicBool::new(false)).expect("sweep");
    assert_eq!(r.resonance_rpm.x, 3050.0, "{:?}", r.resonance_rpm);
    assert_eq!(r.resonance_rpm.y, 2500.0, "{:?}", r.resonance_rpm);
    // The peaks stand out: at least 25 % above both neighbours.
    let amp = |rpm: f64, x: bool| {
        let p = r.points.iter().find(|p| p.rpm == rpm).expect("speed");
        if x {
            p.amplitude_at_bpf_m.x
        } else {
            p.amplitude_at_bpf_m.y
        }
    };
    assert!(amp(3050.0, true) > 1.25 * amp(3000.0, true).max(amp(3100.0, true)));
    assert!(amp(2500.0, false) > 1.25 * amp(2450.0, false).max(amp(2550.0, false)));
}

/// The BPF line and its superharmonic at 3050 rpm against what the model predicts
/// independently of the dynamics (seed, Section 4: superharmonics visible, weaker). As the balls
/// pass, the static equilibrium x_s moves periodically with the cage angle (the varying
/// compliance); its Fourier coefficients X_k at k·BPF, from 64 static equilibria over a ball
/// pass, times the x mode's amplification |H(f)| = 1/√((1 − r²)² + (2ζr)²), r = f/f_x, predict
/// the lines of a linear system. Tolerances: the BPF line within 10 % (measured: 2 %; at
/// resonance ζ and the mode's shape matter most); the 2×BPF line within −20 % / +60 % (measured
/// +25 %: the contact law's δ^{3/2} nonlinearity, acting on the resonant BPF motion, adds a
/// second harmonic that a linear model leaves out, so the line is larger than the prediction).
/// This is a plausibility check of the linear part only; both lines are held to 0.1 % by the
/// harmonic-balance orbit in `bpf_lines_match_the_harmonic_balance_orbit`.
#[test]
fn bpf_lines_match_the_quasi_static_prediction() {
    use ballpass_core::analysis::spectrum::{Window, amplitude_at};
    use ballpass_core::analysis::{RecordSpec, steady_record};
    use ballpass_core::physics::modal::static_equilibrium;
    let m = default_model();
    let z = m.ball_count;
    let n = 64;
    let xs: Vec<f64> = (0..n)
        .map(|i| {
            let cage = std::f64::consts::TAU / z as f64 * i as f64 / n as f64;
            static_equilibrium(&m, cage).expect("equilibrium").0[0]
        })
        .collect();
    let coefficient = |k: usize| {
        let (mut re, mut im) = (0.0, 0.0);
        for (i, x) in xs.iter().enumerate() {
            let a = std::f64::consts::TAU * (k * i) as f64 / n as f64;
            re += x * a.cos();
            im += x * a.sin();
        }
        2.0 * re.hypot(im) / n as f64
    };
    let p = analyse_at(&m, 0.0).expect("modal");
    let (fx, zeta) = (p.natural_frequencies_hz.x, p.damping_ratio.x);
    let h = |f: f64| {
        let r = f / fx;
        1.0 / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt()
    };
    let rec = steady_record(&m, 3050.0, 0.5, 1.0, RecordSpec::displacement(1000.0), None)
        .expect("record");
    let bpf = m.kinematics.frequencies(3050.0, 0.0).bpf_hz;
    let a1 = amplitude_at(&rec.x_m, rec.dt_s, bpf, Window::Hann);
    let a2 = amplitude_at(&rec.x_m, rec.dt_s, 2.0 * bpf, Window::Hann);
    let (p1, p2) = (coefficient(1) * h(bpf), coefficient(2) * h(2.0 * bpf));
    assert!(
        (a1 / p1 - 1.0).abs() < 0.10,
        "BPF line {a1:e} m, predicted {p1:e} m"
    );
    assert!(
        (0.8..1.6).contains(&(a2 / p2)),
        "2×BPF line {a2:e} m, predicted {p2:e} m"
    );
    assert!(
        a2 < 0.01 * a1,
        "the superharmonic is weaker: {a2:e} vs {a1:e}"
    );
}

/// The pinned figures against closed forms that do not go through the program's solvers. With
/// zero clearance and a ball at the bottom, the balls within ±90° carry δ_j = δ₀ cos θ_j (the
/// shaft moves along x only, by symmetry), so:
/// - the static deflection solves F = K δ₀^{3/2} Σ cos^{5/2}θ_j, δ₀ = (F / (K Σ cos^{5/2}θ_j))^{2/3};
/// - the most loaded ball carries Q_max = F / Σ cos^{5/2}θ_j: Stribeck's ratio Z Q_max / F is
///   10 / 2.2836 = 4.379 for ten balls (Stribeck's classic 4.37 for zero clearance);
/// - the tangent stiffness is k_xx = (3/2) K δ₀^{1/2} Σ cos^{5/2}θ_j and
///   k_yy = (3/2) K δ₀^{1/2} Σ cos^{1/2}θ_j sin²θ_j, so f_x = √(k_xx/M)/2π and
///   f_x/f_y = [Σ cos^{5/2}θ / Σ cos^{1/2}θ sin²θ]^{1/2} = 1.1847 (the paper's 212.40/179.95 =
///   1.1803, 0.37 % apart).
///
/// K itself is the Harris contact's (tested against the published worked example in
/// `physics/hertz.rs`). Tolerance 1e-9: exact arithmetic against the Newton solver's 1e-11
/// residual.
#[test]
fn pinned_figures_match_closed_forms() {
    let m = default_model();
    let z = m.ball_count;
    let ClosedForm {
        s52,
        s12,
        delta0,
        kxx,
        ..
    } = ClosedForm::at(&m, 0.0);
    let f = m.force_x_n;
    let p = analyse_at(&m, 0.0).expect("modal");
    assert!(
        (p.static_deflection_m.x / delta0 - 1.0).abs() < 1e-9,
        "{p:?}"
    );
    let q = p.most_loaded_ball.expect("ball").load_n;
    let stribeck = z as f64 * q / f;
    assert!(
        (stribeck - z as f64 / s52).abs() < 1e-9 && (stribeck - 4.379).abs() < 1e-3,
        "{stribeck}"
    );
    let fx = (kxx / m.mass_kg).sqrt() / std::f64::consts::TAU;
    assert!((p.natural_frequencies_hz.x / fx - 1.0).abs() < 1e-9, "{fx}");
    let ratio = (s52 / s12).sqrt();
    assert!((ratio - 1.1847).abs() < 1e-4, "{ratio}");
    let got = p.natural_frequencies_hz.x / p.natural_frequencies_hz.y;
    assert!((got / ratio - 1.0).abs() < 1e-9, "{got} vs {ratio}");
}

/// The periodic response over one ball pass, found without time stepping: Fourier collocation
/// (harmonic balance in the time domain). x(t), y(t) at `n` equally spaced instants of the
/// forcing period T = 1/BPF (the ball pattern repeats every ball pass) satisfy
/// M ẍ + c ẋ + F_r(x, y, θ(t)) = W with θ(t) = ω_c t, the derivatives by the exact
/// differentiation matrix of a trigonometric interpolant. Newton on the 2n equations, the
/// Jacobian from the tangent stiffness, from the static equilibria. Returns the amplitude of
/// harmonic k of x, m.
fn harmonic_balance_x_amplitude(m: &BearingModel, rpm: f64, n: usize, k: usize) -> f64 {
    use ballpass_core::physics::modal::static_equilibrium;
    use nalgebra::{DMatrix, DVector};
    let f = m.kinematics.frequencies(rpm, 0.0);
    let period = 1.0 / f.bpf_hz;
    let w_cage = std::f64::consts::TAU * f.ftf_hz;
    let h = std::f64::consts::TAU / n as f64;
    // d/dt of the interpolant through n points of a T-periodic function (n even).
    let d1 = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            0.0
        } else {
            let s = if (i + n - j).is_multiple_of(2) {
                1.0
            } else {
                -1.0
            };
            let a = (i as f64 - j as f64) * h / 2.0;
            0.5 * s / a.tan() * std::f64::consts::TAU / period
        }
    });
    let d2 = &d1 * &d1;
    let theta: Vec<f64> = (0..n)
        .map(|i| w_cage * period * i as f64 / n as f64)
        .collect();
    let mut u = DVector::zeros(2 * n);
    for (i, &th) in theta.iter().enumerate() {
        let (xs, _) = static_equilibrium(m, th).expect("equilibrium");
        u[2 * i] = xs[0];
        u[2 * i + 1] = xs[1];
    }
    let (mass, c) = (m.mass_kg, m.total_damping_n_s_per_m);
    for _ in 0..50 {
        let mut r = DVector::zeros(2 * n);
        let mut jac = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            let (fr, kt) = m.restoring_force_and_stiffness(u[2 * i], u[2 * i + 1], theta[i]);
            for a in 0..2 {
                let mut acc = 0.0;
                for j in 0..n {
                    acc += (mass * d2[(i, j)] + c * d1[(i, j)]) * u[2 * j + a];
                    jac[(2 * i + a, 2 * j + a)] += mass * d2[(i, j)] + c * d1[(i, j)];
                }
                let w = if a == 0 { m.force_x_n } else { m.force_y_n };
                r[2 * i + a] = acc + fr[a] - w;
                for b in 0..2 {
                    jac[(2 * i + a, 2 * i + b)] += kt[a][b];
                }
            }
        }
        let step = jac.lu().solve(&r).expect("a regular Jacobian");
        u -= &step;
        if step.amax() < 1e-15 {
            break;
        }
    }
    let (mut re, mut im) = (0.0, 0.0);
    for i in 0..n {
        let a = (k * i) as f64 * h;
        re += u[2 * i] * a.cos();
        im += u[2 * i] * a.sin();
    }
    2.0 * re.hypot(im) / n as f64
}

/// The BPF and 2×BPF lines against a second method: the periodic orbit by harmonic balance
/// (above), which keeps the contact law's nonlinearity and the coupling of x and y that the
/// quasi-static prediction of `bpf_lines_match_the_quasi_static_prediction` leaves out. The RK4
/// record's lines at 3050 rpm (at resonance in x) must equal the orbit's within 0.1 %. What
/// the two may differ by: the orbit's truncation, bounded by its change from 32 to 64
/// collocation points (measured 6e-6 and 7e-6 of the lines; required below 1e-4); RK4's error
/// at (ω_x h)⁴ ≈ 1e-11 per step; the free transient after 0.5 s of settling, e^{−ζ ω_x t} ≈
/// e^{−13} (ζ = 0.02 at 212 Hz); and the 1 s Hann line measure's leakage from the BPF line into
/// the 2×BPF one 212 bins away, under 1e-4 of the weaker line. Measured: 3.4e-6 (BPF) and
/// 2.4e-5 (2×BPF); the quasi-static prediction is 25 % off the 2×BPF line.
#[test]
fn bpf_lines_match_the_harmonic_balance_orbit() {
    use ballpass_core::analysis::spectrum::{Window, amplitude_at};
    use ballpass_core::analysis::{RecordSpec, steady_record};
    let m = default_model();
    let rpm = 3050.0;
    let rec =
        steady_record(&m, rpm, 0.5, 1.0, RecordSpec::displacement(1000.0), None).expect("record");
    let bpf = m.kinematics.frequencies(rpm, 0.0).bpf_hz;
    for k in [1usize, 2] {
        let a = amplitude_at(&rec.x_m, rec.dt_s, k as f64 * bpf, Window::Hann);
        let hb64 = harmonic_balance_x_amplitude(&m, rpm, 64, k);
        let hb32 = harmonic_balance_x_amplitude(&m, rpm, 32, k);
        let truncation = (hb64 / hb32 - 1.0).abs();
        assert!(
            truncation < 1e-4,
            "{k}×BPF: 32 vs 64 points {hb32:e} {hb64:e}"
        );
        assert!(
            (a / hb64 - 1.0).abs() < 1e-3,
            "{k}×BPF line {a:e} m, harmonic balance {hb64:e} m"
        );
    }
}
