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

/// How the initial system is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Structure {
    /// Chosen from the data (the default; see [`super::structure`]).
    #[default]
    Auto,
    /// MATLAB's `genfis1` grid partition.
    Grid,
    /// MATLAB's `genfis2` subtractive clustering.
    Subclust,
    /// MATLAB's `genfis3` fuzzy c-means.
    Fcm,
}

impl Structure {
    /// Every structure, with its name.
    pub const ALL: [(Structure, &'static str); 4] = [
        (Structure::Auto, "auto"),
        (Structure::Grid, "grid"),
        (Structure::Subclust, "subclust"),
        (Structure::Fcm, "fcm"),
    ];
}

/// MATLAB genfis1's MFs per input, which `auto` keeps where sound.
pub const MATLAB_MFS: usize = 5;
/// A checked structure request.
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// `auto`.
    Auto,
    /// A grid of these MF counts per input.
    Grid(Vec<usize>),
    /// Subtractive clustering of this radius for every column.
    Subclust(f64),
    /// Fuzzy c-means of this many clusters.
    Fcm(usize),
    /// Training starts from a given system.
    Given,
}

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
/// object (`pipeline.json`'s `train`): `structure`, `mfs`, `mf_type`, `order`, `radius`,
/// `clusters` beside the fields of [`TrainOptions`], each optional (MATLAB's defaults,
/// the structure chosen from the data), an unknown one refused.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainSpec {
    /// How the initial system is built (`auto` unless given; `mfs` given alone means a
    /// grid of them).
    pub structure: Structure,
    /// MFs per input (2–64), for a grid.
    pub mfs: Option<PerInput<usize>>,
    /// MF family per input (`gbellmf` or `gbell`, …).
    pub mf_type: PerInput<String>,
    /// Consequent order (`linear` or `constant`).
    pub order: Order,
    /// Cluster radius in (0, 1] (subclust; MATLAB's default 0.5).
    pub radius: Option<f64>,
    /// Clusters (fcm; required there).
    pub clusters: Option<usize>,
    /// The options ([`TrainOptions::MATLAB`] unless given).
    #[serde(flatten)]
    pub options: TrainOptions,
}

impl Default for TrainSpec {
    /// MATLAB's `anfis` options and `genfis1`'s gbellmf and linear consequents; the
    /// structure `auto` (MATLAB's 5 MFs per input where that grid is sound).
    fn default() -> Self {
        TrainSpec {
            structure: Structure::Auto,
            mfs: None,
            mf_type: PerInput::All(MfKind::GBell.name().into()),
            order: Order::First,
            radius: None,
            clusters: None,
            options: TrainOptions::MATLAB,
        }
    }
}

/// The structure part of a `train` object.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Shape {
    structure: Option<Structure>,
    mfs: Option<PerInput<usize>>,
    mf_type: Option<PerInput<String>>,
    order: Option<Order>,
    radius: Option<f64>,
    clusters: Option<usize>,
}

impl<'de> Deserialize<'de> for TrainSpec {
    /// The structure's keys are taken out, the rest laid over [`TrainOptions::MATLAB`] and
    /// read strictly as [`TrainOptions`] (its unknown fields refused by name).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        use serde::de::Error as _;
        let mut given = serde_json::Map::<String, serde_json::Value>::deserialize(d)?;
        let mut structure = serde_json::Map::new();
        for k in ["structure", "mfs", "mf_type", "order", "radius", "clusters"] {
            if let Some(v) = given.remove(k) {
                structure.insert(k.to_string(), v);
            }
        }
        let s: Shape = serde_json::from_value(structure.into()).map_err(D::Error::custom)?;
        let mut options = match serde_json::to_value(TrainOptions::MATLAB) {
            Ok(serde_json::Value::Object(m)) => m,
            _ => return Err(D::Error::custom("the training defaults do not serialize")),
        };
        options.extend(given);
        let d0 = TrainSpec::default();
        Ok(TrainSpec {
            structure: s.structure.unwrap_or(d0.structure),
            mfs: s.mfs,
            mf_type: s.mf_type.unwrap_or(d0.mf_type),
            order: s.order.unwrap_or(d0.order),
            radius: s.radius,
            clusters: s.clusters,
            options: serde_json::from_value(options.into()).map_err(D::Error::custom)?,
        })
    }
}

/// A checked [`TrainSpec`] for a given number of inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedTrain {
    /// The structure to build (or a given system's).
    pub plan: Plan,
    /// Family per input (a grid's).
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
            plan: Plan::Given,
            kinds: Vec::new(),
            order: self.order,
            opts,
        })
    }

    /// Checks everything for a system of `n_inputs` inputs; errors name the field
    /// (`mfs`, `mf_type`, `epochs`, …).
    pub fn check(&self, n_inputs: usize) -> Result<CheckedTrain> {
        let plan = self.plan(n_inputs)?;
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
            plan,
            kinds,
            order: self.order,
            opts,
        })
    }

    /// The structure asked for, its own settings checked and the others refused.
    fn plan(&self, n_inputs: usize) -> Result<Plan> {
        let only = |field: &str, given: bool, owner: &str| {
            if given {
                Err(Error::at(
                    field,
                    format!("applies to `structure` {owner} only"),
                ))
            } else {
                Ok(())
            }
        };
        let grid = |mfs: &PerInput<usize>| grid_counts(mfs, n_inputs).map(Plan::Grid);
        // `mfs` given under auto is a grid asked for: auto chooses only what was not.
        match self.structure {
            Structure::Auto | Structure::Grid => {
                only("radius", self.radius.is_some(), "subclust")?;
                only("clusters", self.clusters.is_some(), "fcm")?;
                match (&self.mfs, self.structure) {
                    (Some(m), _) => grid(m),
                    (None, Structure::Grid) => grid(&PerInput::All(MATLAB_MFS)),
                    (None, _) => Ok(Plan::Auto),
                }
            }
            Structure::Subclust => {
                only("mfs", self.mfs.is_some(), "grid")?;
                only("clusters", self.clusters.is_some(), "fcm")?;
                let r = self.radius.unwrap_or(0.5);
                if !(r > 0.0 && r <= 1.0) {
                    return Err(Error::at("radius", format!("must be in (0, 1], got {r}")));
                }
                Ok(Plan::Subclust(r))
            }
            Structure::Fcm => {
                only("mfs", self.mfs.is_some(), "grid")?;
                only("radius", self.radius.is_some(), "subclust")?;
                match self.clusters {
                    Some(k) if k >= 2 => Ok(Plan::Fcm(k)),
                    Some(k) => Err(Error::at(
                        "clusters",
                        format!("must be at least 2, got {k}"),
                    )),
                    None => Err(Error::at("clusters", "is required for `structure` fcm")),
                }
            }
        }
    }
}

/// A grid's counts for `n` inputs, each 2–64, their product at most [`MAX_GRID_RULES`].
fn grid_counts(mfs: &PerInput<usize>, n: usize) -> Result<Vec<usize>> {
    let mfs = mfs.expand("mfs", n)?;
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
                "{} rules is more than this tool builds by grid partition ({MAX_GRID_RULES}); leave `structure` auto, or use subclust or fcm, for many inputs",
                crate::error::num(product)
            ),
        ));
    }
    Ok(mfs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_matlabs_and_check() {
        let c = TrainSpec::default().check(2).unwrap();
        assert_eq!(c.plan, Plan::Auto);
        assert_eq!(c.kinds, [MfKind::GBell; 2]);
        assert_eq!(c.opts, TrainOptions::MATLAB);
    }

    #[test]
    fn json_and_errors_name_fields() {
        let s: TrainSpec =
            serde_json::from_str(r#"{"mfs": [7, 6], "mf_type": "gauss", "epochs": 3}"#).unwrap();
        let c = s.check(2).unwrap();
        assert_eq!(c.plan, Plan::Grid(vec![7, 6]));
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
