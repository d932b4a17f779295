//! One training run from files: read the data, build or read the initial system, train,
//! and write the model with its provenance atomically. What `anfis train` and the
//! pipeline both execute.

use std::path::Path;

use crate::dataset::Manifest;
use crate::error::{Error, Result};
use crate::fis::Fis;
use crate::format::model::{to_json, DataRef, Provenance};
use crate::train::{genfis1, train, CheckedTrain, Dataset, EpochRecord, TrainOptions, TrainResult};

/// What to train and where to write it.
#[derive(Debug, Clone)]
pub struct TrainJob<'a> {
    /// Training data CSV.
    pub data: &'a Path,
    /// Validation data CSV.
    pub validation: Option<&'a Path>,
    /// Start from this system instead of a grid partition.
    pub init_model: Option<&'a Path>,
    /// Structure and options.
    pub spec: CheckedTrain,
    /// The model's name.
    pub name: String,
    /// Where to write the model JSON.
    pub out: &'a Path,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct Trained {
    /// The training outcome (the saved system is `result.fis`).
    pub result: TrainResult,
    /// The system training started from.
    pub initial: Fis,
    /// What was written into the model file.
    pub provenance: Provenance,
}

/// What `anfis train --json` prints.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrainSummary<'a> {
    /// Per-epoch figures.
    pub epochs: &'a [EpochRecord],
    /// Epoch (1-based) of the saved system.
    pub best_epoch: usize,
    /// Its training RMSE.
    pub best_train_rmse: f64,
    /// Its validation RMSE, when validation data was given.
    pub best_validation_rmse: Option<f64>,
    /// Where the model was written.
    pub model: &'a Path,
}

impl Trained {
    /// The summary of this run, whose model was written to `out`.
    pub fn summary<'a>(&'a self, out: &'a Path) -> TrainSummary<'a> {
        let r = &self.result;
        TrainSummary {
            epochs: &r.epochs,
            best_epoch: r.best_epoch,
            best_train_rmse: r.best_train_rmse,
            best_validation_rmse: r.best_validation_rmse,
            model: out,
        }
    }
}

/// A path's file name: provenance records names and hashes, not machine-specific paths.
fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn data_ref(path: &Path, rows: usize) -> Result<DataRef> {
    let bytes = crate::io::read_bytes(path)?;
    Ok(DataRef {
        file: file_name(path),
        rows,
        sha256: crate::io::sha256_hex(&bytes),
    })
}

/// Trains on data in memory, from `init` or, without one, from genfis1's grid of `spec`;
/// returns the outcome and the system training started from. What [`run`] and the Python
/// package's `train` both execute.
pub fn fit(
    data: &Dataset,
    validation: Option<&Dataset>,
    init: Option<Fis>,
    spec: &CheckedTrain,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<(TrainResult, Fis)> {
    let init = match init {
        Some(f) => f,
        None => genfis1(data, &spec.mfs, &spec.kinds, spec.order)?,
    };
    let result = train(init.clone(), data, validation, &spec.opts, progress)?;
    Ok((result, init))
}

/// The provenance of a training run on `data` (and `validation`) from `init`, started
/// from the model file `init_model` when there was one; no controller, no loops (those
/// come from a sweep's manifest, which only [`run`] reads).
pub fn provenance(
    data: DataRef,
    validation: Option<DataRef>,
    init_model: Option<String>,
    init: &Fis,
    opts: &TrainOptions,
    result: &TrainResult,
) -> Provenance {
    Provenance {
        tool: "anfis".into(),
        version: crate::VERSION.into(),
        data,
        validation,
        init_model,
        controller: None,
        loops: Vec::new(),
        // What training started from: the grid asked for, or the given system's own MFs.
        mfs: init.inputs.iter().map(|i| i.mfs.len()).collect(),
        mf_types: init
            .inputs
            .iter()
            .map(|i| {
                i.mfs
                    .first()
                    .map_or("none", |m| m.mf.kind.name())
                    .to_string()
            })
            .collect(),
        options: opts.clone(),
        epochs: result.epochs.clone(),
        best_epoch: result.best_epoch,
        best_train_rmse: result.best_train_rmse,
        best_validation_rmse: result.best_validation_rmse,
        selected_by: result.selected_by,
        integral: None,
        axis_gains: None,
        tuning: None,
    }
}

/// Runs `job`; `progress` sees every epoch.
pub fn run(job: &TrainJob, progress: &mut dyn FnMut(&EpochRecord)) -> Result<Trained> {
    // Checked when given, by the rule every reader applies, so no model is written that
    // `eval` or `export` would then refuse.
    crate::label::check_label("name", &job.name)?;
    if job.out.is_dir() {
        return Err(Error::file(
            job.out,
            None,
            "is a directory, expected a model file path",
        ));
    }
    let (data, manifest) = read_checked(job.data)?;
    let validation = job
        .validation
        .map(|v| read_checked(v).map(|(d, _)| d))
        .transpose()?;
    if let (Some(v), Some(p)) = (&validation, job.validation) {
        if v.n_inputs != data.n_inputs {
            return Err(Error::file(
                p,
                Some(1),
                format!(
                    "has {} input columns, the training data {}",
                    v.n_inputs, data.n_inputs
                ),
            ));
        }
    }
    let spec = &job.spec;
    if spec.mfs.len() != data.n_inputs && job.init_model.is_none() {
        return Err(Error::at(
            "mfs",
            format!(
                "gives {} counts for the {} inputs of {}",
                spec.mfs.len(),
                data.n_inputs,
                job.data.display()
            ),
        ));
    }
    let (init, data, validation) = match job.init_model {
        Some(p) => {
            let init = crate::format::read_fis(p)?;
            crate::train::check_trainable(&init)?;
            let names: Vec<&str> = init.inputs.iter().map(|i| i.name.as_str()).collect();
            let system = p.display().to_string();
            let data = data.bound_to(job.data, &names, &system)?;
            let validation = match (validation, job.validation) {
                (Some(v), Some(vp)) => Some(v.bound_to(vp, &names, &system)?),
                (v, _) => v,
            };
            (init, data, validation)
        }
        None => {
            let init = genfis1(&data, &spec.mfs, &spec.kinds, spec.order)
                .map_err(|e| e.in_file(job.data))?;
            (init, data, validation)
        }
    };
    let controller = manifest.as_ref().and_then(|m| m.controller);
    let loops = manifest.map_or_else(Vec::new, |m| m.loops_of(&file_name(job.data)));
    let (mut result, init) = fit(&data, validation.as_ref(), Some(init), spec, progress).map_err(|e| match e {
        // A numerical failure here comes from the data: say which file, and what to look at.
        Error::Numeric(m) => Error::file(
            job.data,
            None,
            format!("training failed: {m} (look for constant or duplicated columns, or values of extreme magnitude)"),
        ),
        other => other,
    })?;
    result.fis.name = job.name.clone();
    let mut provenance = provenance(
        data_ref(job.data, data.rows())?,
        match (job.validation, &validation) {
            (Some(p), Some(v)) => Some(data_ref(p, v.rows())?),
            _ => None,
        },
        job.init_model.map(file_name),
        &init,
        &spec.opts,
        &result,
    );
    provenance.controller = controller;
    provenance.loops = loops;
    crate::io::write_atomic(job.out, to_json(&result.fis, Some(&provenance)).as_bytes())?;
    Ok(Trained {
        result,
        initial: init,
        provenance,
    })
}

/// A dataset file, read once, and the manifest beside it when there is one, checked to
/// describe the file's bytes (an edited or truncated CSV of a collection is refused,
/// whatever its kind).
fn read_checked(path: &Path) -> Result<(Dataset, Option<Manifest>)> {
    let text = crate::io::read_text(path)?;
    let data = Dataset::from_table(path, crate::io::csvfmt::parse_table(path, &text)?)?;
    let manifest = Manifest::beside(path)?;
    if let Some(m) = &manifest {
        m.check_file(path, &file_name(path), text.as_bytes())?;
    }
    Ok((data, manifest))
}
