//! Long computations off the GIL, stoppable by Ctrl-C and reporting progress.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use pyo3::prelude::*;

use crate::AnalysisError;

/// Runs `job` off the GIL on a thread of its own; meanwhile this thread checks for Ctrl-C
/// every 50 ms and calls `progress(done, total)` when the count moves (and once at the end).
/// Ctrl-C, or an exception from `progress`, sets the job's cancel flag and is raised once the
/// job has stopped.
pub(crate) fn run_watched<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    job: impl FnOnce(&(dyn Fn(usize, usize) + Sync), &AtomicBool) -> T + Send,
) -> PyResult<T> {
    let cancel = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let total = AtomicUsize::new(0);
    let report = |d: usize, t: usize| {
        done.store(d, Ordering::Relaxed);
        total.store(t, Ordering::Relaxed);
    };
    let ended = (std::sync::Mutex::new(false), std::sync::Condvar::new());
    std::thread::scope(|scope| {
        let handle = scope.spawn(|| {
            let r = job(&report, &cancel);
            if let Ok(mut e) = ended.0.lock() {
                *e = true;
            }
            ended.1.notify_all();
            r
        });
        // Stops the job (its cancel flag) and waits for it with the GIL released.
        let stop = |e: PyErr| {
            cancel.store(true, Ordering::Relaxed);
            py.detach(|| {
                while !handle.is_finished() {
                    std::thread::sleep(Duration::from_millis(5));
                }
            });
            Err(e)
        };
        let mut shown = (usize::MAX, 0);
        let show = |shown: &mut (usize, usize)| -> PyResult<()> {
            let now = (done.load(Ordering::Relaxed), total.load(Ordering::Relaxed));
            match progress {
                Some(cb) if now != *shown && now.1 > 0 => {
                    *shown = now;
                    cb.call1(now).map(|_| ())
                }
                _ => Ok(()),
            }
        };
        loop {
            // Woken at once when the job ends, else every 50 ms for Ctrl-C and progress.
            let over = py.detach(|| match ended.0.lock() {
                Ok(g) => ended
                    .1
                    .wait_timeout_while(g, Duration::from_millis(50), |e| !*e)
                    .map_or(true, |(g, _)| *g),
                Err(_) => true,
            });
            if over || handle.is_finished() {
                break;
            }
            if let Err(e) = py.check_signals().and_then(|()| show(&mut shown)) {
                return stop(e);
            }
        }
        show(&mut shown)?;
        handle
            .join()
            .map_err(|_| AnalysisError::new_err("the computation stopped unexpectedly"))
    })
}
