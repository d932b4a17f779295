//! The robustness set: the compared controllers on perturbed airframes, regulation and
//! setpoint steps, drawn from a seed of its own.

use std::collections::BTreeMap;

use anfis_flight::control::PdSet;
use serde::Serialize;

use super::config::{filterings, sim_config, VerifyConfig};
use super::lineup::contenders;
use crate::contenders::{figures, fly_set, Contender, PerController, SetFigures};
use crate::sets::SetSpec;

/// The robustness set's results.
#[derive(Debug, Clone, Serialize)]
pub struct RobustReport {
    /// Flights.
    pub n: usize,
    /// The generator's seed (the sweep's, mixed with [`crate::sets::ROBUST_SALT`]).
    pub seed: u64,
    /// What the airframes (`perturbations`), initial conditions (`init`) and setpoint
    /// steps (`steps`) are drawn from; flattened into the JSON object.
    #[serde(flatten)]
    pub set: SetSpec,
    /// Share of flights flown successfully: 20 s without divergence, every axis inside its
    /// 2 % band from 10 s on, at most 0.5 s at a PWM limit.
    pub success_rate: PerController<f64>,
    /// Mean summed ITAE of the flights that did not diverge.
    pub mean_itae: PerController<f64>,
    /// The largest.
    pub worst_itae: PerController<f64>,
    /// Flights lost.
    pub lost: PerController<usize>,
}

/// The robustness set: the five controllers on perturbed airframes, regulation and
/// setpoint steps.
pub(super) fn robust_set(
    cfg: &VerifyConfig,
    best_fixed: Option<PdSet>,
) -> anfis::Result<RobustReport> {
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
    let seed = cfg.sweep.raw.seed ^ crate::sets::ROBUST_SALT;
    let set = cfg.robust.spec.draw("robust", cfg.robust.n, seed);
    let refs: Vec<&Contender> = named.iter().map(|(_, c)| c).collect();
    let outcomes = fly_set(plant, &sim, &set, &refs)?;
    let figs: BTreeMap<&str, SetFigures> = named
        .iter()
        .zip(&outcomes)
        .map(|((n, _), o)| (*n, figures(o)))
        .collect();
    Ok(RobustReport {
        n: set.len(),
        seed,
        set: cfg.robust.spec.clone(),
        success_rate: PerController::from_fn(|n| figs.get(n).and_then(|f| f.success_rate)),
        mean_itae: PerController::from_fn(|n| figs.get(n).and_then(|f| f.mean_itae)),
        worst_itae: PerController::from_fn(|n| figs.get(n).and_then(|f| f.worst_itae)),
        lost: PerController::from_fn(|n| figs.get(n).map(|f| f.lost)),
    })
}
