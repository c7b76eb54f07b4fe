//! `ballpass orbit`: the periodic orbit at one speed, solved for by shooting, with its Floquet
//! multipliers and what they say of its stability (`analysis::orbit`).

use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Result;
use serde_json::json;

use super::args::{ContinuationArgs, OrbitArgs};
use super::cost::{self, Cost};
use super::lab::{check_key, timed};
use super::{ScenarioArgs, check_out};
use super::{check_range, check_rpm, print_json, usage};
use crate::analysis::lab::ParamSpace;
use crate::analysis::orbit::{BearingFlow, MAX_NEWTON, OrbitConfig, find_orbit};
use crate::analysis::orbit::{ContinuationConfig, continue_and_switch};
use crate::export::write_atomic_with;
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
            "--period = {}: must be in [1, 64] periods of the excitation",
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
    // The excitation's period (refused here, before any work, where it has none).
    let flow = BearingFlow::new(&model, rpm).map_err(|e| super::UsageError(e.to_string()))?;
    let pass_s = flow.excitation_passes() as f64 * flow.ball_pass_s();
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
        print_json(&crate::report::orbit(s, &o)?)?;
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "periodic orbit of {} at {rpm} rpm: period {} ({} ball pass{}, T = {:.4} ms), {} Newton \
         steps of {} RK4 steps each",
        s.name,
        o.period,
        o.ball_passes,
        if o.ball_passes == 1 { "" } else { "es" },
        o.period_s * 1e3,
        o.newton_iterations,
        o.steps
    );
    let st = o.state;
    println!(
        "state on the section (every angle at a whole period): x {:.6e} m, y {:.6e} m, ẋ {:.4e} \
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

pub(super) fn continuation(sargs: &ScenarioArgs, a: &ContinuationArgs) -> Result<ExitCode> {
    for (flag, p) in [("--out", &a.out), ("--png", &a.png)] {
        if let Some(p) = p {
            check_out(flag, p)?;
        }
    }
    let param = check_key("--param", &a.param)?;
    if !(a.from.is_finite() && a.to.is_finite() && a.from != a.to) {
        return usage("--from and --to must be finite and differ");
    }
    if !(1..=64).contains(&a.period) {
        return usage(format!(
            "--period = {}: must be in [1, 64] periods of the excitation",
            a.period
        ));
    }
    if !(2..=10_000).contains(&a.max_points) {
        return usage(format!(
            "--max-points = {}: must be in [2, 10000]",
            a.max_points
        ));
    }
    if !(a.max_step > 0.0 && a.max_step <= 0.5) {
        return usage(format!("--max-step = {}: must be in (0, 0.5]", a.max_step));
    }
    let (file, origin) = sargs.load_file()?;
    let space = ParamSpace::new(file, &origin)?;
    // Both ends validated before any work (the messages name the key).
    let (m_from, _) = space.at(&[(param, a.from)])?;
    space.at(&[(param, a.to)])?;
    let transient = a
        .transient
        .unwrap_or_else(|| crate::analysis::poincare::default_transient_s(&m_from));
    check_range("--transient", transient, 0.0, 1000.0, "s")?;
    let cfg = ContinuationConfig {
        period: a.period as usize,
        from: a.from,
        to: a.to,
        max_points: a.max_points,
        first_step: (a.max_step / 2.0).min(0.01),
        max_step: a.max_step,
        transient_s: transient,
    };
    let key = param.to_string();
    let at = |v: f64| space.at(&[(param, v)]);
    // A doubling whose new branch is not found is said, not fatal.
    let ((b, switched), elapsed) = timed("continuation", |p, c| {
        continue_and_switch(&at, &key, &cfg, a.switch, p, c)
    })?;
    if let Some(out) = &a.out {
        write_atomic_with(out, |w| -> std::io::Result<()> {
            writeln!(
                w,
                "value,amplitude_at_bpf_x_m,amplitude_at_bpf_y_m,peak_to_peak_x_m,peak_to_peak_y_m,stable,largest_multiplier"
            )?;
            for p in &b.points {
                let o = &p.orbit;
                writeln!(
                    w,
                    "{:e},{:e},{:e},{:e},{:e},{},{:e}",
                    p.value,
                    o.amplitude_at_bpf_m[0],
                    o.amplitude_at_bpf_m[1],
                    o.peak_to_peak_m[0],
                    o.peak_to_peak_m[1],
                    o.stable,
                    o.largest_multiplier()
                )?;
            }
            Ok(())
        })?;
    }
    if let Some(png) = &a.png {
        let title = format!(
            "{origin}: period-{} orbits through {key} (solid stable, dashed unstable)",
            a.period
        );
        let mut curves = vec![crate::ui::lab::BranchCurve {
            branch: &b,
            color: crate::ui::lab::UP_COLOR,
            name: format!("period {}", a.period),
        }];
        for sw in switched.iter().flatten() {
            curves.push(crate::ui::lab::BranchCurve {
                branch: &sw.branch,
                color: crate::ui::lab::COMPARE_COLOR,
                name: format!("period {} from {}", 2 * sw.parent_period, number(sw.at)),
            });
        }
        super::render::figure_png(png, &mut |ui| {
            ui.heading(&title);
            let hh = (ui.available_height() - 20.0) / 2.0;
            crate::ui::lab::branches(ui, "cx", &curves, &key, 0, 1.0, hh);
            crate::ui::lab::branches(ui, "cy", &curves, &key, 1, 1.0, hh);
        })?;
    }
    if a.json {
        let mut v = if a.switch {
            crate::report::continuation_switched(&b, &switched)?
        } else {
            crate::report::continuation(&b)?
        };
        v["elapsed_s"] = json!(elapsed);
        print_json(&v)?;
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "branch of period-{} orbits through {key} from {} to {}: {} points in {elapsed:.2} s, \
         stopped at {}",
        a.period,
        a.from,
        a.to,
        b.points.len(),
        b.stopped
    );
    let mut last: Option<bool> = None;
    for p in &b.points {
        if last != Some(p.orbit.stable) {
            println!(
                "  from {key} = {}: {} (peak-to-peak y {:.4e} m, |μ₁| {:.4})",
                number(p.value),
                if p.orbit.stable { "stable" } else { "unstable" },
                p.orbit.peak_to_peak_m[1],
                p.orbit.largest_multiplier()
            );
            last = Some(p.orbit.stable);
        }
    }
    if b.bifurcations.is_empty() {
        println!("no bifurcation on the branch");
    }
    for f in &b.bifurcations {
        let what = match f.kind.as_str() {
            "fold" => "the branch turns back, a multiplier through +1 (where a stable branch \
                       ends, a sweep jumps)"
                .to_string(),
            "period-doubling" => format!(
                "a multiplier through −1, a branch of period {} is born",
                2 * a.period
            ),
            _ => "a complex pair through the unit circle (quasi-periodic motion is born)".into(),
        };
        println!("  {} at {key} = {}: {what}", f.kind, number(f.value));
    }
    for r in &switched {
        match r {
            Ok(sw) => {
                let stable = sw.branch.points.iter().filter(|p| p.orbit.stable).count();
                println!(
                    "switched at {key} = {}: the period-{} branch, {} points from {} ({} \
                     stable), stopped at {}",
                    number(sw.at),
                    2 * sw.parent_period,
                    sw.branch.points.len(),
                    number(sw.branch.points.first().map_or(sw.at, |p| p.value)),
                    stable,
                    sw.branch.stopped
                );
                for f in &sw.branch.bifurcations {
                    println!("    {} at {key} = {}", f.kind, number(f.value));
                }
            }
            Err((at, e)) => println!("switched at {key} = {}: {e}", number(*at)),
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// A parameter value for a sentence: four decimals in engineering notation for the small and
/// the large (clearances in m), otherwise two decimals (speeds in rpm).
fn number(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-2 || v.abs() >= 1e6) {
        format!("{v:.4e}")
    } else {
        format!("{v:.2}")
    }
}
