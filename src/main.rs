//! The `ballpass` binary: a thin edge around [`ballpass::cli`].

use std::process::ExitCode;

use clap::Parser;

/// Restores the default SIGPIPE disposition, so that `ballpass sweep | head` ends quietly when
/// the reader closes the pipe (Rust ignores SIGPIPE and would otherwise panic in println!).
#[cfg(unix)]
fn restore_sigpipe() {
    // SAFETY: called first thing in main, before any other thread exists; setting a signal's
    // disposition to SIG_DFL has no other precondition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

#[cfg(not(unix))]
fn restore_sigpipe() {}

/// One malloc arena for every thread and a fixed mmap threshold (glibc), for the long-running
/// interactive processes (the app and its soak). glibc gives threads arenas of their own, and the app's short-lived
/// workers (sweeps, a measured record's comparison, the simulated diagnosis) left memory in
/// them that `malloc_trim` could not return: a 120 s soak grew 33–64 % in resident memory while
/// its live heap stayed flat (2.40 → 2.43 MB); with one arena it grew 0.6–1.5 %. Batch commands
/// keep glibc's arenas: with one, the two-thread paper sweep was slower in three of six runs
/// (2.4–2.7 s against 1.2–1.5 s).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn one_malloc_arena() {
    // `BALLPASS_MALLOC_ARENAS=default` keeps glibc's own choice (for comparisons).
    if std::env::var_os("BALLPASS_MALLOC_ARENAS").is_some_and(|v| v == "default") {
        return;
    }
    // SAFETY: mallopt only sets a parameter of the allocator (under its own lock); arenas that
    // exist already stay, threads made later share the main one.
    unsafe {
        libc::mallopt(libc::M_ARENA_MAX, 1);
    }
    // A fixed mmap threshold: blocks of 256 KiB and more (records, spectra, a sweep's buffers)
    // get mappings of their own, returned to the system when freed. glibc's default raises
    // the threshold to the size of each mapped block freed (up to 32 MiB), after which such
    // blocks come from the heap, and the heap kept them when they were freed: in a 900 s soak
    // the heap in use stayed at 2.8-3.7 MB while the free memory it kept grew from 3.6 to
    // 17.6 MB (glibc's `mallinfo2`), and the resident memory with it.
    // SAFETY: as above.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES);
    }
}

/// The fixed mmap threshold of the interactive processes, bytes (see [`one_malloc_arena`]).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const MMAP_THRESHOLD_BYTES: libc::c_int = 256 * 1024;

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn one_malloc_arena() {}

fn main() -> ExitCode {
    restore_sigpipe();
    // SIGINT and SIGTERM remove unfinished output files before the process ends.
    ballpass::export::interrupt::install();
    let cli = match ballpass::cli::Cli::try_parse() {
        Ok(c) => c,
        // clap prints help and usage errors itself; usage errors exit with 2.
        Err(e) => e.exit(),
    };
    if matches!(
        cli.command,
        None | Some(ballpass::cli::Command::App(_)) | Some(ballpass::cli::Command::Soak { .. })
    ) {
        one_malloc_arena();
    }
    match ballpass::cli::run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(ballpass::cli::exit_code_for(&e))
        }
    }
}
