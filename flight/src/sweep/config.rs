//! The sweep configuration file (`datasets/sweep.json`) and its checked form.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::control::{Derivative, Filtering, LoopInits, PdGains, PdSet};
use crate::design::{linearize_hover, place_poles, LoopSpec};
use crate::quad::{Plant, PlantParams, SimConfig};
use anfis::error::{Error, Result};

/// How one initial-condition component is chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Dist {
    /// Always this value.
    Fixed(f64),
    /// Uniform in [lo, hi].
    Range {
        /// [lo, hi].
        range: [f64; 2],
    },
    /// Cycles through these values (grids of several components form their product).
    Grid {
        /// The values.
        grid: Vec<f64>,
    },
}

impl Default for Dist {
    fn default() -> Self {
        Dist::Fixed(0.0)
    }
}

/// Initial-condition distribution; angles in degrees, rates in degrees per second.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitSpec {
    /// Altitude z₀ [m].
    pub z: Dist,
    /// Roll φ₀ [deg].
    pub phi_deg: Dist,
    /// Pitch θ₀ [deg].
    pub theta_deg: Dist,
    /// Yaw ψ₀ [deg].
    pub psi_deg: Dist,
    /// Vertical speed ż₀ [m/s].
    pub vz: Dist,
    /// Body rate p₀ [deg/s].
    pub p_deg_s: Dist,
    /// Body rate q₀ [deg/s].
    pub q_deg_s: Dist,
    /// Body rate r₀ [deg/s].
    pub r_deg_s: Dist,
}

/// Gains given per loop; `attitude` sets φ, θ and ψ together; missing loops keep the
/// thesis gains.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartialGains {
    /// Altitude loop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<PdGains>,
    /// φ, θ, ψ together.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attitude: Option<PdGains>,
    /// Roll loop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi: Option<PdGains>,
    /// Pitch loop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub theta: Option<PdGains>,
    /// Yaw loop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub psi: Option<PdGains>,
}

/// Design specs per loop, like [`PartialGains`].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartialSpecs {
    /// Altitude loop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<LoopSpec>,
    /// φ, θ, ψ together.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attitude: Option<LoopSpec>,
    /// Roll loop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi: Option<LoopSpec>,
    /// Pitch loop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub theta: Option<LoopSpec>,
    /// Yaw loop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub psi: Option<LoopSpec>,
}

/// One PD gain variant: thesis gains, given gains, or gains designed from specs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantSpec {
    /// Name recorded in the manifest.
    pub name: String,
    /// Gains per loop.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gains: Option<PartialGains>,
    /// Design specs per loop (pole placement on the linearized plant).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design: Option<PartialSpecs>,
}

/// Keep, per initial condition, only the variant of lowest cost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Selection {
    /// Weights of each axis's ITAE (z, φ, θ, ψ); errors in m and rad.
    #[serde(default = "unit_weights")]
    pub itae_weights: [f64; 4],
    /// Weight of the control effort ∫Σ((pwm − pwm_hover)/span)² dt.
    #[serde(default)]
    pub effort_weight: f64,
    /// Flights with a motor at a PWM limit for longer than this [s] are rejected
    /// (absent: no limit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_saturated_s: Option<f64>,
}

fn unit_weights() -> [f64; 4] {
    [1.0; 4]
}

fn default_sample_time() -> f64 {
    crate::quad::sim::THESIS_SAMPLE_TIME
}

fn default_substeps() -> usize {
    crate::quad::sim::DEFAULT_SUBSTEPS
}

fn one() -> usize {
    1
}

/// The raw sweep configuration as in the JSON file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepConfig {
    /// Seed of the initial-condition generator.
    pub seed: u64,
    /// Number of initial conditions (default: the size of the grid product).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flights: Option<usize>,
    /// Flight duration [s].
    pub duration: f64,
    /// Control period [s] (default 0.01, the thesis's).
    #[serde(default = "default_sample_time")]
    pub sample_time: f64,
    /// RK4 sub-steps per period.
    #[serde(default = "default_substeps")]
    pub substeps: usize,
    /// Keep every n-th control tick as a dataset row (default 1: all).
    #[serde(default = "one")]
    pub record_every: usize,
    /// Discretization of the PD loops' derivative filter (default `tustin`).
    #[serde(default)]
    pub derivative: Derivative,
    /// Initial filter state, one for every loop or per loop (default: the thesis preset,
    /// z = error, φ/θ/ψ = zero).
    #[serde(default)]
    pub filter_init: LoopInits,
    /// Initial-condition distribution.
    pub init: InitSpec,
    /// Gain variants (default: the thesis gains only).
    #[serde(default)]
    pub variants: Vec<VariantSpec>,
    /// Optional best-variant selection.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub selection: Option<Selection>,
    /// Plant file, relative to the config file (default: the thesis plant).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plant: Option<PathBuf>,
}

/// A variant with its resolved gains.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variant {
    /// Name.
    pub name: String,
    /// Gains of the four loops.
    pub gains: PdSet,
}

/// A checked sweep: every value in range, variants resolved to gains.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// How every flight's PD computes ė.
    pub filtering: Filtering,
    /// The configuration as read (echoed into the manifest).
    pub raw: SweepConfig,
    /// The plant.
    pub plant: Plant,
    /// Simulation settings.
    pub sim: SimConfig,
    /// Number of initial conditions.
    pub flights: usize,
    /// Resolved variants.
    pub variants: Vec<Variant>,
}

/// The values an initial-condition component may take: the state the plant model is
/// valid in (pitch strictly inside ±89°: the Euler kinematics are singular at ±90°).
fn bounds(name: &str) -> (f64, f64, bool) {
    match name {
        "z" => (-1e4, 1e4, true),
        "phi_deg" | "psi_deg" => (-180.0, 180.0, true),
        // The simulator stops a flight at |θ| ≥ 89° (quad::loss::RUNAWAY_PITCH).
        "theta_deg" => (-89.0, 89.0, false),
        "vz" => (-1e3, 1e3, true),
        _ => (-3600.0, 3600.0, true),
    }
}

fn check_dist(d: &Dist, name: &str) -> Result<usize> {
    let field = format!("init.{name}");
    let (lo, hi, closed) = bounds(name);
    let inside = |v: f64| {
        if closed {
            lo <= v && v <= hi
        } else {
            lo < v && v < hi
        }
    };
    let values: Vec<f64> = match d {
        Dist::Fixed(v) => vec![*v],
        Dist::Range { range } => range.to_vec(),
        Dist::Grid { grid } => grid.clone(),
    };
    if let Some(v) = values.iter().find(|v| v.is_finite() && !inside(**v)) {
        let (a, b) = if closed { ('[', ']') } else { ('(', ')') };
        return Err(Error::at(
            field,
            format!(
                "{} is outside {a}{lo}, {hi}{b}, where the plant model holds",
                if v.abs() < 1e6 {
                    format!("{v}")
                } else {
                    format!("{v:.3e}")
                }
            ),
        ));
    }
    match d {
        Dist::Fixed(v) if !v.is_finite() => Err(Error::at(field, "must be finite")),
        Dist::Range { range: [lo, hi] } if !(lo.is_finite() && hi.is_finite() && lo <= hi) => {
            Err(Error::at(field, "range must be finite with lo <= hi"))
        }
        Dist::Grid { grid } if grid.is_empty() || grid.iter().any(|v| !v.is_finite()) => Err(
            Error::at(field, "grid must be a non-empty list of finite numbers"),
        ),
        Dist::Grid { grid } => Ok(grid.len()),
        _ => Ok(1),
    }
}

impl InitSpec {
    /// The components with their names, in draw order.
    pub fn components(&self) -> [(&'static str, &Dist); 8] {
        [
            ("z", &self.z),
            ("phi_deg", &self.phi_deg),
            ("theta_deg", &self.theta_deg),
            ("psi_deg", &self.psi_deg),
            ("vz", &self.vz),
            ("p_deg_s", &self.p_deg_s),
            ("q_deg_s", &self.q_deg_s),
            ("r_deg_s", &self.r_deg_s),
        ]
    }
}

/// Per loop (z, φ, θ, ψ), the value given and the key it was given under: an angle's own
/// key wins over `attitude`, so that an error names what the user wrote.
fn merge<T: Copy>(
    z: Option<T>,
    att: Option<T>,
    each: [Option<T>; 3],
) -> [Option<(T, &'static str)>; 4] {
    let from = |own: Option<T>, name: &'static str| {
        own.map(|v| (v, name)).or(att.map(|v| (v, "attitude")))
    };
    [
        z.map(|v| (v, "z")),
        from(each[0], "phi"),
        from(each[1], "theta"),
        from(each[2], "psi"),
    ]
}

impl VariantSpec {
    /// The variant's gains on `plant`; `index` names it in errors (`variants[index]`).
    pub fn resolve(&self, plant: &Plant, index: usize) -> Result<Variant> {
        let field = |s: &str| format!("variants[{index}].{s}");
        if self.gains.is_some() && self.design.is_some() {
            return Err(Error::at(
                field("design"),
                "give either `gains` or `design`, not both",
            ));
        }
        let mut loops = PdSet::THESIS.loops();
        if let Some(g) = &self.gains {
            let set = merge(g.z, g.attitude, [g.phi, g.theta, g.psi]);
            for k in 0..4 {
                if let Some((v, _)) = set[k] {
                    loops[k] = v;
                }
            }
        }
        if let Some(d) = &self.design {
            let b = linearize_hover(plant).axis_gains();
            let set = merge(d.z, d.attitude, [d.phi, d.theta, d.psi]);
            for k in 0..4 {
                if let Some((spec, key)) = set[k] {
                    loops[k] = place_poles(b[k], &spec)
                        .map_err(|e| e.within(&field(&format!("design.{key}"))))?;
                }
            }
        }
        let gains = PdSet {
            z: loops[0],
            phi: loops[1],
            theta: loops[2],
            psi: loops[3],
        };
        gains.check().map_err(|e| e.within(&field("gains")))?;
        Ok(Variant {
            name: self.name.clone(),
            gains,
        })
    }
}

impl SweepConfig {
    /// Reads and checks a sweep file; errors name the file and the field.
    pub fn load(path: &Path) -> Result<Sweep> {
        let text = anfis::io::read_text(path)?;
        let raw: SweepConfig = anfis::io::json::from_str(path, &text)?;
        let base = path.parent().unwrap_or(Path::new("."));
        raw.check(base).map_err(|e| e.in_file(path))
    }

    /// Checks the configuration; `base` resolves a relative plant path.
    pub fn check(self, base: &Path) -> Result<Sweep> {
        let plant = match &self.plant {
            Some(p) => PlantParams::from_file(&base.join(p)).map_err(|e| match e {
                // The plant file's own errors name it; one that cannot be read at all is
                // reported as the config's `plant` field.
                Error::Io { .. } => Error::at("plant", e.to_string()),
                other => other,
            })?,
            None => Plant::default(),
        };
        let sim = SimConfig {
            sample_time: self.sample_time,
            substeps: self.substeps,
            duration: self.duration,
            ..SimConfig::default()
        };
        sim.check()?;
        if self.record_every == 0 {
            return Err(Error::at("record_every", "must be at least 1"));
        }
        let mut grid = 1usize;
        for (name, d) in self.init.components() {
            grid = grid.saturating_mul(check_dist(d, name)?);
        }
        let flights = self.flights.unwrap_or(grid);
        if flights == 0 || flights > 1_000_000 {
            return Err(Error::at("flights", "must be between 1 and 1000000"));
        }
        let specs = if self.variants.is_empty() {
            vec![VariantSpec {
                name: "thesis".into(),
                gains: None,
                design: None,
            }]
        } else {
            self.variants.clone()
        };
        let mut variants = Vec::with_capacity(specs.len());
        for (i, v) in specs.iter().enumerate() {
            if variants.iter().any(|w: &Variant| w.name == v.name) {
                return Err(Error::at(
                    format!("variants[{i}].name"),
                    format!("duplicate name `{}`", v.name),
                ));
            }
            variants.push(v.resolve(&plant, i)?);
        }
        // Every flight of the sweep is held in memory until selection (≈ 260 bytes a row).
        let rows = (flights as f64) * (variants.len() as f64) * (sim.periods() as f64 + 1.0);
        if rows > 2.0e7 {
            return Err(Error::at(
                "flights",
                format!("{flights} flights × {} variants × {} rows each is more than the 2e7 rows a sweep holds", variants.len(), sim.periods() + 1),
            ));
        }
        if let Some(s) = &self.selection {
            if s.itae_weights.iter().any(|w| !(w.is_finite() && *w >= 0.0)) {
                return Err(Error::at(
                    "selection.itae_weights",
                    "must be finite numbers >= 0",
                ));
            }
            if !(s.effort_weight.is_finite() && s.effort_weight >= 0.0) {
                return Err(Error::at(
                    "selection.effort_weight",
                    "must be a finite number >= 0",
                ));
            }
            if s.max_saturated_s
                .is_some_and(|m| !(m.is_finite() && m >= 0.0))
            {
                return Err(Error::at("selection.max_saturated_s", "must be >= 0"));
            }
        }
        Ok(Sweep {
            filtering: Filtering {
                sample_time: self.sample_time,
                derivative: self.derivative,
                init: self.filter_init,
            },
            raw: self,
            plant,
            sim,
            flights,
            variants,
        })
    }
}
