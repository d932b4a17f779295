//! CMA-ES, the covariance matrix adaptation evolution strategy, as in Hansen's tutorial
//! ("The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772, Table 1 and Fig. 6): a
//! derivative-free minimizer for the closed-loop tuning, whose costs are flights.
//!
//! Per generation g: sample λ points x_k = m + σ·B·D·z_k, z_k ~ N(0, I); rank them by cost;
//! move the mean to the weighted mean of the best μ; update the evolution paths p_σ, p_c,
//! the covariance C = B·D²·Bᵀ (rank-one and rank-μ updates) and the step size σ.
//! Defaults: λ = 4 + ⌊3 ln n⌋, μ = ⌊λ/2⌋, wᵢ ∝ ln(μ + ½) − ln i, and the tutorial's
//! learning rates. Sampling uses a seeded ChaCha8 generator and the eigendecomposition is
//! sequential (faer, `Par::Seq`), so a run is the same on every machine and thread count;
//! [`Cmaes::ask`] and [`Cmaes::tell`] leave evaluation (in parallel, say) to the caller.

use faer::{Mat, Par};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::error::{Error, Result};

/// The optimizer's state.
#[derive(Debug, Clone)]
pub struct Cmaes {
    n: usize,
    lambda: usize,
    weights: Vec<f64>,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    chi_n: f64,
    mean: Vec<f64>,
    sigma: f64,
    p_sigma: Vec<f64>,
    p_c: Vec<f64>,
    /// C, row-major.
    c: Vec<f64>,
    /// Eigenvectors of C (columns), row-major.
    b: Vec<f64>,
    /// √ of C's eigenvalues.
    d: Vec<f64>,
    generation: usize,
    eigen_generation: usize,
    rng: ChaCha8Rng,
    /// The last generation's standard normal draws (z) and points (x).
    z: Vec<Vec<f64>>,
    x: Vec<Vec<f64>>,
    best: Option<(f64, Vec<f64>)>,
}

impl Cmaes {
    /// Starts at `mean` with step size `sigma` (in the units of the coordinates; scale the
    /// coordinates so one σ means the same everywhere), population `lambda` (`None`: the
    /// default), seeded.
    pub fn new(mean: Vec<f64>, sigma: f64, lambda: Option<usize>, seed: u64) -> Result<Cmaes> {
        let n = mean.len();
        if n == 0 {
            return Err(Error::at("parameters", "nothing to tune"));
        }
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(Error::at("sigma", "must be a finite number > 0"));
        }
        if mean.iter().any(|v| !v.is_finite()) {
            return Err(Error::at("parameters", "the start point is not finite"));
        }
        let lambda = lambda
            .unwrap_or(4 + (3.0 * (n as f64).ln()).floor() as usize)
            .max(2);
        let mu = lambda / 2;
        let raw: Vec<f64> = (0..mu)
            .map(|i| (mu as f64 + 0.5).ln() - ((i + 1) as f64).ln())
            .collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let nf = n as f64;
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu =
            (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff));
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let mut eye = vec![0.0; n * n];
        for i in 0..n {
            eye[i * n + i] = 1.0;
        }
        Ok(Cmaes {
            n,
            lambda,
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
            mean,
            sigma,
            p_sigma: vec![0.0; n],
            p_c: vec![0.0; n],
            c: eye.clone(),
            b: eye,
            d: vec![1.0; n],
            generation: 0,
            eigen_generation: 0,
            rng: ChaCha8Rng::seed_from_u64(seed),
            z: Vec::new(),
            x: Vec::new(),
            best: None,
        })
    }

    /// Population size λ.
    pub fn lambda(&self) -> usize {
        self.lambda
    }

    /// Generations told so far.
    pub fn generation(&self) -> usize {
        self.generation
    }

    /// The current step size σ.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The current mean.
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }

    /// The best point evaluated so far and its cost (the earliest wins ties).
    pub fn best(&self) -> Option<(f64, &[f64])> {
        self.best.as_ref().map(|(f, x)| (*f, &x[..]))
    }

    /// This generation's λ points to evaluate.
    pub fn ask(&mut self) -> &[Vec<f64>] {
        let n = self.n;
        self.z = (0..self.lambda)
            .map(|_| {
                (0..n)
                    .map(|_| StandardNormal.sample(&mut self.rng))
                    .collect()
            })
            .collect();
        self.x = self
            .z
            .iter()
            .map(|z: &Vec<f64>| {
                let dz: Vec<f64> = (0..n).map(|j| self.d[j] * z[j]).collect();
                (0..n)
                    .map(|i| {
                        let bdz: f64 = (0..n).map(|j| self.b[i * n + j] * dz[j]).sum();
                        self.mean[i] + self.sigma * bdz
                    })
                    .collect()
            })
            .collect();
        &self.x
    }

    /// Feeds back the costs of the points [`Cmaes::ask`] returned, in the same order. A
    /// non-finite cost ranks last.
    pub fn tell(&mut self, costs: &[f64]) -> Result<()> {
        let n = self.n;
        if costs.len() != self.x.len() || self.x.is_empty() {
            return Err(Error::Numeric(
                "tell needs one cost per point of ask".into(),
            ));
        }
        let key = |f: f64| if f.is_nan() { f64::INFINITY } else { f };
        let mut order: Vec<usize> = (0..costs.len()).collect();
        order.sort_by(|&a, &b| key(costs[a]).total_cmp(&key(costs[b])).then(a.cmp(&b)));
        let top = order[0];
        if self.best.as_ref().is_none_or(|(f, _)| key(costs[top]) < *f) {
            self.best = Some((key(costs[top]), self.x[top].clone()));
        }
        let old = self.mean.clone();
        let mu = self.weights.len();
        let sel = &order[..mu];
        // y_k = (x_k − m)/σ = B·D·z_k.
        let y: Vec<Vec<f64>> = sel
            .iter()
            .map(|&k| {
                (0..n)
                    .map(|i| (self.x[k][i] - old[i]) / self.sigma)
                    .collect()
            })
            .collect();
        let zw: Vec<f64> = (0..n)
            .map(|j| {
                sel.iter()
                    .zip(&self.weights)
                    .map(|(&k, w)| w * self.z[k][j])
                    .sum()
            })
            .collect();
        let yw: Vec<f64> = (0..n)
            .map(|i| y.iter().zip(&self.weights).map(|(yk, w)| w * yk[i]).sum())
            .collect();
        for i in 0..n {
            self.mean[i] = old[i] + self.sigma * yw[i];
        }
        // C^(−1/2)·y_w = B·z_w.
        let bz: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| self.b[i * n + j] * zw[j]).sum())
            .collect();
        let cs = (self.c_sigma * (2.0 - self.c_sigma) * self.mu_eff).sqrt();
        for i in 0..n {
            self.p_sigma[i] = (1.0 - self.c_sigma) * self.p_sigma[i] + cs * bz[i];
        }
        let ps_norm = self.p_sigma.iter().map(|v| v * v).sum::<f64>().sqrt();
        let g = (self.generation + 1) as f64;
        let h_sigma = ps_norm / (1.0 - (1.0 - self.c_sigma).powf(2.0 * g)).sqrt()
            < (1.4 + 2.0 / (n as f64 + 1.0)) * self.chi_n;
        let hs = if h_sigma { 1.0 } else { 0.0 };
        let cc = (self.c_c * (2.0 - self.c_c) * self.mu_eff).sqrt();
        for i in 0..n {
            self.p_c[i] = (1.0 - self.c_c) * self.p_c[i] + hs * cc * yw[i];
        }
        let delta = (1.0 - hs) * self.c_c * (2.0 - self.c_c);
        let keep = 1.0 - self.c_1 - self.c_mu;
        for i in 0..n {
            for j in 0..=i {
                let rank_mu: f64 = y
                    .iter()
                    .zip(&self.weights)
                    .map(|(yk, w)| w * yk[i] * yk[j])
                    .sum();
                let v = keep * self.c[i * n + j]
                    + self.c_1 * (self.p_c[i] * self.p_c[j] + delta * self.c[i * n + j])
                    + self.c_mu * rank_mu;
                self.c[i * n + j] = v;
                self.c[j * n + i] = v;
            }
        }
        self.sigma *= ((self.c_sigma / self.d_sigma) * (ps_norm / self.chi_n - 1.0)).exp();
        self.generation += 1;
        // Decompose C again often enough for O(n²) work per sample on average.
        let every = (1.0 / ((self.c_1 + self.c_mu) * n as f64 * 10.0)).max(1.0) as usize;
        if self.generation - self.eigen_generation >= every {
            self.eigen()?;
        }
        if !(self.sigma.is_finite() && self.sigma > 0.0) {
            return Err(Error::Numeric(format!(
                "CMA-ES step size became {} at generation {}",
                self.sigma, self.generation
            )));
        }
        Ok(())
    }

    /// C = B·D²·Bᵀ, sequentially.
    fn eigen(&mut self) -> Result<()> {
        let n = self.n;
        let a = Mat::<f64>::from_fn(n, n, |i, j| self.c[i * n + j]);
        let mut s = faer::diag::Diag::<f64>::zeros(n);
        let mut u = Mat::<f64>::zeros(n, n);
        let params = Default::default();
        let mut mem =
            faer::dyn_stack::MemBuffer::new(faer::linalg::evd::self_adjoint_evd_scratch::<f64>(
                n,
                faer::linalg::evd::ComputeEigenvectors::Yes,
                Par::Seq,
                params,
            ));
        faer::linalg::evd::self_adjoint_evd(
            a.as_ref(),
            s.as_mut(),
            Some(u.as_mut()),
            Par::Seq,
            faer::dyn_stack::MemStack::new(&mut mem),
            params,
        )
        .map_err(|e| Error::Numeric(format!("CMA-ES covariance eigendecomposition: {e:?}")))?;
        for i in 0..n {
            self.d[i] = s[i].max(1e-300).sqrt();
            for j in 0..n {
                self.b[i * n + j] = u[(i, j)];
            }
        }
        self.eigen_generation = self.generation;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(
        f: impl Fn(&[f64]) -> f64,
        x0: Vec<f64>,
        sigma: f64,
        gens: usize,
        seed: u64,
    ) -> (f64, Vec<f64>) {
        let mut es = Cmaes::new(x0, sigma, None, seed).unwrap();
        for _ in 0..gens {
            let costs: Vec<f64> = es.ask().iter().map(|x| f(x)).collect();
            es.tell(&costs).unwrap();
        }
        let (f, x) = es.best().unwrap();
        (f, x.to_vec())
    }

    #[test]
    fn minimizes_a_shifted_ill_conditioned_ellipsoid() {
        // f = Σ 10^(6·i/(n−1))·(xᵢ − i)²: condition number 1e6; CMA-ES learns the scaling.
        let n = 8;
        let f = |x: &[f64]| {
            (0..n)
                .map(|i| 10f64.powf(6.0 * i as f64 / (n - 1) as f64) * (x[i] - i as f64).powi(2))
                .sum::<f64>()
        };
        let (best, x) = run(f, vec![0.0; n], 1.0, 600, 1);
        assert!(best < 1e-10, "{best}");
        for (i, v) in x.iter().enumerate() {
            assert!((v - i as f64).abs() < 1e-4, "{x:?}");
        }
    }

    #[test]
    fn minimizes_rosenbrock() {
        let f = |x: &[f64]| {
            (0..x.len() - 1)
                .map(|i| 100.0 * (x[i + 1] - x[i] * x[i]).powi(2) + (1.0 - x[i]).powi(2))
                .sum::<f64>()
        };
        let (best, x) = run(f, vec![-1.0; 5], 0.5, 1500, 3);
        assert!(best < 1e-8, "{best} at {x:?}");
    }

    #[test]
    fn is_deterministic_and_ranks_nan_last() {
        let f = |x: &[f64]| {
            if x[0] > 2.0 {
                f64::NAN
            } else {
                x.iter().map(|v| v * v).sum()
            }
        };
        let a = run(f, vec![3.0, 1.0], 1.0, 50, 7);
        let b = run(f, vec![3.0, 1.0], 1.0, 50, 7);
        assert_eq!(a.1, b.1);
        assert!(a.0.is_finite() && a.0 < 1e-3, "{a:?}");
        assert!(Cmaes::new(vec![], 1.0, None, 0).is_err());
        assert!(Cmaes::new(vec![1.0], 0.0, None, 0).is_err());
    }
}
