//! The numeric core: contact mechanics, kinematics and the shaft's equations of motion.
//!
//! Knows nothing of rendering or UI. Every formula names its source in its module's docs.

pub mod defect;
pub mod dynamics;
pub mod elliptic;
pub mod hertz;
pub mod kinematics;
pub mod law;
pub mod modal;
pub mod model;
pub mod plastic;

/// Work counters: how many bearing models were built and static equilibria solved since the
/// program started (all threads). The controller benchmark reads them to count the work a UI
/// frame causes.
pub mod counters {
    use std::sync::atomic::{AtomicU64, Ordering};

    /// Bearing models built.
    pub static MODEL_BUILDS: AtomicU64 = AtomicU64::new(0);
    /// Static equilibria solved.
    pub static EQUILIBRIA: AtomicU64 = AtomicU64::new(0);

    /// (model builds, equilibria) so far.
    pub fn snapshot() -> (u64, u64) {
        (
            MODEL_BUILDS.load(Ordering::Relaxed),
            EQUILIBRIA.load(Ordering::Relaxed),
        )
    }
}

use thiserror::Error;

pub use dynamics::Simulation;
pub use model::{BallContact, BearingContacts, BearingModel};

/// Errors of the numeric core.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum PhysicsError {
    /// A run left the range the model can represent.
    #[error("the simulation diverged at t = {time_s:.6} s: {reason}")]
    Diverged {
        /// Simulated time of the failing step, s.
        time_s: f64,
        /// What happened.
        reason: String,
    },
    /// The static equilibrium could not be found.
    #[error("no static equilibrium: {0}")]
    NoEquilibrium(String),
    /// The static load is beyond what the contact model holds.
    #[error("overload: {0}")]
    Overload(String),
    /// The model could not be built.
    #[error("invalid bearing model: {0}")]
    Model(String),
}
