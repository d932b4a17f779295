//! Runs from files to files, what `anfis train` and `anfis eval` (and the pipeline)
//! execute: [`train`] reads data, trains and writes the model with its provenance;
//! [`eval`] evaluates a system on a CSV's columns matched by name.

pub mod eval;
pub mod train;

pub use eval::{eval_csv, Evaluated};
pub use train::{run, TrainJob, TrainSummary, Trained};
