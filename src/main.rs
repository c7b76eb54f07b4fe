//! The `ballpass` binary: a thin edge around [`ballpass::cli`].

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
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
