//! `anfis simulate` as a library call: one flight of the thesis's open-loop signal
//! generator, a PD (sampled, or the continuous-time reference) or the ANFIS models, from
//! an initial condition to a setpoint, and what `--json` prints of it.

use anfis_flight::control::{ContinuousPd, Filtering, PdController, PdSet};
use anfis_flight::metrics::{flight_metrics, FlightMetrics};
use anfis_flight::quad::openloop::SignalGenerator;
use anfis_flight::quad::sim::simulate_continuous;
use anfis_flight::quad::{simulate, Flight, InitialCondition, Perturbation, Plant, SimConfig};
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
        filter: anfis_flight::control::FilterSettings,
    },
}

/// One flight to simulate.
pub struct SimulateSpec {
    /// The airframe every controller believes (its feed-forward, its design).
    pub plant: Plant,
    /// The airframe the flight sees: `plant` perturbed (as the robustness set's flights),
    /// or `None` for `plant` itself — its own motor lag, noise and wind.
    pub perturbation: Option<Perturbation>,
    /// Where the flight starts.
    pub init: InitialCondition,
    /// Setpoint (z [m], φ, θ, ψ [rad]).
    pub setpoint: [f64; 4],
    /// Sample time, sub-steps, duration.
    pub sim: SimConfig,
    /// Who flies.
    pub pilot: Pilot,
}

/// Flies `spec`: the controllers are made for the nominal plant, the flight flies its
/// perturbed airframe, its loss judged against the setpoint's altitude.
pub fn fly(spec: &SimulateSpec) -> anfis::Result<Flight> {
    let (plant, init) = (&spec.plant, &spec.init.state());
    let airframe = &match &spec.perturbation {
        Some(p) => p.apply(plant.params())?,
        None => plant.clone(),
    };
    // The signal generator holds no setpoint: only the model's domain judges its flight.
    let z_setpoint = match spec.pilot {
        Pilot::OpenLoop { .. } => None,
        _ => Some(spec.setpoint[0]),
    };
    let cfg = &anfis_flight::quad::perturb::lag_sim_config(
        airframe.motor_time_constant,
        &SimConfig {
            z_setpoint,
            ..spec.sim.clone()
        },
    );
    match &spec.pilot {
        Pilot::OpenLoop { stage_length } => {
            let mut g = SignalGenerator {
                hover_rpm: plant.hover_rpm(),
                stage_length: *stage_length,
            };
            simulate(airframe, cfg, init, &mut g)
        }
        Pilot::Pd { gains, filtering } => {
            let mut c = PdController::new(plant, gains, filtering, spec.setpoint);
            simulate(airframe, cfg, init, &mut c)
        }
        Pilot::ContinuousPd { gains, filtering } => {
            let c = ContinuousPd::new(plant, gains, filtering.init, spec.setpoint);
            simulate_continuous(airframe, cfg, init, &c)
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
            simulate(airframe, cfg, init, &mut c)
        }
    }
}

/// What `simulate --json` prints: the flight's metrics, its row count and, for a lost
/// flight, when and why it was lost (`null` otherwise).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulateReport {
    /// The metrics of the rows flown.
    #[serde(flatten)]
    pub metrics: FlightMetrics,
    /// Rows logged.
    pub rows: usize,
    /// `{"t", "reason"}` of a lost flight.
    pub lost: Option<anfis_flight::quad::Loss>,
}

impl SimulateReport {
    /// The report of `flight` against `setpoint` at `sample_time`.
    pub fn new(flight: &Flight, setpoint: [f64; 4], sample_time: f64) -> SimulateReport {
        SimulateReport {
            metrics: flight_metrics(flight, setpoint, sample_time),
            rows: flight.rows.len(),
            lost: flight.lost.clone(),
        }
    }
}
