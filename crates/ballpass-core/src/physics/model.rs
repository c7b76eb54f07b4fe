//! The bearing model: every constant the equations of motion need, derived once from an
//! [`Assembly`]. Building one costs the elliptic-integral solutions and, for the elasto-plastic
//! laws, the tabulated series law (a few milliseconds); the law is shared (`Arc`), so a model
//! patched with new shaft values ([`BearingModel::with_shaft`]) or without its defects costs a
//! copy of a few numbers.

use std::sync::Arc;

use serde::Serialize;

use super::PhysicsError;
use super::contacts::BearingContacts;
use super::defect::DefectModel;
use super::kinematics::Kinematics;
use super::law::BallLaw;
use super::plastic::Regime;
use crate::bearing::{Assembly, ContactModelKind, Geometry, Shaft};

/// The largest radial ball deflection the contact model is trusted with, as a fraction of the
/// ball diameter. At 2 % of D the Hertz contact's semi-axis is about a fifth of the ball radius,
/// where the small-strain, half-space assumptions of Hertz theory are stretched to their limit; a
/// run that goes further stops with [`PhysicsError::Diverged`].
pub const MAX_DEFLECTION_FRACTION_OF_BALL: f64 = 0.02;

/// Everything constant during a run.
#[derive(Debug, Clone)]
pub struct BearingModel {
    /// The geometry it was built from (drawing, kinematics, defect positions).
    pub geometry: Geometry,
    /// Z.
    pub ball_count: usize,
    /// cos φ_j, φ_j = 2π j / Z: ball j's angle relative to the cage.
    pub ball_cos: Vec<f64>,
    /// sin φ_j.
    pub ball_sin: Vec<f64>,
    /// Radial clearance c_r, m.
    pub clearance_m: f64,
    /// Shaft mass, kg.
    pub mass_kg: f64,
    /// Viscous damping of the shaft in the bearing, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Stiffness of the linear support in parallel with the bearing, N/m.
    pub support_stiffness_n_per_m: f64,
    /// Damping of that support, N·s/m.
    pub support_damping_n_s_per_m: f64,
    /// c + c_s, the damping the equations of motion see, N·s/m.
    pub total_damping_n_s_per_m: f64,
    /// Static force on the shaft along +x, M g + P_x, N.
    pub force_x_n: f64,
    /// Static force along +y, P_y, N.
    pub force_y_n: f64,
    /// The ball's radial load law (shared between patched copies of the model).
    pub law: Arc<BallLaw>,
    /// Contacts and yield data.
    pub contacts: Arc<BearingContacts>,
    /// Kinematic constants.
    pub kinematics: Kinematics,
    /// Localised defects.
    pub defects: Vec<DefectModel>,
    /// Largest radial ball deflection allowed, m.
    pub max_deflection_m: f64,
    /// RK4 step, s.
    pub time_step_s: f64,
    /// Outer race speed, rad/s.
    pub outer_speed_rad_s: f64,
    /// The shaft values the model was built or last patched with.
    pub shaft: Shaft,
    /// Random slip of the rolling elements (none by default).
    pub slip: crate::bearing::Slip,
    /// The bearing under axial load, preload or at a contact angle (docs/model.md §7): its
    /// mounting and static state; the law is then the axial one and `clearance_m` its onset.
    /// None: the seed paper's radial model.
    pub axial: Option<Arc<AxialModel>>,
    /// The shaft's axial position z a degree of freedom of the dynamics (only with `axial`):
    /// the step integrates (x, y, z) on the mounting's balls, each at its own contact angle,
    /// instead of the radial law at the held z (docs/model.md §7).
    pub axial_freedom: bool,
}

/// The axial side of a model ([`super::axial`]).
#[derive(Debug, Clone)]
pub struct AxialModel {
    /// The rows and their geometry.
    pub mounting: super::axial::Mounting,
    /// The static state under the model's static load (the axial position the dynamics holds).
    pub state: super::axial::StaticState,
}

/// Per-ball contact state at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BallContact {
    /// Ball angle from +x (down), rad, in [0, 2π).
    pub angle_rad: f64,
    /// Radial deflection δ_j (positive when loaded), m.
    pub deflection_m: f64,
    /// Radial load Q_j, N.
    pub load_n: f64,
    /// Normal deflection of the inner contact, m.
    pub inner_deflection_m: f64,
    /// Normal deflection of the outer contact, m.
    pub outer_deflection_m: f64,
    /// δ_i / δ_c,i.
    pub inner_ratio: f64,
    /// δ_o / δ_c,o.
    pub outer_ratio: f64,
    /// The larger of the two: the ball's δ/δ_c.
    pub ratio: f64,
    /// Regime of the ball (by `ratio`).
    pub regime: Regime,
    /// Extra clearance from defects at this instant, m.
    pub defect_depth_m: f64,
    /// The contact angle at the ball's radial approach, rad (the first row's, under the held
    /// axial position: docs/model.md §7); 0 in the seed paper's radial model, and then not
    /// written.
    #[serde(skip_serializing_if = "is_zero")]
    pub contact_angle_rad: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The axial law of a model's ball positions, its onset (the model's clearance) and the
/// geometry the kinematics use (the operating contact angle), from the static state.
fn axial_law(
    a: &AxialModel,
    contacts: &BearingContacts,
    g: &Geometry,
    max_deflection_m: f64,
) -> (BallLaw, f64, Geometry) {
    let alpha = a.state.operating_contact_angle_rad();
    let radial = a.mounting.radial_law(a.state.displacement_m[2]);
    let law = BallLaw::axial(
        &radial,
        &contacts.inner,
        &contacts.outer,
        alpha.cos(),
        1.25 * max_deflection_m,
    );
    let onset = radial.onset_m;
    (
        law,
        onset,
        Geometry {
            contact_angle_rad: alpha,
            ..*g
        },
    )
}

impl BearingModel {
    /// Builds the model of an assembly (validated by [`crate::scenario`]).
    pub fn new(s: &Assembly) -> Result<Self, PhysicsError> {
        super::counters::MODEL_BUILDS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let g = &s.geometry;
        let z = g.ball_count;
        let contacts = BearingContacts::new(s);
        let max_deflection_m = MAX_DEFLECTION_FRACTION_OF_BALL * g.ball_diameter_m;
        let axial = if super::axial::applies(s) {
            if s.contact_model != ContactModelKind::Hertz {
                return Err(PhysicsError::Model(
                    "an axial load, a preload, a pair or a contact angle needs contact.model = \
                     \"hertz\""
                        .into(),
                ));
            }
            // The dynamics run with massless balls: the speed effects are the static state's
            // (docs/model.md §7).
            let (mounting, _) = super::axial::static_state(s)?;
            let mounting = mounting.massless();
            let state = mounting.solve(
                [s.shaft.force_x_n(), s.shaft.load_y_n, s.shaft.load_z_n],
                0.0,
            )?;
            Some(Arc::new(AxialModel { mounting, state }))
        } else {
            None
        };
        let law = BallLaw::new(
            s.contact_model,
            &contacts.inner,
            &contacts.outer,
            &contacts.inner_yield,
            &contacts.outer_yield,
            g.contact_angle_rad,
            1.25 * max_deflection_m,
        );
        if !(law.radial_stiffness.is_finite() && law.radial_stiffness > 0.0) {
            return Err(PhysicsError::Model(format!(
                "the contact stiffness is {} N/m^1.5; check the geometry and materials",
                law.radial_stiffness
            )));
        }
        let (law, clearance_m, kin_geometry) = match &axial {
            Some(a) => axial_law(a, &contacts, g, max_deflection_m),
            None => (law, g.radial_clearance_m, *g),
        };
        let (ball_sin, ball_cos): (Vec<f64>, Vec<f64>) = (0..z)
            .map(|j| (std::f64::consts::TAU * j as f64 / z as f64).sin_cos())
            .unzip();
        let defects = s
            .defects
            .iter()
            .map(|d| DefectModel::new(d, &contacts, g))
            .collect();
        let mut model = Self {
            geometry: *g,
            ball_count: z,
            ball_cos,
            ball_sin,
            clearance_m,
            mass_kg: 0.0,
            damping_n_s_per_m: 0.0,
            support_stiffness_n_per_m: 0.0,
            support_damping_n_s_per_m: 0.0,
            total_damping_n_s_per_m: 0.0,
            force_x_n: 0.0,
            force_y_n: 0.0,
            law: Arc::new(law),
            contacts: Arc::new(contacts),
            kinematics: Kinematics::new(&kin_geometry),
            defects,
            max_deflection_m,
            time_step_s: s.time_step_s,
            outer_speed_rad_s: super::kinematics::rpm_to_rad_s(s.outer_race_speed_rpm),
            shaft: s.shaft,
            slip: s.slip,
            axial_freedom: s.axial_freedom && axial.is_some(),
            axial,
        };
        model.set_shaft(&s.shaft);
        Ok(model)
    }

    fn set_shaft(&mut self, shaft: &Shaft) {
        self.mass_kg = shaft.mass_kg;
        self.damping_n_s_per_m = shaft.damping_n_s_per_m;
        self.support_stiffness_n_per_m = shaft.support_stiffness_n_per_m;
        self.support_damping_n_s_per_m = shaft.support_damping_n_s_per_m;
        self.total_damping_n_s_per_m = shaft.damping_n_s_per_m + shaft.support_damping_n_s_per_m;
        self.force_x_n = shaft.force_x_n();
        self.force_y_n = shaft.load_y_n;
        self.shaft = *shaft;
    }

    /// The same bearing carrying a shaft with other values (mass, damping, loads, gravity): no
    /// contact mechanics is recomputed, the law is shared. A bearing under axial load
    /// ([`Self::axial`]) has its static state solved again under the new loads and its law
    /// tabulated again (the axial position it holds depends on them); where that finds no
    /// balance the previous law is kept, and the run's own checks report the overload.
    pub fn with_shaft(&self, shaft: &Shaft) -> Self {
        let mut m = self.clone();
        m.set_shaft(shaft);
        if let Some(a) = &self.axial
            && let Ok(state) = a
                .mounting
                .solve([shaft.force_x_n(), shaft.load_y_n, shaft.load_z_n], 0.0)
        {
            let am = AxialModel {
                mounting: a.mounting.clone(),
                state,
            };
            let (law, clearance, kin) =
                axial_law(&am, &self.contacts, &self.geometry, self.max_deflection_m);
            m.law = Arc::new(law);
            m.clearance_m = clearance;
            m.kinematics = Kinematics::new(&kin);
            m.axial = Some(Arc::new(am));
        }
        m
    }

    /// The same bearing without its defects (the healthy twin of a faulty bearing).
    pub fn without_defects(&self) -> Self {
        let mut m = self.clone();
        m.defects.clear();
        m
    }

    /// The same model with another integration step, s.
    pub fn with_time_step_s(&self, time_step_s: f64) -> Self {
        let mut m = self.clone();
        m.time_step_s = time_step_s;
        m
    }

    /// Whether a defect has a rectangular profile (its clearance jumps at the edges).
    pub fn has_rectangular_defects(&self) -> bool {
        self.defects
            .iter()
            .any(|d| d.profile == crate::bearing::DefectProfile::Rectangular)
    }

    /// The axial position the dynamics hold (or start from, with axial freedom): the static
    /// state's z, m; 0 without the axial model.
    pub fn held_axial_m(&self) -> f64 {
        self.axial
            .as_ref()
            .map_or(0.0, |a| a.state.displacement_m[2])
    }

    /// Outer race speed, rpm.
    pub fn outer_rpm(&self) -> f64 {
        self.outer_speed_rad_s * 60.0 / std::f64::consts::TAU
    }

    /// The contact law in use.
    pub fn contact_model(&self) -> ContactModelKind {
        self.law.kind
    }

    /// Critical interferences (inner, outer) in the normalisation of the active law: Kogut–Etsion's
    /// own for `kogut-etsion`, Jackson–Green's (the seed's Eq. 1) otherwise, m.
    pub fn critical_interferences_m(&self) -> (f64, f64) {
        let c = &self.contacts;
        match self.law.kind {
            ContactModelKind::KogutEtsion => (
                c.inner_yield.kogut_etsion_critical_interference_m,
                c.outer_yield.kogut_etsion_critical_interference_m,
            ),
            _ => (
                c.inner_yield.critical_interference_m,
                c.outer_yield.critical_interference_m,
            ),
        }
    }

    /// The contact state of a ball at angle `angle_rad` with radial deflection `deflection_m`
    /// (after clearance and defects) and defect depth `defect_depth_m`.
    pub fn ball_contact(
        &self,
        angle_rad: f64,
        deflection_m: f64,
        defect_depth_m: f64,
    ) -> BallContact {
        let (di, do_) = self.law.split_m(deflection_m);
        let (ci, co) = self.critical_interferences_m();
        let inner_ratio = di / ci;
        let outer_ratio = do_ / co;
        let ratio = if deflection_m > 0.0 {
            inner_ratio.max(outer_ratio)
        } else {
            0.0
        };
        BallContact {
            angle_rad: angle_rad.rem_euclid(std::f64::consts::TAU),
            deflection_m,
            load_n: self.law.load_n(deflection_m),
            inner_deflection_m: di,
            outer_deflection_m: do_,
            inner_ratio,
            outer_ratio,
            ratio,
            regime: Regime::of_ratio(ratio),
            defect_depth_m,
            contact_angle_rad: self.axial.as_ref().map_or(0.0, |a| {
                let row = a.mounting.rows[0];
                let ua = row.preset_m + row.direction * a.state.displacement_m[2];
                a.mounting
                    .race
                    .ball(deflection_m + self.clearance_m + defect_depth_m, ua)
                    .contact_angle_rad
            }),
        }
    }

    /// The force the bearing and the support push the shaft back with, (F_x, F_y), N, and its
    /// Jacobian ∂F/∂(x, y), N/m (the tangent stiffness), at displacement (x, y) and cage angle
    /// `cage_rad`, defects ignored (nominal geometry): Σ Q_j (cos θ_j, sin θ_j) + k_s (x, y).
    pub fn restoring_force_and_stiffness(
        &self,
        x_m: f64,
        y_m: f64,
        cage_rad: f64,
    ) -> ([f64; 2], [[f64; 2]; 2]) {
        self.restoring_force_and_stiffness_with(x_m, y_m, cage_rad, &[])
    }

    /// As [`Self::restoring_force_and_stiffness`] with extra clearance `beta_m[j]` on ball j
    /// (a ball in a defect; missing entries are 0).
    pub fn restoring_force_and_stiffness_with(
        &self,
        x_m: f64,
        y_m: f64,
        cage_rad: f64,
        beta_m: &[f64],
    ) -> ([f64; 2], [[f64; 2]; 2]) {
        let (s, c) = cage_rad.sin_cos();
        let mut f = [0.0; 2];
        let mut k = [[0.0; 2]; 2];
        for j in 0..self.ball_count {
            let cj = c * self.ball_cos[j] - s * self.ball_sin[j];
            let sj = s * self.ball_cos[j] + c * self.ball_sin[j];
            let d = x_m * cj + y_m * sj - self.clearance_m - beta_m.get(j).copied().unwrap_or(0.0);
            if d <= 0.0 {
                continue;
            }
            let q = self.law.load_n(d);
            let kq = self.law.slope_n_per_m(d);
            f[0] += q * cj;
            f[1] += q * sj;
            k[0][0] += kq * cj * cj;
            k[0][1] += kq * cj * sj;
            k[1][1] += kq * sj * sj;
        }
        let ks = self.support_stiffness_n_per_m;
        if ks > 0.0 {
            f[0] += ks * x_m;
            f[1] += ks * y_m;
            k[0][0] += ks;
            k[1][1] += ks;
        }
        k[1][0] = k[0][1];
        (f, k)
    }
}
