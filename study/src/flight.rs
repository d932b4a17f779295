//! Flying a case and measuring it: one controller's flight of a case ([`CaseRun`]) and
//! the metrics of a case by controller ([`CaseReport`]), what the claims are measured on.

use std::collections::BTreeMap;

use anfis_flight::metrics::{flight_metrics, FlightMetrics};
use anfis_flight::quad::InitialCondition;
use anfis_flight::quad::{idx, simulate, Controller, Flight, Plant, SimConfig};
use serde::Serialize;

use crate::cases::Case;

/// One controller's flight of one case.
#[derive(Debug, Clone)]
pub struct CaseRun {
    /// The flight (rows up to divergence, if any).
    pub flight: Flight,
    /// Its metrics.
    pub metrics: FlightMetrics,
}

impl CaseRun {
    /// Why and when the flight was lost, if it was.
    pub fn lost(&self) -> Option<&anfis_flight::quad::Loss> {
        self.flight.lost.as_ref()
    }
}

/// Flies `c` from the case's initial condition to setpoint 0.
pub fn fly(
    plant: &Plant,
    cfg: &SimConfig,
    case: &Case,
    c: &mut dyn Controller,
) -> anfis::Result<CaseRun> {
    let flight = simulate(plant, cfg, &case.init.state(), c)?;
    let metrics = flight_metrics(&flight, [0.0; 4], cfg.sample_time);
    Ok(CaseRun { flight, metrics })
}

/// The largest deviation over the whole flight of (z [m], φ, θ, ψ [rad]) between two runs;
/// infinite when one stopped earlier than the other.
pub fn deviation(a: &Flight, b: &Flight) -> f64 {
    if a.rows.len() != b.rows.len() {
        return f64::INFINITY;
    }
    a.rows
        .iter()
        .zip(&b.rows)
        .flat_map(|(x, y)| {
            [idx::Z, idx::PHI, idx::THETA, idx::PSI].map(|i| (x.state[i] - y.state[i]).abs())
        })
        .fold(0.0, f64::max)
}

/// Sum of the four axes' ITAE of a run (z in m·s², angles in rad·s²).
pub fn total_itae(m: &FlightMetrics) -> f64 {
    m.axes().iter().map(|a| a.itae).sum()
}

/// Metrics of one case, by controller.
#[derive(Debug, Clone, Serialize)]
pub struct CaseReport {
    /// Case name.
    pub name: String,
    /// Initial condition.
    pub init: InitialCondition,
    /// Metrics per controller.
    pub runs: BTreeMap<String, FlightMetrics>,
    /// Controllers whose flight was lost (or whose generated code failed), with why.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub lost: BTreeMap<String, String>,
}
