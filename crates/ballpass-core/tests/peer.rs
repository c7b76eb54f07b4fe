//! An independent code as the reference: the public MATLAB model
//! HakuYuri/Bearing-Dynamics (2-DOF shaft on 8 massless balls, Q = K δ^1.5, K = 1e8 N/m^1.5,
//! 4 µm clearance, 300 N + 300 N, an 8° × 50 µm outer-race spall, ode45), run under GNU Octave
//! 7.3 with its support spring set to zero and its speed held at 1500 rpm, and with its own
//! k_s = 2e6 N/m for the spring figures. The case is `tests/data/peer-hakuyuri-outer-spall.toml`
//! (its header says how the peer's parameters map to ballpass's keys). Every reference figure
//! below is the peer's, not ballpass's; each tolerance says why it is what it is.

use std::path::Path;
use std::sync::Arc;

use ballpass_core::analysis::envelope::envelope;
use ballpass_core::analysis::spectrum::{Window, amplitude_at};
use ballpass_core::analysis::{RecordSpec, free_vibration, steady_record};
use ballpass_core::physics::BearingModel;
use ballpass_core::physics::modal::analyse_at;
use ballpass_core::scenario::Scenario;

const CASE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/peer-hakuyuri-outer-spall.toml"
);

fn model(sets: &[&str]) -> Arc<BearingModel> {
    let o: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let s = Scenario::from_path(Path::new(CASE), &o).expect("peer case validates");
    Arc::new(BearingModel::new(&s.assembly).expect("model"))
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// Static deflection 179.23 µm (the magnitude, at 45°), most loaded ball 231.97 N, linearised
/// modes 4588 and 6797 Hz (the peer's equations evaluated at its equilibrium). Both codes solve
/// the same algebraic equations to far below the peer's printed digits: 0.01 % (one unit in the
/// last printed digit of 4588 Hz is 0.02 %), plus the 1e-4 by which ballpass's K = 1.0001e8
/// (from the groove radius 7.8688 mm) exceeds the peer's 1e8 (δ ∝ K^(−2/3), f ∝ K^(1/3)).
#[test]
fn static_equilibrium_and_modes_are_the_peers() {
    let m = model(&[]);
    let p = analyse_at(&m, 0.0).expect("equilibrium");
    let r = p.static_deflection_m.x.hypot(p.static_deflection_m.y);
    assert!(rel(r, 179.23e-6) < 2e-4, "deflection {r:e} m");
    let q = p.most_loaded_ball.expect("a loaded ball").load_n;
    assert!(rel(q, 231.97) < 1e-4, "most loaded ball {q} N");
    let [lo, hi] = p.modes;
    assert!(rel(lo.frequency_hz, 4588.0) < 2e-4, "{}", lo.frequency_hz);
    assert!(rel(hi.frequency_hz, 6797.0) < 2e-4, "{}", hi.frequency_hz);
    // The load is at 45°: the modes lie along and across it, and are named so.
    assert!((hi.direction_rad.to_degrees() - 45.0).abs() < 0.1, "{hi:?}");
    assert!((lo.direction_rad.to_degrees() + 45.0).abs() < 0.1, "{lo:?}");
    assert_eq!(p.mode_labels(), ["across the load", "along the load"]);
    // The free vibration finds both, above 5 kHz too (it used to stop at 5 kHz and print 1 Hz).
    let free = free_vibration(&m, 0.2).expect("free vibration");
    let [f0, f1] = free.modes_hz;
    let (f0, f1) = (f0.expect("mode 1 found"), f1.expect("mode 2 found"));
    // 0.2 s: 5 Hz bins; the refined peak is within a tenth of a bin of the linearised value
    // (the 1 % offset makes the vibration only slightly nonlinear).
    assert!((f0 - lo.frequency_hz).abs() < 0.5, "{f0}");
    assert!((f1 - hi.frequency_hz).abs() < 0.5, "{f1}");
}

/// With the peer's support spring k_s = 2e6 N/m in parallel: static deflection 111.14 µm and
/// modes 6460 and 7836 Hz (the peer's own values, computed by its equations). Tolerance as above.
#[test]
fn support_spring_case_is_the_peers() {
    let m = model(&["shaft.support_stiffness_n_per_m=2e6"]);
    let p = analyse_at(&m, 0.0).expect("equilibrium");
    let r = p.static_deflection_m.x.hypot(p.static_deflection_m.y);
    assert!(rel(r, 111.14e-6) < 2e-4, "deflection {r:e} m");
    assert!(rel(p.modes[0].frequency_hz, 6460.0) < 2e-4, "{:?}", p.modes);
    assert!(rel(p.modes[1].frequency_hz, 7836.0) < 2e-4, "{:?}", p.modes);
}

/// The running case at 1500 rpm (BPFO = 1000/13 Hz exactly: a period is 13 ms, 6500 steps):
/// settled 0.2 s (the damping c/2M = 6250 1/s takes transients away within milliseconds),
/// recorded 40 BPFO periods (0.52 s) so that every harmonic of the BPFO is on an exact whole
/// number of cycles, lines read by the exact-frequency DFT (no scalloping).
#[test]
fn vibration_lines_are_the_peers() {
    let m = model(&[]);
    let bpfo = m.kinematics.frequencies(1500.0, 0.0).bpfo_hz;
    assert!(rel(bpfo, 1000.0 / 13.0) < 1e-12, "BPFO {bpfo}");
    // The full rate (no decimation): the peak below is one sample of the impacts' ringing.
    let rec = steady_record(&m, 1500.0, 0.2, 0.52, RecordSpec::both(f64::INFINITY), None)
        .expect("record");
    let dt = rec.dt_s;
    // y displacement at 1, 2, 3 × BPFO: 8.850, 8.248, 6.292 µm. Tolerance 0.5 %: the two codes
    // integrate the same equations (ballpass fixed-step RK4 at 2 µs, the peer ode45 with its
    // default tolerances, relative 1e-3), whose error on the line amplitudes is of that order.
    for (k, peer_um) in [(1.0, 8.850), (2.0, 8.248), (3.0, 6.292)] {
        let a = amplitude_at(&rec.y_m, dt, k * bpfo, Window::Hann) * 1e6;
        println!("y at {k} × BPFO: {a:.4} µm (peer {peer_um})");
        assert!(
            rel(a, peer_um) < 0.005,
            "{k} × BPFO: {a} µm, peer {peer_um} µm"
        );
    }
    // Envelope of the y acceleration (central differences of the velocity), band-passed
    // 2–10 kHz by this test's pipeline (ballpass's FFT band-pass and Hilbert envelope), at 1× and
    // 5× BPFO. The issue quotes 1484 and 1337 m/s² for a pipeline it does not state; the peer,
    // run here under GNU Octave 7.3 (ode45, default tolerances, output every 2 µs, its own
    // functions, support spring 0, speed held) and put through this pipeline on the same
    // 0.2 s + 0.52 s, gives 1507.2 and 1383.6 m/s² (and reproduces the displacement
    // lines and peak to their printed digits), so those are the reference. Tolerance 1 %: the
    // envelope differentiates the velocity and demodulates the impacts, which amplifies the
    // integrators' differences in the impact transients.
    let ay = &rec.ay_m_s2;
    let env = envelope(ay, dt, 2000.0, 10_000.0);
    for (k, peer) in [(1.0, 1507.2), (5.0, 1383.6)] {
        let a = amplitude_at(&env, dt, k * bpfo, Window::Hann);
        println!("envelope at {k} × BPFO: {a:.1} m/s² (peer {peer})");
        assert!(rel(a, peer) < 0.01, "{k} × BPFO: {a} m/s², peer {peer}");
    }
    // Peak |a_y| 36.4e3 m/s². Tolerance 3 %: a peak is one sample of an impact's ringing at the
    // 4.6–6.8 kHz modes, where fixed-step RK4 and ode45's adaptive steps differ most.
    let peak = ay.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    println!("peak |a_y|: {peak:.0} m/s² (peer 36400)");
    assert!(rel(peak, 36.4e3) < 0.03, "peak |a_y| {peak} m/s²");
}
