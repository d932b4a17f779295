//! Root loci of a loop b/s² (thesis section "Control system design", figures "Root locus
//! of the open-loop transfer functions" and "… of the controlled altitude and attitude
//! loop"): the closed-loop poles as a gain K scales the open loop from 0 to ∞.
//!
//! * Uncompensated, K·b/s²: s² + K·b = 0, poles ±j√(K·b) on the imaginary axis.
//! * With the filtered PD, K·C(s)·b/s², C(s) = ((Kp + Kd·N)s + Kp·N)/(s + N):
//!   s³ + N s² + K·b(Kp + Kd·N)s + K·b·Kp·N = 0; K = 1 is the designed loop.

use serde::Serialize;

use super::poly::{roots, Root};
use crate::control::PdGains;
use anfis::error::Result;

/// One locus: the gains sampled and, per branch, the pole at each gain.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Locus {
    /// Gains K, increasing.
    pub gains: Vec<f64>,
    /// branches[i][k] = [re, im] of branch i at gains[k].
    pub branches: Vec<Vec<[f64; 2]>>,
    /// The poles at K = 1.
    pub design_poles: Vec<[f64; 2]>,
}

fn char_poly(b: f64, pd: Option<&PdGains>, k: f64) -> Vec<f64> {
    match pd {
        None => vec![1.0, 0.0, k * b],
        Some(g) => vec![1.0, g.n, k * b * (g.kp + g.kd * g.n), k * b * g.kp * g.n],
    }
}

/// The locus of b/s² (with the PD when given) for K from 10^lo to 10^hi, log-spaced
/// (`samples` points), branches followed from gain to gain by nearest pole.
pub fn root_locus(
    b: f64,
    pd: Option<&PdGains>,
    decades: [f64; 2],
    samples: usize,
) -> Result<Locus> {
    let samples = samples.max(2);
    let [lo, hi] = decades;
    let gains: Vec<f64> = (0..samples)
        .map(|i| 10f64.powf(lo + (hi - lo) * i as f64 / (samples - 1) as f64))
        .collect();
    let mut branches: Vec<Vec<[f64; 2]>> = Vec::new();
    for &k in &gains {
        let r: Vec<Root> = roots(&char_poly(b, pd, k))?;
        if branches.is_empty() {
            branches = r.iter().map(|z| vec![[z.re, z.im]]).collect();
            continue;
        }
        // Greedy nearest matching of this gain's poles to each branch's last pole.
        let mut free: Vec<Root> = r;
        for br in branches.iter_mut() {
            let last = *br.last().expect("a branch has a pole");
            let (j, _) = free
                .iter()
                .enumerate()
                .map(|(j, z)| (j, (z.re - last[0]).hypot(z.im - last[1])))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("as many poles as branches");
            let z = free.swap_remove(j);
            br.push([z.re, z.im]);
        }
    }
    let design_poles = roots(&char_poly(b, pd, 1.0))?
        .iter()
        .map(|z| [z.re, z.im])
        .collect();
    Ok(Locus {
        gains,
        branches,
        design_poles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncompensated_poles_lie_on_the_imaginary_axis() {
        let l = root_locus(2.0, None, [-3.0, 3.0], 50).unwrap();
        for (k, g) in l.gains.iter().enumerate() {
            for br in &l.branches {
                let [re, im] = br[k];
                assert!(re.abs() < 1e-9 && (im.abs() - (2.0 * g).sqrt()).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn pd_locus_passes_through_the_designed_poles() {
        let g = PdGains::THESIS_Z;
        let l = root_locus(1.0 / 0.9, Some(&g), [-3.0, 3.0], 61).unwrap();
        assert_eq!(l.branches.len(), 3);
        // K = 1 is sample 30 of 61.
        assert!((l.gains[30] - 1.0).abs() < 1e-12);
        for p in &l.design_poles {
            assert!(l
                .branches
                .iter()
                .any(|b| (b[30][0] - p[0]).hypot(b[30][1] - p[1]) < 1e-9));
            assert!(p[0] < 0.0, "the thesis's loop is stable: {p:?}");
        }
    }
}
