//! The step kernel: one RK4 step of the equations of motion (docs/model.md §1) for `W`
//! trajectories side by side, the only place where the force on the shaft is written. A single
//! [`super::Simulation`] steps through it with one lane, a [`super::batch::Batch`] with up to
//! eight (SIMD across trajectories).
//!
//! With the cage at direction (cos, sin) = (c, s), the displacement is rotated into the cage
//! frame, (x_r, y_r) = (x c + y s, y c − x s); ball j at the fixed cage-frame direction
//! (cos φ_j, sin φ_j) deflects δ_j = x_r cos φ_j + y_r sin φ_j − c_r − β_j and carries
//! Q_j = K δ_j^{3/2} (zero for δ_j ≤ 0); the sum Σ Q_j (cos φ_j, sin φ_j) is rotated back and
//!
//! ẍ = (P_x + u_x − c ẋ − F_x − k_s x)/M,  ÿ = (P_y + u_y − c ẏ − F_y − k_s y)/M
//!
//! with u the unbalance force and k_s the optional support spring. A lane whose displacement
//! can put a ball past its elasto-plastic law's elastic limit takes that law instead, through
//! [`BeyondElastic`] (a table lookup per ball, scalar).
//!
//! Plain loops over `[f64; W]` arrays and `inline(always)` helpers only, so that the whole
//! kernel is compiled into the caller with the caller's instruction set (the batch compiles it
//! for AVX-512, for AVX2 + FMA and for the baseline). The arithmetic is the same, operation for
//! operation, whatever `W`: no fused multiply-adds (Rust does not contract), the same order, so a
//! trajectory is the same to the last bit in a batch of eight and alone. One opt-in exception:
//! `FAST` (the AVX-512 kernel of eight lanes) takes d^{3/2} through a reciprocal square root and
//! two Newton steps, about 2⁻⁵⁰ relative per contact force.
//!
//! A model with axial freedom (`operation.axial_freedom`) steps (x, y, z) through
//! [`rk4_axial`] instead, one trajectory at a time: every ball of every row at its own contact
//! angle, by [`axial_force`], the trigonometry-free form of the force the static state balances
//! ([`super::axial::Mounting::force_visit`]; a test holds the two equal to 1e-12).

// Lane loops index several arrays by the lane in step, the shape LLVM vectorises.
#![allow(clippy::needless_range_loop)]

use super::law::RadialLoad;
use super::model::BearingModel;

/// Per-lane constants of the right-hand side, read from each lane's model, for up to `N` lanes
/// (a kernel of `W ≤ N` lanes reads the first `W`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneConsts<const N: usize> {
    /// 1/M, 1/kg.
    pub inv_m: [f64; N],
    /// Damping c (the shaft's and the support's), N·s/m.
    pub damping: [f64; N],
    /// Support stiffness k_s, N/m.
    pub support: [f64; N],
    /// Static force along x (M g + P_x), N.
    pub force_x: [f64; N],
    /// Static force along y, N.
    pub force_y: [f64; N],
    /// Radial clearance c_r, m.
    pub clearance: [f64; N],
    /// Radial Hertz stiffness K, N/m^{3/2}.
    pub stiffness: [f64; N],
    /// The elastic limit of the law plus the clearance, m (infinite for Hertz): no ball of a
    /// displacement within it is past the limit.
    pub elastic: [f64; N],
}

impl<const N: usize> LaneConsts<N> {
    /// Every lane unset (a lane must be [`Self::set`] before it is stepped).
    pub fn new() -> Self {
        Self {
            inv_m: [0.0; N],
            damping: [0.0; N],
            support: [0.0; N],
            force_x: [0.0; N],
            force_y: [0.0; N],
            clearance: [0.0; N],
            stiffness: [0.0; N],
            elastic: [f64::INFINITY; N],
        }
    }

    /// The constants of one model in lane `l`.
    pub fn set(&mut self, l: usize, m: &BearingModel) {
        self.inv_m[l] = 1.0 / m.mass_kg;
        self.damping[l] = m.total_damping_n_s_per_m;
        self.support[l] = m.support_stiffness_n_per_m;
        self.force_x[l] = m.force_x_n;
        self.force_y[l] = m.force_y_n;
        self.clearance[l] = m.clearance_m;
        self.stiffness[l] = m.law.radial_stiffness;
        self.elastic[l] = match m.law.tabulated() {
            // The axial law has no closed-form part and its onset (the clearance) is negative
            // under preload: it is read from its table always, and NaN fails every "within the
            // elastic limit" test of the step (|r| ≤ −5 µm would otherwise pass as |r|² ≤ 25 µm²).
            Some(_) if m.law.is_axial() => f64::NAN,
            Some(t) => t.elastic_limit_m() + m.clearance_m,
            None => f64::INFINITY,
        };
    }

    /// The constants of one model, in lane 0 of a one-lane set.
    pub fn of(m: &BearingModel) -> Self {
        let mut k = Self::new();
        k.set(0, m);
        k
    }
}

/// Lane arrays of one stage time's inputs: the cage direction and the unbalance force.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StageIn<const W: usize> {
    /// sin of the cage angle.
    pub sin: [f64; W],
    /// cos of the cage angle.
    pub cos: [f64; W],
    /// Unbalance force along x, N.
    pub ux: [f64; W],
    /// Unbalance force along y, N.
    pub uy: [f64; W],
}

/// Which lanes a stage computes, and which of those have defect clearances.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Masks<const W: usize> {
    /// Lanes stepped (a stopped lane's result is not used).
    pub active: [bool; W],
    /// Lanes whose β applies.
    pub defects: [bool; W],
}

/// The ball forces of one lane past its law's elastic limit, in the cage frame: Σ Q_j (cos φ_j,
/// sin φ_j) for the cage-frame displacement (x_r, y_r) at stage time `stage` (0: t, 1: t + dt/2,
/// 2: t + dt), with that lane's extra clearances when `with_defects`.
pub(crate) trait BeyondElastic {
    /// (F_x, F_y) in the cage frame, N.
    fn forces(&self, lane: usize, xr: f64, yr: f64, stage: usize, with_defects: bool)
    -> (f64, f64);
}

/// One RK4 step of `W` lanes from `y0` ((x, y, ẋ, ẏ), each a lane array) over `dt`: the stage
/// inputs at t, t + dt/2 and t + dt in `stages`, the extra clearances (per ball, per lane) at the
/// same times in `betas`: subtracted from every lane's deflections where `DEFECTS` (a lane
/// without defects holds zeros), and as long as the ball list either way (the ball loop runs
/// over both together).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn rk4_lanes<const W: usize, const N: usize, const DEFECTS: bool, const FAST: bool>(
    k: &LaneConsts<N>,
    ball_cos: &[f64],
    ball_sin: &[f64],
    dt: f64,
    y0: &[[f64; W]; 4],
    stages: &[StageIn<W>; 3],
    betas: [&[[f64; W]]; 3],
    masks: &Masks<W>,
    beyond: &impl BeyondElastic,
) -> [[f64; W]; 4] {
    let half = 0.5 * dt;
    let (kc, bc, bs) = (k, ball_cos, ball_sin);
    let k1 =
        rhs_lanes::<W, N, DEFECTS, FAST>(kc, bc, bs, y0, &stages[0], betas[0], 0, masks, beyond);
    let y1 = axpy(y0, half, &k1);
    let k2 =
        rhs_lanes::<W, N, DEFECTS, FAST>(kc, bc, bs, &y1, &stages[1], betas[1], 1, masks, beyond);
    let y2 = axpy(y0, half, &k2);
    let k3 =
        rhs_lanes::<W, N, DEFECTS, FAST>(kc, bc, bs, &y2, &stages[1], betas[1], 1, masks, beyond);
    let y3 = axpy(y0, dt, &k3);
    let k4 =
        rhs_lanes::<W, N, DEFECTS, FAST>(kc, bc, bs, &y3, &stages[2], betas[2], 2, masks, beyond);
    let sixth = dt / 6.0;
    let mut out = [[0.0; W]; 4];
    for i in 0..4 {
        for l in 0..W {
            out[i][l] = y0[i][l] + sixth * (k1[i][l] + 2.0 * (k2[i][l] + k3[i][l]) + k4[i][l]);
        }
    }
    out
}

/// y0 + h k on lane arrays.
#[inline(always)]
fn axpy<const W: usize>(y0: &[[f64; W]; 4], h: f64, k: &[[f64; W]; 4]) -> [[f64; W]; 4] {
    let mut out = [[0.0; W]; 4];
    for i in 0..4 {
        for l in 0..W {
            out[i][l] = y0[i][l] + h * k[i][l];
        }
    }
    out
}

/// The right-hand side on lane arrays.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn rhs_lanes<const W: usize, const N: usize, const DEFECTS: bool, const FAST: bool>(
    k: &LaneConsts<N>,
    ball_cos: &[f64],
    ball_sin: &[f64],
    st: &[[f64; W]; 4],
    inp: &StageIn<W>,
    beta: &[[f64; W]],
    stage: usize,
    masks: &Masks<W>,
    beyond_law: &impl BeyondElastic,
) -> [[f64; W]; 4] {
    let [x, y, vx, vy] = st;
    let (c, s) = (&inp.cos, &inp.sin);
    let mut xr = [0.0f64; W];
    let mut yr = [0.0f64; W];
    for l in 0..W {
        xr[l] = x[l] * c[l] + y[l] * s[l];
        yr[l] = y[l] * c[l] - x[l] * s[l];
    }
    let mut fx = [0.0f64; W];
    let mut fy = [0.0f64; W];
    // A lane beyond its law's elastic limit (also true for NaN) takes that law (scalar), after
    // the Hertz forces of every lane (on lane arrays, where computing a lane for nothing costs
    // nothing); a lone lane computes only the one it uses.
    let past0 = {
        let lim = k.elastic[0];
        !(x[0] * x[0] + y[0] * y[0] <= lim * lim)
    };
    if W > 1 || !past0 {
        for ((&cj, &sj), bj) in ball_cos.iter().zip(ball_sin).zip(beta) {
            let mut dd = [0.0f64; W];
            for l in 0..W {
                let mut d = xr[l] * cj + yr[l] * sj - k.clearance[l];
                if DEFECTS {
                    d -= bj[l];
                }
                dd[l] = d.max(0.0);
            }
            let q = hertz_lanes::<W, FAST>(&k.stiffness[..W], &dd);
            for l in 0..W {
                fx[l] += q[l] * cj;
                fy[l] += q[l] * sj;
            }
        }
    }
    let mut beyond = false;
    for l in 0..W {
        let lim = k.elastic[l];
        beyond |= !(x[l] * x[l] + y[l] * y[l] <= lim * lim);
    }
    if beyond {
        for l in 0..W {
            let lim = k.elastic[l];
            if !(x[l] * x[l] + y[l] * y[l] <= lim * lim) && masks.active[l] {
                (fx[l], fy[l]) = beyond_law.forces(l, xr[l], yr[l], stage, masks.defects[l]);
            }
        }
    }
    let mut out = [*vx, *vy, [0.0; W], [0.0; W]];
    for l in 0..W {
        let fxw = c[l] * fx[l] - s[l] * fy[l];
        let fyw = s[l] * fx[l] + c[l] * fy[l];
        out[2][l] = (k.force_x[l] + inp.ux[l] - k.damping[l] * vx[l] - fxw - k.support[l] * x[l])
            * k.inv_m[l];
        out[3][l] = (k.force_y[l] + inp.uy[l] - k.damping[l] * vy[l] - fyw - k.support[l] * y[l])
            * k.inv_m[l];
    }
    out
}

/// K d^{3/2} on lane arrays (d ≥ 0): K·d·√d, unless `FAST` (the AVX-512 kernel of eight lanes),
/// which replaces the square root by AVX-512's 14-bit reciprocal square root and two Newton
/// steps: K·d·(d·r), r ≈ 1/√d to about 2⁻⁵⁰ relative.
#[inline(always)]
fn hertz_lanes<const W: usize, const FAST: bool>(k: &[f64], d: &[f64; W]) -> [f64; W] {
    #[cfg(target_arch = "x86_64")]
    if FAST && W == 8 {
        let mut out = [0.0f64; W];
        // SAFETY: FAST is only instantiated from the batch's AVX-512 entry (AVX-512 F checked
        // by `Batch::with_isa`), with W = 8: the three pointers address 8 f64 each.
        unsafe { hertz8_avx512(k.as_ptr(), d.as_ptr(), out.as_mut_ptr()) };
        return out;
    }
    let mut out = [0.0f64; W];
    for l in 0..W {
        out[l] = k[l] * d[l] * d[l].sqrt();
    }
    out
}

/// The fast K d^{3/2} of eight lanes ([`hertz_lanes`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn hertz8_avx512(k: *const f64, d: *const f64, out: *mut f64) {
    use std::arch::x86_64::*;
    // SAFETY: the caller passes pointers to 8 readable (k, d) and writable (out) f64.
    unsafe {
        let dv = _mm512_loadu_pd(d);
        let kv = _mm512_loadu_pd(k);
        // r ≈ 1/√d from a floor above zero (d = 0 gives K·0·(0·r) = 0, as the exact law).
        let dt = _mm512_max_pd(dv, _mm512_set1_pd(1e-300));
        let mut r = _mm512_rsqrt14_pd(dt);
        let half = _mm512_set1_pd(0.5);
        let three_halves = _mm512_set1_pd(1.5);
        for _ in 0..2 {
            let t = _mm512_mul_pd(_mm512_mul_pd(dt, r), r);
            r = _mm512_mul_pd(r, _mm512_fnmadd_pd(half, t, three_halves));
        }
        let q = _mm512_mul_pd(_mm512_mul_pd(kv, dv), _mm512_mul_pd(dv, r));
        _mm512_storeu_pd(out, q);
    }
}

/// One RK4 step of the shaft with axial freedom (docs/model.md §7), one trajectory: the state
/// (x, y, ẋ, ẏ, z, ż) in m and m/s, each stage's cage direction and unbalance force from
/// `stages` (t, t + dt/2, t + dt) as in [`rk4_lanes`], and the force of every ball of the
/// mounting at its own contact angle ([`super::axial::Mounting::force_visit`], the force the
/// static state balances too):
///
/// M ẍ = M g + P_x + u_x − c ẋ − k_s x + F_x,  M ÿ = P_y + u_y − c ẏ − k_s y + F_y,
/// M z̈ = P_z − c ż + F_z,
///
/// F the bearing's force on the shaft. No table and no lanes: each ball costs a square root and
/// its Hertz power, at each of the stages. `betas`: the defects' extra clearance of each ball
/// position at the three stage times (None: a healthy step), as [`rk4_lanes`] takes them.
pub(crate) fn rk4_axial(
    m: &BearingModel,
    mounting: &super::axial::Mounting,
    dt: f64,
    y0: &[f64; 6],
    stages: &[StageIn<1>; 3],
    betas: Option<[&[f64]; 3]>,
) -> [f64; 6] {
    let inv_m = 1.0 / m.mass_kg;
    let c = m.total_damping_n_s_per_m;
    let ks = m.support_stiffness_n_per_m;
    let pz = m.shaft.load_z_n;
    let rhs = |k: usize, y: &[f64; 6]| {
        let inp = &stages[k];
        let [x, yy, vx, vy, z, vz] = *y;
        let beta = betas.map(|b| b[k]);
        let f = axial_force(m, mounting, [x, yy, z], inp.sin[0], inp.cos[0], beta);
        [
            vx,
            vy,
            (m.force_x_n + inp.ux[0] - c * vx - ks * x + f[0]) * inv_m,
            (m.force_y_n + inp.uy[0] - c * vy - ks * yy + f[1]) * inv_m,
            vz,
            (pz - c * vz + f[2]) * inv_m,
        ]
    };
    // Classical RK4, the stages at t, t + dt/2 (twice) and t + dt.
    let half = 0.5 * dt;
    let axpy = |h: f64, k: &[f64; 6]| -> [f64; 6] { std::array::from_fn(|i| y0[i] + h * k[i]) };
    let k1 = rhs(0, y0);
    let k2 = rhs(1, &axpy(half, &k1));
    let k3 = rhs(1, &axpy(half, &k2));
    let k4 = rhs(2, &axpy(dt, &k3));
    let sixth = dt / 6.0;
    std::array::from_fn(|i| y0[i] + sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]))
}

/// The force of `mounting`'s balls on the shaft at displacement `u` (x, y, z), N, with the cage
/// at the angle whose sine and cosine are given: [`super::axial::Mounting::force_visit`]'s
/// force of massless balls, without trigonometry. Ball j's direction is the model's fixed
/// (cos φ_j, sin φ_j) turned by the cage; the centre line s = (s_r, s_a) gives cos α = s_r/|s|
/// and sin α = s_a/|s|, δ_n = |s| − A and Q = K_n δ_n^{3/2}. A defect's extra clearance β_j at
/// ball position j (`beta`) lowers the radial approach of that position's balls in every row,
/// as the held law's d = u_r − c − β_j does (a pair's rows share one axial station).
#[inline]
pub(crate) fn axial_force(
    m: &BearingModel,
    mounting: &super::axial::Mounting,
    u: [f64; 3],
    sin: f64,
    cos: f64,
    beta: Option<&[f64]>,
) -> [f64; 3] {
    let race = &mounting.race;
    let a = race.centre_distance_m;
    let sr0 = a * race.free_contact_angle_rad.cos();
    let kn = race.normal_stiffness_n_per_m1_5;
    let mut f = [0.0; 3];
    for (j, (&bc, &bs)) in m.ball_cos.iter().zip(&m.ball_sin).enumerate() {
        let cj = cos * bc - sin * bs;
        let sj = sin * bc + cos * bs;
        let sr = sr0 + u[0] * cj + u[1] * sj - beta.map_or(0.0, |b| b[j]);
        for row in &mounting.rows {
            let sa = race.axial_offset_m + row.preset_m + row.direction * u[2];
            let len = (sr * sr + sa * sa).sqrt();
            let dn = len - a;
            if dn > 0.0 {
                let q_over_len = kn * dn * dn.sqrt() / len;
                f[0] -= q_over_len * sr * cj;
                f[1] -= q_over_len * sr * sj;
                f[2] -= row.direction * q_over_len * sa;
            }
        }
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    /// The step's trigonometry-free force is the static solution's (`force_visit`) to 1e-12 of
    /// its size, for the single bearing and the preloaded pair, over displacements up to 20 µm
    /// and cage angles all round.
    #[test]
    fn the_steps_axial_force_is_the_static_solutions() {
        for (preset, sets) in [
            ("7205-b-steel", vec![]),
            ("7205-b-pair", vec!["shaft.preload_n=400".to_string()]),
        ] {
            let s = Scenario::from_preset(preset, &sets).expect("preset");
            let m = BearingModel::new(&s.assembly).expect("model");
            let mounting = &m.axial.as_ref().expect("axial").mounting;
            for k in 0..50 {
                let t = k as f64;
                let u = [
                    20e-6 * (0.37 * t).sin(),
                    20e-6 * (0.71 * t).cos(),
                    15e-6 * (0.53 * t).sin(),
                ];
                let cage = 0.9 * t;
                let want = mounting.force_visit(u, cage, |_, _, _| {});
                let got = axial_force(&m, mounting, u, cage.sin(), cage.cos(), None);
                let size = want.iter().map(|v| v.abs()).fold(1e-3, f64::max);
                for d in 0..3 {
                    assert!(
                        (got[d] - want[d]).abs() < 1e-12 * size,
                        "{preset} at {u:?}, cage {cage}: {got:?} against {want:?}"
                    );
                }
            }
        }
    }

    /// At the held axial position the free model's radial force is the held law's (the radial
    /// law tabulated at that z, 4096 points from its onset: linear interpolation of a
    /// δ^{3/2} law is good to about 1e-5 here), so the two models part only where z moves.
    #[test]
    fn at_the_held_z_the_radial_force_is_the_held_laws() {
        let s = Scenario::from_preset("7205-b-steel", &[]).expect("preset");
        let m = BearingModel::new(&s.assembly).expect("model");
        let a = m.axial.as_ref().expect("axial");
        let [xs, ys, zs] = a.state.displacement_m;
        for k in 0..20 {
            let t = k as f64;
            let (x, y) = (xs + 2e-6 * (0.9 * t).sin(), ys + 2e-6 * (1.3 * t).cos());
            let cage = 0.41 * t;
            let (held, _) = m.restoring_force_and_stiffness(x, y, cage);
            let free = axial_force(&m, &a.mounting, [x, y, zs], cage.sin(), cage.cos(), None);
            let size = held[0].hypot(held[1]);
            for d in 0..2 {
                assert!(
                    (held[d] + free[d]).abs() < 1e-5 * size,
                    "at ({x:e}, {y:e}): held {held:?}, free {free:?}"
                );
            }
            // A defect's extra clearance at two ball positions (3 and 1 µm: a pit under the
            // most loaded balls) takes the same load off both models.
            let mut beta = vec![0.0; m.ball_count];
            beta[k % m.ball_count] = 3e-6;
            beta[(k + 1) % m.ball_count] = 1e-6;
            let mut held = [0.0; 2];
            for j in 0..m.ball_count {
                let (sn, cs) =
                    (cage + std::f64::consts::TAU * j as f64 / m.ball_count as f64).sin_cos();
                let q = m.law.load_n(x * cs + y * sn - m.clearance_m - beta[j]);
                held[0] += q * cs;
                held[1] += q * sn;
            }
            let free = axial_force(
                &m,
                &a.mounting,
                [x, y, zs],
                cage.sin(),
                cage.cos(),
                Some(&beta),
            );
            let healthy = axial_force(&m, &a.mounting, [x, y, zs], cage.sin(), cage.cos(), None);
            assert!(
                (healthy[0] - free[0]).hypot(healthy[1] - free[1]) > 1e-3 * size,
                "the pit changes the force"
            );
            for d in 0..2 {
                assert!(
                    (held[d] + free[d]).abs() < 1e-5 * size,
                    "with a pit at ({x:e}, {y:e}): held {held:?}, free {free:?}"
                );
            }
        }
    }
}
