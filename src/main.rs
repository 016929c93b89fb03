//! The handrig command line: parses arguments, calls the library, maps errors to exit codes
//! (0 success, 1 curves that differ beyond the tolerances, 2 errors, 130 interrupted). One file
//! per verb in `src/cli/`.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    // Rerun stamps wall-clock time on the blueprint unless told not to; set before any thread.
    if std::env::var_os("RERUN_LOG_TIME").is_none() {
        std::env::set_var("RERUN_LOG_TIME", "0");
    }
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
