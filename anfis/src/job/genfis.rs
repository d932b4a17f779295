//! One initial system from a CSV, what `anfis genfis` executes: read the data, build the
//! system of the chosen method (grid partition, subtractive clustering, fuzzy c-means)
//! and write it as model JSON atomically — what `anfis train --init-model` starts from.

use std::path::{Path, PathBuf};

use crate::cluster::{FcmOptions, SubclustOptions};
use crate::error::{Error, Result};
use crate::fis::{Fis, MfKind};
use crate::format::model::to_json;
use crate::train::{genfis1, genfis2, genfis3, Dataset, Order, PerInput};

/// How the initial system is built.
#[derive(Debug, Clone, PartialEq)]
pub enum GenfisMethod {
    /// MATLAB's `genfis1`.
    Grid {
        /// MFs per input.
        mfs: PerInput<usize>,
        /// Their family per input.
        kinds: PerInput<MfKind>,
        /// Consequent order.
        order: Order,
    },
    /// MATLAB's `genfis2`; one radius per column of [inputs, output] (one for all is
    /// expanded).
    Subclust(SubclustOptions),
    /// MATLAB's `genfis3` (Sugeno).
    Fcm(FcmOptions),
}

impl GenfisMethod {
    /// `grid`, `subclust` or `fcm`.
    pub fn name(&self) -> &'static str {
        match self {
            GenfisMethod::Grid { .. } => "grid",
            GenfisMethod::Subclust(_) => "subclust",
            GenfisMethod::Fcm(_) => "fcm",
        }
    }
}

/// What to build and where.
#[derive(Debug, Clone)]
pub struct GenfisJob<'a> {
    /// Data CSV (inputs, then the output).
    pub data: &'a Path,
    /// The method.
    pub method: GenfisMethod,
    /// The system's name.
    pub name: String,
    /// Where to write the model JSON.
    pub out: &'a Path,
}

/// What `anfis genfis --json` prints.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GenfisSummary {
    /// Where the model was written.
    pub model: PathBuf,
    /// `grid`, `subclust` or `fcm`.
    pub method: &'static str,
    /// Inputs.
    pub inputs: usize,
    /// Rules.
    pub rules: usize,
    /// RMSE of the initial system on its data (clustered systems have fitted consequents;
    /// a grid partition's start at 0).
    pub rmse: f64,
}

/// Builds the system of `method` for `data`.
pub fn build(data: &Dataset, method: &GenfisMethod) -> Result<Fis> {
    let n = data.n_inputs;
    match method {
        GenfisMethod::Grid { mfs, kinds, order } => {
            let mfs = mfs.expand("mfs", n)?;
            if let Some(m) = mfs.iter().find(|m| !(2..=64).contains(*m)) {
                return Err(Error::at(
                    "mfs",
                    format!("must be between 2 and 64, got {m}"),
                ));
            }
            let rules = mfs.iter().try_fold(1usize, |a, m| a.checked_mul(*m));
            if rules.is_none_or(|r| r > crate::train::spec::MAX_GRID_RULES) {
                return Err(Error::at(
                    "mfs",
                    format!(
                        "a grid of {mfs:?} MFs has more than {} rules: set `method` to subclust or fcm for many inputs",
                        crate::train::spec::MAX_GRID_RULES
                    ),
                ));
            }
            genfis1(data, &mfs, &kinds.expand("mf_type", n)?, *order)
        }
        GenfisMethod::Subclust(o) => {
            let mut o = o.clone();
            if o.radii.len() == 1 {
                o.radii = vec![o.radii[0]; n + 1];
            }
            genfis2(data, &o)
        }
        GenfisMethod::Fcm(o) => genfis3(data, o),
    }
}

/// Runs `job`: the written system and its summary.
pub fn run(job: &GenfisJob) -> Result<(Fis, GenfisSummary)> {
    if job.out.is_dir() {
        return Err(Error::file(
            job.out,
            None,
            "is a directory, expected a model file path",
        ));
    }
    crate::label::check_label("name", &job.name)?;
    let data = Dataset::read(job.data)?;
    let mut fis = build(&data, &job.method).map_err(|e| match e {
        e @ Error::Input { .. } => e,
        other => Error::file(job.data, None, other.to_string()),
    })?;
    fis.name = job.name.clone();
    let mut ev = crate::fis::Evaluator::new(&fis);
    let sse: f64 = (0..data.rows())
        .map(|j| (ev.eval(data.row(j)) - data.y[j]).powi(2))
        .sum();
    let summary = GenfisSummary {
        model: job.out.to_path_buf(),
        method: job.method.name(),
        inputs: data.n_inputs,
        rules: fis.rules.len(),
        rmse: (sse / data.rows() as f64).sqrt(),
    };
    crate::io::write_atomic(job.out, to_json(&fis, None).as_bytes())?;
    Ok((fis, summary))
}
