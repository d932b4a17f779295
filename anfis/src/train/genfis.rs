//! The initial system of MATLAB's `genfis1` (grid partition) from training data.
//!
//! Per input i with data range [lo, hi] and nᵢ MFs, centres cⱼ = linspace(lo, hi, nᵢ) and
//! half-spacing a = (hi − lo)/(2(nᵢ − 1)); MATLAB's `genparam` then sets, per family:
//! gbellmf [a 2 c]; gaussmf [a/√(2 ln 2) c]; gauss2mf [σ c−0.6a σ c+0.6a] with
//! σ = 0.4a/√(2 ln 2); trimf [c−2a c c+2a]; trapmf and pimf [c−1.4a c−0.6a c+0.6a c+1.4a];
//! dsigmf [t c−a t c+a] and psigmf [t c−a −t c+a] with t = 10nᵢ/(hi − lo). sigmf, smf and
//! zmf are open on one side and, as in MATLAB, not offered for grid partitions.
//! Rules: every combination of MFs, the last input varying fastest; rule k uses output
//! MF k; first-order (linear) consequents start at 0. The output range is [min y, max y].

use super::Dataset;
use crate::error::{Error, Result};
use crate::fis::{
    AndMethod, Connective, Consequent, Defuzz, Fis, Input, InputMf, Mf, MfKind, OrMethod, Output,
    OutputMf, Rule,
};

/// Consequent order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Order {
    /// Constant consequents.
    #[serde(rename = "constant")]
    Zero,
    /// Linear consequents (MATLAB's default).
    #[serde(rename = "linear")]
    First,
}

impl Order {
    /// Both orders, with MATLAB's names of their consequents.
    pub const ALL: [(Order, &'static str); 2] =
        [(Order::First, "linear"), (Order::Zero, "constant")];
}

/// Initial MF parameters of MATLAB's `genparam` for `kind` on [lo, hi].
pub fn initial_mfs(kind: MfKind, n: usize, lo: f64, hi: f64) -> Result<Vec<Mf>> {
    if n < 2 {
        return Err(Error::at(
            "mfs",
            "grid partitions need at least 2 MFs per input",
        ));
    }
    let a = (hi - lo) / 2.0 / (n as f64 - 1.0);
    let r2 = (2.0 * 2f64.ln()).sqrt();
    let centre = |j: usize| {
        // MATLAB linspace: lo + j·(hi − lo)/(n − 1), with the last point exactly hi.
        if j == n - 1 {
            hi
        } else {
            lo + j as f64 * (hi - lo) / (n as f64 - 1.0)
        }
    };
    let t = 10.0 / (hi - lo) * n as f64;
    let mfs = (0..n)
        .map(|j| {
            let c = centre(j);
            let p: Vec<f64> = match kind {
                MfKind::GBell => vec![a, 2.0, c],
                MfKind::Gauss => vec![a / r2, c],
                MfKind::Gauss2 => {
                    let s = 0.4 * a / r2;
                    vec![s, c - 0.6 * a, s, c + 0.6 * a]
                }
                MfKind::Tri => vec![c - 2.0 * a, c, c + 2.0 * a],
                MfKind::Trap | MfKind::Pi => {
                    vec![c - 1.4 * a, c - 0.6 * a, c + 0.6 * a, c + 1.4 * a]
                }
                MfKind::DSig => vec![t, c - a, t, c + a],
                MfKind::PSig => vec![t, c - a, -t, c + a],
                MfKind::Sig | MfKind::S | MfKind::Z => unreachable!("rejected below"),
            };
            Mf::new(kind, &p)
        })
        .collect();
    Ok(mfs)
}

/// Builds the grid-partition system for `data`.
pub fn genfis1(data: &Dataset, mfs: &[usize], kinds: &[MfKind], order: Order) -> Result<Fis> {
    let n = data.n_inputs;
    for k in kinds {
        if matches!(k, MfKind::Sig | MfKind::S | MfKind::Z) {
            return Err(Error::at(
                "mf_type",
                format!("{} is open on one side and cannot form a grid partition (MATLAB's genfis1 rejects it too)", k.name()),
            ));
        }
    }
    let mut inputs = Vec::with_capacity(n);
    for i in 0..n {
        let col = data.column(i);
        let lo = col.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = col.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if lo == hi {
            return Err(Error::at(
                format!("column `{}`", data.names[i]),
                format!("is constant ({lo}): an input needs a range to partition"),
            ));
        }
        let m = initial_mfs(kinds[i], mfs[i], lo, hi)?;
        inputs.push(Input {
            name: data.names[i].clone(),
            range: [lo, hi],
            mfs: m
                .into_iter()
                .enumerate()
                .map(|(j, mf)| InputMf {
                    name: format!("in{}mf{}", i + 1, j + 1),
                    mf,
                })
                .collect(),
        });
    }
    let n_rules: usize = mfs.iter().product();
    let mut rules = Vec::with_capacity(n_rules);
    for k in 0..n_rules {
        let mut rest = k;
        let mut ante = vec![0i32; n];
        for i in (0..n).rev() {
            ante[i] = (rest % mfs[i]) as i32 + 1;
            rest /= mfs[i];
        }
        rules.push(Rule {
            antecedent: ante,
            consequents: vec![k as i32 + 1],
            weight: 1.0,
            connective: Connective::And,
        });
    }
    let ylo = data.y.iter().copied().fold(f64::INFINITY, f64::min);
    let yhi = data.y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let out_mfs = (0..n_rules)
        .map(|k| OutputMf {
            name: format!("out1mf{}", k + 1),
            consequent: match order {
                Order::First => Consequent::Linear(vec![0.0; n + 1]),
                Order::Zero => Consequent::Constant(0.0),
            },
        })
        .collect();
    sugeno(data, inputs, [ylo, yhi], out_mfs, rules)
}

/// An initial system as MATLAB's genfis functions make it: Sugeno with product AND,
/// probabilistic OR and the weighted average, its output named after `data`'s target.
pub(super) fn sugeno(
    data: &Dataset,
    inputs: Vec<Input>,
    range: [f64; 2],
    mfs: Vec<OutputMf>,
    rules: Vec<Rule>,
) -> Result<Fis> {
    Fis::new(
        "anfis".into(),
        inputs,
        Output {
            name: data.target.clone(),
            range,
            mfs,
        },
        rules,
        AndMethod::Prod,
        OrMethod::ProbOr,
        Defuzz::WtAver,
    )
}
