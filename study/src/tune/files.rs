//! What a tuning run writes: the tuned models (with their provenance: the trained models'
//! own, plus the integral action and the tuning record) or the PID's gains file, each
//! with `tune-<controller>.json`, the run and the configuration it ran.

use anfis::control::Integral;
use anfis::fis::Fis;
use anfis::format::model::{AxisGains, Model};
use serde::Serialize;

use super::anfis::TunedAnfis;
use super::config::{CheckedTune, TuneConfig};
use super::pd::TunedPd;
use super::search::{record, Stop, TuneRun};
use std::path::{Path, PathBuf};

use crate::models::{ControllerModels, TUNED_PD, TUNE_ANFIS_RUN, TUNE_PD_RUN};

/// `tune-<controller>.json`: the run and the configuration it ran.
#[derive(Debug, Clone, Serialize)]
pub struct RunFile<'a> {
    /// `anfis` or `pd`.
    pub controller: &'a str,
    /// Why it stopped.
    pub stop: Stop,
    /// Generations run.
    pub generations: usize,
    /// Flights simulated.
    pub flights_flown: usize,
    /// Mean cost of the start point.
    pub start_cost: f64,
    /// Mean cost of the result.
    pub best_cost: f64,
    /// Best cost after each generation.
    pub best_cost_per_generation: &'a [f64],
    /// The configuration.
    pub config: &'a TuneConfig,
}

fn run_file(controller: &str, run: &TuneRun, cfg: &CheckedTune) -> String {
    let f = RunFile {
        controller,
        stop: run.stop,
        generations: run.curve.len(),
        flights_flown: run.flights_flown,
        start_cost: run.start_cost,
        best_cost: run.best_cost,
        best_cost_per_generation: &run.curve,
        config: &cfg.raw,
    };
    let mut s = serde_json::to_string_pretty(&f).expect("a run serializes");
    s.push('\n');
    s
}

/// The tuned models with their provenance: the trained models' own, plus the integral
/// action and the tuning record.
pub fn tuned_models(models: &ControllerModels, t: &TunedAnfis, cfg: &CheckedTune) -> [Model; 2] {
    let mut tuned = vec!["input_gains", "output_gains", "axis_gains"];
    if cfg.raw.anfis_search.generations > 0 {
        tuned.push("consequents");
    }
    if t.z_integral.is_some() {
        tuned.push("z_integral");
    }
    let rec = record(cfg, &t.run, &tuned);
    let with = |m: &Model, fis: &Fis, integral: Option<Integral>, axes: Option<AxisGains>| {
        let provenance = m.provenance.clone().map(|mut p| {
            p.integral = integral;
            p.axis_gains = axes;
            p.tuning = Some(rec.clone());
            p
        });
        Model {
            fis: fis.clone(),
            provenance,
            warnings: Vec::new(),
        }
    };
    [
        with(&models.altitude, &t.altitude, t.z_integral, None),
        with(&models.attitude, &t.attitude, None, Some(t.axis_gains)),
    ]
}

/// Writes the tuned models as `names` (altitude, attitude) and [`TUNE_ANFIS_RUN`] into
/// `dir`, as a set; returns the paths written.
pub fn write_anfis(
    dir: &Path,
    names: [&str; 2],
    models: &ControllerModels,
    t: &TunedAnfis,
    cfg: &CheckedTune,
) -> anfis::Result<Vec<PathBuf>> {
    let [alt, att] = tuned_models(models, t, cfg);
    let texts = [
        anfis::format::model::to_json(&alt.fis, alt.provenance.as_ref()),
        anfis::format::model::to_json(&att.fis, att.provenance.as_ref()),
        run_file("anfis", &t.run, cfg),
    ];
    write_set(dir, &[names[0], names[1], TUNE_ANFIS_RUN], &texts)
}

/// Writes [`TUNED_PD`] (a `--gains` file) and [`TUNE_PD_RUN`] into `dir`, as a set;
/// returns the paths written.
pub fn write_pd(dir: &Path, t: &TunedPd, cfg: &CheckedTune) -> anfis::Result<Vec<PathBuf>> {
    let mut gains = serde_json::to_string_pretty(&t.gains).expect("gains serialize");
    gains.push('\n');
    write_set(
        dir,
        &[TUNED_PD, TUNE_PD_RUN],
        &[gains, run_file("pd", &t.run, cfg)],
    )
}

fn write_set(dir: &Path, names: &[&str], texts: &[String]) -> anfis::Result<Vec<PathBuf>> {
    anfis::io::output_dir(dir)?;
    let set: Vec<(PathBuf, &[u8])> = names
        .iter()
        .zip(texts)
        .map(|(n, t)| (dir.join(n), t.as_bytes()))
        .collect();
    anfis::io::atomic::write_set(&set)?;
    Ok(set.into_iter().map(|(p, _)| p).collect())
}

/// What `anfis tune --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuneSummary {
    /// The files written.
    pub files: Vec<PathBuf>,
    /// Generations run.
    pub generations: usize,
    /// Why it stopped.
    pub stop: Stop,
    /// Mean cost of the start point on the tuning set.
    pub start_cost: f64,
    /// Mean cost of the result.
    pub best_cost: f64,
    /// Flights simulated.
    pub flights_flown: usize,
}

impl TuneSummary {
    /// The summary of `run`, which wrote `files`.
    pub fn new(run: &TuneRun, files: Vec<PathBuf>) -> TuneSummary {
        TuneSummary {
            files,
            generations: run.curve.len(),
            stop: run.stop,
            start_cost: run.start_cost,
            best_cost: run.best_cost,
            flights_flown: run.flights_flown,
        }
    }
}
