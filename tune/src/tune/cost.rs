//! The cost of one flight (all terms from `anfis_flight::metrics`, errors against its setpoint):
//! Σ_axes wₐ·ITAEₐ + w_u·effort + w_sat·(time at a PWM limit) + (a fixed penalty when it
//! was lost, [`anfis_flight::quad::loss`]); and of a set: the mean plus a weighted CVaR, the mean
//! of its worst flights ([`CostSpec`]).

use anfis_flight::metrics::{control_effort, flight_metrics};
use anfis_flight::quad::{simulate, Controller, Plant, SimConfig};

use super::config::CostSpec;
use crate::sets::SetFlight;

/// One flown flight's cost, and whether it was lost.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightCost {
    /// Its cost (finite: a flight whose terms overflow costs ten lost flights).
    pub cost: f64,
    /// Whether it was lost.
    pub lost: bool,
}

/// Flies `f` with `c` and prices it.
pub fn flight_cost(
    cost: &CostSpec,
    plant: &Plant,
    sim: &SimConfig,
    f: &SetFlight,
    c: &mut dyn Controller,
) -> anfis::Result<FlightCost> {
    let airframe = f.perturbation.apply(plant.params())?;
    let cfg = SimConfig {
        z_setpoint: Some(f.setpoint[0]),
        ..f.perturbation.sim_config(sim)
    };
    let flight = simulate(&airframe, &cfg, &f.init.state(), c)?;
    let m = flight_metrics(&flight, f.setpoint, cfg.sample_time);
    let itae: f64 = m
        .axes()
        .iter()
        .zip(cost.itae_weights)
        .map(|(a, w)| w * a.itae)
        .sum();
    let lost = flight.lost.is_some();
    let mut j = itae
        + cost.effort_weight * control_effort(&flight, &airframe, cfg.sample_time)
        + cost.saturation_weight * flight.saturated_s;
    if lost {
        j += cost.lost_penalty;
    }
    Ok(FlightCost {
        cost: if j.is_finite() {
            j
        } else {
            cost.lost_penalty * 10.0
        },
        lost,
    })
}

/// A set's cost from its flights' costs, in set order: mean + w·CVaR, where CVaR is the
/// mean of the worst ⌈fraction·n⌉ costs (none when the fraction is 0). Sorting a copy
/// keeps the sum's order fixed, so the value does not depend on the thread count.
pub fn set_cost(cost: &CostSpec, flights: &[f64]) -> f64 {
    let n = flights.len();
    if n == 0 {
        return 0.0;
    }
    let mean = flights.iter().sum::<f64>() / n as f64;
    let k = (cost.cvar_fraction * n as f64).ceil() as usize;
    if k == 0 || cost.cvar_weight == 0.0 {
        return mean;
    }
    let mut sorted = flights.to_vec();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let tail = sorted[..k.min(n)].iter().sum::<f64>() / k.min(n) as f64;
    mean + cost.cvar_weight * tail
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cvar_adds_the_mean_of_the_worst_tenth() {
        let c = CostSpec::default();
        let costs: Vec<f64> = (1..=20).map(f64::from).collect();
        // mean 10.5; the worst ⌈0.1·20⌉ = 2 are 20 and 19.
        assert_eq!(set_cost(&c, &costs), 10.5 + 19.5);
        let plain = CostSpec {
            cvar_fraction: 0.0,
            ..c
        };
        assert_eq!(set_cost(&plain, &costs), 10.5);
        // A single bad flight in a set of 30 moves the CVaR term by its full size / 3.
        let mut one_bad = vec![1.0; 30];
        one_bad[7] = 1000.0;
        let j = set_cost(&CostSpec::default(), &one_bad);
        assert!((j - (1.0 + 999.0 / 30.0 + (1000.0 + 2.0) / 3.0)).abs() < 1e-9);
    }
}
