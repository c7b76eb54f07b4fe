//! What the app shows about a model besides the running state: contact stiffness, natural
//! frequencies, static deflection, critical speeds and loads. Computed once per model (one static
//! equilibrium, which validation has usually solved already); the speed-dependent quantities are
//! cheap functions of the speed ([`crate::physics::kinematics::Kinematics::frequencies`]).

use crate::physics::modal::{self, BallPassRange, ModalPoint, Mode, Xy};
use crate::physics::{BallContact, BearingModel, PhysicsError};

/// Modal and contact quantities of one model.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalSummary {
    /// Series contact stiffness K, N/m^1.5.
    pub stiffness_n_per_m1_5: f64,
    /// Natural frequencies with a ball at the bottom, Hz.
    pub natural_frequencies_hz: Xy,
    /// The two modes (lower first) with their principal directions.
    pub modes: [Mode; 2],
    /// Their names: "x"/"y" where the load is along x, else "along/across the load".
    pub mode_labels: [&'static str; 2],
    /// The frequencies' ranges over one ball-pass period; None until
    /// [`ModalSummary::with_range`] has computed them (24 more equilibria).
    pub range: Option<BallPassRange>,
    /// Static deflection, m.
    pub static_deflection_m: Xy,
    /// Most loaded ball at static equilibrium.
    pub most_loaded: Option<BallContact>,
    /// Speeds at which the BPF crosses the natural frequencies, rpm.
    pub critical_rpm: Xy,
    /// BPF per rpm of shaft speed with the outer race fixed, Hz/rpm.
    pub bpf_hz_per_rpm: f64,
    /// Critical loads of the inner (x) and outer (y) contacts, N.
    pub critical_load_n: Xy,
    /// "indentation" or "flattening" per contact (inner, outer).
    pub plastic_model: (String, String),
}

impl ModalSummary {
    /// From an equilibrium already solved for `model` (no new solve).
    pub fn from_equilibrium(model: &BearingModel, p: &ModalPoint) -> Self {
        let k = &model.kinematics;
        let f = p.natural_frequencies_hz;
        Self {
            stiffness_n_per_m1_5: model.contacts.stiffness_n_per_m1_5,
            natural_frequencies_hz: f,
            modes: p.modes,
            mode_labels: p.mode_labels(),
            range: None,
            static_deflection_m: p.static_deflection_m,
            most_loaded: p.most_loaded_ball,
            critical_rpm: Xy {
                x: k.rpm_for_bpf(f.x),
                y: k.rpm_for_bpf(f.y),
            },
            bpf_hz_per_rpm: k.frequencies(1.0, 0.0).bpf_hz,
            critical_load_n: Xy {
                x: model.contacts.inner_yield.critical_load_n,
                y: model.contacts.outer_yield.critical_load_n,
            },
            plastic_model: (
                model.contacts.inner_yield.model.as_str().to_string(),
                model.contacts.outer_yield.model.as_str().to_string(),
            ),
        }
    }

    /// From an equilibrium and a ball-pass range already solved (a validation's
    /// [`crate::scenario::Checked`]).
    pub fn from_analysis(model: &BearingModel, p: &ModalPoint, range: BallPassRange) -> Self {
        let mut s = Self::from_equilibrium(model, p);
        s.range = Some(range);
        s
    }

    /// Solves the equilibrium (ball at the bottom) and summarises it.
    pub fn compute(model: &BearingModel) -> Result<Self, PhysicsError> {
        Ok(Self::from_equilibrium(
            model,
            &modal::analyse_at(model, 0.0)?,
        ))
    }

    /// Adds the natural frequencies' range over a ball-pass period (the scan of
    /// [`modal::scan_ball_pass`]).
    pub fn with_range(mut self, model: &BearingModel) -> Self {
        self.range = modal::analyse_at(model, 0.0)
            .and_then(|p| modal::scan_ball_pass(model, &p))
            .ok();
        self
    }

    /// Whether the modes are named x and y (the load along x).
    pub fn axis_modes(&self) -> bool {
        self.mode_labels[0].len() == 1
    }

    /// The force at the top of the force colour scale: twice the static most loaded ball's load,
    /// N (1 N without a loaded ball).
    pub fn force_scale_n(&self) -> f64 {
        self.most_loaded
            .map(|b| 2.0 * b.load_n)
            .filter(|f| *f > 0.0)
            .unwrap_or(1.0)
    }
}
