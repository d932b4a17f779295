//! `anfis collect`: sweeps PD-controlled flights of the thesis quadcopter from a
//! distribution of initial conditions and writes (e, ė, U) datasets. Knows nothing about
//! fuzzy logic or training.

pub mod config;
pub mod manifest;
pub mod run;

pub use config::{Sweep, SweepConfig};
pub use manifest::{write_outputs, SweepDetails};
pub use run::{collect, initial_conditions, Collected};
