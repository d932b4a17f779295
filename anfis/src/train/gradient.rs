//! The backward pass: the training error and ∂(Σe²)/∂p of every premise parameter (and,
//! for pure back-propagation, of every consequent), summed over fixed row chunks in order.

use super::forward::{forward, forward_buffers, layout, Forward, Layout};
use super::Dataset;
use crate::error::Result;
use crate::fis::{Evaluator, Fis};
use crate::par::map_chunks;

/// Partial sums of one chunk: Σe², premise gradient, consequent gradient.
type Partial = (f64, Vec<[f64; 4]>, Vec<f64>);

fn gradient_chunk(
    fis: &Fis,
    lay: &Layout,
    data: &Dataset,
    fw: &Forward,
    with_consequents: bool,
) -> Partial {
    let nr = lay.ante.len();
    let n = lay.n;
    let width = if lay.linear { n + 1 } else { 1 };
    let mfs: Vec<_> = fis
        .inputs
        .iter()
        .flat_map(|i| i.mfs.iter().map(|m| m.mf))
        .collect();
    let input_of: Vec<usize> = fis
        .inputs
        .iter()
        .enumerate()
        .flat_map(|(i, inp)| std::iter::repeat_n(i, inp.mfs.len()))
        .collect();
    let mut grad = vec![[0.0; 4]; lay.n_mfs];
    let mut cgrad = vec![0.0; if with_consequents { nr * width } else { 0 }];
    let mut de_dmu = vec![0.0; lay.n_mfs];
    let mut f = vec![0.0; nr];
    // Consequent parameters flat, rule by rule, for a tight inner loop.
    let theta: Vec<f64> = lay
        .cons
        .iter()
        .flat_map(|&o| fis.output().mfs[o].consequent.params())
        .collect();
    let mut sse = 0.0;
    let mut dmu = [0.0; 4];
    let mid = fis.default_output();
    for (jj, j) in fw.rows.clone().enumerate() {
        let x = data.row(j);
        let w = &fw.wn[jj * nr..(jj + 1) * nr];
        let mu = &fw.mu[jj * lay.n_mfs..(jj + 1) * lay.n_mfs];
        let aux = &fw.aux[jj * lay.n_mfs..(jj + 1) * lay.n_mfs];
        let s = fw.sum_w[jj];
        if s == 0.0 {
            // No rule fires: the evaluator's midpoint output, and no gradient.
            let e = data.y[j] - mid;
            sse += e * e;
            continue;
        }
        let mut yhat = 0.0;
        for r in 0..nr {
            let t = &theta[r * width..(r + 1) * width];
            let mut z = t[width - 1];
            if lay.linear {
                for i in 0..n {
                    z += t[i] * x[i];
                }
            }
            f[r] = z;
            yhat += w[r] * z;
        }
        let e = data.y[j] - yhat;
        sse += e * e;
        let de_dy = -2.0 * e;
        if with_consequents {
            for r in 0..nr {
                let g = de_dy * w[r];
                if lay.linear {
                    for i in 0..n {
                        cgrad[r * width + i] += g * x[i];
                    }
                    cgrad[r * width + n] += g;
                } else {
                    cgrad[r] += g;
                }
            }
        }
        de_dmu.iter_mut().for_each(|v| *v = 0.0);
        if !lay.pairs.is_empty() {
            // Two inputs, no don't-cares (the grid partition): ∂wᵣ/∂μ₁ = μ₂ and vice versa.
            for (&fr, &[a, b]) in f.iter().zip(&lay.pairs) {
                let g = de_dy * (fr - yhat) / s;
                de_dmu[a] += g * mu[b];
                de_dmu[b] += g * mu[a];
            }
        } else {
            general_de_dmu(lay, mu, &f, yhat, s, de_dy, &mut de_dmu);
        }
        for (m, (&d, mf)) in de_dmu.iter().zip(&mfs).enumerate() {
            if d == 0.0 {
                continue;
            }
            mf.grad_aux(x[input_of[m]], mu[m], aux[m], &mut dmu);
            for k in 0..mf.kind.n_params() {
                grad[m][k] += d * dmu[k];
            }
        }
    }
    (sse, grad, cgrad)
}

/// dE/dμ for general rules: ∂ŷ/∂wᵣ = (fᵣ − ŷ)/Σw and ∂wᵣ/∂μ = the product of the rule's
/// other memberships (don't-care inputs contribute nothing).
fn general_de_dmu(
    lay: &Layout,
    mu: &[f64],
    f: &[f64],
    yhat: f64,
    s: f64,
    de_dy: f64,
    de_dmu: &mut [f64],
) {
    for (r, a) in lay.ante.iter().enumerate() {
        let g = de_dy * (f[r] - yhat) / s;
        if g == 0.0 {
            continue;
        }
        for (i, &idx) in a.iter().enumerate() {
            if idx == usize::MAX {
                continue;
            }
            let mut others = 1.0;
            for (k, &o) in a.iter().enumerate() {
                if k != i && o != usize::MAX {
                    others *= mu[o];
                }
            }
            de_dmu[idx] += g * others;
        }
    }
}

/// Training RMSE (not Σe², as in a chunk's [`Partial`]) and the gradient of Σe² w.r.t. every premise parameter (and, for
/// back-propagation, every consequent parameter), with the current system. Chunk sums
/// are added in chunk order (deterministic).
pub(super) fn error_and_gradient(
    fis: &Fis,
    lay: &Layout,
    data: &Dataset,
    fw: &[Forward],
    with_consequents: bool,
) -> (f64, Vec<[f64; 4]>, Vec<f64>) {
    let parts = map_chunks(fw.len(), 1, |k, _| {
        gradient_chunk(fis, lay, data, &fw[k], with_consequents)
    });
    let mut it = parts.into_iter();
    let (mut sse, mut grad, mut cgrad) =
        it.next()
            .unwrap_or((0.0, vec![[0.0; 4]; lay.n_mfs], Vec::new()));
    for (s, g, c) in it {
        sse += s;
        for (a, b) in grad.iter_mut().zip(&g) {
            for k in 0..4 {
                a[k] += b[k];
            }
        }
        for (a, b) in cgrad.iter_mut().zip(&c) {
            *a += b;
        }
    }
    ((sse / data.rows() as f64).sqrt(), grad, cgrad)
}

/// Σe² of `fis` on `data` and its gradient with respect to every premise parameter, in
/// input/MF/parameter order — the quantity the hybrid rule's backward pass descends.
/// Exposed so tests can check it against finite differences.
pub fn sse_gradient(fis: &Fis, data: &Dataset) -> Result<(f64, Vec<f64>)> {
    let lay = layout(fis)?;
    let mut fw = forward_buffers(&lay, data);
    forward(fis, &lay, data, &mut fw);
    let (rmse, grad, _) = error_and_gradient(fis, &lay, data, &fw, false);
    let flat = fis
        .inputs
        .iter()
        .flat_map(|i| i.mfs.iter())
        .zip(&grad)
        .flat_map(|(m, g)| g[..m.mf.kind.n_params()].to_vec())
        .collect();
    Ok((rmse * rmse * data.rows() as f64, flat))
}

pub(super) fn rmse(fis: &Fis, data: &Dataset) -> f64 {
    let mut ev = Evaluator::new(fis);
    let mut sse = 0.0;
    for j in 0..data.rows() {
        let e = data.y[j] - ev.eval(data.row(j));
        sse += e * e;
    }
    (sse / data.rows() as f64).sqrt()
}
