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
    /// Contact angles, axial stiffness and life (None until [`ModalSummary::with_bearing`]).
    pub bearing: Option<BearingSummary>,
}

/// A bearing's contact angles, axial stiffness and life at its static load (docs/model.md
/// §7–§8).
#[derive(Debug, Clone, PartialEq)]
pub struct BearingSummary {
    /// Whether the axial model runs (an axial load, preload, pair, contact angle or speed
    /// effects); otherwise the angles are the nominal 0.
    pub axial: bool,
    /// The loaded balls' mean contact angle, degrees.
    pub operating_contact_angle_deg: f64,
    /// The loaded balls' smallest and largest contact angle (inner and outer), degrees.
    pub contact_angle_range_deg: (f64, f64),
    /// The nominal contact angle, degrees.
    pub nominal_contact_angle_deg: f64,
    /// Loaded balls (all rows) and balls.
    pub loaded_balls: (usize, usize),
    /// The shaft's axial displacement at the static state, m (a pair: from its preloaded
    /// position).
    pub axial_deflection_m: f64,
    /// k_zz, N/m.
    pub axial_stiffness_n_per_m: f64,
    /// √(k_zz/M)/2π, Hz.
    pub axial_natural_frequency_hz: f64,
    /// The tilting stiffness about θ_y (the radial load's plane), N·m/rad.
    pub tilting_stiffness_n_m_per_rad: f64,
    /// Whether the bearing is a pair (its tilting stiffness is then its own moment support).
    pub pair: bool,
    /// ISO 281's C, N.
    pub dynamic_load_rating_n: f64,
    /// P from the solved load distribution, N.
    pub equivalent_load_n: f64,
    /// L10, millions of revolutions.
    pub l10_million_rev: f64,
    /// s₀.
    pub s0: f64,
    /// Whether ISO's steel ratings apply to these materials.
    pub steel: bool,
}

impl BearingSummary {
    /// Of an assembly at its static load (None where the static state cannot be solved).
    pub fn of(a: &crate::bearing::Assembly) -> Option<Self> {
        use crate::physics::{axial, life};
        let (m, st) = axial::static_state(a).ok()?;
        let l = life::life(a, &m, &st, 1.0).ok()?;
        let angles: Vec<f64> = st
            .rows
            .iter()
            .flatten()
            .filter(|b| b.load_n > 0.0)
            .flat_map(|b| [b.contact_angle_rad, b.outer_contact_angle_rad])
            .map(|x| x.abs().to_degrees())
            .collect();
        let lo = angles.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = angles.iter().copied().fold(0.0, f64::max);
        let kzz = st.stiffness_n_per_m[2][2];
        Some(Self {
            axial: axial::applies(a),
            operating_contact_angle_deg: st.operating_contact_angle_rad().to_degrees(),
            contact_angle_range_deg: (lo.min(hi), hi),
            nominal_contact_angle_deg: m.race.nominal_contact_angle_rad.to_degrees(),
            loaded_balls: (st.loaded_balls(), st.rows.iter().map(Vec::len).sum()),
            axial_deflection_m: st.displacement_m[2],
            axial_stiffness_n_per_m: kzz,
            axial_natural_frequency_hz: (kzz.max(0.0) / a.shaft.mass_kg).sqrt()
                / std::f64::consts::TAU,
            tilting_stiffness_n_m_per_rad: st.tilting_stiffness_n_m_per_rad[1][1],
            pair: a.geometry.arrangement.is_pair(),
            dynamic_load_rating_n: l.dynamic_load_rating_n,
            equivalent_load_n: l.equivalent_load_n,
            l10_million_rev: l.l10_million_rev,
            s0: l.s0,
            steel: l
                .notes
                .iter()
                .all(|n| !n.contains("rate hardened bearing steel")),
        })
    }

    /// L10 in hours at a shaft speed, rpm.
    pub fn l10_hours(&self, shaft_speed_rpm: f64) -> f64 {
        if shaft_speed_rpm > 0.0 {
            self.l10_million_rev * 1e6 / (60.0 * shaft_speed_rpm)
        } else {
            f64::INFINITY
        }
    }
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
            bearing: None,
        }
    }

    /// Adds the bearing's contact angles, axial stiffness and life ([`BearingSummary::of`]).
    pub fn with_bearing(mut self, a: &crate::bearing::Assembly) -> Self {
        self.bearing = BearingSummary::of(a);
        self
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
