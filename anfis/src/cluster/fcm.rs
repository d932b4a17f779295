//! Fuzzy c-means (Bezdek, "Pattern Recognition with Fuzzy Objective Function
//! Algorithms", 1981) as MATLAB's `fcm` runs it.
//!
//! K clusters, exponent m > 1. The partition U (K × N, each column summing to 1) starts
//! random — MATLAB's `initfcm`: uniform draws, each column divided by its sum; here from a
//! seeded ChaCha8 stream, so a run is reproducible but not MATLAB's draw. Each iteration
//! (MATLAB's `stepfcm`): centres cₖ = Σⱼ uₖⱼᵐ xⱼ / Σⱼ uₖⱼᵐ; distances dₖⱼ = ‖xⱼ − cₖ‖;
//! objective J = Σₖⱼ dₖⱼ² uₖⱼᵐ; new uₖⱼ = dₖⱼ^(−2/(m−1)) / Σₗ dₗⱼ^(−2/(m−1)). It stops
//! after `max_iterations`, or once |J − J_prev| < `min_improvement`. MATLAB's defaults:
//! m = 2, 100 iterations, 1e-5.
//!
//! A point that coincides with a centre (d = 0) gets membership 1 there and 0 elsewhere
//! (shared equally among coinciding centres) instead of MATLAB's division by zero.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{Error, Result};

/// FCM settings (MATLAB's `fcm` options).
#[derive(Debug, Clone, PartialEq)]
pub struct FcmOptions {
    /// K (at least 2, at most the number of rows).
    pub clusters: usize,
    /// m (> 1).
    pub exponent: f64,
    /// Most iterations.
    pub max_iterations: usize,
    /// Stop when the objective improves by less.
    pub min_improvement: f64,
    /// Seed of the initial partition.
    pub seed: u64,
}

impl FcmOptions {
    /// MATLAB's defaults for `clusters` clusters: m = 2, 100 iterations, 1e-5; seed 1.
    pub fn matlab(clusters: usize) -> FcmOptions {
        FcmOptions {
            clusters,
            exponent: 2.0,
            max_iterations: 100,
            min_improvement: 1e-5,
            seed: 1,
        }
    }
}

/// A finished clustering.
#[derive(Debug, Clone, PartialEq)]
pub struct Fcm {
    /// Centres (K, each `cols` long).
    pub centers: Vec<Vec<f64>>,
    /// U, K × N row-major: `u[k * n + j]` is point j's membership of cluster k.
    pub u: Vec<f64>,
    /// J after each iteration.
    pub objective: Vec<f64>,
}

fn check(opts: &FcmOptions, rows: usize) -> Result<()> {
    if opts.clusters < 2 || opts.clusters > rows {
        return Err(Error::at(
            "clusters",
            format!(
                "must be between 2 and the number of rows ({rows}), got {}",
                opts.clusters
            ),
        ));
    }
    if !(opts.exponent.is_finite() && opts.exponent > 1.0) {
        return Err(Error::at("exponent", "must be a finite number > 1"));
    }
    if opts.max_iterations == 0 || opts.max_iterations > 100_000 {
        return Err(Error::at("max_iterations", "must be between 1 and 100000"));
    }
    if !(opts.min_improvement.is_finite() && opts.min_improvement >= 0.0) {
        return Err(Error::at("min_improvement", "must be a finite number >= 0"));
    }
    Ok(())
}

/// Clusters `data` (`rows × cols`, row-major).
pub fn fcm(data: &[f64], cols: usize, opts: &FcmOptions) -> Result<Fcm> {
    if cols == 0 || data.is_empty() || data.len() % cols != 0 {
        return Err(Error::at("data", "needs at least one row"));
    }
    let n = data.len() / cols;
    check(opts, n)?;
    let k = opts.clusters;
    let m = opts.exponent;
    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let mut u: Vec<f64> = (0..k * n).map(|_| rng.gen::<f64>()).collect();
    for j in 0..n {
        let s: f64 = (0..k).map(|c| u[c * n + j]).sum();
        for c in 0..k {
            u[c * n + j] /= s;
        }
    }
    let row = |j: usize| &data[j * cols..(j + 1) * cols];
    let mut centers = vec![vec![0.0; cols]; k];
    let mut objective = Vec::new();
    for _ in 0..opts.max_iterations {
        // Centres from the memberships raised to m.
        for (c, centre) in centers.iter_mut().enumerate() {
            let mut num = vec![0.0; cols];
            let mut den = 0.0;
            for j in 0..n {
                let w = u[c * n + j].powf(m);
                den += w;
                for (a, x) in num.iter_mut().zip(row(j)) {
                    *a += w * x;
                }
            }
            for (a, v) in centre.iter_mut().zip(num) {
                *a = v / den;
            }
        }
        // Distances, objective, new memberships.
        let mut j_total = 0.0;
        let mut d2 = vec![0.0; k];
        for j in 0..n {
            for (c, centre) in centers.iter().enumerate() {
                d2[c] = row(j)
                    .iter()
                    .zip(centre)
                    .map(|(x, y)| (x - y) * (x - y))
                    .sum();
                j_total += d2[c] * u[c * n + j].powf(m);
            }
            let zeros = d2.iter().filter(|d| **d == 0.0).count();
            if zeros > 0 {
                for c in 0..k {
                    u[c * n + j] = if d2[c] == 0.0 {
                        1.0 / zeros as f64
                    } else {
                        0.0
                    };
                }
            } else {
                let e = -1.0 / (m - 1.0);
                let t: Vec<f64> = d2.iter().map(|d| d.powf(e)).collect();
                let s: f64 = t.iter().sum();
                for c in 0..k {
                    u[c * n + j] = t[c] / s;
                }
            }
        }
        objective.push(j_total);
        if let [.., a, b] = objective[..] {
            if (b - a).abs() < opts.min_improvement {
                break;
            }
        }
    }
    Ok(Fcm {
        centers,
        u,
        objective,
    })
}
