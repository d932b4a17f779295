//! The straight line every trained system is measured against: y ≈ [x 1]·θ by least
//! squares with MATLAB's ridge λ = 1e-6 — the very pass a one-rule Sugeno system's linear
//! consequent gets, so a one-rule system *is* this fit — and the held-out comparison that
//! warns when a trained system does worse than it.

use std::ops::Range;

use faer::Mat;
use serde::{Deserialize, Serialize};

use super::lse::{ridge_solve_chunked, Regressors, MATLAB_RIDGE};
use super::Dataset;
use crate::error::Result;

/// Where a held-out figure was measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeldOut {
    /// On the validation (checking) data.
    Validation,
    /// By contiguous k-fold cross-validation of the training data.
    CrossValidation,
    /// On the training data itself: neither validation data nor a search gave a held-out
    /// figure (an explicit structure trained without `validation`).
    Training,
}

/// The trained system's error beside a linear fit's, on the same rows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearCheck {
    /// Where both figures were measured.
    pub on: HeldOut,
    /// Folds, when `on` is cross-validation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub folds: Option<usize>,
    /// The trained system's RMSE there.
    pub rmse: f64,
    /// The linear fit's RMSE there (fitted on the training part only).
    pub linear_rmse: f64,
}

impl LinearCheck {
    /// Whether the trained system does worse than the straight line, by more than
    /// roundoff (a relative 1e-6: a one-rule system is the same fit, its RMSE equal to
    /// the line's in every printed digit).
    pub fn worse(&self) -> bool {
        self.rmse > self.linear_rmse * (1.0 + 1e-6)
    }

    /// The warning a user is shown when [`Self::worse`] (without the `warning:` prefix).
    pub fn warning(&self) -> String {
        let on = match self.on {
            HeldOut::Validation => "on the validation data".to_string(),
            HeldOut::CrossValidation => format!(
                "in {}-fold cross-validation of the training data",
                self.folds.unwrap_or(0)
            ),
            HeldOut::Training => "on the training data".to_string(),
        };
        format!(
            "the trained model's RMSE {on} is {}, worse than a linear fit's {} on the same rows: a straight line (one rule) would serve better",
            crate::error::num(self.rmse),
            crate::error::num(self.linear_rmse)
        )
    }
}

/// [x 1] as regressors.
struct Affine<'a>(&'a Dataset);

impl Regressors for Affine<'_> {
    fn cols(&self) -> usize {
        self.0.n_inputs + 1
    }

    fn fill(&self, rows: Range<usize>, at: &mut Mat<f64>) {
        let n = self.0.n_inputs;
        for (c, j) in rows.enumerate() {
            for (i, v) in self.0.row(j).iter().enumerate() {
                at[(i, c)] = *v;
            }
            at[(n, c)] = 1.0;
        }
    }
}

/// θ of y ≈ [x 1]·θ (inputs' coefficients, then the intercept).
pub fn fit(data: &Dataset) -> Result<Vec<f64>> {
    ridge_solve_chunked(&Affine(data), &data.y, MATLAB_RIDGE)
}

/// The line `theta` at `x`.
pub fn eval(theta: &[f64], x: &[f64]) -> f64 {
    x.iter().zip(theta).map(|(a, b)| a * b).sum::<f64>() + theta.last().copied().unwrap_or(0.0)
}

/// Σ (y − [x 1]·θ)² over `data`.
pub fn sse(theta: &[f64], data: &Dataset) -> f64 {
    (0..data.rows())
        .map(|j| (data.y[j] - eval(theta, data.row(j))).powi(2))
        .sum()
}

/// The linear fit's RMSE on each (fit, held-out) pair, pooled: √(Σ SSE / Σ rows).
pub fn held_out_rmse(pairs: &[(Dataset, Dataset)]) -> Result<f64> {
    let mut total = 0.0;
    let mut rows = 0usize;
    for (fit_part, held) in pairs {
        total += sse(&fit(fit_part)?, held);
        rows += held.rows();
    }
    Ok((total / rows.max(1) as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(x: &[f64], y: &[f64]) -> Dataset {
        Dataset {
            n_inputs: 1,
            names: vec!["x".into()],
            target: "y".into(),
            x: x.to_vec(),
            y: y.to_vec(),
        }
    }

    #[test]
    fn an_exact_line_is_recovered_and_warns_only_when_worse() {
        let x: Vec<f64> = (0..50).map(|k| k as f64 / 10.0).collect();
        let y: Vec<f64> = x.iter().map(|v| 3.0 * v - 2.0).collect();
        let th = fit(&data(&x, &y)).unwrap();
        assert!(
            (th[0] - 3.0).abs() < 1e-6 && (th[1] + 2.0).abs() < 1e-6,
            "{th:?}"
        );
        assert!(sse(&th, &data(&x, &y)) < 1e-10);
        let c = LinearCheck {
            on: HeldOut::Validation,
            folds: None,
            rmse: 0.2,
            linear_rmse: 0.1,
        };
        assert!(c.worse() && c.warning().contains("validation data"));
        assert!(!LinearCheck { rmse: 0.1, ..c }.worse());
    }
}
