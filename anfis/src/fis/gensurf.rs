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
    // MATLAB's linspace: d1 + (0:n-1)·(d2 − d1)/(n − 1), the last point d2 exactly.
    let axis = |k: usize| {
        let r = fis.inputs[k].range;
        let mut v: Vec<f64> = (0..n)
            .map(|i| r[0] + (r[1] - r[0]) * i as f64 / (n - 1) as f64)
            .collect();
        v[n - 1] = r[1];
        v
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fis::MfKind;
    use crate::train::{genfis1, Dataset, Order};

    #[test]
    fn axes_are_matlabs_linspace() {
        let d = Dataset {
            n_inputs: 2,
            names: vec!["a".into(), "b".into()],
            target: "u".into(),
            x: vec![0.2, -3.0, 0.9, 0.3],
            y: vec![0.0, 1.0],
        };
        let fis = genfis1(&d, &[2, 2], &[MfKind::GBell; 2], Order::Zero).unwrap();
        let s = gensurf(&fis, 7).unwrap();
        // 0.2 + (0.9 − 0.2)·6/6 rounds to 0.8999999999999999; linspace ends on 0.9.
        assert_ne!(0.2 + (0.9 - 0.2) * 6.0 / 6.0, 0.9);
        assert_eq!(s.xs[6], 0.9);
        assert_eq!(s.xs[3], 0.2 + (0.9 - 0.2) * 3.0 / 6.0);
        assert_eq!((s.ys[0], s.ys[6]), (-3.0, 0.3));
        assert_eq!(s.z.len(), 49);
        assert!(gensurf(&fis, 1).is_none());
    }
}
