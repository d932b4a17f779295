//! A task — one flight of one candidate, self-contained — and the executors that fly
//! them ([`super::batch`] has the worker's side).

use serde::{Deserialize, Serialize};

use super::cost::FlightCost;
use crate::sets::SetFlight;

/// One flight of one candidate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Task {
    /// The candidate's index in its generation (0 for a validation draw's one point).
    pub candidate: usize,
    /// Its point, in the optimizer's coordinates.
    pub point: Vec<f64>,
    /// The flight.
    pub flight: SetFlight,
}

/// Whoever flies tasks: this process's threads, or workers elsewhere.
pub trait Executor: Sync {
    /// The cost of every task, in task order; an error when any task failed (no partial
    /// generation).
    fn run(&self, tasks: Vec<Task>) -> anfis::Result<Vec<FlightCost>>;
}
