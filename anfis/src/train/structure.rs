//! The structure training starts from, and `auto`: the structure chosen from the data.
//!
//! MATLAB's default (genfis1's grid of 5 MFs per input, linear consequents) is sound for
//! the thesis's two-input datasets and unsound for almost anything else: 3 inputs are
//! 125 rules and 500 unknowns, 10 inputs 9.7 million rules. `auto` keeps that grid where
//! it is sound — at most [`SOUND_INPUTS`] inputs and at least [`ROWS_PER_UNKNOWN`] rows
//! per consequent unknown — and otherwise compares, by held-out RMSE, one rule (whose
//! linear consequent *is* linear regression), grids of 2–5 MFs per input and subtractive
//! clusterings of several radii, each with no more unknowns than the rows allow
//! ([`unknown_bound`]), then the ridge of the least-squares pass. The held-out rows are
//! the validation data when given (the epoch of least validation error kept, MATLAB's
//! checking-data rule), else scikit-learn's default `KFold(n_splits=5)`: [`FOLDS`]
//! contiguous folds of the training rows, unshuffled, errors pooled over folds and the
//! epoch count of least pooled error kept (early stopping) when the chosen structure is
//! retrained on all rows.

use serde::{Deserialize, Serialize};

use super::clustered::{genfis2, genfis3, one_rule};
use super::genfis::{genfis1, Order};
use super::linear::HeldOut;
use super::options::{Select, TrainOptions, MAX_UNKNOWNS};
use super::spec::{CheckedTrain, Plan, Structure, MATLAB_MFS, MAX_GRID_RULES};
use super::{hybrid, Dataset};
use crate::cluster::{FcmOptions, SubclustOptions};
use crate::error::{Error, Result};
use crate::fis::Fis;

/// Most inputs for which `auto` keeps MATLAB's grid without a search.
pub const SOUND_INPUTS: usize = 2;
/// Rows of fitting data `auto` asks for each consequent unknown (a rule of thumb of
/// regression practice: ten observations per parameter).
pub const ROWS_PER_UNKNOWN: usize = 10;
/// Folds of the cross-validation when no validation data is given (scikit-learn's
/// `KFold` default).
pub const FOLDS: usize = 5;
/// Most rows the search compares candidates on: past it, every k-th row (evenly spaced,
/// so contiguous folds stay contiguous in time) — subtractive clustering is quadratic in
/// the rows, and ≈ 20,000 rows took minutes to search. The chosen structure is then
/// trained on every row.
pub const SEARCH_ROWS: usize = 5_000;
/// How much lower a more complex candidate's held-out RMSE must be to replace a simpler
/// one: a fixed 1 %, in the spirit of the one-standard-error rule (Hastie, Tibshirani and
/// Friedman, *The Elements of Statistical Learning*, §7.10) — differences smaller than
/// that are noise in the folds, and the simpler structure extrapolates better.
pub const MARGIN: f64 = 0.01;
/// Subtractive-clustering radii `auto` tries (MATLAB's default 0.5 among them).
const RADII: [f64; 5] = [0.25, 0.35, 0.5, 0.7, 1.0];
/// Ridges λ `auto` tries beside the given one for the chosen structure. λ is in the
/// units of AᵀA, which depend on the inputs' scales; the held-out error, not a rule,
/// decides whether one of them helps.
const RIDGES: [f64; 3] = [1e-4, 1e-2, 1.0];

/// One structure tried, or the one trained.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tried {
    /// `one_rule`, `grid`, `subclust` or `fcm`.
    pub structure: String,
    /// MFs per input (grid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mfs: Option<Vec<usize>>,
    /// Radius (subclust).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Clusters (fcm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clusters: Option<usize>,
    /// Rules (0 when it could not be built).
    pub rules: usize,
    /// Consequent unknowns of one least-squares pass.
    pub unknowns: usize,
    /// Ridge λ of its least-squares pass.
    pub ridge: f64,
    /// Its held-out RMSE at its best epoch, when measured.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub held_out_rmse: Option<f64>,
    /// That epoch.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub epochs: Option<usize>,
    /// Why it was not compared, when it was not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skipped: Option<String>,
}

/// What structure training used, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Choice {
    /// The structure asked for.
    pub requested: Structure,
    /// The structure trained.
    pub chosen: Tried,
    /// Where the candidates were compared (a search only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub held_out: Option<HeldOut>,
    /// Folds, when compared by cross-validation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub folds: Option<usize>,
    /// Most consequent unknowns a candidate could have (a search only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unknown_bound: Option<usize>,
    /// Why, in a sentence.
    pub why: String,
    /// Every candidate of a search, in the order tried.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub candidates: Vec<Tried>,
}

impl Choice {
    /// Whether a search chose it (what the model's provenance records).
    pub fn searched(&self) -> bool {
        !self.candidates.is_empty()
    }

    /// One line for a person: what was trained and why.
    pub fn line(&self) -> String {
        format!("structure: {} — {}", describe(&self.chosen), self.why)
    }
}

/// "grid 3×3 MFs (9 rules, 27 unknowns)" and the like.
pub fn describe(t: &Tried) -> String {
    let what = match t.structure.as_str() {
        "grid" => format!(
            "grid of {} MFs",
            t.mfs
                .as_ref()
                .map(|m| m
                    .iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join("×"))
                .unwrap_or_default()
        ),
        "subclust" => format!("subclust radius {}", t.radius.unwrap_or(0.0)),
        "fcm" => format!("fcm {} clusters", t.clusters.unwrap_or(0)),
        _ => "one rule".to_string(),
    };
    format!("{what} ({} rules, {} unknowns)", t.rules, t.unknowns)
}

/// The most consequent unknowns a candidate fitted on `rows` rows may have: one per
/// [`ROWS_PER_UNKNOWN`] rows, never fewer than one rule's, never more than one
/// least-squares pass solves.
pub fn unknown_bound(rows: usize, per_rule: usize) -> usize {
    (rows / ROWS_PER_UNKNOWN).max(per_rule).min(MAX_UNKNOWNS)
}

/// Consequent unknowns per rule.
fn per_rule(n_inputs: usize, order: Order) -> usize {
    match order {
        Order::First => n_inputs + 1,
        Order::Zero => 1,
    }
}

/// The initial system, the options to train it with and the record of the choice.
#[derive(Debug, Clone)]
pub struct Decided {
    /// The system training starts from.
    pub init: Fis,
    /// The options (a search sets the ridge, and the epochs from its early stopping).
    pub opts: TrainOptions,
    /// What was chosen and why.
    pub choice: Choice,
    /// The (fit, held-out) pairs a cross-validated search compared on.
    pub folds: Vec<(Dataset, Dataset)>,
}

/// A structure as `auto` builds it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    OneRule,
    Grid(usize),
    Subclust(f64),
}

fn build(shape: Shape, data: &Dataset, spec: &CheckedTrain) -> Result<Fis> {
    let n = data.n_inputs;
    match shape {
        Shape::OneRule => one_rule(data, spec.order),
        Shape::Grid(m) => genfis1(data, &vec![m; n], &spec.kinds, spec.order),
        Shape::Subclust(r) => {
            let mut o = SubclustOptions::matlab(n + 1);
            o.radii = vec![r; n + 1];
            genfis2(data, &o)
        }
    }
}

/// What a [`Tried`] records of a structure's own settings.
enum Settings {
    OneRule,
    Grid(Vec<usize>),
    Subclust(f64),
    Fcm(usize),
}

impl Settings {
    fn of(shape: Shape, n: usize) -> Settings {
        match shape {
            Shape::OneRule => Settings::OneRule,
            Shape::Grid(m) => Settings::Grid(vec![m; n]),
            Shape::Subclust(r) => Settings::Subclust(r),
        }
    }
}

fn tried(settings: Settings, fis: Option<&Fis>, ridge: f64) -> Tried {
    let rules = fis.map_or(0, |f| f.rules.len());
    let per = fis.map_or(0, |f| match f.output().mfs.first().map(|m| &m.consequent) {
        Some(crate::fis::Consequent::Linear(c)) => c.len(),
        _ => 1,
    });
    let (structure, mfs, radius, clusters) = match settings {
        Settings::OneRule => ("one_rule", None, None, None),
        Settings::Grid(m) => ("grid", Some(m), None, None),
        Settings::Subclust(r) => ("subclust", None, Some(r), None),
        Settings::Fcm(k) => ("fcm", None, None, Some(k)),
    };
    Tried {
        structure: structure.into(),
        mfs,
        radius,
        clusters,
        rules,
        unknowns: rules * per,
        ridge,
        held_out_rmse: None,
        epochs: None,
        skipped: None,
    }
}

/// Decides the initial system for `plan` on `data` (with `validation` when given).
pub fn decide(
    data: &Dataset,
    validation: Option<&Dataset>,
    spec: &CheckedTrain,
) -> Result<Decided> {
    let n = data.n_inputs;
    let asked = |init: Fis, requested: Structure, t: Tried| Decided {
        init,
        opts: spec.opts.clone(),
        choice: Choice {
            requested,
            chosen: t,
            held_out: None,
            folds: None,
            unknown_bound: None,
            why: "as asked".into(),
            candidates: Vec::new(),
        },
        folds: Vec::new(),
    };
    let counts = |field: &str, k: usize| {
        Error::at(
            field,
            format!("gives {k} values for the {n} inputs of the data"),
        )
    };
    if spec.plan != Plan::Given && spec.kinds.len() != n {
        return Err(counts("mf_type", spec.kinds.len()));
    }
    match &spec.plan {
        Plan::Grid(mfs) if mfs.len() != n => Err(counts("mfs", mfs.len())),
        Plan::Given => Err(Error::at("init_model", "no system was given to start from")),
        Plan::Grid(mfs) => {
            let fis = genfis1(data, mfs, &spec.kinds, spec.order)?;
            let t = tried(Settings::Grid(mfs.clone()), Some(&fis), spec.opts.ridge);
            Ok(asked(fis, Structure::Grid, t))
        }
        Plan::Subclust(r) => {
            let fis = build(Shape::Subclust(*r), data, spec)?;
            let t = tried(Settings::Subclust(*r), Some(&fis), spec.opts.ridge);
            Ok(asked(fis, Structure::Subclust, t))
        }
        Plan::Fcm(k) => {
            let fis = genfis3(data, &FcmOptions::matlab(*k))?;
            let t = tried(Settings::Fcm(*k), Some(&fis), spec.opts.ridge);
            Ok(asked(fis, Structure::Fcm, t))
        }
        Plan::Auto => auto(data, validation, spec),
    }
}

/// Whether MATLAB's grid is sound for `data`: few inputs, enough rows per unknown.
fn matlab_grid_is_sound(data: &Dataset, order: Order) -> bool {
    let n = data.n_inputs;
    let unknowns = MATLAB_MFS.pow(n as u32) * per_rule(n, order);
    n <= SOUND_INPUTS && unknowns * ROWS_PER_UNKNOWN <= data.rows()
}

fn auto(data: &Dataset, validation: Option<&Dataset>, spec: &CheckedTrain) -> Result<Decided> {
    let n = data.n_inputs;
    if matlab_grid_is_sound(data, spec.order) {
        let mfs = vec![MATLAB_MFS; n];
        let fis = genfis1(data, &mfs, &spec.kinds, spec.order)?;
        let chosen = tried(Settings::Grid(mfs), Some(&fis), spec.opts.ridge);
        let why = format!(
            "MATLAB's genfis1 default, kept: {n} input(s) (at most {SOUND_INPUTS}) and {} rows for {} unknowns (at least {ROWS_PER_UNKNOWN} per unknown)",
            data.rows(),
            chosen.unknowns
        );
        return Ok(Decided {
            init: fis,
            opts: spec.opts.clone(),
            choice: Choice {
                requested: Structure::Auto,
                chosen,
                held_out: None,
                folds: None,
                unknown_bound: None,
                why,
                candidates: Vec::new(),
            },
            folds: Vec::new(),
        });
    }
    let searched = thin(data);
    let (pairs, held_out) = match validation {
        Some(v) => (vec![(searched.clone(), thin(v))], HeldOut::Validation),
        None => {
            if data.rows() < 2 {
                return Err(Error::at(
                    "structure",
                    "auto needs at least 2 rows to hold some out (or validation data)",
                ));
            }
            (
                folds(&searched, FOLDS.min(data.rows())),
                HeldOut::CrossValidation,
            )
        }
    };
    let fit_rows = pairs.iter().map(|(f, _)| f.rows()).min().unwrap_or(0);
    let bound = unknown_bound(fit_rows, per_rule(n, spec.order));
    let search = Search {
        pairs: &pairs,
        spec,
        bound,
    };
    let mut candidates = Vec::new();
    let mut best: Option<(usize, f64)> = None;
    for shape in shapes(n, spec.order) {
        let t = search.score(shape, spec.opts.ridge);
        if let Some(r) = t.held_out_rmse {
            if best.is_none_or(|(_, b)| r < b * (1.0 - MARGIN)) {
                best = Some((candidates.len(), r));
            }
        }
        candidates.push((shape, t));
    }
    let Some((k, _)) = best else {
        let why: Vec<String> = candidates
            .iter()
            .map(|(_, t)| format!("{}: {}", t.structure, t.skipped.clone().unwrap_or_default()))
            .collect();
        return Err(Error::at(
            "structure",
            format!(
                "auto found no structure it could train ({})",
                crate::error::clip(&why.join("; "))
            ),
        ));
    };
    let shape = candidates[k].0;
    let mut chosen = candidates[k].1.clone();
    // The ridge, for the chosen structure only, kept when it lowers the held-out error.
    for ridge in RIDGES {
        if ridge == spec.opts.ridge {
            continue;
        }
        let t = search.score(shape, ridge);
        if t.held_out_rmse
            .zip(chosen.held_out_rmse)
            .is_some_and(|(a, b)| a < b * (1.0 - MARGIN))
        {
            chosen = t.clone();
        }
        candidates.push((shape, t));
    }
    let init = build(shape, data, spec)?;
    let mut opts = spec.opts.clone();
    opts.ridge = chosen.ridge;
    if held_out == HeldOut::CrossValidation {
        // Early stopping: retrained on every row for the epoch count of least pooled
        // held-out error, that last epoch kept.
        opts.epochs = chosen.epochs.unwrap_or(opts.epochs).max(1);
        opts.select = Select::Train;
    }
    let compared = candidates
        .iter()
        .filter(|(_, t)| t.held_out_rmse.is_some())
        .count();
    let why = format!(
        "least held-out RMSE ({}, a more complex candidate needing {}% less) of {compared} compared by {}, each with at most {bound} unknowns (one per {ROWS_PER_UNKNOWN} fitting rows); MATLAB's grid of {MATLAB_MFS} MFs is kept only for at most {SOUND_INPUTS} inputs with {ROWS_PER_UNKNOWN} rows per unknown",
        crate::error::num(chosen.held_out_rmse.unwrap_or(f64::NAN)),
        MARGIN * 100.0,
        match held_out {
            HeldOut::Validation => "the validation data".to_string(),
            _ => format!("{}-fold contiguous cross-validation of the training data", pairs.len()),
        }
    );
    let why = if searched.rows() < data.rows() {
        format!(
            "{why}; compared on one row in {} of the {} ({SEARCH_ROWS} at most), the chosen structure trained on all",
            data.rows().div_ceil(SEARCH_ROWS),
            data.rows()
        )
    } else {
        why
    };
    let folds_used = (held_out == HeldOut::CrossValidation).then_some(pairs.len());
    Ok(Decided {
        init,
        opts,
        choice: Choice {
            requested: Structure::Auto,
            chosen,
            held_out: Some(held_out),
            folds: folds_used,
            unknown_bound: Some(bound),
            why,
            candidates: candidates.into_iter().map(|(_, t)| t).collect(),
        },
        folds: if held_out == HeldOut::CrossValidation {
            pairs
        } else {
            Vec::new()
        },
    })
}

/// The shapes `auto` compares, simplest first (ties keep the simpler).
fn shapes(n: usize, order: Order) -> Vec<Shape> {
    let mut v = vec![Shape::OneRule];
    for m in 2..=MATLAB_MFS {
        let rules = (m as f64).powi(n as i32);
        if rules <= MAX_GRID_RULES as f64 {
            v.push(Shape::Grid(m));
        }
    }
    // genfis2 gives linear consequents only (MATLAB's too).
    if order == Order::First {
        v.extend(RADII.iter().rev().map(|&r| Shape::Subclust(r)));
    }
    v
}

/// `data`, or every k-th of its rows when it has more than [`SEARCH_ROWS`].
fn thin(data: &Dataset) -> Dataset {
    let k = data.rows().div_ceil(SEARCH_ROWS).max(1);
    if k == 1 {
        data.clone()
    } else {
        data.select(|j| j % k == 0)
    }
}

/// `k` contiguous folds of `data`: (every other row, the fold's rows).
pub fn folds(data: &Dataset, k: usize) -> Vec<(Dataset, Dataset)> {
    let n = data.rows();
    (0..k)
        .map(|f| {
            let (a, b) = (f * n / k, (f + 1) * n / k);
            (
                data.select(|j| j < a || j >= b),
                data.select(|j| j >= a && j < b),
            )
        })
        .collect()
}

struct Search<'a> {
    pairs: &'a [(Dataset, Dataset)],
    spec: &'a CheckedTrain,
    bound: usize,
}

impl Search<'_> {
    /// Trains `shape` with ridge `ridge` on every fit part, scored by the pooled held-out
    /// RMSE at the epoch where it is least (the earliest on ties).
    fn score(&self, shape: Shape, ridge: f64) -> Tried {
        let n = self.pairs[0].0.n_inputs;
        let mut opts = self.spec.opts.clone();
        opts.ridge = ridge;
        opts.select = Select::Validation;
        let mut sse: Vec<f64> = Vec::new();
        let mut rows = 0usize;
        let mut record = None;
        for (fit, held) in self.pairs {
            let init = match build(shape, fit, self.spec) {
                Ok(f) => f,
                Err(e) => {
                    return skipped(tried(Settings::of(shape, n), None, ridge), e.to_string())
                }
            };
            let t = tried(Settings::of(shape, n), Some(&init), ridge);
            if t.unknowns > self.bound {
                let why = format!("{} unknowns, more than {}", t.unknowns, self.bound);
                return skipped(t, why);
            }
            record.get_or_insert(t);
            let r = match hybrid::train(init, fit, Some(held), &opts, &mut |_| {}) {
                Ok(r) => r,
                Err(e) => {
                    return skipped(
                        record
                            .take()
                            .unwrap_or_else(|| tried(Settings::of(shape, n), None, ridge)),
                        e.to_string(),
                    )
                }
            };
            let e: Vec<f64> = r.epochs.iter().filter_map(|e| e.validation_rmse).collect();
            if sse.is_empty() {
                sse = vec![0.0; e.len()];
            }
            sse.truncate(e.len());
            for (s, v) in sse.iter_mut().zip(&e) {
                *s += v * v * held.rows() as f64;
            }
            rows += held.rows();
        }
        let mut t = record.unwrap_or_else(|| tried(Settings::of(shape, n), None, ridge));
        let best = sse.iter().enumerate().filter(|(_, s)| s.is_finite()).fold(
            None,
            |b: Option<(usize, f64)>, (k, &s)| match b {
                Some((_, bs)) if bs <= s => b,
                _ => Some((k, s)),
            },
        );
        match best {
            Some((k, s)) => {
                t.held_out_rmse = Some((s / rows.max(1) as f64).sqrt());
                t.epochs = Some(k + 1);
                t
            }
            None => skipped(t, "no finite held-out error".into()),
        }
    }
}

fn skipped(mut t: Tried, why: String) -> Tried {
    t.skipped = Some(crate::error::clip(&why));
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::train::TrainSpec;

    fn data(rows: usize, n: usize, f: impl Fn(&[f64]) -> f64) -> Dataset {
        let mut x = Vec::new();
        let mut y = Vec::new();
        for j in 0..rows {
            let r: Vec<f64> = (0..n)
                .map(|i| (((j * 7919 + i * 104729) % 1000) as f64 / 500.0) - 1.0)
                .collect();
            y.push(f(&r));
            x.extend(r);
        }
        Dataset {
            n_inputs: n,
            names: (1..=n).map(|i| format!("x{i}")).collect(),
            target: "y".into(),
            x,
            y,
        }
    }

    #[test]
    fn the_matlab_grid_is_kept_where_sound_and_searched_past_it() {
        let spec = TrainSpec::default().check(2).unwrap();
        let d = data(800, 2, |r| (3.0 * r[0]).sin() * r[1]);
        let kept = decide(&d, None, &spec).unwrap();
        assert_eq!(kept.choice.chosen.mfs, Some(vec![5, 5]));
        assert!(!kept.choice.searched());
        assert_eq!(kept.opts, spec.opts);
        // Too few rows for 75 unknowns: a search.
        let small = data(300, 2, |r| (3.0 * r[0]).sin() * r[1]);
        let s = decide(&small, None, &spec).unwrap();
        assert!(s.choice.searched() && s.choice.folds == Some(FOLDS));
        assert!(s.choice.chosen.unknowns <= 300 * 4 / 5 / ROWS_PER_UNKNOWN);
    }

    #[test]
    fn a_linear_target_in_many_inputs_is_one_rule() {
        let spec = TrainSpec::default().check(6).unwrap();
        let d = data(200, 6, |r| {
            r.iter()
                .enumerate()
                .map(|(i, v)| (i as f64 + 1.0) * v)
                .sum()
        });
        let s = decide(&d, None, &spec).unwrap();
        assert_eq!(s.choice.chosen.structure, "one_rule", "{:?}", s.choice);
        assert_eq!(s.init.rules.len(), 1);
    }

    #[test]
    fn a_long_series_is_searched_on_a_thinned_copy_and_trained_on_all() {
        let spec = TrainSpec::default().check(3).unwrap();
        let d = data(6_000, 3, |r| r[0] * r[1] + r[2]);
        let s = decide(&d, None, &spec).unwrap();
        assert!(
            s.choice.why.contains("one row in 2 of the 6000"),
            "{}",
            s.choice.why
        );
        assert_eq!(s.folds.iter().map(|(_, h)| h.rows()).sum::<usize>(), 3_000);
    }

    #[test]
    fn folds_cover_every_row_once() {
        let d = data(23, 1, |r| r[0]);
        let f = folds(&d, 5);
        assert_eq!(f.iter().map(|(_, h)| h.rows()).sum::<usize>(), 23);
        assert!(f.iter().all(|(a, h)| a.rows() + h.rows() == 23));
    }
}
