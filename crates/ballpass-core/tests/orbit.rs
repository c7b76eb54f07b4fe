//! Periodic orbits of the bearing by shooting (`analysis::orbit`), checked against what does not
//! go through the shooting: the RK4 record the sweep measures, the step kernel itself, Liouville's
//! formula for the product of the multipliers, the Lyapunov exponent of `poincare`, and the
//! period-2 motion the nonlinear lab finds on the loose bearing.

use std::sync::Arc;

use ballpass_core::analysis::orbit::{Orbit, OrbitConfig, find_orbit};
use ballpass_core::analysis::poincare::{SectionConfig, default_transient_s, section};
use ballpass_core::analysis::spectrum::{Window, amplitude_at};
use ballpass_core::analysis::{RecordSpec, steady_record};
use ballpass_core::physics::{BearingModel, Simulation};
use ballpass_core::scenario::Scenario;

fn model(sets: &[&str]) -> Arc<BearingModel> {
    let o: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let s = Scenario::from_preset("6203-polymer-hybrid", &o).expect("preset");
    Arc::new(BearingModel::new(&s.assembly).expect("model"))
}

fn orbit(m: &Arc<BearingModel>, rpm: f64, period: usize) -> Orbit {
    let cfg = OrbitConfig {
        period,
        transient_s: 0.5,
    };
    find_orbit(m, rpm, &cfg, None).expect("orbit")
}

/// The paper's bearing at its x resonance (3050 rpm): the period-1 orbit is stable and its
/// amplitude at the BPF is the steady RK4 record's as the sweep measures it (1 s, Hann) within
/// 0.1 % (the record matches a harmonic-balance orbit to 3e-6, tests/paper.rs; the orbit's step
/// is T/⌈T/dt⌉, within 1 % of the record's, and RK4's error at it ~1e-11). The product of the
/// multipliers is det Φ = exp(∫ tr A dt) = exp(−2 (c/M) T) exactly (Liouville), and each
/// modulus is close to exp(−(c/2M) T): the contacts' stiffness varies little over a ball pass.
#[test]
fn the_papers_orbit_is_the_sweeps_steady_motion() {
    let m = model(&[]);
    let o = orbit(&m, 3050.0, 1);
    assert!(o.stable, "{:?}", o.multipliers);
    let rec = steady_record(&m, 3050.0, 0.5, 1.0, RecordSpec::displacement(1000.0), None)
        .expect("record");
    let bpf = m.kinematics.frequencies(3050.0, 0.0).bpf_hz;
    let a = amplitude_at(&rec.x_m, rec.dt_s, bpf, Window::Hann);
    assert!(
        (o.amplitude_at_bpf_m[0] / a - 1.0).abs() < 1e-3,
        "orbit {:e} m, record {a:e} m",
        o.amplitude_at_bpf_m[0]
    );
    let cm = m.total_damping_n_s_per_m / m.mass_kg;
    let product: f64 = o.multipliers.iter().map(|z| z[0].hypot(z[1])).product();
    let liouville = (-2.0 * cm * o.period_s).exp();
    assert!(
        (product / liouville - 1.0).abs() < 1e-8,
        "Π|μ| = {product}, exp(−2cT/M) = {liouville}"
    );
    for z in &o.multipliers {
        let r = z[0].hypot(z[1]).ln() / o.period_s;
        assert!((r / (-0.5 * cm) - 1.0).abs() < 0.05, "{z:?}: ln|μ|/T = {r}");
    }
}

/// The orbit stepped by the program's own step kernel (a `Simulation` with the orbit's step, from
/// the orbit's state with the cage at 0) returns to itself after one period: the shooting's RK4
/// and the kernel's integrate the same equations with the same steps, to rounding.
#[test]
fn the_step_kernel_closes_the_orbit() {
    let m = model(&[]);
    let o = orbit(&m, 3050.0, 1);
    let h = o.period_s / o.steps as f64;
    let mk = Arc::new(m.with_time_step_s(h));
    let mut sim = Simulation::new(Arc::clone(&mk));
    sim.set_shaft_speed_rpm(3050.0);
    sim.set_target_shaft_speed_rpm(3050.0);
    sim.set_cage_angle_rad(0.0);
    sim.set_state(o.state);
    for _ in 0..o.steps {
        sim.step().expect("step");
    }
    let end = sim.state();
    let size = o.peak_to_peak_m[0].max(o.peak_to_peak_m[1]);
    for (d, (e, s)) in end.iter().zip(&o.state).take(2).enumerate() {
        assert!(
            (e - s).abs() < 1e-6 * size,
            "x{d}: {e:e} after a period, {s:e} at the start"
        );
    }
}

/// A stable orbit's largest multiplier gives the largest Lyapunov exponent: ln|μ₁|/T against
/// `poincare`'s λ₁ (from two trajectories 1 nm apart, renormalised each period) within 5 %
/// (the renormalised estimate's spread over its 200 periods, as tests/nonlinear.rs allows 2 %
/// against −c/2M at fewer periods).
#[test]
fn the_largest_multiplier_is_the_lyapunov_exponent() {
    let m = model(&[]);
    let o = orbit(&m, 2000.0, 1);
    assert!(o.stable);
    let cfg = SectionConfig {
        periods: 200,
        transient_s: 0.5,
        lyapunov: true,
        ..SectionConfig::default()
    };
    let sec = section(&m, 2000.0, &cfg, None).expect("section");
    let l = sec.lyapunov.expect("λ₁").exponent_per_s;
    let from_mu = o.largest_multiplier().ln() / o.period_s;
    assert!(
        (from_mu / l - 1.0).abs() < 0.05,
        "ln|μ₁|/T = {from_mu} /s, λ₁ = {l} /s"
    );
}

/// The loose bearing (20 µm clearance, 4 N·s/m) at 2400 rpm moves with period 2 (the lab's
/// bifurcation and hysteresis tests): its period-1 orbit still exists but is unstable through a
/// real multiplier below −1 — the signature of a period doubling — and the period-2 orbit found
/// from the settled motion is stable, with the peak-to-peak that `poincare`'s section of the
/// settled motion measures (the lab's 11 µm in y) within 3 % (the section samples the motion only
/// at the ball passes' phases, 48 periods after its default transient).
#[test]
fn the_loose_bearings_period_one_orbit_has_doubled() {
    let m = model(&[
        "geometry.radial_clearance_m=20e-6",
        "shaft.damping_n_s_per_m=4",
    ]);
    let guess = find_orbit(
        &m,
        2400.0,
        &OrbitConfig {
            period: 1,
            transient_s: 0.0,
        },
        None,
    )
    .expect("the period-1 orbit");
    assert!(!guess.stable, "{:?}", guess.multipliers);
    let flip = guess.multipliers[0];
    assert!(
        flip[1].abs() < 1e-9 && flip[0] < -1.0,
        "the largest multiplier {flip:?} is not real and below −1"
    );
    let two = find_orbit(
        &m,
        2400.0,
        &OrbitConfig {
            period: 2,
            transient_s: 4.0,
        },
        None,
    )
    .expect("a period-2 orbit");
    assert!(two.stable, "{:?}", two.multipliers);
    assert!(two.peak_to_peak_m[1] > 2.0 * guess.peak_to_peak_m[1]);
    let cfg = SectionConfig {
        periods: 48,
        transient_s: default_transient_s(&m),
        lyapunov: false,
        ..SectionConfig::default()
    };
    let sec = section(&m, 2400.0, &cfg, None).expect("section");
    let r = two.peak_to_peak_m[1] / sec.peak_to_peak_m[1];
    assert!(
        (r - 1.0).abs() < 0.03,
        "period-2 orbit {:e} m, settled section {:e} m peak-to-peak in y",
        two.peak_to_peak_m[1],
        sec.peak_to_peak_m[1]
    );
}

/// What has no orbit of one ball pass is refused by name.
#[test]
fn excitations_of_other_periods_are_refused() {
    let m = model(&["defect.0.kind=outer"]);
    let e = find_orbit(
        &m,
        2000.0,
        &OrbitConfig {
            period: 1,
            transient_s: 0.1,
        },
        None,
    )
    .expect_err("a defect");
    assert!(e.to_string().contains("defect"), "{e}");
    let m = model(&[]);
    let e = find_orbit(
        &m,
        2000.0,
        &OrbitConfig {
            period: 0,
            transient_s: 0.1,
        },
        None,
    )
    .expect_err("period 0");
    assert!(e.to_string().contains("--period"), "{e}");
}
