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

pub mod cases;
pub mod claims;
pub mod contenders;
pub mod controllers;
pub mod criteria;
pub mod error;
pub mod flight;
pub mod logpipeline;
pub mod models;
pub mod pipeline;
pub mod report;
pub mod sets;
pub mod simulate;
pub mod surface;
pub mod thesis;
pub mod tune;
pub mod verdict;
pub mod verify;

pub use error::{Error, Result, VerificationFailed};
