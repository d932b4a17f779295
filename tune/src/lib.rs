//! # anfis-tune
//!
//! Closed-loop tuning ([`tune`]): CMA-ES moves a controller's parameters — the ANFIS
//! models' monotone surfaces and gains, or a PID's gains — to minimize a risk-aware cost
//! of seeded flights on perturbed airframes ([`sets`], [`cases`]), the same optimizer on
//! the same flights for both, so the comparison between them is fair. What the flights
//! fly: the controller models of a models directory ([`models`]) and the ANFIS
//! controller they make ([`controllers`]); [`surface`] checks a model's monotonicity.
//!
//! The search stays on one machine (the driver); the flights of a generation are
//! self-contained tasks ([`tune::batch`]) that any executor may fly — this process's
//! threads, or other processes and machines — with results byte-identical whatever flew
//! them. Knows nothing of the command line, the report or plots.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod cases;
pub mod controllers;
pub mod models;
pub mod rate;
pub mod sets;
pub mod surface;
pub mod tune;
