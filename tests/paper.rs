//! The seed paper's headline results, reproduced by the default preset (issue #2, item 8).
//!
//! Only the shaft mass was chosen (so that f_x = 212.40 Hz); f_y and both resonance speeds are
//! consequences of the model. The pinned values below are what the model gives; their tolerances
//! allow for floating-point differences between machines, not for modelling changes.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use ballpass::analysis::sweep::{SweepConfig, run_sweep};
use ballpass::analysis::{calibrate_mass_kg, free_vibration};
use ballpass::physics::BearingModel;
use ballpass::physics::modal::{analyse_at, range_over_ball_pass};
use ballpass::scenario::Scenario;

const PAPER_FX_HZ: f64 = 212.40;
const PAPER_FY_HZ: f64 = 179.95;

fn default_model() -> Arc<BearingModel> {
    let s = Scenario::from_preset("6203-polymer-hybrid", &[]).expect("default preset");
    Arc::new(BearingModel::new(&s.assembly).expect("model"))
}

/// The x natural frequency is the paper's 212.40 Hz within 1 % (the requirement), both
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
    // Over one ball-pass period the y stiffness swings widely: 153.2–179.3 Hz.
    let (lo, hi) = range_over_ball_pass(&m, 72).expect("range");
    assert!(
        (lo.y - 153.2).abs() < 0.1 && (hi.y - 179.29).abs() < 0.05,
        "{lo:?} {hi:?}"
    );
    assert!(hi.x - lo.x < 0.5, "x barely varies: {lo:?} {hi:?}");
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
    // Superharmonics of the BPF are visible with lower amplitude (seed, Section 4): at 3050 rpm
    // the 2×BPF line in x is present but below the BPF line.
    let p = r.points.iter().find(|p| p.rpm == 3050.0).expect("3050");
    let df = p.resolution_hz;
    let bin = |f: f64| (f / df).round() as usize;
    let a1 = p.x_m[bin(p.bpf_hz)];
    let a2 = p.x_m[bin(2.0 * p.bpf_hz)];
    assert!(a2 > 0.0 && a2 < a1, "2xBPF {a2} vs BPF {a1}");
}
