//! One training run from files: read the data, build or read the initial system, train,
//! and write the model with its provenance atomically. What `anfis train` and the
//! pipeline both execute.

use std::path::Path;

use crate::dataset::Manifest;
use crate::error::{Error, Result};
use crate::fis::Fis;
use crate::format::model::{to_json, DataRef, Provenance};
use crate::train::structure::{decide, Choice};
use crate::train::{
    linear, train, CheckedTrain, Dataset, EpochRecord, HeldOut, LinearCheck, TrainOptions,
    TrainResult,
};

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
    /// The structure trained and why (`None` when training started from a given system).
    pub structure: Option<Choice>,
    /// The trained system beside a linear fit.
    pub linear: LinearCheck,
    /// What was written into the model file.
    pub provenance: Provenance,
}

/// What training starts from: the initial system, the options it is trained with (a
/// structure search sets the ridge and the epochs) and the record of the choice.
#[derive(Debug, Clone)]
pub struct Start {
    /// The initial system.
    pub init: Fis,
    /// The options.
    pub opts: TrainOptions,
    /// The structure's record (`None` for a given system).
    pub choice: Option<Choice>,
    /// The (fit, held-out) pairs a cross-validated search compared on.
    pub folds: Vec<(Dataset, Dataset)>,
}

/// Trained data in memory: what [`fit`] returns.
#[derive(Debug, Clone)]
pub struct Fitted {
    /// The outcome.
    pub result: TrainResult,
    /// The system training started from.
    pub initial: Fis,
    /// The options it was trained with.
    pub opts: TrainOptions,
    /// The structure's record.
    pub choice: Option<Choice>,
    /// The trained system beside a linear fit.
    pub linear: LinearCheck,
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
    /// The structure trained and why (absent when training started from a given system).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub structure: Option<&'a Choice>,
    /// The trained system's held-out RMSE beside a linear fit's.
    pub linear: &'a LinearCheck,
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
            structure: self.structure.as_ref(),
            linear: &self.linear,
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

/// What training on `data` starts from: `init` when given, else the structure `spec`
/// asks for (chosen from the data under `auto`, see [`crate::train::structure`]).
pub fn start(
    data: &Dataset,
    validation: Option<&Dataset>,
    init: Option<Fis>,
    spec: &CheckedTrain,
) -> Result<Start> {
    Ok(match init {
        Some(init) => Start {
            init,
            opts: spec.opts.clone(),
            choice: None,
            folds: Vec::new(),
        },
        None => {
            let d = decide(data, validation, spec)?;
            Start {
                init: d.init,
                opts: d.opts,
                choice: Some(d.choice),
                folds: d.folds,
            }
        }
    })
}

/// Trains from `start` on `data` and measures the result against a linear fit.
pub fn fit_from(
    start: Start,
    data: &Dataset,
    validation: Option<&Dataset>,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<Fitted> {
    let result = train(start.init.clone(), data, validation, &start.opts, progress)?;
    let linear = linear_check(data, validation, &result, &start)?;
    Ok(Fitted {
        result,
        initial: start.init,
        opts: start.opts,
        choice: start.choice,
        linear,
    })
}

/// Trains on data in memory ([`start`] then [`fit_from`]): what [`run`] and the Python
/// package's `train` both execute.
pub fn fit(
    data: &Dataset,
    validation: Option<&Dataset>,
    init: Option<Fis>,
    spec: &CheckedTrain,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<Fitted> {
    fit_from(
        start(data, validation, init, spec)?,
        data,
        validation,
        progress,
    )
}

/// The trained system beside a linear fit on the same rows: on the validation data when
/// given; else in the search's folds (the chosen structure's pooled held-out error);
/// else on the training data.
fn linear_check(
    data: &Dataset,
    validation: Option<&Dataset>,
    result: &TrainResult,
    start: &Start,
) -> Result<LinearCheck> {
    let searched = start.choice.as_ref().and_then(|c| c.chosen.held_out_rmse);
    Ok(match (validation, result.best_validation_rmse, searched) {
        (Some(v), Some(rmse), _) => LinearCheck {
            on: HeldOut::Validation,
            folds: None,
            rmse,
            linear_rmse: (linear::sse(&linear::fit(data)?, v) / v.rows() as f64).sqrt(),
        },
        (None, _, Some(rmse)) if !start.folds.is_empty() => LinearCheck {
            on: HeldOut::CrossValidation,
            folds: Some(start.folds.len()),
            rmse,
            linear_rmse: linear::held_out_rmse(&start.folds)?,
        },
        _ => LinearCheck {
            on: HeldOut::Training,
            folds: None,
            rmse: result.best_train_rmse,
            linear_rmse: (linear::sse(&linear::fit(data)?, data) / data.rows() as f64).sqrt(),
        },
    })
}

/// The provenance of a training run on `data` (and `validation`), started from the
/// model file `init_model` when there was one; no controller, no loops (those come from
/// a sweep's manifest, which only [`run`] reads). A structure search's record, and the
/// linear comparison when the model lost it on held-out rows, are kept with it.
pub fn provenance(
    data: DataRef,
    validation: Option<DataRef>,
    init_model: Option<String>,
    fitted: &Fitted,
) -> Provenance {
    let init = &fitted.initial;
    let result = &fitted.result;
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
        options: fitted.opts.clone(),
        epochs: result.epochs.clone(),
        best_epoch: result.best_epoch,
        best_train_rmse: result.best_train_rmse,
        best_validation_rmse: result.best_validation_rmse,
        selected_by: result.selected_by,
        structure: fitted.choice.clone().filter(Choice::searched),
        // Held-out evidence only: a comparison on the training rows is shown, not kept.
        linear: (fitted.linear.worse() && fitted.linear.on != HeldOut::Training)
            .then_some(fitted.linear),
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
            (Some(init), data, validation)
        }
        None => (None, data, validation),
    };
    let start = start(&data, validation.as_ref(), init, spec).map_err(|e| e.in_file(job.data))?;
    let controller = manifest.as_ref().and_then(|m| m.controller);
    let loops = manifest.map_or_else(Vec::new, |m| m.loops_of(&file_name(job.data)));
    let mut fitted = fit_from(start, &data, validation.as_ref(), progress).map_err(|e| match e {
        // A numerical failure here comes from the data: say which file, and what to look at.
        Error::Numeric(m) => Error::file(
            job.data,
            None,
            format!("training failed: {m} (look for constant or duplicated columns, or values of extreme magnitude)"),
        ),
        other => other,
    })?;
    fitted.result.fis.name = job.name.clone();
    let mut provenance = provenance(
        data_ref(job.data, data.rows())?,
        match (job.validation, &validation) {
            (Some(p), Some(v)) => Some(data_ref(p, v.rows())?),
            _ => None,
        },
        job.init_model.map(file_name),
        &fitted,
    );
    provenance.controller = controller;
    provenance.loops = loops;
    crate::io::write_atomic(
        job.out,
        to_json(&fitted.result.fis, Some(&provenance)).as_bytes(),
    )?;
    Ok(Trained {
        result: fitted.result,
        initial: fitted.initial,
        structure: fitted.choice,
        linear: fitted.linear,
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
