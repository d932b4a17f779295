//! What to train: the structure (MFs per input, their family, consequent order) and the
//! options, as `anfis train`'s flags and `pipeline.json`'s `train` section both give it.
//! Checked once, against the number of inputs, before any work starts.

use serde::{Deserialize, Serialize};

use super::genfis::Order;
use super::hybrid::{Method, Select, TrainOptions};
use crate::error::{Error, Result};
use crate::fis::MfKind;

/// Most rules a grid partition may have.
pub const MAX_RULES: u128 = 100_000;

/// One value for every input, or one per input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PerInput<T> {
    /// The same for every input.
    All(T),
    /// One per input, in input order.
    Each(Vec<T>),
}

impl<T: Clone> PerInput<T> {
    /// Expanded to `n` inputs; `field` names the setting in the error.
    pub fn expand(&self, field: &str, n: usize) -> Result<Vec<T>> {
        match self {
            PerInput::All(v) => Ok(vec![v.clone(); n]),
            PerInput::Each(v) if v.len() == 1 => Ok(vec![v[0].clone(); n]),
            PerInput::Each(v) if v.len() == n => Ok(v.clone()),
            PerInput::Each(v) => Err(Error::at(
                field,
                format!(
                    "gives {} values for {n} inputs (give one, or one per input)",
                    v.len()
                ),
            )),
        }
    }
}

/// The training request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainSpec {
    /// MFs per input (2–64).
    pub mfs: PerInput<usize>,
    /// MF family per input (`gbellmf` or `gbell`, …).
    pub mf_type: PerInput<String>,
    /// Consequent order (`linear` or `constant`).
    pub order: Order,
    /// Epochs.
    pub epochs: usize,
    /// Error goal.
    pub error_goal: f64,
    /// Initial step size.
    pub step_size: f64,
    /// Step-size decrease rate.
    pub decrease_rate: f64,
    /// Step-size increase rate.
    pub increase_rate: f64,
    /// Learning method.
    pub method: Method,
    /// Ridge λ of the least-squares pass (1e-6 reproduces MATLAB's RLS).
    pub ridge: f64,
    /// Which epoch's system to keep.
    pub select: Select,
}

impl Default for TrainSpec {
    /// MATLAB's `anfis` defaults with `genfis1`'s: 5 gbellmf per input, linear consequents.
    fn default() -> Self {
        let o = TrainOptions::MATLAB;
        TrainSpec {
            mfs: PerInput::All(5),
            mf_type: PerInput::All(MfKind::GBell.name().into()),
            order: Order::First,
            epochs: o.epochs,
            error_goal: o.error_goal,
            step_size: o.step_size,
            decrease_rate: o.decrease_rate,
            increase_rate: o.increase_rate,
            method: o.method,
            ridge: o.ridge,
            select: o.select,
        }
    }
}

/// A checked [`TrainSpec`] for a given number of inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedTrain {
    /// MFs per input.
    pub mfs: Vec<usize>,
    /// Family per input.
    pub kinds: Vec<MfKind>,
    /// Consequent order.
    pub order: Order,
    /// Options.
    pub opts: TrainOptions,
}

impl TrainSpec {
    /// The options part.
    pub fn options(&self) -> TrainOptions {
        TrainOptions {
            epochs: self.epochs,
            error_goal: self.error_goal,
            step_size: self.step_size,
            decrease_rate: self.decrease_rate,
            increase_rate: self.increase_rate,
            method: self.method,
            ridge: self.ridge,
            select: self.select,
        }
    }

    /// Checks everything for a system of `n_inputs` inputs; errors name the field
    /// (`mfs`, `mf_type`, `epochs`, …).
    pub fn check(&self, n_inputs: usize) -> Result<CheckedTrain> {
        let mfs = self.mfs.expand("mfs", n_inputs)?;
        if let Some(m) = mfs.iter().find(|m| !(2..=64).contains(*m)) {
            return Err(Error::at(
                "mfs",
                format!("{m}: each count must be between 2 and 64"),
            ));
        }
        let rules: u128 = mfs.iter().map(|&m| m as u128).product();
        if rules > MAX_RULES {
            return Err(Error::at(
                "mfs",
                format!("{rules} rules is more than this tool trains ({MAX_RULES})"),
            ));
        }
        let kinds = self
            .mf_type
            .expand("mf_type", n_inputs)?
            .iter()
            .map(|s| {
                MfKind::parse(s).ok_or_else(|| {
                    Error::at("mf_type", format!("unknown membership function type `{s}`"))
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let opts = self.options();
        opts.check()?;
        Ok(CheckedTrain {
            mfs,
            kinds,
            order: self.order,
            opts,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_matlabs_and_check() {
        let c = TrainSpec::default().check(2).unwrap();
        assert_eq!(c.mfs, [5, 5]);
        assert_eq!(c.kinds, [MfKind::GBell; 2]);
        assert_eq!(c.opts, TrainOptions::MATLAB);
    }

    #[test]
    fn json_and_errors_name_fields() {
        let s: TrainSpec =
            serde_json::from_str(r#"{"mfs": [7, 6], "mf_type": "gauss", "epochs": 3}"#).unwrap();
        let c = s.check(2).unwrap();
        assert_eq!(c.mfs, [7, 6]);
        assert_eq!(c.kinds, [MfKind::Gauss; 2]);
        assert!(serde_json::from_str::<TrainSpec>(r#"{"mfss": 5}"#).is_err());
        let e = s.check(3).unwrap_err().to_string();
        assert!(e.contains("`mfs`") && e.contains("3 inputs"), "{e}");
        let bad = TrainSpec {
            step_size: -1.0,
            ..TrainSpec::default()
        };
        assert!(bad
            .check(2)
            .unwrap_err()
            .to_string()
            .contains("`step_size`"));
    }
}
