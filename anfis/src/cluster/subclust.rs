//! Subtractive clustering (Chiu, "Fuzzy model identification based on cluster
//! estimation", J. Intelligent & Fuzzy Systems 2, 1994) as MATLAB's `subclust` runs it.
//!
//! The data are normalized to the unit box by the bounds (default: each column's min and
//! max). Every point's potential is Pᵢ = Σⱼ exp(−α‖(xᵢ − xⱼ)/r‖²) with α = 4 (the radii r
//! per column, in normalized units). The point of highest potential P* is taken; with
//! ratio ρ = P*/P₁ (P₁: the first centre's potential) it is
//! * accepted when ρ > `accept`;
//! * in the grey zone (`reject` < ρ ≤ `accept`), accepted when d_min + ρ ≥ 1, d_min the
//!   smallest distance ‖(x* − c)/r‖ to a centre found so far — else its potential is set
//!   to 0 and the next highest is tried;
//! * and the search ends when ρ ≤ `reject` (or every potential is 0).
//!
//! An accepted centre c removes P*·exp(−α‖(x − c)/(η·r)‖²) from every potential (η: the
//! squash factor), clipped at 0. MATLAB's defaults: η = 1.25, accept 0.5, reject 0.15,
//! r = 0.5. The centres are returned in data units, and each column's spread
//! σ = r·(max − min)/√8 — the Gaussian whose exp(−α d²/r²) matches at the cluster's radius.
//! Ties between equal potentials go to the first point, as MATLAB's `max`.

use crate::error::{Error, Result};

/// Subtractive-clustering settings (MATLAB's `subclust` options).
#[derive(Debug, Clone, PartialEq)]
pub struct SubclustOptions {
    /// Cluster radius per column, in units of the normalized box (0, 1].
    pub radii: Vec<f64>,
    /// (min, max) per column; `None`: the data's.
    pub bounds: Option<(Vec<f64>, Vec<f64>)>,
    /// η.
    pub squash: f64,
    /// Accept ratio.
    pub accept: f64,
    /// Reject ratio.
    pub reject: f64,
}

impl SubclustOptions {
    /// MATLAB's defaults for `cols` columns: radii 0.5, squash 1.25, accept 0.5,
    /// reject 0.15, the data's bounds.
    pub fn matlab(cols: usize) -> SubclustOptions {
        SubclustOptions {
            radii: vec![0.5; cols],
            bounds: None,
            squash: 1.25,
            accept: 0.5,
            reject: 0.15,
        }
    }
}

/// The clusters found.
#[derive(Debug, Clone, PartialEq)]
pub struct Subclusters {
    /// Centres, in data units, in the order found (each `cols` long).
    pub centers: Vec<Vec<f64>>,
    /// σ per column.
    pub sigmas: Vec<f64>,
    /// The bounds used (min, max) per column.
    pub bounds: (Vec<f64>, Vec<f64>),
}

fn check(opts: &SubclustOptions, cols: usize) -> Result<()> {
    if opts.radii.len() != cols {
        return Err(Error::at(
            "radii",
            format!(
                "{} radii for {cols} columns (give one, or one per column)",
                opts.radii.len()
            ),
        ));
    }
    if let Some(r) = opts
        .radii
        .iter()
        .find(|r| !(r.is_finite() && **r > 0.0 && **r <= 1.0))
    {
        return Err(Error::at(
            "radii",
            format!(
                "must be in (0, 1] (units of the normalized data box), got {}",
                crate::error::num(*r)
            ),
        ));
    }
    if !(opts.squash.is_finite() && opts.squash > 0.0) {
        return Err(Error::at("squash", "must be a finite number > 0"));
    }
    let ratio = |v: f64| v.is_finite() && (0.0..=1.0).contains(&v);
    if !ratio(opts.accept) || !ratio(opts.reject) || opts.accept < opts.reject {
        return Err(Error::at(
            "accept",
            format!(
                "accept and reject must be in [0, 1] with accept >= reject, got {} and {}",
                crate::error::num(opts.accept),
                crate::error::num(opts.reject)
            ),
        ));
    }
    Ok(())
}

/// The bounds: given, or each column's min and max; a column whose bounds are equal
/// cannot be normalized.
fn bounds(data: &[f64], cols: usize, opts: &SubclustOptions) -> Result<(Vec<f64>, Vec<f64>)> {
    let (lo, hi) = match &opts.bounds {
        Some((lo, hi)) => {
            if lo.len() != cols || hi.len() != cols {
                return Err(Error::at(
                    "bounds",
                    format!("need {cols} minima and {cols} maxima"),
                ));
            }
            (lo.clone(), hi.clone())
        }
        None => {
            let mut lo = vec![f64::INFINITY; cols];
            let mut hi = vec![f64::NEG_INFINITY; cols];
            for row in data.chunks_exact(cols) {
                for (k, v) in row.iter().enumerate() {
                    lo[k] = lo[k].min(*v);
                    hi[k] = hi[k].max(*v);
                }
            }
            (lo, hi)
        }
    };
    for k in 0..cols {
        if !(lo[k].is_finite() && hi[k].is_finite() && hi[k] > lo[k]) {
            let why = if opts.bounds.is_some() {
                ""
            } else {
                " (the column is constant: give its bounds)"
            };
            return Err(Error::at(
                "bounds",
                format!(
                    "column {} has bounds [{}, {}]: need min < max{why}",
                    k + 1,
                    crate::error::num(lo[k]),
                    crate::error::num(hi[k])
                ),
            ));
        }
    }
    Ok((lo, hi))
}

/// Squared distance ‖(a − b)·scale‖².
fn dist2(a: &[f64], b: &[f64], scale: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(scale)
        .map(|((x, y), s)| {
            let d = (x - y) * s;
            d * d
        })
        .sum()
}

/// The first index of the largest value (MATLAB's `max`).
fn argmax(v: &[f64]) -> (f64, usize) {
    let mut best = (f64::NEG_INFINITY, 0);
    for (k, x) in v.iter().enumerate() {
        if *x > best.0 {
            best = (*x, k);
        }
    }
    best
}

/// Clusters `data` (`rows × cols`, row-major).
pub fn subclust(data: &[f64], cols: usize, opts: &SubclustOptions) -> Result<Subclusters> {
    if cols == 0 || data.is_empty() || data.len() % cols != 0 {
        return Err(Error::at("data", "needs at least one row"));
    }
    check(opts, cols)?;
    let (lo, hi) = bounds(data, cols, opts)?;
    let n = data.len() / cols;
    let x: Vec<f64> = data
        .chunks_exact(cols)
        .flat_map(|row| {
            (0..cols)
                .map(|k| (row[k] - lo[k]) / (hi[k] - lo[k]))
                .collect::<Vec<_>>()
        })
        .collect();
    let row = |i: usize| &x[i * cols..(i + 1) * cols];
    let accum: Vec<f64> = opts.radii.iter().map(|r| 1.0 / r).collect();
    let squash: Vec<f64> = opts.radii.iter().map(|r| 1.0 / (opts.squash * r)).collect();
    // Each potential sums over every point in index order, whatever the thread count.
    let mut pot: Vec<f64> = crate::par::map_chunks(n, 64, |_, rows| {
        rows.map(|i| {
            (0..n)
                .map(|j| (-4.0 * dist2(row(i), row(j), &accum)).exp())
                .sum::<f64>()
        })
        .collect::<Vec<f64>>()
    })
    .concat();
    let (reference, first) = argmax(&pot);
    let (mut best, mut at) = (reference, first);
    let mut centers: Vec<Vec<f64>> = Vec::new();
    while best > 0.0 {
        let point = row(at).to_vec();
        let ratio = best / reference;
        let accept = if ratio > opts.accept {
            true
        } else if ratio > opts.reject {
            let d_min = centers
                .iter()
                .map(|c| dist2(&point, c, &accum))
                .fold(f64::INFINITY, f64::min)
                .sqrt();
            if d_min + ratio >= 1.0 {
                true
            } else {
                pot[at] = 0.0;
                (best, at) = argmax(&pot);
                continue;
            }
        } else {
            break;
        };
        debug_assert!(accept);
        for (i, p) in pot.iter_mut().enumerate() {
            *p = (*p - best * (-4.0 * dist2(&point, row(i), &squash)).exp()).max(0.0);
        }
        centers.push(point);
        (best, at) = argmax(&pot);
    }
    let centers = centers
        .into_iter()
        .map(|c| {
            c.iter()
                .enumerate()
                .map(|(k, v)| v * (hi[k] - lo[k]) + lo[k])
                .collect()
        })
        .collect();
    let sigmas = (0..cols)
        .map(|k| opts.radii[k] * (hi[k] - lo[k]) / 8f64.sqrt())
        .collect();
    Ok(Subclusters {
        centers,
        sigmas,
        bounds: (lo, hi),
    })
}
