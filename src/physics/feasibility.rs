//! Whether a model can run: its static load within the contact model's limit, and an RK4 step
//! that resolves its fastest linearised mode. [`crate::scenario`]'s validation calls [`check`]
//! and maps the typed errors to the keys that set them.

use super::PhysicsError;
use super::modal::{ModalPoint, analyse_at};
use super::model::BearingModel;

/// The largest time step allowed, as a fraction of the shortest linearised natural period.
/// RK4 is stable for ω·dt < 2.8 (period/dt > 2.2); 20 steps a period keeps its amplitude error
/// per period below about 0.05 % (the error of RK4 per period scales as (ω dt)^4 / 120 · 2π).
pub const STEPS_PER_PERIOD_MIN: f64 = 20.0;

/// The static equilibrium with a ball at the bottom (reused by the caller) if the model is
/// feasible, else [`PhysicsError::Overload`] or [`PhysicsError::TimeStepTooCoarse`].
pub fn check(model: &BearingModel) -> Result<ModalPoint, PhysicsError> {
    let p = analyse_at(model, 0.0)?;
    let f_max_hz = p.natural_frequencies_hz.x.max(p.natural_frequencies_hz.y);
    if f_max_hz > 0.0 {
        let period_s = 1.0 / f_max_hz;
        let max_s = period_s / STEPS_PER_PERIOD_MIN;
        if model.time_step_s > max_s {
            return Err(PhysicsError::TimeStepTooCoarse {
                time_step_s: model.time_step_s,
                max_s,
                period_s,
                natural_frequency_hz: f_max_hz,
                steps_per_period: STEPS_PER_PERIOD_MIN,
            });
        }
    }
    Ok(p)
}
