//! The `anfis` command-line tool; see `anfis --help`. Each command parses its flags into
//! the libraries' checked types, calls them, and writes and prints the results.
//!
//! Exit codes: 0 success; 1 a verification ran and found a claim or fidelity bound not
//! met, or a simulated flight was lost (its output is complete); 2 bad input, or
//! something that could not be run (clap's usage errors also exit 2).

mod args;
mod cmd;
mod out;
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
        Command::Genfis(a) => cmd::genfis::run(a),
        Command::Eval(a) => cmd::eval::run(a),
        Command::Replay(a) => cmd::replay::run(a),
        Command::Export(a) => cmd::export::run(a),
        Command::Pipeline(a) => cmd::pipeline::run(a),
        Command::Codegen(a) => cmd::codegen::run(a),
        Command::Tune(a) => cmd::tune::run(a),
        Command::Verify(a) => cmd::verify::run(a),
        Command::FirmwareHost(a) => cmd::host::run(a),
    }
}

fn main() -> ExitCode {
    // On Ctrl-C or SIGTERM: remove the temporaries in flight (destinations are only ever
    // replaced by rename, so they are untouched) and exit as the shell expects (128 + 2).
    let _ = ctrlc::set_handler(|| {
        anfis::io::atomic::remove_temporaries();
        out::note("anfis: interrupted; temporaries removed");
        std::process::exit(130);
    });
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) if out::is_broken_pipe(&err) => ExitCode::SUCCESS,
        Err(err) => {
            out::note(&parse::render_options(&format!("anfis: error: {err:#}")));
            // Exit 1: it ran to the end and the outcome is negative (a claim not met, a
            // flight lost).
            let negative = err
                .downcast_ref::<anfis_study::VerificationFailed>()
                .is_some()
                || matches!(
                    err.downcast_ref::<anfis::Error>(),
                    Some(anfis::Error::Lost(_))
                );
            if negative {
                ExitCode::from(1)
            } else {
                ExitCode::from(2)
            }
        }
    }
}
