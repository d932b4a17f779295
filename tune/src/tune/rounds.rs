//! The tuning procedure both tuners follow: rounds of CMA-ES, each followed by a
//! validation draw that hunts for the flights the tuning set missed.
//!
//! Round k runs stage k's optimizer from the previous round's best point on the tuning
//! set, then flies validation draw k (its own seed: [`crate::sets::VALIDATION_SALT`],
//! disjoint from the verification's draws). Its `add_worst` worst flights — the lost
//! ones first, then by cost — join the tuning set of round k + 1. After the configured
//! stages, the last one is run again on the grown set while the latest validation lost a
//! flight, at most `rounds.extra` times, or until the budget ends.

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use super::config::{CheckedTune, SearchSpec};
use super::search::{optimize, Arena, Progress, Stop};
use crate::sets::SetFlight;

/// One stage of a tuner: a name, its optimizer and the length of its points (a point of
/// the previous round is extended with zeros).
#[derive(Debug, Clone, Copy)]
pub struct Stage<'a> {
    /// `pd`, `gains`, `surfaces`.
    pub name: &'static str,
    /// The optimizer's settings.
    pub search: &'a SearchSpec,
    /// Coordinates of its points.
    pub dims: usize,
}

/// One round, as `tune-*.json` and the report show it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoundRecord {
    /// 0-based.
    pub round: usize,
    /// The stage it ran.
    pub stage: String,
    /// The flights that joined the tuning set before it (from the previous validation).
    pub joined: Vec<String>,
    /// Flights in its tuning set.
    pub training_flights: usize,
    /// Generations it ran.
    pub generations: usize,
    /// Set cost of its start point on its tuning set.
    pub start_cost: f64,
    /// Set cost of its best point on its tuning set.
    pub best_cost: f64,
    /// Flights of its validation draw.
    pub validation_flights: usize,
    /// Of which lost.
    pub validation_lost: usize,
    /// Set cost of the validation draw (same cost, CVaR included).
    pub validation_cost: f64,
    /// The validation draw's worst flight cost.
    pub validation_worst: f64,
}

/// A finished tuning run.
#[derive(Debug, Clone)]
pub struct TuneRun {
    /// The best point of the last round, in the optimizer's coordinates.
    pub best: Vec<f64>,
    /// Its set cost on the last round's tuning set.
    pub best_cost: f64,
    /// The start point's set cost on the first round's tuning set.
    pub start_cost: f64,
    /// Best cost after each generation, round after round (each on its round's set).
    pub curve: Vec<f64>,
    /// Why it stopped.
    pub stop: Stop,
    /// Flights simulated, validation included.
    pub flights_flown: usize,
    /// The rounds.
    pub rounds: Vec<RoundRecord>,
    /// The last round's tuning set.
    pub set: Vec<SetFlight>,
}

/// The worst `n` flights of a validation draw: lost first, then by cost, ties by order.
fn worst(draw: &[SetFlight], costs: &[super::cost::FlightCost], n: usize) -> Vec<SetFlight> {
    let mut order: Vec<usize> = (0..draw.len()).collect();
    order.sort_by(|&a, &b| {
        (costs[b].lost.cmp(&costs[a].lost))
            .then(costs[b].cost.total_cmp(&costs[a].cost))
            .then(a.cmp(&b))
    });
    order.into_iter().take(n).map(|k| draw[k].clone()).collect()
}

/// Runs the rounds of `stages` (those with no generations are skipped) from `x0`.
pub fn run_rounds(
    cfg: &CheckedTune,
    arena: &Arena,
    stages: &[Stage],
    x0: Vec<f64>,
    budget_s: Option<f64>,
    progress: &mut dyn FnMut(&Progress),
) -> anfis::Result<TuneRun> {
    let stages: Vec<Stage> = stages
        .iter()
        .copied()
        .filter(|s| s.search.generations > 0)
        .collect();
    let Some(last) = stages.last().copied() else {
        return Err(anfis::Error::at(
            "generations",
            "no stage has a generation to run",
        ));
    };
    let deadline = budget_s.map(|b| Instant::now() + Duration::from_secs_f64(b));
    let rc = &cfg.raw.rounds;
    let mut planned: usize = stages.iter().map(|s| s.search.generations).sum();
    let mut set = cfg.set.clone();
    let (mut x, mut joined) = (x0, Vec::<SetFlight>::new());
    let (mut curve, mut rounds, mut flown) = (Vec::new(), Vec::new(), 0);
    let (mut stop, mut start_cost, mut best_cost) = (Stop::Generations, f64::NAN, f64::NAN);
    for k in 0..cfg.validation.len() {
        let stage = match stages.get(k) {
            Some(s) => *s,
            None if rounds
                .last()
                .is_some_and(|r: &RoundRecord| r.validation_lost > 0) =>
            {
                planned += last.search.generations;
                last
            }
            None => break,
        };
        if k > 0 && deadline.is_some_and(|d| Instant::now() >= d) {
            stop = Stop::Budget;
            break;
        }
        let names = joined.iter().map(|f| f.name.clone()).collect();
        set.append(&mut joined);
        x.resize(stage.dims, 0.0);
        let done = curve.len();
        let run = optimize(
            arena,
            &set,
            stage.search,
            cfg.raw.seed.wrapping_add(k as u64),
            x,
            deadline,
            &mut |g, best, sigma| {
                progress(&Progress {
                    generation: done + g,
                    generations: planned,
                    best,
                    sigma,
                })
            },
        )?;
        if k == 0 {
            start_cost = run.start_cost;
        }
        (x, best_cost) = (run.best, run.best_cost);
        curve.extend(&run.curve);
        flown += run.flights_flown;
        let draw = &cfg.validation[k];
        let costs = arena.fly_all(std::slice::from_ref(&x), draw)?.remove(0);
        flown += draw.len();
        let plain: Vec<f64> = costs.iter().map(|c| c.cost).collect();
        rounds.push(RoundRecord {
            round: k,
            stage: stage.name.into(),
            joined: names,
            training_flights: set.len(),
            generations: run.curve.len(),
            start_cost: run.start_cost,
            best_cost: run.best_cost,
            validation_flights: draw.len(),
            validation_lost: costs.iter().filter(|c| c.lost).count(),
            validation_cost: super::cost::set_cost(arena.cost, &plain),
            validation_worst: plain.iter().copied().fold(0.0, f64::max),
        });
        joined = worst(draw, &costs, rc.add_worst);
        if run.cut {
            stop = Stop::Budget;
            break;
        }
    }
    Ok(TuneRun {
        best: x,
        best_cost,
        start_cost,
        curve,
        stop,
        flights_flown: flown,
        rounds,
        set,
    })
}

impl CheckedTune {
    /// The tuning set of the last of `rounds`: the drawn set and every flight that
    /// joined it, looked up by name in the validation draws (how a recorded run's final
    /// set is rebuilt from its `tune-*.json`).
    pub fn set_after(&self, rounds: &[RoundRecord]) -> anfis::Result<Vec<SetFlight>> {
        let mut set = self.set.clone();
        for name in rounds.iter().flat_map(|r| &r.joined) {
            let f = self
                .validation
                .iter()
                .flatten()
                .find(|f| &f.name == name)
                .ok_or_else(|| {
                    anfis::Error::at("rounds.joined", format!("no validation flight {name:?}"))
                })?;
            set.push(f.clone());
        }
        Ok(set)
    }
}
