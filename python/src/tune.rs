//! `anfis.tune`: the `anfis tune` job (`anfis_tune::tune::TuneJob`, the same files byte
//! for byte), its flights flown in this process or by any executor with `map(fn,
//! iterable)`; and `_tune_batch`, the pure function a worker runs on a batch.
//!
//! The search runs here without the GIL. Each generation's tasks are cut into batches and
//! handed, with the run's context, to the executor's `map` (the GIL taken for that call
//! only); the costs come back in order, so the executor, its worker count and the batch
//! size change nothing. A failed batch, or an interrupt seen between generations, ends
//! the run before any file is written.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use anfis_flight::quad::Plant;
use anfis_tune::models::ControllerKind;
use anfis_tune::tune::batch::{costs_of, fly_batch, Prepared};
use anfis_tune::tune::{Executor, FlightCost, Progress, Task, TuneJob};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

use crate::errors::{guarded, to_py};

/// The contexts this process has prepared, by the SHA-256 of their JSON: a worker
/// prepares each run's once, however many batches it flies.
static PREPARED: Mutex<Vec<(String, Arc<Prepared>)>> = Mutex::new(Vec::new());

/// Most prepared contexts a worker keeps (the oldest is dropped first).
const KEPT: usize = 8;

fn prepared(context: &str) -> anfis::Result<Arc<Prepared>> {
    let key = anfis::io::sha256_hex(context.as_bytes());
    if let Ok(kept) = PREPARED.lock() {
        if let Some((_, p)) = kept.iter().find(|(k, _)| *k == key) {
            return Ok(p.clone());
        }
    }
    let ctx = anfis::io::json::from_str(std::path::Path::new("<tune context>"), context)?;
    let p = Arc::new(Prepared::new(&ctx)?);
    if let Ok(mut kept) = PREPARED.lock() {
        if kept.len() >= KEPT {
            kept.remove(0);
        }
        kept.push((key, p.clone()));
    }
    Ok(p)
}

/// `_tune_batch(context, tasks, threads=1)`: the costs of a batch of tasks (JSON in, JSON
/// out) on `threads` threads, without the GIL. What every executor's workers run.
#[pyfunction]
#[pyo3(signature = (context, tasks, threads = 1))]
pub fn _tune_batch(py: Python<'_>, context: &str, tasks: &str, threads: usize) -> PyResult<String> {
    py.detach(|| {
        guarded(|| {
            let p = prepared(context).map_err(to_py)?;
            fly_batch(&p, tasks, threads).map_err(to_py)
        })
    })
}

/// An executor from Python: batches of tasks sent through its `map`.
struct PyExecutor {
    executor: Py<PyAny>,
    runner: Py<PyAny>,
    /// The context as each item carries it (the JSON, or what the executor's `put` made
    /// of it once).
    context: Py<PyAny>,
    /// Tasks per batch (`None`: split each call evenly over `workers`).
    batch: Option<usize>,
    workers: usize,
    /// Why the run stopped, when Python said so (re-raised to the caller).
    failure: Mutex<Option<PyErr>>,
}

impl PyExecutor {
    fn fail(&self, e: PyErr, message: String) -> anfis::Error {
        if let Ok(mut f) = self.failure.lock() {
            *f = Some(e);
        }
        anfis::Error::at("executor", message)
    }

    /// The tasks dealt into m batches like cards, each candidate's deal starting one
    /// batch further on — task k of candidate c goes to batch (k + c) mod m — so each
    /// batch mixes every candidate and every flight, and no batch is left holding the
    /// slow ones; with each task, where it went (batch, place), for putting the costs
    /// back in task order.
    fn batches(&self, tasks: &[Task]) -> (Vec<Vec<Task>>, Vec<(usize, usize)>) {
        let per = self
            .batch
            .unwrap_or_else(|| tasks.len().div_ceil(self.workers.max(1)))
            .max(1);
        let m = tasks.len().div_ceil(per).max(1);
        let mut out: Vec<Vec<Task>> = (0..m).map(|_| Vec::with_capacity(per)).collect();
        let mut place = Vec::with_capacity(tasks.len());
        for (k, t) in tasks.iter().enumerate() {
            let j = (k + t.candidate) % m;
            place.push((j, out[j].len()));
            out[j].push(t.clone());
        }
        (out, place)
    }
}

/// "candidate 3, flight tune-7" — a task as errors name it.
fn named(t: &Task) -> String {
    format!("candidate {}, flight {}", t.candidate, t.flight.name)
}

impl Executor for PyExecutor {
    fn run(&self, tasks: Vec<Task>) -> anfis::Result<Vec<FlightCost>> {
        Python::attach(|py| {
            if let Err(e) = py.check_signals() {
                return Err(self.fail(e, "interrupted".into()));
            }
            let (batches, place) = self.batches(&tasks);
            let which = |k: usize| {
                let b = &batches[k];
                match (b.first(), b.last()) {
                    (Some(a), Some(z)) if b.len() > 1 => {
                        format!("{} tasks, {} … {}", b.len(), named(a), named(z))
                    }
                    (Some(a), _) => named(a),
                    _ => "no task".into(),
                }
            };
            // Each item names its tasks, so a failure in a worker says which they were.
            let mut items = Vec::with_capacity(batches.len());
            for (k, b) in batches.iter().enumerate() {
                let json = serde_json::to_string(b)
                    .map_err(|e| anfis::Error::at("batch", e.to_string()))?;
                items.push((self.context.clone_ref(py), json, which(k)));
            }
            let mapped = self
                .executor
                .bind(py)
                .call_method1("map", (self.runner.bind(py), items));
            let iter = match mapped.and_then(|m| m.try_iter()) {
                Ok(i) => i,
                Err(e) => {
                    let why = format!("the executor's map failed: {e}");
                    return Err(self.fail(e, why));
                }
            };
            let m = batches.len();
            let mut back: Vec<Vec<FlightCost>> = Vec::with_capacity(m);
            for (j, r) in iter.enumerate() {
                let text: String = match r.and_then(|v| v.extract()) {
                    Ok(t) => t,
                    Err(e) => {
                        let why = format!("a batch ({}) failed: {e}", which(j.min(m - 1)));
                        return Err(self.fail(e, why));
                    }
                };
                let costs = costs_of(&text)?;
                if j >= m || costs.len() != batches[j].len() {
                    return Err(anfis::Error::at(
                        "executor",
                        format!("batch {j} came back with {} costs", costs.len()),
                    ));
                }
                back.push(costs);
            }
            place
                .iter()
                .enumerate()
                .map(|(k, &(j, i))| {
                    back.get(j).and_then(|b| b.get(i)).copied().ok_or_else(|| {
                        anfis::Error::at("executor", format!("no cost came back for task {k}"))
                    })
                })
                .collect()
        })
    }
}

/// This process's threads, with an interrupt seen between generations.
struct Local {
    prepared: Prepared,
    failure: Mutex<Option<PyErr>>,
}

impl Executor for Local {
    fn run(&self, tasks: Vec<Task>) -> anfis::Result<Vec<FlightCost>> {
        if let Err(e) = Python::attach(|py| py.check_signals()) {
            if let Ok(mut f) = self.failure.lock() {
                *f = Some(e);
            }
            return Err(anfis::Error::at("executor", "interrupted"));
        }
        self.prepared.fly(&tasks, anfis::par::threads())
    }
}

/// The core of `anfis.tune` (the Python wrapper supplies the runner and the executor's
/// `batch`, `workers` and `put`).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (config, *, controller, models, out_dir, plant, executor, runner, batch, workers, quiet))]
pub fn _tune(
    py: Python<'_>,
    config: PathBuf,
    controller: &str,
    models: PathBuf,
    out_dir: PathBuf,
    plant: Option<PathBuf>,
    executor: Option<Py<PyAny>>,
    runner: Py<PyAny>,
    batch: Option<usize>,
    workers: Option<usize>,
    quiet: bool,
) -> PyResult<Py<PyAny>> {
    let kind = ControllerKind::ALL
        .iter()
        .find(|(_, n)| *n == controller)
        .map(|(k, _)| *k)
        .ok_or_else(|| PyValueError::new_err("controller: expected \"anfis\" or \"pd\""))?;
    if batch == Some(0) {
        return Err(PyValueError::new_err("batch: must be at least 1"));
    }
    let plant = match plant {
        Some(p) => guarded(|| anfis_flight::quad::PlantParams::from_file(&p).map_err(to_py))?,
        None => Plant::default(),
    };
    let job = TuneJob {
        controller: kind,
        config: &config,
        models: &models,
        out_dir: &out_dir,
        plant,
        budget_s: None,
    };
    let loaded = guarded(|| job.load().map_err(to_py))?;
    let context = serde_json::to_string(&loaded.context)
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let remote = match executor {
        Some(ex) => {
            // An executor that stores objects (Ray's) ships the context once.
            let ctx = match ex.bind(py).getattr("put") {
                Ok(put) => put.call1((context.clone(),))?.unbind(),
                Err(_) => pyo3::types::PyString::new(py, &context).into_any().unbind(),
            };
            Some(PyExecutor {
                executor: ex,
                runner,
                context: ctx,
                batch,
                workers: workers.unwrap_or_else(anfis::par::threads),
                failure: Mutex::new(None),
            })
        }
        None => None,
    };
    let local = Local {
        prepared: guarded(|| Prepared::new(&loaded.context).map_err(to_py))?,
        failure: Mutex::new(None),
    };
    let planned = job.planned_generations(&loaded.cfg);
    let mut report = |p: &Progress| {
        if !quiet {
            Python::attach(|py| {
                let line = format!(
                    "tune: generation {}/{}, best cost {:.4}, σ {:.3}\n",
                    p.generation,
                    p.generations.max(planned),
                    p.best,
                    p.sigma
                );
                let _ = py
                    .import("sys")
                    .and_then(|s| s.getattr("stderr"))
                    .and_then(|e| e.call_method1("write", (line,)));
            });
        }
    };
    let exec: &dyn Executor = match &remote {
        Some(r) => r,
        None => &local,
    };
    let result = py.detach(|| guarded(|| Ok(job.run(&loaded, Some(exec), &mut report))));
    let failure = remote
        .as_ref()
        .map_or(&local.failure, |r| &r.failure)
        .lock()
        .ok()
        .and_then(|mut f| f.take());
    match result? {
        Ok(outcome) => {
            let text = serde_json::to_string(&outcome.summary())
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
            Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
        }
        Err(e) => match failure {
            Some(cause) if cause.is_instance_of::<PyKeyboardInterrupt>(py) => Err(cause),
            Some(cause) => {
                let err = PyRuntimeError::new_err(format!("tune: {e}; nothing was written"));
                err.set_cause(py, Some(cause));
                Err(err)
            }
            None => Err(to_py(e)),
        },
    }
}
