//! Periodic orbits of the bearing by shooting (`analysis::orbit`), checked against what does not
//! go through the shooting: the RK4 record the sweep measures, the step kernel itself, Liouville's
//! formula for the product of the multipliers, the Lyapunov exponent of `poincare`, and the
//! period-2 motion the nonlinear lab finds on the loose bearing.

use std::f64::consts::TAU;
use std::sync::Arc;

use std::sync::atomic::AtomicBool;

use ballpass_core::analysis::lab::{BifurcationConfig, ParamSpace, run_bifurcation};
use ballpass_core::analysis::orbit::{
    Branch, BranchPoint, ContinuationConfig, Orbit, OrbitConfig, continue_branch, find_orbit,
};
use ballpass_core::analysis::poincare::{Periodicity, SectionConfig, default_transient_s, section};
use ballpass_core::analysis::spectrum::{Window, amplitude_at};
use ballpass_core::analysis::sweep::Direction;
use ballpass_core::analysis::{RecordSpec, steady_record};
use ballpass_core::physics::{BearingModel, Simulation};
use ballpass_core::scenario::Scenario;
use ballpass_core::scenario::ScenarioFile;
use ballpass_core::scenario::params::ParamKey;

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

/// A period of no excitation periods, or one spanning more ball passes than an orbit may, is
/// refused by name.
#[test]
fn periods_out_of_range_are_refused() {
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
    // 64 periods of the unbalanced bearing's 25 passes: 1600 > 1024.
    let m = model(&[COMMENSURATE_PITCH, "shaft.unbalance_kg_m=1e-5"]);
    let e = find_orbit(
        &m,
        2000.0,
        &OrbitConfig {
            period: 64,
            transient_s: 0.1,
        },
        None,
    )
    .expect_err("too long");
    assert!(e.to_string().contains("1024 ball passes"), "{e}");
}

fn loose() -> Arc<BearingModel> {
    model(&[
        "geometry.radial_clearance_m=20e-6",
        "shaft.damping_n_s_per_m=4",
    ])
}

fn branch(m: &Arc<BearingModel>, period: usize, from: f64, to: f64) -> Branch {
    let cfg = ContinuationConfig {
        period,
        from,
        to,
        max_points: 400,
        first_step: 0.01,
        max_step: 0.02,
        transient_s: 4.0,
    };
    continue_branch(
        &|p| Ok((Arc::clone(m), p)),
        "operation.shaft_speed_rpm",
        &cfg,
        &|_, _| {},
        &AtomicBool::new(false),
    )
    .expect("branch")
}

/// The loose bearing's period-2 branch through 2300–2500 rpm is an S: a stable low branch, a
/// fold, an unstable middle branch (a saddle: a real multiplier above +1) that no sweep can
/// settle on, a second fold, a stable high branch — the hysteresis band of
/// `up_and_down_continuation_differ_inside_the_hysteresis_band` (tests/nonlinear.rs). Brute
/// force, up and down through the band every 10 rpm (the lab's bifurcation), leaves each stable
/// branch at its fold: the up run is last on the low branch less than two steps below the upper
/// fold, the down run last on the high branch less than two steps above the lower one (each
/// run's point assigned to the branch nearer in peak-to-peak). Two steps, not one: near a fold
/// the saddle closes in on the stable orbit (2.4 µm apart in y 1 rpm before it, where one 10 rpm
/// step moves the orbit by 2.4 µm), so a run that starts each value from the last one's orbit
/// can cross the saddle one step early (measured: last on the low branch at 2470 rpm, fold at
/// 2480.7; last on the high branch at 2360, fold at 2350.5). Both stable branches' peak-to-peak in y equal the
/// settled runs' within 3 % at 2400 rpm (the runs sample 48 periods after their transient).
#[test]
fn the_folds_sit_where_the_sweeps_jump() {
    let m = loose();
    let b = branch(&m, 2, 2300.0, 2500.0);
    assert!(b.stopped.contains("end of the range"), "{}", b.stopped);
    let folds: Vec<f64> = b
        .bifurcations
        .iter()
        .filter(|f| f.kind == "fold")
        .map(|f| f.value)
        .collect();
    assert_eq!(folds.len(), 2, "{:?}", b.bifurcations);
    let (lower, upper) = (folds[0].min(folds[1]), folds[0].max(folds[1]));
    // The middle branch, between the folds, is a saddle.
    let middle: Vec<&BranchPoint> = b
        .points
        .iter()
        .skip_while(|p| p.value < upper - 1.0)
        .skip(2)
        .take_while(|p| p.value > lower + 1.0)
        .collect();
    assert!(!middle.is_empty());
    for p in &middle {
        let mu = p.orbit.multipliers[0];
        assert!(
            !p.orbit.stable && mu[0] > 1.0 && mu[1].abs() < 1e-9,
            "{} {mu:?}",
            p.value
        );
    }
    // Brute force up and down.
    let o: Vec<String> = [
        "geometry.radial_clearance_m=20e-6",
        "shaft.damping_n_s_per_m=4",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let file = ScenarioFile::from_preset("6203-polymer-hybrid", &o).expect("file");
    let space = ParamSpace::new(file, "test").expect("space");
    let values: Vec<f64> = (0..=20).map(|i| 2300.0 + 10.0 * i as f64).collect();
    let cfg = BifurcationConfig {
        param: ParamKey::SPEED,
        values: values.clone(),
        section: SectionConfig {
            periods: 48,
            transient_s: default_transient_s(&m),
            lyapunov: false,
            ..SectionConfig::default()
        },
        directions: vec![Direction::Up, Direction::Down],
    };
    let runs = run_bifurcation(&space, &cfg, &|_, _| {}, &AtomicBool::new(false)).expect("runs");
    let ptp = |d: usize, v: f64| {
        runs[d]
            .points
            .iter()
            .find(|p| p.value == v)
            .expect("value")
            .peak_to_peak_m[1]
    };
    // The branch's low and high segments: before its first turn and after its second.
    let turn = |from: usize, up: bool| {
        (from + 1..b.points.len())
            .find(|&i| (b.points[i].value < b.points[i - 1].value) == up)
            .expect("a turn")
    };
    let first_turn = turn(1, true);
    let second_turn = turn(first_turn, false);
    let on = |seg: &[BranchPoint], v: f64| {
        // The segment's peak-to-peak in y at v, linearly between its points.
        seg.windows(2)
            .find(|w| (w[0].value - v) * (w[1].value - v) <= 0.0)
            .map(|w| {
                let f = (v - w[0].value) / (w[1].value - w[0].value);
                w[0].orbit.peak_to_peak_m[1] * (1.0 - f) + w[1].orbit.peak_to_peak_m[1] * f
            })
    };
    let (low_seg, high_seg) = (&b.points[..first_turn], &b.points[second_turn - 1..]);
    // Which branch a run's point is on: the nearer in peak-to-peak where both exist.
    let is_low = |d: usize, v: f64| match (on(low_seg, v), on(high_seg, v)) {
        (Some(l), Some(h)) => (ptp(d, v) - l).abs() < (ptp(d, v) - h).abs(),
        (Some(_), None) => true,
        _ => false,
    };
    let step = 10.0;
    // Up: the last value on the low branch, and the fold above it within one step.
    let last_low = values
        .iter()
        .copied()
        .filter(|&v| is_low(0, v))
        .fold(f64::NAN, f64::max);
    assert!(
        last_low < upper && upper < last_low + 2.0 * step,
        "upper fold {upper:.1} rpm, the up run last on the low branch at {last_low}"
    );
    // Down: the last value on the high branch, and the fold below it within one step.
    let last_high = values
        .iter()
        .copied()
        .filter(|&v| !is_low(1, v))
        .fold(f64::NAN, f64::min);
    assert!(
        last_high - 2.0 * step < lower && lower < last_high,
        "lower fold {lower:.1} rpm, the down run last on the high branch at {last_high}"
    );
    // The stable branches at 2400 rpm against the settled runs there.
    let near = |stable_side: &dyn Fn(&BranchPoint) -> bool| {
        b.points
            .iter()
            .filter(|p| p.orbit.stable && stable_side(p))
            .min_by(|a, b| {
                (a.value - 2400.0)
                    .abs()
                    .total_cmp(&(b.value - 2400.0).abs())
            })
            .expect("a point near 2400 rpm")
    };
    let low = near(&|p: &BranchPoint| p.orbit.peak_to_peak_m[1] < 1.6e-5);
    let high = near(&|p: &BranchPoint| p.orbit.peak_to_peak_m[1] >= 1.6e-5);
    for (p, d, name) in [(low, 0usize, "low/up"), (high, 1, "high/down")] {
        assert!(
            (p.value - 2400.0).abs() < 5.0,
            "{name}: nearest point {}",
            p.value
        );
        let r = p.orbit.peak_to_peak_m[1] / ptp(d, 2400.0);
        assert!(
            (r - 1.0).abs() < 0.03,
            "{name}: branch {:e} m, run {:e} m",
            p.orbit.peak_to_peak_m[1],
            ptp(d, 2400.0)
        );
    }
}

/// Followed from 2500 down to 2300 rpm the same branch has the same two folds (within 1 rpm):
/// the continuation does not depend on the direction it runs in.
#[test]
fn the_branch_is_the_same_followed_backwards() {
    let m = loose();
    let folds = |b: &Branch| {
        let mut f: Vec<f64> = b
            .bifurcations
            .iter()
            .filter(|f| f.kind == "fold")
            .map(|f| f.value)
            .collect();
        f.sort_by(f64::total_cmp);
        f
    };
    let (a, b) = (
        folds(&branch(&m, 2, 2300.0, 2500.0)),
        folds(&branch(&m, 2, 2500.0, 2300.0)),
    );
    assert_eq!(a.len(), 2, "{a:?}");
    assert_eq!(b.len(), 2, "{b:?}");
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1.0, "{a:?} {b:?}");
    }
}

/// The period-1 branch of the loose bearing loses its stability through −1 (a period doubling)
/// on its way to 2400 rpm, and where it does, brute force turns from period 1 to period 2: the
/// section 20 rpm below the last period doubling is period 1... the section 20 rpm above,
/// period 2.
#[test]
fn a_period_doubling_is_where_period_two_begins() {
    let m = loose();
    let b = branch(&m, 1, 2100.0, 2400.0);
    let pd = b
        .bifurcations
        .iter()
        .filter(|f| f.kind == "period-doubling")
        .map(|f| f.value)
        .fold(f64::NAN, f64::max);
    assert!(pd.is_finite(), "{:?}", b.bifurcations);
    let last = b.points.last().expect("points");
    assert!(!last.orbit.stable && last.orbit.multipliers[0][0] < -1.0);
    let cfg = SectionConfig {
        periods: 48,
        transient_s: default_transient_s(&m),
        lyapunov: false,
        ..SectionConfig::default()
    };
    let below = section(&m, pd - 20.0, &cfg, None).expect("below");
    let above = section(&m, pd + 20.0, &cfg, None).expect("above");
    assert_eq!(
        below.periodicity,
        Periodicity::Period(1),
        "at {:.0} rpm",
        pd - 20.0
    );
    assert_eq!(
        above.periodicity,
        Periodicity::Period(2),
        "at {:.0} rpm",
        pd + 20.0
    );
}

/// Branch switching: at the loose bearing's period doubling (about 2217 rpm) the period-2
/// branch is found next to it and followed on. Its orbits are period 2 and not period 1 again
/// (P(s) ≠ s), stable just past the doubling (a supercritical doubling: the brute-force section
/// there is period 2), and each is the motion brute force settles on: at the branch's point
/// nearest 20 rpm past the doubling, the section's peak-to-peak in x and y (48 periods after
/// its transient) equals the orbit's within 1 % (measured: 0.02 % in x and y at 2235.9 rpm; the
/// section's run still carries a little of its transient). Near the doubling the two new orbits sit on
/// either side of the old one and close in on it: the period-2 orbit's distance from the
/// period-1 orbit grows away from the doubling.
#[test]
fn the_period_doubled_branch_is_switched_onto() {
    use ballpass_core::analysis::orbit::switch_at_period_doubling;
    let m = loose();
    let cfg = ContinuationConfig {
        period: 1,
        from: 2100.0,
        to: 2400.0,
        max_points: 400,
        first_step: 0.01,
        max_step: 0.02,
        transient_s: 4.0,
    };
    let at = |p: f64| Ok((Arc::clone(&m), p));
    let parent = continue_branch(
        &at,
        "operation.shaft_speed_rpm",
        &cfg,
        &|_, _| {},
        &AtomicBool::new(false),
    )
    .expect("branch");
    let pd = parent
        .bifurcations
        .iter()
        .filter(|f| f.kind == "period-doubling")
        .map(|f| f.value)
        .fold(f64::NAN, f64::max);
    let sw = switch_at_period_doubling(&at, &parent, pd, &cfg, &|_, _| {}, &AtomicBool::new(false))
        .expect("switched");
    let b = &sw.branch;
    assert_eq!(sw.parent_period, 1);
    assert!(
        b.points.len() >= 5,
        "{} points: {}",
        b.points.len(),
        b.stopped
    );
    let first = &b.points[0];
    assert!(
        (first.value - pd).abs() < 0.03 * 300.0 && first.value > pd,
        "the branch starts next to the doubling: {} vs {pd}",
        first.value
    );
    for p in &b.points {
        assert_eq!(p.orbit.period, 2);
    }
    // Period 2, not period 1: half its period does not close it (the shooting's own
    // one-ball-pass map, checked by the period-1 orbit at the same speed being elsewhere).
    let p1 = find_orbit(
        &m,
        first.value,
        &OrbitConfig {
            period: 1,
            transient_s: 0.0,
        },
        Some(
            parent
                .points
                .iter()
                .min_by(|a, b| {
                    (a.value - first.value)
                        .abs()
                        .total_cmp(&(b.value - first.value).abs())
                })
                .unwrap()
                .orbit
                .state,
        ),
    )
    .expect("the period-1 orbit there");
    let dist = |a: &[f64; 4], b: &[f64; 4]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let d_first = dist(&first.orbit.state, &p1.state);
    assert!(
        d_first > 1e-10,
        "the period-2 orbit is the period-1 orbit again"
    );
    assert!(
        first.orbit.stable,
        "stable past a supercritical doubling: {:?}",
        first.orbit.multipliers
    );
    // Farther from the doubling, farther from the period-1 orbit.
    let later = b
        .points
        .iter()
        .find(|p| p.value > pd + 10.0 && p.value < pd + 40.0)
        .expect("a point 10–40 rpm past");
    let p1_later = find_orbit(
        &m,
        later.value,
        &OrbitConfig {
            period: 1,
            transient_s: 0.0,
        },
        Some(p1.state),
    )
    .expect("period 1 later");
    assert!(
        dist(&later.orbit.state, &p1_later.state) > d_first,
        "{} at {} vs {d_first} at {}",
        dist(&later.orbit.state, &p1_later.state),
        later.value,
        first.value
    );
    // Brute force settles on it.
    let near = b
        .points
        .iter()
        .min_by(|a, c| {
            (a.value - (pd + 20.0))
                .abs()
                .total_cmp(&(c.value - (pd + 20.0)).abs())
        })
        .unwrap();
    let sec = section(
        &m,
        near.value,
        &SectionConfig {
            periods: 48,
            transient_s: default_transient_s(&m),
            lyapunov: false,
            ..SectionConfig::default()
        },
        None,
    )
    .expect("section");
    eprintln!(
        "doubling at {pd:.2}; period-2 branch from {:.2} ({} points, {}); at {:.1} rpm \
         peak-to-peak orbit {:?}, brute force {:?}",
        first.value,
        b.points.len(),
        b.stopped,
        near.value,
        near.orbit.peak_to_peak_m,
        sec.peak_to_peak_m
    );
    assert_eq!(sec.periodicity, Periodicity::Period(2), "at {}", near.value);
    for axis in 0..2 {
        let (a, o) = (sec.peak_to_peak_m[axis], near.orbit.peak_to_peak_m[axis]);
        assert!(
            (a - o).abs() < 0.01 * o,
            "axis {axis} at {:.1} rpm: brute force {a:.4e} m, orbit {o:.4e} m",
            near.value
        );
    }
}

fn preset_model(preset: &str, sets: &[&str]) -> Arc<BearingModel> {
    let o: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let s = Scenario::from_preset(preset, &o).expect("preset");
    Arc::new(BearingModel::new(&s.assembly).expect("model"))
}

/// The seed bearing on a pitch circle of 6 D (25.56 mm for its 25.995): γ = D/d_m = 1/6, the
/// cage turns at (1 − γ)/2 = 5/12 of the shaft, BPF = Z·5/12 f_s = 25/6 f_s, so the shaft turns
/// 6/25 of a turn per ball pass and the ball spins (d_m/2D)(1 − γ²) = 35/12 f_s, 0.7 of a turn.
const COMMENSURATE_PITCH: &str = "geometry.pitch_diameter_m=0.02556";

/// The orbit stepped by the program's step kernel from its state, every angle at 0, with the
/// orbit's own step: the distance it ends from where it began after one period, relative to
/// its size. The two integrate the same equations with the same steps (split at a rectangular
/// defect's edges alike), so this is rounding.
fn kernel_closure(m: &Arc<BearingModel>, o: &Orbit) -> f64 {
    let h = o.period_s / o.steps as f64;
    let mut sim = Simulation::new(Arc::new(m.with_time_step_s(h)));
    sim.set_shaft_speed_rpm(o.rpm);
    sim.set_target_shaft_speed_rpm(o.rpm);
    sim.set_state(o.state);
    for _ in 0..o.steps {
        sim.step().expect("step");
    }
    let size = o.peak_to_peak_m[0].max(o.peak_to_peak_m[1]);
    (0..2)
        .map(|d| (sim.state()[d] - o.state[d]).abs() / size)
        .fold(0.0, f64::max)
}

/// A still outer race's defect is fixed in space: the balls' pattern and the defect are back
/// as they were after every ball pass, so the excitation's period is one ball pass (the
/// preset's rectangular pit and a half-sine one). The orbit is stable, the step kernel closes
/// it to rounding (1e-6 of its size: the kernel's split steps and the flow's meet the same
/// edge crossings), and the ball in the pit shows: the peak-to-peak exceeds the healthy
/// bearing's orbit's.
#[test]
fn an_outer_race_defect_repeats_every_ball_pass() {
    let healthy = orbit(&model(&[]), 3050.0, 1);
    for profile in ["rectangular", "half-sine"] {
        let set = format!("defect.0.profile={profile}");
        let m = preset_model("6203-outer-race-fault", &[set.as_str()]);
        let o = orbit(&m, 3050.0, 1);
        assert_eq!(o.ball_passes, 1, "{profile}");
        assert!(o.stable, "{profile}: {:?}", o.multipliers);
        let c = kernel_closure(&m, &o);
        assert!(
            c < 1e-6,
            "{profile}: the kernel ends {c:e} of the orbit's size away"
        );
        assert!(
            o.peak_to_peak_m[0] > 1.5 * healthy.peak_to_peak_m[0],
            "{profile}: {:?} against healthy {:?}",
            o.peak_to_peak_m,
            healthy.peak_to_peak_m
        );
    }
}

/// An unbalance turns with the shaft: on the commensurate pitch circle the shaft has made 6
/// whole turns after 25 ball passes, the excitation's period. The orbit over it is the motion
/// the simulation settles to (1 s of periods from rest with the orbit's step, the transient
/// decaying as e^{−(c/2M) t} = e^{−24}: within 1e-6 of its size), the kernel closes it, and it
/// carries the unbalance's 1× response: its peak-to-peak in y, where gravity does not act, is
/// more than twice the healthy orbit's.
#[test]
fn an_unbalance_has_the_common_period_of_shaft_and_ball_pass() {
    let healthy = orbit(&model(&[COMMENSURATE_PITCH]), 3050.0, 1);
    assert_eq!(healthy.ball_passes, 1);
    let m = model(&[COMMENSURATE_PITCH, "shaft.unbalance_kg_m=1e-5"]);
    let o = orbit(&m, 3050.0, 1);
    assert_eq!(o.ball_passes, 25);
    let shaft_turns = o.period_s * 3050.0 / 60.0;
    assert!((shaft_turns - 6.0).abs() < 1e-9, "{shaft_turns}");
    assert!(o.stable, "{:?}", o.multipliers);
    let c = kernel_closure(&m, &o);
    assert!(c < 1e-6, "the kernel ends {c:e} of the orbit's size away");
    // Settled from rest.
    let h = o.period_s / o.steps as f64;
    let mut sim = Simulation::new(Arc::new(m.with_time_step_s(h)));
    sim.set_shaft_speed_rpm(3050.0);
    sim.set_target_shaft_speed_rpm(3050.0);
    let periods = (1.0 / o.period_s).ceil() as usize;
    for _ in 0..periods * o.steps {
        sim.step().expect("step");
    }
    let size = o.peak_to_peak_m[0].max(o.peak_to_peak_m[1]);
    for d in 0..4 {
        let scale = if d < 2 {
            size
        } else {
            size * TAU * 3050.0 / 60.0
        };
        assert!(
            (sim.state()[d] - o.state[d]).abs() < 1e-6 * scale,
            "state {d}: settled {:e}, orbit {:e}",
            sim.state()[d],
            o.state[d]
        );
    }
    assert!(
        o.peak_to_peak_m[1] > 2.0 * healthy.peak_to_peak_m[1],
        "{:?} against healthy {:?}",
        o.peak_to_peak_m,
        healthy.peak_to_peak_m
    );
}

/// A defect on the inner race turns with the shaft (25 ball passes, as the unbalance); one on a
/// ball comes back with its ball after a cage turn (Z = 10 passes) and the ball has spun 7
/// times by then, so 10. The kernel closes both orbits.
#[test]
fn turning_defects_have_the_common_period_of_their_clocks() {
    for (preset, passes) in [("6203-inner-race-fault", 25), ("6203-ball-fault", 10)] {
        let m = preset_model(preset, &[COMMENSURATE_PITCH]);
        let o = orbit(&m, 3050.0, 1);
        assert_eq!(o.ball_passes, passes, "{preset}");
        let c = kernel_closure(&m, &o);
        assert!(
            c < 1e-6,
            "{preset}: the kernel ends {c:e} of the orbit's size away"
        );
    }
}

/// On the paper's own pitch circle the shaft turns 0.2405… of a turn per ball pass, which no
/// whole number of passes up to 256 makes whole: the excitation is quasi-periodic and the
/// orbit is refused with the clock and its ratio; random slip, which repeats nothing, is
/// refused too.
#[test]
fn incommensurate_excitations_have_no_orbit() {
    let m = model(&["shaft.unbalance_kg_m=1e-5"]);
    let e = find_orbit(
        &m,
        3050.0,
        &OrbitConfig {
            period: 1,
            transient_s: 0.1,
        },
        None,
    )
    .expect_err("quasi-periodic");
    let msg = e.to_string();
    for want in [
        "no common period",
        "the shaft carrying the unbalance",
        "quasi-periodic",
    ] {
        assert!(msg.contains(want), "{msg}");
    }
    let m = model(&["signal.slip_fraction=0.01"]);
    let e = find_orbit(
        &m,
        3050.0,
        &OrbitConfig {
            period: 1,
            transient_s: 0.1,
        },
        None,
    )
    .expect_err("slip");
    assert!(e.to_string().contains("slip"), "{e}");
}
