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
pub(super) fn default_name(out: &Path) -> String {
    c_identifier(
        &out.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
    )
}

/// The flags as a [`TrainSpec`] (defaults: [`TrainSpec::default`]).
fn spec(a: &TrainArgs) -> anfis::Result<TrainSpec> {
    let d = TrainSpec::default();
    Ok(TrainSpec {
        structure: a.structure.unwrap_or_default(),
        mfs: match &a.mfs {
            Some(t) => Some(
                PerInput::parse("mfs", t, |s| s.parse().ok()).map_err(|e| e.as_flag(flag_of))?,
            ),
            None => None,
        },
        radius: a.radius,
        clusters: a.clusters,
        mf_type: match &a.mf_type {
            Some(t) => PerInput::parse("mf_type", t, |s| Some(s.to_string()))
                .map_err(|e| e.as_flag(flag_of))?,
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
    let spec = spec(&a)?;
    let checked = match &a.init_model {
        Some(_) => spec.check_for_init(),
        None => spec.check(n_inputs.max(1)),
    }
    .map_err(|e| e.as_flag(flag_of))?;
    if checked.opts.select == Select::Validation && a.validation.is_none() {
        return Err(Error::flag("--select", "validation selection needs --validation").into());
    }
    if let Some(dir) = &a.plots {
        anfis::io::check_output_dir(dir)?;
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
    if let Some(c) = &trained.structure {
        if !a.quiet && !a.json {
            crate::out::note(&c.line());
        }
    }
    if trained.linear.worse() {
        crate::out::noteln!("warning: {}", trained.linear.warning());
    }
    if let Some(dir) = &a.plots {
        let figures = anfis_study::report::model::training(&job.name, &trained);
        anfis_study::report::write_figures(dir, figures, a.plots_format)?;
    }
    if a.json {
        let s = trained.summary(&a.out);
        crate::out::outln!("{}", serde_json::to_string_pretty(&s)?);
    } else if !a.quiet {
        crate::out::note(anfis_study::report::text::training(&trained, &a.out).trim_end());
    }
    Ok(())
}
