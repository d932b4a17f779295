//! What counts as a pass in the study, each threshold stated once: a successful flight
//! of a set, the PWM limit of the thesis's claims, the fidelity bound of generated code
//! and the tuning goal.

/// Per-axis floors of the 2 % band (z [m], φ, θ, ψ [rad]): 2 % of 1 m and of 10°, so that an
/// axis that starts and stays near its setpoint is not failed for noise-level motion.
pub const BAND_FLOOR: [f64; 4] = [
    0.02,
    0.2 * std::f64::consts::PI / 180.0,
    0.2 * std::f64::consts::PI / 180.0,
    0.2 * std::f64::consts::PI / 180.0,
];

/// The settling band of axis k (z, φ, θ, ψ) [m or rad]: 2 % of the larger of the
/// initial error and the largest error of the flight, at least [`BAND_FLOOR`].
pub fn settle_band(k: usize, initial_error: f64, max_error: f64) -> f64 {
    anfis_flight::metrics::band(initial_error.max(max_error), BAND_FLOOR[k])
}

/// When every axis must be inside its band [s], and stay there.
pub const SETTLE_BY_S: f64 = 10.0;

/// Longest time a flight may spend with a motor at a PWM limit and still count as within
/// the limits [s] — for a successful set flight and for the thesis's claim alike (the
/// thesis's design constraint is a feasible command; the clamp makes every command
/// feasible, so the time spent clamped is what can be judged).
pub const MAX_SATURATED_S: f64 = 0.5;

/// Largest deviation (z [m], angles [rad]) the generated eval code may show from the
/// ANFIS flight it stands for.
pub const EVAL_FIDELITY_BOUND: f64 = 1e-3;

/// Largest ratio of the shipped ANFIS's mean ITAE to the tuned PID's the tuning goal allows.
pub const GOAL_RATIO: f64 = 0.8;
/// Smallest robust and envelope success rate the tuning goal allows.
pub const GOAL_SUCCESS: f64 = 0.99;
/// Smallest share of the grid where a shipped surface must be monotone.
pub const GOAL_MONOTONE: f64 = 0.99;

/// Whether the run of a thesis case is one a verification stands for (the shipped ANFIS
/// and the generated code), not a baseline's (a measurement, which may stop early).
pub fn is_ours(run: &str) -> bool {
    !matches!(run, "pd" | "tuned-pd" | "anfis-imitation")
}
