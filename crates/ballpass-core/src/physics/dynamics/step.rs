//! One RK4 step of a [`Simulation`]: its plan (stage angles, unbalance, the defects' state),
//! the step kernel at one lane, the bound checks after it, and the split step that the
//! batch and the run-ups share.

use super::*;

/// What a steady step changes ([`Simulation::hot`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Hot {
    pub state: [f64; 4],
    pub time_s: f64,
    pub angles: Angles,
    pub cage: Phasor,
    pub unbalance: Phasor,
}

/// The outcome of [`Simulation::prepare_step`].
pub(crate) enum Prepared {
    /// An ordinary step: its inputs.
    Plan(StepPlan),
    /// A step in which a ball crosses a rectangular defect's edge, at these speeds (rad/s):
    /// integrate it with [`Simulation::split_step`].
    Split(Angles),
}

/// One step's time-dependent inputs, prepared per trajectory.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepPlan {
    /// (sin, cos) of the cage angle at t, t + dt/2, t + dt.
    pub cage: [(f64, f64); 3],
    /// The unbalance force (F_x, F_y) at the same times, N.
    pub unbalance_n: [[f64; 2]; 3],
    /// Whether the defect clearances in `Simulation::beta` apply to this step.
    pub defects: bool,
    /// The speeds during the step, rad/s.
    speeds: Angles,
}

/// sin and cos of an angle moving at a speed, advanced each step by a cached rotation of
/// ω dt/2 (two complex multiplies instead of two sin/cos) while the speed stays the same,
/// renormalised each step and re-synchronised with the integrated angle every RESYNC_STEPS
/// steps, so the two never differ by more than about 1e-13 rad.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Phasor {
    /// (sin, cos) at the start of the next step.
    pub sin_cos: (f64, f64),
    /// The speed for which `half` holds, rad/s (NaN: none yet).
    pub speed_rad_s: f64,
    /// (sin, cos) of ω dt/2.
    pub half: (f64, f64),
    /// Steps since the direction was last computed from the angle.
    pub since_resync: u32,
}

impl Phasor {
    /// At angle `a` (rad), no rotation cached.
    pub fn at(a: f64) -> Self {
        Self {
            sin_cos: a.sin_cos(),
            speed_rad_s: f64::NAN,
            half: (0.0, 1.0),
            since_resync: 0,
        }
    }

    /// (sin, cos) at t, t + dt/2 and t + dt of an angle that is `a0` (rad) at t and moves at
    /// `w` (rad/s); the end becomes the next step's start.
    #[inline(always)]
    pub fn advance(&mut self, a0: f64, w: f64, dt: f64) -> [(f64, f64); 3] {
        let (s0, c0) = self.sin_cos;
        let (s1, c1, s2, c2) = if w == self.speed_rad_s && self.since_resync < RESYNC_STEPS {
            self.since_resync += 1;
            let (sh, ch) = self.half;
            let (s1, c1) = (s0 * ch + c0 * sh, c0 * ch - s0 * sh);
            let (s2, c2) = (s1 * ch + c1 * sh, c1 * ch - s1 * sh);
            let n = 1.5 - 0.5 * (s2 * s2 + c2 * c2);
            (s1, c1, s2 * n, c2 * n)
        } else {
            let half = 0.5 * dt;
            self.speed_rad_s = w;
            self.half = (w * half).sin_cos();
            self.since_resync = 0;
            let (s1, c1) = (a0 + w * half).sin_cos();
            let (s2, c2) = (a0 + w * dt).sin_cos();
            (s1, c1, s2, c2)
        };
        self.sin_cos = (s2, c2);
        [(s0, c0), (s1, c1), (s2, c2)]
    }
}

/// One classical fourth-order Runge–Kutta step of ẏ = f(y) from `y0` over `dt`. `f` receives the
/// stage (0 at t, 1 and 2 at t + dt/2, 3 at t + dt) so that time-dependent terms (the cage
/// angle) are evaluated where RK4 needs them. For the small systems beside the bearing (the
/// sensor chain's housing); the bearing's own step is the same scheme on lane arrays, the step
/// kernel's. The tests check the order of both: this one on a linear oscillator, the kernel on
/// the bearing itself (Richardson).
#[inline(always)]
pub fn rk4_step<const N: usize, F: FnMut(usize, &[f64; N]) -> [f64; N]>(
    y0: &[f64; N],
    dt: f64,
    mut f: F,
) -> [f64; N] {
    let half = 0.5 * dt;
    let axpy = |h: f64, k: &[f64; N]| -> [f64; N] { std::array::from_fn(|i| y0[i] + h * k[i]) };
    let k1 = f(0, y0);
    let k2 = f(1, &axpy(half, &k1));
    let k3 = f(2, &axpy(half, &k2));
    let k4 = f(3, &axpy(dt, &k3));
    let sixth = dt / 6.0;
    std::array::from_fn(|i| y0[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]))
}

/// Σ Q_j (cos φ_j, sin φ_j) in the cage frame for a cage-frame displacement (xr, yr), by the
/// law `law`, with the extra clearances `beta` (one per ball) when `with_defects`: the step
/// kernel's forces of a lane past its law's elastic limit.
pub(crate) fn ball_forces_of<L: RadialLoad>(
    m: &BearingModel,
    law: &L,
    xr: f64,
    yr: f64,
    beta: &[f64],
    with_defects: bool,
) -> (f64, f64) {
    let cr = m.clearance_m;
    let mut fx = 0.0;
    let mut fy = 0.0;
    for (j, (&cj, &sj)) in m.ball_cos.iter().zip(&m.ball_sin).enumerate() {
        let mut d = xr * cj + yr * sj - cr;
        if with_defects {
            d -= beta[j];
        }
        let q = law.load_n(d);
        fx += q * cj;
        fy += q * sj;
    }
    (fx, fy)
}

/// A lone simulation past its law's elastic limit: its law and the extra clearances of the
/// three stage times.
pub(super) struct LawBeyond<'a, L> {
    m: &'a BearingModel,
    law: &'a L,
    betas: [&'a [f64]; 3],
}

impl<L: RadialLoad> BeyondElastic for LawBeyond<'_, L> {
    #[inline(always)]
    fn forces(&self, _: usize, xr: f64, yr: f64, stage: usize, with_defects: bool) -> (f64, f64) {
        ball_forces_of(self.m, self.law, xr, yr, self.betas[stage], with_defects)
    }
}

impl Simulation {
    /// One step: the bookkeeping of [`Self::prepare_step`], the step kernel at one lane
    /// ([`crate::physics::kernel`]), then [`Self::finish_step`].
    #[inline(always)]
    pub(super) fn step_with<L: RadialLoad, const DEFECTS: bool>(
        &mut self,
        law: &L,
        consts: &LaneConsts<1>,
    ) -> Result<(), PhysicsError> {
        let plan = match self.prepare_step::<DEFECTS>() {
            Prepared::Plan(p) => p,
            Prepared::Split(speeds) => return self.split_step(law, speeds),
        };
        let stages: [StageIn<1>; 3] = std::array::from_fn(|k| StageIn {
            sin: [plan.cage[k].0],
            cos: [plan.cage[k].1],
            ux: [plan.unbalance_n[k][0]],
            uy: [plan.unbalance_n[k][1]],
        });
        self.state = self.kernel_step(
            law,
            consts,
            self.model.time_step_s,
            &stages,
            None,
            plan.defects,
        );
        self.finish_step(&plan)
    }

    /// A step of the shaft with axial freedom ([`super::super::kernel::rk4_axial`]): the same
    /// bookkeeping, the (x, y, z) state, the defects' extra clearances as the held step takes
    /// them, and a step across a rectangular defect's edge split there as [`Self::split_step`]
    /// splits it.
    pub(super) fn axial_step<const DEFECTS: bool>(
        &mut self,
        mounting: &crate::physics::axial::Mounting,
    ) -> Result<(), PhysicsError> {
        let plan = match self.prepare_step::<DEFECTS>() {
            Prepared::Plan(p) => p,
            Prepared::Split(speeds) => {
                return self.split_by(speeds, |sim, h, stages, beta| {
                    sim.axial_substep(mounting, h, stages, Some([beta; 3]));
                });
            }
        };
        let stages: [StageIn<1>; 3] = std::array::from_fn(|k| StageIn {
            sin: [plan.cage[k].0],
            cos: [plan.cage[k].1],
            ux: [plan.unbalance_n[k][0]],
            uy: [plan.unbalance_n[k][1]],
        });
        let z = self.model.ball_count;
        let beta = std::mem::take(&mut self.beta);
        let betas = plan
            .defects
            .then(|| [&beta[..z], &beta[z..2 * z], &beta[2 * z..3 * z]]);
        self.axial_substep(mounting, self.model.time_step_s, &stages, betas);
        self.beta = beta;
        if !(self.axial[0].is_finite() && self.axial[1].is_finite()) {
            return Err(self.divergence());
        }
        self.finish_step(&plan)
    }

    /// One RK4 step of the (x, y, z) state over `dt`.
    fn axial_substep(
        &mut self,
        mounting: &crate::physics::axial::Mounting,
        dt: f64,
        stages: &[StageIn<1>; 3],
        betas: Option<[&[f64]; 3]>,
    ) {
        let [x, y, vx, vy] = self.state;
        let [z, vz] = self.axial;
        let out = crate::physics::kernel::rk4_axial(
            &self.model,
            mounting,
            dt,
            &[x, y, vx, vy, z, vz],
            stages,
            betas,
        );
        self.state = [out[0], out[1], out[2], out[3]];
        self.axial = [out[4], out[5]];
    }

    /// The step kernel at one lane from the current state over `dt`: the extra clearances of
    /// the three stage times from `self.beta`, or `constant_beta` for all three (a split step's
    /// sub-step), applied when `defects`.
    #[inline(always)]
    pub(super) fn kernel_step<L: RadialLoad>(
        &self,
        law: &L,
        consts: &LaneConsts<1>,
        dt: f64,
        stages: &[StageIn<1>; 3],
        constant_beta: Option<&[f64]>,
        defects: bool,
    ) -> [f64; 4] {
        let m = &*self.model;
        let z = m.ball_count;
        let betas: [&[f64]; 3] = match constant_beta {
            Some(b) => [b, b, b],
            None => [
                &self.beta[..z],
                &self.beta[z..2 * z],
                &self.beta[2 * z..3 * z],
            ],
        };
        let lanes = betas.map(|b| b.as_chunks::<1>().0);
        let y0 = self.state.map(|v| [v]);
        let masks = Masks {
            active: [true],
            defects: [defects],
        };
        let beyond = LawBeyond { m, law, betas };
        macro_rules! kernel {
            ($defects:literal) => {
                rk4_lanes::<1, 1, $defects, false>(
                    consts,
                    &m.ball_cos,
                    &m.ball_sin,
                    dt,
                    &y0,
                    stages,
                    lanes,
                    &masks,
                    &beyond,
                )
            };
        }
        let y1 = if defects {
            kernel!(true)
        } else {
            kernel!(false)
        };
        y1.map(|v| v[0])
    }

    /// The first half of a step, everything but the RK4 stages: the speed ramp, the slip, the
    /// cage direction and the unbalance force at the three RK4 times, and (with defects) the
    /// extra clearances in `self.beta`. A step in which a ball crosses a rectangular defect's
    /// edge is returned as [`Prepared::Split`]: the caller integrates it with
    /// [`Self::split_step`]. Shared by the scalar step and the batched one
    /// ([`crate::physics::batch`]), so the two integrate the same model.
    #[inline(always)]
    pub(crate) fn prepare_step<const DEFECTS: bool>(&mut self) -> Prepared {
        let m = &*self.model;
        let dt = m.time_step_s;
        // Speed ramp: piecewise constant within a step.
        if self.shaft_speed_rad_s != self.target_shaft_speed_rad_s {
            let dw = self.target_shaft_speed_rad_s - self.shaft_speed_rad_s;
            let max = self.ramp_rad_s2 * dt;
            self.shaft_speed_rad_s += dw.clamp(-max, max);
        }
        let mut wc = m
            .kinematics
            .cage_speed(self.shaft_speed_rad_s, self.outer_speed_rad_s);
        if m.slip.fraction > 0.0 {
            // Random slip: a new cage speed factor at every ball spacing of cage rotation.
            if self.slip_left_rad <= 0.0 {
                self.slip_factor = 1.0 + m.slip.fraction * self.slip_rng.symmetric();
                self.slip_left_rad += TAU / m.ball_count as f64;
            }
            wc *= self.slip_factor;
            self.slip_left_rad -= (wc * dt).abs();
        }
        let half = 0.5 * dt;
        let a0 = self.angles.cage_rad;
        // Cage direction at t, t + dt/2, t + dt (a cached rotation at constant speed).
        let cage = self.cage.advance(a0, wc, dt);
        let ws = self.shaft_speed_rad_s;
        let wo = self.outer_speed_rad_s;
        let wb = m.kinematics.ball_spin_speed(ws, wo);
        // The unbalance force m e ω² along the unbalance's direction at the three times.
        let me = m.shaft.unbalance_kg_m;
        let unbalance_n = if me != 0.0 {
            let f = me * ws * ws;
            let a = self.angles.shaft_rad + m.shaft.unbalance_phase_rad;
            self.unbalance
                .advance(a, ws, dt)
                .map(|(s, c)| [f * c, f * s])
        } else {
            [[0.0; 2]; 3]
        };
        let speeds = Angles {
            cage_rad: wc,
            shaft_rad: ws,
            outer_rad: wo,
            spin_rad: wb,
        };
        // With defects: only when a ball can be inside one during this step are the extra
        // clearances computed (at the three RK4 times) and used; otherwise the healthy
        // equations apply unchanged.
        let active = DEFECTS
            && m.defects
                .iter()
                .any(|d| d.may_touch(&self.angles, &speeds, dt));
        if active && m.has_rectangular_defects() {
            // A ball crossing a rectangular defect's edge within the step makes the clearance
            // jump there: step to each jump instead of letting the RK4 stages straddle it.
            self.crossings.clear();
            for d in &m.defects {
                if d.profile == crate::bearing::DefectProfile::Rectangular {
                    d.edge_crossings(&self.angles, &speeds, dt, &mut self.crossings);
                }
            }
            if !self.crossings.is_empty() {
                return Prepared::Split(speeds);
            }
        }
        if active {
            let z = m.ball_count;
            self.beta.iter_mut().for_each(|b| *b = 0.0);
            for (k, tau) in [0.0, half, dt].into_iter().enumerate() {
                let a = self.angles.advanced(&speeds, tau);
                let slot = &mut self.beta[k * z..(k + 1) * z];
                for d in &m.defects {
                    d.add_clearance(&a, slot);
                }
            }
        }
        Prepared::Plan(StepPlan {
            cage,
            unbalance_n,
            defects: active,
            speeds,
        })
    }

    /// The second half of a step, after the RK4 stages have set the state: time and angles
    /// advanced, the state checked against the contact model's limit.
    #[inline(always)]
    pub(crate) fn finish_step(&mut self, plan: &StepPlan) -> Result<(), PhysicsError> {
        let dt = self.model.time_step_s;
        self.time_s += dt;
        self.angles = self.angles.advanced(&plan.speeds, dt).wrapped();
        self.check_state()
    }

    /// A step with clearance jumps inside it (a ball crossing a rectangular defect's edge at the
    /// times in `self.crossings`): RK4 sub-steps between the jumps, each with the clearance of
    /// its own middle (constant within it), so that no stage straddles a discontinuity.
    #[cold]
    pub(crate) fn split_step<L: RadialLoad>(
        &mut self,
        law: &L,
        speeds: Angles,
    ) -> Result<(), PhysicsError> {
        let consts = LaneConsts::of(&self.model);
        self.split_by(speeds, |sim, h, stages, beta| {
            sim.state = sim.kernel_step(law, &consts, h, stages, Some(beta), true);
        })
    }

    /// The split step's sub-steps between the crossing times, each integrated by `substep(self,
    /// h, stages, beta)` with the clearances held at its middle, then the step's bookkeeping.
    fn split_by(
        &mut self,
        speeds: Angles,
        mut substep: impl FnMut(&mut Self, f64, &[StageIn<1>; 3], &[f64]),
    ) -> Result<(), PhysicsError> {
        let m = Arc::clone(&self.model);
        let dt = m.time_step_s;
        let z = m.ball_count;
        let mut times = std::mem::take(&mut self.crossings);
        times.sort_by(f64::total_cmp);
        times.push(dt);
        let start = self.angles;
        let at = |tau: f64| start.advanced(&speeds, tau);
        let mut beta = vec![0.0; z];
        let mut t0 = 0.0;
        for &t1 in &times {
            let h = t1 - t0;
            if h <= 1e-12 * dt {
                continue;
            }
            beta.iter_mut().for_each(|b| *b = 0.0);
            let mid = at(t0 + 0.5 * h);
            for d in &m.defects {
                d.add_clearance(&mid, &mut beta);
            }
            let times3 = [t0, t0 + 0.5 * h, t1];
            let dirs = times3.map(|t| at(t).cage_rad.sin_cos());
            let me = m.shaft.unbalance_kg_m;
            let f = me * speeds.shaft_rad * speeds.shaft_rad;
            let unb = times3.map(|t| {
                if me != 0.0 {
                    let (s, c) = (at(t).shaft_rad + m.shaft.unbalance_phase_rad).sin_cos();
                    [f * c, f * s]
                } else {
                    [0.0; 2]
                }
            });
            let stages: [StageIn<1>; 3] = std::array::from_fn(|k| StageIn {
                sin: [dirs[k].0],
                cos: [dirs[k].1],
                ux: [unb[k][0]],
                uy: [unb[k][1]],
            });
            substep(self, h, &stages, &beta);
            t0 = t1;
        }
        times.clear();
        self.crossings = times;
        self.time_s += dt;
        self.angles = at(dt).wrapped();
        // The cached rotations start again from the exact angles.
        self.cage = Phasor::at(self.angles.cage_rad);
        self.unbalance = Phasor::at(self.angles.shaft_rad + m.shaft.unbalance_phase_rad);
        if !(self.axial[0].is_finite() && self.axial[1].is_finite()) {
            return Err(self.divergence());
        }
        self.check_state()
    }

    /// Beyond the displacement bound, the balls themselves: a shaft that has sunk into a deep
    /// defect may be further from the centre than the limit while no ball deflects that much.
    #[cold]
    pub(super) fn check_deflections(&self) -> Result<(), PhysicsError> {
        let [x, y, vx, vy] = self.state;
        if !(x.is_finite() && y.is_finite() && vx.is_finite() && vy.is_finite()) {
            return Err(self.divergence());
        }
        if self.max_ball_deflection_m() <= self.model.max_deflection_m {
            Ok(())
        } else {
            Err(self.divergence())
        }
    }

    #[cold]
    pub(super) fn divergence(&self) -> PhysicsError {
        let [x, y, vx, vy] = self.state;
        let reason = if !(x.is_finite() && y.is_finite() && vx.is_finite() && vy.is_finite()) {
            format!(
                "the state is no longer finite (x = {x:e} m, y = {y:e} m); the time step {} s may \
                 be too coarse for the contact stiffness",
                self.model.time_step_s
            )
        } else {
            let r = (x * x + y * y).sqrt();
            format!(
                "the shaft moved {:.2} µm from the centre, which puts {:.2} µm on a ball, beyond the \
                 contact model's limit of {:.2} µm ({} % of the ball diameter): the load is too \
                 large for this bearing at this point of the run (a resonance, an impact, a \
                 nearly overloaded bearing); lower shaft.load_x_n / shaft.load_y_n or \
                 shaft.mass_kg, raise shaft.damping_n_s_per_m, or choose stiffer materials",
                r * 1e6,
                self.max_ball_deflection_m() * 1e6,
                self.model.max_deflection_m * 1e6,
                crate::physics::model::MAX_DEFLECTION_FRACTION_OF_BALL * 100.0
            )
        };
        PhysicsError::Diverged {
            time_s: self.time_s,
            reason,
        }
    }
}
