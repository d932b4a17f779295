//! # anfis-flight
//!
//! The flight side of anfis: the thesis quadcopter and its simulator ([`quad`]), the
//! controllers it flies (PD/PID, the derivative filter, integral action: [`control`]),
//! linear design around hover ([`design`]), flight sweeps that make training data
//! ([`sweep`]), real flight logs ([`flightlog`]) and the datasets and replays made from
//! them ([`logdata`]), identification ([`identify`]) and flight metrics ([`metrics`]).
//!
//! It sits on the fuzzy-logic core (`anfis`) for systems, files and errors; the core knows
//! nothing of it.

#![forbid(unsafe_code)]
#![warn(missing_docs)]
// Index loops mirror the equations (ẋᵢ, Aᵢⱼ) they implement.
#![allow(clippy::needless_range_loop)]

pub mod control;
pub mod design;
pub mod flightlog;
pub mod identify;
pub mod logdata;
pub mod metrics;
pub mod multirotor;
pub mod px4_autotune;
pub mod quad;
pub mod ratemodel;
pub mod sweep;
