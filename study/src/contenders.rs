//! The controllers compared on the random and robustness sets, and how a set is flown.
//!
//! * `pd` — the thesis PD (its gains, the thesis's Simulink filter);
//! * `best-fixed-pd` — the sweep's gain variant of lowest mean ITAE on the random set;
//! * `tuned-pd` — the PID tuned by `anfis tune` (the strongest fair baseline);
//! * `anfis-imitation` — the ANFIS models trained on the sweep (the thesis's method);
//! * `anfis` — the shipped models (tuned, when tuning ran).
//!
//! Every controller is built for the nominal airframe (its feed-forward m·g is the
//! nominal one) and flies whatever airframe the flight has.

use anfis::control::{Filtering, PdController, PdSet};
use anfis::metrics::{flight_metrics, FlightMetrics};
use anfis::quad::{simulate, Controller, Plant, SimConfig, THESIS_DURATION};
use serde::Serialize;

use crate::criteria::{BAND_FLOOR, MAX_SATURATED_S, SETTLE_BY_S};
use crate::flight::total_itae;
use crate::models::ControllerModels;
use crate::sets::SetFlight;

/// One compared controller.
pub enum Contender<'a> {
    /// A PD or PID with its filter.
    Pd {
        /// Gains.
        gains: PdSet,
        /// How it computes ė.
        filtering: Filtering,
    },
    /// ANFIS models.
    Anfis(&'a ControllerModels),
}

impl Contender<'_> {
    /// Its controller holding `setpoint`, built for the nominal `plant`.
    pub fn controller(&self, plant: &Plant, setpoint: [f64; 4]) -> Box<dyn Controller + '_> {
        match self {
            Contender::Pd { gains, filtering } => {
                Box::new(PdController::new(plant, gains, filtering, setpoint))
            }
            Contender::Anfis(m) => Box::new(m.controller(setpoint)),
        }
    }
}

/// One flight's outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightOutcome {
    /// Summed ITAE (of the rows flown).
    pub itae: f64,
    /// Left the model's domain.
    pub diverged: bool,
    /// 20 s without divergence, every axis inside its 2 % band from 10 s on, PWM at a
    /// limit at most 0.5 s.
    pub success: bool,
}

/// Flies `f` with `c` on the flight's airframe (`nominal` perturbed) for 20 s.
pub fn fly_set_flight(
    nominal: &Plant,
    sim: &SimConfig,
    f: &SetFlight,
    c: &mut dyn Controller,
) -> anfis::Result<FlightOutcome> {
    let plant = f.perturbation.apply(nominal.params())?;
    let cfg = f.perturbation.sim_config(&SimConfig {
        duration: THESIS_DURATION,
        ..sim.clone()
    });
    let flight = simulate(&plant, &cfg, &f.init.state(), c)?;
    let m: FlightMetrics = flight_metrics(&flight, f.setpoint, cfg.sample_time);
    let diverged = flight.diverged.is_some();
    let cols = [
        anfis::quad::idx::Z,
        anfis::quad::idx::PHI,
        anfis::quad::idx::THETA,
        anfis::quad::idx::PSI,
    ];
    let settled = (0..4).all(|k| {
        let e = |r: &anfis::quad::Row| (f.setpoint[k] - r.state[cols[k]]).abs();
        let e0 = flight.rows.first().map_or(0.0, e);
        let band = (0.02 * e0.max(m.axes()[k].max_abs_error)).max(BAND_FLOOR[k]);
        flight
            .rows
            .iter()
            .filter(|r| r.t >= SETTLE_BY_S - 1e-9)
            .all(|r| e(r) <= band)
    });
    Ok(FlightOutcome {
        itae: total_itae(&m),
        diverged,
        success: !diverged && settled && flight.saturated_s <= MAX_SATURATED_S,
    })
}

/// A controller's figures on a set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SetFigures {
    /// Share of successful flights (`null`: no flight flown).
    pub success_rate: Option<f64>,
    /// Mean summed ITAE over the flights that did not diverge (`null`: none).
    pub mean_itae: Option<f64>,
    /// Largest summed ITAE of those.
    pub worst_itae: Option<f64>,
    /// Flights that diverged.
    pub diverged: usize,
}

/// Summary of outcomes.
pub fn figures(outcomes: &[FlightOutcome]) -> SetFigures {
    let done: Vec<f64> = outcomes
        .iter()
        .filter(|o| !o.diverged)
        .map(|o| o.itae)
        .collect();
    let n = outcomes.len() as f64;
    SetFigures {
        success_rate: (!outcomes.is_empty())
            .then(|| outcomes.iter().filter(|o| o.success).count() as f64 / n),
        mean_itae: (!done.is_empty()).then(|| done.iter().sum::<f64>() / done.len() as f64),
        worst_itae: done.iter().copied().reduce(f64::max),
        diverged: outcomes.len() - done.len(),
    }
}

/// Every contender on every flight of `set`, in parallel (the result does not depend on
/// the thread count): outcomes[contender][flight].
pub fn fly_set(
    nominal: &Plant,
    sim: &SimConfig,
    set: &[SetFlight],
    contenders: &[&Contender],
) -> anfis::Result<Vec<Vec<FlightOutcome>>> {
    let nf = set.len();
    let all = anfis::par::map_chunks(contenders.len() * nf, 1, |k, _| {
        let (c, f) = (k / nf, k % nf);
        let mut ctl = contenders[c].controller(nominal, set[f].setpoint);
        fly_set_flight(nominal, sim, &set[f], ctl.as_mut())
    });
    let mut out = vec![Vec::with_capacity(nf); contenders.len()];
    for (k, o) in all.into_iter().enumerate() {
        out[k / nf].push(o?);
    }
    Ok(out)
}
