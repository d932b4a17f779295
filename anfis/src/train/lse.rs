//! The least-squares half of the hybrid rule.
//!
//! MATLAB's `anfis` estimates the consequents by recursive least squares started from
//! θ = 0 and covariance S = γI with γ = 1e6 (its `anfisKalman(fis, 1, 1e6)` reset, once
//! per epoch). That recursion computes exactly θ = (AᵀA + γ⁻¹I)⁻¹Aᵀy, i.e. ridge least
//! squares with λ = 1/γ = 1e-6 — which is what is solved here, in one batch:
//! Cholesky of AᵀA + λI (faer), then — when the factor shows the system is
//! ill-conditioned — one step of iterative refinement with the residual computed from A
//! itself (corrected semi-normal equations), which recovers the accuracy the normal
//! equations lose. If the matrix is not
//! positive definite (λ = 0 with rules that never fire), a pseudo-inverse from the
//! symmetric eigendecomposition gives the minimum-norm solution; never NaN.

use std::ops::Range;

use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::linalg::solvers::Solve;
use faer::{Accum, Mat, Par, Side};

use crate::par::{map_chunks, CHUNK};

use crate::error::{Error, Result};

/// MATLAB's RLS initial covariance factor γ = 1e6, as a ridge λ = 1/γ.
pub const MATLAB_RIDGE: f64 = 1e-6;

/// A regressor matrix A given chunk by chunk of rows.
pub trait Regressors: Sync {
    /// Number of columns P.
    fn cols(&self) -> usize;

    /// Writes Aᵀ for `rows` (one regressor per column) into the P × rows.len() `at`.
    fn fill(&self, rows: Range<usize>, at: &mut Mat<f64>);

    /// Adds Aᵀ(y − Aθ) over `rows` to `out`. The default builds Aᵀ; implementations that
    /// can form a row on the fly should, since this pass then needs no matrix.
    fn add_residual_product(&self, rows: Range<usize>, y: &[f64], theta: &[f64], out: &mut [f64]) {
        let p = self.cols();
        let mut at = Mat::<f64>::zeros(p, rows.len());
        self.fill(rows.clone(), &mut at);
        let th = Mat::from_fn(p, 1, |i, _| theta[i]);
        let mut r = Mat::from_fn(rows.len(), 1, |i, _| y[rows.start + i]);
        faer::linalg::matmul::matmul(
            r.as_mut(),
            Accum::Add,
            at.transpose(),
            th.as_ref(),
            -1.0,
            Par::Seq,
        );
        let mut c = Mat::<f64>::zeros(p, 1);
        faer::linalg::matmul::matmul(
            c.as_mut(),
            Accum::Replace,
            at.as_ref(),
            r.as_ref(),
            1.0,
            Par::Seq,
        );
        for i in 0..p {
            out[i] += c[(i, 0)];
        }
    }
}

/// Solves min ‖Aθ − y‖² + λ‖θ‖². The Gram matrix, right-hand side and residual product
/// are accumulated per fixed-size chunk of rows and summed in chunk order, so the result
/// does not depend on the thread count.
pub fn ridge_solve_chunked(a: &dyn Regressors, y: &[f64], lambda: f64) -> Result<Vec<f64>> {
    let n = y.len();
    let p = a.cols();
    // Chunks are processed a batch at a time so that at most BATCH partial Gram matrices
    // are alive at once; partials are still added in chunk order (deterministic).
    const BATCH: usize = 16;
    let mut g = Mat::<f64>::zeros(p, p);
    let mut b = Mat::<f64>::zeros(p, 1);
    let count = n.div_ceil(CHUNK);
    for first in (0..count).step_by(BATCH) {
        let last = (first + BATCH).min(count);
        let span = first * CHUNK..(last * CHUNK).min(n);
        let parts = map_chunks(span.len(), CHUNK, |_, rows| {
            let rows = span.start + rows.start..span.start + rows.end;
            // One Aᵀ buffer per worker thread, reused across chunks: `fill` writes every
            // entry, and a fresh P × CHUNK allocation per chunk cost page faults.
            thread_local! {
                static AT: std::cell::RefCell<Mat<f64>> = const { std::cell::RefCell::new(Mat::new()) };
            }
            AT.with_borrow_mut(|buf| gram_chunk(a, y, rows, p, buf))
        });
        for (gc, bc) in &parts {
            for j in 0..p {
                for i in j..p {
                    g[(i, j)] += gc[(i, j)];
                }
                b[(j, 0)] += bc[(j, 0)];
            }
        }
    }
    for j in 0..p {
        for i in 0..j {
            g[(i, j)] = g[(j, i)];
        }
        g[(j, j)] += lambda;
    }
    let residual_product = |theta: &Mat<f64>| {
        let th: Vec<f64> = (0..p).map(|i| theta[(i, 0)]).collect();
        let parts = map_chunks(n, CHUNK, |_, rows| {
            let mut c = vec![0.0; p];
            a.add_residual_product(rows, y, &th, &mut c);
            c
        });
        let mut c = Mat::<f64>::zeros(p, 1);
        for part in &parts {
            for i in 0..p {
                c[(i, 0)] += part[i];
            }
        }
        c
    };
    solve_normal(&g, &b, lambda, residual_product)
}

/// Gram matrix (lower triangle) and Aᵀy of one chunk, in the reusable buffer `at`.
fn gram_chunk(
    a: &dyn Regressors,
    y: &[f64],
    rows: Range<usize>,
    p: usize,
    at: &mut Mat<f64>,
) -> (Mat<f64>, Mat<f64>) {
    if at.nrows() != p || at.ncols() != rows.len() {
        *at = Mat::zeros(p, rows.len());
    }
    a.fill(rows.clone(), at);
    let ycol = Mat::from_fn(rows.len(), 1, |i, _| y[rows.start + i]);

    let mut g = Mat::<f64>::zeros(p, p);
    triangular::matmul(
        g.as_mut(),
        BlockStructure::TriangularLower,
        Accum::Replace,
        at.as_ref(),
        BlockStructure::Rectangular,
        at.transpose(),
        BlockStructure::Rectangular,
        1.0,
        Par::Seq,
    );
    let mut b = Mat::<f64>::zeros(p, 1);
    faer::linalg::matmul::matmul(
        b.as_mut(),
        Accum::Replace,
        at.as_ref(),
        ycol.as_ref(),
        1.0,
        Par::Seq,
    );
    (g, b)
}

/// A dense Aᵀ held in memory.
struct Dense<'a>(&'a Mat<f64>);

impl Regressors for Dense<'_> {
    fn cols(&self) -> usize {
        self.0.nrows()
    }

    fn fill(&self, rows: Range<usize>, at: &mut Mat<f64>) {
        for (k, j) in rows.enumerate() {
            for i in 0..self.cols() {
                at[(i, k)] = self.0[(i, j)];
            }
        }
    }
}

/// Solves min ‖Aθ − y‖² + λ‖θ‖² where `at` is Aᵀ (P × N, one regressor per column).
pub fn ridge_solve(at: &Mat<f64>, y: &[f64], lambda: f64) -> Result<Vec<f64>> {
    ridge_solve_chunked(&Dense(at), y, lambda)
}

/// Cholesky solve of (G + λI)θ = b with one corrected-semi-normal refinement step;
/// `residual_product(θ)` returns Aᵀ(y − Aθ).
fn solve_normal(
    g: &Mat<f64>,
    b: &Mat<f64>,
    lambda: f64,
    residual_product: impl Fn(&Mat<f64>) -> Mat<f64>,
) -> Result<Vec<f64>> {
    let p = g.nrows();
    let theta = match g.llt(Side::Lower) {
        Ok(llt) => {
            let mut theta = llt.solve(b);
            // The normal equations lose about cond(G)·ε; refine only when the Cholesky
            // factor's diagonal spread says that loss can matter (cond(G) ≳ 1e6).
            let l = llt.L();
            let diag = (0..p).map(|i| l[(i, i)].abs());
            let (lo, hi) = diag.fold((f64::INFINITY, 0.0f64), |(a, b), d| (a.min(d), b.max(d)));
            if lo > 0.0 && (hi / lo).powi(2) < 1e6 {
                return finite_or_pinv(g, b, theta);
            }
            let mut c = residual_product(&theta);
            for i in 0..p {
                c[(i, 0)] -= lambda * theta[(i, 0)];
            }
            let delta = llt.solve(&c);
            for i in 0..p {
                theta[(i, 0)] += delta[(i, 0)];
            }
            theta
        }
        Err(_) => pseudo_inverse_solve(g, b)?,
    };
    finite_or_pinv(g, b, theta)
}

fn finite_or_pinv(g: &Mat<f64>, b: &Mat<f64>, theta: Mat<f64>) -> Result<Vec<f64>> {
    let p = g.nrows();
    let out: Vec<f64> = (0..p).map(|i| theta[(i, 0)]).collect();
    if out.iter().all(|v| v.is_finite()) {
        Ok(out)
    } else {
        // Cholesky can succeed on a numerically singular matrix and still overflow.
        let theta = pseudo_inverse_solve(g, b)?;
        Ok((0..p).map(|i| theta[(i, 0)]).collect())
    }
}

fn pseudo_inverse_solve(g: &Mat<f64>, b: &Mat<f64>) -> Result<Mat<f64>> {
    let p = g.nrows();
    let evd = g
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| Error::Numeric(format!("eigendecomposition failed: {e:?}")))?;
    let s = evd.S();
    let u = evd.U();
    let smax = (0..p).map(|i| s[i].abs()).fold(0.0, f64::max);
    let tol = smax * p as f64 * f64::EPSILON;
    let mut theta = Mat::<f64>::zeros(p, 1);
    for k in 0..p {
        let sk = s[k];
        if sk <= tol {
            continue;
        }
        let mut proj = 0.0;
        for i in 0..p {
            proj += u[(i, k)] * b[(i, 0)];
        }
        let coef = proj / sk;
        for i in 0..p {
            theta[(i, 0)] += coef * u[(i, k)];
        }
    }
    if (0..p).all(|i| theta[(i, 0)].is_finite()) {
        Ok(theta)
    } else {
        Err(Error::Numeric(
            "least-squares solution is not finite".into(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_exact_solution() {
        // y = 2x + 1 on 5 points: θ = (2, 1) up to the tiny ridge.
        let xs = [0.0, 1.0, 2.0, 3.0, 4.0];
        let at = Mat::from_fn(2, 5, |i, j| if i == 0 { xs[j] } else { 1.0 });
        let y: Vec<f64> = xs.iter().map(|x| 2.0 * x + 1.0).collect();
        let t = ridge_solve(&at, &y, 0.0).unwrap();
        assert!(
            (t[0] - 2.0).abs() < 1e-12 && (t[1] - 1.0).abs() < 1e-12,
            "{t:?}"
        );
        let t = ridge_solve(&at, &y, MATLAB_RIDGE).unwrap();
        assert!(
            (t[0] - 2.0).abs() < 1e-6 && (t[1] - 1.0).abs() < 1e-6,
            "{t:?}"
        );
    }

    #[test]
    fn ridge_equals_rls_from_large_covariance() {
        // Recursive least squares from θ = 0, S = 1e6·I (MATLAB's anfisKalman) against the
        // batch ridge solution with λ = 1e-6.
        let n = 40;
        let at = Mat::from_fn(3, n, |i, j| {
            let x = j as f64 / n as f64;
            [x, x * x, 1.0][i]
        });
        let y: Vec<f64> = (0..n).map(|j| (j as f64 * 0.37).sin()).collect();
        let mut s = [[0.0f64; 3]; 3];
        for (i, row) in s.iter_mut().enumerate() {
            row[i] = 1e6;
        }
        let mut th = [0.0f64; 3];
        for j in 0..n {
            let a = [at[(0, j)], at[(1, j)], at[(2, j)]];
            let sa: Vec<f64> = (0..3)
                .map(|i| (0..3).map(|k| s[i][k] * a[k]).sum())
                .collect();
            let denom = 1.0 + (0..3).map(|i| a[i] * sa[i]).sum::<f64>();
            for i in 0..3 {
                for k in 0..3 {
                    s[i][k] -= sa[i] * sa[k] / denom;
                }
            }
            let pred: f64 = (0..3).map(|i| a[i] * th[i]).sum();
            let sa2: Vec<f64> = (0..3)
                .map(|i| (0..3).map(|k| s[i][k] * a[k]).sum())
                .collect();
            for i in 0..3 {
                th[i] += sa2[i] * (y[j] - pred);
            }
        }
        let t = ridge_solve(&at, &y, MATLAB_RIDGE).unwrap();
        for i in 0..3 {
            assert!(
                (t[i] - th[i]).abs() < 1e-6 * (1.0 + th[i].abs()),
                "{t:?} vs {th:?}"
            );
        }
    }

    #[test]
    fn rank_deficient_is_finite() {
        // A column of zeros (a rule that never fires).
        let at = Mat::from_fn(2, 4, |i, j| if i == 0 { j as f64 } else { 0.0 });
        let y = [0.0, 1.0, 2.0, 3.0];
        for lambda in [0.0, MATLAB_RIDGE] {
            let t = ridge_solve(&at, &y, lambda).unwrap();
            assert!(t.iter().all(|v| v.is_finite()));
            assert!((t[0] - 1.0).abs() < 1e-6 && t[1].abs() < 1e-9, "{t:?}");
        }
    }
}
