//! A bearing under combined radial and axial load, and a preloaded pair: the ball–race geometry
//! of Jones (1960) and Harris & Kotzalas (*Rolling Bearing Analysis*, 5th ed., vol. 1, ch. 2 and
//! 7), docs/model.md §7.
//!
//! The centres of curvature of a ball's inner and outer grooves lie A = B·D apart, with the
//! total curvature B = f_i + f_o − 1 (f = r/D, the groove's conformity). Where a ball touches
//! both races without load, the line between the two centres makes the free contact angle α₀
//! with the radial plane; for a deep groove bearing of radial clearance c_r (half the diametral
//! clearance P_d) cos α₀ = 1 − P_d/(2A) = 1 − c_r/A (Harris eq. 2.22). When the inner ring
//! moves by u_r towards the ball (radially, in the ball's direction) and u_a axially, the
//! centres are
//!
//! s_r = A cos α₀ + u_r (radial),  s_a = a₀ + u_a (axial)
//!
//! apart, with a₀ = 0 for a deep groove bearing (u_a measured from the rings' centred position)
//! and a₀ = A sin α₀ for an angular-contact bearing (from the position where its axial play is
//! just taken up). The ball's normal approach is δ_n = √(s_r² + s_a²) − A, its contact angle
//! α = atan(s_a/s_r), its load Q = K_n δ_n^{3/2} (Hertz, inner and outer contacts in series),
//! and it pushes the shaft back with Q cos α radially and Q sin α axially.
//!
//! Speed effects (`operation.speed_effects`, off by default: massless balls, as in the seed
//! paper) follow Jones (1960) with outer raceway control (Harris & Kotzalas vol. 2 ch. 3): the
//! ball's centre (X₁ axially, X₂ radially from the outer groove's curvature centre) is no longer
//! on the line between the two centres. Its outer contact is δ_o = √(X₁² + X₂²) − (f_o − ½)D at
//! angle α_o, its inner δ_i = √((A₁−X₁)² + (A₂−X₂)²) − (f_i − ½)D at α_i (A₁ = s_a, A₂ = s_r),
//! each with its own Hertz stiffness, and the ball balances
//!
//! Q_o sin α_o − Q_i sin α_i − (2M_g/D) cos α_o = 0,
//! Q_o cos α_o − Q_i cos α_i + (2M_g/D) sin α_o − F_c = 0,
//!
//! with the centrifugal force F_c = m_b (d_m/2) ω_m² (m_b = ρπD³/6, ω_m the cage speed) and the
//! gyroscopic moment M_g = J ω_B ω_m sin β (J = m_b D²/10, ω_B the ball's rolling spin speed,
//! the pitch angle tan β = sin α_o/(cos α_o + D/d_m)), all taken up at the outer race. The
//! shaft feels the inner contact: Q_i cos α_i radially, Q_i sin α_i axially. At speed the outer
//! contact carries more than the inner and its angle is smaller (α_o < α_i).
//!
//! A deep groove bearing under pure axial load F_a (all Z balls alike, u_r = 0) obeys the
//! classic relation F_a = Z K_n (B D)^{3/2} (cos α₀/cos α − 1)^{3/2} sin α (Harris eq. 7.43),
//! which the tests solve independently.
//!
//! The dynamics keeps the shaft's two radial degrees of freedom: the axial position is held at
//! its static value (the axial load and the preload set it), and each ball's radial law
//! Q_r(u_r) = Q(δ_n) cos α at that axial position is tabulated ([`super::law::BallLaw::axial`]).
//! Where neither axial load, preload nor a contact angle is given, none of this is used and the
//! model is the seed paper's.

use std::f64::consts::TAU;

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

use super::PhysicsError;
use super::hertz::{Curvature, HertzContact, Race, series_stiffness};
use crate::bearing::{Arrangement, Assembly, Geometry};

/// The ball–race geometry of one row of balls, as the Jones–Harris model needs it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RaceGeometry {
    /// Z.
    pub ball_count: usize,
    /// D, m.
    pub ball_diameter_m: f64,
    /// d_m, m.
    pub pitch_diameter_m: f64,
    /// f_i = r_i / D.
    pub inner_conformity: f64,
    /// f_o = r_o / D.
    pub outer_conformity: f64,
    /// B = f_i + f_o − 1.
    pub total_curvature: f64,
    /// A = B D, the distance between the groove curvature centres, m.
    pub centre_distance_m: f64,
    /// α₀, the free (unloaded) contact angle, rad.
    pub free_contact_angle_rad: f64,
    /// The nominal contact angle, rad: 0 for a deep groove bearing, α₀ for an angular-contact one.
    pub nominal_contact_angle_rad: f64,
    /// a₀, the axial separation of the centres at u_a = 0, m.
    pub axial_offset_m: f64,
    /// K_n, the normal Hertz stiffness of a ball (inner and outer contacts in series) at the
    /// nominal contact angle, N/m^{3/2}.
    pub normal_stiffness_n_per_m1_5: f64,
    /// The ball's inner contact (curvatures at the nominal angle), for pressures.
    #[serde(skip)]
    pub inner: HertzContact,
    /// The outer contact.
    #[serde(skip)]
    pub outer: HertzContact,
}

/// How far the speed effects may turn a ball's contact angles from the massless ones, rad (20°).
/// Beyond it the grooves' shoulders, which the full-circle groove geometry of the model does not
/// have, would take the contact (at high speed and light load Jones's equations slide the ball
/// down the outer groove towards the inner groove's far flank); the static solution then stops
/// with a message.
pub const MAX_SPEED_ANGLE_SHIFT_RAD: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// One ball's contact at one position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BallState {
    /// Normal approach δ_n (inner and outer together), m (negative: a gap).
    pub normal_deflection_m: f64,
    /// Contact angle α at the inner race, rad (the outer's too without speed effects).
    pub contact_angle_rad: f64,
    /// Normal load Q at the inner race, N (0 in a gap): what the shaft feels.
    pub load_n: f64,
    /// Contact angle at the outer race, rad.
    pub outer_contact_angle_rad: f64,
    /// Normal load at the outer race, N (above the inner's by the centrifugal force at speed).
    pub outer_load_n: f64,
}

/// What turning does to a ball (docs/model.md §7): the values [`RaceGeometry::ball_at_speed`]
/// balances it with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedEffects {
    /// The shaft speed they are taken at, rpm.
    pub shaft_speed_rpm: f64,
    /// m_b = ρ π D³ / 6, kg.
    pub ball_mass_kg: f64,
    /// ω_m, the cage's (the balls' orbital) speed, rad/s.
    pub cage_speed_rad_s: f64,
    /// ω_B, the ball's spin speed relative to the cage (rolling kinematics), rad/s.
    pub ball_spin_rad_s: f64,
    /// F_c = m_b (d_m/2) ω_m², N.
    pub centrifugal_force_n: f64,
    /// J ω_B ω_m = (m_b D²/10) ω_B ω_m, N·m: the gyroscopic moment at β = 90°.
    pub gyroscopic_scale_n_m: f64,
}

impl SpeedEffects {
    /// At shaft speed `rpm` (outer race at `outer_rpm`) for a ball of density `density_kg_m3`.
    pub fn new(race: &RaceGeometry, rpm: f64, outer_rpm: f64, density_kg_m3: f64) -> Self {
        let d = race.ball_diameter_m;
        let dm = race.pitch_diameter_m;
        let gamma = d * race.nominal_contact_angle_rad.cos() / dm;
        let wi = rpm * TAU / 60.0;
        let wo = outer_rpm * TAU / 60.0;
        let wm = 0.5 * (wi * (1.0 - gamma) + wo * (1.0 + gamma));
        let wb = 0.5 * dm / d * (1.0 - gamma * gamma) * (wi - wo);
        let m = density_kg_m3 * std::f64::consts::PI * d * d * d / 6.0;
        Self {
            shaft_speed_rpm: rpm,
            ball_mass_kg: m,
            cage_speed_rad_s: wm,
            ball_spin_rad_s: wb,
            centrifugal_force_n: m * 0.5 * dm * wm * wm,
            gyroscopic_scale_n_m: m * d * d / 10.0 * wb * wm,
        }
    }
}

impl RaceGeometry {
    /// From a validated geometry and the contacts' materials.
    pub fn new(s: &Assembly) -> Result<Self, PhysicsError> {
        let g = &s.geometry;
        let d = g.ball_diameter_m;
        let f_i = g.inner_groove_radius_m / d;
        let f_o = g.outer_groove_radius_m / d;
        let b = f_i + f_o - 1.0;
        if !(b > 0.0) {
            return Err(PhysicsError::Model(format!(
                "the grooves' conformities f_i = {f_i:.4} and f_o = {f_o:.4} leave no total \
                 curvature (B = f_i + f_o − 1 = {b:.4} must be positive)"
            )));
        }
        let a = b * d;
        let (alpha0, nominal, a0) = if g.contact_angle_rad > 0.0 {
            let al = g.contact_angle_rad;
            (al, al, a * al.sin())
        } else {
            let c = 1.0 - g.radial_clearance_m / a;
            if !(c > 0.0) {
                return Err(PhysicsError::Model(format!(
                    "the radial clearance {:.1} µm is larger than the groove centres' distance \
                     A = B D = {:.1} µm: no free contact angle",
                    g.radial_clearance_m * 1e6,
                    a * 1e6
                )));
            }
            (c.acos(), 0.0, 0.0)
        };
        let (inner, outer) = contacts_at(g, nominal, s);
        Ok(Self {
            ball_count: g.ball_count,
            ball_diameter_m: d,
            pitch_diameter_m: g.pitch_diameter_m,
            inner_conformity: f_i,
            outer_conformity: f_o,
            total_curvature: b,
            centre_distance_m: a,
            free_contact_angle_rad: alpha0,
            nominal_contact_angle_rad: nominal,
            axial_offset_m: a0,
            normal_stiffness_n_per_m1_5: series_stiffness(
                inner.stiffness_n_per_m1_5,
                outer.stiffness_n_per_m1_5,
            ),
            inner,
            outer,
        })
    }

    /// A ball's contact when the inner ring approaches it by `radial_m` and `axial_m`.
    #[inline]
    pub fn ball(&self, radial_m: f64, axial_m: f64) -> BallState {
        let a = self.centre_distance_m;
        let sr = a * self.free_contact_angle_rad.cos() + radial_m;
        let sa = self.axial_offset_m + axial_m;
        let dn = sr.hypot(sa) - a;
        let q = if dn > 0.0 {
            self.normal_stiffness_n_per_m1_5 * dn * dn.sqrt()
        } else {
            0.0
        };
        let alpha = sa.atan2(sr);
        BallState {
            normal_deflection_m: dn,
            contact_angle_rad: alpha,
            load_n: q,
            outer_contact_angle_rad: alpha,
            outer_load_n: q,
        }
    }

    /// A ball's contacts at speed (see the module's doc): Newton's method on the ball centre
    /// (X₁, X₂) from the massless solution, a central-difference Jacobian and a backtracking
    /// line search, to a force residual of 1e-10 of the loads.
    pub fn ball_at_speed(&self, radial_m: f64, axial_m: f64, sp: &SpeedEffects) -> BallState {
        let massless = self.ball(radial_m, axial_m);
        // A ball the massless rings leave free rests on the outer race under F_c, unless
        // Jones's balance wedges it (it rolls down the outer groove and closes the gap).
        let free = BallState {
            load_n: 0.0,
            outer_load_n: sp.centrifugal_force_n,
            ..massless
        };
        let d = self.ball_diameter_m;
        let a1 = self.axial_offset_m + axial_m;
        let a2 = self.centre_distance_m * self.free_contact_angle_rad.cos() + radial_m;
        let (ro, ri) = (
            (self.outer_conformity - 0.5) * d,
            (self.inner_conformity - 0.5) * d,
        );
        let (ki, ko) = (
            self.inner.stiffness_n_per_m1_5,
            self.outer.stiffness_n_per_m1_5,
        );
        let hertz = |k: f64, dl: f64| if dl > 0.0 { k * dl * dl.sqrt() } else { 0.0 };
        let gamma_d = d / self.pitch_diameter_m;
        // The contacts at ball centre x = (X1, X2) and the balance's residual.
        let state = |x: [f64; 2]| {
            let lo = x[0].hypot(x[1]);
            let li = (a1 - x[0]).hypot(a2 - x[1]);
            let (dlo, dli) = (lo - ro, li - ri);
            let (qo, qi) = (hertz(ko, dlo), hertz(ki, dli));
            let (so, co) = (x[0] / lo, x[1] / lo);
            let (si, ci) = ((a1 - x[0]) / li, (a2 - x[1]) / li);
            let beta = so.atan2(co + gamma_d);
            let mg = sp.gyroscopic_scale_n_m * beta.sin();
            let r = [
                qo * so - qi * si - 2.0 * mg / d * co,
                qo * co - qi * ci + 2.0 * mg / d * so - sp.centrifugal_force_n,
            ];
            (r, qo, qi, so.atan2(co), si.atan2(ci), dlo + dli)
        };
        // Start: on the line between the centres, the approach shared as the massless ball's,
        // and the outer contact pressed by F_c alone where the inner one is open.
        let l = a1.hypot(a2);
        let (ua1, ua2) = (a1 / l, a2 / l);
        let dn = l - self.centre_distance_m;
        let share_o = ko.powf(-2.0 / 3.0) / (ki.powf(-2.0 / 3.0) + ko.powf(-2.0 / 3.0));
        let dlo0 = (dn * share_o).max((sp.centrifugal_force_n / ko).powf(2.0 / 3.0));
        let mut x = [ua1 * (ro + dlo0), ua2 * (ro + dlo0)];
        let scale = sp.centrifugal_force_n + hertz(ki, dn.max(0.0)) + 1e-12;
        let norm = |r: [f64; 2]| r[0].hypot(r[1]);
        let mut cur = state(x);
        let h = d * 1e-9;
        for _ in 0..100 {
            if norm(cur.0) <= 1e-10 * scale {
                break;
            }
            let mut jac = [[0.0; 2]; 2];
            for c in 0..2 {
                let (mut xp, mut xm) = (x, x);
                xp[c] += h;
                xm[c] -= h;
                let (rp, rm) = (state(xp).0, state(xm).0);
                for r in 0..2 {
                    jac[r][c] = (rp[r] - rm[r]) / (2.0 * h);
                }
            }
            let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
            if det == 0.0 || !det.is_finite() {
                break;
            }
            let r = cur.0;
            let step = [
                -(jac[1][1] * r[0] - jac[0][1] * r[1]) / det,
                -(-jac[1][0] * r[0] + jac[0][0] * r[1]) / det,
            ];
            let mut t = 1.0;
            loop {
                let trial = [x[0] + t * step[0], x[1] + t * step[1]];
                let st = state(trial);
                if norm(st.0) < norm(cur.0) || t < 1e-8 {
                    x = trial;
                    cur = st;
                    break;
                }
                t *= 0.5;
            }
        }
        let (r, qo, qi, alpha_o, alpha_i, dn_total) = cur;
        let shift = (alpha_o - massless.contact_angle_rad)
            .abs()
            .max((alpha_i - massless.contact_angle_rad).abs());
        if norm(r) > 1e-8 * scale || shift > MAX_SPEED_ANGLE_SHIFT_RAD || qi <= 0.0 {
            if massless.normal_deflection_m <= 0.0 {
                return free;
            }
            // No balance near the massless ball: beyond the model (see the constant).
            return BallState {
                load_n: f64::NAN,
                outer_load_n: f64::NAN,
                ..massless
            };
        }
        BallState {
            normal_deflection_m: dn_total,
            contact_angle_rad: alpha_i,
            load_n: qi,
            outer_contact_angle_rad: alpha_o,
            outer_load_n: qo,
        }
    }

    /// The largest Hertz pressure of a ball carrying `load_n`, Pa (inner or outer contact).
    pub fn max_pressure_pa(&self, load_n: f64) -> f64 {
        self.inner
            .max_pressure_pa(load_n)
            .max(self.outer.max_pressure_pa(load_n))
    }

    /// The axial approach of a row under a pure axial load `axial_n` (all balls alike, no
    /// radial displacement), m, by bisection on the one-dimensional relation.
    pub fn axial_approach_m(&self, axial_n: f64) -> Result<f64, PhysicsError> {
        if axial_n <= 0.0 {
            return Ok(0.0);
        }
        let z = self.ball_count as f64;
        let force = |u: f64| {
            let b = self.ball(0.0, u);
            z * b.load_n * b.contact_angle_rad.sin()
        };
        let mut hi = self.ball_diameter_m * 1e-3;
        while force(hi) < axial_n {
            hi *= 2.0;
            if hi > self.ball_diameter_m {
                return Err(PhysicsError::NoEquilibrium(format!(
                    "an axial load of {axial_n:.0} N pushes the rings further apart than the ball \
                     diameter"
                )));
            }
        }
        let mut lo = 0.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if force(mid) < axial_n {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-15 * hi {
                break;
            }
        }
        Ok(0.5 * (lo + hi))
    }
}

/// The inner and outer Hertz contacts of a ball at contact angle `alpha_rad`: the raceway's
/// radius in the rolling direction is (d_m ∓ D cos α)/(2 cos α) (Harris eq. 2.27–2.30). At α = 0
/// the groove-bottom diameters of [`Geometry`] (d_m ∓ D ∓ c_r), as the radial model uses.
fn contacts_at(g: &Geometry, alpha_rad: f64, s: &Assembly) -> (HertzContact, HertzContact) {
    let d = g.ball_diameter_m;
    let (di, do_) = if alpha_rad == 0.0 {
        (g.inner_raceway_diameter_m(), g.outer_raceway_diameter_m())
    } else {
        let c = alpha_rad.cos();
        (
            (g.pitch_diameter_m - d * c) / c,
            (g.pitch_diameter_m + d * c) / c,
        )
    };
    let m = &s.materials;
    (
        HertzContact::new(
            Curvature::ball_on_race(d, di, g.inner_groove_radius_m, Race::Inner),
            &m.ball,
            &m.inner_race,
        ),
        HertzContact::new(
            Curvature::ball_on_race(d, do_, g.outer_groove_radius_m, Race::Outer),
            &m.ball,
            &m.outer_race,
        ),
    )
}

/// One row of balls in a mounting: which way it carries axial load and how far it is preset.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Row {
    /// +1: the row is loaded by the shaft moving towards +z; −1: towards −z.
    pub direction: f64,
    /// The row's axial approach at z = 0 (the preload's), m.
    pub preset_m: f64,
    /// The plane of the row's ball centres, from the mounting's centre along z, m: 0 for one
    /// bearing; for a pair ∓L/2 (back to back) or ±L/2 (face to face) for the row loaded by a
    /// shaft moving towards ±z, L the row spacing.
    pub station_m: f64,
}

/// The bearing as mounted: one row (a single bearing) or two opposed rows (a preloaded
/// back-to-back pair, both rows of the same bearing, the cages in step).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mounting {
    /// The rows' geometry.
    pub race: RaceGeometry,
    /// The rows.
    pub rows: Vec<Row>,
    /// The axial preload, N (0 for a single bearing).
    pub preload_n: f64,
    /// The balls' centrifugal force and gyroscopic moment (None: massless balls).
    pub speed: Option<SpeedEffects>,
}

/// The solved static state of a mounting.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaticState {
    /// The shaft's displacement (x, y, z), m.
    pub displacement_m: [f64; 3],
    /// Each row's balls, in order of their angle ψ_j = 2π j/Z from +x.
    pub rows: Vec<Vec<BallState>>,
    /// −∂F/∂u at the solution, N/m (rows and columns x, y, z).
    pub stiffness_n_per_m: [[f64; 3]; 3],
    /// −∂M/∂θ at the solution, N·m/rad (rows and columns θ_x, θ_y): the tilting stiffness
    /// about the mounting's centre, with the shaft's tilt held at 0 ([`Mounting::tilting_stiffness`]).
    pub tilting_stiffness_n_m_per_rad: [[f64; 2]; 2],
    /// The moment of the balls on the shaft at the solution, (M_x, M_y), N·m: what holds the
    /// tilt at 0 (the shaft's other support, or the pair itself) must take it.
    pub moment_n_m: [f64; 2],
    /// Newton iterations used.
    pub iterations: usize,
}

impl StaticState {
    /// The loaded balls' mean contact angle, weighted by their loads, rad (the angle the
    /// kinematic frequencies use: docs/model.md §7); at speed each ball's is the mean of its
    /// inner and outer angles.
    pub fn operating_contact_angle_rad(&self) -> f64 {
        let (mut w, mut s) = (0.0, 0.0);
        for b in self.rows.iter().flatten() {
            w += b.load_n;
            s += b.load_n * 0.5 * (b.contact_angle_rad.abs() + b.outer_contact_angle_rad.abs());
        }
        if w > 0.0 { s / w } else { 0.0 }
    }

    /// The largest ball load, N.
    pub fn max_ball_load_n(&self) -> f64 {
        self.rows
            .iter()
            .flatten()
            .map(|b| b.load_n)
            .fold(0.0, f64::max)
    }

    /// The number of balls carrying load, over all rows.
    pub fn loaded_balls(&self) -> usize {
        self.rows
            .iter()
            .flatten()
            .filter(|b| b.load_n > 0.0)
            .count()
    }
}

impl Mounting {
    /// The mounting of an assembly: a single row, or a back-to-back pair preset so that each
    /// row carries the preload at z = 0.
    pub fn new(s: &Assembly) -> Result<Self, PhysicsError> {
        let race = RaceGeometry::new(s)?;
        let preload = s.shaft.preload_n;
        let rows = match s.geometry.arrangement {
            Arrangement::Single => vec![Row {
                direction: 1.0,
                preset_m: 0.0,
                station_m: 0.0,
            }],
            pair @ (Arrangement::BackToBack | Arrangement::FaceToFace) => {
                let p = race.axial_approach_m(preload)?;
                // A row's line of contact, through its ball centre at (d_m/2, station) along
                // (cos α, dir sin α), meets the axis at station − dir (d_m/2) tan α: outside
                // the rows back to back (the row loaded towards +z at −L/2), between them face
                // to face (at +L/2).
                let side = if pair == Arrangement::BackToBack {
                    -0.5
                } else {
                    0.5
                };
                let l = s.geometry.row_spacing_m;
                vec![
                    Row {
                        direction: 1.0,
                        preset_m: p,
                        station_m: side * l,
                    },
                    Row {
                        direction: -1.0,
                        preset_m: p,
                        station_m: -side * l,
                    },
                ]
            }
        };
        let speed = s.speed_effects_rpm.map(|rpm| {
            SpeedEffects::new(
                &race,
                rpm,
                s.outer_race_speed_rpm,
                s.materials.ball.props.density_kg_m3,
            )
        });
        Ok(Self {
            race,
            rows,
            preload_n: preload,
            speed,
        })
    }

    /// The same mounting with massless balls (what the dynamics run with).
    pub fn massless(&self) -> Self {
        Self {
            speed: None,
            ..self.clone()
        }
    }

    /// The balls' states and the force of the bearing on the shaft (x, y, z), N, at shaft
    /// displacement `u` (m) with the cage at `cage_rad`.
    pub fn force_n(&self, u: [f64; 3], cage_rad: f64) -> ([f64; 3], Vec<Vec<BallState>>) {
        let z = self.race.ball_count;
        let mut rows: Vec<Vec<BallState>> = (0..self.rows.len())
            .map(|_| Vec::with_capacity(z))
            .collect();
        let f = self.force_visit(u, cage_rad, |r, _, b| rows[r].push(*b));
        (f, rows)
    }

    /// The force of the bearing on the shaft (x, y, z), N, at shaft displacement `u` (m) with
    /// the cage at `cage_rad`: for every row r and ball j at ψ_j = cage + 2πj/Z, the ball at
    /// radial approach u_x cos ψ + u_y sin ψ and axial approach preset_r + dir_r u_z pushes back
    /// with −Q (cos α cos ψ, cos α sin ψ, dir_r sin α). Each ball's state goes to
    /// `visit(r, j, state)`. The static solution and the dynamics with axial freedom both take
    /// the force from here.
    pub fn force_visit(
        &self,
        u: [f64; 3],
        cage_rad: f64,
        visit: impl FnMut(usize, usize, &BallState),
    ) -> [f64; 3] {
        self.force_visit_cleared(u, cage_rad, None, visit)
    }

    /// [`Self::force_visit`] with a defect's extra clearance `beta[j]` at ball position j,
    /// which lowers the radial approach of that position's balls in every row, m.
    pub fn force_visit_cleared(
        &self,
        u: [f64; 3],
        cage_rad: f64,
        beta: Option<&[f64]>,
        visit: impl FnMut(usize, usize, &BallState),
    ) -> [f64; 3] {
        let f = self.tilted_force_visit([u[0], u[1], u[2], 0.0, 0.0], cage_rad, beta, visit);
        [f[0], f[1], f[2]]
    }

    /// The inner groove's curvature centre of a row's balls, in the (radial, axial) plane of
    /// each ball, m: the ball centre (d_m/2, station) moved (f_i − ½) D along the free contact
    /// angle's line, (cos α₀, dir sin α₀). The point whose rigid-body motion with the inner
    /// ring sets the ball's approach (Jones 1960; Harris & Kotzalas vol. 2 §1.3).
    pub fn inner_centre_m(&self, row: &Row) -> (f64, f64) {
        let e = (self.race.inner_conformity - 0.5) * self.race.ball_diameter_m;
        let (s, c) = self.race.free_contact_angle_rad.sin_cos();
        (
            0.5 * self.race.pitch_diameter_m + e * c,
            row.station_m + row.direction * e * s,
        )
    }

    /// The generalised force of the bearing on the shaft, (F_x, F_y, F_z, M_x, M_y) in N and
    /// N·m about the mounting's centre, at displacement and small tilt `q` = (x, y, z, θ_x,
    /// θ_y) in m and rad. The inner groove centre of ball j of row r, at (ℜ, z_r) in its plane
    /// at ψ_j, moves by u + θ × p: radially x cos ψ + y sin ψ + z_r (θ_y cos ψ − θ_x sin ψ),
    /// axially z + ℜ (θ_x sin ψ − θ_y cos ψ). With the potential V = Σ (2/5) K_n δ_n^{5/2} the
    /// force is −∂V/∂q = −Σ Q ∂δ_n/∂q, ∂δ_n = cos α ∂(radial) + dir sin α ∂(axial), so the
    /// stiffness −∂²V/∂q² is symmetric. At θ = 0 this is [`Self::force_visit_cleared`] to the
    /// last bit.
    pub fn tilted_force_visit(
        &self,
        q: [f64; 5],
        cage_rad: f64,
        beta: Option<&[f64]>,
        mut visit: impl FnMut(usize, usize, &BallState),
    ) -> [f64; 5] {
        let z = self.race.ball_count;
        let mut f = [0.0; 5];
        let [ux, uy, uz, tx, ty] = q;
        for (r, row) in self.rows.iter().enumerate() {
            let (rc, zc) = self.inner_centre_m(row);
            for j in 0..z {
                let psi = cage_rad + TAU * j as f64 / z as f64;
                let (sp, cp) = psi.sin_cos();
                let dr_tx = -zc * sp;
                let dr_ty = zc * cp;
                let da_tx = rc * sp;
                let da_ty = -rc * cp;
                let ur = ux * cp + uy * sp + (dr_ty * ty + dr_tx * tx) - beta.map_or(0.0, |b| b[j]);
                let ua = row.preset_m + row.direction * (uz + (da_tx * tx + da_ty * ty));
                let b = ball_of(&self.race, self.speed.as_ref(), ur, ua);
                let (sa, ca) = b.contact_angle_rad.sin_cos();
                let (qc, qs) = (b.load_n * ca, row.direction * b.load_n * sa);
                f[0] -= qc * cp;
                f[1] -= qc * sp;
                f[2] -= qs;
                f[3] -= qc * dr_tx + qs * da_tx;
                f[4] -= qc * dr_ty + qs * da_ty;
                visit(r, j, &b);
            }
        }
        f
    }

    /// The tilting stiffness at displacement `u` (tilt 0), −∂M/∂θ, N·m/rad (rows and columns
    /// θ_x, θ_y), by central differences of [`Self::tilted_force_visit`].
    pub fn tilting_stiffness(&self, u: [f64; 3], cage_rad: f64) -> [[f64; 2]; 2] {
        let h = self.race.ball_diameter_m * 1e-8 / (0.5 * self.race.pitch_diameter_m);
        let at = |tx: f64, ty: f64| {
            self.tilted_force_visit([u[0], u[1], u[2], tx, ty], cage_rad, None, |_, _, _| {})
        };
        let column = |p: [f64; 5], n: [f64; 5]| [3, 4].map(|r| -(p[r] - n[r]) / (2.0 * h));
        let kx = column(at(h, 0.0), at(-h, 0.0));
        let ky = column(at(0.0, h), at(0.0, -h));
        [[kx[0], ky[0]], [kx[1], ky[1]]]
    }

    /// The static state under the external force `load_n` (x, y, z; gravity included), N.
    /// Newton's method on the three displacements with a central-difference Jacobian and a
    /// backtracking line search, started from the pure-axial solution.
    pub fn solve(&self, load_n: [f64; 3], cage_rad: f64) -> Result<StaticState, PhysicsError> {
        let target = Vector3::from(load_n);
        let norm = target.norm();
        if !norm.is_finite() {
            return Err(PhysicsError::NoEquilibrium(format!(
                "the static load is not finite ({load_n:?} N)"
            )));
        }
        let residual = |u: &Vector3<f64>| {
            let (f, _) = self.force_n([u.x, u.y, u.z], cage_rad);
            Vector3::from(f) + target
        };
        let scale = self.race.ball_diameter_m * 1e-4;
        let jacobian = |u: &Vector3<f64>| {
            let h = scale * 1e-4;
            let mut j = Matrix3::zeros();
            for c in 0..3 {
                let mut up = *u;
                let mut dn = *u;
                up[c] += h;
                dn[c] -= h;
                let col = (residual(&up) - residual(&dn)) / (2.0 * h);
                j.set_column(c, &col);
            }
            j
        };
        // Start: the axial approach the axial load alone gives a single row, the radial one
        // from Stribeck's estimate of the most loaded ball (Q_max = 5 F_r / Z).
        let z = self.race.ball_count as f64;
        let k = self.race.normal_stiffness_n_per_m1_5;
        let fr = (load_n[0] * load_n[0] + load_n[1] * load_n[1]).sqrt();
        let mut u = Vector3::zeros();
        if fr > 0.0 {
            let d = (5.0 * fr / (z * k)).powf(2.0 / 3.0);
            let c = self.race.centre_distance_m * (1.0 - self.race.free_contact_angle_rad.cos());
            let r = if self.race.axial_offset_m > 0.0 {
                d
            } else {
                d + c
            };
            u.x = r * load_n[0] / fr;
            u.y = r * load_n[1] / fr;
        }
        if self.rows.len() == 1 && load_n[2] != 0.0 {
            u.z = load_n[2].signum() * self.race.axial_approach_m(load_n[2].abs())?;
        }
        if self.speed.is_some() {
            // At speed: from the massless balls' solution.
            let m = self.massless().solve(load_n, cage_rad)?;
            u = Vector3::from(m.displacement_m);
        }
        let tol = 1e-10 * norm.max(self.preload_n).max(1e-6);
        let mut g = residual(&u);
        let beyond = |g: &Vector3<f64>| {
            PhysicsError::NoEquilibrium(format!(
                "at {:.0} rpm the balls' centrifugal force and gyroscopic moment find no balance \
                 within 20° of the massless contact angles (beyond, the grooves' shoulders, \
                 which the model does not have, would carry the balls; residual {:.3e} N): lower \
                 operation.shaft_speed_rpm, raise the axial load or preload, or set \
                 operation.speed_effects = false",
                self.speed.map_or(0.0, |s| s.shaft_speed_rpm),
                g.norm()
            ))
        };
        if !g.norm().is_finite() {
            return Err(beyond(&g));
        }
        for it in 0..200 {
            if g.norm() <= tol {
                let jac = jacobian(&u);
                // The balls' states and their moment in one pass.
                let mut rows: Vec<Vec<BallState>> = (0..self.rows.len())
                    .map(|_| Vec::with_capacity(self.race.ball_count))
                    .collect();
                let f = self.tilted_force_visit(
                    [u.x, u.y, u.z, 0.0, 0.0],
                    cage_rad,
                    None,
                    |r, _, b| rows[r].push(*b),
                );
                let moment = [f[3], f[4]];
                let tilting = self.tilting_stiffness([u.x, u.y, u.z], cage_rad);
                let mut kmat = [[0.0; 3]; 3];
                for (r, row) in kmat.iter_mut().enumerate() {
                    for (c, v) in row.iter_mut().enumerate() {
                        *v = -jac[(r, c)];
                    }
                }
                return Ok(StaticState {
                    displacement_m: [u.x, u.y, u.z],
                    rows,
                    stiffness_n_per_m: kmat,
                    tilting_stiffness_n_m_per_rad: tilting,
                    moment_n_m: moment,
                    iterations: it,
                });
            }
            let jac = jacobian(&u);
            // The residual's Jacobian is −K; a small Levenberg term keeps it invertible where
            // too few balls touch (a direction with no stiffness yet).
            let lambda = 1e-9 * (jac[(0, 0)].abs() + jac[(1, 1)].abs() + jac[(2, 2)].abs());
            let reg = jac - Matrix3::identity() * lambda.max(1e-3);
            let step = match reg.try_inverse() {
                Some(inv) => -(inv * g),
                None => g / g.norm() * scale,
            };
            let step = if step.norm() > 10.0 * scale {
                step * (10.0 * scale / step.norm())
            } else {
                step
            };
            let mut t = 1.0;
            loop {
                let trial = u + step * t;
                let gt = residual(&trial);
                if !gt.norm().is_finite() && self.speed.is_some() {
                    if t < 1e-6 {
                        return Err(beyond(&gt));
                    }
                    t *= 0.5;
                    continue;
                }
                if gt.norm() < g.norm() || t < 1e-6 {
                    u = trial;
                    g = gt;
                    break;
                }
                t *= 0.5;
            }
            if u.norm() > self.race.ball_diameter_m {
                break;
            }
        }
        if self.speed.is_some() {
            return Err(beyond(&g));
        }
        Err(PhysicsError::NoEquilibrium(format!(
            "the bearing finds no balance under F = ({:.1}, {:.1}, {:.1}) N{}",
            load_n[0],
            load_n[1],
            load_n[2],
            if self.rows.len() == 1 && self.race.axial_offset_m > 0.0 && load_n[2] <= 0.0 {
                ": a single angular-contact bearing needs an axial load towards +z \
                 (shaft.load_z_n > 0) or a back-to-back pair (geometry.arrangement)"
            } else {
                ""
            }
        )))
    }

    /// The radial law of one ball position at the axial displacement `axial_m` (held): the sum
    /// over the rows of Q cos α as a function of the radial approach u_r, N; and where the first
    /// row touches, m (the onset: contact for u_r above it).
    pub fn radial_law(&self, axial_m: f64) -> RadialLaw {
        let ua: Vec<f64> = self
            .rows
            .iter()
            .map(|r| r.preset_m + r.direction * axial_m)
            .collect();
        // The onset: √(s_r² + s_a²) = A, s_r = A cos α₀ + u_r.
        let a = self.race.centre_distance_m;
        let onset = ua
            .iter()
            .map(|&u| {
                let sa = self.race.axial_offset_m + u;
                if sa.abs() >= a {
                    f64::NEG_INFINITY
                } else {
                    (a * a - sa * sa).sqrt() - a * self.race.free_contact_angle_rad.cos()
                }
            })
            .fold(f64::INFINITY, f64::min);
        RadialLaw {
            race: self.race,
            speed: self.speed,
            axial_m: ua,
            onset_m: onset,
        }
    }
}

/// One ball position's radial load at a held axial displacement (see [`Mounting::radial_law`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RadialLaw {
    race: RaceGeometry,
    speed: Option<SpeedEffects>,
    axial_m: Vec<f64>,
    /// The radial approach where contact begins, m.
    pub onset_m: f64,
}

impl RadialLaw {
    /// The radial load Σ Q cos α at radial approach `radial_m`, N, and the normal deflection of
    /// the most deflected row, m.
    pub fn load_n(&self, radial_m: f64) -> (f64, f64) {
        let mut q = 0.0;
        let mut dn = f64::NEG_INFINITY;
        for &ua in &self.axial_m {
            let b = ball_of(&self.race, self.speed.as_ref(), radial_m, ua);
            q += b.load_n * b.contact_angle_rad.cos();
            dn = dn.max(b.normal_deflection_m);
        }
        (q, dn)
    }
}

/// A ball massless or at speed.
#[inline]
fn ball_of(
    race: &RaceGeometry,
    speed: Option<&SpeedEffects>,
    radial_m: f64,
    axial_m: f64,
) -> BallState {
    match speed {
        None => race.ball(radial_m, axial_m),
        Some(sp) => race.ball_at_speed(radial_m, axial_m, sp),
    }
}

/// Whether an assembly needs this module: an axial load, a preload, a pair or a contact angle.
pub fn applies(s: &Assembly) -> bool {
    s.shaft.load_z_n != 0.0
        || s.shaft.preload_n != 0.0
        || s.geometry.arrangement != Arrangement::Single
        || s.geometry.contact_angle_rad != 0.0
        || s.speed_effects_rpm.is_some()
}

/// The static state of an assembly's mounting under its static load (M g + P_x, P_y, P_z),
/// with the cage at 0.
pub fn static_state(s: &Assembly) -> Result<(Mounting, StaticState), PhysicsError> {
    let m = Mounting::new(s)?;
    let st = m.solve(
        [s.shaft.force_x_n(), s.shaft.load_y_n, s.shaft.load_z_n],
        0.0,
    )?;
    Ok((m, st))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::BearingModel;
    use crate::physics::modal::static_equilibrium;
    use crate::scenario::Scenario;

    fn assembly(preset: &str, sets: &[&str]) -> Assembly {
        let o: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        Scenario::from_preset(preset, &o).expect("preset").assembly
    }

    /// The classic relation of a deep groove bearing under pure axial load (Harris eq. 7.43),
    /// F_a / (Z K_n (B D)^{3/2}) = (cos α₀/cos α − 1)^{3/2} sin α, solved here on its own by
    /// bisection on α, against the three-displacement Newton solution: both solve the same
    /// equations to round-off (Newton's residual 1e-10 of the load), so 1e-7 on the angle.
    #[test]
    fn pure_axial_load_obeys_the_classic_relation() {
        let s = assembly(
            "6205-2rs-steel",
            &["geometry.radial_clearance_m=10e-6", "shaft.gravity_m_s2=0"],
        );
        let m = Mounting::new(&s).expect("mounting");
        let r = m.race;
        let a0 = (1.0 - 10e-6 / r.centre_distance_m).acos();
        assert!((r.free_contact_angle_rad - a0).abs() < 1e-12);
        for fa in [50.0, 500.0, 3000.0] {
            let lhs = fa
                / (r.ball_count as f64
                    * r.normal_stiffness_n_per_m1_5
                    * r.centre_distance_m.powf(1.5));
            let g = |al: f64| (a0.cos() / al.cos() - 1.0).powf(1.5) * al.sin() - lhs;
            let (mut lo, mut hi) = (a0, 1.5);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if g(mid) < 0.0 { lo = mid } else { hi = mid }
            }
            let alpha = 0.5 * (lo + hi);
            let st = m.solve([0.0, 0.0, fa], 0.0).expect("solve");
            for b in &st.rows[0] {
                assert!(
                    (b.contact_angle_rad - alpha).abs() < 1e-7,
                    "F_a {fa}: {} vs {alpha}",
                    b.contact_angle_rad
                );
            }
            assert!(st.displacement_m[0].abs() < 1e-12 && st.displacement_m[1].abs() < 1e-12);
            // The angle grows with the load, from α₀.
            assert!(alpha > a0);
        }
    }

    /// Under a radial load with no axial load, the deep groove bearing's balls stay in the
    /// radial plane and the solution is the radial model's (modal::static_equilibrium): same
    /// equations (δ_n = u_r − c_r when s_a = 0), so the same displacement to the solvers'
    /// tolerances (1e-9 relative).
    #[test]
    fn pure_radial_load_is_the_radial_model() {
        for c in ["0", "8e-6"] {
            let set = format!("geometry.radial_clearance_m={c}");
            let s = assembly("6205-2rs-steel", &[&set, "shaft.load_x_n=800"]);
            let model = BearingModel::new(&s).expect("model");
            assert!(!model.law.is_axial(), "no axial load: the radial law");
            let ([x, y], _) = static_equilibrium(&model, 0.0).expect("eq");
            let (_, st) = static_state(&s).expect("axial");
            let [ax, ay, az] = st.displacement_m;
            assert!((ax - x).abs() < 1e-9 * x.abs(), "{ax} vs {x}");
            assert!(ay.abs() < 1e-12 && y.abs() < 1e-12 && az.abs() < 1e-15);
            for b in &st.rows[0] {
                assert_eq!(b.contact_angle_rad, 0.0);
            }
            // The axial module's radial law at u_a = 0 is the radial model's Hertz law.
            let m = Mounting::new(&s).expect("mounting");
            let law = m.radial_law(0.0);
            let cr: f64 = c.parse().expect("c");
            assert!((law.onset_m - cr).abs() < 1e-15);
            for u in [1e-6, 5e-6, 2e-5] {
                let (q, _) = law.load_n(cr + u);
                let hertz = model.law.load_n(u);
                assert!((q - hertz).abs() < 1e-9 * hertz, "{q} vs {hertz}");
            }
        }
    }

    /// Stribeck: without clearance the most loaded ball of a radially loaded bearing carries
    /// Z Q_max / F_r = 1 / Σ cos^{5/2} ψ_j over the loaded half (4.386 for Z = 9; Stribeck's
    /// 4.37 is the many-ball limit): the solver's distribution must give it to 1e-6.
    #[test]
    fn stribeck_ratio_without_clearance() {
        let s = assembly(
            "6205-2rs-steel",
            &["shaft.load_x_n=1000", "shaft.load_z_n=0"],
        );
        let (_, st) = static_state(&s).expect("state");
        let fr = s.shaft.force_x_n();
        let z = 9.0;
        let sum: f64 = (0..9)
            .map(|j| (TAU * j as f64 / z).cos())
            .filter(|c| *c > 0.0)
            .map(|c| c.powf(2.5))
            .sum();
        let ratio = z * st.max_ball_load_n() / fr;
        assert!((ratio - z / sum).abs() < 1e-6, "{ratio} vs {}", z / sum);
        assert!((ratio - 4.37).abs() < 0.02);
    }

    /// An axial load on a deep groove bearing with clearance raises the contact angle from α₀,
    /// loads every ball (the unloaded zone closes) and shifts the frequencies (γ uses cos α).
    #[test]
    fn axial_load_closes_the_unloaded_zone() {
        let base = ["geometry.radial_clearance_m=10e-6", "shaft.load_x_n=300"];
        let s0 = assembly("6205-2rs-steel", &base);
        let (_, st0) = static_state(&s0).expect("radial");
        let mut with = base.to_vec();
        with.push("shaft.load_z_n=1500");
        let s1 = assembly("6205-2rs-steel", &with);
        let (_, st1) = static_state(&s1).expect("combined");
        assert!(st0.loaded_balls() < 9);
        assert_eq!(st1.loaded_balls(), 9);
        assert!(st1.operating_contact_angle_rad() > 0.1);
        let m1 = BearingModel::new(&s1).expect("model");
        assert!(m1.law.is_axial());
        let g0 = BearingModel::new(&s0).expect("model").kinematics.gamma;
        assert!(m1.kinematics.gamma < g0);
    }

    /// A back-to-back pair: the preload loads every ball at rest, raises the radial and the
    /// axial stiffness and so the natural frequencies; an external axial load unloads one row.
    #[test]
    fn preload_stiffens_the_pair() {
        let k = |preload: &str| {
            let set = format!("shaft.preload_n={preload}");
            let s = assembly("7205-b-pair", &[&set]);
            let (_, st) = static_state(&s).expect("pair");
            (st.stiffness_n_per_m, st)
        };
        let (k_lo, st_lo) = k("50");
        let (k_hi, st_hi) = k("1000");
        assert!(
            k_hi[2][2] > 1.5 * k_lo[2][2],
            "{} vs {}",
            k_hi[2][2],
            k_lo[2][2]
        );
        assert!(k_hi[0][0] > 1.2 * k_lo[0][0]);
        assert_eq!(
            st_hi.loaded_balls(),
            st_hi.rows.iter().map(|r| r.len()).sum::<usize>()
        );
        assert!(st_lo.operating_contact_angle_rad() > 0.6);
        let s = assembly(
            "7205-b-pair",
            &["shaft.preload_n=200", "shaft.load_z_n=3000"],
        );
        let (_, st) = static_state(&s).expect("pair, axial");
        assert!(
            st.rows[1].iter().all(|b| b.load_n == 0.0),
            "the opposed row lifts off"
        );
        assert!(st.displacement_m[2] > 0.0);
    }

    /// The tilting stiffness of a preloaded pair without external load, where every ball carries
    /// the same Q at the same α, against the tangent of the Jones potential written out by hand
    /// (Harris & Kotzalas vol. 2 §1.3 with the geometric term): ball j of row r, its inner
    /// groove centre at (ℜ, z_r) = (d_m/2 + e cos α₀, ∓L/2 ± e sin α₀), e = (f_i − ½)D, has
    /// ∂δ_n/∂θ_y = cos ψ (cos α z_r − dir sin α ℜ) and, the line of centres turning,
    /// ∂²δ_n/∂θ_y² = cos²ψ (sin α z_r + dir cos α ℜ)²/(A + δ_n), so with Σ cos²ψ = Z/2 over
    /// each row
    ///
    /// k_θ = Σ_rows Z/2 [1.5 K_n δ_n^{1/2} (cos α z_r − dir sin α ℜ)² + Q (sin α z_r + dir cos α ℜ)²/(A + δ_n)].
    ///
    /// The central difference is good to about 1e-6 of it (a step of 1e-8 D at the pitch
    /// radius); 1e-5 is asked. Back to back the lines of contact meet the axis outside the
    /// rows, face to face between them: the same pair is stiffer in tilt back to back, by the
    /// hand formula's own ratio; and a larger preload raises it.
    #[test]
    fn the_pairs_tilting_stiffness_by_hand() {
        let hand = |arr: &str, preload: f64| {
            let sets = [
                format!("geometry.arrangement=\"{arr}\""),
                format!("shaft.preload_n={preload}"),
                "shaft.load_x_n=0".to_string(),
                "shaft.gravity_m_s2=0".to_string(),
            ];
            let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
            let a = assembly("7205-b-pair", &sets);
            let (m, st) = static_state(&a).expect("pair");
            let g = &a.geometry;
            let d = g.ball_diameter_m;
            let e = (g.inner_groove_radius_m / d - 0.5) * d;
            let rc = 0.5 * g.pitch_diameter_m + e * g.contact_angle_rad.cos();
            let big_a = g.inner_groove_radius_m + g.outer_groove_radius_m - d; // A = B D
            let l = 0.015; // the ring width, the default row spacing
            assert_eq!(g.row_spacing_m, l);
            let side = if arr == "back-to-back" { -0.5 } else { 0.5 };
            let kn = m.race.normal_stiffness_n_per_m1_5;
            let z = g.ball_count as f64;
            let mut k = 0.0;
            for (r, dir) in [(0, 1.0), (1, -1.0)] {
                let b = st.rows[r][0];
                // Every ball alike (no external load).
                assert!(
                    st.rows[r]
                        .iter()
                        .all(|o| (o.load_n - b.load_n).abs() < 1e-6 * b.load_n)
                );
                let zr = side * dir * l + dir * e * g.contact_angle_rad.sin();
                let (sa, ca) = b.contact_angle_rad.sin_cos();
                let dn = b.normal_deflection_m;
                k += 0.5
                    * z
                    * (1.5 * kn * dn.sqrt() * (ca * zr - dir * sa * rc).powi(2)
                        + b.load_n * (sa * zr + dir * ca * rc).powi(2) / (big_a + dn));
            }
            (st.tilting_stiffness_n_m_per_rad, k)
        };
        let (db, db_hand) = hand("back-to-back", 300.0);
        for i in 0..2 {
            assert!(
                (db[i][i] / db_hand - 1.0).abs() < 1e-5,
                "back to back: k_θ {:?} N·m/rad, by hand {db_hand}",
                db
            );
        }
        assert!(db[0][1].abs() < 1e-6 * db_hand, "no x–y coupling: {db:?}");
        let (df, df_hand) = hand("face-to-face", 300.0);
        assert!(
            (df[1][1] / df_hand - 1.0).abs() < 1e-5,
            "face to face {df:?}, {df_hand}"
        );
        assert!(db[1][1] > 1.5 * df[1][1], "DB {db:?} against DF {df:?}");
        assert!(
            ((db[1][1] / df[1][1]) / (db_hand / df_hand) - 1.0).abs() < 1e-5,
            "the ratio"
        );
        let (hi, _) = hand("back-to-back", 1000.0);
        assert!(
            hi[1][1] > 1.3 * db[1][1],
            "preload stiffens the tilt: {hi:?} {db:?}"
        );
        // Without load the pair puts no moment on the shaft.
        let a = assembly("7205-b-pair", &["shaft.load_x_n=0", "shaft.gravity_m_s2=0"]);
        let (_, st) = static_state(&a).expect("pair");
        assert!(
            st.moment_n_m[0].abs() < 1e-9 && st.moment_n_m[1].abs() < 1e-9,
            "{:?}",
            st.moment_n_m
        );
        // A single 7205 B under combined load: its radial reaction acts where the lines of
        // contact meet the axis, (d_m/2) tan α behind the ball plane, so the balls put
        // M_y ≈ F_r (d_m/2) tan α on the shaft about the bearing's centre (8.51 N·m against
        // 8.61 from the operating angle; 3 % allows the balls' spread of angles, 40.5–41.3°,
        // and the groove centres' offset from the ball centres).
        let a = assembly("7205-b-steel", &[]);
        let (_, st) = static_state(&a).expect("single");
        let fr = a.shaft.force_x_n();
        let want = fr * 0.5 * a.geometry.pitch_diameter_m * st.operating_contact_angle_rad().tan();
        assert!(
            (st.moment_n_m[1] / want - 1.0).abs() < 0.03 && st.moment_n_m[0].abs() < 1e-9,
            "M {:?} N·m against F_r (d_m/2) tan α = {want}",
            st.moment_n_m
        );
    }

    /// The centrifugal force by hand for one ball of the 7205 B at 12000 rpm: m_b = ρπD³/6,
    /// ω_m = ω_s (1 − γ)/2 with γ = D cos 40°/d_m, F_c = m_b (d_m/2) ω_m² (the same formula:
    /// 1e-12); the solved ball balances both equations of the module's doc (1e-8 of F_c, the
    /// ball solver's tolerance is 1e-10 of the loads); and the angles split the way Jones's
    /// model says: the outer contact angle falls below the massless one and the inner rises.
    #[test]
    fn speed_effects_by_hand_and_the_angle_split() {
        let s = assembly(
            "7205-b-steel",
            &[
                "operation.speed_effects=true",
                "operation.shaft_speed_rpm=12000",
            ],
        );
        assert_eq!(s.speed_effects_rpm, Some(12000.0));
        let m = Mounting::new(&s).expect("mounting");
        let sp = m.speed.expect("speed effects");
        let d: f64 = 0.0079375;
        let dm = 0.0385;
        let rho = s.materials.ball.props.density_kg_m3;
        let mb = rho * std::f64::consts::PI * d.powi(3) / 6.0;
        let gamma = d * 40f64.to_radians().cos() / dm;
        let wm = 12000.0 * TAU / 60.0 * (1.0 - gamma) / 2.0;
        let fc = mb * dm / 2.0 * wm * wm;
        assert!(
            (sp.centrifugal_force_n - fc).abs() < 1e-12 * fc,
            "{} vs {fc}",
            sp.centrifugal_force_n
        );
        assert!(fc > 5.0 && fc < 20.0, "about 11 N: {fc}");
        // One ball under the preset's axial load, alone on the shaft's axis.
        let massless = m.race.ball(0.0, 5e-6);
        let b = m.race.ball_at_speed(0.0, 5e-6, &sp);
        let (so, co) = b.outer_contact_angle_rad.sin_cos();
        let (si, ci) = b.contact_angle_rad.sin_cos();
        let beta = so.atan2(co + d / dm);
        let mg = sp.gyroscopic_scale_n_m * beta.sin();
        let r1 = b.outer_load_n * so - b.load_n * si - 2.0 * mg / d * co;
        let r2 = b.outer_load_n * co - b.load_n * ci + 2.0 * mg / d * so - fc;
        assert!(r1.abs() < 1e-8 * fc && r2.abs() < 1e-8 * fc, "{r1} {r2}");
        assert!(b.outer_contact_angle_rad < massless.contact_angle_rad);
        assert!(b.contact_angle_rad > massless.contact_angle_rad);
        assert!(b.outer_load_n > b.load_n);
        // At rest the ball at speed is the massless ball (1e-9 of its load and angle).
        let rest = SpeedEffects::new(&m.race, 0.0, 0.0, rho);
        let b0 = m.race.ball_at_speed(0.0, 5e-6, &rest);
        assert!((b0.load_n - massless.load_n).abs() < 1e-9 * massless.load_n);
        assert!((b0.outer_contact_angle_rad - massless.contact_angle_rad).abs() < 1e-9);
        // The bearing at speed: the loaded balls' outer angles fall below the inner ones.
        let st = m
            .solve([s.shaft.force_x_n(), 0.0, 1000.0], 0.0)
            .expect("at speed");
        for b in st.rows[0].iter().filter(|b| b.load_n > 0.0) {
            assert!(b.outer_contact_angle_rad < b.contact_angle_rad);
        }
    }

    /// The dynamics run the axial law the linearisation uses: a free vibration of the pair
    /// (the paper's way, 2 s from a 1 % offset) finds the linearised natural frequencies, with
    /// and without an unloaded zone (preload 0, 400 and 1000 N) and for the single bearing.
    /// The read-off is interpolated between 0.5 Hz bins: 0.1 % (measured: within 0.01 %). The
    /// step once took a negative onset for a closed-form Hertz law (free vibration 1187 Hz
    /// against 1713 Hz at 1000 N).
    #[test]
    fn free_vibration_finds_the_linearised_frequencies() {
        for (preset, sets) in [
            ("7205-b-pair", "shaft.preload_n=0"),
            ("7205-b-pair", "shaft.preload_n=400"),
            ("7205-b-pair", "shaft.preload_n=1000"),
            ("7205-b-steel", "shaft.load_z_n=1000"),
        ] {
            let o = vec![sets.to_string()];
            let sc = Scenario::from_preset(preset, &o).expect("preset");
            let m = crate::report::Modal::of(&sc).expect("modal");
            for (mode, free) in m.point.modes.iter().zip(m.free.modes_hz) {
                let f = free.expect("a free-vibration line");
                assert!(
                    (f / mode.frequency_hz - 1.0).abs() < 1e-3,
                    "{preset} {sets}: free {f} Hz against linearised {} Hz",
                    mode.frequency_hz
                );
            }
        }
    }

    /// The shaft with axial freedom (`operation.axial_freedom`): the static state is an
    /// equilibrium of the (x, y, z) dynamics (2000 steps at rest move it by less than 1e-6 of
    /// its deflection, the Newton residual's order), and a preloaded pair without radial load
    /// (gravity off: the axial mode decouples by symmetry) pushed 10 nm along its axis rings at
    /// the linearised f_z = √(k_zz/M)/2π within 0.1 % (RK4's period error at 50 steps a period
    /// is 1e-6; 10 nm against the preload's tens of µm of approach keeps it linear; measured
    /// 1e-7), read from the zero crossings of z − z_static over 40 periods. Under combined load
    /// the static state is an equilibrium too. Held, z stays where it is.
    #[test]
    fn the_axial_degree_of_freedom_rings_at_f_z() {
        use crate::physics::Simulation;
        use std::sync::Arc;
        for preload in ["shaft.preload_n=400", "shaft.preload_n=1000"] {
            let sets = [
                preload,
                "operation.axial_freedom=true",
                "shaft.gravity_m_s2=0",
                "shaft.load_x_n=0",
                "shaft.damping_n_s_per_m=0",
            ];
            let a = assembly("7205-b-pair", &sets);
            let m = Arc::new(BearingModel::new(&a).expect("model"));
            assert!(m.axial_freedom);
            let st = &m.axial.as_ref().expect("axial").state;
            let [xs, ys, zs] = st.displacement_m;
            let fz: f64 = (st.stiffness_n_per_m[2][2] / m.mass_kg).sqrt() / std::f64::consts::TAU;
            // At rest, the static state stays.
            let mut sim = Simulation::with_displacement(Arc::clone(&m), xs, ys);
            sim.set_axial_state([zs, 0.0]);
            for _ in 0..2000 {
                sim.step().expect("step");
            }
            let scale = zs.abs().max(1e-9);
            assert!(
                (sim.axial_state()[0] - zs).abs() < 1e-6 * scale,
                "{preload}: z moved from {zs:e} to {:e}",
                sim.axial_state()[0]
            );
            // Pushed 10 nm: the period from the upward zero crossings.
            let mut sim = Simulation::with_displacement(Arc::clone(&m), xs, ys);
            sim.set_axial_state([zs + 10e-9, 0.0]);
            let dt: f64 = m.time_step_s;
            let steps = (40.0 / (fz * dt)).ceil() as usize;
            let mut prev = 10e-9;
            let mut ups = Vec::new();
            for i in 1..=steps {
                sim.step().expect("step");
                let d = sim.axial_state()[0] - zs;
                if prev < 0.0 && d >= 0.0 {
                    ups.push((i as f64 - d / (d - prev)) * dt);
                }
                prev = d;
            }
            let n = ups.len() - 1;
            let f = n as f64 / (ups[n] - ups[0]);
            assert!(
                (f / fz - 1.0).abs() < 1e-3,
                "{preload}: free axial vibration {f} Hz, linearised {fz} Hz ({n} periods)"
            );
        }
        // Under combined load (the single 7205 B: 1 kN axial, 519.6 N radial; x and z coupled)
        // the static state is an equilibrium too, in x and in z.
        let a = assembly("7205-b-steel", &["operation.axial_freedom=true"]);
        let m = Arc::new(BearingModel::new(&a).expect("model"));
        let [xs, ys, zs] = m.axial.as_ref().expect("axial").state.displacement_m;
        let mut sim = Simulation::with_displacement(Arc::clone(&m), xs, ys);
        sim.set_axial_state([zs, 0.0]);
        for _ in 0..2000 {
            sim.step().expect("step");
        }
        let (x, z) = (sim.state()[0], sim.axial_state()[0]);
        assert!(
            (x - xs).abs() < 1e-6 * xs.abs() && (z - zs).abs() < 1e-6 * zs.abs(),
            "static ({xs:e}, {zs:e}) m, after 2000 steps at rest ({x:e}, {z:e}) m"
        );
        // Held (the default): z is the static one and does not move.
        let a = assembly("7205-b-pair", &["shaft.preload_n=400"]);
        let m = Arc::new(BearingModel::new(&a).expect("model"));
        assert!(!m.axial_freedom);
        let zs = m.axial.as_ref().expect("axial").state.displacement_m[2];
        let mut sim = Simulation::new(Arc::clone(&m));
        sim.set_axial_state([zs + 10e-9, 0.0]);
        for _ in 0..100 {
            sim.step().expect("step");
        }
        assert_eq!(sim.axial_state(), [zs + 10e-9, 0.0]);
    }

    /// `operation.axial_freedom` is refused by name where there is no axial model (a radial
    /// deep-groove bearing has no axial stiffness at its static position).
    #[test]
    fn axial_freedom_is_refused_where_it_has_no_meaning() {
        let e = Scenario::from_preset(
            "6203-polymer-hybrid",
            &["operation.axial_freedom=true".into()],
        )
        .expect_err("radial");
        assert!(e.to_string().contains("operation.axial_freedom"), "{e}");
    }

    /// A defect with axial freedom: a rectangular outer-race pit (20 µm deep, 2°) under the most
    /// loaded balls of the single 7205 B (1 kN axial, its weight plus 500 N radial, 3000 rpm).
    /// A ball over the pit unloads, the axial force dips, and z rings at BPFO (274.2 Hz at the
    /// operating contact angle) and its harmonics. Measured: 7.1e-8 m at BPFO against 2.6e-13 m
    /// at 1.37 BPFO, between the harmonics; the healthy bearing's z line at BPF (its varying
    /// compliance alone) is 2.6e-14 m. The test asks for a factor of 100 in both, far inside
    /// the five orders seen and far outside what a pit the step ignored would give (a ratio
    /// near 1). Held, z does not move at all.
    #[test]
    fn a_pit_rings_the_free_axial_position_at_bpfo() {
        use crate::analysis::spectrum::{Window, amplitude_at};
        use crate::physics::Simulation;
        use std::sync::Arc;
        let run = |sets: &[&str]| {
            let a = assembly("7205-b-steel", sets);
            let m = Arc::new(BearingModel::new(&a).expect("model"));
            let [xs, ys, zs] = m.axial.as_ref().expect("axial").state.displacement_m;
            let mut sim = Simulation::with_displacement(Arc::clone(&m), xs, ys);
            sim.set_axial_state([zs, 0.0]);
            sim.set_shaft_speed_rpm(3000.0);
            let dt = m.time_step_s;
            let settle = (0.05 / dt) as usize;
            let record = (0.4 / dt) as usize;
            let mut z = Vec::with_capacity(record / 10);
            sim.run(settle, |_| {}).expect("settle");
            let mut i = 0;
            sim.run(record, |s| {
                if i % 10 == 0 {
                    z.push(s.axial_state()[0]);
                }
                i += 1;
            })
            .expect("record");
            let bpfo = m.kinematics.frequencies(3000.0, 0.0).bpfo_hz;
            (z, 10.0 * dt, bpfo, zs)
        };
        let pit = [
            "operation.axial_freedom=true",
            "defect.0.kind=outer",
            "defect.0.angle_deg=0",
            "defect.0.depth_m=2e-5",
        ];
        let (z, dt, bpfo, _) = run(&pit);
        assert!((bpfo - 274.2).abs() < 0.1, "BPFO {bpfo} Hz");
        let at = amplitude_at(&z, dt, bpfo, Window::Hann);
        let off = amplitude_at(&z, dt, 1.37 * bpfo, Window::Hann);
        assert!(
            at > 100.0 * off,
            "z at BPFO {at:e} m, at 1.37 BPFO {off:e} m"
        );
        let (healthy, _, _, _) = run(&["operation.axial_freedom=true"]);
        let h = amplitude_at(&healthy, dt, bpfo, Window::Hann);
        assert!(
            h < 0.01 * at,
            "healthy z at BPFO {h:e} m against the pit's {at:e} m"
        );
        let (held, _, _, zs) = run(&pit[1..]);
        assert!(held.iter().all(|&v| v == zs), "held z moved");
    }
}
