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
use crate::sets::SetFlight;

/// A point of the search made ready to fly: it builds its controller for each flight.
pub trait Candidate: Sync {
    /// The controller for flight `f`.
    fn controller(&self, f: &SetFlight) -> Box<dyn Controller + '_>;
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

/// What the optimizer flies: a set, priced by a cost, at a step.
#[derive(Clone, Copy)]
pub struct Arena<'a> {
    /// The nominal airframe (each flight perturbs it).
    pub plant: &'a Plant,
    /// The flights' simulation settings.
    pub sim: &'a SimConfig,
    /// The cost of a flight and of a set.
    pub cost: &'a CostSpec,
}

impl Arena<'_> {
    /// Every candidate flown on every flight of `set` (in parallel, reduced in order):
    /// `out[p][f]`.
    pub fn fly_all<P: Candidate>(
        &self,
        candidates: &[P],
        set: &[SetFlight],
    ) -> anfis::Result<Vec<Vec<FlightCost>>> {
        let nf = set.len();
        let per = anfis::par::map_chunks(candidates.len() * nf, 1, |k, _| {
            let (p, f) = (k / nf, k % nf);
            let mut c = candidates[p].controller(&set[f]);
            flight_cost(self.cost, self.plant, self.sim, &set[f], c.as_mut())
        });
        let mut out: Vec<Vec<FlightCost>> = vec![Vec::with_capacity(nf); candidates.len()];
        for (k, j) in per.into_iter().enumerate() {
            out[k / nf].push(j?);
        }
        Ok(out)
    }

    /// The set cost of each candidate on `set`.
    fn set_costs<P: Candidate>(
        &self,
        candidates: &[P],
        set: &[SetFlight],
    ) -> anfis::Result<Vec<f64>> {
        Ok(self
            .fly_all(candidates, set)?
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
/// same everywhere): `prepare` turns a point into what its controllers need (once per
/// point). Candidates × flights run in parallel; the result does not depend on the
/// thread count. Stops early, between generations, once `deadline` has passed.
#[allow(clippy::too_many_arguments)]
pub fn optimize<P: Candidate, F: Fn(&[f64]) -> P>(
    arena: &Arena,
    set: &[SetFlight],
    search: &SearchSpec,
    seed: u64,
    x0: Vec<f64>,
    prepare: &F,
    deadline: Option<Instant>,
    progress: &mut dyn FnMut(usize, f64, f64),
) -> anfis::Result<StageRun> {
    let start_cost = arena.set_costs(&[prepare(&x0)], set)?[0];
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
        let prepared: Vec<P> = points.iter().map(|x| prepare(x)).collect();
        let costs = arena.set_costs(&prepared, set)?;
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
