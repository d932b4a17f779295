//! A general multirotor airframe as read from a file: mass, full inertia, rotors at any
//! positions with their spin directions, rotor and motor coefficients, aerodynamics.
//!
//! The fields and their meaning are RotorPy's `Multirotor` parameters (rotorpy 3.0,
//! `rotorpy/vehicles/multirotor.py`, and `hummingbird_params.py` for the Hummingbird's
//! values), so an airframe file describes the same vehicle to both simulators; names are
//! snake case and grouped (`inertia`, `rotors`, `aero`).

use std::path::Path;

use serde::{Deserialize, Serialize};

use anfis::error::{Error, Result};

/// The `format` of a multirotor airframe file.
pub const FORMAT: &str = "anfis-multirotor";

/// The inertia tensor about the centre of mass, body axes [kg·m²].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inertia {
    /// I_xx.
    pub ixx: f64,
    /// I_yy.
    pub iyy: f64,
    /// I_zz.
    pub izz: f64,
    /// I_xy (0 for a symmetric frame).
    #[serde(default)]
    pub ixy: f64,
    /// I_xz.
    #[serde(default)]
    pub ixz: f64,
    /// I_yz.
    #[serde(default)]
    pub iyz: f64,
}

impl Inertia {
    /// The symmetric matrix.
    pub fn matrix(&self) -> [[f64; 3]; 3] {
        [
            [self.ixx, self.ixy, self.ixz],
            [self.ixy, self.iyy, self.iyz],
            [self.ixz, self.iyz, self.izz],
        ]
    }
}

/// One rotor: its hub relative to the centre of mass (body axes, z up) and its spin
/// direction (+1: its drag torque is +k_m·ω² about body z, RotorPy's `rotor_directions`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rotor {
    /// Hub position [m].
    pub position: [f64; 3],
    /// +1 or −1.
    pub direction: f64,
}

/// Aerodynamic coefficients (RotorPy's `aero=True` model); all 0 turns a term off.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Aero {
    /// Parasitic drag along body x [N/(m/s)²].
    pub c_dx: f64,
    /// Along body y.
    pub c_dy: f64,
    /// Along body z.
    pub c_dz: f64,
    /// Rotor drag (H force) in the rotor plane [N/(rad/s · m/s)].
    pub k_d: f64,
    /// Induced inflow, along the rotor axis [N/(rad/s · m/s)].
    pub k_z: f64,
    /// Translational lift [N/(m/s)²].
    pub k_h: f64,
    /// Flapping moment [N·m/(rad/s · m/s)].
    pub k_flap: f64,
}

/// The raw airframe of a file; [`AirframeParams::check`] makes an [`Airframe`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AirframeParams {
    /// [`FORMAT`].
    pub format: String,
    /// What the airframe is and where its numbers come from.
    #[serde(default)]
    pub source: String,
    /// Mass [kg].
    pub mass: f64,
    /// Gravity [m/s²] (RotorPy: 9.81).
    #[serde(default = "default_gravity")]
    pub gravity: f64,
    /// Inertia.
    pub inertia: Inertia,
    /// The rotors, at least four.
    pub rotors: Vec<Rotor>,
    /// Thrust coefficient k_η [N/(rad/s)²]: T = k_η·ω².
    pub k_eta: f64,
    /// Yaw-moment coefficient k_m [N·m/(rad/s)²].
    pub k_m: f64,
    /// First-order motor time constant [s].
    pub tau_m: f64,
    /// Least rotor speed [rad/s].
    pub rotor_speed_min: f64,
    /// Greatest rotor speed [rad/s].
    pub rotor_speed_max: f64,
    /// Aerodynamics.
    #[serde(default)]
    pub aero: Aero,
    /// RotorPy's attitude gains for this airframe (its `quad_params` `kp_att`, `kd_att`,
    /// which its `SE3Control` reads): carried so that RotorPy's controller flies the
    /// airframe as RotorPy tuned it. Not used by our controllers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotorpy: Option<RotorPyGains>,
}

/// RotorPy's attitude gains of an airframe.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorPyGains {
    /// Attitude P gain [1/s²].
    pub kp_att: f64,
    /// Attitude D gain [1/s].
    pub kd_att: f64,
}

fn default_gravity() -> f64 {
    9.81
}

/// A checked airframe: finite numbers, positive mass, inertia positive definite, at least
/// four rotors with directions ±1 whose allocation (thrust and three moments from rotor
/// thrusts) has full rank, rotor speeds 0 ≤ min < max, able to hover.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Airframe {
    p: AirframeParams,
}

impl std::ops::Deref for Airframe {
    type Target = AirframeParams;
    fn deref(&self) -> &AirframeParams {
        &self.p
    }
}

fn finite_pos(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::at(
            name,
            format!("must be a finite number > 0, got {v}"),
        ))
    }
}

fn finite_nonneg(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::at(
            name,
            format!("must be a finite number >= 0, got {v}"),
        ))
    }
}

impl AirframeParams {
    /// Validates; errors name the field.
    pub fn check(self) -> Result<Airframe> {
        if self.format != FORMAT {
            return Err(Error::at(
                "format",
                format!("must be \"{FORMAT}\", got {:?}", self.format),
            ));
        }
        finite_pos("mass", self.mass)?;
        finite_pos("gravity", self.gravity)?;
        finite_pos("k_eta", self.k_eta)?;
        finite_pos("k_m", self.k_m)?;
        finite_pos("tau_m", self.tau_m)?;
        finite_nonneg("rotor_speed_min", self.rotor_speed_min)?;
        finite_pos("rotor_speed_max", self.rotor_speed_max)?;
        if self.rotor_speed_min >= self.rotor_speed_max {
            return Err(Error::at(
                "rotor_speed_min",
                "must be below rotor_speed_max",
            ));
        }
        let a = self.aero;
        for (n, v) in [
            ("aero.c_dx", a.c_dx),
            ("aero.c_dy", a.c_dy),
            ("aero.c_dz", a.c_dz),
            ("aero.k_d", a.k_d),
            ("aero.k_z", a.k_z),
            ("aero.k_h", a.k_h),
            ("aero.k_flap", a.k_flap),
        ] {
            finite_nonneg(n, v)?;
        }
        if let Some(g) = self.rotorpy {
            finite_pos("rotorpy.kp_att", g.kp_att)?;
            finite_pos("rotorpy.kd_att", g.kd_att)?;
        }
        let i = self.inertia;
        for (n, v) in [
            ("inertia.ixx", i.ixx),
            ("inertia.iyy", i.iyy),
            ("inertia.izz", i.izz),
        ] {
            finite_pos(n, v)?;
        }
        for (n, v) in [
            ("inertia.ixy", i.ixy),
            ("inertia.ixz", i.ixz),
            ("inertia.iyz", i.iyz),
        ] {
            if !v.is_finite() {
                return Err(Error::at(n, format!("must be finite, got {v}")));
            }
        }
        // Sylvester's criterion: the leading minors of a positive-definite matrix are > 0.
        let m = i.matrix();
        let d2 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        if d2 <= 0.0 || super::det3(&m) <= 0.0 {
            return Err(Error::at("inertia", "must be positive definite"));
        }
        if self.rotors.len() < 4 || self.rotors.len() > 16 {
            return Err(Error::at(
                "rotors",
                format!("needs 4 to 16 rotors, got {}", self.rotors.len()),
            ));
        }
        for (k, r) in self.rotors.iter().enumerate() {
            if r.position.iter().any(|v| !v.is_finite()) {
                return Err(Error::at(format!("rotors[{k}].position"), "must be finite"));
            }
            if r.direction != 1.0 && r.direction != -1.0 {
                return Err(Error::at(
                    format!("rotors[{k}].direction"),
                    format!("must be 1 or -1, got {}", r.direction),
                ));
            }
        }
        let cols = super::wrench_columns(&self.rotors, self.k_m / self.k_eta);
        let af = Airframe { p: self };
        if super::solve4(super::gram(&cols), [1.0; 4]).is_none() {
            return Err(Error::at(
                "rotors",
                "the rotors cannot produce every thrust and moment (their allocation matrix is singular)",
            ));
        }
        let hover = af.hover_speed();
        if hover.is_nan() || hover >= af.rotor_speed_max {
            return Err(Error::at(
                "rotor_speed_max",
                format!(
                    "must exceed the hover speed {hover:.1} rad/s, got {}",
                    af.rotor_speed_max
                ),
            ));
        }
        Ok(af)
    }

    /// Reads an airframe file (JSON; unknown keys are errors).
    pub fn from_file(path: &Path) -> Result<Airframe> {
        AirframeParams::from_text(path, &anfis::io::read_text(path)?)
    }

    /// [`AirframeParams::from_file`] of a file's text already read (`path` names it in
    /// errors).
    pub fn from_text(path: &Path, text: &str) -> Result<Airframe> {
        let p: AirframeParams = anfis::io::json::from_str(path, text)?;
        p.check().map_err(|e| e.in_file(path))
    }
}

impl Airframe {
    /// The rotor speed at which all rotors together carry the weight, level and at rest
    /// [rad/s]: √(m g / (n k_η)).
    pub fn hover_speed(&self) -> f64 {
        (self.mass * self.gravity / (self.rotors.len() as f64 * self.k_eta)).sqrt()
    }

    /// Thrust at full speed over weight.
    pub fn thrust_to_weight(&self) -> f64 {
        self.rotors.len() as f64 * self.k_eta * self.rotor_speed_max.powi(2)
            / (self.mass * self.gravity)
    }

    /// The raw parameters.
    pub fn params(&self) -> &AirframeParams {
        &self.p
    }

    /// The moment arm l of an airframe the thesis's torque map holds for, up to the rotor
    /// order and the spin sense: four rotors in the plane of the centre of mass at
    /// (±l, ±l), one per quadrant, the pairs spinning alike on the diagonals, a diagonal
    /// inertia and motors that run from 0. Why not, naming the field, otherwise.
    pub fn thesis_arm(&self) -> Result<f64> {
        let no = |why: &str| Err(Error::at("rotors", format!("no thesis-model twin: {why}")));
        if self.rotors.len() != 4 {
            return no("the thesis's model has four rotors");
        }
        if self.rotor_speed_min != 0.0 {
            return Err(Error::at(
                "rotor_speed_min",
                "no thesis-model twin: the thesis's motors run from 0 rpm",
            ));
        }
        let i = self.inertia;
        if i.ixy != 0.0 || i.ixz != 0.0 || i.iyz != 0.0 {
            return Err(Error::at(
                "inertia",
                "no thesis-model twin: the thesis's model has a diagonal inertia",
            ));
        }
        let l = self.rotors[0].position[0].abs();
        let square = self.rotors.iter().all(|r| {
            (r.position[0].abs() - l).abs() <= 1e-9 * l
                && (r.position[1].abs() - l).abs() <= 1e-9 * l
                && r.position[2] == 0.0
        });
        let mut seen: Vec<(bool, bool)> = self
            .rotors
            .iter()
            .map(|r| (r.position[0] > 0.0, r.position[1] > 0.0))
            .collect();
        seen.sort();
        seen.dedup();
        if !(l > 0.0 && square && seen.len() == 4) {
            return no("the rotors are not at (±l, ±l, 0), one per quadrant");
        }
        // The pairs spinning alike sit on a diagonal: x·y has the same sign for both.
        let diagonal = self.rotors.iter().all(|a| {
            self.rotors.iter().all(|b| {
                a.direction != b.direction
                    || (a.position[0] * a.position[1]).signum()
                        == (b.position[0] * b.position[1]).signum()
            })
        });
        if !diagonal {
            return no("the rotors spinning alike are not on a diagonal");
        }
        Ok(l)
    }
}

/// The `format` a JSON text declares, if it is JSON and declares one: how the plant reader
/// tells an airframe file (and a rate plant) from the thesis's fields.
pub fn format_of(text: &str) -> Option<String> {
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    v.get("format")?.as_str().map(str::to_owned)
}
