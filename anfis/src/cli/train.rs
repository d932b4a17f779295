//! `anfis train`.

use std::path::Path;

use anfis::fis::MfKind;
use anfis::io::model::to_json;
use anfis::train::{
    genfis1, train, Dataset, EpochRecord, Method, Order, Select, TrainOptions, TrainResult,
};
use anfis::Error;
use sha2::{Digest, Sha256};

use super::args::{MethodArg, OrderArg, SelectArg, TrainArgs};
use super::progress;

/// Checked `anfis train` settings.
struct TrainConfig {
    mfs: Vec<usize>,
    kinds: Vec<MfKind>,
    order: Order,
    opts: TrainOptions,
    name: String,
}

fn per_input<T: Clone>(flag: &str, items: Vec<T>, n: usize) -> anfis::Result<Vec<T>> {
    match items.len() {
        1 => Ok(vec![items[0].clone(); n]),
        k if k == n => Ok(items),
        k => Err(Error::flag(
            flag,
            format!("gives {k} values for {n} inputs (give one, or one per input)"),
        )),
    }
}

/// The default model name: the output file's stem, made a C identifier.
pub fn default_name(out: &Path) -> String {
    c_identifier(
        &out.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
    )
}

/// `text` made a C identifier (other characters become `_`; a leading digit, a leading `_`
/// or an empty result gets the prefix `anfis_`).
pub fn c_identifier(text: &str) -> String {
    let mut s: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit() || c == '_') {
        s.insert_str(0, "anfis_");
    }
    s
}

fn config(a: &TrainArgs, n_inputs: usize) -> anfis::Result<TrainConfig> {
    let mfs = a
        .mfs
        .split(',')
        .map(|s| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| Error::flag("--mfs", format!("`{s}` is not a count")))
        })
        .collect::<anfis::Result<Vec<_>>>()?;
    if mfs.iter().any(|&m| !(2..=64).contains(&m)) {
        return Err(Error::flag("--mfs", "each count must be between 2 and 64"));
    }
    let mfs = per_input("--mfs", mfs, n_inputs)?;
    let rules: u128 = mfs.iter().map(|&m| m as u128).product();
    if rules > 100_000 {
        return Err(Error::flag(
            "--mfs",
            format!("{rules} rules is more than this tool trains"),
        ));
    }
    let kinds = a
        .mf_type
        .split(',')
        .map(|s| {
            MfKind::parse(s).ok_or_else(|| {
                Error::flag(
                    "--mf-type",
                    format!("unknown membership function type `{s}`"),
                )
            })
        })
        .collect::<anfis::Result<Vec<_>>>()?;
    let kinds = per_input("--mf-type", kinds, n_inputs)?;
    let opts = TrainOptions {
        epochs: a.epochs,
        error_goal: a.error_goal,
        step_size: a.step_size,
        decrease_rate: a.decrease_rate,
        increase_rate: a.increase_rate,
        method: match a.method {
            MethodArg::Hybrid => Method::Hybrid,
            MethodArg::Backprop => Method::Backprop,
        },
        ridge: a.ridge,
        select: match a.select {
            None => Select::Auto,
            Some(SelectArg::Train) => Select::Train,
            Some(SelectArg::Validation) => Select::Validation,
        },
    };
    opts.check()?;
    if opts.select == Select::Validation && a.validation.is_none() {
        return Err(Error::flag(
            "--select",
            "validation selection needs --validation",
        ));
    }
    let order = match a.order {
        OrderArg::Linear => Order::First,
        OrderArg::Constant => Order::Zero,
    };
    let name = a.name.clone().unwrap_or_else(|| default_name(&a.out));
    Ok(TrainConfig {
        mfs,
        kinds,
        order,
        opts,
        name,
    })
}

/// A path's file name: provenance records names and hashes, not machine-specific paths,
/// so the same data gives the same model file wherever it lives.
fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// When the data was written by `anfis collect`, the filter coefficient N, sample time and
/// filter initialization the flights used (read from the manifest beside the data), so that
/// generated controllers compute ė exactly as the data's did. Null when absent or when the
/// sweep's variants use different N.
fn sweep_controller(data: &Path) -> serde_json::Value {
    let manifest = data
        .parent()
        .unwrap_or(Path::new("."))
        .join("manifest.json");
    let Ok(text) = std::fs::read_to_string(&manifest) else {
        return serde_json::Value::Null;
    };
    let Ok(m) = serde_json::from_str::<serde_json::Value>(&text) else {
        return serde_json::Value::Null;
    };
    if m["format"] != "anfis-sweep-manifest" {
        return serde_json::Value::Null;
    }
    let ns: Vec<f64> = m["variants"]
        .as_array()
        .into_iter()
        .flatten()
        .flat_map(|v| anfis::AXES.map(|a| v["gains"][a]["n"].as_f64()))
        .collect::<Option<Vec<_>>>()
        .unwrap_or_default();
    let (Some(first), Some(ts)) = (ns.first().copied(), m["config"]["sample_time"].as_f64()) else {
        return serde_json::Value::Null;
    };
    if ns.iter().any(|n| *n != first) {
        return serde_json::Value::Null;
    }
    serde_json::json!({"n": first, "sample_time": ts, "filter_init": m["config"]["filter_init"].clone()})
}

fn sha256(path: &Path) -> anfis::Result<String> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    Ok(format!("{:x}", Sha256::digest(&bytes)))
}

/// One training run: what `anfis train` and `anfis pipeline` both execute.
pub struct TrainJob<'a> {
    pub data: &'a Path,
    pub validation: Option<&'a Path>,
    pub init_model: Option<&'a Path>,
    pub mfs: Vec<usize>,
    pub kinds: Vec<MfKind>,
    pub order: Order,
    pub opts: TrainOptions,
    pub name: String,
    pub out: &'a Path,
    pub quiet: bool,
}

/// Reads the data, trains, and writes the model with its provenance (atomically);
/// returns the result and the initial system training started from.
pub fn execute(job: &TrainJob) -> anyhow::Result<(TrainResult, anfis::fis::Fis)> {
    let data = Dataset::read(job.data)?;
    let validation = job.validation.map(Dataset::read).transpose()?;
    if let (Some(v), Some(p)) = (&validation, job.validation) {
        if v.n_inputs != data.n_inputs {
            return Err(Error::file(
                p,
                Some(1),
                format!(
                    "has {} input columns, the training data {}",
                    v.n_inputs, data.n_inputs
                ),
            )
            .into());
        }
    }
    if job.out.is_dir() {
        return Err(Error::file(job.out, None, "--out is a directory").into());
    }
    let init = match job.init_model {
        Some(p) => anfis::io::read_fis(p)?,
        None => genfis1(&data, &job.mfs, &job.kinds, job.order).map_err(|e| e.in_file(job.data))?,
    };
    let pb = progress::bar(job.opts.epochs as u64, job.quiet, "train");
    let mut result = train(
        init.clone(),
        &data,
        validation.as_ref(),
        &job.opts,
        &mut |r: &EpochRecord| {
            pb.set_message(format!("rmse {:.6}", r.train_rmse));
            pb.inc(1);
        },
    )?;
    pb.finish_and_clear();
    result.fis.name = job.name.clone();
    let provenance = serde_json::json!({
        "tool": "anfis",
        "version": anfis::VERSION,
        "data": {"file": file_name(job.data), "sha256": sha256(job.data)?, "rows": data.rows()},
        "validation": match (job.validation, &validation) {
            (Some(p), Some(v)) => serde_json::json!({"file": file_name(p), "sha256": sha256(p)?, "rows": v.rows()}),
            _ => serde_json::Value::Null,
        },
        "init_model": job.init_model.map(file_name),
        "controller": sweep_controller(job.data),
        "mfs": job.mfs,
        "mf_types": job.kinds.iter().map(|k| k.name()).collect::<Vec<_>>(),
        "options": job.opts,
        "epochs": result.epochs,
        "best_epoch": result.best_epoch,
        "best_train_rmse": result.best_train_rmse,
        "best_validation_rmse": result.best_validation_rmse,
        "selected_by": result.selected_by,
    });
    anfis::io::write_atomic(job.out, to_json(&result.fis, &provenance).as_bytes())?;
    Ok((result, init))
}

pub fn run(a: TrainArgs) -> anyhow::Result<()> {
    // The input count decides how per-input flags expand; read just the header first.
    let n_inputs = anfis::io::csvfmt::read_header(&a.data)?
        .len()
        .saturating_sub(1);
    let cfg = config(&a, n_inputs.max(1))?;
    let job = TrainJob {
        data: &a.data,
        validation: a.validation.as_deref(),
        init_model: a.init_model.as_deref(),
        mfs: cfg.mfs,
        kinds: cfg.kinds,
        order: cfg.order,
        opts: cfg.opts,
        name: cfg.name,
        out: &a.out,
        quiet: a.quiet,
    };
    let (result, _) = execute(&job)?;
    if a.json {
        let v = serde_json::json!({
            "epochs": result.epochs,
            "best_epoch": result.best_epoch,
            "best_train_rmse": result.best_train_rmse,
            "best_validation_rmse": result.best_validation_rmse,
            "model": a.out.display().to_string(),
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else if !a.quiet {
        for r in &result.epochs {
            match r.validation_rmse {
                Some(v) => eprintln!(
                    "{:>5}  train {:.9}  validation {:.9}  step {:.6}",
                    r.epoch, r.train_rmse, v, r.step_size
                ),
                None => eprintln!(
                    "{:>5}  train {:.9}  step {:.6}",
                    r.epoch, r.train_rmse, r.step_size
                ),
            }
        }
        eprintln!(
            "saved epoch {} (train RMSE {:.9}) to {}",
            result.best_epoch,
            result.best_train_rmse,
            a.out.display()
        );
    }
    Ok(())
}
