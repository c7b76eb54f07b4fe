//! Many trajectories stepped together: the RK4 stages of up to [`MAX_LANES`] simulations computed
//! side by side, SIMD across trajectories.
//!
//! Each lane is a whole [`Simulation`] with its own model (speed, clearance, load, mass,
//! materials, defects may all differ; the ball count and the time step must be the same). The
//! per-trajectory bookkeeping of a step (speed ramp, slip, cage and unbalance directions,
//! defect clearances, angles, the divergence check) is the simulation's own
//! ([`Simulation::prepare_step`] and [`Simulation::finish_step`]); the four right-hand sides,
//! where the time goes (Z Hertz contacts each), are the step kernel's ([`super::kernel`]), the
//! same kernel a lone simulation steps through at one lane, so a batched trajectory is the lone
//! trajectory to the last bit — the tests check it. Where every lane is steady (healthy, no
//! slip, at its target speed) the bookkeeping runs on lane arrays too (`run_steady`: the
//! phasors, [`super::defect::Angles::advanced`] and the bound check per lane). One opt-in
//! exception, [`Batch::set_fast`] (which the analyses use): the AVX-512 kernel of eight lanes
//! then takes the Hertz law's d^{3/2} through a reciprocal-square-root estimate and two Newton
//! steps instead of the square root (the step's bottleneck), each contact force within about
//! 2⁻⁵⁰ relative of the exact one; tested against the exact trajectory. Two kinds of lane leave
//! the vector path for the step: a lane whose ball crosses a rectangular defect's edge (the
//! split step) and, per stage, a lane beyond its elasto-plastic law's elastic limit (a table
//! lookup per ball).
//!
//! The kernels are plain loops over `[f64; W]` arrays, compiled three times: for AVX-512, for
//! AVX2 + FMA and for the baseline x86-64 (or any other target), and chosen at run time
//! ([`Isa::detect`]); a global `target-cpu=native` is not needed (measured slower here for the
//! rest of the program).

// Lane loops index several arrays by the lane in step, the shape LLVM vectorises.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use super::PhysicsError;
use std::f64::consts::TAU;

use super::defect::{Angles, wrap_tau};
use super::dynamics::{Hot, Phasor, Prepared, RESYNC_STEPS, Simulation, StepPlan, ball_forces_of};
use super::kernel::{BeyondElastic, LaneConsts, Masks, StageIn, rk4_lanes};
use super::law::HertzLaw;
use super::model::BearingModel;

mod isa;
pub use isa::*;

/// The widest batch: 8 lanes of f64 fill an AVX-512 register.
pub const MAX_LANES: usize = 8;

/// A failed lane: which, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct LaneError {
    /// The lane's index.
    pub lane: usize,
    /// What happened to it.
    pub error: PhysicsError,
}

/// Up to [`MAX_LANES`] simulations stepped together.
#[derive(Debug, Clone)]
pub struct Batch {
    lanes: Vec<Simulation>,
    /// Lanes in use; the rest (up to the width) repeat the last one and are not reported.
    used: usize,
    width: usize,
    isa: Isa,
    consts: LaneConsts<MAX_LANES>,
    ball_cos: Vec<f64>,
    ball_sin: Vec<f64>,
    /// Failed lanes stop: they are no longer stepped.
    stopped: [bool; MAX_LANES],
    /// The AVX-512 kernel of eight lanes takes the fast square root ([`Self::set_fast`]).
    fast: bool,
}

impl Batch {
    /// Lane width for `n` trajectories on this CPU: 8 with AVX-512, 4 otherwise, fewer when
    /// there are fewer trajectories.
    pub fn natural_width(n: usize) -> usize {
        let w = if Isa::detect() == Isa::Avx512 { 8 } else { 4 };
        w.min(n.next_power_of_two().max(1))
    }

    /// A batch of these simulations (1 to [`MAX_LANES`]), stepped `width` lanes at a time (1,
    /// 2, 4 or 8, at least the number of simulations) with the best kernel this CPU has. The
    /// simulations must share the ball count and the time step.
    pub fn new(sims: Vec<Simulation>, width: usize) -> Result<Self, PhysicsError> {
        Self::with_isa(sims, width, Isa::detect())
    }

    /// As [`Self::new`] with a given kernel (which the CPU must support).
    pub fn with_isa(sims: Vec<Simulation>, width: usize, isa: Isa) -> Result<Self, PhysicsError> {
        if sims.is_empty() || sims.len() > width || !matches!(width, 1 | 2 | 4 | 8) {
            return Err(PhysicsError::Model(format!(
                "a batch of {} simulations in {width} lanes: 1 to {width} simulations, a width \
                 of 1, 2, 4 or 8",
                sims.len()
            )));
        }
        if !isa.available() {
            return Err(PhysicsError::Model(format!(
                "this CPU cannot run the {} kernel",
                isa.name()
            )));
        }
        let first = Arc::clone(sims[0].model());
        for s in &sims {
            let m = s.model();
            if m.ball_count != first.ball_count || m.time_step_s != first.time_step_s {
                return Err(PhysicsError::Model(format!(
                    "a batch's simulations must share the ball count and the time step ({} \
                     balls at {} s against {} at {} s)",
                    m.ball_count, m.time_step_s, first.ball_count, first.time_step_s
                )));
            }
        }
        let used = sims.len();
        let mut lanes = sims;
        while lanes.len() < width {
            let last = lanes[used - 1].clone();
            lanes.push(last);
        }
        let mut b = Self {
            lanes,
            used,
            width,
            isa,
            consts: LaneConsts::new(),
            ball_cos: first.ball_cos.clone(),
            ball_sin: first.ball_sin.clone(),
            stopped: [false; MAX_LANES],
            fast: false,
        };
        for l in 0..width {
            b.load_consts(l);
        }
        for l in used..width {
            b.stopped[l] = true;
        }
        Ok(b)
    }

    fn load_consts(&mut self, l: usize) {
        self.consts.set(l, self.lanes[l].model());
    }

    /// The lanes in use.
    pub fn lanes(&self) -> &[Simulation] {
        &self.lanes[..self.used]
    }

    /// One lane, to change its speed, state or model between runs (a model with another ball
    /// count or time step is refused by the next [`Self::run`]).
    pub fn lane_mut(&mut self, l: usize) -> &mut Simulation {
        &mut self.lanes[l]
    }

    /// Lets the AVX-512 kernel of eight lanes replace the Hertz law's square root by a
    /// reciprocal-square-root estimate and two Newton steps (about 2⁻⁵⁰ relative per contact
    /// force, so no longer the scalar step to the bit; no effect on other kernels).
    pub fn set_fast(&mut self, fast: bool) {
        self.fast = fast;
    }

    /// The lane width and the kernel.
    pub fn kernel(&self) -> (usize, Isa) {
        (self.width, self.isa)
    }

    /// Advances every lane `n` steps, calling `each` with the states (x, y, ẋ, ẏ) of the lanes in
    /// use after every step (a stopped lane's is its last); `each` returning false ends the run
    /// after that step. A
    /// lane that fails stops (its error is returned once every lane has run; the others go on
    /// to the end, so one diverging speed of a sweep does not cost the rest).
    pub fn run<F: FnMut(&[[f64; 4]]) -> bool>(
        &mut self,
        n: usize,
        mut each: F,
    ) -> Result<(), LaneError> {
        let steady = (0..self.used).all(|l| self.stopped[l] || self.lanes[l].is_steady());
        for l in 0..self.width {
            let m = self.lanes[l].model();
            let dt = self.lanes[0].model().time_step_s;
            if m.ball_count != self.ball_cos.len() || m.time_step_s != dt {
                return Err(LaneError {
                    lane: l,
                    error: PhysicsError::Model(
                        "a lane's model changed its ball count or time step".into(),
                    ),
                });
            }
            if l < self.used {
                self.load_consts(l);
            }
        }
        let mut first: Option<LaneError> = None;
        // A lane with axial freedom has the (x, y, z) step of its own (no lane arrays): every
        // lane is stepped alone then, in turn, with `each` after every step as always.
        if (0..self.used).any(|l| self.lanes[l].model().axial_freedom) {
            for _ in 0..n {
                for l in 0..self.used {
                    if !self.stopped[l]
                        && let Err(e) = self.lanes[l].step()
                    {
                        stop(self, l, e, &mut first);
                    }
                }
                let states: Vec<[f64; 4]> = (0..self.used).map(|l| self.lanes[l].state()).collect();
                if !each(&states) || self.stopped[..self.used].iter().all(|&s| s) {
                    break;
                }
            }
            return first.map_or(Ok(()), Err);
        }
        macro_rules! go {
            ($w:literal) => {
                match self.isa {
                    #[cfg(target_arch = "x86_64")]
                    // SAFETY: `with_isa` checked that this CPU has AVX-512 F/DQ/VL.
                    Isa::Avx512 => unsafe {
                        run_avx512::<$w, F>(self, n, each, &mut first, steady, self.fast)
                    },
                    #[cfg(target_arch = "x86_64")]
                    // SAFETY: `with_isa` checked that this CPU has AVX2 and FMA.
                    Isa::Avx2 => unsafe { run_avx2::<$w, F>(self, n, each, &mut first, steady) },
                    _ => run_any::<$w, F, false>(self, n, each, &mut first, steady),
                }
            };
        }
        match self.width {
            1 => go!(1),
            2 => go!(2),
            4 => go!(4),
            _ => go!(8),
        }
        first.map_or(Ok(()), Err)
    }
}

/// A rotating direction on lane arrays ([`Phasor`] per lane).
struct PhasorLanes<const W: usize> {
    sin: [f64; W],
    cos: [f64; W],
    speed: [f64; W],
    half_sin: [f64; W],
    half_cos: [f64; W],
    since: [u32; W],
}

impl<const W: usize> PhasorLanes<W> {
    fn load(p: [Phasor; W]) -> Self {
        Self {
            sin: std::array::from_fn(|l| p[l].sin_cos.0),
            cos: std::array::from_fn(|l| p[l].sin_cos.1),
            speed: std::array::from_fn(|l| p[l].speed_rad_s),
            half_sin: std::array::from_fn(|l| p[l].half.0),
            half_cos: std::array::from_fn(|l| p[l].half.1),
            since: std::array::from_fn(|l| p[l].since_resync),
        }
    }

    fn get(&self, l: usize) -> Phasor {
        Phasor {
            sin_cos: (self.sin[l], self.cos[l]),
            speed_rad_s: self.speed[l],
            half: (self.half_sin[l], self.half_cos[l]),
            since_resync: self.since[l],
        }
    }

    /// [`Phasor::advance`] on every lane: the cached rotation on the arrays, the occasional
    /// re-synchronisation per lane. Returns (sin, cos) at t + dt/2 and t + dt.
    #[inline(always)]
    fn advance(&mut self, a0: &[f64; W], w: &[f64; W], dt: f64) -> [([f64; W], [f64; W]); 2] {
        let (s0, c0, sh, ch) = (&self.sin, &self.cos, &self.half_sin, &self.half_cos);
        let mut s1: [f64; W] = std::array::from_fn(|l| s0[l] * ch[l] + c0[l] * sh[l]);
        let mut c1: [f64; W] = std::array::from_fn(|l| c0[l] * ch[l] - s0[l] * sh[l]);
        let s2r: [f64; W] = std::array::from_fn(|l| s1[l] * ch[l] + c1[l] * sh[l]);
        let c2r: [f64; W] = std::array::from_fn(|l| c1[l] * ch[l] - s1[l] * sh[l]);
        let norm: [f64; W] =
            std::array::from_fn(|l| 1.5 - 0.5 * (s2r[l] * s2r[l] + c2r[l] * c2r[l]));
        let mut s2: [f64; W] = std::array::from_fn(|l| s2r[l] * norm[l]);
        let mut c2: [f64; W] = std::array::from_fn(|l| c2r[l] * norm[l]);
        for l in 0..W {
            if w[l] == self.speed[l] && self.since[l] < RESYNC_STEPS {
                self.since[l] += 1;
            } else {
                resync(
                    self,
                    l,
                    a0[l],
                    w[l],
                    dt,
                    [&mut s1, &mut c1, &mut s2, &mut c2],
                );
            }
        }
        self.sin = s2;
        self.cos = c2;
        [(s1, c1), (s2, c2)]
    }
}

/// The scalar branch of [`Phasor::advance`] for one lane.
#[cold]
#[inline(never)]
fn resync<const W: usize>(
    p: &mut PhasorLanes<W>,
    l: usize,
    a0: f64,
    w: f64,
    dt: f64,
    out: [&mut [f64; W]; 4],
) {
    let mut one = p.get(l);
    let [_, (s1, c1), (s2, c2)] = one.advance(a0, w, dt);
    p.speed[l] = one.speed_rad_s;
    (p.half_sin[l], p.half_cos[l]) = one.half;
    p.since[l] = one.since_resync;
    let [os1, oc1, os2, oc2] = out;
    (os1[l], oc1[l], os2[l], oc2[l]) = (s1, c1, s2, c2);
}

/// [`wrap_tau`] on lane arrays (the rare angle beyond a turn per lane).
#[inline(always)]
fn wrap_lanes<const W: usize>(a: [f64; W]) -> [f64; W] {
    let mut r: [f64; W] = std::array::from_fn(|l| {
        let v = a[l];
        if v >= TAU {
            v - TAU
        } else if v < 0.0 {
            v + TAU
        } else {
            v
        }
    });
    for l in 0..W {
        if !(a[l] >= -TAU && a[l] < 2.0 * TAU) {
            r[l] = wrap_tau(a[l]);
        }
    }
    r
}

/// The steady path: every lane healthy, without slip and at its target speed, so the whole
/// step — directions, stages, angles, the bound check — runs on lane arrays, and the lanes'
/// simulations are written back at the end (or when one stops).
#[inline(always)]
fn run_steady<const W: usize, F: FnMut(&[[f64; 4]]) -> bool, const FAST: bool>(
    b: &mut Batch,
    n: usize,
    mut each: F,
    first: &mut Option<LaneError>,
) {
    let z = b.ball_cos.len();
    let dt = b.lanes[0].model().time_step_s;
    let hot: [Hot; W] = std::array::from_fn(|l| b.lanes[l].hot());
    let speeds: [Angles; W] = std::array::from_fn(|l| b.lanes[l].speeds_rad_s());
    let wc: [f64; W] = std::array::from_fn(|l| speeds[l].cage_rad);
    let ws: [f64; W] = std::array::from_fn(|l| speeds[l].shaft_rad);
    let wo: [f64; W] = std::array::from_fn(|l| speeds[l].outer_rad);
    let wb: [f64; W] = std::array::from_fn(|l| speeds[l].spin_rad);
    let me: [f64; W] = std::array::from_fn(|l| b.lanes[l].model().shaft.unbalance_kg_m);
    let phase: [f64; W] = std::array::from_fn(|l| b.lanes[l].model().shaft.unbalance_phase_rad);
    let limit_sq: [f64; W] = std::array::from_fn(|l| b.lanes[l].limit_sq_m2());
    let mut active: [bool; W] = std::array::from_fn(|l| !b.stopped[l]);
    let any_unbalance = (0..W).any(|l| active[l] && me[l] != 0.0);
    let mut y: [[f64; W]; 4] = std::array::from_fn(|i| std::array::from_fn(|l| hot[l].state[i]));
    let mut t: [f64; W] = std::array::from_fn(|l| hot[l].time_s);
    let mut ac: [f64; W] = std::array::from_fn(|l| hot[l].angles.cage_rad);
    let mut ash: [f64; W] = std::array::from_fn(|l| hot[l].angles.shaft_rad);
    let mut ao: [f64; W] = std::array::from_fn(|l| hot[l].angles.outer_rad);
    let mut asp: [f64; W] = std::array::from_fn(|l| hot[l].angles.spin_rad);
    let mut cage = PhasorLanes::load(std::array::from_fn(|l| hot[l].cage));
    let mut unb = PhasorLanes::load(std::array::from_fn(|l| hot[l].unbalance));
    let beta = vec![[0.0f64; W]; 3 * z];
    let write_back = |b: &mut Batch,
                      l: usize,
                      y: &[[f64; W]; 4],
                      t: &[f64; W],
                      angles: [&[f64; W]; 4],
                      cage: &PhasorLanes<W>,
                      unb: &PhasorLanes<W>| {
        let [c, s, o, p] = angles;
        b.lanes[l].set_hot(&Hot {
            state: [y[0][l], y[1][l], y[2][l], y[3][l]],
            time_s: t[l],
            angles: Angles {
                cage_rad: c[l],
                shaft_rad: s[l],
                outer_rad: o[l],
                spin_rad: p[l],
            },
            cage: cage.get(l),
            unbalance: unb.get(l),
        });
    };
    let zero = [0.0f64; W];
    for _ in 0..n {
        // Directions at t (the phasors' current values), t + dt/2 and t + dt.
        let (cs0, cc0) = (cage.sin, cage.cos);
        let [(cs1, cc1), (cs2, cc2)] = cage.advance(&ac, &wc, dt);
        let mut stages = [
            StageIn {
                sin: cs0,
                cos: cc0,
                ux: zero,
                uy: zero,
            },
            StageIn {
                sin: cs1,
                cos: cc1,
                ux: zero,
                uy: zero,
            },
            StageIn {
                sin: cs2,
                cos: cc2,
                ux: zero,
                uy: zero,
            },
        ];
        if any_unbalance {
            let f: [f64; W] = std::array::from_fn(|l| me[l] * ws[l] * ws[l]);
            let a: [f64; W] = std::array::from_fn(|l| ash[l] + phase[l]);
            let (us0, uc0) = (unb.sin, unb.cos);
            let [(us1, uc1), (us2, uc2)] = unb.advance(&a, &ws, dt);
            for (stage, (us, uc)) in stages.iter_mut().zip([(us0, uc0), (us1, uc1), (us2, uc2)]) {
                for l in 0..W {
                    if me[l] != 0.0 {
                        stage.ux[l] = f[l] * uc[l];
                        stage.uy[l] = f[l] * us[l];
                    }
                }
            }
        }
        let masks = Masks {
            active,
            defects: [false; W],
        };
        y = step_lanes::<W, false, FAST>(b, &y, &stages, &beta, &masks);
        for l in 0..W {
            t[l] += dt;
        }
        ac = wrap_lanes(std::array::from_fn(|l| ac[l] + wc[l] * dt));
        ash = wrap_lanes(std::array::from_fn(|l| ash[l] + ws[l] * dt));
        ao = wrap_lanes(std::array::from_fn(|l| ao[l] + wo[l] * dt));
        asp = wrap_lanes(std::array::from_fn(|l| asp[l] + wb[l] * dt));
        let inside: [bool; W] =
            std::array::from_fn(|l| y[0][l] * y[0][l] + y[1][l] * y[1][l] <= limit_sq[l]);
        for l in 0..W {
            if active[l] && !inside[l] {
                // Beyond the displacement bound: the lane's own check, on its own state.
                write_back(b, l, &y, &t, [&ac, &ash, &ao, &asp], &cage, &unb);
                if let Err(e) = b.lanes[l].check_state() {
                    active[l] = false;
                    stop(b, l, e, first);
                }
            }
        }
        let states: [[f64; 4]; W] = std::array::from_fn(|l| {
            if active[l] || l >= b.used {
                [y[0][l], y[1][l], y[2][l], y[3][l]]
            } else {
                b.lanes[l].state()
            }
        });
        if !each(&states[..b.used]) || !active[..b.used].iter().any(|&a| a) {
            break;
        }
    }
    for l in 0..W {
        if active[l] {
            write_back(b, l, &y, &t, [&ac, &ash, &ao, &asp], &cage, &unb);
        }
    }
}

#[inline(always)]
fn run_lanes<const W: usize, F: FnMut(&[[f64; 4]]) -> bool, const FAST: bool>(
    b: &mut Batch,
    n: usize,
    mut each: F,
    first: &mut Option<LaneError>,
) {
    let z = b.ball_cos.len();
    // Per stage time (t, t + dt/2, t + dt), per ball, per lane: the defect clearances.
    let mut beta = vec![[0.0f64; W]; 3 * z];
    for _ in 0..n {
        let mut plans: [Option<StepPlan>; W] = [None; W];
        let mut any_defects = false;
        for l in 0..W {
            if b.stopped[l] {
                continue;
            }
            let sim = &mut b.lanes[l];
            let prepared = if sim.model().defects.is_empty() {
                sim.prepare_step::<false>()
            } else {
                sim.prepare_step::<true>()
            };
            match prepared {
                Prepared::Plan(p) => {
                    any_defects |= p.defects;
                    plans[l] = Some(p);
                }
                Prepared::Split(speeds) => {
                    let model = Arc::clone(sim.model());
                    let r = match (model.law.hertz(), model.law.tabulated()) {
                        (Some(h), _) => sim.split_step(&h, speeds),
                        (None, Some(t)) => sim.split_step(&t, speeds),
                        (None, None) => Err(PhysicsError::Model("contact law has no table".into())),
                    };
                    if let Err(e) = r {
                        stop(b, l, e, first);
                    }
                }
            }
        }
        if any_defects {
            for (l, p) in plans.iter().enumerate() {
                let lane_beta = b.lanes[l].beta();
                for (k, slot) in beta.iter_mut().enumerate() {
                    slot[l] = match p {
                        Some(p) if p.defects => lane_beta[k],
                        _ => 0.0,
                    };
                }
            }
        }
        let mut stages: [StageIn<W>; 3] = std::array::from_fn(|_| StageIn {
            sin: [0.0; W],
            cos: [1.0; W],
            ux: [0.0; W],
            uy: [0.0; W],
        });
        let mut y0 = [[0.0f64; W]; 4];
        for l in 0..W {
            let st = b.lanes[l].state();
            for (i, v) in st.iter().enumerate() {
                y0[i][l] = *v;
            }
            if let Some(p) = &plans[l] {
                for (k, stage) in stages.iter_mut().enumerate() {
                    (stage.sin[l], stage.cos[l]) = p.cage[k];
                    [stage.ux[l], stage.uy[l]] = p.unbalance_n[k];
                }
            }
        }
        let masks = Masks {
            active: std::array::from_fn(|l| plans[l].is_some()),
            defects: std::array::from_fn(|l| plans[l].is_some_and(|p| p.defects)),
        };
        let y1 = if any_defects {
            step_lanes::<W, true, FAST>(b, &y0, &stages, &beta, &masks)
        } else {
            step_lanes::<W, false, FAST>(b, &y0, &stages, &beta, &masks)
        };
        for l in 0..W {
            if let Some(p) = &plans[l] {
                let sim = &mut b.lanes[l];
                sim.set_state([y1[0][l], y1[1][l], y1[2][l], y1[3][l]]);
                if let Err(e) = sim.finish_step(p) {
                    stop(b, l, e, first);
                }
            }
        }
        let states: [[f64; 4]; W] = std::array::from_fn(|l| b.lanes[l].state());
        if !each(&states[..b.used]) || b.stopped[..b.used].iter().all(|&s| s) {
            break;
        }
    }
}

#[cold]
fn stop(b: &mut Batch, l: usize, e: PhysicsError, first: &mut Option<LaneError>) {
    b.stopped[l] = true;
    if l < b.used && first.is_none() {
        *first = Some(LaneError { lane: l, error: e });
    }
}

/// One RK4 step of the batch's lanes through the step kernel ([`super::kernel`]), the extra
/// clearances `beta` laid out per stage time, per ball, per lane.
#[inline(always)]
fn step_lanes<const W: usize, const DEFECTS: bool, const FAST: bool>(
    b: &Batch,
    y0: &[[f64; W]; 4],
    stages: &[StageIn<W>; 3],
    beta: &[[f64; W]],
    masks: &Masks<W>,
) -> [[f64; W]; 4] {
    let dt = b.lanes[0].model().time_step_s;
    let z = b.ball_cos.len();
    rk4_lanes::<W, MAX_LANES, DEFECTS, FAST>(
        &b.consts,
        &b.ball_cos,
        &b.ball_sin,
        dt,
        y0,
        stages,
        [&beta[..z], &beta[z..2 * z], &beta[2 * z..3 * z]],
        masks,
        &LanesBeyond(b),
    )
}

/// A lane past its law's elastic limit: that lane's own law and extra clearances.
struct LanesBeyond<'a>(&'a Batch);

impl BeyondElastic for LanesBeyond<'_> {
    #[cold]
    #[inline(never)]
    fn forces(&self, l: usize, xr: f64, yr: f64, stage: usize, with_defects: bool) -> (f64, f64) {
        let sim = &self.0.lanes[l];
        let m: &BearingModel = sim.model();
        let z = m.ball_count;
        let beta = &sim.beta()[stage * z..(stage + 1) * z];
        match m.law.tabulated() {
            Some(t) => ball_forces_of(m, &t, xr, yr, beta, with_defects),
            None => ball_forces_of(
                m,
                &HertzLaw {
                    stiffness: m.law.radial_stiffness,
                },
                xr,
                yr,
                beta,
                with_defects,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::law::RadialLoad;
    use crate::physics::modal::static_equilibrium;
    use crate::scenario::Scenario;

    fn model(preset: &str, overrides: &[&str]) -> Arc<BearingModel> {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        let s = Scenario::from_preset(preset, &o).expect("preset");
        Arc::new(BearingModel::new(&s.assembly).expect("model"))
    }

    /// A simulation at the static equilibrium turning at `rpm`.
    fn at(model: &Arc<BearingModel>, rpm: f64) -> Simulation {
        let ([x, y], _) = static_equilibrium(model, 0.0).expect("equilibrium");
        let mut s = Simulation::with_displacement(Arc::clone(model), x, y);
        s.set_shaft_speed_rpm(rpm);
        s
    }

    /// Steps `sims` in batches of `width` with `isa` and one by one, and asserts that every
    /// state after every step is the same to the last bit. Tolerance zero: the lane kernels
    /// repeat the scalar arithmetic operation for operation (Rust never fuses or reorders
    /// floating-point operations, and sqrt and max are exact in both), so any difference is a
    /// different model, not rounding.
    fn assert_same(sims: Vec<Simulation>, width: usize, isa: Isa, steps: usize) {
        let mut scalar = sims.clone();
        let mut expected: Vec<Vec<[f64; 4]>> = vec![Vec::with_capacity(steps); sims.len()];
        for (s, out) in scalar.iter_mut().zip(&mut expected) {
            s.run(steps, |s| out.push(s.state())).expect("scalar run");
        }
        let mut got: Vec<Vec<[f64; 4]>> = vec![Vec::with_capacity(steps); sims.len()];
        let mut ends = Vec::new();
        for (chunk, outs) in sims.chunks(width).zip(got.chunks_mut(width)) {
            let mut b = Batch::with_isa(chunk.to_vec(), width, isa).expect("batch");
            b.run(steps, |lanes| {
                for (l, s) in lanes.iter().enumerate() {
                    outs[l].push(*s);
                }
                true
            })
            .expect("batched run");
            for (l, sim) in b.lanes().iter().enumerate() {
                ends.push((sim.time_s(), sim.angles(), l));
            }
        }
        for ((t, a, _), s) in ends.iter().zip(&scalar) {
            assert_eq!(t.to_bits(), s.time_s().to_bits(), "time");
            assert_eq!(*a, s.angles(), "angles");
        }
        for (l, (e, g)) in expected.iter().zip(&got).enumerate() {
            assert_eq!(e.len(), g.len(), "lane {l}: step count");
            for (i, (a, b)) in e.iter().zip(g).enumerate() {
                assert!(
                    a.iter().zip(b).all(|(p, q)| p.to_bits() == q.to_bits()),
                    "lane {l} ({isa:?}, width {width}), step {i}: scalar {a:?}, batched {b:?}"
                );
            }
        }
    }

    fn isas() -> Vec<Isa> {
        [Isa::Baseline, Isa::Avx2, Isa::Avx512]
            .into_iter()
            .filter(|i| i.available())
            .collect()
    }

    /// The default preset at eight speeds (periodic regimes, 0.1 s = 10 000 steps): every
    /// kernel and width gives the scalar trajectories exactly.
    #[test]
    fn batched_equals_scalar_on_the_default_preset() {
        let m = model("6203-polymer-hybrid", &[]);
        let sims: Vec<Simulation> = (0..8).map(|i| at(&m, 1500.0 + 500.0 * i as f64)).collect();
        for isa in isas() {
            for width in [1, 2, 4, 8] {
                assert_same(sims.clone(), width, isa, 10_000);
            }
        }
    }

    /// Lanes that differ in every way a map or a sweep varies them: clearance (balls leaving
    /// contact), load, mass, unbalance, a speed ramp in progress, the elasto-plastic law beyond
    /// its elastic limit, and defects of all three kinds (a rectangular one: split steps).
    #[test]
    fn batched_equals_scalar_across_models_defects_and_laws() {
        let cases: Vec<Simulation> = vec![
            at(
                &model(
                    "6203-polymer-hybrid",
                    &["geometry.radial_clearance_m=10e-6"],
                ),
                2500.0,
            ),
            at(
                &model("6203-polymer-hybrid", &["shaft.load_y_n=40"]),
                3050.0,
            ),
            at(
                &model(
                    "6203-polymer-hybrid",
                    &["shaft.unbalance_kg_m=5e-5", "shaft.unbalance_phase_deg=30"],
                ),
                3000.0,
            ),
            {
                let mut s = at(&model("6203-polymer-hybrid", &[]), 1000.0);
                s.set_target_shaft_speed_rpm(4000.0);
                s
            },
            at(
                &model("6203-heavy-load", &["contact.model=jackson-green"]),
                3050.0,
            ),
            at(&model("6203-outer-race-fault", &[]), 3050.0),
            at(&model("6203-inner-race-fault", &[]), 2000.0),
            at(&model("6203-ball-fault", &[]), 3050.0),
        ];
        // The elasto-plastic lane really is beyond its elastic limit.
        let jg = &cases[4];
        let lim = jg.model().law.tabulated().expect("table").elastic_limit_m();
        assert!(
            jg.max_ball_deflection_m() > lim,
            "{} <= {lim}",
            jg.max_ball_deflection_m()
        );
        for isa in isas() {
            assert_same(cases.clone(), 8, isa, 10_000);
            assert_same(cases.clone(), 4, isa, 3_000);
        }
    }

    /// The AVX-512 kernel's fast square root (`set_fast`): periodic regimes over 0.1 s (the
    /// eight speeds of the default preset, a loaded case past the elastic limit, a defect)
    /// stay within 10⁻¹⁰ of the peak-to-peak displacement of the exact trajectory. Each contact
    /// force is within about 2⁻⁵⁰ relative of the exact one; in a damped periodic regime such
    /// errors do not grow (the orbit attracts), measured ~10⁻¹⁴.
    #[test]
    fn fast_square_root_stays_on_the_exact_trajectory() {
        if !Isa::Avx512.available() {
            return;
        }
        let m = model("6203-polymer-hybrid", &[]);
        let mut sims: Vec<Simulation> = (0..6).map(|i| at(&m, 1500.0 + 600.0 * i as f64)).collect();
        sims.push(at(
            &model("6203-heavy-load", &["contact.model=jackson-green"]),
            3050.0,
        ));
        sims.push(at(&model("6203-outer-race-fault", &[]), 3050.0));
        let mut exact = sims.clone();
        let mut want: Vec<Vec<[f64; 4]>> = vec![Vec::new(); 8];
        for (s, w) in exact.iter_mut().zip(&mut want) {
            s.run(10_000, |s| w.push(s.state())).expect("scalar");
        }
        let mut b = Batch::with_isa(sims, 8, Isa::Avx512).expect("batch");
        b.set_fast(true);
        let mut got: Vec<Vec<[f64; 4]>> = vec![Vec::new(); 8];
        b.run(10_000, |lanes| {
            for (g, s) in got.iter_mut().zip(lanes) {
                g.push(*s);
            }
            true
        })
        .expect("fast");
        for (l, (w, g)) in want.iter().zip(&got).enumerate() {
            let ptp = |i: usize| {
                let (lo, hi) = w
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
                        (a.min(s[i]), b.max(s[i]))
                    });
                hi - lo
            };
            let scale = ptp(0).max(ptp(1));
            let worst = w
                .iter()
                .zip(g)
                .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-10 * scale,
                "lane {l}: {worst:e} m of {scale:e} m"
            );
        }
    }

    /// Lanes with other ball counts are refused with a message, not mixed.
    #[test]
    fn mixed_ball_counts_are_refused() {
        let a = at(&model("6203-polymer-hybrid", &[]), 3000.0);
        let b = at(&model("6205-polymer-hybrid", &[]), 3000.0);
        let e = Batch::new(vec![a, b], 2).expect_err("refused");
        assert!(e.to_string().contains("ball count"), "{e}");
    }
}
