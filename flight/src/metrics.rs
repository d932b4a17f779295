//! Figures of merit of a regulation flight (setpoint held, error decaying from e(0)).
//!
//! Per axis, with e(t) = desired − actual from the true state:
//! * settling time: band = 2 % of max(|e(0)|, max|e|); the time after which |e| stays
//!   inside the band (0 when it never leaves it, NaN when it never settles);
//! * overshoot %: the largest excursion past zero against the sign of e(0), relative to
//!   |e(0)| (0 when e(0) = 0);
//! * rise time: from |e| first falling to 90 % of |e(0)| to first falling to 10 %;
//! * max |e|, IAE = ∫|e| dt and ITAE = ∫ t·|e| dt (rectangle rule at the control rate).

use serde::Serialize;

use crate::quad::{idx, Flight, Plant};

/// Metrics of one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisMetrics {
    /// 2 % settling time [s].
    pub settling_time: f64,
    /// Overshoot [%].
    pub overshoot_pct: f64,
    /// 90 %→10 % decay time of |e| [s].
    pub rise_time: f64,
    /// Largest |e|.
    pub max_abs_error: f64,
    /// ∫|e| dt.
    pub iae: f64,
    /// ∫ t·|e| dt.
    pub itae: f64,
}

/// Metrics of a whole flight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FlightMetrics {
    /// Altitude.
    pub z: AxisMetrics,
    /// Roll.
    pub phi: AxisMetrics,
    /// Pitch.
    pub theta: AxisMetrics,
    /// Yaw.
    pub psi: AxisMetrics,
    /// Lowest PWM commanded [µs].
    pub pwm_min: f64,
    /// Highest PWM commanded [µs].
    pub pwm_max: f64,
    /// Time with a motor at a PWM limit [s].
    pub saturated_s: f64,
}

impl FlightMetrics {
    /// Axes in order (z, φ, θ, ψ).
    pub fn axes(&self) -> [&AxisMetrics; 4] {
        [&self.z, &self.phi, &self.theta, &self.psi]
    }
}

/// Metrics of the error samples `e` taken every `dt` from t = 0.
pub fn axis_metrics(e: &[f64], dt: f64) -> AxisMetrics {
    let e0 = e.first().copied().unwrap_or(0.0);
    let max_abs = e.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // MATLAB stepinfo's settling band: no floor.
    let band = band(e0.abs().max(max_abs), 0.0);
    let settling_time = if band == 0.0 {
        0.0
    } else {
        match e.iter().rposition(|v| v.abs() > band) {
            None => 0.0,
            Some(k) if k + 1 >= e.len() => f64::NAN,
            Some(k) => (k + 1) as f64 * dt,
        }
    };
    let overshoot_pct = if e0 == 0.0 {
        0.0
    } else {
        let past = e.iter().map(|v| -v * e0.signum()).fold(0.0f64, f64::max);
        100.0 * past / e0.abs()
    };
    let first_below = |frac: f64| {
        e.iter()
            .position(|v| v.abs() <= frac * e0.abs())
            .map(|k| k as f64 * dt)
            .unwrap_or(f64::NAN)
    };
    let rise_time = if e0 == 0.0 {
        0.0
    } else {
        first_below(0.1) - first_below(0.9)
    };
    let iae = e.iter().map(|v| v.abs()).sum::<f64>() * dt;
    let itae = e
        .iter()
        .enumerate()
        .map(|(k, v)| k as f64 * dt * v.abs())
        .sum::<f64>()
        * dt;
    AxisMetrics {
        settling_time,
        overshoot_pct,
        rise_time,
        max_abs_error: max_abs,
        iae,
        itae,
    }
}

/// Metrics of a flight regulated to `setpoint` (z, φ, θ, ψ), sampled every `dt`.
pub fn flight_metrics(flight: &Flight, setpoint: [f64; 4], dt: f64) -> FlightMetrics {
    let cols = [idx::Z, idx::PHI, idx::THETA, idx::PSI];
    let m: Vec<AxisMetrics> = (0..4)
        .map(|k| {
            let e: Vec<f64> = flight
                .rows
                .iter()
                .map(|r| setpoint[k] - r.state[cols[k]])
                .collect();
            axis_metrics(&e, dt)
        })
        .collect();
    let pwm = flight.rows.iter().flat_map(|r| r.pwm);
    let (lo, hi) = pwm.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(p), hi.max(p))
    });
    FlightMetrics {
        z: m[0],
        phi: m[1],
        theta: m[2],
        psi: m[3],
        pwm_min: lo,
        pwm_max: hi,
        saturated_s: flight.saturated_s,
    }
}

/// The 2 % band around a reference magnitude `reference` (an initial or a largest
/// error), never narrower than `floor` — the one band rule of every flight measure:
/// settling times (floor 0, as MATLAB's `stepinfo`), excursions ([`EXCURSION_FLOOR`])
/// and the study's successful flight (its own per-axis floor).
pub fn band(reference: f64, floor: f64) -> f64 {
    (0.02 * reference).max(floor)
}

/// Smallest growth counted as an excursion, per axis (z [m], φ, θ, ψ [rad]): 5 cm and
/// half a degree, so that a regulated axis starting at 0 is not flagged for noise-level
/// motion.
pub const EXCURSION_FLOOR: [f64; 4] = [
    0.05,
    0.5 * std::f64::consts::PI / 180.0,
    0.5 * std::f64::consts::PI / 180.0,
    0.5 * std::f64::consts::PI / 180.0,
];

/// An axis whose error grew beyond where it started.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Excursion {
    /// Axis index (0 z, 1 φ, 2 θ, 3 ψ).
    pub axis: usize,
    /// max |e| [m or rad].
    pub max_abs_error: f64,
    /// When it was reached [s].
    pub t: f64,
}

/// The axes of a flight regulated to `setpoint` whose |e| grew beyond |e(0)| plus the
/// 2 % band (2 % of |e(0)|, at least [`EXCURSION_FLOOR`]): the swings a settling time
/// alone hides (a ψ that starts at 20° and swings to 100° before settling).
pub fn excursions(flight: &Flight, setpoint: [f64; 4]) -> Vec<Excursion> {
    let cols = [idx::Z, idx::PHI, idx::THETA, idx::PSI];
    let mut out = Vec::new();
    for k in 0..4 {
        let e = |r: &crate::quad::Row| (setpoint[k] - r.state[cols[k]]).abs();
        let Some(first) = flight.rows.first() else {
            continue;
        };
        let e0 = e(first);
        let (t, max) =
            flight
                .rows
                .iter()
                .map(|r| (r.t, e(r)))
                .fold(
                    (0.0, 0.0f64),
                    |(bt, bm), (t, v)| if v > bm { (t, v) } else { (bt, bm) },
                );
        if max > e0 + band(e0, EXCURSION_FLOOR[k]) {
            out.push(Excursion {
                axis: k,
                max_abs_error: max,
                t,
            });
        }
    }
    out
}

/// Control effort ∫ Σᵢ ((pwmᵢ − pwm_hover)/(pwm_max − pwm_min))² dt.
pub fn control_effort(flight: &Flight, plant: &Plant, dt: f64) -> f64 {
    let hover = plant.pwm_for_rpm(plant.hover_rpm());
    let span = plant.pwm_max - plant.pwm_min;
    flight
        .rows
        .iter()
        .map(|r| {
            r.pwm
                .iter()
                .map(|p| ((p - hover) / span).powi(2))
                .sum::<f64>()
        })
        .sum::<f64>()
        * dt
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponential_decay() {
        // e = e^{−t}: settles (2 %) at ln 50 = 3.91 s, no overshoot, 90→10 % in ln 9.
        let dt = 0.001;
        let e: Vec<f64> = (0..20_000).map(|k| (-(k as f64) * dt).exp()).collect();
        let m = axis_metrics(&e, dt);
        assert!((m.settling_time - 50f64.ln()).abs() < 2e-3, "{m:?}");
        assert_eq!(m.overshoot_pct, 0.0);
        assert!((m.rise_time - 9f64.ln()).abs() < 2e-3, "{m:?}");
        assert!((m.iae - 1.0).abs() < 2e-3, "{m:?}");
        assert!((m.itae - 1.0).abs() < 2e-3, "{m:?}");
    }

    #[test]
    fn excursions_are_growth_beyond_the_start_and_its_band() {
        use crate::quad::{Flight, Row};
        let row = |t: f64, z: f64, psi_deg: f64| Row {
            t,
            state: {
                let mut s = [0.0; crate::quad::NX];
                s[idx::Z] = z;
                s[idx::PSI] = psi_deg.to_radians();
                s
            },
            omega: [0.0; 4],
            pwm: [0.0; 4],
            u: [0.0; 4],
            e: [0.0; 4],
            de: [0.0; 4],
        };
        let f = Flight {
            rows: vec![
                row(0.0, 2.0, 20.0),
                row(0.1, 1.5, 101.0),
                row(0.2, 0.03, 0.0),
            ],
            saturated_s: 0.0,
            lost: None,
        };
        let x = excursions(&f, [0.0; 4]);
        assert_eq!(x.len(), 1, "{x:?}");
        assert_eq!((x[0].axis, x[0].t), (3, 0.1));
        assert!((x[0].max_abs_error - 101f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn overshoot_against_initial_sign() {
        let e = [2.0, 1.0, -0.5, 0.0, 0.0];
        assert!((axis_metrics(&e, 0.1).overshoot_pct - 25.0).abs() < 1e-12);
    }
}
