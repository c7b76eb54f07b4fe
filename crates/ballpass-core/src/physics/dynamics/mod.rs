//! The 2-DOF shaft on massless balls (the seed's Eq. 11–12), integrated by fixed-step RK4.
//!
//! Sign convention: x points down (along gravity), y horizontal; ball j sits at
//! θ_j = θ_cage + 2πj/Z measured from +x, so ball 0 starts at the bottom. With
//! δ_j = x cos θ_j + y sin θ_j − c_r − β_j and Q_j = Q(δ_j) (zero when δ_j ≤ 0):
//!
//! M ẍ + c ẋ + Σ Q_j cos θ_j = M g + P_x
//! M ÿ + c ẏ + Σ Q_j sin θ_j = P_y
//!
//! so P_x and P_y are external forces on the shaft along +x and +y (the seed writes them on the
//! other side of the equation; docs/model.md §1).
//!
//! The cage angle is integrated, θ_cage += ω_cage dt, not computed as ω_cage t, so a speed change
//! during a run moves no ball. A step is the bookkeeping here ([`Simulation::prepare_step`]:
//! ramp, slip, directions, unbalance, defect clearances; [`Simulation::finish_step`]: time,
//! angles, the bound check) around the step kernel ([`super::kernel`]) at one lane — the kernel
//! a batch of eight steps through too, so the force on the shaft is written once. The ball
//! directions are handled in the cage frame: the shaft displacement is rotated into it once per
//! force evaluation, so each ball costs a dot product with its fixed direction
//! (cos φ_j, sin φ_j) and no trigonometry.

use std::f64::consts::TAU;
use std::sync::Arc;

use super::PhysicsError;
use super::defect::Angles;
use super::kernel::{BeyondElastic, LaneConsts, Masks, StageIn, rk4_lanes};
use super::law::RadialLoad;
use super::model::{BallContact, BearingModel};

mod step;
pub use step::*;

mod readout;

/// Default rate at which the shaft speed follows a new target, rad/s² (4000 rpm per second):
/// a slider move of 500 rpm takes an eighth of a second, smooth to watch, and the live spectrum
/// shows the new BPF within half a second of the change.
pub const DEFAULT_RAMP_RPM_PER_S: f64 = 4000.0;
/// The same in rad/s².
pub const DEFAULT_RAMP_RAD_S2: f64 = DEFAULT_RAMP_RPM_PER_S * TAU / 60.0;

/// Steps between exact recomputations of the cage direction from the integrated angle.
pub(crate) const RESYNC_STEPS: u32 = 4096;

/// The integrated state and the bearing's rotation.
#[derive(Debug, Clone)]
pub struct Simulation {
    model: Arc<BearingModel>,
    /// (x, y, ẋ, ẏ) in m and m/s.
    state: [f64; 4],
    /// (z, ż), m and m/s: the axial position and speed, stepped only with the model's axial
    /// freedom (else the model's held static value).
    axial: [f64; 2],
    time_s: f64,
    angles: Angles,
    shaft_speed_rad_s: f64,
    outer_speed_rad_s: f64,
    target_shaft_speed_rad_s: f64,
    ramp_rad_s2: f64,
    /// The cage direction, advanced by a cached rotation.
    cage: Phasor,
    /// The unbalance's direction (shaft angle + phase), likewise (used when m·e ≠ 0).
    unbalance: Phasor,
    /// Extra clearance per ball at t, t + dt/2, t + dt (defects only).
    beta: Vec<f64>,
    /// φ_j = 2πj/Z.
    ball_offsets: Vec<f64>,
    /// Edge-crossing times within the current step (a reused buffer).
    crossings: Vec<f64>,
    /// (δ_max + c_r)², m².
    limit_sq_m2: f64,
    /// The slip's generator and the cage speed factor 1 + ε now ([`crate::bearing::Slip`]).
    slip_rng: super::rng::SplitMix64,
    slip_factor: f64,
    /// Cage rotation left before the next slip draw, rad.
    slip_left_rad: f64,
}

impl Simulation {
    /// Starts at rest at the origin (centred shaft), the shaft not turning (set a speed with
    /// [`Self::set_shaft_speed_rpm`]), the outer race at the model's speed, cage angle 0 (a ball
    /// at the bottom).
    pub fn new(model: Arc<BearingModel>) -> Self {
        let z = model.ball_count;
        let lim = model.max_deflection_m + model.clearance_m;
        Self {
            state: [0.0; 4],
            axial: [model.held_axial_m(), 0.0],
            time_s: 0.0,
            angles: Angles::default(),
            shaft_speed_rad_s: 0.0,
            outer_speed_rad_s: model.outer_speed_rad_s,
            target_shaft_speed_rad_s: 0.0,
            ramp_rad_s2: DEFAULT_RAMP_RAD_S2,
            cage: Phasor::at(0.0),
            unbalance: Phasor::at(model.shaft.unbalance_phase_rad),
            beta: vec![0.0; 3 * z],
            ball_offsets: (0..z).map(|j| TAU * j as f64 / z as f64).collect(),
            crossings: Vec::new(),
            limit_sq_m2: lim * lim,
            slip_rng: super::rng::SplitMix64::new(model.slip.seed),
            slip_factor: 1.0,
            slip_left_rad: 0.0,
            model,
        }
    }

    /// Starts at a given displacement (m), at rest.
    pub fn with_displacement(model: Arc<BearingModel>, x_m: f64, y_m: f64) -> Self {
        let mut s = Self::new(model);
        s.state = [x_m, y_m, 0.0, 0.0];
        s
    }

    /// The extra clearances of the current step (defects only): Z values at each of t,
    /// t + dt/2, t + dt, m.
    pub(crate) fn beta(&self) -> &[f64] {
        &self.beta
    }

    /// Whether a step needs nothing but the cage and unbalance rotations and the RK4 stages:
    /// no defects, no slip, the speed at its target. The batch integrates such simulations
    /// with its bookkeeping on lane arrays too ([`super::batch`]).
    pub(crate) fn is_steady(&self) -> bool {
        !self.model.axial_freedom
            && self.model.defects.is_empty()
            && self.model.slip.fraction == 0.0
            && self.shaft_speed_rad_s == self.target_shaft_speed_rad_s
    }

    /// The variables a steady step changes.
    pub(crate) fn hot(&self) -> Hot {
        Hot {
            state: self.state,
            time_s: self.time_s,
            angles: self.angles,
            cage: self.cage,
            unbalance: self.unbalance,
        }
    }

    /// Sets what [`Self::hot`] returned, after steady steps made elsewhere.
    pub(crate) fn set_hot(&mut self, h: &Hot) {
        self.state = h.state;
        self.time_s = h.time_s;
        self.angles = h.angles;
        self.cage = h.cage;
        self.unbalance = h.unbalance;
    }

    /// Shaft, outer race, cage (without slip) and ball spin speeds now, rad/s.
    pub fn speeds_rad_s(&self) -> Angles {
        let m = &*self.model;
        let ws = self.shaft_speed_rad_s;
        let wo = self.outer_speed_rad_s;
        Angles {
            cage_rad: m.kinematics.cage_speed(ws, wo),
            shaft_rad: ws,
            outer_rad: wo,
            spin_rad: m.kinematics.ball_spin_speed(ws, wo),
        }
    }

    /// The bound of the displacement within which no ball is past the contact model's limit,
    /// squared, m² ((δ_max + c_r)²).
    pub(crate) fn limit_sq_m2(&self) -> f64 {
        self.limit_sq_m2
    }

    /// The check after every step (here, in a split step and in the batch): within the
    /// displacement bound nothing more is checked (no ball deflects more than |r| − c_r; the
    /// comparison is also false for NaN, so one test catches both kinds of divergence), beyond
    /// it the balls themselves.
    pub(crate) fn check_state(&self) -> Result<(), PhysicsError> {
        let [x, y, _, _] = self.state;
        if x * x + y * y <= self.limit_sq_m2 {
            Ok(())
        } else {
            self.check_deflections()
        }
    }

    /// The model.
    pub fn model(&self) -> &Arc<BearingModel> {
        &self.model
    }

    /// Goes on with another model of the same bearing (the same ball count): the state, time,
    /// angles and speeds are kept. For a model patched with new shaft values.
    pub fn set_model(&mut self, model: Arc<BearingModel>) {
        let z = model.ball_count;
        let lim = model.max_deflection_m + model.clearance_m;
        self.limit_sq_m2 = lim * lim;
        if z != self.ball_offsets.len() {
            self.beta = vec![0.0; 3 * z];
            self.ball_offsets = (0..z).map(|j| TAU * j as f64 / z as f64).collect();
        }
        self.outer_speed_rad_s = model.outer_speed_rad_s;
        self.cage = Phasor::at(self.angles.cage_rad);
        self.unbalance = Phasor::at(self.angles.shaft_rad + model.shaft.unbalance_phase_rad);
        if !model.axial_freedom {
            // The held axial position of the new loads.
            self.axial = [model.held_axial_m(), 0.0];
        }
        self.model = model;
    }

    /// (x, y, ẋ, ẏ), m and m/s.
    pub fn state(&self) -> [f64; 4] {
        self.state
    }

    /// Sets (x, y, ẋ, ẏ).
    pub fn set_state(&mut self, state: [f64; 4]) {
        self.state = state;
    }

    /// (z, ż): the shaft's axial position (m, from the unloaded bearing's centre) and speed
    /// (m/s). Moves only with the model's axial freedom; else the held static position.
    pub fn axial_state(&self) -> [f64; 2] {
        self.axial
    }

    /// Sets (z, ż) (used only with the model's axial freedom).
    pub fn set_axial_state(&mut self, axial: [f64; 2]) {
        self.axial = axial;
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Rotation angles now, rad.
    pub fn angles(&self) -> Angles {
        self.angles
    }

    /// Sets the cage angle (rad), e.g. to start with a given ball position.
    pub fn set_cage_angle_rad(&mut self, a: f64) {
        self.angles.cage_rad = a.rem_euclid(TAU);
        self.cage = Phasor::at(self.angles.cage_rad);
    }

    /// Current shaft speed, rpm.
    pub fn shaft_speed_rpm(&self) -> f64 {
        self.shaft_speed_rad_s * 60.0 / TAU
    }

    /// Target shaft speed, rpm.
    pub fn target_shaft_speed_rpm(&self) -> f64 {
        self.target_shaft_speed_rad_s * 60.0 / TAU
    }

    /// Sets the speed at once (the balls do not jump: only their speed changes).
    pub fn set_shaft_speed_rpm(&mut self, rpm: f64) {
        self.shaft_speed_rad_s = rpm * TAU / 60.0;
        self.target_shaft_speed_rad_s = self.shaft_speed_rad_s;
    }

    /// Sets a target speed that the shaft reaches at the ramp rate.
    pub fn set_target_shaft_speed_rpm(&mut self, rpm: f64) {
        self.target_shaft_speed_rad_s = rpm * TAU / 60.0;
    }

    /// Sets the ramp rate for target changes, rpm per second (> 0).
    pub fn set_ramp_rpm_per_s(&mut self, rpm_per_s: f64) {
        if rpm_per_s > 0.0 {
            self.ramp_rad_s2 = rpm_per_s * TAU / 60.0;
        }
    }

    /// Outer race speed, rpm.
    pub fn set_outer_speed_rpm(&mut self, rpm: f64) {
        self.outer_speed_rad_s = rpm * TAU / 60.0;
    }

    /// Cage speed now, rad/s.
    pub fn cage_speed_rad_s(&self) -> f64 {
        self.model
            .kinematics
            .cage_speed(self.shaft_speed_rad_s, self.outer_speed_rad_s)
            * self.slip_factor
    }

    /// Advances one RK4 step.
    #[inline]
    pub fn step(&mut self) -> Result<(), PhysicsError> {
        self.run(1, |_| {})
    }

    /// Advances `n` steps, calling `each` after every step.
    pub fn run<F: FnMut(&Simulation)>(
        &mut self,
        n: usize,
        mut each: F,
    ) -> Result<(), PhysicsError> {
        let model = Arc::clone(&self.model);
        if model.axial_freedom
            && let Some(a) = &model.axial
        {
            for _ in 0..n {
                if model.defects.is_empty() {
                    self.axial_step::<false>(&a.mounting)?;
                } else {
                    self.axial_step::<true>(&a.mounting)?;
                }
                each(self);
            }
            return Ok(());
        }
        let consts = LaneConsts::of(&model);
        macro_rules! go {
            ($law:expr, $def:literal) => {{
                let law = $law;
                for _ in 0..n {
                    self.step_with::<_, $def>(&law, &consts)?;
                    each(self);
                }
                Ok(())
            }};
        }
        let tab = model.law.tabulated();
        match (model.law.hertz(), model.defects.is_empty()) {
            (Some(h), true) => go!(h, false),
            (Some(h), false) => go!(h, true),
            (None, empty) => {
                let t =
                    tab.ok_or_else(|| PhysicsError::Model("contact law has no table".into()))?;
                if empty { go!(t, false) } else { go!(t, true) }
            }
        }
    }

    /// Advances `n` steps, recording x and y (m) after each into the given vectors.
    pub fn record(
        &mut self,
        n: usize,
        x: &mut Vec<f64>,
        y: &mut Vec<f64>,
    ) -> Result<(), PhysicsError> {
        x.reserve(n);
        y.reserve(n);
        self.run(n, |s| {
            x.push(s.state[0]);
            y.push(s.state[1]);
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::defect::wrap_tau;
    use crate::physics::modal::static_equilibrium;
    use crate::scenario::Scenario;

    fn default_model(overrides: &[&str]) -> Arc<BearingModel> {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        let s = Scenario::from_preset("6203-polymer-hybrid", &o).expect("preset");
        Arc::new(BearingModel::new(&s.assembly).expect("model"))
    }

    /// A simulation of `model` at the default preset's 3050 rpm.
    fn at_3050(model: Arc<BearingModel>) -> Simulation {
        let mut s = Simulation::new(model);
        s.set_shaft_speed_rpm(3050.0);
        s
    }

    /// The error of x(n dt) of ẍ = −ω² x, x(0) = 1, by `rk4_step`, against cos(ω n dt).
    fn oscillator_error(omega: f64, dt: f64, n: usize) -> f64 {
        let mut y = [1.0, 0.0];
        for _ in 0..n {
            y = rk4_step(&y, dt, |_, s| [s[1], -omega * omega * s[0]]);
        }
        (y[0] - (omega * dt * n as f64).cos()).abs()
    }

    /// Classical RK4 is fourth order: halving dt divides the global error by 2⁴ = 16. On
    /// ẍ = −ω²x its phase error grows as (ω dt)⁴ ω t / 120 and its amplitude error as
    /// (ω dt)⁵ ω t / 144, so the runs end where cos crosses zero (the phase error alone shows)
    /// with ω dt = 0.1, 0.05, 0.025, where the next term is below 1 %: ratio 16 ± 1.
    #[test]
    fn rk4_is_fourth_order_on_a_linear_oscillator() {
        let omega = std::f64::consts::TAU * 50.0;
        let h = 0.1 / omega;
        // About ten periods, ending at ω t = 20.5 π to rounding of n.
        let n = (20.5 * std::f64::consts::PI / 0.1).round() as usize;
        let e1 = oscillator_error(omega, h, n);
        let e2 = oscillator_error(omega, h / 2.0, 2 * n);
        let e3 = oscillator_error(omega, h / 4.0, 4 * n);
        for (a, b) in [(e1, e2), (e2, e3)] {
            let r = a / b;
            assert!((15.0..17.0).contains(&r), "error ratio {r} ({a:e} / {b:e})");
        }
    }

    /// The bearing model itself converges at fourth order: at zero speed from an offset, no
    /// ball crosses δ = 0 (the loaded balls stay loaded, the others stay free), so the
    /// right-hand side is smooth and Richardson's ratio (x_dt − x_dt/2)/(x_dt/2 − x_dt/4) is 16.
    /// Steps of 4e-5 to 1e-5 s (60 to 240 a period) keep it in the asymptotic range: 16 ± 2.
    #[test]
    fn bearing_step_is_fourth_order() {
        let run = |dt: f64| {
            let s = Scenario::from_preset(
                "6203-polymer-hybrid",
                &[
                    format!("solver.time_step_s={dt}"),
                    "operation.shaft_speed_rpm=0".into(),
                    "shaft.damping_n_s_per_m=0".into(),
                ],
            )
            .expect("preset");
            let m = Arc::new(BearingModel::new(&s.assembly).expect("model"));
            let ([x0, y0], _) = static_equilibrium(&m, 0.0).expect("eq");
            let mut sim = Simulation::with_displacement(m, x0 * 1.05, y0 + 0.05 * x0);
            sim.run((0.02 / dt).round() as usize, |_| {}).expect("run");
            sim.state()[0]
        };
        let (a, b, c) = (run(4e-5), run(2e-5), run(1e-5));
        let ratio = (a - b) / (b - c);
        assert!((14.0..18.0).contains(&ratio), "Richardson ratio {ratio}");
    }

    /// Started at the static equilibrium at zero speed, the shaft stays there: the contact
    /// forces balance M g to the Newton solver's 1e-11 relative tolerance, so the drift after
    /// 0.1 s is far below a nanometre (1e-6 of the 8.3 µm deflection is allowed).
    #[test]
    fn equilibrium_is_an_equilibrium() {
        let m = default_model(&["operation.shaft_speed_rpm=0"]);
        let ([x0, y0], _) = static_equilibrium(&m, 0.0).expect("eq");
        let mut sim = Simulation::with_displacement(Arc::clone(&m), x0, y0);
        sim.run(10_000, |_| {}).expect("run");
        let [x, y, _, _] = sim.state();
        assert!((x - x0).abs() < 1e-6 * x0 && y.abs() < 1e-6 * x0, "{x} {y}");
    }

    /// Undamped at zero speed the system is conservative: ½M|v|² + Σ(2/5)K δ_j^{5/2} − F·r is
    /// constant. RK4's energy error per period is O((ω dt)⁴) ≈ 3e-7 here; over 0.1 s (21
    /// periods) the drift must stay below 1e-6 of the oscillation energy.
    #[test]
    fn energy_is_conserved_without_damping() {
        let m = default_model(&["operation.shaft_speed_rpm=0", "shaft.damping_n_s_per_m=0"]);
        let ([x0, _], _) = static_equilibrium(&m, 0.0).expect("eq");
        let energy = |s: &Simulation| {
            let [x, y, vx, vy] = s.state();
            let k = m.law.radial_stiffness;
            let mut u = 0.0;
            for j in 0..m.ball_count {
                let d = x * m.ball_cos[j] + y * m.ball_sin[j];
                if d > 0.0 {
                    u += 0.4 * k * d.powf(2.5);
                }
            }
            0.5 * m.mass_kg * (vx * vx + vy * vy) + u - m.force_x_n * x - m.force_y_n * y
        };
        let mut sim = Simulation::with_displacement(Arc::clone(&m), 1.2 * x0, 0.1 * x0);
        let e0 = energy(&sim);
        let mut rest = Simulation::with_displacement(Arc::clone(&m), x0, 0.0);
        let e_min = energy(&rest);
        rest.run(1, |_| {}).expect("run");
        sim.run(10_000, |_| {}).expect("run");
        let drift = (energy(&sim) - e0).abs() / (e0 - e_min).abs();
        assert!(drift < 1e-6, "relative energy drift {drift}");
    }

    /// Changing the speed mid-run moves no ball: the cage angle advances by at most ω_c dt per
    /// step across the change (it is integrated, not recomputed as ω t).
    #[test]
    fn speed_change_moves_no_ball() {
        let m = default_model(&[]);
        let mut sim = at_3050(Arc::clone(&m));
        sim.run(1000, |_| {}).expect("run");
        let before = sim.angles().cage_rad;
        sim.set_shaft_speed_rpm(6000.0);
        sim.step().expect("step");
        let after = sim.angles().cage_rad;
        let max = sim.cage_speed_rad_s() * m.time_step_s;
        assert!((after - before - max).abs() < 1e-12, "{before} -> {after}");
        // And the ramped target approaches at the ramp rate.
        sim.set_ramp_rpm_per_s(1000.0);
        sim.set_target_shaft_speed_rpm(5000.0);
        sim.run(100, |_| {}).expect("run");
        let rpm = sim.shaft_speed_rpm();
        assert!(
            (rpm - (6000.0 - 1000.0 * 100.0 * m.time_step_s)).abs() < 1e-6,
            "{rpm}"
        );
    }

    /// The cage direction advanced by the cached rotation stays on the integrated angle: after
    /// 100 000 steps (0.4 turn per 1000 steps at 3050 rpm) the two agree to 1e-12 rad.
    #[test]
    fn cached_rotation_tracks_the_angle() {
        let m = default_model(&[]);
        let mut sim = at_3050(m);
        sim.run(100_003, |_| {}).expect("run");
        let (s, c) = sim.cage.sin_cos;
        let (s_ref, c_ref) = sim.angles().cage_rad.sin_cos();
        assert!((s - s_ref).abs() < 1e-12 && (c - c_ref).abs() < 1e-12);
    }

    /// An impossible load is reported as divergence, naming the limit, not as a panic or NaN.
    #[test]
    fn overload_diverges_with_a_message() {
        let mut model = (*default_model(&[])).clone();
        model.force_x_n = 1e6;
        let mut sim = at_3050(Arc::new(model));
        let err = sim.run(100_000, |_| {}).expect_err("must diverge");
        let msg = err.to_string();
        assert!(msg.contains("diverged") && msg.contains("limit"), "{msg}");
    }

    /// A non-finite state stops the run at once.
    #[test]
    fn nan_state_diverges() {
        let mut sim = at_3050(default_model(&[]));
        sim.set_state([f64::NAN, 0.0, 0.0, 0.0]);
        let err = sim.step().expect_err("must diverge");
        assert!(err.to_string().contains("no longer finite"), "{err}");
    }

    /// The times at which the cage has turned by each whole ball spacing 2π/Z over `n` steps
    /// at 3050 rpm (linear interpolation within the step).
    fn ball_spacing_times(model: Arc<BearingModel>, n: usize) -> Vec<f64> {
        let z = model.ball_count as f64;
        let dt = model.time_step_s;
        let mut sim = at_3050(model);
        let (mut total, mut prev) = (0.0, sim.angles().cage_rad);
        let mut times = Vec::new();
        for i in 0..n {
            sim.step().unwrap();
            let a = sim.angles().cage_rad;
            let d = wrap_tau(a - prev + TAU).min(TAU);
            let d = if d > std::f64::consts::PI { d - TAU } else { d };
            let before = total;
            total += d;
            prev = a;
            let k = (total / (TAU / z)).floor();
            if k > (before / (TAU / z)).floor() {
                let at = k * TAU / z;
                times.push((i as f64 + (at - before) / (total - before)) * dt);
            }
        }
        times
    }

    /// Random slip (signal.slip_fraction = 0.02): each ball spacing is passed at a cage speed
    /// (1 + ε) ω_c with ε uniform in ±2 %, so the intervals' relative standard deviation is
    /// 0.02/√3 = 1.155 % and their mean the kinematic one. Over 211 intervals (1 s at 3050 rpm)
    /// the standard deviation's estimate scatters by 1/√(2·211) = 4.9 %, allowed 15 %; the mean by
    /// 1.155 %/√211 = 0.08 %, allowed 0.3 %. Without slip the intervals are all equal (1e-9).
    #[test]
    fn slip_jitters_the_ball_passes_as_stated() {
        let base = default_model(&[]);
        let wc = base
            .kinematics
            .cage_speed(super::super::kinematics::rpm_to_rad_s(3050.0), 0.0);
        let t0 = TAU / base.ball_count as f64 / wc;
        let stats = |t: &[f64]| {
            let iv: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
            let n = iv.len() as f64;
            let mean = iv.iter().sum::<f64>() / n;
            let sd = (iv.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
            (iv.len(), mean, sd)
        };
        let (_, mean, sd) = stats(&ball_spacing_times(base, 100_000));
        assert!(
            (mean / t0 - 1.0).abs() < 1e-9 && sd / t0 < 1e-9,
            "{mean} {sd}"
        );
        let slipping = default_model(&["signal.slip_fraction=0.02", "signal.seed=7"]);
        let (n, mean, sd) = stats(&ball_spacing_times(slipping, 100_000));
        assert!(n > 200, "{n} intervals");
        assert!((mean / t0 - 1.0).abs() < 3e-3, "mean {mean} vs {t0}");
        let rel = sd / mean;
        assert!(
            (rel / (0.02 / 3f64.sqrt()) - 1.0).abs() < 0.15,
            "relative sd {rel}"
        );
    }
}
