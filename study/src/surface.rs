//! Control surfaces: the smoothness check of a tuned model — on a grid over its input
//! ranges, the share of points where ∂U/∂e and ∂U/∂ė have the sign of the tuned PID's
//! gains (both positive: more error, more correction). A surface tuned on flights that
//! barely reach a region may grow bumps there; this shows how much of it kept a PD's
//! shape.

use anfis::fis::{Evaluator, Fis};
use serde::Serialize;

/// Grid points per input.
pub const GRID: usize = 41;

/// The shares for one model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Smoothness {
    /// ∂U/∂e has the PID's sign.
    pub share_e: f64,
    /// ∂U/∂ė has the PID's sign.
    pub share_de: f64,
    /// Both.
    pub share_both: f64,
}

/// The shares of `fis` on a [`GRID`]² grid, by central differences of 1 % of each range.
pub fn smoothness(fis: &Fis, signs: [f64; 2]) -> Smoothness {
    let mut ev = Evaluator::new(fis);
    let r = [fis.inputs[0].range, fis.inputs[1].range];
    let h = [0.01 * (r[0][1] - r[0][0]), 0.01 * (r[1][1] - r[1][0])];
    let (mut ok_e, mut ok_de, mut ok) = (0usize, 0usize, 0usize);
    for i in 0..GRID {
        for j in 0..GRID {
            let x = [
                r[0][0] + (r[0][1] - r[0][0]) * i as f64 / (GRID - 1) as f64,
                r[1][0] + (r[1][1] - r[1][0]) * j as f64 / (GRID - 1) as f64,
            ];
            let d = |k: usize, ev: &mut Evaluator| {
                let (mut a, mut b) = (x, x);
                a[k] = (x[k] + h[k]).min(r[k][1]);
                b[k] = (x[k] - h[k]).max(r[k][0]);
                ev.eval(&a) - ev.eval(&b)
            };
            let ge = d(0, &mut ev) * signs[0] > 0.0;
            let gd = d(1, &mut ev) * signs[1] > 0.0;
            ok_e += ge as usize;
            ok_de += gd as usize;
            ok += (ge && gd) as usize;
        }
    }
    let n = (GRID * GRID) as f64;
    Smoothness {
        share_e: ok_e as f64 / n,
        share_de: ok_de as f64 / n,
        share_both: ok as f64 / n,
    }
}
