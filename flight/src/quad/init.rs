//! The one initial-condition type: what `simulate --init`, the sweep's draws and the
//! verification cases all start a flight from.

use serde::{Deserialize, Serialize};

use super::dynamics::{idx, NX};
use super::loss::runaway;
use anfis::error::{Error, Result};

/// A flight's initial state in the units people write: position [m], world-frame
/// velocity [m/s], Euler angles [deg], body rates [deg/s]. Components not given are 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialCondition {
    /// x [m].
    pub x: f64,
    /// y [m].
    pub y: f64,
    /// z [m].
    pub z: f64,
    /// ẋ [m/s].
    pub vx: f64,
    /// ẏ [m/s].
    pub vy: f64,
    /// ż [m/s].
    pub vz: f64,
    /// φ [deg].
    pub phi: f64,
    /// θ [deg].
    pub theta: f64,
    /// ψ [deg].
    pub psi: f64,
    /// p [deg/s].
    pub p: f64,
    /// q [deg/s].
    pub q: f64,
    /// r [deg/s].
    pub r: f64,
}

impl InitialCondition {
    /// The component names, in state order.
    pub const KEYS: [&'static str; NX] = [
        "x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r",
    ];

    /// Altitude and attitude only (z [m]; φ, θ, ψ [deg]), the rest zero.
    pub const fn attitude(z: f64, phi: f64, theta: f64, psi: f64) -> Self {
        InitialCondition {
            x: 0.0,
            y: 0.0,
            z,
            vx: 0.0,
            vy: 0.0,
            vz: 0.0,
            phi,
            theta,
            psi,
            p: 0.0,
            q: 0.0,
            r: 0.0,
        }
    }

    fn values(&self) -> [f64; NX] {
        [
            self.x, self.y, self.z, self.vx, self.vy, self.vz, self.phi, self.theta, self.psi,
            self.p, self.q, self.r,
        ]
    }

    /// Sets the component named `key` (one of [`InitialCondition::KEYS`]).
    pub fn set(&mut self, key: &str, value: f64) -> Result<()> {
        let slot = match key {
            "x" => &mut self.x,
            "y" => &mut self.y,
            "z" => &mut self.z,
            "vx" => &mut self.vx,
            "vy" => &mut self.vy,
            "vz" => &mut self.vz,
            "phi" => &mut self.phi,
            "theta" => &mut self.theta,
            "psi" => &mut self.psi,
            "p" => &mut self.p,
            "q" => &mut self.q,
            "r" => &mut self.r,
            _ => {
                return Err(Error::at(
                    key,
                    format!("unknown component (expected {})", Self::KEYS.join(", ")),
                ))
            }
        };
        *slot = value;
        Ok(())
    }

    /// The plant state (SI units, radians).
    pub fn state(&self) -> [f64; NX] {
        let v = self.values();
        let mut s = [0.0; NX];
        for (i, x) in v.iter().enumerate() {
            let angular = (idx::PHI..=idx::PSI).contains(&i) || i >= idx::P;
            s[i] = if angular { x.to_radians() } else { *x };
        }
        s
    }

    /// Checks that a flight can start here: every component finite, inside the model's
    /// domain (|θ| < 89°, the Euler kinematics are singular at ±90°). Errors name the
    /// component.
    pub fn check(&self) -> Result<()> {
        for (k, v) in Self::KEYS.iter().zip(self.values()) {
            if !v.is_finite() {
                return Err(Error::at(*k, format!("must be finite, got {v}")));
            }
        }
        if let Some(why) = runaway(&self.state()) {
            let field = if self.theta.abs() >= 89.0 {
                "theta"
            } else {
                "z"
            };
            return Err(Error::at(
                field,
                format!("not a valid initial state: {why}"),
            ));
        }
        Ok(())
    }
}

impl InitialCondition {
    /// `KEY=VALUE,…` with keys x, y, z [m], vx, vy, vz [m/s], phi, theta, psi [deg],
    /// p, q, r [deg/s]; unnamed components are 0. Checked; errors name the key.
    pub fn parse(text: &str) -> Result<InitialCondition> {
        let mut ic = InitialCondition::default();
        for (k, v) in anfis::io::kv::parse(text)? {
            ic.set(&k, v)?;
        }
        ic.check()?;
        Ok(ic)
    }
}

/// A setpoint from `KEY=VALUE,…` with keys z [m], phi, theta, psi [deg] (unnamed ones 0),
/// in (m, rad), checked by [`check_setpoint`]; errors name the key.
pub fn parse_setpoint(text: &str) -> Result<[f64; 4]> {
    let mut sp = [0.0; 4];
    for (k, v) in anfis::io::kv::parse(text)? {
        match anfis::Axis::from_name(&k) {
            Some(anfis::Axis::Z) => sp[0] = v,
            Some(a) => sp[a.index()] = v.to_radians(),
            None => {
                return Err(Error::at(
                    k.as_str(),
                    "unknown key (expected z, phi, theta, psi)",
                ))
            }
        }
    }
    check_setpoint(sp)?;
    Ok(sp)
}

/// Checks a setpoint (z [m], φ, θ, ψ [rad]) lies where the model holds, as an initial
/// state must: finite, |z| below the position bound, |θ| below the Euler singularity,
/// |φ| and |ψ| within ten turns. Errors name the component (`z`, `phi`, …).
pub fn check_setpoint(sp: [f64; 4]) -> Result<()> {
    let names = ["z", "phi", "theta", "psi"];
    for (k, v) in names.iter().zip(sp) {
        if !v.is_finite() {
            return Err(Error::at(*k, "must be finite"));
        }
    }
    let mut s = [0.0; crate::quad::NX];
    s[idx::Z] = sp[0];
    s[idx::PHI] = sp[1];
    s[idx::THETA] = sp[2];
    s[idx::PSI] = sp[3];
    if let Some(why) = runaway(&s) {
        let k = if sp[0].abs() >= crate::quad::loss::RUNAWAY_POSITION {
            0
        } else if sp[2].abs() >= crate::quad::loss::RUNAWAY_PITCH {
            2
        } else if sp[1].abs() >= sp[3].abs() {
            1
        } else {
            3
        };
        return Err(Error::at(
            names[k],
            format!("not a setpoint the model holds: {why}"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degrees_become_radians_only_for_angles_and_rates() {
        let mut ic = InitialCondition::attitude(2.0, 90.0, 0.0, -45.0);
        ic.set("q", 180.0).unwrap();
        ic.set("vx", 3.0).unwrap();
        let s = ic.state();
        assert_eq!(s[idx::Z], 2.0);
        assert_eq!(s[idx::VX], 3.0);
        assert!((s[idx::PHI] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((s[idx::PSI] + std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert!((s[idx::Q] - std::f64::consts::PI).abs() < 1e-15);
        assert!(ic.set("w", 1.0).is_err());
    }

    #[test]
    fn check_names_the_component() {
        let e = InitialCondition::attitude(0.0, 0.0, 95.0, 0.0)
            .check()
            .unwrap_err();
        assert!(e.to_string().contains("theta"), "{e}");
        let e = InitialCondition::attitude(f64::NAN, 0.0, 0.0, 0.0)
            .check()
            .unwrap_err();
        assert!(e.to_string().contains("`z`"), "{e}");
    }
}
