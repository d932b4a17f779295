//! # anfis
//!
//! The fuzzy-logic core of anfis: Sugeno and Mamdani systems and MATLAB's `evalfis`
//! ([`fis`]), MATLAB-compatible ANFIS training and genfis ([`train`], [`cluster`]), the
//! file formats ([`format`]), datasets' manifests ([`dataset`]) and checked I/O ([`io`]).
//! No quadcopter, flight log or plot: those are `anfis-flight`'s and `anfis-plot`'s.
//!
//! Every input a user can give is checked once, at the boundary, into a type whose
//! invariants the rest of the code relies on; failures are [`Error::Input`] values that
//! name the file and the place.
//!
//! The core knows nothing of the command line, of code generation or of loading
//! generated code: the generator (`anfis-codegen`) knows nothing of this crate either;
//! `anfis-flight`, `anfis-firmware`, `anfis-study`, `anfis-native` and the `anfis` binary
//! depend on it, never the other way round.

#![forbid(unsafe_code)]
#![warn(missing_docs)]
// Index loops mirror the equations (ẋᵢ, Aᵢⱼ, θᵣₖ) they implement; iterator chains would
// hide the indices the doc comments refer to.
#![allow(clippy::needless_range_loop)]

pub mod axis;
pub mod cluster;
pub mod dataset;
pub mod error;
pub mod fis;
pub mod format;
pub mod io;
pub mod job;
pub mod label;
pub mod optim;
pub mod par;
pub mod train;

pub use axis::Axis;
pub use error::{Error, Result};

/// The tool's version, recorded in every file it writes.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
