//! The epoch loop of MATLAB's `anfis`.
//!
//! Hybrid epoch k (MATLAB's `anfisOneEpoch1` and main loop):
//! 1. forward pass with the current premises; consequents by ridge least squares
//!    (λ = 1e-6 ≙ MATLAB's RLS from 1e6·I), restarted every epoch;
//! 2. training RMSE = √(Σe²/N) with the new consequents and old premises, and the
//!    validation RMSE of the same system;
//! 3. the system is remembered when its RMSE is strictly below the best so far (the
//!    earliest epoch wins ties), separately for training and validation;
//! 4. stop if the best training RMSE ≤ the error goal;
//! 5. premises move p ← p − η·g/‖g‖₂, g = ∂(Σe²)/∂p over all rows (skipped when ‖g‖ = 0);
//! 6. η is recorded as this epoch's step size, then updated: ×decrease when the last
//!    five errors zig-zag (down, up, down, up) and ≥ 4 epochs passed since the last
//!    decrease; otherwise ×increase when they fell four times in a row and ≥ 4 epochs
//!    passed since the last increase (MATLAB's `anfisUpdateStepSize`; the counters start
//!    at epoch 0, so the first change can come after epoch 5).
//!
//! Pure back-propagation (MATLAB's method 0) skips the least squares and moves the
//! premises and consequents together along the normalized gradient.

use serde::{Deserialize, Serialize};

use super::lse::{ridge_solve_chunked, Regressors, MATLAB_RIDGE};
use super::Dataset;
use crate::error::{Error, Result};
use crate::fis::{AndMethod, Connective, Consequent, Defuzz, Evaluator, Fis, FisType};
use crate::par::{for_each_mut, map_chunks, CHUNK};

/// Most consequent parameters one least-squares pass solves for.
pub const MAX_UNKNOWNS: usize = 2_000;

/// Learning method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Least squares + back-propagation (MATLAB's default, method 1).
    Hybrid,
    /// Back-propagation only (MATLAB's method 0).
    Backprop,
}

/// Which epoch's system to keep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Select {
    /// Minimum validation RMSE when validation data is given, else minimum training RMSE.
    Auto,
    /// Minimum training RMSE.
    Train,
    /// Minimum validation RMSE (requires validation data).
    Validation,
}

/// Training options; defaults are MATLAB's `anfisOptions` defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainOptions {
    /// Epochs (MATLAB default 10).
    pub epochs: usize,
    /// Stop when the training RMSE reaches this (MATLAB default 0).
    pub error_goal: f64,
    /// Initial step size (MATLAB default 0.01).
    pub step_size: f64,
    /// Step-size decrease rate (MATLAB default 0.9).
    pub decrease_rate: f64,
    /// Step-size increase rate (MATLAB default 1.1).
    pub increase_rate: f64,
    /// Learning method.
    pub method: Method,
    /// Ridge λ of the least-squares pass (default 1e-6, MATLAB's RLS equivalent).
    pub ridge: f64,
    /// Model selection.
    pub select: Select,
}

impl Default for TrainOptions {
    fn default() -> Self {
        TrainOptions::MATLAB
    }
}

impl TrainOptions {
    /// MATLAB's `anfisOptions` defaults (Fuzzy Logic Toolbox documentation): 10 epochs,
    /// error goal 0, initial step size 0.01, decrease rate 0.9, increase rate 1.1, hybrid
    /// learning; ridge λ = 1e-6 reproduces its RLS started from 1e6·I. The one owner of the
    /// training defaults: `anfis train`'s flags and `pipeline.json` both start from here.
    pub const MATLAB: TrainOptions = TrainOptions {
        epochs: 10,
        error_goal: 0.0,
        step_size: 0.01,
        decrease_rate: 0.9,
        increase_rate: 1.1,
        method: Method::Hybrid,
        ridge: MATLAB_RIDGE,
        select: Select::Auto,
    };

    /// Checks ranges; errors name the field (`epochs`, `step_size`, …).
    pub fn check(&self) -> Result<()> {
        if self.epochs == 0 || self.epochs > 1_000_000 {
            return Err(Error::at("epochs", "must be between 1 and 1000000"));
        }
        let checks = [
            ("error_goal", self.error_goal, 0.0, false),
            ("step_size", self.step_size, 0.0, true),
            ("decrease_rate", self.decrease_rate, 0.0, true),
            ("increase_rate", self.increase_rate, 0.0, true),
            ("ridge", self.ridge, 0.0, false),
        ];
        for (flag, v, lo, strict) in checks {
            if !(v.is_finite() && if strict { v > lo } else { v >= lo }) {
                return Err(Error::at(
                    flag,
                    format!(
                        "must be a finite number {} {lo}, got {v}",
                        if strict { ">" } else { ">=" }
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// One epoch's figures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpochRecord {
    /// 1-based epoch.
    pub epoch: usize,
    /// Training RMSE.
    pub train_rmse: f64,
    /// Validation RMSE, when validation data is given.
    pub validation_rmse: Option<f64>,
    /// Step size used by this epoch's premise update.
    pub step_size: f64,
}

/// The outcome of training.
#[derive(Debug, Clone)]
pub struct TrainResult {
    /// The selected system.
    pub fis: Fis,
    /// Per-epoch figures.
    pub epochs: Vec<EpochRecord>,
    /// Epoch (1-based) of the selected system.
    pub best_epoch: usize,
    /// Training RMSE of the selected system.
    pub best_train_rmse: f64,
    /// Validation RMSE of the selected system.
    pub best_validation_rmse: Option<f64>,
    /// What selected it.
    pub selected_by: Select,
}

/// What the structure of a trainable system looks like, precomputed.
struct Layout {
    n: usize,
    /// Offset of input i's MFs in the flat MF list.
    offsets: Vec<usize>,
    /// Per rule, per input: flat MF index, or usize::MAX for don't-care.
    ante: Vec<Vec<usize>>,
    /// Per rule: index of its output MF.
    cons: Vec<usize>,
    n_mfs: usize,
    linear: bool,
}

fn layout(fis: &Fis) -> Result<Layout> {
    let n = fis.n_inputs();
    let bad = |m: &str| {
        Err(Error::at(
            "model",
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
    Ok(Layout {
        n,
        offsets,
        ante,
        cons,
        n_mfs: total,
        linear,
    })
}

/// Per-row forward quantities of one epoch, for one chunk of rows.
struct Forward {
    rows: std::ops::Range<usize>,
    mu: Vec<f64>,
    aux: Vec<f64>,
    wn: Vec<f64>,
    sum_w: Vec<f64>,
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
        let mut s = 0.0;
        for (r, a) in lay.ante.iter().enumerate() {
            let mut p = 1.0;
            for &idx in a {
                if idx != usize::MAX {
                    p *= m[idx];
                }
            }
            w[r] = p;
            s += p;
        }
        if s > 0.0 {
            for v in w.iter_mut() {
                *v /= s;
            }
        }
        sum_w[jj] = s;
    }
}

/// Buffers for every chunk of `data`, reused across epochs.
fn forward_buffers(lay: &Layout, data: &Dataset) -> Vec<Forward> {
    let n = data.rows();
    (0..n.div_ceil(CHUNK))
        .map(|k| Forward::new(lay, k * CHUNK..((k + 1) * CHUNK).min(n)))
        .collect()
}

fn forward(fis: &Fis, lay: &Layout, data: &Dataset, bufs: &mut [Forward]) {
    for_each_mut(bufs, |_, b| forward_chunk(fis, lay, data, b));
}

fn set_consequents(fis: &mut Fis, lay: &Layout, theta: &[f64]) {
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
fn solve_consequents(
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
    let two_full = n == 2 && lay.ante.iter().all(|a| a.iter().all(|&i| i != usize::MAX));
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
        if two_full {
            // Two inputs, no don't-cares (the grid partition): ∂wᵣ/∂μ₁ = μ₂ and vice versa.
            for (r, a) in lay.ante.iter().enumerate() {
                let g = de_dy * (f[r] - yhat) / s;
                de_dmu[a[0]] += g * mu[a[1]];
                de_dmu[a[1]] += g * mu[a[0]];
            }
        } else {
            general_de_dmu(lay, mu, &f, yhat, s, de_dy, &mut de_dmu);
        }
        for (m, (&d, mf)) in de_dmu.iter().zip(&mfs).enumerate() {
            if d == 0.0 {
                continue;
            }
            mf.grad_aux(x[input_of[m]], aux[m], &mut dmu);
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
fn error_and_gradient(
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

fn rmse(fis: &Fis, data: &Dataset) -> f64 {
    let mut ev = Evaluator::new(fis);
    let mut sse = 0.0;
    for j in 0..data.rows() {
        let e = data.y[j] - ev.eval(data.row(j));
        sse += e * e;
    }
    (sse / data.rows() as f64).sqrt()
}

fn zigzag(e: &[f64], i: usize, last: usize) -> bool {
    i >= 4
        && i - last >= 4
        && e[i] < e[i - 1]
        && e[i - 1] > e[i - 2]
        && e[i - 2] < e[i - 3]
        && e[i - 3] > e[i - 4]
}

fn falling(e: &[f64], i: usize, last: usize) -> bool {
    i >= 4
        && i - last >= 4
        && e[i] < e[i - 1]
        && e[i - 1] < e[i - 2]
        && e[i - 2] < e[i - 3]
        && e[i - 3] < e[i - 4]
}

/// Trains `init` on `data`, optionally tracking `validation`. `progress` is called after
/// each epoch with its record.
pub fn train(
    init: Fis,
    data: &Dataset,
    validation: Option<&Dataset>,
    opts: &TrainOptions,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<TrainResult> {
    opts.check()?;
    if data.n_inputs != init.n_inputs() {
        return Err(Error::at(
            "data",
            format!(
                "has {} input columns, the model has {} inputs",
                data.n_inputs,
                init.n_inputs()
            ),
        ));
    }
    if let Some(v) = validation {
        if v.n_inputs != init.n_inputs() {
            return Err(Error::at(
                "validation",
                format!(
                    "has {} input columns, the model has {} inputs",
                    v.n_inputs,
                    init.n_inputs()
                ),
            ));
        }
    }
    let select = match (opts.select, validation.is_some()) {
        (Select::Validation, false) => {
            return Err(Error::at(
                "select",
                "validation selection needs --validation data",
            ))
        }
        (Select::Auto, true) => Select::Validation,
        (Select::Auto, false) => Select::Train,
        (s, _) => s,
    };
    let lay = layout(&init)?;
    // The least-squares pass keeps up to 16 P × P partial Gram matrices in flight,
    // P = rules × consequent width: cap P so that stays within memory (2,000 → 32 MB each).
    let unknowns = lay.ante.len() * if lay.linear { lay.n + 1 } else { 1 };
    if unknowns > MAX_UNKNOWNS {
        return Err(Error::at(
            "mfs",
            format!("{} rules give {unknowns} least-squares unknowns; at most {MAX_UNKNOWNS} are trained", lay.ante.len()),
        ));
    }
    let min_width = init
        .inputs
        .iter()
        .map(|i| (i.range[1] - i.range[0]).abs())
        .fold(f64::INFINITY, f64::min)
        .max(1e-300)
        * 1e-9;
    let mut fis = init;
    let mut fw = forward_buffers(&lay, data);
    let mut ss = opts.step_size;
    let (mut last_dec, mut last_inc) = (0usize, 0usize);
    let mut errors = Vec::with_capacity(opts.epochs);
    let mut records = Vec::with_capacity(opts.epochs);
    let mut best_train: Option<(f64, usize, Fis, Option<f64>)> = None;
    let mut best_val: Option<(f64, usize, Fis, f64)> = None;
    for i in 0..opts.epochs {
        forward(&fis, &lay, data, &mut fw);
        if opts.method == Method::Hybrid {
            solve_consequents(&mut fis, &lay, data, &fw, opts.ridge)?;
        }
        let (trn, grad, cgrad) =
            error_and_gradient(&fis, &lay, data, &fw, opts.method == Method::Backprop);
        if !trn.is_finite() {
            return Err(Error::Numeric(format!(
                "training RMSE became non-finite at epoch {}",
                i + 1
            )));
        }
        let val = validation.map(|v| rmse(&fis, v));
        errors.push(trn);
        if best_train.as_ref().is_none_or(|b| trn < b.0) {
            best_train = Some((trn, i + 1, fis.clone(), val));
        }
        if let Some(v) = val {
            if best_val.as_ref().is_none_or(|b| v < b.0) {
                best_val = Some((v, i + 1, fis.clone(), trn));
            }
        }
        let rec = EpochRecord {
            epoch: i + 1,
            train_rmse: trn,
            validation_rmse: val,
            step_size: ss,
        };
        records.push(rec);
        progress(&rec);
        if best_train.as_ref().is_some_and(|b| b.0 <= opts.error_goal) {
            break;
        }
        // Premise (and, for back-propagation, consequent) step along −g/‖g‖.
        let len = (grad
            .iter()
            .flat_map(|g| g.iter())
            .map(|v| v * v)
            .sum::<f64>()
            + cgrad.iter().map(|v| v * v).sum::<f64>())
        .sqrt();
        if len > 0.0 && len.is_finite() {
            let mut m = 0;
            for inp in &mut fis.inputs {
                for f in &mut inp.mfs {
                    for k in 0..f.mf.kind.n_params() {
                        f.mf.p[k] -= ss * grad[m][k] / len;
                    }
                    f.mf.repair(min_width);
                    m += 1;
                }
            }
            if opts.method == Method::Backprop {
                let width = if lay.linear { lay.n + 1 } else { 1 };
                let mut theta = vec![0.0; lay.cons.len() * width];
                for (r, &o) in lay.cons.iter().enumerate() {
                    let cur = fis.output().mfs[o].consequent.params();
                    for k in 0..width {
                        theta[r * width + k] = cur[k] - ss * cgrad[r * width + k] / len;
                    }
                }
                set_consequents(&mut fis, &lay, &theta);
            }
        }
        if zigzag(&errors, i, last_dec) && opts.decrease_rate != 1.0 {
            ss *= opts.decrease_rate;
            last_dec = i;
        } else if falling(&errors, i, last_inc) && opts.increase_rate != 1.0 {
            ss *= opts.increase_rate;
            last_inc = i;
        }
    }
    let (fis, best_epoch, best_train_rmse, best_validation_rmse) = match select {
        Select::Validation => {
            let (v, e, f, t) =
                best_val.expect("validation data gives a validation error each epoch");
            (f, e, t, Some(v))
        }
        _ => {
            let (t, e, f, v) = best_train.expect("at least one epoch ran");
            (f, e, t, v)
        }
    };
    fis.validate()?;
    Ok(TrainResult {
        fis,
        epochs: records,
        best_epoch,
        best_train_rmse,
        best_validation_rmse,
        selected_by: select,
    })
}
