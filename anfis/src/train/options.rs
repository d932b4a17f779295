//! What training is told and what it reports: the method, the model selection, MATLAB's
//! `anfisOptions` defaults (the one owner of them), each epoch's record and the result.

use serde::{Deserialize, Serialize};

use super::lse::MATLAB_RIDGE;
use crate::error::{Error, Result};
use crate::fis::Fis;

/// Most consequent parameters one least-squares pass solves for.
pub const MAX_UNKNOWNS: usize = 2_000;

/// Learning method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Least squares + back-propagation (MATLAB's default, method 1).
    Hybrid,
    /// Back-propagation only (MATLAB's method 0).
    Backprop,
}

impl Method {
    /// Both methods, with their names.
    pub const ALL: [(Method, &'static str); 2] =
        [(Method::Hybrid, "hybrid"), (Method::Backprop, "backprop")];
}

/// Which epoch's system to keep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Select {
    /// Minimum validation RMSE when validation data is given, else minimum training RMSE.
    Auto,
    /// Minimum training RMSE.
    Train,
    /// Minimum validation RMSE (requires validation data).
    Validation,
}

impl Select {
    /// The selections a user asks for by name (`auto` is what asking for none gives).
    pub const CHOSEN: [(Select, &'static str); 2] =
        [(Select::Train, "train"), (Select::Validation, "validation")];
}

/// Training options; defaults are MATLAB's `anfisOptions` defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainOptions {
    /// Epochs (MATLAB default 10).
    pub epochs: usize,
    /// Stop when the training RMSE reaches this (MATLAB default 0).
    pub error_goal: f64,
    /// Initial step size (MATLAB default 0.01).
    pub step_size: f64,
    /// Step-size decrease rate (MATLAB default 0.9).
    pub decrease_rate: f64,
    /// Step-size increase rate (MATLAB default 1.1).
    pub increase_rate: f64,
    /// Learning method.
    pub method: Method,
    /// Ridge λ of the least-squares pass (default 1e-6, MATLAB's RLS equivalent).
    pub ridge: f64,
    /// Model selection.
    pub select: Select,
}

impl Default for TrainOptions {
    fn default() -> Self {
        TrainOptions::MATLAB
    }
}

impl TrainOptions {
    /// MATLAB's `anfisOptions` defaults (Fuzzy Logic Toolbox documentation): 10 epochs,
    /// error goal 0, initial step size 0.01, decrease rate 0.9, increase rate 1.1, hybrid
    /// learning; ridge λ = 1e-6 reproduces its RLS started from 1e6·I. The one owner of the
    /// training defaults: `anfis train`'s flags and `pipeline.json` both start from here.
    pub const MATLAB: TrainOptions = TrainOptions {
        epochs: 10,
        error_goal: 0.0,
        step_size: 0.01,
        decrease_rate: 0.9,
        increase_rate: 1.1,
        method: Method::Hybrid,
        ridge: MATLAB_RIDGE,
        select: Select::Auto,
    };

    /// Checks ranges; errors name the field (`epochs`, `step_size`, …).
    pub fn check(&self) -> Result<()> {
        if self.epochs == 0 || self.epochs > 1_000_000 {
            return Err(Error::at("epochs", "must be between 1 and 1000000"));
        }
        let checks = [
            ("error_goal", self.error_goal, 0.0, false),
            ("step_size", self.step_size, 0.0, true),
            ("decrease_rate", self.decrease_rate, 0.0, true),
            ("increase_rate", self.increase_rate, 0.0, true),
            ("ridge", self.ridge, 0.0, false),
        ];
        for (flag, v, lo, strict) in checks {
            if !(v.is_finite() && if strict { v > lo } else { v >= lo }) {
                return Err(Error::at(
                    flag,
                    format!(
                        "must be a finite number {} {lo}, got {v}",
                        if strict { ">" } else { ">=" }
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// One epoch's figures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpochRecord {
    /// 1-based epoch.
    pub epoch: usize,
    /// Training RMSE.
    pub train_rmse: f64,
    /// Validation RMSE, when validation data is given.
    pub validation_rmse: Option<f64>,
    /// Step size used by this epoch's premise update.
    pub step_size: f64,
}

/// The outcome of training.
#[derive(Debug, Clone)]
pub struct TrainResult {
    /// The selected system.
    pub fis: Fis,
    /// Per-epoch figures.
    pub epochs: Vec<EpochRecord>,
    /// Epoch (1-based) of the selected system.
    pub best_epoch: usize,
    /// Training RMSE of the selected system.
    pub best_train_rmse: f64,
    /// Validation RMSE of the selected system.
    pub best_validation_rmse: Option<f64>,
    /// What selected it.
    pub selected_by: Select,
}
