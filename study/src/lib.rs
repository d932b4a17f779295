//! # anfis-study
//!
//! The project's study on typed ground: flying the thesis cases, a held-out random set
//! and the generated firmware in closed loop ([`verify`]), measuring the thesis's claims
//! ([`claims`]), running every stage from the sweep to the report ([`pipeline`]) and
//! writing that report ([`report`]). [`firmware`] is the bridge from the core's systems
//! to the code generator, and the one door through which generated code reaches a flight:
//! the [`firmware::FirmwareLoader`] trait. How that code is built and loaded (the only
//! `unsafe` of the project) lives in `anfis-native`; the study knows nothing about it.
//!
//! Results are typed values ([`verify::VerifyReport`], [`claims::Claims`],
//! [`pipeline::Outcome`]); JSON exists only where they are serialized at the edge.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod claims;
pub mod contenders;
pub mod criteria;
pub mod error;
pub mod flight;
pub mod logpipeline;
pub mod pipeline;
pub mod report;
pub mod simulate;
pub mod thesis;
pub mod vehicle;
pub mod vehiclepipeline;
pub mod vehiclereport;
pub mod verdict;
pub mod verify;

// Tuning and what it flies are their own crate, which the Python package uses without
// the study; these are the study's names for them.
pub use anfis_tune::{cases, controllers, models, rate, sets, surface, tune};

pub use error::{Error, Result, VerificationFailed};
