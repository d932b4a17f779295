//! MATLAB-compatible ANFIS training (Jang 1993's hybrid rule as MATLAB's `anfis` runs it):
//! the initial grid partition ([`genfis`]), the least-squares pass ([`lse`]) and the
//! epoch loop with MATLAB's step-size rule ([`hybrid`]). Knows nothing about quadcopters.

pub mod clustered;
mod forward;
pub mod genfis;
mod gradient;
pub mod hybrid;
pub mod linear;
pub mod lse;
pub mod options;
pub mod spec;
pub mod structure;

pub use clustered::{genfis2, genfis3, one_rule};
pub use genfis::{genfis1, Order};
pub use gradient::sse_gradient;
pub use hybrid::train;
pub use linear::{HeldOut, LinearCheck};
pub use options::{EpochRecord, Method, Select, TrainOptions, TrainResult, MAX_UNKNOWNS};
pub use spec::{CheckedTrain, PerInput, Plan, Structure, TrainSpec};
pub use structure::Choice;

use crate::error::{Error, Result};
use crate::io::csvfmt::Table;
use std::path::Path;

/// Whether MATLAB's `anfis` can train `fis` (a single-output Sugeno system with prod AND
/// and wtaver defuzzification, its rules a valid layout); an error in the field
/// `init_model` says why not. Checked before the data is bound to the system's inputs.
pub fn check_trainable(fis: &crate::fis::Fis) -> Result<()> {
    forward::layout(fis).map(|_| ())
}

/// Training or validation data: inputs row-major, one target per row.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// Number of inputs.
    pub n_inputs: usize,
    /// Input column names.
    pub names: Vec<String>,
    /// Target column name.
    pub target: String,
    /// Inputs, `rows × n_inputs`.
    pub x: Vec<f64>,
    /// Targets.
    pub y: Vec<f64>,
}

impl Dataset {
    /// Splits a table: every column but the last is an input, the last is the target.
    pub fn from_table(path: &Path, t: Table) -> Result<Dataset> {
        if t.cols() < 2 {
            return Err(Error::file(
                path,
                Some(1),
                "needs at least two columns (inputs, then the target)",
            ));
        }
        if t.rows() == 0 {
            return Err(Error::file(path, None, "has no data rows"));
        }
        let n = t.cols() - 1;
        let mut x = Vec::with_capacity(t.rows() * n);
        let mut y = Vec::with_capacity(t.rows());
        for i in 0..t.rows() {
            let r = t.row(i);
            x.extend_from_slice(&r[..n]);
            y.push(r[n]);
        }
        Ok(Dataset {
            n_inputs: n,
            names: t.header[..n].to_vec(),
            target: t.header[n].clone(),
            x,
            y,
        })
    }

    /// Reads a CSV data file.
    pub fn read(path: &Path) -> Result<Dataset> {
        Dataset::from_table(path, crate::io::csvfmt::read_table(path)?)
    }

    /// The same data with its input columns in the order `names` gives — columns bound
    /// by name, as `eval` binds them, never by position. An error (naming `path` and the
    /// system `system`) when a name has no column or the counts differ.
    pub fn bound_to(self, path: &Path, names: &[&str], system: &str) -> Result<Dataset> {
        let picks = match crate::io::csvfmt::columns_named(&self.names, names) {
            Ok(p) if p.len() == self.n_inputs => p,
            _ => {
                return Err(Error::file(
                    path,
                    Some(1),
                    format!(
                        "has input columns {} — the system `{}` reads its inputs by name ({})",
                        crate::error::clip(&self.names.join(", ")),
                        crate::error::clip(system),
                        crate::error::clip(&names.join(", "))
                    ),
                ))
            }
        };
        if picks.iter().enumerate().all(|(k, &p)| k == p) {
            return Ok(self);
        }
        let x = self
            .x
            .chunks_exact(self.n_inputs)
            .flat_map(|r| picks.iter().map(move |&k| r[k]))
            .collect();
        Ok(Dataset {
            names: picks.iter().map(|&k| self.names[k].clone()).collect(),
            x,
            ..self
        })
    }

    /// The rows `keep` accepts, in order.
    pub fn select(&self, keep: impl Fn(usize) -> bool) -> Dataset {
        let picked: Vec<usize> = (0..self.rows()).filter(|&j| keep(j)).collect();
        Dataset {
            n_inputs: self.n_inputs,
            names: self.names.clone(),
            target: self.target.clone(),
            x: picked
                .iter()
                .flat_map(|&j| self.row(j).iter().copied())
                .collect(),
            y: picked.iter().map(|&j| self.y[j]).collect(),
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.y.len()
    }

    /// Input column i.
    pub fn column(&self, i: usize) -> Vec<f64> {
        self.x.chunks_exact(self.n_inputs).map(|r| r[i]).collect()
    }

    /// One input row.
    pub fn row(&self, j: usize) -> &[f64] {
        &self.x[j * self.n_inputs..(j + 1) * self.n_inputs]
    }
}
