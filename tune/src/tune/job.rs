//! One tuning run from files to files — the configuration and the models read once, the
//! tuner run, the tuned files written as a set (temporary files, then renames: an error
//! or an interrupt before the end leaves nothing) — what `anfis tune` and the Python
//! package's `anfis.tune` both execute, whoever flies the flights.

use std::path::{Path, PathBuf};

use anfis_flight::quad::Plant;

use super::batch::{pd_filtering, Context, Executor, ModelFile};
use super::config::{CheckedTune, TuneConfig};
use super::files::{write_anfis, write_pd, TuneSummary};
use super::rounds::TuneRun;
use super::search::Progress;
use super::{tune_anfis, tune_pd};
use crate::models::{ControllerKind, ControllerModels, SHIPPED};

/// What to tune and where to write it.
#[derive(Debug, Clone)]
pub struct TuneJob<'a> {
    /// The controller tuned.
    pub controller: ControllerKind,
    /// The tuning configuration (`TUNE.json`).
    pub config: &'a Path,
    /// The models directory (the ANFIS models tuned; for the PID, the derivative filter of
    /// their data when they are there).
    pub models: &'a Path,
    /// Where the tuned files go.
    pub out_dir: &'a Path,
    /// The nominal airframe.
    pub plant: Plant,
    /// A wall-clock budget [s], if any.
    pub budget_s: Option<f64>,
}

/// A job's inputs, read and checked once.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The checked configuration.
    pub cfg: CheckedTune,
    /// The models, when they loaded (required for ANFIS).
    pub models: Option<ControllerModels>,
    /// What a worker elsewhere needs to fly this run's tasks.
    pub context: Context,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct TuneOutcome {
    /// The run.
    pub run: TuneRun,
    /// The files written.
    pub files: Vec<PathBuf>,
    /// Flights of the first round's tuning set.
    pub start_flights: usize,
}

impl TuneOutcome {
    /// What `anfis tune --json` prints.
    pub fn summary(&self) -> TuneSummary {
        TuneSummary::new(&self.run, self.files.clone())
    }
}

impl TuneJob<'_> {
    /// Reads the configuration and the models, each file once, keeping their bytes for
    /// the workers.
    pub fn load(&self) -> anfis::Result<Loaded> {
        if self.budget_s.is_some_and(|b| !(b.is_finite() && b > 0.0)) {
            return Err(anfis::Error::at(
                "budget_s",
                "must be a number of seconds > 0",
            ));
        }
        let text = anfis::io::read_text(self.config)?;
        let cfg = TuneConfig::parse(self.config, &text, &self.plant)?;
        let paths = SHIPPED.map(|n| self.models.join(n));
        let read = || -> anfis::Result<(ControllerModels, [ModelFile; 2])> {
            let [a, b] = [
                anfis::io::read_text(&paths[0])?,
                anfis::io::read_text(&paths[1])?,
            ];
            let m = ControllerModels::parse(paths.clone(), [&a, &b])?;
            let file = |p: &Path, text| ModelFile {
                path: p.display().to_string(),
                text,
            };
            Ok((m, [file(&paths[0], a), file(&paths[1], b)]))
        };
        let (models, files) = match (self.controller, read()) {
            (_, Ok((m, f))) => (Some(m), Some(f)),
            // The PID needs no models: without them it computes ė as the thesis's PD.
            (ControllerKind::Pd, Err(_)) => (None, None),
            (ControllerKind::Anfis, Err(e)) => return Err(e),
        };
        let name = match self.controller {
            ControllerKind::Anfis => "anfis",
            ControllerKind::Pd => "pd",
        };
        let context = Context {
            controller: name.into(),
            plant: self.plant.params().clone(),
            config: ModelFile {
                path: self.config.display().to_string(),
                text,
            },
            models: files,
        };
        Ok(Loaded {
            cfg,
            models,
            context,
        })
    }

    /// Generations the run plans before any extra round.
    pub fn planned_generations(&self, cfg: &CheckedTune) -> usize {
        match self.controller {
            ControllerKind::Anfis => {
                cfg.raw.anfis_scale_search.generations + cfg.raw.anfis_search.generations
            }
            ControllerKind::Pd => 2 * cfg.raw.pd_search.generations,
        }
    }

    /// Runs the tuner on `loaded`, its flights flown by `executor` (this process's
    /// threads when `None`), and writes the tuned files as a set.
    pub fn run(
        &self,
        loaded: &Loaded,
        executor: Option<&dyn Executor>,
        progress: &mut dyn FnMut(&Progress),
    ) -> anfis::Result<TuneOutcome> {
        let (cfg, plant) = (&loaded.cfg, &self.plant);
        let (run, files) = match (self.controller, &loaded.models) {
            (ControllerKind::Anfis, Some(m)) => {
                let t = tune_anfis(cfg, plant, m, self.budget_s, executor, progress)?;
                let files = write_anfis(self.out_dir, SHIPPED, m, &t, cfg)?;
                (t.run, files)
            }
            (ControllerKind::Anfis, None) => {
                return Err(anfis::Error::at("models", "the ANFIS models are needed"))
            }
            (ControllerKind::Pd, m) => {
                let filtering = pd_filtering(m.as_ref());
                let t = tune_pd(cfg, plant, &filtering, self.budget_s, executor, progress)?;
                let files = write_pd(self.out_dir, &t, cfg)?;
                (t.run, files)
            }
        };
        Ok(TuneOutcome {
            run,
            files,
            start_flights: cfg.set.len(),
        })
    }
}
