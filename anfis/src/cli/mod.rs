//! The command-line layer: clap structs are only the raw input; each command converts
//! them into checked library types before any work starts.

mod args;
mod codegen;
mod collect;
mod design;
mod eval;
mod export;
mod native;
mod parse;
mod pipeline;
mod progress;
mod report;
mod simulate;
mod svg;
mod train;
mod verify;

use clap::Parser;

pub use args::{Cli, Command};

/// Parses the command line and runs the command.
pub fn run() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Design(a) => design::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Collect(a) => collect::run(a),
        Command::Train(a) => train::run(a),
        Command::Eval(a) => eval::run(a),
        Command::Export(a) => export::run(a),
        Command::Pipeline(a) => pipeline::run(a),
        Command::Codegen(a) => codegen::run(a),
        Command::Verify(a) => verify::run(a),
    }
}
