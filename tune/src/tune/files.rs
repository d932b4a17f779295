//! What a tuning run writes: the tuned models (with their provenance: the trained models'
//! own, plus the integral action and the tuning record) or the PID's gains file, each
//! with `tune-<controller>.json`, the run and the configuration it ran.

use anfis::fis::Fis;
use anfis::format::model::{AxisGains, Model};
use anfis_flight::control::Integral;
use serde::{Deserialize, Serialize};

use super::anfis::TunedAnfis;
use super::config::{CheckedTune, TuneConfig};
use super::pd::TunedPd;
use super::rounds::{RoundRecord, TuneRun};
use super::search::Stop;
use anfis::format::model::TuningRecord;
use std::path::{Path, PathBuf};

use crate::models::{ControllerModels, TUNED_PD, TUNE_ANFIS_RUN, TUNE_PD_RUN};

/// `tune-<controller>.json`: the run and the configuration it ran (read back by
/// [`super::replay`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunFile {
    /// `anfis` or `pd`.
    pub controller: String,
    /// Why it stopped.
    pub stop: Stop,
    /// Generations run.
    pub generations: usize,
    /// Flights simulated, validation included.
    pub flights_flown: usize,
    /// Set cost of the start point on the first round's tuning set.
    pub start_cost: f64,
    /// Set cost of the result on the last round's tuning set.
    pub best_cost: f64,
    /// Best cost after each generation, round after round.
    pub best_cost_per_generation: Vec<f64>,
    /// The rounds: stage, flights that joined, set sizes, costs, validation.
    pub rounds: Vec<RoundRecord>,
    /// The configuration.
    pub config: TuneConfig,
}

impl RunFile {
    /// The record of `run` under `cfg`.
    pub fn new(controller: &str, run: &TuneRun, cfg: &CheckedTune) -> RunFile {
        RunFile {
            controller: controller.into(),
            stop: run.stop,
            generations: run.curve.len(),
            flights_flown: run.flights_flown,
            start_cost: run.start_cost,
            best_cost: run.best_cost,
            best_cost_per_generation: run.curve.clone(),
            rounds: run.rounds.clone(),
            config: cfg.raw.clone(),
        }
    }

    /// Reads a `tune-*.json`; errors name the file and the field.
    pub fn load(path: &Path) -> anfis::Result<RunFile> {
        anfis::io::json::read(path)
    }
}

fn run_file(controller: &str, run: &TuneRun, cfg: &CheckedTune) -> String {
    let mut s = serde_json::to_string_pretty(&RunFile::new(controller, run, cfg))
        .expect("a run serializes");
    s.push('\n');
    s
}

/// The tuned models with their provenance: the trained models' own, plus the integral
/// action and the tuning record.
pub fn tuned_models(models: &ControllerModels, t: &TunedAnfis, cfg: &CheckedTune) -> [Model; 2] {
    let mut tuned = vec![
        "monotone_surfaces",
        "input_gains",
        "output_gains",
        "axis_gains",
    ];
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

/// The tuning record a model's provenance keeps: flights are the last round's set.
pub fn record(cfg: &CheckedTune, run: &TuneRun, tuned: &[&str]) -> TuningRecord {
    TuningRecord {
        tuned: tuned.iter().map(|s| s.to_string()).collect(),
        seed: cfg.raw.seed,
        flights: run.set.len(),
        generations: run.curve.len(),
        start_cost: run.start_cost,
        best_cost: run.best_cost,
        best_cost_per_generation: run.curve.clone(),
    }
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
    /// Set cost of the start point on the first round's tuning set.
    pub start_cost: f64,
    /// Set cost of the result on the last round's tuning set.
    pub best_cost: f64,
    /// Flights simulated, validation included.
    pub flights_flown: usize,
    /// Rounds run.
    pub rounds: usize,
    /// Flights in the last round's tuning set.
    pub training_flights: usize,
    /// Flights the last validation draw lost.
    pub validation_lost: usize,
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
            rounds: run.rounds.len(),
            training_flights: run.set.len(),
            validation_lost: run.rounds.last().map_or(0, |r| r.validation_lost),
        }
    }
}
