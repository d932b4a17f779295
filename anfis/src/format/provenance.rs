//! How a trained model was made — the `provenance` of a model file: the data's SHA-256,
//! the training options and per-epoch errors, the derivative filter of the flights the
//! data came from and the loops they flew, and what closed-loop tuning added (an
//! integral, per-axis gains, its record). Typed and strict.

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::fis::Fis;
use crate::format::controller::{FilterSettings, Integral};
use crate::train::{EpochRecord, Select, TrainOptions};

/// A data file a model was trained or validated on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DataRef {
    /// File name (not the path: the same data gives the same model wherever it lives).
    pub file: String,
    /// Data rows.
    pub rows: usize,
    /// SHA-256 of the file's bytes (hex).
    pub sha256: String,
}

/// How a trained model was made. Written with its keys sorted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// `anfis`.
    pub tool: String,
    /// The training tool's version.
    pub version: String,
    /// The training data.
    pub data: DataRef,
    /// The validation (checking) data, if any.
    pub validation: Option<DataRef>,
    /// The file training started from instead of a grid partition, if any.
    pub init_model: Option<String>,
    /// The derivative filter of the flights the data came from (`None` when the data was
    /// not written by `anfis collect`, or its variants used different filters).
    pub controller: Option<FilterSettings>,
    /// The control loops the data's rows came from (`z`; `phi`, `theta`, `psi`), when
    /// the sweep's manifest says.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub loops: Vec<String>,
    /// MFs per input.
    pub mfs: Vec<usize>,
    /// MF family per input (MATLAB names).
    pub mf_types: Vec<String>,
    /// Training options.
    pub options: TrainOptions,
    /// Per-epoch figures.
    pub epochs: Vec<EpochRecord>,
    /// Epoch of the saved system.
    pub best_epoch: usize,
    /// Its training RMSE.
    pub best_train_rmse: f64,
    /// Its validation RMSE.
    pub best_validation_rmse: Option<f64>,
    /// What selected it.
    pub selected_by: Select,
    /// The structure a search chose, with every candidate and why (absent when the
    /// structure was asked for, or `auto` kept MATLAB's grid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub structure: Option<crate::train::Choice>,
    /// The trained system's held-out RMSE beside a linear fit's, when the model did worse
    /// than the line on held-out rows (validation data or a search's folds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linear: Option<crate::train::LinearCheck>,
    /// Integral action added to this model's output by closed-loop tuning (U = model +
    /// Ki·∫e); the controller in the loop and the generated step apply it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integral: Option<Integral>,
    /// Per-axis gains closed-loop tuning gave a model shared by several loops (the
    /// attitude model), when it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis_gains: Option<AxisGains>,
    /// How closed-loop tuning changed the trained model, when it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tuning: Option<TuningRecord>,
}

/// Input and output gains of one loop on a shared model: that loop flies
/// U₀ + G·(f(kₑ·e, k_ė·ė) − U₀) ([`Fis::scaled`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisScale {
    /// G.
    pub output_gain: f64,
    /// (kₑ, k_ė).
    pub input_gains: [f64; 2],
}

/// The attitude model's gains per angle, about its hover output U₀.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisGains {
    /// U₀ = f(0, 0) of the shared model.
    pub level: f64,
    /// Roll.
    pub phi: AxisScale,
    /// Pitch.
    pub theta: AxisScale,
    /// Yaw.
    pub psi: AxisScale,
}

impl AxisGains {
    /// The three loops' gains (φ, θ, ψ).
    pub fn axes(&self) -> [AxisScale; 3] {
        [self.phi, self.theta, self.psi]
    }

    /// The shared model as each loop flies it; an error names the loop's gain
    /// (`theta.input_gains[0]`).
    pub fn apply(&self, fis: &Fis) -> Result<[Fis; 3]> {
        let one = |name: &str, s: &AxisScale| {
            fis.scaled(s.output_gain, &s.input_gains, self.level)
                .map_err(|e| e.within(name))
        };
        Ok([
            one("phi", &self.phi)?,
            one("theta", &self.theta)?,
            one("psi", &self.psi)?,
        ])
    }
}

/// A closed-loop tuning run (`anfis tune`): what it tuned, on which flights, how far it got.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuningRecord {
    /// The parameters tuned (`consequents`, `z_integral`, …).
    pub tuned: Vec<String>,
    /// The tuning configuration's seed.
    pub seed: u64,
    /// Flights in the tuning set.
    pub flights: usize,
    /// Generations run.
    pub generations: usize,
    /// Mean cost of the start point on the tuning set.
    pub start_cost: f64,
    /// Mean cost of the result.
    pub best_cost: f64,
    /// Best cost so far after each generation.
    pub best_cost_per_generation: Vec<f64>,
}
