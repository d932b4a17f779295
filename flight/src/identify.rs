//! Identifying the airframe's inertias with a bifilar pendulum (thesis Appendix
//! "Parameter determination", section "Moment of inertia"): the frame hangs from two
//! strings of length L a distance d apart; its period T of small torsional oscillations
//! about the vertical axis gives I = m·g·T²·d²/(16π²·L) (Amadi 2018, as the thesis cites).
//! T is the mean of timings of several oscillations, divided by their count.

use std::path::Path;

use serde::{Deserialize, Serialize};

use anfis::error::{Error, Result};

/// A bifilar-pendulum experiment: the frame, the rig and the timings per axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bifilar {
    /// Frame mass m [kg].
    pub mass: f64,
    /// Gravity g [m/s²].
    #[serde(default = "gravity")]
    pub g: f64,
    /// String length L [m].
    pub string_length: f64,
    /// Distance between the strings d [m].
    pub string_distance: f64,
    /// Oscillations per timing.
    #[serde(default = "ten")]
    pub oscillations: u32,
    /// Timings [s] of `oscillations` oscillations about each axis.
    pub timings: AxisTimings,
}

/// Timings per axis [s].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisTimings {
    /// About x.
    pub x: Vec<f64>,
    /// About y.
    pub y: Vec<f64>,
    /// About z.
    pub z: Vec<f64>,
}

fn gravity() -> f64 {
    9.81
}
fn ten() -> u32 {
    10
}

/// One axis identified.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisInertia {
    /// Mean timing [s].
    pub mean_timing: f64,
    /// Period of one oscillation [s].
    pub period: f64,
    /// I [kg·m²].
    pub inertia: f64,
}

/// The three axes identified.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Inertias {
    /// Ixx.
    pub x: AxisInertia,
    /// Iyy.
    pub y: AxisInertia,
    /// Izz.
    pub z: AxisInertia,
}

impl Bifilar {
    /// The thesis's experiment (Table "Results for the moment of inertia experiment":
    /// three timings of ten oscillations per axis; m = 0.9 kg, L = 0.24 m, d = 0.21 m).
    /// The table heads its second column "About x" too; it is the y axis.
    pub fn thesis() -> Bifilar {
        Bifilar {
            mass: 0.9,
            g: 9.81,
            string_length: 0.24,
            string_distance: 0.21,
            oscillations: 10,
            timings: AxisTimings {
                x: vec![12.15, 12.23, 12.15],
                y: vec![12.76, 13.15, 13.09],
                z: vec![13.32, 13.12, 13.41],
            },
        }
    }

    /// Reads an experiment file (JSON, fields as [`Bifilar`]); errors name the field.
    pub fn read(path: &Path) -> Result<Bifilar> {
        let text = anfis::io::read_text(path)?;
        let b: Bifilar = anfis::io::json::from_str(path, &text)?;
        b.check().map_err(|e| e.in_file(path))?;
        Ok(b)
    }

    /// Checks every number finite and positive, and at least one timing per axis.
    pub fn check(&self) -> Result<()> {
        for (name, v) in [
            ("mass", self.mass),
            ("g", self.g),
            ("string_length", self.string_length),
            ("string_distance", self.string_distance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::at(
                    name,
                    format!("must be a finite number > 0, got {v}"),
                ));
            }
        }
        if self.oscillations == 0 {
            return Err(Error::at("oscillations", "must be at least 1"));
        }
        for (name, v) in [
            ("mass", self.mass),
            ("g", self.g),
            ("string_length", self.string_length),
            ("string_distance", self.string_distance),
        ] {
            if v > 1e12 {
                return Err(Error::at(
                    name,
                    format!(
                        "{} is not a bench experiment (at most 1e12)",
                        anfis::error::num(v)
                    ),
                ));
            }
        }
        let t = &self.timings;
        for (axis, v) in [("x", &t.x), ("y", &t.y), ("z", &t.z)] {
            if v.is_empty() || v.len() > 1000 {
                return Err(Error::at(
                    format!("timings.{axis}"),
                    "give between 1 and 1000 timings",
                ));
            }
            if let Some(bad) = v
                .iter()
                .find(|x| !(x.is_finite() && **x > 0.0 && **x <= 1e9))
            {
                return Err(Error::at(
                    format!("timings.{axis}"),
                    format!(
                        "{} is not a positive time of at most 1e9 s",
                        anfis::error::num(*bad)
                    ),
                ));
            }
        }
        // Every input bounded, the products can still overflow: refuse rather than print inf.
        let i = self.inertias();
        for (axis, a) in [("x", i.x), ("y", i.y), ("z", i.z)] {
            if !(a.inertia.is_finite() && a.inertia > 0.0) {
                return Err(Error::at(
                    format!("timings.{axis}"),
                    format!(
                        "gives an inertia of {}: the numbers are out of any experiment's range",
                        anfis::error::num(a.inertia)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// I = m·g·T²·d²/(16π²·L) per axis.
    pub fn inertias(&self) -> Inertias {
        let axis = |v: &[f64]| {
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            let period = mean / self.oscillations as f64;
            let inertia = self.mass * self.g * period * period * self.string_distance.powi(2)
                / (16.0 * std::f64::consts::PI.powi(2) * self.string_length);
            AxisInertia {
                mean_timing: mean,
                period,
                inertia,
            }
        };
        Inertias {
            x: axis(&self.timings.x),
            y: axis(&self.timings.y),
            z: axis(&self.timings.z),
        }
    }
}

/// One axis identified beside the thesis's parameter table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisReport {
    /// Mean timing [s].
    pub mean_timing_s: f64,
    /// Period of one oscillation [s].
    pub period_s: f64,
    /// I [kg·m²].
    pub inertia: f64,
    /// The thesis's parameter table [kg·m²].
    pub thesis_table: f64,
    /// (inertia − table)/table.
    pub relative_difference: f64,
}

/// What `identify bifilar --json` prints: the experiment and each axis's inertia beside
/// the thesis's parameter table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BifilarReport {
    /// The experiment as read.
    pub experiment: Bifilar,
    /// `ixx`, `iyy`, `izz`.
    pub inertias: std::collections::BTreeMap<&'static str, AxisReport>,
}

impl BifilarReport {
    /// The experiment's inertias against `table` (the thesis's parameter table).
    pub fn new(experiment: Bifilar, table: &crate::quad::PlantParams) -> BifilarReport {
        let i = experiment.inertias();
        let row = |a: AxisInertia, t: f64| AxisReport {
            mean_timing_s: a.mean_timing,
            period_s: a.period,
            inertia: a.inertia,
            thesis_table: t,
            relative_difference: (a.inertia - t) / t,
        };
        let inertias = [
            ("ixx", row(i.x, table.ixx)),
            ("iyy", row(i.y, table.iyy)),
            ("izz", row(i.z, table.izz)),
        ]
        .into_iter()
        .collect();
        BifilarReport {
            experiment,
            inertias,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_timings_give_its_ixx_iyy_and_not_its_izz() {
        let i = Bifilar::thesis().inertias();
        // By hand: T = 1.217667 s → I = 0.9·9.81·T²·0.21²/(16π²·0.24) = 1.5233e-2.
        assert!((i.x.inertia - 1.5233e-2).abs() < 1e-6, "{i:?}");
        // Against the thesis's parameter table (1.467e-2, 1.667e-2, 1.325e-2): within 4 %
        // for x and y, 37 % high for z.
        let rel = |a: f64, b: f64| (a - b) / b;
        assert!(rel(i.x.inertia, 1.467e-2).abs() < 0.04);
        assert!(rel(i.y.inertia, 1.667e-2).abs() < 0.05);
        assert!(
            (rel(i.z.inertia, 1.325e-2) - 0.368).abs() < 0.01,
            "{}",
            rel(i.z.inertia, 1.325e-2)
        );
    }

    #[test]
    fn bad_experiments_name_the_field() {
        let mut b = Bifilar::thesis();
        b.timings.y = vec![];
        assert!(b.check().unwrap_err().to_string().contains("timings.y"));
        let mut b = Bifilar::thesis();
        b.string_length = 0.0;
        assert!(b.check().unwrap_err().to_string().contains("string_length"));
        let mut b = Bifilar::thesis();
        b.string_distance = 1e300;
        let e = b.check().unwrap_err().to_string();
        assert!(e.contains("string_distance") && e.len() < 200, "{e}");
        let mut b = Bifilar::thesis();
        b.mass = 1e12;
        b.g = 1e12;
        b.string_distance = 1e12;
        b.string_length = 1e-300;
        let e = b.check().unwrap_err().to_string();
        assert!(
            e.contains("timings.x") && e.contains("inertia of inf"),
            "{e}"
        );
    }
}
