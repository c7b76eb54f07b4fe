//! Poincaré sections of the shaft's motion, their periodicity, and the largest Lyapunov exponent.
//!
//! The model is a parametrically excited oscillator: the contact stiffness varies with the cage
//! angle, with the period of one ball spacing, T = 1/BPF (the varying-compliance period; Fukata
//! et al. 1985, Mevel & Guyader 1993). A stroboscopic section samples the state (x, y, ẋ, ẏ)
//! once per T (or once per shaft revolution, the period of an unbalance force). A steady
//! period-n motion gives n points; quasi-periodic motion fills closed curves; chaos fills a
//! fractal set.
//!
//! * **Sampling.** The fixed RK4 step does not divide T: each sample is interpolated between
//!   the two steps around its time, x and y by the cubic Hermite polynomial through their values
//!   and slopes (ẋ, ẏ; error O(dt⁴)), ẋ and ẏ linearly.
//! * **Periodicity** (the criterion used everywhere in ballpass): with A the larger
//!   peak-to-peak displacement (x or y) over the sampled run, the motion is period-n for the
//!   smallest n ≤ [`MAX_PERIOD`] such that every section point returns within
//!   [`PERIOD_TOLERANCE`]·A of itself after n samples, |p_{k+n} − p_k| ≤ 10⁻³ A for all k (in
//!   the (x, y) plane), with at least three repeats sampled (n ≤ points/3). Otherwise it is chaotic when the largest Lyapunov exponent λ₁ exceeds
//!   [`CHAOS_THRESHOLD_PER_PERIOD`]/T on both halves of the run, "converging" when λ₁ is below
//!   minus that (contracting: an orbit of a longer period, or a run not yet settled), and
//!   quasi-periodic in between (λ₁ ≈ 0: a torus). Without λ₁ (not computed) such motion is
//!   "aperiodic".
//! * **Largest Lyapunov exponent** by Benettin et al. (1980)'s two-trajectory method: a copy of
//!   the trajectory displaced by d₀ = 10⁻¹¹ m (along x) is stepped beside it (the two are two
//!   lanes of one batched run, so they see the same cage angles); once per period T their
//!   separation d in (x, y, ẋ/ω, ẏ/ω) (ω = 2π/T) is measured, ln(d/d₀) accumulated, and the copy
//!   moved back to distance d₀ along the separation. λ₁ = Σ ln(d/d₀) / (k T); the running
//!   estimate after each period is kept, to show its convergence.

use std::f64::consts::TAU;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use serde::Serialize;

use super::{AnalysisError, check_cancel, steps_for};
use crate::physics::batch::Batch;
use crate::physics::{BearingModel, Simulation};

/// The longest period the classification looks for, in samples.
pub const MAX_PERIOD: usize = 16;
/// How close (relative to the peak-to-peak displacement) a point must return to count as
/// periodic: 10⁻³, far above the interpolation error (~10⁻⁹) and far below the spacing of
/// distinct points of a period-n orbit or the scatter of quasi-periodic and chaotic sections.
pub const PERIOD_TOLERANCE: f64 = 1e-3;
/// λ₁ T above which aperiodic motion is called chaotic: separations growing by more than 1 % per
/// excitation period on average. A torus has λ₁ = 0; the finite-time estimate of a
/// quasi-periodic run of a few hundred periods stays below about 10⁻³ per period.
pub const CHAOS_THRESHOLD_PER_PERIOD: f64 = 0.01;
/// Initial separation of Benettin's copy, m.
pub const LYAPUNOV_SEPARATION_M: f64 = 1e-11;

/// What one sample per period is taken of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Strobe {
    /// Once per ball pass (1/BPF): the varying-compliance period.
    BallPass,
    /// Once per shaft revolution (the unbalance force's period).
    Shaft,
}

/// A periodicity class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(tag = "class", content = "n", rename_all = "kebab-case")]
pub enum Periodicity {
    /// Period-n: n distinct section points.
    Period(usize),
    /// Not periodic within [`MAX_PERIOD`], λ₁ ≈ 0.
    QuasiPeriodic,
    /// Not periodic, λ₁ > 0.
    Chaotic,
    /// Not periodic within [`MAX_PERIOD`] but contracting (λ₁ T below minus the chaos
    /// threshold): a stable orbit of a longer period, or a run not yet settled (a longer
    /// transient tells which).
    Converging,
    /// Not periodic, λ₁ not computed.
    Aperiodic,
}

impl Periodicity {
    /// "period-2", "quasi-periodic", "chaotic", "aperiodic".
    pub fn label(&self) -> String {
        match self {
            Periodicity::Period(n) => format!("period-{n}"),
            Periodicity::QuasiPeriodic => "quasi-periodic".into(),
            Periodicity::Chaotic => "chaotic".into(),
            Periodicity::Converging => "converging".into(),
            Periodicity::Aperiodic => "aperiodic".into(),
        }
    }

    /// A small integer for maps: n for period-n, 0 quasi-periodic, −1 chaotic, −2 aperiodic.
    pub fn code(&self) -> i32 {
        match self {
            Periodicity::Period(n) => *n as i32,
            Periodicity::QuasiPeriodic => 0,
            Periodicity::Chaotic => -1,
            Periodicity::Converging => -3,
            Periodicity::Aperiodic => -2,
        }
    }
}

/// Settings of a section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionConfig {
    /// Section points kept (after the transient).
    pub periods: usize,
    /// Time run before the first point, s.
    pub transient_s: f64,
    /// The strobe.
    pub strobe: Strobe,
    /// Whether to compute λ₁ (twice the work).
    pub lyapunov: bool,
}

impl Default for SectionConfig {
    fn default() -> Self {
        Self {
            periods: 200,
            transient_s: 1.0,
            strobe: Strobe::BallPass,
            lyapunov: true,
        }
    }
}

/// The largest Lyapunov exponent and its convergence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Lyapunov {
    /// λ₁ over the whole run, 1/s.
    pub exponent_per_s: f64,
    /// λ₁ T, per excitation period.
    pub per_period: f64,
    /// λ₁ over the second half of the run only, 1/s.
    pub second_half_per_s: f64,
    /// The running estimate after each period, 1/s.
    pub running_per_s: Vec<f64>,
}

/// A Poincaré section.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Section {
    /// Shaft speed, rpm.
    pub rpm: f64,
    /// The strobe and its period, s.
    pub strobe: Strobe,
    /// Sampling period T, s.
    pub period_s: f64,
    /// The points (x, y, ẋ, ẏ), m and m/s.
    pub points: Vec<[f64; 4]>,
    /// Peak-to-peak displacement over the sampled run, x and y, m.
    pub peak_to_peak_m: [f64; 2],
    /// The classification.
    pub periodicity: Periodicity,
    /// λ₁, when computed.
    pub lyapunov: Option<Lyapunov>,
}

/// Longest default transient, s.
pub const MAX_DEFAULT_TRANSIENT_S: f64 = 20.0;

/// A transient long enough for the free vibration to have decayed below the periodicity
/// tolerance: eight amplitude time constants 2M/c (e⁻⁸ ≈ 3·10⁻⁴ < 10⁻³), at least 0.5 s, at
/// most [`MAX_DEFAULT_TRANSIENT_S`] (an undamped model never settles), s.
pub fn default_transient_s(model: &BearingModel) -> f64 {
    let tau = 2.0 * model.mass_kg / model.total_damping_n_s_per_m;
    (8.0 * tau).clamp(0.5, MAX_DEFAULT_TRANSIENT_S)
}

/// The sampling period of `strobe` at the simulation's speed, s.
pub fn strobe_period_s(
    model: &BearingModel,
    rpm: f64,
    strobe: Strobe,
) -> Result<f64, AnalysisError> {
    let f = model.kinematics.frequencies(rpm, model.outer_rpm());
    let hz = match strobe {
        Strobe::BallPass => f.bpf_hz,
        Strobe::Shaft => f.shaft_hz,
    };
    if !(hz > 0.0 && hz.is_finite()) {
        return Err(AnalysisError::Invalid(format!(
            "no excitation period at {rpm} rpm: a section needs a turning shaft"
        )));
    }
    Ok(1.0 / hz)
}

/// The section of the steady motion of `model` at `rpm`, from the static equilibrium.
pub fn section(
    model: &Arc<BearingModel>,
    rpm: f64,
    cfg: &SectionConfig,
    cancel: Option<&AtomicBool>,
) -> Result<Section, AnalysisError> {
    let sim = super::start_at_equilibrium(model, rpm)?;
    Ok(section_from(sim, cfg, cancel)?.0)
}

/// The section of a simulation's motion from where it is (a continuation passes the end of
/// one parameter value on to the next), and the simulation where it ended.
pub fn section_from(
    mut sim: Simulation,
    cfg: &SectionConfig,
    cancel: Option<&AtomicBool>,
) -> Result<(Section, Simulation), AnalysisError> {
    if cfg.periods < 2 {
        return Err(AnalysisError::Invalid(format!(
            "{} section points: at least 2",
            cfg.periods
        )));
    }
    let model = Arc::clone(sim.model());
    let rpm = sim.target_shaft_speed_rpm();
    let dt = model.time_step_s;
    let period_s = strobe_period_s(&model, rpm, cfg.strobe)?;
    if period_s < 4.0 * dt {
        return Err(AnalysisError::Invalid(format!(
            "the sampling period {period_s:e} s is under four time steps ({dt:e} s)"
        )));
    }
    // The transient, on one lane.
    super::settle(&mut sim, cfg.transient_s, cancel)?;
    let omega = TAU / period_s;
    let mut lanes = vec![sim.clone()];
    if cfg.lyapunov {
        let mut copy = sim.clone();
        let mut st = copy.state();
        st[0] += LYAPUNOV_SEPARATION_M;
        copy.set_state(st);
        lanes.push(copy);
    }
    let width = lanes.len();
    let mut batch = Batch::new(lanes, width).map_err(AnalysisError::Physics)?;
    batch.set_fast(true);
    let per_segment = steps_for(period_s, dt).max(1);
    let mut points: Vec<[f64; 4]> = Vec::with_capacity(cfg.periods);
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    // The samples are taken at a fixed phase of the excitation (the cage, or the shaft, at a
    // whole ball spacing, or turn, from its zero), so that sections of different runs and
    // parameter values are comparable: the first at `offset_s` from now, then every T.
    let angles = sim.angles();
    let speeds = sim.speeds_rad_s();
    let (angle, spacing, w) = match cfg.strobe {
        Strobe::BallPass => (
            angles.cage_rad - angles.outer_rad,
            TAU / model.ball_count as f64,
            speeds.cage_rad - speeds.outer_rad,
        ),
        Strobe::Shaft => (angles.shaft_rad, TAU, speeds.shaft_rad),
    };
    let offset_s = if w > 0.0 {
        (spacing - angle.rem_euclid(spacing)).rem_euclid(spacing) / w
    } else {
        0.0
    };
    // Times are counted in steps from the start of sampling, to keep them exact.
    let mut step_index: u64 = 0;
    let mut next_k: u64 = 0;
    let mut prev = sim.state();
    let mut ln_sum = 0.0;
    let mut running = Vec::new();
    let mut half_sum = 0.0;
    let mut half_count = 0usize;
    let max_segments = (cfg.periods as f64 * period_s / (per_segment as f64 * dt)).ceil() as usize
        + cfg.periods
        + 2;
    let mut segments = 0;
    while points.len() < cfg.periods {
        check_cancel(cancel)?;
        segments += 1;
        if segments > max_segments {
            return Err(AnalysisError::Invalid(
                "the section did not fill (the sampling fell behind the steps)".into(),
            ));
        }
        batch
            .run(per_segment, |states| {
                let cur = states[0];
                step_index += 1;
                for i in 0..2 {
                    lo[i] = lo[i].min(cur[i]);
                    hi[i] = hi[i].max(cur[i]);
                }
                let t1 = step_index as f64 * dt;
                let tk = offset_s + next_k as f64 * period_s;
                if t1 >= tk && t1 - dt <= tk && points.len() < cfg.periods {
                    let theta = 1.0 - (t1 - tk) / dt;
                    points.push(interpolate(&prev, &cur, theta, dt));
                    next_k += 1;
                }
                prev = cur;
                true
            })
            .map_err(|e| AnalysisError::Physics(e.error))?;
        if cfg.lyapunov {
            let base = batch.lanes()[0].state();
            let copy = batch.lanes()[1].state();
            let delta = [
                copy[0] - base[0],
                copy[1] - base[1],
                (copy[2] - base[2]) / omega,
                (copy[3] - base[3]) / omega,
            ];
            let d = delta.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(d > 0.0 && d.is_finite()) {
                // The copy fell onto the trajectory (rounding): restart it at d₀.
                let mut st = base;
                st[0] += LYAPUNOV_SEPARATION_M;
                batch.lane_mut(1).set_state(st);
                running.push(running.last().copied().unwrap_or(0.0));
                continue;
            }
            let g = (d / LYAPUNOV_SEPARATION_M).ln();
            ln_sum += g;
            let elapsed = running.len() as f64 + 1.0;
            let seg_s = per_segment as f64 * dt;
            running.push(ln_sum / (elapsed * seg_s));
            if points.len() * 2 >= cfg.periods {
                half_sum += g;
                half_count += 1;
            }
            let k = LYAPUNOV_SEPARATION_M / d;
            batch.lane_mut(1).set_state([
                base[0] + delta[0] * k,
                base[1] + delta[1] * k,
                base[2] + delta[2] * k * omega,
                base[3] + delta[3] * k * omega,
            ]);
        }
    }
    let end = batch.lanes()[0].clone();
    let peak_to_peak_m = [hi[0] - lo[0], hi[1] - lo[1]];
    let seg_s = per_segment as f64 * dt;
    let lyapunov = cfg.lyapunov.then(|| {
        let exponent_per_s = running.last().copied().unwrap_or(0.0);
        Lyapunov {
            exponent_per_s,
            per_period: exponent_per_s * period_s,
            second_half_per_s: if half_count > 0 {
                half_sum / (half_count as f64 * seg_s)
            } else {
                exponent_per_s
            },
            running_per_s: running,
        }
    });
    let periodicity = classify(&points, peak_to_peak_m, period_s, lyapunov.as_ref());
    Ok((
        Section {
            rpm,
            strobe: cfg.strobe,
            period_s,
            points,
            peak_to_peak_m,
            periodicity,
            lyapunov,
        },
        end,
    ))
}

/// The state at θ ∈ [0, 1] of the step from `a` to `b` (length `dt`): cubic Hermite for x and
/// y, linear for the velocities.
pub fn interpolate(a: &[f64; 4], b: &[f64; 4], theta: f64, dt: f64) -> [f64; 4] {
    let t = theta.clamp(0.0, 1.0);
    let t2 = t * t;
    let t3 = t2 * t;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + t;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    let pos = |i: usize| h00 * a[i] + h10 * dt * a[i + 2] + h01 * b[i] + h11 * dt * b[i + 2];
    [
        pos(0),
        pos(1),
        a[2] + t * (b[2] - a[2]),
        a[3] + t * (b[3] - a[3]),
    ]
}

/// The classification of the module's docs.
pub fn classify(
    points: &[[f64; 4]],
    peak_to_peak_m: [f64; 2],
    period_s: f64,
    lyapunov: Option<&Lyapunov>,
) -> Periodicity {
    let scale = peak_to_peak_m[0].max(peak_to_peak_m[1]).max(1e-15);
    let tol = PERIOD_TOLERANCE * scale;
    // Period n is accepted only when at least two whole repeats are compared (3n points).
    for n in 1..=MAX_PERIOD.min(points.len() / 3) {
        let returns = points.windows(n + 1).all(|w| {
            let (a, b) = (w[0], w[n]);
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt() <= tol
        });
        if returns {
            return Periodicity::Period(n);
        }
    }
    match lyapunov {
        None => Periodicity::Aperiodic,
        Some(l) => {
            let thr = CHAOS_THRESHOLD_PER_PERIOD / period_s;
            if l.exponent_per_s > thr && l.second_half_per_s > thr {
                Periodicity::Chaotic
            } else if l.exponent_per_s < -thr {
                Periodicity::Converging
            } else {
                Periodicity::QuasiPeriodic
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(f: impl Fn(usize) -> [f64; 2], n: usize) -> Vec<[f64; 4]> {
        (0..n)
            .map(|k| {
                let [x, y] = f(k);
                [x, y, 0.0, 0.0]
            })
            .collect()
    }

    /// The criterion on synthetic sections: a fixed point is period-1, alternating points
    /// period-2, a cycle of three period-3; an irrational rotation (a torus) is quasi-periodic
    /// with λ₁ = 0 and chaotic with λ₁ T = 0.1.
    #[test]
    fn classification_of_synthetic_sections() {
        let a = [1e-6, 1e-6];
        assert_eq!(
            classify(&pts(|_| [1.0, 2.0], 50), a, 1e-3, None),
            Periodicity::Period(1)
        );
        assert_eq!(
            classify(&pts(|k| [(k % 2) as f64 * 1e-7, 0.0], 50), a, 1e-3, None),
            Periodicity::Period(2)
        );
        assert_eq!(
            classify(&pts(|k| [(k % 3) as f64 * 1e-7, 0.0], 50), a, 1e-3, None),
            Periodicity::Period(3)
        );
        let torus = pts(
            |k| {
                let p = k as f64 * 2.0f64.sqrt();
                [1e-7 * p.cos(), 1e-7 * p.sin()]
            },
            200,
        );
        assert_eq!(classify(&torus, a, 1e-3, None), Periodicity::Aperiodic);
        let l = |v: f64| Lyapunov {
            exponent_per_s: v,
            per_period: v * 1e-3,
            second_half_per_s: v,
            running_per_s: vec![],
        };
        assert_eq!(
            classify(&torus, a, 1e-3, Some(&l(0.0))),
            Periodicity::QuasiPeriodic
        );
        assert_eq!(
            classify(&torus, a, 1e-3, Some(&l(100.0))),
            Periodicity::Chaotic
        );
        assert_eq!(
            classify(&torus, a, 1e-3, Some(&l(-100.0))),
            Periodicity::Converging
        );
    }

    /// Hermite interpolation is exact for a cubic x(t) with its derivative as the velocity.
    #[test]
    fn hermite_is_exact_on_a_cubic() {
        let x = |t: f64| 1.0 + 2.0 * t - 3.0 * t * t + 0.5 * t * t * t;
        let v = |t: f64| 2.0 - 6.0 * t + 1.5 * t * t;
        let (t0, dt) = (0.3, 0.2);
        let a = [x(t0), 0.0, v(t0), 0.0];
        let b = [x(t0 + dt), 0.0, v(t0 + dt), 0.0];
        let p = interpolate(&a, &b, 0.37, dt);
        assert!((p[0] - x(t0 + 0.37 * dt)).abs() < 1e-14, "{}", p[0]);
    }
}
