//! Runs from files to files, what `anfis train`, `anfis genfis` and `anfis eval` (and the
//! pipeline) execute: [`train`] reads data, trains and writes the model with its
//! provenance; [`genfis`] writes an initial system; [`eval`] evaluates a system on a
//! CSV's columns matched by name; [`logdata`] turns a flight log's rate loops into
//! training data and replays controllers against it.

pub mod eval;
pub mod genfis;
pub mod train;

pub use eval::{eval_csv, Evaluated};
pub use genfis::{GenfisJob, GenfisMethod, GenfisSummary};
pub use train::{fit, provenance, run, TrainJob, TrainSummary, Trained};
