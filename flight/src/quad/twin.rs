//! The rigid-body twin of a multirotor in the thesis's model: the same mass, inertia,
//! rotor thrust and drag-torque map, speed range and motor lag, as a thesis
//! [`PlantParams`] every command flies — without the aerodynamics (rotor drag, inflow,
//! lift, flapping, parasitic drag), which the thesis's model does not have, so without
//! wind either.
//!
//! A four-rotor airframe has a twin when the thesis's torque map holds for it up to the
//! rotor order: the rotors in the plane of the centre of mass at (±l, ±l) — an X frame
//! with moment arm l about both axes, the thesis's `arm_length` —, one pair spinning each
//! way with the pairs on the diagonals, and a diagonal inertia. Then the wrench of rotor
//! speeds is the thesis's (τφ = l C_T Σ ±ωᵢ², τθ likewise, τψ = C_D Σ ±ωᵢ²) with
//! C_T = k_η·(2π/60)² per rpm², C_D = k_m·(2π/60)², ω_max in rpm.

use anfis::error::{Error, Result};

use super::params::{NoiseParams, PlantParams};
use crate::multirotor::Airframe;

/// (rad/s) per rpm.
const RAD_S_PER_RPM: f64 = 2.0 * std::f64::consts::PI / 60.0;

/// The twin, or why there is none.
pub fn rigid_twin(af: &Airframe) -> Result<PlantParams> {
    let no = |why: &str| Err(Error::at("rotors", format!("no thesis-model twin: {why}")));
    if af.rotors.len() != 4 {
        return no("the thesis's model has four rotors");
    }
    if af.rotor_speed_min != 0.0 {
        return Err(Error::at(
            "rotor_speed_min",
            "no thesis-model twin: the thesis's motors run from 0 rpm",
        ));
    }
    let i = af.inertia;
    if i.ixy != 0.0 || i.ixz != 0.0 || i.iyz != 0.0 {
        return Err(Error::at(
            "inertia",
            "no thesis-model twin: the thesis's model has a diagonal inertia",
        ));
    }
    let l = af.rotors[0].position[0].abs();
    let quadrants: Vec<(bool, bool)> = af
        .rotors
        .iter()
        .map(|r| (r.position[0] > 0.0, r.position[1] > 0.0))
        .collect();
    let square = af.rotors.iter().all(|r| {
        (r.position[0].abs() - l).abs() <= 1e-9 * l
            && (r.position[1].abs() - l).abs() <= 1e-9 * l
            && r.position[2] == 0.0
    });
    let mut seen = quadrants.clone();
    seen.sort();
    seen.dedup();
    if !(l > 0.0 && square && seen.len() == 4) {
        return no("the rotors are not at (±l, ±l, 0), one per quadrant");
    }
    // The pairs spinning alike sit on a diagonal: x·y has the same sign for both.
    let diagonal = af.rotors.iter().all(|a| {
        af.rotors.iter().all(|b| {
            a.direction != b.direction
                || (a.position[0] * a.position[1]).signum()
                    == (b.position[0] * b.position[1]).signum()
        })
    });
    if !diagonal {
        return no("the rotors spinning alike are not on a diagonal");
    }
    Ok(PlantParams {
        mass: af.mass,
        gravity: af.gravity,
        arm_length: l,
        ixx: i.ixx,
        iyy: i.iyy,
        izz: i.izz,
        thrust_coeff: af.k_eta * RAD_S_PER_RPM * RAD_S_PER_RPM,
        drag_coeff: af.k_m * RAD_S_PER_RPM * RAD_S_PER_RPM,
        omega_max_rpm: af.rotor_speed_max / RAD_S_PER_RPM,
        pwm_min: 1000.0,
        pwm_max: 2000.0,
        motor_time_constant: af.tau_m,
        noise: NoiseParams::default(),
    })
}
