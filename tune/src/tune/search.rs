//! The optimizer loop both tuners share: CMA-ES over a point's coordinates, each
//! candidate flown on every flight of the tuning set in parallel, the set's risk-aware
//! cost ([`set_cost`]) told back. Deterministic whatever the thread count (the flights
//! are reduced in order).

use std::time::Instant;

use anfis::optim::Cmaes;
use anfis_flight::quad::{Controller, Plant, SimConfig};
use serde::{Deserialize, Serialize};

use super::config::{CostSpec, SearchSpec};
use super::cost::{flight_cost, set_cost, FlightCost};
use super::task::{Executor, Task};
use crate::sets::SetFlight;

/// A point of the search made ready to fly: it builds its controller for each flight.
pub trait Candidate: Sync {
    /// The controller for flight `f`.
    fn controller(&self, f: &SetFlight) -> Box<dyn Controller + '_>;
}

/// A tuner's search space: what a point of the optimizer's coordinates flies as. Built
/// from the tuning run's inputs alone, so a worker elsewhere builds the same one
/// ([`super::batch::Context`]).
pub trait Space: Sync {
    /// The candidate of point `x`.
    fn candidate(&self, x: &[f64]) -> Box<dyn Candidate + '_>;
}

/// What a tuning run reports after each generation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Generations done, over every round.
    pub generation: usize,
    /// Of at most (grows when an extra round is run).
    pub generations: usize,
    /// Best cost so far on the round's tuning set.
    pub best: f64,
    /// Step size.
    pub sigma: f64,
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stop {
    /// Every configured round ran to its generations (deterministic).
    Generations,
    /// The wall-clock budget ran out first (the generation count says where).
    Budget,
}

/// What the optimizer flies: a set, priced by a cost, at a step, the points of a search
/// space, flown by an executor (this process's threads when none is given).
#[derive(Clone, Copy)]
pub struct Arena<'a> {
    /// The nominal airframe (each flight perturbs it).
    pub plant: &'a Plant,
    /// The flights' simulation settings.
    pub sim: &'a SimConfig,
    /// The cost of a flight and of a set.
    pub cost: &'a CostSpec,
    /// What a point flies as.
    pub space: &'a dyn Space,
    /// Who flies the tasks (`None`: [`Arena::fly_tasks`] on every core).
    pub executor: Option<&'a dyn Executor>,
}

impl Arena<'_> {
    /// Every point flown on every flight of `set`: `out[p][f]`. One task per (point,
    /// flight), points outer; whoever flies them, the costs come back in task order.
    pub fn fly_all(
        &self,
        points: &[Vec<f64>],
        set: &[SetFlight],
    ) -> anfis::Result<Vec<Vec<FlightCost>>> {
        let tasks: Vec<Task> = points
            .iter()
            .enumerate()
            .flat_map(|(p, x)| {
                set.iter().map(move |f| Task {
                    candidate: p,
                    point: x.clone(),
                    flight: f.clone(),
                })
            })
            .collect();
        let n = tasks.len();
        let costs = match self.executor {
            Some(e) => e.run(tasks)?,
            None => self.fly_tasks(&tasks, anfis::par::threads())?,
        };
        if costs.len() != n {
            return Err(anfis::Error::at(
                "executor",
                format!("returned {} costs for {n} tasks", costs.len()),
            ));
        }
        Ok(costs
            .chunks(set.len().max(1))
            .map(<[FlightCost]>::to_vec)
            .collect())
    }

    /// The cost of each task, on `threads` threads (the result does not depend on how
    /// many): each distinct point is made a candidate once, then every task flies on its
    /// own. What every executor ends in, in this process or another.
    pub fn fly_tasks(&self, tasks: &[Task], threads: usize) -> anfis::Result<Vec<FlightCost>> {
        let mut made: Vec<(usize, Box<dyn Candidate + '_>)> = Vec::new();
        let mut which = Vec::with_capacity(tasks.len());
        for t in tasks {
            let k = match made.iter().position(|(c, _)| *c == t.candidate) {
                Some(k) => k,
                None => {
                    made.push((t.candidate, self.space.candidate(&t.point)));
                    made.len() - 1
                }
            };
            which.push(k);
        }
        anfis::par::map_chunks_on(threads, tasks.len(), 1, |k, _| {
            let t = &tasks[k];
            let mut c = made[which[k]].1.controller(&t.flight);
            flight_cost(self.cost, self.plant, self.sim, &t.flight, c.as_mut()).map_err(|e| {
                anfis::Error::at(
                    format!("candidate {} flight {}", t.candidate, t.flight.name),
                    e.to_string(),
                )
            })
        })
        .into_iter()
        .collect()
    }

    /// The set cost of each point on `set`.
    fn set_costs(&self, points: &[Vec<f64>], set: &[SetFlight]) -> anfis::Result<Vec<f64>> {
        Ok(self
            .fly_all(points, set)?
            .iter()
            .map(|fs| set_cost(self.cost, &fs.iter().map(|f| f.cost).collect::<Vec<_>>()))
            .collect())
    }
}

/// One CMA-ES run on one tuning set.
#[derive(Debug, Clone)]
pub struct StageRun {
    /// The best point, in the optimizer's coordinates.
    pub best: Vec<f64>,
    /// Its set cost.
    pub best_cost: f64,
    /// The start point's set cost.
    pub start_cost: f64,
    /// Best cost after each generation.
    pub curve: Vec<f64>,
    /// Whether the budget cut it short.
    pub cut: bool,
    /// Flights simulated.
    pub flights_flown: usize,
}

/// Minimizes the set cost of `set` over the coordinates from `x0` (scaled so σ is the
/// same everywhere), the arena's space turning each point into a candidate. Candidates ×
/// flights are flown by the arena's executor; the result does not depend on the thread
/// or worker count. Stops early, between generations, once `deadline` has passed.
pub fn optimize(
    arena: &Arena,
    set: &[SetFlight],
    search: &SearchSpec,
    seed: u64,
    x0: Vec<f64>,
    deadline: Option<Instant>,
    progress: &mut dyn FnMut(usize, f64, f64),
) -> anfis::Result<StageRun> {
    let start_cost = arena.set_costs(std::slice::from_ref(&x0), set)?[0];
    let mut es = Cmaes::new(x0.clone(), search.sigma, search.population, seed)?;
    let (mut best, mut best_cost) = (x0, start_cost);
    let mut curve = Vec::with_capacity(search.generations);
    let mut cut = false;
    let mut flown = set.len();
    for g in 0..search.generations {
        if deadline.is_some_and(|d| Instant::now() >= d) {
            cut = true;
            break;
        }
        let points = es.ask().to_vec();
        let costs = arena.set_costs(&points, set)?;
        flown += points.len() * set.len();
        es.tell(&costs)?;
        if let Some((f, x)) = es.best() {
            if f < best_cost {
                best_cost = f;
                best = x.to_vec();
            }
        }
        curve.push(best_cost);
        progress(g + 1, best_cost, es.sigma());
    }
    Ok(StageRun {
        best,
        best_cost,
        start_cost,
        curve,
        cut,
        flights_flown: flown,
    })
}
