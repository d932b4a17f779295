//! `anfis tune`: closed-loop tuning. A controller's parameters are moved by CMA-ES
//! ([`anfis::optim::Cmaes`]) to minimize the mean cost of a seeded set of flights on
//! perturbed airframes ([`crate::sets`]); the ANFIS models and a PID get the same
//! optimizer, the same flights and the same structural allowance (integral action on U₁),
//! so the comparison between them is fair.
//!
//! * [`config`] — `TUNE.json` and its checks; [`cost`] — the cost of one flight;
//! * [`search`] — the optimizer loop over candidates × flights, shared by both tuners;
//! * [`pd`] — the PID's search space; [`anfis`] — the ANFIS models' search space;
//! * [`files`] — the tuned files and the run records.

pub mod anfis;
pub mod config;
pub mod cost;
pub mod files;
pub mod pd;
pub mod search;

pub use anfis::{local_kp, tune_anfis, TunedAnfis};
pub use config::{CheckedTune, CostSpec, SearchSpec, TuneConfig, MAX_FLIGHTS};
pub use cost::flight_cost;
pub use files::{tuned_models, write_anfis, write_pd, RunFile, TuneSummary};
pub use pd::{tune_pd, TunedPd};
pub use search::{optimize, record, Candidate, Progress, Stop, TuneRun};
