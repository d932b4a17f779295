//! `anfis simulate` as a library call: one flight of the thesis's open-loop signal
//! generator, a PD (sampled, or the continuous-time reference) or the ANFIS models, from
//! an initial condition to a setpoint, and what `--json` prints of it.

use anfis::control::{ContinuousPd, Filtering, PdController, PdSet};
use anfis::metrics::{flight_metrics, FlightMetrics};
use anfis::quad::openloop::SignalGenerator;
use anfis::quad::sim::simulate_continuous;
use anfis::quad::{simulate, Flight, InitialCondition, Plant, SimConfig};
use serde::Serialize;

use crate::models::ControllerModels;

/// Who flies.
pub enum Pilot {
    /// The thesis's open-loop signal generator with stages of this length [s].
    OpenLoop {
        /// Stage length [s].
        stage_length: f64,
    },
    /// A PD (or PID) sampled with its filter.
    Pd {
        /// The gains.
        gains: PdSet,
        /// How ė is computed.
        filtering: Filtering,
    },
    /// The PD as a continuous-time controller integrated with the plant (the reference
    /// the sampled realizations are measured against).
    ContinuousPd {
        /// The gains.
        gains: PdSet,
        /// The filters' initial states.
        filtering: Filtering,
    },
    /// The ANFIS models with the filter they fly (the models' own, or overridden).
    Anfis {
        /// The models.
        models: Box<ControllerModels>,
        /// Their filter in this flight.
        filter: anfis::control::FilterSettings,
    },
}

/// One flight to simulate.
pub struct SimulateSpec {
    /// The airframe.
    pub plant: Plant,
    /// Where the flight starts.
    pub init: InitialCondition,
    /// Setpoint (z [m], φ, θ, ψ [rad]).
    pub setpoint: [f64; 4],
    /// Sample time, sub-steps, duration.
    pub sim: SimConfig,
    /// Who flies.
    pub pilot: Pilot,
}

/// Flies `spec`.
pub fn fly(spec: &SimulateSpec) -> anfis::Result<Flight> {
    let (plant, cfg, init) = (&spec.plant, &spec.sim, &spec.init.state());
    match &spec.pilot {
        Pilot::OpenLoop { stage_length } => {
            let mut g = SignalGenerator {
                hover_rpm: plant.hover_rpm(),
                stage_length: *stage_length,
            };
            simulate(plant, cfg, init, &mut g)
        }
        Pilot::Pd { gains, filtering } => {
            let mut c = PdController::new(plant, gains, filtering, spec.setpoint);
            simulate(plant, cfg, init, &mut c)
        }
        Pilot::ContinuousPd { gains, filtering } => {
            let c = ContinuousPd::new(plant, gains, filtering.init, spec.setpoint);
            simulate_continuous(plant, cfg, init, &c)
        }
        Pilot::Anfis { models, filter } => {
            let mut c = crate::controllers::AnfisController::new(
                [
                    &models.altitude.fis,
                    &models.axes[0],
                    &models.axes[1],
                    &models.axes[2],
                ],
                *filter,
                0.0,
                spec.setpoint,
            )
            .with_z_integral(models.z_integral, filter.sample_time);
            simulate(plant, cfg, init, &mut c)
        }
    }
}

/// Why and when a flight stopped early.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stopped {
    /// When [s].
    pub t: f64,
    /// Why.
    pub reason: String,
}

/// What `simulate --json` prints: the flight's metrics, its row count and why it stopped
/// early (`null` when it flew to the end).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulateReport {
    /// The metrics of the rows flown.
    #[serde(flatten)]
    pub metrics: FlightMetrics,
    /// Rows logged.
    pub rows: usize,
    /// Why and when the flight stopped early.
    pub diverged: Option<Stopped>,
}

impl SimulateReport {
    /// The report of `flight` against `setpoint` at `sample_time`.
    pub fn new(flight: &Flight, setpoint: [f64; 4], sample_time: f64) -> SimulateReport {
        SimulateReport {
            metrics: flight_metrics(flight, setpoint, sample_time),
            rows: flight.rows.len(),
            diverged: flight.diverged.as_ref().map(|(t, why)| Stopped {
                t: *t,
                reason: why.clone(),
            }),
        }
    }
}
