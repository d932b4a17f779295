//! Physical and actuator parameters of the quadcopter, with the thesis's values as defaults.

use std::path::Path;

use serde::{Deserialize, Serialize};

use anfis::error::{Error, Result};

/// Raw plant parameters as read from a plant file; [`PlantParams::check`] turns them into
/// a [`Plant`] whose invariants hold.
///
/// Defaults are the thesis's Table "Parameter values for simulation" (m, g, l, I, C_T, C_D)
/// and the actuator choice (PWM 1000–2000 µs mapped linearly to 0–ω_max,
/// ω_max = 10,000 rpm, giving thrust/weight ≈ 2.3 and hover ≈ 1666 µs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantParams {
    /// Total mass m [kg] (thesis: 0.9).
    pub mass: f64,
    /// Gravity g [m/s²] (thesis: 9.81).
    pub gravity: f64,
    /// Arm length d [m] (thesis: 0.21).
    pub arm_length: f64,
    /// Moment of inertia about body x [kg·m²] (thesis: 1.467e-2).
    pub ixx: f64,
    /// Moment of inertia about body y [kg·m²] (thesis: 1.667e-2).
    pub iyy: f64,
    /// Moment of inertia about body z [kg·m²] (thesis: 1.325e-2).
    pub izz: f64,
    /// Thrust coefficient C_T [N/rpm²] (thesis: 4.980e-8).
    pub thrust_coeff: f64,
    /// Torque (drag) coefficient C_D [N·m/rpm²] (thesis: 5.804e-9).
    pub drag_coeff: f64,
    /// Motor speed at 2000 µs [rpm]; speed is linear in PWM from 1000 µs (0 rpm).
    pub omega_max_rpm: f64,
    /// Lower PWM limit [µs] (thesis design constraint: 1000).
    pub pwm_min: f64,
    /// Upper PWM limit [µs] (thesis design constraint: 2000).
    pub pwm_max: f64,
    /// First-order motor time constant [s]; 0 disables the lag (default, as in the thesis).
    pub motor_time_constant: f64,
    /// Sensor noise; zero by default.
    pub noise: NoiseParams,
}

/// Standard deviations of additive Gaussian measurement noise (0 disables).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NoiseParams {
    /// Altitude noise σ [m].
    pub z: f64,
    /// Euler-angle noise σ [rad].
    pub angle: f64,
    /// Seed of the noise generator.
    pub seed: u64,
}

impl Default for PlantParams {
    fn default() -> Self {
        PlantParams {
            mass: 0.9,
            gravity: 9.81,
            arm_length: 0.21,
            ixx: 1.467e-2,
            iyy: 1.667e-2,
            izz: 1.325e-2,
            thrust_coeff: 4.980e-8,
            drag_coeff: 5.804e-9,
            omega_max_rpm: 10_000.0,
            pwm_min: 1000.0,
            pwm_max: 2000.0,
            motor_time_constant: 0.0,
            noise: NoiseParams::default(),
        }
    }
}

/// Checked plant parameters: every field finite, masses and inertias positive, and the
/// actuator able to hover (ω_max > ω_e). Construct with [`PlantParams::check`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Plant {
    p: PlantParams,
}

impl std::ops::Deref for Plant {
    type Target = PlantParams;
    fn deref(&self) -> &PlantParams {
        &self.p
    }
}

impl Default for Plant {
    fn default() -> Self {
        PlantParams::default()
            .check()
            .expect("thesis defaults are valid")
    }
}

impl PlantParams {
    /// Validates the parameters; errors name the offending field.
    pub fn check(self) -> Result<Plant> {
        let positive = [
            ("mass", self.mass),
            ("gravity", self.gravity),
            ("arm_length", self.arm_length),
            ("ixx", self.ixx),
            ("iyy", self.iyy),
            ("izz", self.izz),
            ("thrust_coeff", self.thrust_coeff),
            ("drag_coeff", self.drag_coeff),
            ("omega_max_rpm", self.omega_max_rpm),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::at(
                    name,
                    format!("must be a finite number > 0, got {v}"),
                ));
            }
        }
        let nonneg = [
            ("motor_time_constant", self.motor_time_constant),
            ("noise.z", self.noise.z),
            ("noise.angle", self.noise.angle),
        ];
        for (name, v) in nonneg {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::at(
                    name,
                    format!("must be a finite number >= 0, got {v}"),
                ));
            }
        }
        if !(self.pwm_min.is_finite() && self.pwm_max.is_finite() && self.pwm_min < self.pwm_max) {
            return Err(Error::at(
                "pwm_max",
                format!(
                    "PWM limits must be finite with pwm_min < pwm_max, got {} and {}",
                    self.pwm_min, self.pwm_max
                ),
            ));
        }
        let hover = (self.mass * self.gravity / (4.0 * self.thrust_coeff)).sqrt();
        if self.omega_max_rpm <= hover {
            return Err(Error::at(
                "omega_max_rpm",
                format!(
                    "must exceed the hover speed {hover:.1} rpm, got {}",
                    self.omega_max_rpm
                ),
            ));
        }
        Ok(Plant { p: self })
    }

    /// Reads a plant file (JSON, or TOML when the extension is `.toml`); unknown keys are errors.
    pub fn from_file(path: &Path) -> Result<Plant> {
        let text = anfis::io::read_text(path)?;
        if crate::multirotor::airframe::is_airframe_text(&text) {
            return Err(Error::file(
                path,
                None,
                "this is a multirotor airframe (format \"anfis-multirotor\"); a plant file holds the thesis quadcopter's parameters — give the airframe's rigid-body twin in that form (datasets/hummingbird/rigid.json is the Hummingbird's), or fly the airframe itself through anfis.rotorpy (README, \"Someone else's physics\")",
            ));
        }
        let params: PlantParams = if path.extension().is_some_and(|e| e == "toml") {
            toml::from_str(&text).map_err(|e| {
                let line = e
                    .span()
                    .map(|s| text[..s.start.min(text.len())].lines().count().max(1));
                Error::file(path, line, e.message().to_string())
            })?
        } else {
            anfis::io::json::from_str(path, &text)?
        };
        params.check().map_err(|e| e.in_file(path))
    }
}

impl Plant {
    /// The raw parameters.
    pub fn params(&self) -> &PlantParams {
        &self.p
    }

    /// Hover speed ω_e = √(mg / (4 C_T)) [rpm] (thesis eq. "we": 6657.5 rpm).
    pub fn hover_rpm(&self) -> f64 {
        (self.mass * self.gravity / (4.0 * self.thrust_coeff)).sqrt()
    }

    /// Weight m·g [N], the altitude loop's feed-forward.
    pub fn weight(&self) -> f64 {
        self.mass * self.gravity
    }

    /// PWM [µs] that commands speed ω [rpm], before clamping.
    pub fn pwm_for_rpm(&self, omega: f64) -> f64 {
        self.pwm_min + (self.pwm_max - self.pwm_min) * omega / self.omega_max_rpm
    }

    /// Motor speed [rpm] for a PWM value already inside the limits.
    pub fn rpm_for_pwm(&self, pwm: f64) -> f64 {
        self.omega_max_rpm * (pwm - self.pwm_min) / (self.pwm_max - self.pwm_min)
    }
}
