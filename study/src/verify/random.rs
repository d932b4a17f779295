//! The random set: regulation from random initial conditions on the nominal airframe,
//! every contender and every sweep variant.

use std::collections::BTreeMap;

use anfis_flight::control::PdSet;
use serde::Serialize;

use super::config::{filterings, sim_config, VerifyConfig};
use super::lineup::contenders;
use crate::cases::RandomSet;
use crate::contenders::{figures, fly_set, Contender, PerController, SetFigures};
use crate::sets::SetFlight;

/// Which controller has the lower mean ITAE on the random set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Winner {
    /// The ANFIS models.
    Anfis,
    /// The best fixed-gain PD.
    BestFixedPd,
    /// Not every controller completed the set.
    Undecided,
}

/// The random set's results.
#[derive(Debug, Clone, Serialize)]
pub struct RandomReport {
    /// The set.
    #[serde(flatten)]
    pub set: RandomSet,
    /// Mean ITAE per controller (`null` for one that lost a flight).
    pub mean_itae: PerController<f64>,
    /// Largest ITAE per controller over the flights not lost.
    pub worst_itae: PerController<f64>,
    /// Flights lost per controller.
    pub lost: PerController<usize>,
    /// The sweep variant with the lowest mean ITAE.
    pub best_fixed_variant: Option<String>,
    /// Mean ITAE of every variant that completed the set.
    pub variants_mean_itae: BTreeMap<String, f64>,
    /// Who wins.
    pub winner: Winner,
}

/// The random set (nominal airframe, regulation from random initial conditions): every
/// contender and every sweep variant, in parallel (the result does not depend on the
/// thread count). Returns the report and the best variant's gains.
pub(super) fn random_set(
    cfg: &VerifyConfig,
    lost_flights: &mut Vec<String>,
) -> anfis::Result<(RandomReport, Option<PdSet>)> {
    let plant = &cfg.sweep.plant;
    let sim = sim_config(cfg.models);
    let (_, variant_filter) = filterings(cfg, &sim);
    let mut named: Vec<(String, Contender)> = contenders(cfg, &sim)
        .into_iter()
        .map(|(n, c)| (n.to_string(), c))
        .collect();
    for v in &cfg.sweep.variants {
        named.push((
            format!("variant:{}", v.name),
            Contender::Pd {
                gains: v.gains,
                filtering: variant_filter,
            },
        ));
    }
    let names: Vec<&str> = named.iter().map(|(n, _)| n.as_str()).collect();
    let set: Vec<SetFlight> = cfg
        .random
        .cases()
        .into_iter()
        .map(|c| SetFlight {
            name: c.name,
            init: c.init,
            setpoint: [0.0; 4],
            perturbation: anfis_flight::quad::Perturbation::NONE,
        })
        .collect();
    let refs: Vec<&Contender> = named.iter().map(|(_, c)| c).collect();
    let outcomes = fly_set(plant, &sim, &set, &refs)?;
    let mut itae: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
    for (&name, runs) in names.iter().zip(&outcomes) {
        for (case, o) in set.iter().zip(runs) {
            if o.lost {
                lost_flights.push(format!("{} / {name}: lost", case.name));
            } else {
                itae.entry(name).or_default().push(o.itae);
            }
        }
    }
    let mean = |name: &str| {
        itae.get(name)
            .filter(|v| v.len() == set.len() && !v.is_empty())
            .map(|v| v.iter().sum::<f64>() / v.len() as f64)
    };
    let variants_mean_itae: BTreeMap<String, f64> = cfg
        .sweep
        .variants
        .iter()
        .filter_map(|v| Some((v.name.clone(), mean(&format!("variant:{}", v.name))?)))
        .collect();
    let best = variants_mean_itae
        .iter()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, v)| (k.clone(), *v));
    let best_gains = best
        .as_ref()
        .and_then(|(n, _)| cfg.sweep.variants.iter().find(|v| &v.name == n))
        .map(|v| v.gains);
    let mean_itae = PerController::from_fn(|n| match n {
        "best-fixed-pd" => best.as_ref().map(|b| b.1),
        n => mean(n),
    });
    let figs: BTreeMap<&str, SetFigures> = names
        .iter()
        .zip(&outcomes)
        .map(|(n, o)| (*n, figures(o)))
        .collect();
    let best_name = best.as_ref().map(|b| format!("variant:{}", b.0));
    let fig = |n: &str| match n {
        "best-fixed-pd" => best_name.as_deref().and_then(|b| figs.get(b)),
        n => figs.get(n),
    };
    let worst_itae = PerController::from_fn(|n| fig(n).and_then(|f| f.worst_itae));
    let lost = PerController::from_fn(|n| fig(n).map(|f| f.lost));
    let winner = match (mean_itae.anfis, mean_itae.best_fixed_pd) {
        (Some(a), Some(b)) if a < b => Winner::Anfis,
        (Some(_), Some(_)) => Winner::BestFixedPd,
        _ => Winner::Undecided,
    };
    Ok((
        RandomReport {
            set: cfg.random.clone(),
            mean_itae,
            worst_itae,
            lost,
            best_fixed_variant: best.map(|b| b.0),
            variants_mean_itae,
            winner,
        },
        best_gains,
    ))
}
