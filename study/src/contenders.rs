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

use anfis_flight::control::{Filtering, PdController, PdSet};
use anfis_flight::metrics::{flight_metrics, FlightMetrics};
use anfis_flight::quad::{simulate, Controller, Flight, Plant, SimConfig, THESIS_DURATION};
use serde::Serialize;

use crate::criteria::{settle_band, MAX_SATURATED_S, SETTLE_BY_S};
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
    /// The flight was lost ([`anfis_flight::quad::loss`]).
    pub lost: bool,
    /// 20 s without being lost, every axis inside its 2 % band from 10 s on, PWM at a
    /// limit at most 0.5 s.
    pub success: bool,
    /// Every axis inside its band from 10 s on.
    pub settled: bool,
    /// More than 0.5 s at a PWM limit.
    pub saturated: bool,
}

/// Flies `f` with `c` on the flight's airframe (`nominal` perturbed) for 20 s, its loss
/// judged against its setpoint: the outcome and the flight.
pub fn fly_set_flight(
    nominal: &Plant,
    sim: &SimConfig,
    f: &SetFlight,
    c: &mut dyn Controller,
) -> anfis::Result<(FlightOutcome, Flight)> {
    let plant = f.perturbation.apply(nominal.params())?;
    let cfg = f.perturbation.sim_config(&SimConfig {
        duration: THESIS_DURATION,
        z_setpoint: Some(f.setpoint[0]),
        ..sim.clone()
    });
    let flight = simulate(&plant, &cfg, &f.init.state(), c)?;
    let m: FlightMetrics = flight_metrics(&flight, f.setpoint, cfg.sample_time);
    let lost = flight.lost.is_some();
    let cols = [
        anfis_flight::quad::idx::Z,
        anfis_flight::quad::idx::PHI,
        anfis_flight::quad::idx::THETA,
        anfis_flight::quad::idx::PSI,
    ];
    let settled = (0..4).all(|k| {
        let e = |r: &anfis_flight::quad::Row| (f.setpoint[k] - r.state[cols[k]]).abs();
        let e0 = flight.rows.first().map_or(0.0, e);
        let band = settle_band(k, e0, m.axes()[k].max_abs_error);
        flight
            .rows
            .iter()
            .filter(|r| r.t >= SETTLE_BY_S - 1e-9)
            .all(|r| e(r) <= band)
    });
    let saturated = flight.saturated_s > MAX_SATURATED_S;
    let o = FlightOutcome {
        itae: total_itae(&m),
        lost,
        success: !lost && settled && !saturated,
        settled,
        saturated,
    };
    Ok((o, flight))
}

/// A controller's figures on a set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SetFigures {
    /// Share of successful flights (`null`: no flight flown); a lost flight is a failed
    /// one, whatever its ITAE.
    pub success_rate: Option<f64>,
    /// Mean summed ITAE over the flights not lost (`null`: none).
    pub mean_itae: Option<f64>,
    /// Largest summed ITAE of those.
    pub worst_itae: Option<f64>,
    /// Flights lost.
    pub lost: usize,
    /// Flights not lost that left their band after 10 s (or never entered it).
    pub unsettled: usize,
    /// Flights not lost that spent more than 0.5 s at a PWM limit.
    pub saturated: usize,
}

/// Summary of outcomes.
pub fn figures(outcomes: &[FlightOutcome]) -> SetFigures {
    let done: Vec<f64> = outcomes
        .iter()
        .filter(|o| !o.lost)
        .map(|o| o.itae)
        .collect();
    let n = outcomes.len() as f64;
    SetFigures {
        success_rate: (!outcomes.is_empty())
            .then(|| outcomes.iter().filter(|o| o.success).count() as f64 / n),
        mean_itae: (!done.is_empty()).then(|| done.iter().sum::<f64>() / done.len() as f64),
        worst_itae: done.iter().copied().reduce(f64::max),
        lost: outcomes.len() - done.len(),
        unsettled: outcomes.iter().filter(|o| !o.lost && !o.settled).count(),
        saturated: outcomes.iter().filter(|o| !o.lost && o.saturated).count(),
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
        fly_set_flight(nominal, sim, &set[f], ctl.as_mut()).map(|(o, _)| o)
    });
    let mut out = vec![Vec::with_capacity(nf); contenders.len()];
    for (k, o) in all.into_iter().enumerate() {
        out[k / nf].push(o?);
    }
    Ok(out)
}

/// One figure per compared controller (`null` when it was not flown: no tuned PID, no
/// imitation models).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PerController<T> {
    /// The thesis PD.
    pub pd: Option<T>,
    /// The best single fixed-gain PD of the sweep.
    #[serde(rename = "best-fixed-pd")]
    pub best_fixed_pd: Option<T>,
    /// The tuned PID.
    #[serde(rename = "tuned-pd")]
    pub tuned_pd: Option<T>,
    /// The ANFIS models before tuning.
    #[serde(rename = "anfis-imitation")]
    pub anfis_imitation: Option<T>,
    /// The shipped ANFIS models.
    pub anfis: Option<T>,
}

impl<T: Copy> PerController<T> {
    /// The figures of each controller by name.
    pub fn from_fn(f: impl Fn(&str) -> Option<T>) -> Self {
        PerController {
            pd: f("pd"),
            best_fixed_pd: f("best-fixed-pd"),
            tuned_pd: f("tuned-pd"),
            anfis_imitation: f("anfis-imitation"),
            anfis: f("anfis"),
        }
    }

    /// (name, value) pairs in report order.
    pub fn entries(&self) -> [(&'static str, Option<T>); 5] {
        [
            ("pd", self.pd),
            ("best-fixed-pd", self.best_fixed_pd),
            ("tuned-pd", self.tuned_pd),
            ("anfis-imitation", self.anfis_imitation),
            ("anfis", self.anfis),
        ]
    }
}
