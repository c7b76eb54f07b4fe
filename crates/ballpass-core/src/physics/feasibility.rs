//! Whether a model can run: its static load within the contact model's limit, and an RK4 step
//! that resolves its fastest linearised mode. [`crate::scenario`]'s validation calls [`check`]
//! and maps the typed errors to the keys that set them.

use super::PhysicsError;
use super::modal::{BallPassRange, ModalPoint, analyse_at, scan_ball_pass};
use super::model::BearingModel;

/// The largest time step allowed, as a fraction of the shortest linearised natural period.
/// RK4 is stable for ω·dt < 2.8 (period/dt > 2.2); 20 steps a period keeps its amplitude error
/// per period below about 0.05 % (the error of RK4 per period scales as (ω dt)^4 / 120 · 2π).
pub const STEPS_PER_PERIOD_MIN: f64 = 20.0;

/// Steps a period of the stiffest contact state (half the balls at the deflection limit) must
/// have at least: a transient state, so fewer than for the static modes, but well inside RK4's
/// stability limit (ω dt < 2.8, i.e. 2.2 steps a period).
pub const STEPS_AT_LIMIT_MIN: f64 = 10.0;

/// The static analysis (reused by the caller: the equilibrium with a ball at the bottom and the
/// ranges over a ball pass) if the model is feasible, else [`PhysicsError::Overload`], [`PhysicsError::TimeStepTooCoarse`] or
/// [`PhysicsError::Model`] (a quantity that is not finite: a step that cannot be checked is not
/// accepted).
///
/// The step must resolve the fastest rate of the linearised system M s² + c s + k = 0 of each
/// mode (c = c + c_s): |s| = ω for an underdamped mode, (c + √(c² − 4Mk))/(2M) for an
/// overdamped one (c/M without stiffness), with [`STEPS_PER_PERIOD_MIN`] steps per 2π/|s|. For
/// light damping this is 20 steps per natural period; for heavy damping it keeps c·dt/M
/// within RK4's stability interval (|λ dt| < 2.79 on the negative real axis) with a margin of
/// 9. The tangent stiffness is the contact law's own (Hertz or elasto-plastic) and the support
/// spring's.
pub fn check(model: &BearingModel) -> Result<Feasible, PhysicsError> {
    let p = analyse_at(model, 0.0)?;
    // The static load within the contact model's limit wherever the balls are (with few balls
    // or a clearance the worst position is neither a ball under the load nor the load between
    // two balls).
    let range = scan_ball_pass(model, &p)?;
    check_defects(model, &p)?;
    let m = model.mass_kg;
    let c = model.total_damping_n_s_per_m;
    let mut fastest = 0.0f64;
    let mut damping_limited = false;
    for mode in &p.modes {
        let w = std::f64::consts::TAU * mode.frequency_hz;
        let k = w * w * m;
        let disc = c * c - 4.0 * m * k;
        let (rate, by_damping) = if disc < 0.0 {
            (w, false)
        } else {
            ((c + disc.sqrt()) / (2.0 * m), true)
        };
        if rate > fastest || rate.is_nan() {
            fastest = rate;
            damping_limited = by_damping;
        }
    }
    if !fastest.is_finite() {
        return Err(PhysicsError::Model(format!(
            "the linearised dynamics are not finite (mass {m:e} kg, damping {c:e} N·s/m, \
             frequencies {:e} and {:e} Hz): the time step cannot be checked",
            p.modes[0].frequency_hz, p.modes[1].frequency_hz
        )));
    }
    if fastest > 0.0 {
        let period_s = std::f64::consts::TAU / fastest;
        let max_s = period_s / STEPS_PER_PERIOD_MIN;
        if !(model.time_step_s <= max_s) {
            return Err(PhysicsError::TimeStepTooCoarse {
                time_step_s: model.time_step_s,
                max_s,
                period_s,
                natural_frequency_hz: fastest / std::f64::consts::TAU,
                steps_per_period: STEPS_PER_PERIOD_MIN,
                damping_limited,
            });
        }
    }
    // Impacts (a shaft rattling in a clearance, a ball leaving a defect) load the contacts far
    // beyond the static state: the step must also resolve the stiffest the contacts can get,
    // half the balls at the deflection limit (Σ cos² over a loaded half is Z/4), with
    // STEPS_AT_LIMIT_MIN steps a period.
    let k_limit = 0.25 * model.ball_count as f64 * model.law.slope_n_per_m(model.max_deflection_m)
        + model.support_stiffness_n_per_m;
    let w = (k_limit / m).sqrt();
    if w.is_finite() && w > 0.0 {
        let max_s = std::f64::consts::TAU / w / STEPS_AT_LIMIT_MIN;
        if !(model.time_step_s <= max_s) {
            return Err(PhysicsError::TimeStepTooCoarse {
                time_step_s: model.time_step_s,
                max_s,
                period_s: std::f64::consts::TAU / w,
                natural_frequency_hz: w / std::f64::consts::TAU,
                steps_per_period: STEPS_AT_LIMIT_MIN,
                damping_limited: false,
            });
        }
    }
    Ok(Feasible {
        equilibrium: p,
        range,
    })
}

/// A feasible model's static analysis, for reuse.
#[derive(Debug, Clone, PartialEq)]
pub struct Feasible {
    /// The static equilibrium with a ball at the bottom and the linearised dynamics there.
    pub equilibrium: ModalPoint,
    /// The natural frequencies' ranges over a ball pass.
    pub range: BallPassRange,
}

/// A defect must not overload the bearing when it is under the most loaded ball: the worst
/// static case of a localised defect (the balls that carry the load lose the one in the pit).
/// Each defect's effective depth is put under the most loaded ball of the nominal equilibrium;
/// the other balls must then hold the load within the contact model's limit.
fn check_defects(model: &BearingModel, nominal: &ModalPoint) -> Result<(), PhysicsError> {
    let Some(most) = nominal.most_loaded_ball else {
        return Ok(());
    };
    if model.defects.is_empty() {
        return Ok(());
    }
    // The most loaded ball's index at cage angle 0 (ball j at 2πj/Z).
    let z = model.ball_count;
    let j = ((most.angle_rad / std::f64::consts::TAU * z as f64).round() as usize) % z;
    for (i, d) in model.defects.iter().enumerate() {
        let depth = d.outer_depth_m.max(d.inner_depth_m);
        if !(depth > 0.0) {
            continue;
        }
        let mut beta = vec![0.0; z];
        beta[j] = depth;
        let worst = match super::modal::loaded_deflection_with(model, 0.0, &beta) {
            Ok(w) => w,
            Err(PhysicsError::Overload { .. }) => f64::INFINITY,
            Err(e) => return Err(e),
        };
        if worst > model.max_deflection_m {
            return Err(PhysicsError::DefectOverload {
                defect: i,
                depth_m: depth,
                deflection_m: worst,
                max_deflection_m: model.max_deflection_m,
            });
        }
    }
    Ok(())
}

/// Steps a period of the fastest excitation must have at least: the ball pass (the varying
/// compliance) and each defect's passing, as for a natural period.
pub const STEPS_PER_EXCITATION_MIN: f64 = STEPS_PER_PERIOD_MIN;

/// Steps a defect's passage must span at least, so that the RK4 stages see it.
pub const STEPS_PER_DEFECT_MIN: f64 = 2.0;

/// Whether the model's step resolves what the bearing's rotation excites at shaft speed `rpm`:
/// the ball-pass frequency Z·f_cage (the contact geometry's period), each defect's passing
/// frequency (BPFO for an outer-race defect turning with the outer race, BPFI for an inner-race
/// one, 2·BSF for a ball's) with [`STEPS_PER_EXCITATION_MIN`] steps per period, and each
/// defect's passage (its width over the relative speed) with [`STEPS_PER_DEFECT_MIN`] steps.
/// No equilibrium is solved: the app checks every new target speed with it.
pub fn check_speed(model: &BearingModel, rpm: f64) -> Result<(), PhysicsError> {
    use crate::bearing::DefectKind;
    let f = model.kinematics.frequencies(rpm, model.outer_rpm());
    let mut fastest = (f.bpf_hz, "the ball pass frequency");
    let dt = model.time_step_s;
    for d in &model.defects {
        let (freq, what, rel_speed_rad_s) = match d.kind {
            DefectKind::Outer => (
                f.bpfo_hz,
                "an outer-race defect's BPFO",
                std::f64::consts::TAU * (f.ftf_hz - model.outer_rpm() / 60.0).abs(),
            ),
            DefectKind::Inner => (
                f.bpfi_hz,
                "an inner-race defect's BPFI",
                std::f64::consts::TAU * (f.shaft_hz - f.ftf_hz).abs(),
            ),
            DefectKind::Ball => (
                2.0 * f.bsf_hz,
                "a ball defect's 2·BSF",
                std::f64::consts::TAU * f.bsf_hz,
            ),
        };
        if freq > fastest.0 {
            fastest = (freq, what);
        }
        if rel_speed_rad_s > 0.0 {
            let passage_s = 2.0 * d.half_width_rad / rel_speed_rad_s;
            if passage_s < STEPS_PER_DEFECT_MIN * dt {
                return Err(PhysicsError::StepTooCoarseForSpeed {
                    rpm,
                    time_step_s: dt,
                    max_s: passage_s / STEPS_PER_DEFECT_MIN,
                    excitation_hz: 1.0 / passage_s,
                    what: "a defect's passage under a ball",
                });
            }
        }
    }
    check_unbalance(model, rpm)?;
    if fastest.0 > 0.0 {
        let max_s = 1.0 / (STEPS_PER_EXCITATION_MIN * fastest.0);
        if !(dt <= max_s) {
            return Err(PhysicsError::StepTooCoarseForSpeed {
                rpm,
                time_step_s: dt,
                max_s,
                excitation_hz: fastest.0,
                what: fastest.1,
            });
        }
    }
    Ok(())
}

/// The unbalance's quasi-static check at a speed: the static load plus the unbalance force m e ω²
/// in the worst direction (along the static load) must leave every ball within the contact
/// model's deflection limit. A dynamic amplification near a resonance is not included: the run
/// itself reports a divergence then, with the keys to change.
pub fn check_unbalance(model: &BearingModel, rpm: f64) -> Result<(), PhysicsError> {
    let me = model.shaft.unbalance_kg_m;
    if me == 0.0 {
        return Ok(());
    }
    let w = rpm * std::f64::consts::TAU / 60.0;
    let force_n = me * w * w;
    let (fx, fy) = (model.force_x_n, model.force_y_n);
    let f = (fx * fx + fy * fy).sqrt();
    let (ux, uy) = if f > 0.0 {
        (fx / f, fy / f)
    } else {
        (1.0, 0.0)
    };
    let mut worst = model.clone();
    worst.force_x_n += force_n * ux;
    worst.force_y_n += force_n * uy;
    let deflection = match super::modal::loaded_deflection_with(&worst, 0.0, &[]) {
        Ok(d) => d,
        Err(PhysicsError::Overload { .. } | PhysicsError::NoEquilibrium(_)) => f64::INFINITY,
        Err(e) => return Err(e),
    };
    if deflection <= model.max_deflection_m {
        Ok(())
    } else {
        Err(PhysicsError::UnbalanceOverload {
            rpm,
            force_n,
            deflection_um: deflection * 1e6,
            limit_um: model.max_deflection_m * 1e6,
        })
    }
}
