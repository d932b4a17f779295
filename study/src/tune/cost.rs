//! The cost of one flight (all terms from `anfis::metrics`, errors against its setpoint):
//! Σ_axes wₐ·ITAEₐ + w_u·effort + w_sat·(time at a PWM limit) + (divergence penalty if it
//! left the model's domain). A set's cost is the mean over its flights.

use anfis::metrics::{control_effort, flight_metrics};
use anfis::quad::{simulate, Controller, Plant, SimConfig};

use super::config::CostSpec;
use crate::sets::SetFlight;

/// Cost of one flown flight.
pub fn flight_cost(
    cost: &CostSpec,
    plant: &Plant,
    sim: &SimConfig,
    f: &SetFlight,
    c: &mut dyn Controller,
) -> anfis::Result<f64> {
    let airframe = f.perturbation.apply(plant.params())?;
    let cfg = f.perturbation.sim_config(sim);
    let flight = simulate(&airframe, &cfg, &f.init.state(), c)?;
    let m = flight_metrics(&flight, f.setpoint, cfg.sample_time);
    let itae: f64 = m
        .axes()
        .iter()
        .zip(cost.itae_weights)
        .map(|(a, w)| w * a.itae)
        .sum();
    let mut j = itae
        + cost.effort_weight * control_effort(&flight, &airframe, cfg.sample_time)
        + cost.saturation_weight * flight.saturated_s;
    if flight.diverged.is_some() {
        j += cost.divergence_penalty;
    }
    Ok(if j.is_finite() {
        j
    } else {
        cost.divergence_penalty * 10.0
    })
}
