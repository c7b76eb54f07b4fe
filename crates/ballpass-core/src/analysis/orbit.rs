//! Periodic orbits solved for directly, and their stability: shooting and Floquet multipliers
//! (issue #27, its first part; the continuation of a branch builds on it).
//!
//! **The map.** The excitation of a defect-free bearing repeats every ball pass, T = 1/BPF: the
//! balls' pattern turns by one ball spacing. So does that of a bearing whose still outer race
//! carries a defect. A defect or an unbalance that turns makes the excitation's period the
//! common period of its clocks: the fewest n ball passes after which the cage is at a whole ball
//! spacing (a whole turn when a ball carries the defect), and the shaft (with an unbalance or an
//! inner-race defect), the turning outer race (with its defect) and the defective ball's spin
//! have each made whole turns. Where no n up to [`MAX_EXCITATION_PASSES`] does (the rates
//! incommensurate: a bearing's cage-to-shaft ratio, (1 − γ)/2, is almost never rational) the
//! excitation is quasi-periodic, there is no periodic orbit, and the orbit is refused with the
//! ratio. A period-k orbit is a fixed point of the stroboscopic map P: s(0) ↦ s(kT) over k
//! periods of the excitation, s = (x, y, ẋ, ẏ), started with every angle at 0 (for a healthy
//! bearing the Poincaré section of `poincare`, [`super::poincare`]). A rectangular defect's
//! clearance jumps where a ball crosses its edges: the flow steps to each crossing, holding the
//! clearance of each sub-step's middle, as the step kernel does; the switching times depend on
//! time alone, so Φ needs no saltation there.
//!
//! **Shooting.** Newton on G(s) = P(s) − s: (Φ − I) Δ = −G, with Φ = ∂P/∂s the monodromy matrix,
//! integrated beside the state from the variational equations Φ̇ = A(t) Φ, Φ(0) = I, where
//! A = [[0, I], [−K_t/M, −(c/M) I]] and K_t the tangent stiffness of the contacts
//! ([`BearingModel::restoring_force_and_stiffness`]). State and Φ are stepped by one classical
//! RK4 together, with the largest step not above the model's that divides kT into whole steps.
//! The first guess is the end of a transient from the static equilibrium (or a guess given, a
//! neighbouring orbit's). Converged when the scaled Newton step is below 1e-10 (displacements
//! scaled by the static deflection, velocities by it times 2π·BPF).
//!
//! **Floquet multipliers** are the eigenvalues of Φ at the orbit: a perturbation grows by μ per k
//! ball passes, so the orbit is stable when every |μ| < 1. A multiplier leaving through +1 is a
//! fold (two orbits meet and vanish: the ends of a hysteresis band), through −1 a period doubling,
//! a complex pair a Neimark–Sacker point. For a damped linear oscillator μ = exp(λ kT) of its
//! eigenvalues λ; the largest |μ| of a stable orbit gives the largest Lyapunov exponent,
//! λ₁ = ln|μ|/(kT).
//!
//! **Amplitudes** as the sweep reports them: the amplitude of x and y at the BPF (the Fourier
//! coefficient over the orbit's ball passes, which a long Hann-windowed record converges to for a periodic
//! signal), and the peak-to-peak over the orbit.

use std::cell::RefCell;
use std::f64::consts::TAU;
use std::sync::Arc;

use nalgebra::{Matrix4, Vector4};
use serde::{Deserialize, Serialize};

use super::AnalysisError;
use crate::physics::BearingModel;
use crate::physics::defect::Angles;
use crate::physics::modal::static_equilibrium;

/// A system ṡ = f(t, s) of four states with its Jacobian ∂f/∂s.
pub trait PeriodicSystem {
    /// ds/dt at time t, s.
    fn rhs(&self, t_s: f64, s: &[f64; 4]) -> [f64; 4] {
        self.rhs_held(t_s, t_s, s)
    }
    /// ∂f/∂s at (t, s), row by row.
    fn jacobian(&self, t_s: f64, s: &[f64; 4]) -> [[f64; 4]; 4] {
        self.jacobian_held(t_s, t_s, s)
    }
    /// ds/dt at t with the parts that jump in time (a rectangular defect's clearance) taken
    /// at `held_s` instead: the flow holds them at a sub-step's middle between two jumps.
    fn rhs_held(&self, t_s: f64, held_s: f64, s: &[f64; 4]) -> [f64; 4];
    /// ∂f/∂s as [`Self::rhs_held`] sees it.
    fn jacobian_held(&self, t_s: f64, held_s: f64, s: &[f64; 4]) -> [[f64; 4]; 4];
    /// Both at once, for a system whose two share their work (the bearing's contacts).
    fn rhs_and_jacobian_held(
        &self,
        t_s: f64,
        held_s: f64,
        s: &[f64; 4],
    ) -> ([f64; 4], [[f64; 4]; 4]) {
        (
            self.rhs_held(t_s, held_s, s),
            self.jacobian_held(t_s, held_s, s),
        )
    }
    /// Pushes onto `out` the times τ ∈ (0, `h_s`) after `t_s` at which f jumps (at times the
    /// excitation sets, not the state: a ball crossing a rectangular defect's edge). The flow
    /// steps to each; the monodromy needs no saltation there, the switching times being
    /// independent of the state. None by default.
    fn jumps(&self, _t_s: f64, _h_s: f64, _out: &mut Vec<f64>) {}
}

/// The most ball passes the excitation's common period may span.
pub const MAX_EXCITATION_PASSES: usize = 256;

/// How far from a whole number of turns a clock may end a common period and still count as
/// back at its start, turns (1e-9 of a turn: below the shooting's tolerance).
const COMMON_PERIOD_TOLERANCE_TURNS: f64 = 1e-9;

/// The bearing model at a speed: the shaft on its balls, the cage turning at ω_c, with the
/// model's defects and unbalance.
pub struct BearingFlow<'a> {
    model: &'a BearingModel,
    speeds: Angles,
    /// Ball passes in one period of the whole excitation.
    passes: usize,
    /// m e ω², N.
    unbalance_n: f64,
    /// Scratch for the defects' clearances, one per ball.
    beta: RefCell<Vec<f64>>,
}

impl<'a> BearingFlow<'a> {
    /// The flow of `model` at `rpm`, or why it has no periodic orbit.
    pub fn new(model: &'a BearingModel, rpm: f64) -> Result<Self, AnalysisError> {
        if !(rpm > 0.0 && rpm.is_finite()) {
            return Err(AnalysisError::Invalid(format!(
                "operation.shaft_speed_rpm {rpm}: a periodic orbit needs a turning shaft (> 0)"
            )));
        }
        if model.axial_freedom {
            return Err(AnalysisError::Invalid(
                "operation.axial_freedom: the shooting has the radial state (x, y and their \
                 speeds) only; set operation.axial_freedom = false (the axial position held) \
                 for orbits"
                    .into(),
            ));
        }
        if model.slip.fraction != 0.0 {
            return Err(AnalysisError::Invalid(
                "the model has random slip (signal.slip_fraction): its excitation never \
                 repeats, so it has no periodic orbit"
                    .into(),
            ));
        }
        let ws = rpm * TAU / 60.0;
        let wo = model.outer_speed_rad_s;
        let speeds = Angles {
            cage_rad: model.kinematics.cage_speed(ws, wo),
            shaft_rad: ws,
            outer_rad: wo,
            spin_rad: model.kinematics.ball_spin_speed(ws, wo),
        };
        if speeds.cage_rad == 0.0 {
            return Err(AnalysisError::Invalid(
                "the cage stands still (the races turn so that it does): no ball passes to \
                 repeat"
                    .into(),
            ));
        }
        let passes = excitation_passes(model, &speeds)?;
        Ok(Self {
            model,
            speeds,
            passes,
            unbalance_n: model.shaft.unbalance_kg_m * ws * ws,
            beta: RefCell::new(vec![0.0; model.ball_count]),
        })
    }

    /// One ball pass, s.
    pub fn ball_pass_s(&self) -> f64 {
        TAU / (self.model.ball_count as f64 * self.speeds.cage_rad.abs())
    }

    /// Ball passes in one period of the excitation: 1 for a healthy bearing, or an outer-race
    /// defect on a still race; more where a defect or an unbalance turns at a rate
    /// commensurate with the ball pass.
    pub fn excitation_passes(&self) -> usize {
        self.passes
    }

    /// `period` periods of the excitation: their length, s, and the RK4 steps over it (the
    /// fewest whose step is not above the model's).
    fn period_steps(&self, period: usize) -> (f64, usize) {
        let period_s = (period * self.passes) as f64 * self.ball_pass_s();
        let steps = (period_s / self.model.time_step_s).ceil().max(1.0) as usize;
        (period_s, steps)
    }

    /// The cage's (sin, cos), the unbalance force and whether the defects' clearances are in
    /// `beta`, at t (the clearances at `held_s`).
    fn inputs(&self, t_s: f64, held_s: f64) -> (f64, [f64; 2], bool) {
        let m = self.model;
        let mut f = [m.force_x_n, m.force_y_n];
        if self.unbalance_n != 0.0 {
            let (s, c) = (self.speeds.shaft_rad * t_s + m.shaft.unbalance_phase_rad).sin_cos();
            f[0] += self.unbalance_n * c;
            f[1] += self.unbalance_n * s;
        }
        let defects = !m.defects.is_empty();
        if defects {
            let a = Angles::default().advanced(&self.speeds, held_s);
            let mut beta = self.beta.borrow_mut();
            beta.iter_mut().for_each(|b| *b = 0.0);
            for d in &m.defects {
                d.add_clearance(&a, &mut beta);
            }
        }
        (self.speeds.cage_rad * t_s, f, defects)
    }

    fn contacts(
        &self,
        t_s: f64,
        held_s: f64,
        x: f64,
        y: f64,
    ) -> ([f64; 2], [f64; 2], [[f64; 2]; 2]) {
        let (cage, f_ext, defects) = self.inputs(t_s, held_s);
        let m = self.model;
        let (f, k) = if defects {
            m.restoring_force_and_stiffness_with(x, y, cage, &self.beta.borrow())
        } else {
            m.restoring_force_and_stiffness(x, y, cage)
        };
        (f_ext, f, k)
    }
}

/// The ball passes in one period of `model`'s whole excitation at `speeds`: the fewest n
/// (≤ [`MAX_EXCITATION_PASSES`]) after which every clock the excitation reads is back where it
/// started — the cage at a whole ball spacing (a whole turn when a ball carries a defect: that
/// ball must come back), the shaft at a whole turn when an unbalance or an inner-race defect
/// turns with it, the outer race when it turns carrying a defect, the ball's spin when a ball
/// carries one. Where the rates are incommensurate the excitation is quasi-periodic and no
/// periodic orbit exists: refused, with the ratio.
fn excitation_passes(model: &BearingModel, speeds: &Angles) -> Result<usize, AnalysisError> {
    use crate::bearing::DefectKind;
    let z = model.ball_count as f64;
    let pass_s = TAU / (z * speeds.cage_rad.abs());
    let turns_per_pass = |w: f64| (w * pass_s / TAU).abs();
    let has = |k: DefectKind| model.defects.iter().any(|d| d.kind == k);
    // (what, turns of it per ball pass)
    let mut clocks: Vec<(&str, f64)> = Vec::new();
    if has(DefectKind::Ball) {
        clocks.push(("the cage carrying the defective ball", 1.0 / z));
        clocks.push(("the defective ball's spin", turns_per_pass(speeds.spin_rad)));
    }
    if model.shaft.unbalance_kg_m != 0.0 || has(DefectKind::Inner) {
        let what = if model.shaft.unbalance_kg_m != 0.0 {
            "the shaft carrying the unbalance"
        } else {
            "the shaft carrying the inner-race defect"
        };
        clocks.push((what, turns_per_pass(speeds.shaft_rad)));
    }
    if has(DefectKind::Outer) && speeds.outer_rad != 0.0 {
        clocks.push((
            "the outer race carrying its defect",
            turns_per_pass(speeds.outer_rad),
        ));
    }
    common_passes(&clocks)
}

/// The fewest n ≤ [`MAX_EXCITATION_PASSES`] for which n·r is a whole number (within
/// [`COMMON_PERIOD_TOLERANCE_TURNS`]) for every clock's turns per ball pass r; else why not.
fn common_passes(clocks: &[(&str, f64)]) -> Result<usize, AnalysisError> {
    let off = |n: usize, r: f64| {
        let t = n as f64 * r;
        (t - t.round()).abs()
    };
    let closes = |n: usize, r: f64| off(n, r) <= COMMON_PERIOD_TOLERANCE_TURNS;
    if let Some(n) =
        (1..=MAX_EXCITATION_PASSES).find(|&n| clocks.iter().all(|&(_, r)| closes(n, r)))
    {
        return Ok(n);
    }
    let tail = "The excitation is quasi-periodic, and so is the settled motion (its section in \
                `poincare` is a closed curve, not a point): there is no periodic orbit to solve \
                for. The ratio is set by the geometry (the cage turns at (1 − (D/d_m) cos α)/2 \
                of the shaft), so a continuation through a geometric key leaves a commensurate \
                bearing at its first step.";
    // A clock that never closes on its own, named with how near it comes.
    let best = |r: f64| {
        (1..=MAX_EXCITATION_PASSES)
            .map(|n| (n, off(n, r)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((1, off(1, r)))
    };
    let lone = |r: f64| (1..=MAX_EXCITATION_PASSES).find(|&n| closes(n, r));
    if let Some(&(what, r)) = clocks.iter().find(|c| lone(c.1).is_none()) {
        let (n, miss) = best(r);
        return Err(AnalysisError::Invalid(format!(
            "no common period: {what} turns {r:.12} times per ball pass, and no whole number of \
             ball passes up to {MAX_EXCITATION_PASSES} brings it back to a whole turn (the \
             closest, {n}, misses by {miss:.1e} turn; {COMMON_PERIOD_TOLERANCE_TURNS:e} is \
             allowed). {tail}"
        )));
    }
    // Each closes on its own, but not together soon enough.
    let each: Vec<String> = clocks
        .iter()
        .map(|&(what, r)| format!("{what} after {}", lone(r).unwrap_or(0)))
        .collect();
    Err(AnalysisError::Invalid(format!(
        "no common period within {MAX_EXCITATION_PASSES} ball passes: each clock closes on its \
         own ({} ball passes) but not all of them together. {tail}",
        each.join(", ")
    )))
}

impl PeriodicSystem for BearingFlow<'_> {
    fn rhs_held(&self, t_s: f64, held_s: f64, s: &[f64; 4]) -> [f64; 4] {
        self.rhs_and_jacobian_held(t_s, held_s, s).0
    }

    fn jacobian_held(&self, t_s: f64, held_s: f64, s: &[f64; 4]) -> [[f64; 4]; 4] {
        self.rhs_and_jacobian_held(t_s, held_s, s).1
    }

    fn rhs_and_jacobian_held(
        &self,
        t_s: f64,
        held_s: f64,
        s: &[f64; 4],
    ) -> ([f64; 4], [[f64; 4]; 4]) {
        let m = self.model;
        let (f_ext, f, k) = self.contacts(t_s, held_s, s[0], s[1]);
        let c = m.total_damping_n_s_per_m;
        let (im, cm) = (1.0 / m.mass_kg, c / m.mass_kg);
        (
            [
                s[2],
                s[3],
                (f_ext[0] - c * s[2] - f[0]) / m.mass_kg,
                (f_ext[1] - c * s[3] - f[1]) / m.mass_kg,
            ],
            [
                [0.0, 0.0, 1.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
                [-k[0][0] * im, -k[0][1] * im, -cm, 0.0],
                [-k[1][0] * im, -k[1][1] * im, 0.0, -cm],
            ],
        )
    }

    fn jumps(&self, t_s: f64, h_s: f64, out: &mut Vec<f64>) {
        let a = Angles::default().advanced(&self.speeds, t_s);
        for d in &self.model.defects {
            if d.profile == crate::bearing::DefectProfile::Rectangular
                && d.may_touch(&a, &self.speeds, h_s)
            {
                d.edge_crossings(&a, &self.speeds, h_s, out);
            }
        }
    }
}

/// Integrates `sys` from `s0` at t = 0 over `steps` RK4 steps of `h_s`; with `monodromy`, Φ
/// beside it. Calls `visit(i, s)` at every step's start (i = 0 … steps − 1). A step with jumps
/// of f inside ([`PeriodicSystem::jumps`]) is taken as RK4 sub-steps between them, each with
/// the jumping parts held at its middle, as the simulation's step kernel does.
pub fn flow<S: PeriodicSystem>(
    sys: &S,
    s0: [f64; 4],
    h_s: f64,
    steps: usize,
    monodromy: bool,
    mut visit: impl FnMut(usize, &[f64; 4]),
) -> ([f64; 4], Matrix4<f64>) {
    let mut s = s0;
    let mut phi = Matrix4::<f64>::identity();
    let mut cuts = Vec::new();
    for i in 0..steps {
        visit(i, &s);
        let t = i as f64 * h_s;
        cuts.clear();
        sys.jumps(t, h_s, &mut cuts);
        if cuts.is_empty() {
            rk4_with(sys, t, h_s, None, &mut s, monodromy.then_some(&mut phi));
        } else {
            cuts.sort_by(f64::total_cmp);
            cuts.push(h_s);
            let mut t0 = 0.0;
            for &t1 in &cuts {
                let h = t1 - t0;
                if h <= 1e-12 * h_s {
                    continue;
                }
                let held = t + t0 + 0.5 * h;
                rk4_with(
                    sys,
                    t + t0,
                    h,
                    Some(held),
                    &mut s,
                    monodromy.then_some(&mut phi),
                );
                t0 = t1;
            }
        }
    }
    (s, phi)
}

/// One classical RK4 step of `sys` (and of Φ, the variational equations', when given) from t
/// over h, the jumping parts at `held` when given.
fn rk4_with<S: PeriodicSystem>(
    sys: &S,
    t: f64,
    h: f64,
    held: Option<f64>,
    s: &mut [f64; 4],
    phi: Option<&mut Matrix4<f64>>,
) {
    let add = |a: &[f64; 4], b: &[f64; 4], k: f64| [0, 1, 2, 3].map(|i| a[i] + k * b[i]);
    // Each stage's f, and with Φ its Jacobian at the same point (one evaluation of both).
    let want_j = phi.is_some();
    let eval = |tt: f64, x: &[f64; 4]| {
        let hs = held.unwrap_or(tt);
        if want_j {
            let (k, j) = sys.rhs_and_jacobian_held(tt, hs, x);
            (k, Matrix4::from_fn(|r, c| j[r][c]))
        } else {
            (sys.rhs_held(tt, hs, x), Matrix4::zeros())
        }
    };
    let (k1, j1) = eval(t, s);
    let s2 = add(s, &k1, 0.5 * h);
    let (k2, j2) = eval(t + 0.5 * h, &s2);
    let s3 = add(s, &k2, 0.5 * h);
    let (k3, j3) = eval(t + 0.5 * h, &s3);
    let s4 = add(s, &k3, h);
    let (k4, j4) = eval(t + h, &s4);
    if let Some(phi) = phi {
        let p = *phi;
        let a1 = j1 * p;
        let a2 = j2 * (p + a1 * (0.5 * h));
        let a3 = j3 * (p + a2 * (0.5 * h));
        let a4 = j4 * (p + a3 * h);
        *phi = p + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0);
    }
    *s = [0, 1, 2, 3].map(|j| s[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
}

/// A fixed point of the period map of `sys` over `period_s` in `steps` steps, from `guess`:
/// (the state, Φ there, Newton iterations). `scale` holds the states' characteristic sizes.
pub fn shoot<S: PeriodicSystem>(
    sys: &S,
    guess: [f64; 4],
    period_s: f64,
    steps: usize,
    scale: [f64; 4],
) -> Result<([f64; 4], Matrix4<f64>, usize), AnalysisError> {
    let h = period_s / steps as f64;
    let mut s = guess;
    for it in 1..=MAX_NEWTON {
        let (end, phi) = flow(sys, s, h, steps, true, |_, _| {});
        let g = Vector4::from_fn(|i, _| end[i] - s[i]);
        let lhs = phi - Matrix4::identity();
        let Some(d) = lhs.lu().solve(&(-g)) else {
            return Err(AnalysisError::Invalid(
                "a Floquet multiplier is exactly 1 at the guess (Φ − I is singular): no \
                 isolated orbit to solve for there"
                    .into(),
            ));
        };
        for i in 0..4 {
            s[i] += d[i];
        }
        let size = (0..4).map(|i| (d[i] / scale[i]).abs()).fold(0.0, f64::max);
        if !size.is_finite() {
            break;
        }
        if size < 1e-10 {
            let (_, phi) = flow(sys, s, h, steps, true, |_, _| {});
            return Ok((s, phi, it));
        }
    }
    Err(AnalysisError::Invalid(format!(
        "shooting did not converge in {MAX_NEWTON} Newton steps: no periodic orbit near the \
         guess (try a longer transient or another --period)"
    )))
}

/// Newton iterations allowed.
pub const MAX_NEWTON: usize = 30;

/// The most ball passes an orbit's period may span (its period times the excitation's).
pub const MAX_ORBIT_PASSES: usize = 1024;

/// What to solve for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitConfig {
    /// Periods of the excitation in the orbit's period (1: the excitation's own; 2: a
    /// period-2 orbit …). The excitation's period is one ball pass for a healthy bearing.
    pub period: usize,
    /// The transient integrated from the static equilibrium for the first guess, s (rounded up
    /// to whole periods).
    pub transient_s: f64,
}

/// A periodic orbit of the bearing at a speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Orbit {
    /// Shaft speed, rpm.
    pub rpm: f64,
    /// Periods of the excitation in the orbit's period (k of a period-k orbit).
    pub period: usize,
    /// Ball passes in the orbit's period: `period` times those of one period of the excitation
    /// (1 for a healthy bearing; more where a turning defect or an unbalance makes the
    /// excitation's period longer, [`BearingFlow::excitation_passes`]).
    pub ball_passes: usize,
    /// The period, s.
    pub period_s: f64,
    /// The state on the section (every angle at a whole period, t = 0): x, y in m, ẋ, ẏ in m/s.
    pub state: [f64; 4],
    /// The Floquet multipliers, [re, im], by decreasing modulus.
    pub multipliers: Vec<[f64; 2]>,
    /// Whether every multiplier lies inside the unit circle.
    pub stable: bool,
    /// The amplitude of x and y at the BPF, m.
    pub amplitude_at_bpf_m: [f64; 2],
    /// Peak-to-peak of x and y over the orbit, m.
    pub peak_to_peak_m: [f64; 2],
    /// Newton iterations taken.
    pub newton_iterations: usize,
    /// RK4 steps per period.
    pub steps: usize,
}

impl Orbit {
    /// The largest multiplier's modulus.
    pub fn largest_multiplier(&self) -> f64 {
        self.multipliers.first().map_or(0.0, |m| m[0].hypot(m[1]))
    }
}

/// The period-`cfg.period` orbit of `model` at `rpm`, from `guess` (a state on the section) or
/// from a transient.
pub fn find_orbit(
    model: &Arc<BearingModel>,
    rpm: f64,
    cfg: &OrbitConfig,
    guess: Option<[f64; 4]>,
) -> Result<Orbit, AnalysisError> {
    if cfg.period == 0 || cfg.period > 64 {
        return Err(AnalysisError::Invalid(format!(
            "--period {}: from 1 to 64 periods of the excitation",
            cfg.period
        )));
    }
    let sys = BearingFlow::new(model, rpm)?;
    if cfg.period * sys.excitation_passes() > MAX_ORBIT_PASSES {
        return Err(AnalysisError::Invalid(format!(
            "--period {}: {} periods of the excitation of {} ball passes each are more than the \
             {MAX_ORBIT_PASSES} ball passes an orbit may span",
            cfg.period,
            cfg.period,
            sys.excitation_passes()
        )));
    }
    let pass_s = sys.ball_pass_s();
    let (period_s, steps) = sys.period_steps(cfg.period);
    let h = period_s / steps as f64;
    let ([xs, ys], _) = static_equilibrium(model, 0.0).map_err(AnalysisError::Physics)?;
    let start = match guess {
        Some(g) => g,
        None => {
            let periods = (cfg.transient_s.max(0.0) / period_s).ceil() as usize;
            let mut s = [xs, ys, 0.0, 0.0];
            for _ in 0..periods {
                s = flow(&sys, s, h, steps, false, |_, _| {}).0;
            }
            s
        }
    };
    let len = xs.hypot(ys).max(model.clearance_m.abs()).max(1e-9);
    let vel = len * TAU / pass_s;
    let (state, phi, newton_iterations) =
        shoot(&sys, start, period_s, steps, [len, len, vel, vel])?;
    Ok(describe(
        &sys,
        rpm,
        cfg.period,
        state,
        &phi,
        newton_iterations,
    ))
}

/// The orbit through `state` of `sys` at `rpm` with monodromy `phi`: its multipliers,
/// stability, amplitude at the BPF and peak-to-peak.
fn describe(
    sys: &BearingFlow<'_>,
    rpm: f64,
    period: usize,
    state: [f64; 4],
    phi: &Matrix4<f64>,
    newton_iterations: usize,
) -> Orbit {
    let (period_s, steps) = sys.period_steps(period);
    let h = period_s / steps as f64;
    let mut mu: Vec<[f64; 2]> = phi
        .complex_eigenvalues()
        .iter()
        .map(|z| [z.re, z.im])
        .collect();
    mu.sort_by(|a, b| b[0].hypot(b[1]).total_cmp(&a[0].hypot(a[1])));
    let stable = mu.iter().all(|m| m[0].hypot(m[1]) < 1.0);
    // The orbit sampled at every step: its BPF coefficient and extremes.
    let ball_passes = period * sys.excitation_passes();
    let bpf_rad_per_step = TAU * ball_passes as f64 / steps as f64;
    let (mut re, mut im) = ([0.0; 2], [0.0; 2]);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    flow(sys, state, h, steps, false, |i, s| {
        let a = bpf_rad_per_step * i as f64;
        for d in 0..2 {
            re[d] += s[d] * a.cos();
            im[d] += s[d] * a.sin();
            lo[d] = lo[d].min(s[d]);
            hi[d] = hi[d].max(s[d]);
        }
    });
    let amp = |d: usize| 2.0 * re[d].hypot(im[d]) / steps as f64;
    Orbit {
        rpm,
        period,
        ball_passes,
        period_s,
        state,
        multipliers: mu,
        stable,
        amplitude_at_bpf_m: [amp(0), amp(1)],
        peak_to_peak_m: [hi[0] - lo[0], hi[1] - lo[1]],
        newton_iterations,
        steps,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The common period of clocks turning p/q times per ball pass is the least common
    /// multiple of the reduced q's, for every 3 + p/q with q ≤ 16 paired with one of four
    /// fractions of denominator ≤ 15 (an lcm of at most 240, within the 256 passes); √2-like ratios never close and are refused with the clock's
    /// name; and clocks that close alone, after 63, 65 and 4 passes, but together only after
    /// 16 380, are refused as such.
    #[test]
    fn the_common_period_is_the_lcm_of_the_denominators() {
        fn gcd(a: usize, b: usize) -> usize {
            if b == 0 { a } else { gcd(b, a % b) }
        }
        for q1 in 1..=16usize {
            for p1 in 0..q1 {
                for (p2, q2) in [(1usize, 3usize), (5, 7), (3, 5), (7, 15)] {
                    // Three turns and p1/q1 a pass (a clock may turn more than once a pass).
                    let r1 = (p1 + 3 * q1) as f64 / q1 as f64;
                    let r2 = p2 as f64 / q2 as f64;
                    let d1 = q1 / gcd(p1, q1);
                    let d2 = q2 / gcd(p2, q2);
                    let want = d1 / gcd(d1, d2) * d2;
                    let got = common_passes(&[("a", r1), ("b", r2)]).expect("closes");
                    assert_eq!(got, want, "{p1}/{q1} + 3 and {p2}/{q2}");
                }
            }
        }
        let e = common_passes(&[("the cage", 0.1), ("the shaft", 2f64.sqrt() / 7.0)])
            .expect_err("irrational");
        assert!(e.to_string().contains("the shaft turns 0.20203"), "{e}");
        let e = common_passes(&[("a", 1.0 / 63.0), ("b", 1.0 / 65.0), ("c", 0.25)])
            .expect_err("too long together");
        let m = e.to_string();
        assert!(
            m.contains("a after 63") && m.contains("b after 65") && m.contains("c after 4"),
            "{m}"
        );
    }

    /// Two uncoupled damped oscillators, ẍ + 2ζω ẋ + ω² x = F cos(Ωt): a linear system whose
    /// monodromy over T is exp(AT), with the multipliers exp(λT) of its eigenvalues
    /// λ = −ζω ± iω√(1 − ζ²).
    struct Linear {
        w: [f64; 2],
        zeta: [f64; 2],
        force_w: f64,
    }

    impl PeriodicSystem for Linear {
        fn rhs_held(&self, t: f64, _: f64, s: &[f64; 4]) -> [f64; 4] {
            let f = (self.force_w * t).cos();
            [
                s[2],
                s[3],
                f - 2.0 * self.zeta[0] * self.w[0] * s[2] - self.w[0].powi(2) * s[0],
                -2.0 * self.zeta[1] * self.w[1] * s[3] - self.w[1].powi(2) * s[1],
            ]
        }
        fn jacobian_held(&self, _t: f64, _: f64, _s: &[f64; 4]) -> [[f64; 4]; 4] {
            [
                [0.0, 0.0, 1.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
                [
                    -self.w[0].powi(2),
                    0.0,
                    -2.0 * self.zeta[0] * self.w[0],
                    0.0,
                ],
                [
                    0.0,
                    -self.w[1].powi(2),
                    0.0,
                    -2.0 * self.zeta[1] * self.w[1],
                ],
            ]
        }
    }

    /// The multipliers of the linear system are exp(λT) to RK4's accuracy (400 steps a
    /// period: (ωh)⁴/120 ≈ 1e-9 relative per step, 1e-7 over the period), and the orbit is
    /// the forced response F/√((ω² − Ω²)² + (2ζωΩ)²) to the same accuracy.
    #[test]
    fn linear_oscillator_multipliers_are_exp_lambda_t() {
        let sys = Linear {
            w: [TAU * 3.0, TAU * 5.0],
            zeta: [0.05, 0.1],
            force_w: TAU * 2.0,
        };
        let period = 0.5;
        let (s, phi, _) = shoot(&sys, [0.0; 4], period, 400, [1e-3, 1e-3, 1e-2, 1e-2]).unwrap();
        let mut got: Vec<(f64, f64)> = phi
            .complex_eigenvalues()
            .iter()
            .map(|z| (z.re, z.im))
            .collect();
        got.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let mut want = Vec::new();
        for k in 0..2 {
            let (w, z) = (sys.w[k], sys.zeta[k]);
            let (re, im) = (-z * w, w * (1.0 - z * z).sqrt());
            for sgn in [1.0, -1.0] {
                let m = (re * period).exp();
                want.push((m * (sgn * im * period).cos(), m * (sgn * im * period).sin()));
            }
        }
        want.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (g.0 - w.0).abs() < 1e-7 && (g.1 - w.1).abs() < 1e-7,
                "{got:?} {want:?}"
            );
        }
        // The steady response: x(0) = X cos(−φ) with X = 1/√((ω² − Ω²)² + (2ζωΩ)²).
        let (w, z, f) = (sys.w[0], sys.zeta[0], sys.force_w);
        let x_amp = 1.0 / ((w * w - f * f).powi(2) + (2.0 * z * w * f).powi(2)).sqrt();
        let phase = (2.0 * z * w * f).atan2(w * w - f * f);
        assert!((s[0] - x_amp * phase.cos()).abs() < 1e-7 * x_amp, "{s:?}");
        assert!(s[1].abs() < 1e-15);
    }

    /// The damped Mathieu equation ẍ + c ẋ + (δ + ε cos t) x = 0: the first instability tongue
    /// starts at δ = 1/4, where the period-2π map has a multiplier −1 (a period doubling). To
    /// first order in ε, the tongue's boundaries are δ = 1/4 ± ε/2 for c = 0 (Nayfeh & Mook
    /// 1979, §5.4): inside, the largest |μ| exceeds 1, outside not; checked 10 % of the
    /// half-width in from each boundary (the second-order terms are O(ε²) = 1e-3).
    #[test]
    fn mathieu_first_tongue_matches_the_analytic_boundary() {
        struct Mathieu {
            delta: f64,
            eps: f64,
        }
        impl PeriodicSystem for Mathieu {
            fn rhs_held(&self, t: f64, _: f64, s: &[f64; 4]) -> [f64; 4] {
                let k = self.delta + self.eps * t.cos();
                [s[2], s[3], -k * s[0], -s[3] - s[1]]
            }
            fn jacobian_held(&self, t: f64, _: f64, _s: &[f64; 4]) -> [[f64; 4]; 4] {
                let k = self.delta + self.eps * t.cos();
                [
                    [0.0, 0.0, 1.0, 0.0],
                    [0.0, 0.0, 0.0, 1.0],
                    [-k, 0.0, 0.0, 0.0],
                    [0.0, -1.0, 0.0, -1.0],
                ]
            }
        }
        let eps = 0.04;
        let largest = |delta: f64| {
            let sys = Mathieu { delta, eps };
            let (_, phi) = flow(&sys, [0.0; 4], TAU / 2000.0, 2000, true, |_, _| {});
            // The x block alone (the y oscillator is a damped bystander).
            let a = nalgebra::Matrix2::new(phi[(0, 0)], phi[(0, 2)], phi[(2, 0)], phi[(2, 2)]);
            a.complex_eigenvalues()
                .iter()
                .map(|z| z.norm())
                .fold(0.0, f64::max)
        };
        let half = eps / 2.0;
        for (delta, inside) in [
            (0.25, true),
            (0.25 + 0.9 * half, true),
            (0.25 - 0.9 * half, true),
            (0.25 + 1.1 * half, false),
            (0.25 - 1.1 * half, false),
        ] {
            let m = largest(delta);
            assert_eq!(m > 1.0 + 1e-9, inside, "δ = {delta}: |μ| = {m}");
        }
    }
}

/// A bifurcation found along a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bifurcation {
    /// "fold" (a real multiplier through +1: the branch turns back), "period-doubling" (through
    /// −1) or "neimark-sacker" (a complex pair through the unit circle).
    pub kind: String,
    /// Where, in the parameter's unit (interpolated between the two points around it).
    pub value: f64,
}

/// A branch of orbits followed through a parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Branch {
    /// The parameter's key.
    pub param: String,
    /// The orbits along the branch, in the order followed.
    pub points: Vec<BranchPoint>,
    /// The bifurcations passed.
    pub bifurcations: Vec<Bifurcation>,
    /// Why the continuation stopped.
    pub stopped: String,
}

/// One orbit of a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchPoint {
    /// The parameter's value.
    pub value: f64,
    /// The orbit there.
    #[serde(flatten)]
    pub orbit: Orbit,
}

/// How a branch is followed.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuationConfig {
    /// Periods of the excitation in the orbit's period.
    pub period: usize,
    /// The range of the parameter; the branch stops when it leaves it.
    pub from: f64,
    /// The other end.
    pub to: f64,
    /// Points at most.
    pub max_points: usize,
    /// The first step, as a fraction of the range (scaled arclength), default 0.01.
    pub first_step: f64,
    /// The largest step, as a fraction of the range, default 0.02.
    pub max_step: f64,
    /// The transient before the first orbit is shot for, s.
    pub transient_s: f64,
}

/// The extended Jacobian [G_s G_p] (scaled), G and Φ at a point of a branch.
type Linearised = (nalgebra::Matrix4x5<f64>, Vector4<f64>, Matrix4<f64>);

/// The orbit's state as the period map sees it, for a model built at a parameter value.
struct Map {
    model: Arc<BearingModel>,
    rpm: f64,
    period: usize,
}

impl Map {
    /// P(s), and Φ when asked, with the steps of the period.
    fn apply(
        &self,
        s: [f64; 4],
        monodromy: bool,
    ) -> Result<([f64; 4], Matrix4<f64>), AnalysisError> {
        let sys = BearingFlow::new(&self.model, self.rpm)?;
        let (period_s, steps) = sys.period_steps(self.period);
        Ok(flow(
            &sys,
            s,
            period_s / steps as f64,
            steps,
            monodromy,
            |_, _| {},
        ))
    }
}

/// Follows the period-`cfg.period` branch through the parameter `at` builds models for (its
/// value → the model and speed there): pseudo-arclength continuation (Keller 1977) in scaled
/// variables (the state by the static deflection and it times 2π·BPF, the parameter by the
/// range), Newton on G(s, p) = P(s) − s = 0 with the arclength condition t·(u − u_pred) = 0,
/// ∂G/∂p by a forward difference of 1e-7 of the range; the step grows by 1.3 after a corrector
/// of at most three iterations and halves after a failed one, down to 1e-6 of the range. Folds
/// are located where the tangent's parameter component changes sign, period doublings where
/// det(Φ + I) does, Neimark–Sacker points where the largest modulus of a complex pair crosses 1;
/// each value interpolated linearly between the two points around it.
pub fn continue_branch(
    at: &dyn Fn(f64) -> Result<(Arc<BearingModel>, f64), AnalysisError>,
    param: &str,
    cfg: &ContinuationConfig,
    progress: &dyn Fn(usize, usize),
    cancel: &std::sync::atomic::AtomicBool,
) -> Result<Branch, AnalysisError> {
    let range = cfg.to - cfg.from;
    if !(range.is_finite() && range != 0.0) {
        return Err(AnalysisError::Invalid(format!(
            "{param}: --from and --to must differ (got {} and {})",
            cfg.from, cfg.to
        )));
    }
    // The first orbit, from a transient at the start of the range.
    let (m0, rpm0) = at(cfg.from)?;
    let first = find_orbit(
        &m0,
        rpm0,
        &OrbitConfig {
            period: cfg.period,
            transient_s: cfg.transient_s,
        },
        None,
    )?;
    continue_from(at, param, cfg, first, progress, cancel)
}

/// [`continue_branch`] from a known orbit at `cfg.from` (of period `cfg.period`).
fn continue_from(
    at: &dyn Fn(f64) -> Result<(Arc<BearingModel>, f64), AnalysisError>,
    param: &str,
    cfg: &ContinuationConfig,
    first: Orbit,
    progress: &dyn Fn(usize, usize),
    cancel: &std::sync::atomic::AtomicBool,
) -> Result<Branch, AnalysisError> {
    let range = cfg.to - cfg.from;
    let map_at = |p: f64| -> Result<Map, AnalysisError> {
        let (model, rpm) = at(p)?;
        Ok(Map {
            model,
            rpm,
            period: cfg.period,
        })
    };
    let len = first.peak_to_peak_m[0]
        .max(first.peak_to_peak_m[1])
        .max(first.state[0].hypot(first.state[1]))
        .max(1e-9);
    // Velocities by the displacement times 2π·BPF (one ball pass, whatever the period).
    let vel = len * TAU / (first.period_s / first.ball_passes as f64);
    let sc = [len, len, vel, vel];
    let scaled = |s: &[f64; 4], p: f64| {
        nalgebra::Vector5::new(
            s[0] / sc[0],
            s[1] / sc[1],
            s[2] / sc[2],
            s[3] / sc[3],
            (p - cfg.from) / range,
        )
    };
    let unscaled = |z: &nalgebra::Vector5<f64>| {
        (
            [z[0] * sc[0], z[1] * sc[1], z[2] * sc[2], z[3] * sc[3]],
            cfg.from + z[4] * range,
        )
    };
    // The extended Jacobian [G_s G_p] in scaled variables at z, and G there.
    let jacobian = |z: &nalgebra::Vector5<f64>| -> Result<Linearised, AnalysisError> {
        let (s, p) = unscaled(z);
        let map = map_at(p)?;
        let (end, phi) = map.apply(s, true)?;
        let g = Vector4::from_fn(|i, _| (end[i] - s[i]) / sc[i]);
        let dp = 1e-7 * range;
        let (end2, _) = map_at(p + dp)?.apply(s, false)?;
        let mut j = nalgebra::Matrix4x5::zeros();
        for r in 0..4 {
            for c in 0..4 {
                j[(r, c)] = (phi[(r, c)] - if r == c { 1.0 } else { 0.0 }) * sc[c] / sc[r];
            }
            j[(r, 4)] = (end2[r] - end[r]) / sc[r] / (dp / range);
        }
        Ok((j, g, phi))
    };
    // The unit tangent: the null vector of J, oriented along `prev`.
    let tangent = |j: &nalgebra::Matrix4x5<f64>, prev: &nalgebra::Vector5<f64>| {
        let mut a = nalgebra::Matrix5::zeros();
        for r in 0..4 {
            for c in 0..5 {
                a[(r, c)] = j[(r, c)];
            }
        }
        for c in 0..5 {
            a[(4, c)] = prev[c];
        }
        let rhs = nalgebra::Vector5::new(0.0, 0.0, 0.0, 0.0, 1.0);
        a.lu().solve(&rhs).map(|t| {
            let t = t.normalize();
            if t.dot(prev) < 0.0 { -t } else { t }
        })
    };
    let mut z = scaled(&first.state, cfg.from);
    let (j, _, _) = jacobian(&z)?;
    let mut t = tangent(&j, &nalgebra::Vector5::new(0.0, 0.0, 0.0, 0.0, 1.0)).ok_or_else(|| {
        AnalysisError::Invalid("no tangent at the first orbit (a fold there)".into())
    })?;
    let mut points = vec![BranchPoint {
        value: cfg.from,
        orbit: first,
    }];
    let mut tangents_p = vec![t[4]];
    let mut h = cfg.first_step;
    let stopped;
    loop {
        if cancel.load(std::sync::atomic::Ordering::Relaxed) {
            return Err(AnalysisError::Cancelled);
        }
        progress(points.len(), cfg.max_points);
        if points.len() >= cfg.max_points {
            stopped = format!("the budget of {} points", cfg.max_points);
            break;
        }
        // Predictor, then Newton on the extended system.
        let pred = z + t * h;
        let mut u = pred;
        let mut ok = None;
        for it in 1..=8 {
            let (j, g, _) = match jacobian(&u) {
                Ok(v) => v,
                Err(_) => break,
            };
            let mut a = nalgebra::Matrix5::zeros();
            let mut r = nalgebra::Vector5::zeros();
            for row in 0..4 {
                for c in 0..5 {
                    a[(row, c)] = j[(row, c)];
                }
                r[row] = -g[row];
            }
            for c in 0..5 {
                a[(4, c)] = t[c];
            }
            r[4] = -t.dot(&(u - pred));
            let Some(d) = a.lu().solve(&r) else { break };
            u += d;
            if !d.amax().is_finite() {
                break;
            }
            if d.amax() < 1e-10 {
                ok = Some(it);
                break;
            }
        }
        let Some(iterations) = ok else {
            h /= 2.0;
            if h < 1e-6 {
                stopped =
                    "the step fell below 1e-6 of the range (the corrector no longer converges)"
                        .into();
                break;
            }
            continue;
        };
        let (s, p) = unscaled(&u);
        if (p - cfg.from) / range > 1.0 + 1e-12 || (p - cfg.from) / range < -1e-12 {
            stopped = "the end of the range".into();
            break;
        }
        // The Jacobian at the new point gives its tangent and, in Φ, its multipliers.
        let (j, _, phi) = jacobian(&u)?;
        let Some(t_new) = tangent(&j, &t) else {
            stopped = "no tangent (a branch point)".into();
            break;
        };
        let map = map_at(p)?;
        let o = describe(
            &BearingFlow::new(&map.model, map.rpm)?,
            map.rpm,
            cfg.period,
            s,
            &phi,
            iterations,
        );
        points.push(BranchPoint { value: p, orbit: o });
        tangents_p.push(t_new[4]);
        z = u;
        t = t_new;
        if iterations <= 3 {
            h = (h * 1.3).min(cfg.max_step);
        }
    }
    let bifurcations = locate(&points, &tangents_p);
    Ok(Branch {
        param: param.to_string(),
        points,
        bifurcations,
        stopped,
    })
}

/// A branch born at a period doubling of another: where it starts and the branch itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SwitchedBranch {
    /// The period doubling's value on the parent branch.
    pub at: f64,
    /// The parent branch's period (periods of the excitation); this branch's is twice it.
    pub parent_period: usize,
    /// The branch of period 2k, followed from next to the period doubling away from it.
    #[serde(flatten)]
    pub branch: Branch,
}

/// A switch at a period doubling: the branch, or the doubling's value and why none was found.
pub type Switched = Result<SwitchedBranch, (f64, String)>;

/// [`continue_branch`], then, with `switch`, [`switch_at_period_doubling`] at each period
/// doubling found: what `ballpass continuation [--switch]`, Python's `continuation` and the
/// app's branch run.
pub fn continue_and_switch(
    at: &dyn Fn(f64) -> Result<(Arc<BearingModel>, f64), AnalysisError>,
    param: &str,
    cfg: &ContinuationConfig,
    switch: bool,
    progress: &dyn Fn(usize, usize),
    cancel: &std::sync::atomic::AtomicBool,
) -> Result<(Branch, Vec<Switched>), AnalysisError> {
    let branch = continue_branch(at, param, cfg, progress, cancel)?;
    let mut switched = Vec::new();
    if switch {
        for f in branch
            .bifurcations
            .iter()
            .filter(|f| f.kind == "period-doubling")
        {
            if cancel.load(std::sync::atomic::Ordering::Relaxed) {
                return Err(AnalysisError::Cancelled);
            }
            switched.push(
                switch_at_period_doubling(at, &branch, f.value, cfg, progress, cancel)
                    .map_err(|e| (f.value, e.to_string())),
            );
        }
    }
    Ok((branch, switched))
}

/// A branch of periodic orbits and those switched onto at its period doublings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContinuedBranches {
    /// The branch.
    pub branch: Branch,
    /// The period-2k branches born at its period doublings.
    pub switched: Vec<SwitchedBranch>,
}

/// Switches onto the period-2k branch born at the period doubling at `pd` of `parent` (a
/// period-k branch of [`continue_branch`] with `cfg`) and follows it to the end of the range on
/// the side where the period-k orbit has lost its stability. At the parent's first point past
/// the doubling (|μ| > 1 through −1) the guess is the period-k orbit pushed along the
/// eigenvector of Φ for that multiplier (inverse iteration), by 2, 10 and 30 % of the orbit's
/// size, either way; the guess is shot for as a period-2k orbit and kept when it is not the
/// period-k orbit again (P^k(s) ≠ s). Failing that, 4 × 2k periods of the flow from the pushed
/// state (an unstable orbit's neighbourhood leaves it for the new one) and a shot from there.
/// Refused, with a message, where no period-2k orbit is found (a subcritical doubling, whose
/// new branch lies on the other, stable side and is unstable).
pub fn switch_at_period_doubling(
    at: &dyn Fn(f64) -> Result<(Arc<BearingModel>, f64), AnalysisError>,
    parent: &Branch,
    pd: f64,
    cfg: &ContinuationConfig,
    progress: &dyn Fn(usize, usize),
    cancel: &std::sync::atomic::AtomicBool,
) -> Result<SwitchedBranch, AnalysisError> {
    let k = cfg.period;
    // The parent's point past the doubling: next to `pd`, its most negative real multiplier
    // below −1.
    let past = |o: &Orbit| {
        o.multipliers
            .iter()
            .any(|m| m[1].abs() < 1e-9 && m[0] < -1.0)
    };
    let start = parent
        .points
        .iter()
        .filter(|p| past(&p.orbit))
        .min_by(|a, b| (a.value - pd).abs().total_cmp(&(b.value - pd).abs()))
        .ok_or_else(|| {
            AnalysisError::Invalid(format!(
                "{}: no orbit of the branch has a multiplier below −1 near {pd}: no period \
                 doubling to switch at",
                parent.param
            ))
        })?;
    let p0 = start.value;
    let (model, rpm) = at(p0)?;
    let sys = BearingFlow::new(&model, rpm)?;
    let (period_s, steps) = sys.period_steps(k);
    let h = period_s / steps as f64;
    let s1 = start.orbit.state;
    let (_, phi) = flow(&sys, s1, h, steps, true, |_, _| {});
    let mu = start
        .orbit
        .multipliers
        .iter()
        .filter(|m| m[1].abs() < 1e-9 && m[0] < -1.0)
        .map(|m| m[0])
        .fold(0.0, f64::min);
    // Inverse iteration for the eigenvector of μ (shifted a little off it).
    let shifted = phi - Matrix4::identity() * (mu * (1.0 + 1e-7));
    let lu = shifted.lu();
    let mut v = Vector4::new(1.0, 0.7, 0.3, 0.1);
    for _ in 0..8 {
        let Some(w) = lu.solve(&v) else { break };
        v = w / w.norm();
    }
    let len = start.orbit.peak_to_peak_m[0]
        .max(start.orbit.peak_to_peak_m[1])
        .max(s1[0].hypot(s1[1]))
        .max(1e-9);
    let vel = len * TAU / sys.ball_pass_s();
    let sc = [len, len, vel, vel];
    // v in scaled units, so that a push moves the position by the stated fraction of len.
    let vs = Vector4::from_fn(|i, _| v[i] / sc[i]);
    let vs = vs / vs.amax().max(1e-300);
    let pushed = |f: f64| -> [f64; 4] { std::array::from_fn(|i| s1[i] + f * vs[i] * sc[i]) };
    let distinct = |s2: &[f64; 4]| {
        let (end, _) = flow(&sys, *s2, h, steps, false, |_, _| {});
        (0..4)
            .map(|i| ((end[i] - s2[i]) / sc[i]).abs())
            .fold(0.0, f64::max)
            > 1e-4
    };
    let cfg2 = OrbitConfig {
        period: 2 * k,
        transient_s: 0.0,
    };
    let mut found = None;
    'search: for f in [0.02, 0.1, 0.3] {
        for sign in [1.0, -1.0] {
            if let Ok(o) = find_orbit(&model, rpm, &cfg2, Some(pushed(sign * f)))
                && distinct(&o.state)
            {
                found = Some(o);
                break 'search;
            }
        }
    }
    if found.is_none() {
        let (period2_s, steps2) = sys.period_steps(2 * k);
        let mut s = pushed(0.1);
        for _ in 0..4 {
            s = flow(&sys, s, period2_s / steps2 as f64, steps2, false, |_, _| {}).0;
        }
        if let Ok(o) = find_orbit(&model, rpm, &cfg2, Some(s))
            && distinct(&o.state)
        {
            found = Some(o);
        }
    }
    let first = found.ok_or_else(|| {
        AnalysisError::Invalid(format!(
            "{}: no period-{} orbit next to the period doubling at {pd} (a subcritical \
             doubling, whose new orbits are unstable and lie on the other side?)",
            parent.param,
            2 * k
        ))
    })?;
    // Away from the doubling, to the end of the range on that side.
    let to = if (p0 - pd) * (cfg.to - cfg.from) >= 0.0 {
        cfg.to
    } else {
        cfg.from
    };
    let cfg_new = ContinuationConfig {
        period: 2 * k,
        from: p0,
        to,
        ..cfg.clone()
    };
    let branch = continue_from(at, &parent.param, &cfg_new, first, progress, cancel)?;
    Ok(SwitchedBranch {
        at: pd,
        parent_period: k,
        branch,
    })
}

/// The bifurcations between successive points: sign changes of the tangent's parameter
/// component (folds), of det(Φ + I) = Π(μ + 1) (period doublings), of the largest complex
/// pair's |μ| − 1 (Neimark–Sacker).
fn locate(points: &[BranchPoint], tangents_p: &[f64]) -> Vec<Bifurcation> {
    let det_plus = |o: &Orbit| {
        // Π(μ + 1) over the multipliers: real, conjugate pairs giving |μ + 1|².
        let mut re = 1.0;
        let mut im = 0.0;
        for m in &o.multipliers {
            let (a, b) = (m[0] + 1.0, m[1]);
            (re, im) = (re * a - im * b, re * b + im * a);
        }
        let _ = im;
        re
    };
    let complex_excess = |o: &Orbit| {
        o.multipliers
            .iter()
            .filter(|m| m[1].abs() > 1e-9)
            .map(|m| m[0].hypot(m[1]) - 1.0)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let mut out = Vec::new();
    let lerp = |a: f64, b: f64, va: f64, vb: f64| va + (vb - va) * a / (a - b);
    for i in 1..points.len() {
        let (p0, p1) = (&points[i - 1], &points[i]);
        let (t0, t1) = (tangents_p[i - 1], tangents_p[i]);
        if t0 * t1 < 0.0 {
            out.push(Bifurcation {
                kind: "fold".into(),
                value: lerp(t0, t1, p0.value, p1.value),
            });
        }
        let (d0, d1) = (det_plus(&p0.orbit), det_plus(&p1.orbit));
        if d0 * d1 < 0.0 {
            out.push(Bifurcation {
                kind: "period-doubling".into(),
                value: lerp(d0, d1, p0.value, p1.value),
            });
        }
        let (c0, c1) = (complex_excess(&p0.orbit), complex_excess(&p1.orbit));
        if c0.is_finite() && c1.is_finite() && c0 * c1 < 0.0 {
            out.push(Bifurcation {
                kind: "neimark-sacker".into(),
                value: lerp(c0, c1, p0.value, p1.value),
            });
        }
    }
    out
}
