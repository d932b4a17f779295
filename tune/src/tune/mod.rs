//! `anfis tune`: closed-loop tuning. A controller's parameters are moved by CMA-ES
//! ([`anfis::optim::Cmaes`]) to minimize a risk-aware cost of a seeded set of flights on
//! perturbed airframes, the envelope's vertices among them ([`crate::sets`]), in rounds
//! that grow the set with the worst flights of validation draws; the ANFIS models and a
//! PID get the same optimizer, the same flights, the same rounds and the same structural
//! allowance (integral action on U₁), so the comparison between them is fair.
//!
//! * [`config`] — `TUNE.json` and its checks; [`cost`] — the cost of a flight and a set;
//! * [`search`] — the optimizer loop over candidates × flights, shared by both tuners;
//! * [`rounds`] — the rounds of search and validation, shared by both tuners;
//! * [`pd`] — the PID's search space; [`anfis`] — the ANFIS models' search space, on
//!   [`monotone`] surfaces;
//! * [`files`] — the tuned files and the run records; [`replay`] — a recorded run
//!   checked against the controller it shipped;
//! * [`task`] — a generation's flights as self-contained tasks and the executors that
//!   fly them; [`batch`] — the worker's side: the run's context and the batch function; [`job`] — one tuning run from files to files, as `anfis tune` and the
//!   Python package's `anfis.tune` both run it.

pub mod anfis;
pub mod batch;
pub mod config;
pub mod cost;
pub mod files;
pub mod job;
pub mod monotone;
pub mod pd;
pub mod replay;
pub mod rounds;
pub mod search;
pub mod task;

pub use anfis::{local_kp, tune_anfis, AnfisSpace, TunedAnfis};
pub use batch::{Context, Prepared};
pub use config::{CheckedTune, CostSpec, SearchSpec, TuneConfig, MAX_FLIGHTS};
pub use cost::{flight_cost, set_cost, FlightCost};
pub use files::{record, tuned_models, write_anfis, write_pd, RunFile, TuneSummary};
pub use job::{TuneJob, TuneOutcome};
pub use monotone::Monotone;
pub use pd::{tune_pd, PdSpace, TunedPd};
pub use replay::{replay_anfis, replay_pd};
pub use rounds::{run_rounds, RoundRecord, Stage, TuneRun};
pub use search::{optimize, Arena, Candidate, Progress, Space, StageRun, Stop};
pub use task::{Executor, Task};
