//! The `anfis` command-line tool; see `anfis --help`.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("anfis: error: {err:#}");
            // Every failure a user can cause (bad input, a file that cannot be written,
            // an unstable flight) exits with 2; clap's own usage errors also use 2.
            ExitCode::from(2)
        }
    }
}
