//! The forward pass of the hybrid rule over the data in fixed row chunks: memberships,
//! firing strengths and their normalization per row, and the least-squares pass over
//! the consequents built on them (the regressors are formed chunk by chunk, never stored
//! whole).

use super::lse::{ridge_solve_chunked, Regressors};
use super::Dataset;
use crate::error::{Error, Result};
use crate::fis::{AndMethod, Connective, Consequent, Defuzz, Fis, FisType};
use crate::par::{for_each_mut, CHUNK};

/// What the structure of a trainable system looks like, precomputed.
pub(super) struct Layout {
    pub(super) n: usize,
    /// Offset of input i's MFs in the flat MF list.
    pub(super) offsets: Vec<usize>,
    /// Per rule, per input: flat MF index, or usize::MAX for don't-care.
    pub(super) ante: Vec<Vec<usize>>,
    /// Per rule: index of its output MF.
    pub(super) cons: Vec<usize>,
    pub(super) n_mfs: usize,
    pub(super) linear: bool,
    /// With two inputs and no don't-care (the grid partition), each rule's two flat MF
    /// indices, contiguous for the passes' inner loops; otherwise empty.
    pub(super) pairs: Vec<[usize; 2]>,
}

pub(super) fn layout(fis: &Fis) -> Result<Layout> {
    let n = fis.n_inputs();
    let bad = |m: &str| {
        Err(Error::at(
            "init_model",
            format!("cannot train this system: {m} (MATLAB's anfis has the same restriction)"),
        ))
    };
    if fis.kind != FisType::Sugeno {
        return bad("it is a Mamdani system; anfis trains Sugeno systems");
    }
    if fis.outputs.len() != 1 {
        return bad(&format!(
            "it has {} outputs; anfis trains single-output systems",
            fis.outputs.len()
        ));
    }
    if fis.and_method != AndMethod::Prod {
        return bad("AND method must be prod");
    }
    if fis.defuzz != Defuzz::WtAver {
        return bad("defuzzification must be wtaver");
    }
    let mut offsets = Vec::with_capacity(n);
    let mut total = 0;
    for i in &fis.inputs {
        offsets.push(total);
        total += i.mfs.len();
    }
    let mut seen = vec![false; fis.output().mfs.len()];
    let mut ante = Vec::with_capacity(fis.rules.len());
    let mut cons = Vec::with_capacity(fis.rules.len());
    for r in &fis.rules {
        if r.connective != Connective::And {
            return bad("every rule must use AND");
        }
        if r.weight != 1.0 {
            return bad("every rule weight must be 1");
        }
        let Some(c) = r.consequent_mf(0) else {
            return bad("each rule needs its own output MF");
        };
        if seen[c] {
            return bad("each rule needs its own output MF");
        }
        seen[c] = true;
        let mut a = Vec::with_capacity(n);
        for (i, &k) in r.antecedent.iter().enumerate() {
            if k < 0 {
                return bad("NOT antecedents are not supported");
            }
            a.push(if k == 0 {
                usize::MAX
            } else {
                offsets[i] + k as usize - 1
            });
        }
        ante.push(a);
        cons.push(c);
    }
    let linear = match fis.output().mfs.first().map(|m| &m.consequent) {
        Some(Consequent::Linear(_)) => true,
        Some(Consequent::Constant(_)) => false,
        Some(Consequent::Set(_)) => return bad("its consequents are fuzzy sets"),
        None => return bad("it has no rules"),
    };
    if fis
        .output()
        .mfs
        .iter()
        .any(|m| matches!(m.consequent, Consequent::Linear(_)) != linear)
    {
        return bad("consequents must be all linear or all constant");
    }
    let two_full = n == 2 && ante.iter().all(|a| a.iter().all(|&i| i != usize::MAX));
    let pairs = if two_full {
        ante.iter().map(|a| [a[0], a[1]]).collect()
    } else {
        Vec::new()
    };
    Ok(Layout {
        n,
        pairs,
        offsets,
        ante,
        cons,
        n_mfs: total,
        linear,
    })
}

/// Per-row forward quantities of one epoch, for one chunk of rows.
pub(super) struct Forward {
    pub(super) rows: std::ops::Range<usize>,
    pub(super) mu: Vec<f64>,
    pub(super) aux: Vec<f64>,
    pub(super) wn: Vec<f64>,
    pub(super) sum_w: Vec<f64>,
}

impl Forward {
    fn new(lay: &Layout, rows: std::ops::Range<usize>) -> Forward {
        let len = rows.len();
        let nr = lay.ante.len();
        Forward {
            rows,
            mu: vec![0.0; len * lay.n_mfs],
            aux: vec![0.0; len * lay.n_mfs],
            wn: vec![0.0; len * nr],
            sum_w: vec![0.0; len],
        }
    }
}

fn forward_chunk(fis: &Fis, lay: &Layout, data: &Dataset, out: &mut Forward) {
    let nr = lay.ante.len();
    let Forward {
        rows,
        mu,
        aux,
        wn,
        sum_w,
    } = out;
    for (jj, j) in rows.clone().enumerate() {
        let x = data.row(j);
        let m = &mut mu[jj * lay.n_mfs..(jj + 1) * lay.n_mfs];
        let ax = &mut aux[jj * lay.n_mfs..(jj + 1) * lay.n_mfs];
        for (i, inp) in fis.inputs.iter().enumerate() {
            for (k, f) in inp.mfs.iter().enumerate() {
                (m[lay.offsets[i] + k], ax[lay.offsets[i] + k]) = f.mf.eval_aux(x[i]);
            }
        }
        let w = &mut wn[jj * nr..(jj + 1) * nr];
        let s = if !lay.pairs.is_empty() {
            // The same products as `firing` forms (1·μ₁ is μ₁ exactly), without its branches.
            let mut s = 0.0;
            for (wr, &[a, b]) in w.iter_mut().zip(&lay.pairs) {
                *wr = m[a] * m[b];
                s += *wr;
            }
            s
        } else {
            firing(&lay.ante, m, w)
        };
        if s > 0.0 {
            for v in w.iter_mut() {
                *v /= s;
            }
        }
        sum_w[jj] = s;
    }
}

/// Firing strength of every rule into `w` (the product of its memberships, don't-cares
/// left out) and their sum.
fn firing(ante: &[Vec<usize>], m: &[f64], w: &mut [f64]) -> f64 {
    let mut s = 0.0;
    for (r, a) in ante.iter().enumerate() {
        let mut p = 1.0;
        for &idx in a {
            if idx != usize::MAX {
                p *= m[idx];
            }
        }
        w[r] = p;
        s += p;
    }
    s
}

/// Buffers for every chunk of `data`, reused across epochs.
pub(super) fn forward_buffers(lay: &Layout, data: &Dataset) -> Vec<Forward> {
    let n = data.rows();
    (0..n.div_ceil(CHUNK))
        .map(|k| Forward::new(lay, k * CHUNK..((k + 1) * CHUNK).min(n)))
        .collect()
}

pub(super) fn forward(fis: &Fis, lay: &Layout, data: &Dataset, bufs: &mut [Forward]) {
    for_each_mut(bufs, |_, b| forward_chunk(fis, lay, data, b));
}

pub(super) fn set_consequents(fis: &mut Fis, lay: &Layout, theta: &[f64]) {
    let width = if lay.linear { lay.n + 1 } else { 1 };
    for (r, &o) in lay.cons.iter().enumerate() {
        let t = &theta[r * width..(r + 1) * width];
        fis.output_mut().mfs[o].consequent = if lay.linear {
            Consequent::Linear(t.to_vec())
        } else {
            Consequent::Constant(t[0])
        };
    }
}

/// The hybrid rule's regressors: rule r contributes w̄ᵣ·[x₁ … xₙ 1] (MATLAB's order), or
/// w̄ᵣ alone for constant consequents.
struct AnfisRegressors<'a> {
    lay: &'a Layout,
    data: &'a Dataset,
    fw: &'a [Forward],
}

impl AnfisRegressors<'_> {
    fn width(&self) -> usize {
        if self.lay.linear {
            self.lay.n + 1
        } else {
            1
        }
    }
}

impl Regressors for AnfisRegressors<'_> {
    fn cols(&self) -> usize {
        self.lay.ante.len() * self.width()
    }

    fn fill(&self, rows: std::ops::Range<usize>, at: &mut faer::Mat<f64>) {
        let (nr, n, width) = (self.lay.ante.len(), self.lay.n, self.width());
        let chunk = &self.fw[rows.start / CHUNK];
        debug_assert_eq!(chunk.rows, rows);
        for (jj, j) in rows.enumerate() {
            let x = self.data.row(j);
            let w = &chunk.wn[jj * nr..(jj + 1) * nr];
            let col = at.col_as_slice_mut(jj);
            for r in 0..nr {
                if self.lay.linear {
                    for i in 0..n {
                        col[r * width + i] = w[r] * x[i];
                    }
                    col[r * width + n] = w[r];
                } else {
                    col[r] = w[r];
                }
            }
        }
    }

    fn add_residual_product(
        &self,
        rows: std::ops::Range<usize>,
        y: &[f64],
        theta: &[f64],
        out: &mut [f64],
    ) {
        // Row by row, without forming Aᵀ: ŷ = Σᵣ w̄ᵣ θᵣ·x̃, then out += (y − ŷ)·a.
        let (nr, n, width) = (self.lay.ante.len(), self.lay.n, self.width());
        let chunk = &self.fw[rows.start / CHUNK];
        let mut xt = vec![1.0; width];
        for (jj, j) in rows.enumerate() {
            let x = self.data.row(j);
            if self.lay.linear {
                xt[..n].copy_from_slice(x);
            }
            let w = &chunk.wn[jj * nr..(jj + 1) * nr];
            let mut yhat = 0.0;
            for r in 0..nr {
                let t = &theta[r * width..(r + 1) * width];
                let mut z = 0.0;
                for k in 0..width {
                    z += t[k] * xt[k];
                }
                yhat += w[r] * z;
            }
            let res = y[j] - yhat;
            for r in 0..nr {
                let g = res * w[r];
                for k in 0..width {
                    out[r * width + k] += g * xt[k];
                }
            }
        }
    }
}

/// Least-squares consequents for the current premises.
pub(super) fn solve_consequents(
    fis: &mut Fis,
    lay: &Layout,
    data: &Dataset,
    fw: &[Forward],
    ridge: f64,
) -> Result<()> {
    let theta = ridge_solve_chunked(&AnfisRegressors { lay, data, fw }, &data.y, ridge)?;
    set_consequents(fis, lay, &theta);
    Ok(())
}
