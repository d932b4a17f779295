//! `anfis pipeline`.

use anfis::io::atomic::Staging;
use anfis_study::logpipeline::{self, run_log, LogPipelineConfig};
use anfis_study::pipeline::{run as run_pipeline, PipelineConfig};
use anfis_study::report;

use crate::args::PipelineArgs;

/// `report.png` beside `report.html`, when a Chromium is installed.
fn screenshot(a: &PipelineArgs) {
    match anfis_study::report::browser::report_png(&a.out_dir) {
        Some(why) if !a.quiet => crate::out::noteln!("pipeline: {why}"),
        _ => {}
    }
}

/// The pipeline on a flight log: collect, train per axis, codegen, replay, report.
fn from_log(a: &PipelineArgs) -> anyhow::Result<()> {
    let cfg = LogPipelineConfig::load(&a.config)?;
    let quiet = a.quiet;
    let stage = Staging::new(&a.out_dir)?;
    let outcome = run_log(&cfg, stage.path(), &mut |line| {
        if !quiet {
            crate::out::noteln!("pipeline: {line}");
        }
    })?;
    logpipeline::report(&outcome, &cfg, stage.path(), a.plots_format)?;
    stage.commit()?;
    screenshot(a);
    if !quiet {
        crate::out::noteln!(
            "pipeline: report in {}",
            a.out_dir.join("report.md").display()
        );
    }
    Ok(())
}

pub fn run(a: PipelineArgs) -> anyhow::Result<()> {
    if logpipeline::names_a_log(&a.config)? {
        return from_log(&a);
    }
    // Everything is checked before the first stage writes.
    let cfg = PipelineConfig::load(&a.config)?;
    // Everything is written into a stage and moved into --out-dir only at the end: a
    // failing run leaves the directory as it found it.
    let stage = Staging::new(&a.out_dir)?;
    let mut loader = super::host::loader(stage.path().join(".build"))?;
    let quiet = a.quiet;
    let outcome = run_pipeline(&cfg, stage.path(), &mut loader, &mut |s, detail| {
        if !quiet {
            crate::out::noteln!("pipeline: {:<9} {:>7.2} s  {detail}", s.name, s.seconds);
        }
    })?;
    report::write(stage.path(), &report::render(&outcome, a.plots_format)?)?;
    drop(loader);
    stage.commit()?;
    screenshot(&a);
    if !a.quiet {
        crate::out::noteln!(
            "pipeline: report in {}",
            a.out_dir.join("report.md").display()
        );
    }
    super::verify::finish(&outcome.verification)
}
