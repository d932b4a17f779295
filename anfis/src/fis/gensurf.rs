//! MATLAB's `gensurf` grid: the first output over the first two inputs, the other inputs
//! held at the midpoints of their ranges (the toolbox's documented default reference
//! inputs), evaluated as `evalfis` does.

use super::{Evaluator, Fis};

/// A system's output on a grid of its first two inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// n points across the first input's range, ends included.
    pub xs: Vec<f64>,
    /// n points across the second input's range, ends included.
    pub ys: Vec<f64>,
    /// The first output at (xs[i], ys[j]), at index j·n + i (rows along y, as MATLAB's
    /// `meshgrid` lays Z out).
    pub z: Vec<f64>,
}

/// The surface of `fis` on an n × n grid; `None` for fewer than two inputs or n < 2.
pub fn gensurf(fis: &Fis, n: usize) -> Option<Surface> {
    if fis.n_inputs() < 2 || n < 2 {
        return None;
    }
    let axis = |k: usize| {
        let r = fis.inputs[k].range;
        (0..n)
            .map(|i| r[0] + (r[1] - r[0]) * i as f64 / (n - 1) as f64)
            .collect::<Vec<_>>()
    };
    let (xs, ys) = (axis(0), axis(1));
    let mut x: Vec<f64> = fis
        .inputs
        .iter()
        .map(|v| (v.range[0] + v.range[1]) / 2.0)
        .collect();
    let mut ev = Evaluator::new(fis);
    let mut z = Vec::with_capacity(n * n);
    for &b in &ys {
        for &a in &xs {
            (x[0], x[1]) = (a, b);
            z.push(ev.eval(&x));
        }
    }
    Some(Surface { xs, ys, z })
}
