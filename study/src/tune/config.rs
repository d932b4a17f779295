//! `TUNE.json` (`datasets/tune.json`): the tuning set, the cost, the start of the PID and
//! the optimizer's settings of each stage, checked into [`CheckedTune`] before a flight
//! is flown.

use anfis::control::{Integral, PdSet};
use anfis::quad::{Plant, SimConfig};
use anfis::sweep::config::VariantSpec;
use serde::{Deserialize, Serialize};

use crate::sets::{SetFlight, SetSpec, TUNE_SALT};

/// The cost of one flight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CostSpec {
    /// Weights of the ITAE of z [m·s²], φ, θ, ψ [rad·s²].
    pub itae_weights: [f64; 4],
    /// Weight of ∫Σ((pwm − pwm_hover)/span)² dt.
    pub effort_weight: f64,
    /// Weight per second at a PWM limit.
    pub saturation_weight: f64,
    /// Added when the flight leaves the model's domain.
    pub divergence_penalty: f64,
}

impl Default for CostSpec {
    fn default() -> Self {
        CostSpec {
            itae_weights: [1.0; 4],
            effort_weight: 0.05,
            saturation_weight: 1.0,
            divergence_penalty: 1000.0,
        }
    }
}

/// The optimizer's settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SearchSpec {
    /// Most generations (the run is deterministic when it stops here, not on the clock).
    pub generations: usize,
    /// Initial step size in the scaled coordinates.
    pub sigma: f64,
    /// Population per generation (default: CMA-ES's 4 + ⌊3 ln n⌋).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub population: Option<usize>,
}

impl Default for SearchSpec {
    fn default() -> Self {
        SearchSpec {
            generations: 100,
            sigma: 0.3,
            population: None,
        }
    }
}

/// A tuning configuration (`datasets/tune.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TuneConfig {
    /// Seed of the tuning set (mixed with [`TUNE_SALT`]).
    pub seed: u64,
    /// Flights in the tuning set.
    pub flights: usize,
    /// Length of each flight [s].
    pub duration: f64,
    /// What the flights are drawn from.
    pub set: SetSpec,
    /// The cost of a flight.
    pub cost: CostSpec,
    /// Integral action on U₁ for both controllers, its anti-windup limit as a fraction of
    /// the nominal weight m·g (0: no integral action).
    pub z_integral_limit: f64,
    /// Where the PID starts (a sweep variant's gains or design; default: the thesis's).
    pub pd_start: VariantSpec,
    /// The optimizer, for the PID.
    pub pd_search: SearchSpec,
    /// The optimizer, for the ANFIS models' input and output gains (first stage).
    pub anfis_scale_search: SearchSpec,
    /// The optimizer, for those gains and every consequent (second stage; 0 generations
    /// skips it).
    pub anfis_search: SearchSpec,
}

impl Default for TuneConfig {
    fn default() -> Self {
        TuneConfig {
            seed: 1,
            flights: 24,
            duration: 10.0,
            set: SetSpec::default(),
            cost: CostSpec::default(),
            z_integral_limit: 0.3,
            pd_start: VariantSpec {
                name: "start".into(),
                gains: None,
                design: None,
            },
            pd_search: SearchSpec::default(),
            anfis_scale_search: SearchSpec::default(),
            anfis_search: SearchSpec::default(),
        }
    }
}

/// A checked configuration.
#[derive(Debug, Clone)]
pub struct CheckedTune {
    /// As read.
    pub raw: TuneConfig,
    /// The tuning set.
    pub set: Vec<SetFlight>,
    /// Where the PID starts.
    pub pd_start: PdSet,
}

/// Most flights a tuning set may hold.
pub const MAX_FLIGHTS: usize = 10_000;

impl TuneConfig {
    /// Reads and checks a tuning file; errors name the file and the field.
    pub fn load(path: &std::path::Path, plant: &Plant) -> anfis::Result<CheckedTune> {
        let raw: TuneConfig = anfis::io::json::read(path)?;
        raw.check(plant).map_err(|e| e.in_file(path))
    }

    /// Checks every value and draws the tuning set.
    pub fn check(self, plant: &Plant) -> anfis::Result<CheckedTune> {
        use anfis::Error;
        if self.flights == 0 || self.flights > MAX_FLIGHTS {
            return Err(Error::at(
                "flights",
                format!("must be between 1 and {MAX_FLIGHTS}"),
            ));
        }
        if !(self.duration.is_finite() && self.duration > 0.0 && self.duration <= 600.0) {
            return Err(Error::at(
                "duration",
                "must be a number of seconds in (0, 600]",
            ));
        }
        self.set.check().map_err(|e| e.within("set"))?;
        let c = &self.cost;
        if c.itae_weights.iter().any(|w| !(w.is_finite() && *w >= 0.0)) {
            return Err(Error::at(
                "cost.itae_weights",
                "must be finite numbers >= 0",
            ));
        }
        for (name, v) in [
            ("cost.effort_weight", c.effort_weight),
            ("cost.saturation_weight", c.saturation_weight),
            ("cost.divergence_penalty", c.divergence_penalty),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::at(
                    name,
                    format!("must be a finite number >= 0, got {v}"),
                ));
            }
        }
        if !(self.z_integral_limit.is_finite() && (0.0..=1.0).contains(&self.z_integral_limit)) {
            return Err(Error::at(
                "z_integral_limit",
                "must be a fraction of m·g in [0, 1]",
            ));
        }
        for (name, s) in [
            ("pd_search", &self.pd_search),
            ("anfis_scale_search", &self.anfis_scale_search),
            ("anfis_search", &self.anfis_search),
        ] {
            let least = if name == "anfis_search" { 0 } else { 1 };
            if s.generations < least || s.generations > 100_000 {
                return Err(Error::at(
                    format!("{name}.generations"),
                    format!("must be between {least} and 100000"),
                ));
            }
            if !(s.sigma.is_finite() && s.sigma > 0.0) {
                return Err(Error::at(
                    format!("{name}.sigma"),
                    "must be a finite number > 0",
                ));
            }
            if s.population.is_some_and(|p| !(2..=1000).contains(&p)) {
                return Err(Error::at(
                    format!("{name}.population"),
                    "must be between 2 and 1000",
                ));
            }
        }
        let pd_start = self
            .pd_start
            .resolve(plant, 0)
            .map_err(|e| match e {
                Error::Input {
                    message,
                    origin: anfis::error::Origin::Field(f),
                } => Error::at(f.replacen("variants[0]", "pd_start", 1), message),
                other => other,
            })?
            .gains;
        let set = self.set.draw("tune", self.flights, self.seed ^ TUNE_SALT);
        Ok(CheckedTune {
            raw: self,
            set,
            pd_start,
        })
    }
}

impl CheckedTune {
    /// The flights' simulation settings at the controller's `sample_time`.
    pub fn sim(&self, sample_time: f64) -> SimConfig {
        SimConfig {
            sample_time,
            duration: self.raw.duration,
            ..SimConfig::default()
        }
    }

    /// U₁'s integral action with gain `ki` and the configured anti-windup limit on
    /// `plant` (`None` when the configuration allows none).
    pub fn z_integral(&self, plant: &Plant, ki: f64) -> Option<Integral> {
        (self.raw.z_integral_limit > 0.0).then(|| Integral {
            ki,
            limit: self.raw.z_integral_limit * plant.weight(),
        })
    }
}
