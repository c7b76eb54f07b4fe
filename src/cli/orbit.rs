//! `ballpass orbit`: the periodic orbit at one speed, solved for by shooting, with its Floquet
//! multipliers and what they say of its stability (`analysis::orbit`).

use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Result;
use serde_json::json;

use super::args::OrbitArgs;
use super::cost::{self, Cost};
use super::{check_range, check_rpm, print_json, usage};
use crate::analysis::orbit::{MAX_NEWTON, OrbitConfig, find_orbit};
use crate::physics::BearingModel;
use crate::scenario::Scenario;

pub(super) fn run(s: &Scenario, a: &OrbitArgs, allow_large: bool) -> Result<ExitCode> {
    let rpm = a.rpm.unwrap_or(s.shaft_speed_rpm);
    check_rpm("--rpm", rpm)?;
    if !(rpm > 0.0) {
        return usage("--rpm must be positive: a periodic orbit needs a turning shaft");
    }
    if !(1..=64).contains(&a.period) {
        return usage(format!(
            "--period = {}: must be in [1, 64] ball passes",
            a.period
        ));
    }
    let period = a.period as usize;
    let model = Arc::new(BearingModel::new(&s.assembly)?);
    let transient = a
        .transient
        .unwrap_or_else(|| crate::analysis::poincare::default_transient_s(&model));
    check_range("--transient", transient, 0.0, 1000.0, "s")?;
    super::check_step_at("--rpm", rpm, &model)?;
    let pass_s = 1.0 / model.kinematics.frequencies(rpm, 0.0).bpf_hz;
    // The transient, then at most MAX_NEWTON + 2 periods with the monodromy (about five
    // times a plain step's work).
    cost::check(
        "--period/--transient",
        Cost {
            steps: (transient + 5.0 * (MAX_NEWTON + 2) as f64 * period as f64 * pass_s)
                / model.time_step_s,
            bytes_written: 0.0,
            memory_bytes: 0.0,
        },
        allow_large,
        "take a shorter --transient or a smaller --period",
    )?;
    let cfg = OrbitConfig {
        period,
        transient_s: transient,
    };
    let o = find_orbit(&model, rpm, &cfg, None).map_err(|e| super::UsageError(e.to_string()))?;
    let mu1 = o.largest_multiplier();
    if a.json {
        let mut v = serde_json::to_value(&o)?;
        v["scenario"] = json!(s.name);
        v["lyapunov_per_s"] = json!(mu1.ln() / o.period_s);
        print_json(&v)?;
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "periodic orbit of {} at {rpm} rpm: period {} ball pass{} (T = {:.4} ms), {} Newton \
         steps of {} RK4 steps each",
        s.name,
        o.period,
        if o.period == 1 { "" } else { "es" },
        o.period_s * 1e3,
        o.newton_iterations,
        o.steps
    );
    let st = o.state;
    println!(
        "state on the section (cage at a whole ball spacing): x {:.6e} m, y {:.6e} m, ẋ {:.4e} \
         m/s, ẏ {:.4e} m/s",
        st[0], st[1], st[2], st[3]
    );
    println!(
        "amplitude at the BPF: x {:.4e} m, y {:.4e} m; peak-to-peak: x {:.4e} m, y {:.4e} m",
        o.amplitude_at_bpf_m[0], o.amplitude_at_bpf_m[1], o.peak_to_peak_m[0], o.peak_to_peak_m[1]
    );
    println!("Floquet multipliers (growth of a perturbation per period):");
    for m in &o.multipliers {
        println!(
            "  {:+.6} {:+.6}i   |μ| = {:.6}",
            m[0],
            m[1],
            m[0].hypot(m[1])
        );
    }
    let first = o.multipliers.first().copied().unwrap_or([0.0, 0.0]);
    if o.stable {
        println!(
            "stable: every |μ| < 1; a perturbation shrinks by {mu1:.4} a period (λ₁ = ln|μ₁|/T = \
             {:.3} /s)",
            mu1.ln() / o.period_s
        );
    } else if first[1].abs() < 1e-9 && first[0] < -1.0 {
        println!(
            "unstable: μ₁ = {:.4} is real and below −1, a period doubling: the motion settles \
             elsewhere (try --period {})",
            first[0],
            2 * o.period
        );
    } else if first[1].abs() < 1e-9 {
        println!(
            "unstable: μ₁ = {:.4} is real and above 1 (a saddle, as between the two jumps of a \
             hysteresis band)",
            first[0]
        );
    } else {
        println!(
            "unstable: a complex pair |μ| = {mu1:.4} outside the unit circle (a Neimark–Sacker \
             point has been passed: quasi-periodic motion nearby)"
        );
    }
    Ok(ExitCode::SUCCESS)
}
