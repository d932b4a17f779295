//! The `anfis` command-line tool; see `anfis --help`. Each command parses its flags into
//! the libraries' checked types, calls them, and writes and prints the results.
//!
//! Exit codes: 0 success; 1 a verification ran and found a claim or fidelity bound not
//! met (its output is complete); 2 bad input, or something that could not be run (clap's
//! usage errors also exit 2).

mod args;
mod cmd;
mod parse;
mod progress;

use std::process::ExitCode;

use clap::Parser;

use args::{Cli, Command};

fn run() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Design(a) => cmd::design::run(a),
        Command::Identify(a) => cmd::identify::run(a),
        Command::Simulate(a) => cmd::simulate::run(a),
        Command::Collect(a) => cmd::collect::run(a),
        Command::Train(a) => cmd::train::run(a),
        Command::Eval(a) => cmd::eval::run(a),
        Command::Export(a) => cmd::export::run(a),
        Command::Pipeline(a) => cmd::pipeline::run(a),
        Command::Codegen(a) => cmd::codegen::run(a),
        Command::Tune(a) => cmd::tune::run(a),
        Command::Verify(a) => cmd::verify::run(a),
        Command::FirmwareHost(a) => cmd::host::run(a),
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("anfis: error: {err:#}");
            if err
                .downcast_ref::<anfis_study::VerificationFailed>()
                .is_some()
            {
                ExitCode::from(1)
            } else {
                ExitCode::from(2)
            }
        }
    }
}
