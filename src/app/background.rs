//! Long jobs off the UI thread, each a [`Task`] of its result type. Natively each runs on a
//! thread of its own; in the browser, where wasm32 has no threads, in a Web Worker (a second
//! instance of the same module, `web/worker.js`) that builds the model from the scenario's TOML
//! and runs the same [`run_job`](super::jobs::run_job) ([`super::platform`] holds both sides). A
//! job is cancelled by its flag natively and by terminating its worker in the browser.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use super::jobs::{Job, JobOutput};
use super::platform::JobRunner;
use crate::analysis::AnalysisError;
use crate::physics::BearingModel;
use crate::scenario::Scenario;

/// A job running in the background ([`super::platform::JobRunner`]: a thread, or a Web
/// Worker), its progress and its cancel flag. Dropping it cancels it.
pub struct Background {
    /// Units done so far.
    pub done: Arc<AtomicUsize>,
    /// Units in all.
    pub total: usize,
    cancel: Arc<AtomicBool>,
    runner: Option<JobRunner>,
}

impl Background {
    /// Starts `job` on `model` of `scenario` (whose file is `scenario_toml`, for the browser's
    /// worker, which builds both again).
    pub fn start(
        model: &Arc<BearingModel>,
        scenario: &Scenario,
        scenario_toml: &str,
        job: Job,
    ) -> Result<Self, String> {
        let done = Arc::new(AtomicUsize::new(0));
        let cancel = Arc::new(AtomicBool::new(false));
        let total = job.total();
        let runner = JobRunner::start(
            model,
            scenario,
            scenario_toml,
            job,
            Arc::clone(&done),
            Arc::clone(&cancel),
        )?;
        Ok(Self {
            done,
            total,
            cancel,
            runner: Some(runner),
        })
    }

    /// Asks the job to stop (it then finishes with [`AnalysisError::Cancelled`]).
    pub fn cancel(&mut self) {
        self.cancel.store(true, Ordering::Relaxed);
        if let Some(r) = &mut self.runner {
            r.stop();
        }
    }

    /// Whether the job has ended (its result can be taken without waiting).
    pub fn is_finished(&self) -> bool {
        self.runner.as_ref().is_none_or(JobRunner::is_finished)
    }

    /// The job's result (waits natively if it has not ended).
    pub fn join(mut self) -> Result<JobOutput, AnalysisError> {
        let cancelled = self.cancel.load(Ordering::Relaxed);
        match self.runner.take() {
            Some(r) => r.join(cancelled),
            None => Err(AnalysisError::Invalid("the job stopped".into())),
        }
    }

    /// Units done and in all.
    pub fn progress(&self) -> (usize, usize) {
        (self.done.load(Ordering::Relaxed), self.total)
    }
}

impl Drop for Background {
    fn drop(&mut self) {
        self.cancel();
    }
}

/// A background job whose result is a `T`: the one type behind the app's sweep, bifurcation,
/// diagnosis and measured-record jobs. Its result is unpacked from the [`JobOutput`] in one
/// place, so a job never ends as "another kind".
pub struct Task<T> {
    job: Background,
    unpack: fn(JobOutput) -> Option<T>,
}

impl<T> Task<T> {
    /// Starts `job`, whose output `unpack` turns into a `T`.
    pub fn start(
        model: &Arc<BearingModel>,
        scenario: &Scenario,
        scenario_toml: &str,
        job: Job,
        unpack: fn(JobOutput) -> Option<T>,
    ) -> Result<Self, String> {
        Ok(Self {
            job: Background::start(model, scenario, scenario_toml, job)?,
            unpack,
        })
    }

    /// Units done and in all.
    pub fn progress(&self) -> (usize, usize) {
        self.job.progress()
    }

    /// Asks the task to stop (it then finishes with [`AnalysisError::Cancelled`]).
    pub fn cancel(&mut self) {
        self.job.cancel();
    }

    /// The result of the task in `slot` once it has ended (the slot is then empty); None while
    /// it runs or when there is none.
    pub fn finished(slot: &mut Option<Self>) -> Option<Result<T, AnalysisError>> {
        if !slot.as_ref().is_some_and(|t| t.job.is_finished()) {
            return None;
        }
        let t = slot.take()?;
        Some(t.job.join().and_then(|out| {
            (t.unpack)(out).ok_or_else(|| {
                AnalysisError::Invalid("the job ended with another kind of result".into())
            })
        }))
    }
}
