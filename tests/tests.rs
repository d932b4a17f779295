//! Workspace tests of the `anfis` binary: one test binary, a module per area. They drive
//! the binary (contracts, bad input, determinism, exit codes), compile and run the
//! generated code, and check the committed defaults byte for byte.
#![allow(clippy::needless_range_loop)]

mod ardupilot;
mod bad_input;
mod cli_core;
mod cli_flight;
mod cortex_m;
mod defaults;
mod exit_codes;
mod flightlog;
mod fuzz;
mod genfis;
mod golden;
mod golden_rust;
mod mamdani;
mod octave;
mod px4;
mod python;
mod q15;
mod rotorpy;
mod structure;
mod structure_auto;
mod support;
mod thesis;
mod tune;
mod vehicle;
mod verify;
