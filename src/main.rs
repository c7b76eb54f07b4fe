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

fn main() -> ExitCode {
    restore_sigpipe();
    // SIGINT and SIGTERM remove unfinished output files before the process ends.
    ballpass::export::interrupt::install();
    let cli = match ballpass::cli::Cli::try_parse() {
        Ok(c) => c,
        // clap prints help and usage errors itself; usage errors exit with 2.
        Err(e) => e.exit(),
    };
    match ballpass::cli::run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(ballpass::cli::exit_code_for(&e))
        }
    }
}
