//! The optimizer loop both tuners share: CMA-ES over a point's coordinates, each
//! candidate flown on every flight of the tuning set in parallel, the mean cost told back.
//! Deterministic whatever the thread count (the flights are reduced in order).

use std::time::Instant;

use anfis::format::model::TuningRecord;
use anfis::optim::Cmaes;
use anfis::quad::{Controller, Plant, SimConfig};
use serde::Serialize;

use super::config::{CheckedTune, SearchSpec};
use super::cost::flight_cost;
use crate::sets::SetFlight;

/// A point of the search made ready to fly: it builds its controller for each flight.
pub trait Candidate: Sync {
    /// The controller for flight `f`.
    fn controller(&self, f: &SetFlight) -> Box<dyn Controller + '_>;
}

/// What a tuning run reports after each generation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Generations done.
    pub generation: usize,
    /// Of at most.
    pub generations: usize,
    /// Best mean cost so far.
    pub best: f64,
    /// Step size.
    pub sigma: f64,
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stop {
    /// The configured number of generations (deterministic).
    Generations,
    /// The wall-clock budget ran out first (the generation count says where).
    Budget,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct TuneRun {
    /// The best point, in the optimizer's coordinates.
    pub best: Vec<f64>,
    /// Its mean cost.
    pub best_cost: f64,
    /// The start point's mean cost.
    pub start_cost: f64,
    /// Best cost after each generation.
    pub curve: Vec<f64>,
    /// Why it stopped.
    pub stop: Stop,
    /// Flights simulated.
    pub flights_flown: usize,
}

/// Minimizes the mean cost of `cfg.set` over the parameters `x0` (scaled so σ is the same
/// everywhere): `prepare` turns a point into what its controllers need (once per point),
/// `controller` builds one for a flight. Candidates × flights run in parallel; the result
/// does not depend on the thread count.
#[allow(clippy::too_many_arguments)]
pub fn optimize<P: Candidate, F: Fn(&[f64]) -> P>(
    cfg: &CheckedTune,
    search: &SearchSpec,
    plant: &Plant,
    sim: &SimConfig,
    x0: Vec<f64>,
    prepare: F,
    budget_s: Option<f64>,
    progress: &mut dyn FnMut(&Progress),
) -> anfis::Result<TuneRun> {
    let set = &cfg.set;
    let cost = &cfg.raw.cost;
    let mean_cost = |points: &[Vec<f64>]| -> anfis::Result<Vec<f64>> {
        let nf = set.len();
        let prepared: Vec<P> = points.iter().map(|x| prepare(x)).collect();
        let per = anfis::par::map_chunks(points.len() * nf, 1, |k, _| {
            let (p, f) = (k / nf, k % nf);
            let mut c = prepared[p].controller(&set[f]);
            flight_cost(cost, plant, sim, &set[f], c.as_mut())
        });
        let mut out = vec![0.0; points.len()];
        for (k, j) in per.into_iter().enumerate() {
            out[k / nf] += j? / nf as f64;
        }
        Ok(out)
    };
    let start = Instant::now();
    let start_cost = mean_cost(std::slice::from_ref(&x0))?[0];
    let mut es = Cmaes::new(x0.clone(), search.sigma, search.population, cfg.raw.seed)?;
    let (mut best, mut best_cost) = (x0, start_cost);
    let mut curve = Vec::with_capacity(search.generations);
    let mut stop = Stop::Generations;
    let mut flown = set.len();
    for g in 0..search.generations {
        if budget_s.is_some_and(|b| start.elapsed().as_secs_f64() >= b) {
            stop = Stop::Budget;
            break;
        }
        let points = es.ask().to_vec();
        let costs = mean_cost(&points)?;
        flown += points.len() * set.len();
        es.tell(&costs)?;
        if let Some((f, x)) = es.best() {
            if f < best_cost {
                best_cost = f;
                best = x.to_vec();
            }
        }
        curve.push(best_cost);
        progress(&Progress {
            generation: g + 1,
            generations: search.generations,
            best: best_cost,
            sigma: es.sigma(),
        });
    }
    Ok(TuneRun {
        best,
        best_cost,
        start_cost,
        curve,
        stop,
        flights_flown: flown,
    })
}

/// The tuning record of a run.
pub fn record(cfg: &CheckedTune, run: &TuneRun, tuned: &[&str]) -> TuningRecord {
    TuningRecord {
        tuned: tuned.iter().map(|s| s.to_string()).collect(),
        seed: cfg.raw.seed,
        flights: cfg.set.len(),
        generations: run.curve.len(),
        start_cost: run.start_cost,
        best_cost: run.best_cost,
        best_cost_per_generation: run.curve.clone(),
    }
}
