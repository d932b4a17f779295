//! The batch interface: one generation's work as self-contained tasks that any executor
//! may fly, and the pure function that flies a batch of them.
//!
//! The search — CMA-ES sampling and ranking, the rounds, the worst-flight additions —
//! stays on the driver. Each generation (and each validation draw) becomes one [`Task`]
//! per (candidate, flight): the candidate's point in the optimizer's coordinates and the
//! flight itself (start, setpoint, perturbed airframe, noise seed). An [`Executor`]
//! returns their costs in task order; the driver reduces them in that order, so neither
//! the thread count nor the worker count nor the batch boundaries change a bit of the
//! result. A worker in another process rebuilds what the tasks fly against — airframe,
//! tuning configuration, controller models, search space — from a [`Context`] shipped
//! once, and flies batches with [`fly_batch`].

use serde::{Deserialize, Serialize};

use anfis_flight::control::Filtering;
use anfis_flight::quad::{Plant, PlantParams};

use super::anfis::AnfisSpace;
use super::config::{CheckedTune, TuneConfig};
use super::cost::FlightCost;
use super::pd::PdSpace;
use super::search::Arena;
pub use super::task::{Executor, Task};
use crate::models::{ControllerKind, ControllerModels};

/// A controller model as its file holds it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Where it was read (for messages).
    pub path: String,
    /// Its text.
    pub text: String,
}

/// Everything a worker needs to fly any task of one tuning run: shipped once per worker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Context {
    /// `anfis` or `pd`.
    pub controller: String,
    /// The nominal airframe.
    pub plant: PlantParams,
    /// The tuning file's path (for messages) and text.
    pub config: ModelFile,
    /// The controller models (altitude, attitude), when the run has them.
    pub models: Option<[ModelFile; 2]>,
}

/// A [`Context`] made ready: checked and parsed once, then used for every batch.
#[derive(Debug, Clone)]
pub struct Prepared {
    kind: ControllerKind,
    plant: Plant,
    cfg: CheckedTune,
    models: Option<ControllerModels>,
}

impl Prepared {
    /// Checks and parses `ctx` (what the driver checked, parsed again from the same bytes).
    pub fn new(ctx: &Context) -> anfis::Result<Prepared> {
        let kind = ControllerKind::ALL
            .iter()
            .find(|(_, n)| *n == ctx.controller)
            .map(|(k, _)| *k)
            .ok_or_else(|| anfis::Error::at("controller", "must be anfis or pd"))?;
        let plant = ctx.plant.clone().check()?;
        let cfg = TuneConfig::parse(
            std::path::Path::new(&ctx.config.path),
            &ctx.config.text,
            &plant,
        )?;
        let models = match &ctx.models {
            Some([a, b]) => Some(ControllerModels::parse(
                [a.path.clone().into(), b.path.clone().into()],
                [&a.text, &b.text],
            )?),
            None => None,
        };
        if kind == ControllerKind::Anfis && models.is_none() {
            return Err(anfis::Error::at(
                "models",
                "an anfis tuning run needs its models",
            ));
        }
        Ok(Prepared {
            kind,
            plant,
            cfg,
            models,
        })
    }

    /// The costs of `tasks` on `threads` threads: [`Arena::fly_tasks`] with the run's own
    /// airframe, settings, cost and search space.
    pub fn fly(&self, tasks: &[Task], threads: usize) -> anfis::Result<Vec<FlightCost>> {
        let cost = &self.cfg.raw.cost;
        match (self.kind, &self.models) {
            (ControllerKind::Anfis, Some(m)) => {
                let space = AnfisSpace::new(&self.cfg, &self.plant, m)?;
                let sim = self.cfg.sim(m.filter.sample_time);
                arena(&self.plant, &sim, cost, &space).fly_tasks(tasks, threads)
            }
            (_, m) => {
                let filtering = pd_filtering(m.as_ref());
                let space = PdSpace::new(&self.cfg, &self.plant, &filtering)?;
                let sim = self.cfg.sim(filtering.sample_time);
                arena(&self.plant, &sim, cost, &space).fly_tasks(tasks, threads)
            }
        }
    }
}

fn arena<'a>(
    plant: &'a Plant,
    sim: &'a anfis_flight::quad::SimConfig,
    cost: &'a super::config::CostSpec,
    space: &'a dyn super::search::Space,
) -> Arena<'a> {
    Arena {
        plant,
        sim,
        cost,
        space,
        executor: None,
    }
}

/// The PID's derivative filter: the models' when the run has them (it computes ė as
/// their data did), else the thesis's Simulink PD's.
pub fn pd_filtering(models: Option<&ControllerModels>) -> Filtering {
    models.map_or(Filtering::THESIS, |m| Filtering::from(&m.filter))
}

/// Flies a batch: the JSON of a [`Context`] and of a list of [`Task`]s in, the JSON of
/// their [`FlightCost`]s out, on `threads` threads. Pure: the same bytes in give the same
/// bytes out, in any process. An error names the task (candidate and flight) that failed.
pub fn fly_batch(prepared: &Prepared, tasks_json: &str, threads: usize) -> anfis::Result<String> {
    let tasks: Vec<Task> = anfis::io::json::from_str(std::path::Path::new("<batch>"), tasks_json)?;
    let costs = prepared.fly(&tasks, threads.max(1))?;
    serde_json::to_string(&costs).map_err(|e| anfis::Error::at("batch", e.to_string()))
}

/// Decodes what [`fly_batch`] returned.
pub fn costs_of(json: &str) -> anfis::Result<Vec<FlightCost>> {
    anfis::io::json::from_str(std::path::Path::new("<batch result>"), json)
}
