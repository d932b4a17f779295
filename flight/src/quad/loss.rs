//! When a flight is lost. Every flight — `simulate`, verification, tuning — stops and is
//! recorded as lost, with the time and the reason, when
//!
//! * the altitude error |z − z_sp| exceeds [`MAX_ALTITUDE_ERROR_M`] (10 m: a hover
//!   controller that far off has lost the vehicle);
//! * |φ| or |θ| stays above [`MAX_TILT_DEG`] (90°: upside down) for more than
//!   [`MAX_TILT_S`] (0.5 s) — θ cannot, in this model: its Euler kinematics are singular at
//!   ±90°, so a pitch reaching [`RUNAWAY_PITCH`] (89°) is lost at once;
//! * any state or the controller's output is not finite;
//! * roll or yaw pass ten turns, or the position leaves 10⁵ m (the model's domain).

use serde::{Serialize, Serializer};

use super::dynamics::{idx, NX};

/// Largest altitude error of a flight not lost [m].
pub const MAX_ALTITUDE_ERROR_M: f64 = 10.0;
/// Tilt beyond which a flight is upside down [deg].
pub const MAX_TILT_DEG: f64 = 90.0;
/// Longest time upside down of a flight not lost [s].
pub const MAX_TILT_S: f64 = 0.5;

/// Why a flight was lost.
#[derive(Debug, Clone, PartialEq)]
pub enum LossReason {
    /// |z − z_sp| beyond [`MAX_ALTITUDE_ERROR_M`].
    Altitude {
        /// The error [m].
        error_m: f64,
    },
    /// |φ| or |θ| beyond [`MAX_TILT_DEG`] for longer than [`MAX_TILT_S`].
    Tilt {
        /// `phi` or `theta`.
        axis: anfis::Axis,
        /// The angle [deg].
        deg: f64,
    },
    /// The controller commanded something not finite.
    ControllerOutput,
    /// The state left the model's domain (not finite, pitch at its singularity, ten turns
    /// of roll or yaw, position beyond 10⁵ m).
    Domain(String),
}

impl std::fmt::Display for LossReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LossReason::Altitude { error_m } => write!(
                f,
                "altitude error {error_m:.1} m beyond {MAX_ALTITUDE_ERROR_M} m"
            ),
            LossReason::Tilt { axis, deg } => write!(
                f,
                "{axis} at {deg:.0}° beyond ±{MAX_TILT_DEG}° for more than {MAX_TILT_S} s"
            ),
            LossReason::ControllerOutput => f.write_str("controller output is not finite"),
            LossReason::Domain(why) => f.write_str(why),
        }
    }
}

/// A lost flight: when, and why. In JSON `{"t": …, "reason": "…"}`.
#[derive(Debug, Clone, PartialEq)]
pub struct Loss {
    /// Simulation time of detection [s].
    pub t: f64,
    /// Why.
    pub reason: LossReason,
}

impl Serialize for Loss {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Loss", 2)?;
        st.serialize_field("t", &self.t)?;
        st.serialize_field("reason", &self.reason.to_string())?;
        st.end()
    }
}

impl std::fmt::Display for Loss {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "lost at t = {:.2} s: {}", self.t, self.reason)
    }
}

/// |θ| beyond this is a runaway: η(Θ) is singular at θ = ±90°.
pub const RUNAWAY_PITCH: f64 = 89.0 * std::f64::consts::PI / 180.0;
/// |φ| or |ψ| beyond this [rad] (ten turns) is a runaway spin.
pub const RUNAWAY_ANGLE: f64 = 20.0 * std::f64::consts::PI;
/// |position| beyond this [m] is a runaway.
pub const RUNAWAY_POSITION: f64 = 1.0e5;

/// Why a state is outside the model's domain, if it is.
pub fn runaway(s: &[f64; NX]) -> Option<String> {
    if let Some(i) = s.iter().position(|v| !v.is_finite()) {
        return Some(format!("state component {i} is not finite"));
    }
    if s[idx::THETA].abs() >= RUNAWAY_PITCH {
        return Some(format!(
            "pitch reached {:.1}° (the Euler kinematics are singular at ±90°)",
            s[idx::THETA].to_degrees()
        ));
    }
    if s[idx::PHI].abs() >= RUNAWAY_ANGLE || s[idx::PSI].abs() >= RUNAWAY_ANGLE {
        return Some("roll or yaw exceeded ten turns".into());
    }
    if s[..3].iter().any(|v| v.abs() >= RUNAWAY_POSITION) {
        return Some("position exceeded 1e5 m".into());
    }
    None
}

/// Watches a flight's states for the rules above (a flight without a setpoint, for the
/// model's domain alone).
#[derive(Debug, Clone)]
pub struct Watch {
    z_setpoint: Option<f64>,
    /// Since when |φ|, |θ| have been beyond the tilt limit.
    tilted_since: [Option<f64>; 2],
}

impl Watch {
    /// A watch of a flight holding altitude `z_setpoint`, or of one without a controller.
    pub fn new(z_setpoint: Option<f64>) -> Watch {
        Watch {
            z_setpoint,
            tilted_since: [None; 2],
        }
    }

    /// The loss at time `t` with state `s`, if the flight is lost there.
    pub fn check(&mut self, t: f64, s: &[f64; NX]) -> Option<Loss> {
        let lost = |reason| Some(Loss { t, reason });
        if let Some(why) = runaway(s) {
            return lost(LossReason::Domain(why));
        }
        // Open loop: nothing holds a setpoint, only the model's domain can end it.
        let z_sp = self.z_setpoint?;
        let error_m = (s[idx::Z] - z_sp).abs();
        if error_m > MAX_ALTITUDE_ERROR_M {
            return lost(LossReason::Altitude { error_m });
        }
        let limit = MAX_TILT_DEG.to_radians();
        for (k, (axis, i)) in [
            (anfis::Axis::Phi, idx::PHI),
            (anfis::Axis::Theta, idx::THETA),
        ]
        .into_iter()
        .enumerate()
        {
            // Turns of roll count as upright again: the angle modulo a full turn.
            let a = (s[i] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            if a.abs() <= limit {
                self.tilted_since[k] = None;
                continue;
            }
            let since = *self.tilted_since[k].get_or_insert(t);
            if t - since > MAX_TILT_S + 1e-9 {
                return lost(LossReason::Tilt {
                    axis,
                    deg: a.to_degrees(),
                });
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_rule_and_its_time() {
        let mut s = [0.0; NX];
        let mut w = Watch::new(Some(1.0));
        assert_eq!(w.check(0.0, &s), None);
        s[idx::Z] = 11.5;
        let l = w.check(2.0, &s).unwrap();
        assert_eq!(l.t, 2.0);
        assert!(l.to_string().contains("altitude error 10.5 m"), "{l}");
        s[idx::Z] = 1.0;
        s[idx::PHI] = 100f64.to_radians();
        assert_eq!(w.check(3.0, &s), None);
        assert_eq!(w.check(3.5, &s), None);
        let l = w.check(3.51, &s).unwrap();
        assert!(l.to_string().contains("phi at 100°"), "{l}");
        // Upright again resets the clock; a full turn further is upright.
        let mut w = Watch::new(Some(0.0));
        assert_eq!(w.check(0.0, &s), None);
        s[idx::PHI] = 360f64.to_radians() + 0.1;
        assert_eq!(w.check(0.6, &s), None);
        s[idx::THETA] = 89.5f64.to_radians();
        assert!(matches!(
            w.check(0.7, &s).unwrap().reason,
            LossReason::Domain(_)
        ));
        // Without a controller only the domain counts.
        let mut w = Watch::new(None);
        s[idx::THETA] = 0.0;
        s[idx::Z] = 50.0;
        assert_eq!(w.check(5.0, &s), None);
        let j = serde_json::to_value(Loss {
            t: 1.5,
            reason: LossReason::ControllerOutput,
        })
        .unwrap();
        assert_eq!(j["t"], 1.5);
        assert_eq!(j["reason"], "controller output is not finite");
    }
}
