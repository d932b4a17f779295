//! Initial systems from clusters: MATLAB's `genfis2` (subtractive clustering) and
//! `genfis3` (fuzzy c-means, Sugeno), one rule per cluster.
//!
//! Both cluster the input–output data [X y]. Rule k has one `gaussmf` [σᵢₖ cᵢₖ] per input
//! i (MF `in<i>cluster<k>`) and the linear consequent `out1cluster<k>`; strengths are
//! products (`and` = prod), defuzzification the weighted average. The consequents solve,
//! as MATLAB's `genfis2` does with `\`, the least squares min ‖Aθ − y‖ over the normalized
//! strengths w̄ₖ(x): row j of A holds, per rule, [x₁w̄ₖ … x_d w̄ₖ w̄ₖ] — the order of a
//! linear consequent [p₁ … p_d r]. Solved by Householder QR (faer), as `\` does for a
//! full-rank tall system.
//!
//! * genfis2: centres and σᵢ = rᵢ·(maxᵢ − minᵢ)/√8 from [`crate::cluster::subclust`] (one
//!   σ per input, shared by every rule); ranges from the clustering's bounds.
//! * genfis3: centres from [`crate::cluster::fcm`]; σᵢₖ the membership-weighted spread of
//!   input i about centre k, √(Σⱼ uₖⱼᵐ (xⱼᵢ − cᵢₖ)² / Σⱼ uₖⱼᵐ); ranges from the data.

use faer::linalg::solvers::SolveLstsq;
use faer::Mat;

use super::Dataset;
use crate::cluster::{fcm, subclust, FcmOptions, SubclustOptions};
use crate::error::{Error, Result};
use crate::fis::{Connective, Consequent, Fis, Input, InputMf, Mf, MfKind, OutputMf, Rule};

/// [X y] row-major.
fn joined(data: &Dataset) -> Vec<f64> {
    (0..data.y.len())
        .flat_map(|j| {
            data.row(j)
                .iter()
                .copied()
                .chain(std::iter::once(data.y[j]))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The system of rules with centres `centers[k][i]` and spreads `sigmas[k][i]` on input
/// ranges `ranges`, output range `out`, consequents by least squares on `data`.
fn from_clusters(
    data: &Dataset,
    centers: &[Vec<f64>],
    sigmas: &[Vec<f64>],
    ranges: &[[f64; 2]],
    out: [f64; 2],
) -> Result<Fis> {
    let d = data.n_inputs;
    let rules = centers.len();
    let unknowns = rules * (d + 1);
    if unknowns > super::MAX_UNKNOWNS {
        return Err(Error::at(
            "rules",
            format!(
                "{rules} clusters of {d} inputs are {unknowns} consequent unknowns (at most {}): use larger radii or fewer clusters",
                super::MAX_UNKNOWNS
            ),
        ));
    }
    if let Some((k, i)) = (0..rules)
        .flat_map(|k| (0..d).map(move |i| (k, i)))
        .find(|&(k, i)| !(sigmas[k][i].is_finite() && sigmas[k][i] > 0.0))
    {
        return Err(Error::at(
            format!("cluster {}", k + 1),
            format!(
                "has no spread along input {} (its points coincide there)",
                i + 1
            ),
        ));
    }
    let inputs: Vec<Input> = (0..d)
        .map(|i| Input {
            name: data.names[i].clone(),
            range: ranges[i],
            mfs: (0..rules)
                .map(|k| InputMf {
                    name: format!("in{}cluster{}", i + 1, k + 1),
                    mf: Mf::new(MfKind::Gauss, &[sigmas[k][i], centers[k][i]]),
                })
                .collect(),
        })
        .collect();
    let n = data.y.len();
    let mut a = Mat::<f64>::zeros(n, unknowns);
    let mut w = vec![0.0; rules];
    for j in 0..n {
        let x = data.row(j);
        for (k, wk) in w.iter_mut().enumerate() {
            let s: f64 = (0..d)
                .map(|i| {
                    let z = (x[i] - centers[k][i]) / sigmas[k][i];
                    z * z
                })
                .sum();
            *wk = (-0.5 * s).exp();
        }
        let total: f64 = w.iter().sum();
        if total.is_nan() || total <= 0.0 {
            return Err(Error::at(
                format!("row {}", j + 1),
                "no cluster's rule fires there (every strength underflows to 0)",
            ));
        }
        for (k, wk) in w.iter().enumerate() {
            let wn = wk / total;
            for i in 0..d {
                a[(j, k * (d + 1) + i)] = x[i] * wn;
            }
            a[(j, k * (d + 1) + d)] = wn;
        }
    }
    let y = Mat::<f64>::from_fn(n, 1, |j, _| data.y[j]);
    let theta = if n >= unknowns {
        a.qr().solve_lstsq(&y)
    } else {
        return Err(Error::at(
            "rules",
            format!("{unknowns} consequent unknowns for {n} rows: more rows or fewer clusters"),
        ));
    };
    if (0..unknowns).any(|p| !theta[(p, 0)].is_finite()) {
        return Err(Error::Numeric(
            "the consequents' least squares is singular (clusters whose rules never separate)"
                .into(),
        ));
    }
    let out_mfs = (0..rules)
        .map(|k| OutputMf {
            name: format!("out1cluster{}", k + 1),
            consequent: Consequent::Linear((0..=d).map(|p| theta[(k * (d + 1) + p, 0)]).collect()),
        })
        .collect();
    let rules = (0..rules)
        .map(|k| Rule {
            antecedent: vec![k as i32 + 1; d],
            consequents: vec![k as i32 + 1],
            weight: 1.0,
            connective: Connective::And,
        })
        .collect();
    super::genfis::sugeno(data, inputs, out, out_mfs, rules)
}

/// MATLAB's `genfis2`: subtractive clustering of [X y] with `opts` (radii and bounds per
/// column of [X y]).
pub fn genfis2(data: &Dataset, opts: &SubclustOptions) -> Result<Fis> {
    let d = data.n_inputs;
    let c = subclust(&joined(data), d + 1, opts)?;
    let (lo, hi) = &c.bounds;
    let sigmas = vec![c.sigmas[..d].to_vec(); c.centers.len()];
    let ranges: Vec<[f64; 2]> = (0..d).map(|i| [lo[i], hi[i]]).collect();
    from_clusters(data, &c.centers, &sigmas, &ranges, [lo[d], hi[d]])
}

/// MATLAB's `genfis3` (Sugeno): fuzzy c-means of [X y] with `opts`.
pub fn genfis3(data: &Dataset, opts: &FcmOptions) -> Result<Fis> {
    let d = data.n_inputs;
    let xy = joined(data);
    let f = fcm(&xy, d + 1, opts)?;
    let n = data.y.len();
    let m = opts.exponent;
    let sigmas: Vec<Vec<f64>> = (0..opts.clusters)
        .map(|k| {
            let w: Vec<f64> = (0..n).map(|j| f.u[k * n + j].powf(m)).collect();
            let total: f64 = w.iter().sum();
            (0..d)
                .map(|i| {
                    let v: f64 = (0..n)
                        .map(|j| w[j] * (xy[j * (d + 1) + i] - f.centers[k][i]).powi(2))
                        .sum();
                    (v / total).sqrt()
                })
                .collect()
        })
        .collect();
    let range = |c: usize| {
        let col = (0..n).map(|j| xy[j * (d + 1) + c]);
        [
            col.clone().fold(f64::INFINITY, f64::min),
            col.fold(f64::NEG_INFINITY, f64::max),
        ]
    };
    let ranges: Vec<[f64; 2]> = (0..d).map(range).collect();
    from_clusters(data, &f.centers, &sigmas, &ranges, range(d))
}

/// One rule: a `gaussmf` per input centred on its range with σ a thousand times the range
/// (1 for a constant input), so every row — and every row within hundreds of ranges of
/// the data — fires the rule alike and the normalized strength is
/// exactly 1 — the system's output is its consequent, and training's least-squares pass
/// makes a linear one linear regression (a constant one the mean). Consequents start at 0.
pub fn one_rule(data: &Dataset, order: super::Order) -> Result<Fis> {
    let d = data.n_inputs;
    let span = |v: &[f64]| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        [lo, hi]
    };
    let inputs = (0..d)
        .map(|i| {
            let [lo, hi] = span(&data.column(i));
            let sigma = if hi > lo { 1e3 * (hi - lo) } else { 1.0 };
            Input {
                name: data.names[i].clone(),
                range: [lo, hi],
                mfs: vec![InputMf {
                    name: format!("in{}mf1", i + 1),
                    mf: Mf::new(MfKind::Gauss, &[sigma, 0.5 * (lo + hi)]),
                }],
            }
        })
        .collect();
    let consequent = match order {
        super::Order::First => Consequent::Linear(vec![0.0; d + 1]),
        super::Order::Zero => Consequent::Constant(0.0),
    };
    let rule = Rule {
        antecedent: vec![1; d],
        consequents: vec![1],
        weight: 1.0,
        connective: Connective::And,
    };
    let out = OutputMf {
        name: "out1mf1".into(),
        consequent,
    };
    super::genfis::sugeno(data, inputs, span(&data.y), vec![out], vec![rule])
}
