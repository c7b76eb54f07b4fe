//! The answers of the command line's `--json`, built in one place so that the command line
//! and the Python package give the same keys and the same numbers: each function takes the
//! validated scenario (and what was computed from it) and returns the JSON value that
//! `ballpass <subcommand> --json` prints.

use serde_json::{Value, json};

use crate::analysis::sweep::SweepResult;
use crate::analysis::{AnalysisError, FreeVibration};
use crate::physics::hertz::{HertzContact, Race};
use crate::physics::kinematics::Kinematics;
use crate::physics::modal::{BallPassRange, ModalPoint};
use crate::physics::plastic::{Regime, YieldOnset};
use crate::physics::{BearingModel, PhysicsError, modal as modal_analysis};
use crate::scenario::{Reproduces, Scenario};

/// Why an answer could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The model could not be built or analysed.
    #[error(transparent)]
    Physics(#[from] PhysicsError),
    /// An analysis failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
}

/// Free-vibration record length of `modal`, s (0.5 Hz resolution before refinement).
pub const FREE_VIBRATION_S: f64 = 2.0;
/// Cage positions over a ball pass at which `modal` samples the natural frequencies' range.
pub const RANGE_SAMPLES: usize = 72;

/// What `modal` computes: the model, its static equilibrium and modes at cage angle 0, their
/// range over a ball pass and the free vibration.
pub struct Modal {
    /// The model of the scenario.
    pub model: BearingModel,
    /// Equilibrium and modes at cage angle 0.
    pub point: ModalPoint,
    /// The natural frequencies' range over a ball pass.
    pub range: BallPassRange,
    /// The free vibration's frequencies.
    pub free: FreeVibration,
}

impl Modal {
    /// The modal analysis of `s`.
    pub fn of(s: &Scenario) -> Result<Self, ReportError> {
        let model = BearingModel::new(&s.assembly)?;
        let point = modal_analysis::analyse_at(&model, 0.0)?;
        let range = modal_analysis::ball_pass_range(&model, RANGE_SAMPLES)?;
        let free = crate::analysis::free_vibration(&model, FREE_VIBRATION_S)?;
        Ok(Self {
            model,
            point,
            range,
            free,
        })
    }
}

/// The ball load `contact` reports, N: `load_n`, else the most loaded ball's at the static
/// equilibrium (0 without a load).
pub fn contact_load_n(model: &BearingModel, load_n: Option<f64>) -> Result<f64, ReportError> {
    Ok(match load_n {
        Some(q) => q,
        None => modal_analysis::analyse_at(model, 0.0)?
            .most_loaded_ball
            .map_or(0.0, |b| b.load_n),
    })
}

/// The seed paper's headline numbers (Table 3 and its speed sweeps).
pub mod paper {
    /// Natural frequency along x, Hz.
    pub const FX_HZ: f64 = 212.40;
    /// Natural frequency along y, Hz.
    pub const FY_HZ: f64 = 179.95;
    /// Resonance speed in x, rpm.
    pub const RESONANCE_X_RPM: f64 = 3050.0;
    /// Resonance speed in y ("about"), rpm.
    pub const RESONANCE_Y_RPM: f64 = 2500.0;
}

/// `kinematics`: the shaft, cage, ball-pass and defect frequencies of `s` at `rpm`.
pub fn kinematics(s: &Scenario, rpm: f64) -> Value {
    let k = Kinematics::new(&s.assembly.geometry);
    let outer = s.assembly.outer_race_speed_rpm;
    json!({
        "rpm": rpm,
        "outer_race_rpm": outer,
        "gamma": k.gamma,
        "frequencies_hz": k.frequencies(rpm, outer),
    })
}

/// One Hertz contact at ball load `load_n`, N, with its yield onset.
fn contact_json(c: &HertzContact, y: &YieldOnset, load_n: f64) -> serde_json::Value {
    let (a, b) = c.semi_axes_m(load_n);
    let d = c.deflection_m(load_n);
    let ratio = d / y.critical_interference_m;
    json!({
        "kappa": c.kappa,
        "delta_star": c.delta_star,
        "a_star": c.a_star,
        "b_star": c.b_star,
        "elliptic_k": c.elliptic_k,
        "elliptic_e": c.elliptic_e,
        "curvature_sum_per_m": c.curvature.sum_per_m(),
        "curvature_difference": c.curvature.difference(),
        "stiffness_n_per_m1_5": c.stiffness_n_per_m1_5,
        "equivalent_modulus_pa": c.equivalent_modulus_pa(),
        "semi_major_axis_m": a,
        "semi_minor_axis_m": b,
        "max_pressure_pa": c.max_pressure_pa(load_n),
        "deflection_m": d,
        "critical_interference_m": y.critical_interference_m,
        "critical_load_n": y.critical_load_n,
        "critical_pressure_pa": y.critical_pressure_pa,
        "equivalent_radius_m": y.equivalent_radius_m,
        "yielding_body": y.yielding_body,
        "yielding_material": y.yielding_material,
        "plastic_model": y.model.as_str(),
        "delta_ratio": ratio,
        "regime": Regime::of_ratio(ratio),
        "kogut_etsion_critical_interference_m": y.kogut_etsion_critical_interference_m,
    })
}

/// `contact`: both contacts of `model` (of `s`) at ball load `load_n`, N.
pub fn contact(s: &Scenario, model: &BearingModel, load_n: f64) -> Value {
    let c = &model.contacts;
    let (gov, gy) = c.governing();
    json!({
        "scenario": s.name,
        "load_n": load_n,
        "inner": contact_json(&c.inner, &c.inner_yield, load_n),
        "outer": contact_json(&c.outer, &c.outer_yield, load_n),
        "stiffness_n_per_m1_5": c.stiffness_n_per_m1_5,
        "radial_stiffness_n_per_m1_5": model.law.radial_stiffness,
        "critical_interference_m": gy.critical_interference_m,
        "critical_load_n": gy.critical_load_n,
        "governing_contact": match gov {
            Race::Inner => "inner",
            Race::Outer => "outer",
        },
    })
}

/// `modal`: the static equilibrium and modes of `s` at cage angle 0, their range over a ball
/// pass and the free vibration's frequencies, as [`Modal::of`] computed them.
pub fn modal(s: &Scenario, m: &Modal) -> Value {
    let (model, p, range, free) = (&m.model, &m.point, &m.range, &m.free);
    let (lo, hi) = (range.lo, range.hi);
    let k = &model.kinematics;
    let f = p.natural_frequencies_hz;
    let labels = p.mode_labels();
    let paper_case = s.reproduces == Some(Reproduces::SeedPaper);
    let modes: Vec<_> = p
        .modes
        .iter()
        .zip(labels)
        .zip(free.modes_hz)
        .map(|((m, label), fv)| {
            json!({
                "label": label,
                "frequency_hz": m.frequency_hz,
                "direction_deg": m.direction_rad.to_degrees(),
                "damping_ratio": m.damping_ratio,
                "bpf_crossing_rpm": k.rpm_for_bpf(m.frequency_hz),
                "free_vibration_hz": fv,
            })
        })
        .collect();
    let mut modes = modes;
    for (m, r) in modes.iter_mut().zip(range.modes_hz) {
        m["range_hz"] = json!([r.0, r.1]);
    }
    let mut v = json!({
        "scenario": s.name,
        "natural_frequencies_hz": f,
        "modes": modes,
        "load_direction_deg": p.load_direction_rad.map(f64::to_degrees),
        "static_deflection_m": p.static_deflection_m,
        "stiffness_n_per_m": p.stiffness_n_per_m,
        "damping_ratio": p.damping_ratio,
        "natural_frequency_range_hz": {
            "x": [lo.x, hi.x],
            "y": [lo.y, hi.y],
        },
        "free_vibration_hz": {"x": free.x_hz, "y": free.y_hz},
        "free_vibration_search_hz": [free.search_hz.0, free.search_hz.1],
        "bpf_crossing_rpm": {"x": k.rpm_for_bpf(f.x), "y": k.rpm_for_bpf(f.y)},
        "most_loaded_ball": p.most_loaded_ball,
    });
    if paper_case {
        v["paper"] = json!({"natural_frequencies_hz": {"x": paper::FX_HZ, "y": paper::FY_HZ}});
    }
    v
}

/// A sweep's speeds, BPFs, amplitudes at the BPF and resonance speeds (`sweep --json`, and
/// each direction of a continuation).
pub fn sweep(r: &SweepResult) -> Value {
    json!({
        "rpm": r.points.iter().map(|p| p.rpm).collect::<Vec<_>>(),
        "bpf_hz": r.points.iter().map(|p| p.bpf_hz).collect::<Vec<_>>(),
        "amplitude_at_bpf_m": {
            "x": r.points.iter().map(|p| p.amplitude_at_bpf_m.x).collect::<Vec<_>>(),
            "y": r.points.iter().map(|p| p.amplitude_at_bpf_m.y).collect::<Vec<_>>(),
        },
        "resonance_rpm": r.resonance_rpm,
        "peak_amplitude_m": r.peak_amplitude_m,
    })
}
