//! `contact`, `modal` and `calibrate`: the Hertz contacts, the static equilibrium and natural
//! frequencies, and the mass that puts f_x at a target.

use std::process::ExitCode;

use anyhow::Result;
use serde_json::json;

use super::args::paper;
use super::{check_range, print_json};
use crate::analysis;
use crate::physics::BearingModel;
use crate::physics::hertz::HertzContact;
use crate::physics::plastic::{Regime, YieldOnset};
use crate::report;
use crate::scenario::{Reproduces, Scenario};

pub(super) fn contact(s: &Scenario, load_n: Option<f64>, json_out: bool) -> Result<ExitCode> {
    let model = BearingModel::new(&s.assembly)?;
    if let Some(q) = load_n {
        check_range("--load-n", q, 0.0, 1e6, "N")?;
    }
    let q = report::contact_load_n(&model, load_n)?;
    let c = &model.contacts;
    let (gov, gy) = c.governing();
    let gov_name = match gov {
        crate::physics::hertz::Race::Inner => "inner",
        crate::physics::hertz::Race::Outer => "outer",
    };
    if json_out {
        return print_json(&report::contact(s, &model, q));
    }
    println!("{}", s.name);
    println!(
        "Ball load Q = {q:.3} N{}",
        if load_n.is_none() {
            " (the most loaded ball at static equilibrium)"
        } else {
            ""
        }
    );
    println!(
        "{:<34} {:>14} {:>14}",
        "Harris elliptical Hertz contact", "inner", "outer"
    );
    let row = |name: &str, f: &dyn Fn(&HertzContact, &YieldOnset) -> String| {
        println!(
            "{:<34} {:>14} {:>14}",
            name,
            f(&c.inner, &c.inner_yield),
            f(&c.outer, &c.outer_yield)
        );
    };
    row("Σρ (1/m)", &|h, _| {
        format!("{:.2}", h.curvature.sum_per_m())
    });
    row("F(ρ)", &|h, _| format!("{:.5}", h.curvature.difference()));
    row("κ = a/b", &|h, _| format!("{:.4}", h.kappa));
    row("a*", &|h, _| format!("{:.4}", h.a_star));
    row("b*", &|h, _| format!("{:.4}", h.b_star));
    row("δ*", &|h, _| format!("{:.4}", h.delta_star));
    row("K_p (N/m^1.5)", &|h, _| {
        format!("{:.4e}", h.stiffness_n_per_m1_5)
    });
    row("contact ellipse a × b (µm)", &|h, _| {
        let (a, b) = h.semi_axes_m(q);
        format!("{:.1} × {:.1}", a * 1e6, b * 1e6)
    });
    row("max pressure p0 (MPa)", &|h, _| {
        format!("{:.2}", h.max_pressure_pa(q) / 1e6)
    });
    row("deflection (µm)", &|h, _| {
        format!("{:.3}", h.deflection_m(q) * 1e6)
    });
    row("yields first", &|_, y| y.yielding_material.clone());
    row("model", &|_, y| y.model.as_str().to_string());
    row("critical pressure C·S_y (MPa)", &|_, y| {
        format!("{:.1}", y.critical_pressure_pa / 1e6)
    });
    row("critical load P_c (N)", &|_, y| {
        format!("{:.3}", y.critical_load_n)
    });
    row("critical interference δc (µm)", &|_, y| {
        format!("{:.3}", y.critical_interference_m * 1e6)
    });
    row("equivalent radius R_eq (mm)", &|_, y| {
        format!("{:.3}", y.equivalent_radius_m * 1e3)
    });
    row("δ/δc", &|h, y| {
        format!("{:.3}", h.deflection_m(q) / y.critical_interference_m)
    });
    row("regime", &|h, y| {
        Regime::of_ratio(h.deflection_m(q) / y.critical_interference_m)
            .label()
            .to_string()
    });
    println!(
        "Series stiffness K = {:.4e} N/m^1.5 (radial {:.4e}); the {gov_name} contact yields first, at a ball load of {:.3} N.",
        c.stiffness_n_per_m1_5, model.law.radial_stiffness, gy.critical_load_n
    );
    Ok(ExitCode::SUCCESS)
}

pub(super) fn modal(s: &Scenario, json_out: bool) -> Result<ExitCode> {
    let m = report::Modal::of(s)?;
    let (model, p, range, free) = (&m.model, &m.point, &m.range, &m.free);
    let k = &model.kinematics;
    let labels = p.mode_labels();
    let paper_case = s.reproduces == Some(Reproduces::SeedPaper);
    if json_out {
        return print_json(&report::modal(s, &m));
    }
    println!("{}", s.name);
    let support = if model.support_stiffness_n_per_m > 0.0 {
        format!(
            ", support spring k_s = {:.4e} N/m",
            model.support_stiffness_n_per_m
        )
    } else {
        String::new()
    };
    println!(
        "Static equilibrium, ball 0 at the bottom (M g + P_x = {:.3} N, P_y = {:.3} N{support}):",
        model.force_x_n, model.force_y_n
    );
    println!(
        "  deflection   x = {:.4} µm   y = {:.4} µm",
        p.static_deflection_m.x * 1e6,
        p.static_deflection_m.y * 1e6
    );
    if let Some(b) = p.most_loaded_ball {
        let what = if model.axial.is_some() {
            "most loaded ball position: radial load Σ Q cos α"
        } else {
            "most loaded ball: Q"
        };
        println!(
            "  {what} = {:.3} N, δ = {:.3} µm, δ/δc = {:.3} ({})",
            b.load_n,
            b.deflection_m * 1e6,
            b.ratio,
            b.regime.label()
        );
    }
    if p.modes.iter().all(|m| m.frequency_hz == 0.0) {
        println!(
            "No natural frequency: there is no static load (M g + P_x = P_y = 0) to preload the \
             contacts, and a Hertz contact (Q = K δ^1.5) has no stiffness at zero deflection; \
             add gravity or a load, or a support spring. (Free vibration: not found.)"
        );
        return Ok(ExitCode::SUCCESS);
    }
    match p.load_direction_rad {
        Some(l) if labels[0].starts_with('a') => println!(
            "Natural frequencies (linearised at that equilibrium, undamped; the load points {:.1}° from x, so the modes are named by it):",
            l.to_degrees()
        ),
        _ => println!("Natural frequencies (linearised at that equilibrium, undamped):"),
    }
    // Highest first, as the paper lists x before y.
    for (m, label) in p.modes.iter().zip(labels).rev() {
        let rpm = k.rpm_for_bpf(m.frequency_hz);
        let paper_note = match (paper_case, label) {
            (true, "x") => format!(
                "   (paper {:.2} Hz, {:.0} rpm)",
                paper::FX_HZ,
                paper::RESONANCE_X_RPM
            ),
            (true, "y") => format!(
                "   (paper {:.2} Hz, about {:.0} rpm)",
                paper::FY_HZ,
                paper::RESONANCE_Y_RPM
            ),
            _ => String::new(),
        };
        println!(
            "  {label} {:8.2} Hz   direction {:6.1}°   ζ = {:.2} %   BPF crosses it at {rpm:.0} rpm{paper_note}",
            m.frequency_hz,
            m.direction_rad.to_degrees(),
            100.0 * m.damping_ratio,
        );
    }
    let ranges: Vec<String> = labels
        .iter()
        .zip(range.modes_hz)
        .rev()
        .map(|(label, (a, b))| format!("{label} {a:.2}–{b:.2} Hz"))
        .collect();
    println!("  over one ball-pass period: {}", ranges.join(", "));
    let found = |v: Option<f64>| match v {
        Some(f) => format!("{f:.2} Hz"),
        None => "not found".into(),
    };
    let readings: Vec<String> = p
        .modes
        .iter()
        .zip(labels)
        .zip(free.modes_hz)
        .rev()
        .map(|((_, label), fv)| format!("{label} {}", found(fv)))
        .collect();
    println!(
        "Free vibration (the paper's way: {} s from a 1 % offset, spectrum peak along each mode, searched {:.1}–{:.0} Hz): {}",
        report::FREE_VIBRATION_S,
        free.search_hz.0,
        free.search_hz.1,
        readings.join(", ")
    );
    if free.modes_hz.iter().any(Option::is_none) {
        println!(
            "  (not found: no line stands out in the searched band; the linearised frequency above is the model's)"
        );
    }
    if let Some(a) = &model.axial {
        let st = &a.state;
        let loads: Vec<String> = st
            .rows
            .iter()
            .map(|r| {
                let (lo, hi) = r.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), b| {
                    (lo.min(b.contact_angle_rad), hi.max(b.contact_angle_rad))
                });
                format!(
                    "{:.2}°–{:.2}° over {} loaded balls",
                    lo.to_degrees(),
                    hi.to_degrees(),
                    r.iter().filter(|b| b.load_n > 0.0).count()
                )
            })
            .collect();
        println!(
            "Axial (docs/model.md §7): contact angles {} (operating {:.2}°, free {:.2}°); axial \
             displacement {:.3} µm, axial stiffness {:.4e} N/m, axial natural frequency {:.1} Hz \
             (√(k_zz/M); {})",
            loads.join("; "),
            st.operating_contact_angle_rad().to_degrees(),
            a.mounting.race.free_contact_angle_rad.to_degrees(),
            st.displacement_m[2] * 1e6,
            st.stiffness_n_per_m[2][2],
            (st.stiffness_n_per_m[2][2] / model.mass_kg).sqrt() / std::f64::consts::TAU,
            if model.axial_freedom {
                "the dynamics move the shaft along its axis too (operation.axial_freedom)"
            } else {
                "the axial position held in the dynamics"
            }
        );
        let k = st.tilting_stiffness_n_m_per_rad;
        println!(
            "Tilt (held at 0): tilting stiffness k_θx {:.4e}, k_θy {:.4e} N·m/rad about the {} \
             centre; the balls' moment on the shaft (M_x, M_y) = ({:.3}, {:.3}) N·m",
            k[0][0],
            k[1][1],
            if a.mounting.rows.len() > 1 {
                "pair's"
            } else {
                "bearing's"
            },
            st.moment_n_m[0] + 0.0,
            st.moment_n_m[1] + 0.0,
        );
    }
    Ok(ExitCode::SUCCESS)
}

pub(super) fn calibrate(s: &Scenario, fx_hz: f64, json_out: bool) -> Result<ExitCode> {
    check_range("--fx-hz", fx_hz, 1.0, 100_000.0, "Hz")?;
    let mass = analysis::calibrate_mass_kg(s, fx_hz)?;
    let mut calibrated = s.clone();
    calibrated.assembly.shaft.mass_kg = mass;
    let model = BearingModel::new(&calibrated.assembly)?;
    // The calibrated scenario must itself be valid (its time step, its load).
    let origin = format!(
        "--fx-hz = {fx_hz}: the mass that gives it, {} kg, makes the scenario invalid",
        crate::scenario::fmt_num(mass)
    );
    let p = Scenario::check_model(calibrated, model, &origin)?.equilibrium;
    if json_out {
        return print_json(&json!({
            "target_fx_hz": fx_hz,
            "mass_kg": mass,
            "natural_frequencies_hz": p.natural_frequencies_hz,
        }));
    }
    let shown = if mass >= 1e-3 {
        format!("{mass:.6}")
    } else {
        format!("{mass:.6e}")
    };
    println!(
        "mass_kg = {shown}  gives f_x = {:.4} Hz, f_y = {:.4} Hz (ball at the bottom)",
        p.natural_frequencies_hz.x, p.natural_frequencies_hz.y
    );
    println!("Use it with --set shaft.mass_kg={shown}");
    Ok(ExitCode::SUCCESS)
}
