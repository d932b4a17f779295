//! What to train: the structure (MFs per input, their family, consequent order) and the
//! options, as `anfis train`'s flags and `pipeline.json`'s `train` section both give it.
//! Checked once, against the number of inputs, before any work starts.

use serde::{Deserialize, Serialize};

use super::genfis::Order;
use super::options::TrainOptions;
use crate::error::{clip, Error, Result};
use crate::fis::MfKind;

/// Most rules `anfis train` builds by grid partition (genfis1): a grid that large is
/// already beyond what one least-squares pass solves ([`super::MAX_UNKNOWNS`]); the bound
/// keeps the product of the MF counts from being sized at all before that is said.
pub const MAX_GRID_RULES: usize = 100_000;

/// One value for every input, or one per input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PerInput<T> {
    /// The same for every input.
    All(T),
    /// One per input, in input order.
    Each(Vec<T>),
}

impl<T> PerInput<T> {
    /// A comma-separated list: one value for all, or one per input (`7,6`); a value
    /// `parse` refuses is an error of `field`.
    pub fn parse(
        field: &str,
        text: &str,
        parse: impl Fn(&str) -> Option<T>,
    ) -> Result<PerInput<T>> {
        let mut v = text
            .split(',')
            .map(|s| {
                parse(s.trim()).ok_or_else(|| {
                    Error::at(field, format!("`{}` is not a valid value", clip(s.trim())))
                })
            })
            .collect::<Result<Vec<T>>>()?;
        Ok(if v.len() == 1 {
            PerInput::All(v.remove(0))
        } else {
            PerInput::Each(v)
        })
    }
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

/// The training request: the initial structure and the options. As JSON it is one flat
/// object (`pipeline.json`'s `train`): `mfs`, `mf_type`, `order` beside the fields of
/// [`TrainOptions`], each optional (MATLAB's defaults), an unknown one refused.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainSpec {
    /// MFs per input (2–64).
    pub mfs: PerInput<usize>,
    /// MF family per input (`gbellmf` or `gbell`, …).
    pub mf_type: PerInput<String>,
    /// Consequent order (`linear` or `constant`).
    pub order: Order,
    /// The options ([`TrainOptions::MATLAB`] unless given).
    #[serde(flatten)]
    pub options: TrainOptions,
}

impl Default for TrainSpec {
    /// MATLAB's `anfis` defaults with `genfis1`'s: 5 gbellmf per input, linear consequents.
    fn default() -> Self {
        TrainSpec {
            mfs: PerInput::All(5),
            mf_type: PerInput::All(MfKind::GBell.name().into()),
            order: Order::First,
            options: TrainOptions::MATLAB,
        }
    }
}

/// The structure part of a `train` object.
#[derive(Deserialize)]
struct Structure {
    mfs: Option<PerInput<usize>>,
    mf_type: Option<PerInput<String>>,
    order: Option<Order>,
}

impl<'de> Deserialize<'de> for TrainSpec {
    /// The structure's keys are taken out, the rest laid over [`TrainOptions::MATLAB`] and
    /// read strictly as [`TrainOptions`] (its unknown fields refused by name).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        use serde::de::Error as _;
        let mut given = serde_json::Map::<String, serde_json::Value>::deserialize(d)?;
        let mut structure = serde_json::Map::new();
        for k in ["mfs", "mf_type", "order"] {
            if let Some(v) = given.remove(k) {
                structure.insert(k.to_string(), v);
            }
        }
        let s: Structure = serde_json::from_value(structure.into()).map_err(D::Error::custom)?;
        let mut options = match serde_json::to_value(TrainOptions::MATLAB) {
            Ok(serde_json::Value::Object(m)) => m,
            _ => return Err(D::Error::custom("the training defaults do not serialize")),
        };
        options.extend(given);
        let d0 = TrainSpec::default();
        Ok(TrainSpec {
            mfs: s.mfs.unwrap_or(d0.mfs),
            mf_type: s.mf_type.unwrap_or(d0.mf_type),
            order: s.order.unwrap_or(d0.order),
            options: serde_json::from_value(options.into()).map_err(D::Error::custom)?,
        })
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
    /// Checks the options alone, for training that starts from a given system (its MFs
    /// and rules are the system's: no grid is built, so none is checked).
    pub fn check_for_init(&self) -> Result<CheckedTrain> {
        let opts = self.options.clone();
        opts.check()?;
        Ok(CheckedTrain {
            mfs: Vec::new(),
            kinds: Vec::new(),
            order: self.order,
            opts,
        })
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
        let rules = mfs
            .iter()
            .try_fold(1usize, |acc, &m| acc.checked_mul(m))
            .filter(|r| *r <= MAX_GRID_RULES);
        if rules.is_none() {
            let product = mfs.iter().map(|&m| m as f64).product::<f64>();
            return Err(Error::at(
                "mfs",
                format!(
                    "{} rules is more than this tool builds by grid partition ({MAX_GRID_RULES}); start from clustering (anfis genfis) for many inputs",
                    crate::error::num(product)
                ),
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
        let opts = self.options.clone();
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
        let mut bad = TrainSpec::default();
        bad.options.step_size = -1.0;
        assert!(bad
            .check(2)
            .unwrap_err()
            .to_string()
            .contains("`step_size`"));
    }
}
