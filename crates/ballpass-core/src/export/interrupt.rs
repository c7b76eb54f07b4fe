//! What SIGINT (Ctrl-C) and SIGTERM must not leave behind: [`install`] blocks both signals in
//! every thread and waits for them on a thread of its own, which removes every temporary file
//! and folder an export has registered, then ends the process (exit 130 or 143), or — in the
//! app, which asks for a graceful end ([`set_graceful`]) — sets a flag the app polls to save its
//! settings and close ([`quit_requested`]).

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

/// Temporary paths being written.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// The app ends itself on a signal.
static GRACEFUL: AtomicBool = AtomicBool::new(false);
/// The signal received (0: none).
static RECEIVED: AtomicI32 = AtomicI32::new(0);

/// Registers a temporary path (removed on a signal).
pub(crate) fn register(path: &Path) {
    if let Ok(mut p) = PENDING.lock() {
        p.push(path.to_path_buf());
    }
}

/// Forgets a temporary path (committed or removed).
pub(crate) fn unregister(path: &Path) {
    if let Ok(mut p) = PENDING.lock() {
        p.retain(|q| q != path);
    }
}

/// A signal ends the process through the caller, who polls [`quit_requested`] (the app).
pub fn set_graceful(on: bool) {
    GRACEFUL.store(on, Ordering::Relaxed);
}

/// The signal (SIGINT, SIGTERM) that asked a graceful process to end, if one has.
pub fn quit_requested() -> Option<i32> {
    match RECEIVED.load(Ordering::Relaxed) {
        0 => None,
        s => Some(s),
    }
}

/// Removes the registered temporary paths; returns how many. Holds the registry's lock while
/// `then` runs, so that no new temporary file appears before the process ends.
#[cfg(unix)]
fn clean_up_then(then: impl FnOnce(usize)) {
    let guard = PENDING.lock();
    let n = match &guard {
        Ok(p) => {
            for path in p.iter() {
                if path.is_dir() {
                    let _ = std::fs::remove_dir_all(path);
                } else {
                    let _ = std::fs::remove_file(path);
                }
            }
            p.len()
        }
        Err(_) => 0,
    };
    then(n);
    drop(guard);
}

/// Installs the handling of SIGINT and SIGTERM. Call first thing in `main`, before any other
/// thread starts (threads inherit the blocked signal mask). Does nothing off Unix.
pub fn install() {
    #[cfg(unix)]
    unix::install();
}

#[cfg(unix)]
mod unix {
    use super::*;

    /// The signal set {SIGINT, SIGTERM}.
    fn set() -> libc::sigset_t {
        // SAFETY: sigemptyset and sigaddset initialise and fill a sigset_t we own; a zeroed
        // sigset_t is a valid value to pass to sigemptyset.
        unsafe {
            let mut s: libc::sigset_t = std::mem::zeroed();
            libc::sigemptyset(&mut s);
            libc::sigaddset(&mut s, libc::SIGINT);
            libc::sigaddset(&mut s, libc::SIGTERM);
            s
        }
    }

    pub(super) fn install() {
        let s = set();
        // SAFETY: blocks the two signals in this (the main) thread; later threads inherit the
        // mask, so only the waiting thread below receives them.
        let rc = unsafe { libc::pthread_sigmask(libc::SIG_BLOCK, &s, std::ptr::null_mut()) };
        if rc != 0 {
            return;
        }
        let spawned = std::thread::Builder::new()
            .name("ballpass-signals".into())
            .spawn(move || {
                loop {
                    let mut sig: libc::c_int = 0;
                    // SAFETY: sigwait reads the set and writes the signal number into `sig`.
                    if unsafe { libc::sigwait(&s, &mut sig) } != 0 {
                        continue;
                    }
                    handle(sig);
                }
            });
        if spawned.is_err() {
            // No waiting thread: give the signals back their default action.
            // SAFETY: as above, unblocking.
            unsafe {
                libc::pthread_sigmask(libc::SIG_UNBLOCK, &s, std::ptr::null_mut());
            }
        }
    }

    fn handle(sig: libc::c_int) {
        let graceful = GRACEFUL.load(Ordering::Relaxed);
        clean_up_then(|n| {
            if graceful && RECEIVED.load(Ordering::Relaxed) == 0 {
                RECEIVED.store(sig, Ordering::Relaxed);
                return;
            }
            let name = if sig == libc::SIGINT {
                "SIGINT"
            } else {
                "SIGTERM"
            };
            if n > 0 {
                eprintln!(
                    "\ninterrupted by {name}: removed {n} unfinished output file(s); nothing half-written is left"
                );
            } else {
                eprintln!("\ninterrupted by {name}");
            }
            std::process::exit(128 + sig);
        });
    }
}
