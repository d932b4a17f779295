//! Control surfaces: the monotonicity check of a model. On a grid over its input box, the
//! share of points where the surface keeps a PD's signs, ∂U/∂e ≥ 0 and ∂U/∂ė ≥ 0 (more
//! error, more correction). A surface that turns somewhere — a trained model where its
//! data barely reach, a tuned one where its flights never went — pushes the wrong way
//! there; the shipped models are monotone by construction ([`crate::tune::monotone`])
//! and this check measures it.

use anfis::fis::{Evaluator, Fis};
use serde::Serialize;

/// Points per input of the grid.
pub const MONOTONE_GRID: usize = 101;

/// The shares of the grid for one model (`report.json`'s `models[].monotone`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Monotonicity {
    /// ∂U/∂e ≥ 0.
    pub share_e: f64,
    /// ∂U/∂ė ≥ 0.
    pub share_de: f64,
    /// Both: the model's monotone share.
    pub share: f64,
}

/// The shares of a [`MONOTONE_GRID`]² grid over `fis`'s input box (a two-input model):
/// each derivative by a central difference of a quarter grid step (one-sided at the
/// box's edges), counted as ≥ 0 when it is above −10⁻⁹ of the output span per input
/// range (rounding on a flat surface is not a slope).
pub fn monotonicity(fis: &Fis) -> Monotonicity {
    let n = MONOTONE_GRID;
    let r = [fis.inputs[0].range, fis.inputs[1].range];
    let at = |k: usize, i: usize| r[k][0] + (r[k][1] - r[k][0]) * i as f64 / (n - 1) as f64;
    let mut slopes = Slopes::new(fis, n);
    let (mut ok_e, mut ok_de, mut ok) = (0usize, 0usize, 0usize);
    for i in 0..n {
        for j in 0..n {
            let (ge, gd) = slopes.at([at(0, i), at(1, j)]);
            ok_e += ge as usize;
            ok_de += gd as usize;
            ok += (ge && gd) as usize;
        }
    }
    let total = (n * n) as f64;
    Monotonicity {
        share_e: ok_e as f64 / total,
        share_de: ok_de as f64 / total,
        share: ok as f64 / total,
    }
}

/// The one rule of a right slope: at x, whether ∂U/∂e ≥ 0 and ∂U/∂ė ≥ 0 by a central
/// difference of a quarter step of an `n`-point grid (one-sided at the box's edges),
/// with −10⁻⁹ of the output span per input range as zero.
pub struct Slopes<'a> {
    ev: Evaluator<'a>,
    range: [[f64; 2]; 2],
    span: f64,
    n: usize,
}

impl<'a> Slopes<'a> {
    /// For the two-input `fis` on an `n`-point grid.
    pub fn new(fis: &'a Fis, n: usize) -> Slopes<'a> {
        let span = (fis.output().range[1] - fis.output().range[0])
            .abs()
            .max(1e-300);
        Slopes {
            ev: Evaluator::new(fis),
            range: [fis.inputs[0].range, fis.inputs[1].range],
            span,
            n,
        }
    }

    /// (∂U/∂e ≥ 0, ∂U/∂ė ≥ 0) at `x`.
    pub fn at(&mut self, x: [f64; 2]) -> (bool, bool) {
        let mut good = |k: usize| {
            let r = self.range[k];
            let h = 0.25 * (r[1] - r[0]) / (self.n - 1) as f64;
            let (mut a, mut b) = (x, x);
            a[k] = (x[k] + h).min(r[1]);
            b[k] = (x[k] - h).max(r[0]);
            let width = a[k] - b[k];
            width <= 0.0
                || (self.ev.eval(&a) - self.ev.eval(&b))
                    >= -1e-9 * self.span * width / (r[1] - r[0])
        };
        (good(0), good(1))
    }
}
