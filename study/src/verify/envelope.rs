//! The envelope: every vertex of the perturbation box ([`SetSpec::vertices`]: 16
//! airframes, the inertias varied jointly) flown from a fixed hard set of starts
//! ([`SetSpec::hard_starts`]: the corners of the random set's initial-condition ranges
//! and the largest setpoint steps) by every compared controller — the corners of what
//! the controllers claim to hold, which uniform draws almost never reach.

use std::collections::BTreeMap;

use anfis_flight::control::PdSet;
use anfis_flight::quad::Flight;
use serde::Serialize;

use super::config::{filterings, sim_config, VerifyConfig};
use super::lineup::contenders;
use crate::contenders::{figures, fly_set, fly_set_flight, Contender, PerController, SetFigures};
use crate::sets::{SetFlight, ENVELOPE_SALT};

/// One controller's worst flight of the envelope: the lost one, else the one of the
/// largest ITAE.
#[derive(Debug, Clone, Serialize)]
pub struct WorstFlight {
    /// The flight (its airframe, start and setpoint).
    pub flight: SetFlight,
    /// Its summed ITAE over the rows flown.
    pub itae: f64,
    /// Whether it was lost.
    pub lost: bool,
    /// Its rows, for the report's plot.
    #[serde(skip)]
    pub rows: Flight,
}

/// The envelope's results. `verify --json`'s `"envelope"`.
#[derive(Debug, Clone, Serialize)]
pub struct EnvelopeReport {
    /// Vertex airframes.
    pub airframes: usize,
    /// Flights per controller (airframes × hard starts).
    pub flights: usize,
    /// Flights lost, per controller.
    pub lost: PerController<usize>,
    /// Share of successful flights (a lost flight is a failed one).
    pub success_rate: PerController<f64>,
    /// Flights not lost that were outside their 2 % band after 10 s.
    pub unsettled: PerController<usize>,
    /// Flights not lost that spent more than 0.5 s at a PWM limit.
    pub saturated: PerController<usize>,
    /// Mean summed ITAE of the flights not lost.
    pub mean_itae: PerController<f64>,
    /// The largest.
    pub worst_itae: PerController<f64>,
    /// Each controller's worst flight.
    pub worst: BTreeMap<String, WorstFlight>,
}

/// Flies the envelope with every contender (the sweep's best fixed-gain PD too).
pub(super) fn envelope(
    cfg: &VerifyConfig,
    best_fixed: Option<PdSet>,
) -> anfis::Result<EnvelopeReport> {
    let plant = &cfg.sweep.plant;
    let sim = sim_config(cfg.models);
    let (_, variant_filter) = filterings(cfg, &sim);
    let mut named = contenders(cfg, &sim);
    if let Some(g) = best_fixed {
        named.push((
            "best-fixed-pd",
            Contender::Pd {
                gains: g,
                filtering: variant_filter,
            },
        ));
    }
    let spec = &cfg.robust.spec;
    let set = spec.envelope(cfg.sweep.raw.seed ^ ENVELOPE_SALT);
    let refs: Vec<&Contender> = named.iter().map(|(_, c)| c).collect();
    let outcomes = fly_set(plant, &sim, &set, &refs)?;
    let figs: BTreeMap<&str, SetFigures> = named
        .iter()
        .zip(&outcomes)
        .map(|((n, _), o)| (*n, figures(o)))
        .collect();
    let mut worst = BTreeMap::new();
    for ((name, c), runs) in named.iter().zip(&outcomes) {
        // The lost flight first, then the largest ITAE; the first of equals.
        let Some(k) = (0..runs.len()).reduce(|a, b| {
            let worse = runs[b]
                .lost
                .cmp(&runs[a].lost)
                .then(runs[b].itae.total_cmp(&runs[a].itae));
            if worse.is_gt() {
                b
            } else {
                a
            }
        }) else {
            continue;
        };
        let mut ctl = c.controller(plant, set[k].setpoint);
        let (o, rows) = fly_set_flight(plant, &sim, &set[k], ctl.as_mut())?;
        worst.insert(
            name.to_string(),
            WorstFlight {
                flight: set[k].clone(),
                itae: o.itae,
                lost: o.lost,
                rows,
            },
        );
    }
    Ok(EnvelopeReport {
        airframes: spec.vertices(0).len(),
        flights: set.len(),
        lost: PerController::from_fn(|n| figs.get(n).map(|f| f.lost)),
        success_rate: PerController::from_fn(|n| figs.get(n).and_then(|f| f.success_rate)),
        unsettled: PerController::from_fn(|n| figs.get(n).map(|f| f.unsettled)),
        saturated: PerController::from_fn(|n| figs.get(n).map(|f| f.saturated)),
        mean_itae: PerController::from_fn(|n| figs.get(n).and_then(|f| f.mean_itae)),
        worst_itae: PerController::from_fn(|n| figs.get(n).and_then(|f| f.worst_itae)),
        worst,
    })
}
