//! `anfis train`: flags → [`TrainSpec`] (checked against the data's inputs) → a training
//! job.

use std::path::Path;

use anfis::job::{self, TrainJob};
use anfis::train::{EpochRecord, PerInput, Select, TrainOptions, TrainSpec};
use anfis::Error;
use anfis_codegen::names::c_identifier;

use crate::args::TrainArgs;
use crate::parse::flag_of;
use crate::progress;

/// The default model name: the output file's stem, made a C identifier.
fn default_name(out: &Path) -> String {
    c_identifier(
        &out.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
    )
}

fn per_input<T>(
    flag: &str,
    what: &str,
    text: &str,
    parse: impl Fn(&str) -> Option<T>,
) -> anfis::Result<PerInput<T>> {
    let mut v = text
        .split(',')
        .map(|s| {
            parse(s.trim())
                .ok_or_else(|| Error::flag(flag, format!("`{}` is not {what}", s.trim())))
        })
        .collect::<anfis::Result<Vec<T>>>()?;
    Ok(if v.len() == 1 {
        PerInput::All(v.remove(0))
    } else {
        PerInput::Each(v)
    })
}

/// The flags as a [`TrainSpec`] (defaults: [`TrainSpec::default`]).
fn spec(a: &TrainArgs) -> anfis::Result<TrainSpec> {
    let d = TrainSpec::default();
    Ok(TrainSpec {
        mfs: match &a.mfs {
            Some(t) => per_input("--mfs", "a count", t, |s| s.parse().ok())?,
            None => d.mfs,
        },
        mf_type: match &a.mf_type {
            Some(t) => per_input("--mf-type", "a family", t, |s| Some(s.to_string()))?,
            None => d.mf_type,
        },
        order: a.order,
        options: TrainOptions {
            epochs: a.epochs,
            error_goal: a.error_goal,
            step_size: a.step_size,
            decrease_rate: a.decrease_rate,
            increase_rate: a.increase_rate,
            method: a.method,
            ridge: a.ridge,
            select: a.select.unwrap_or(Select::Auto),
        },
    })
}

pub fn run(a: TrainArgs) -> anyhow::Result<()> {
    // The input count decides how per-input flags expand; read just the header first.
    let n_inputs = anfis::io::csvfmt::read_header(&a.data)?
        .len()
        .saturating_sub(1);
    let checked = spec(&a)?
        .check(n_inputs.max(1))
        .map_err(|e| e.as_flag(flag_of))?;
    if checked.opts.select == Select::Validation && a.validation.is_none() {
        return Err(Error::flag("--select", "validation selection needs --validation").into());
    }
    let name = a.name.clone().unwrap_or_else(|| default_name(&a.out));
    let job = TrainJob {
        data: &a.data,
        validation: a.validation.as_deref(),
        init_model: a.init_model.as_deref(),
        spec: checked,
        name,
        out: &a.out,
    };
    let pb = progress::bar(job.spec.opts.epochs as u64, a.quiet, "train");
    let trained = job::run(&job, &mut |r: &EpochRecord| {
        pb.set_message(format!("rmse {:.6}", r.train_rmse));
        pb.inc(1);
    })
    .map_err(|e| e.as_flag(flag_of))?;
    pb.finish_and_clear();
    let result = &trained.result;
    if a.json {
        let s = trained.summary(&a.out);
        crate::out::outln!("{}", serde_json::to_string_pretty(&s)?);
    } else if !a.quiet {
        for r in &result.epochs {
            match r.validation_rmse {
                Some(v) => crate::out::noteln!(
                    "{:>5}  train {:.9}  validation {:.9}  step {:.6}",
                    r.epoch,
                    r.train_rmse,
                    v,
                    r.step_size
                ),
                None => crate::out::noteln!(
                    "{:>5}  train {:.9}  step {:.6}",
                    r.epoch,
                    r.train_rmse,
                    r.step_size
                ),
            }
        }
        crate::out::noteln!(
            "saved epoch {} (train RMSE {:.9}) to {}",
            result.best_epoch,
            result.best_train_rmse,
            a.out.display()
        );
    }
    Ok(())
}
