//! `anfis pipeline`.

use anfis::io::atomic::Staging;
use anfis_study::logpipeline::{self, LogPipelineConfig};
use anfis_study::pipeline::{run as run_pipeline, PipelineConfig};
use anfis_study::report;
use anfis_study::vehiclepipeline as vp;
use anfis_study::vehiclereport;

use crate::args::PipelineArgs;

/// `report.png` beside `report.html`, when a Chromium is installed.
fn screenshot(a: &PipelineArgs) {
    match anfis_study::report::browser::report_png(&a.out_dir) {
        Some(why) if !a.quiet => crate::out::noteln!("pipeline: {why}"),
        _ => {}
    }
}

/// A pipeline run into a stage moved into --out-dir only on success (`run` gets the stage
/// and a progress callback), then its report's screenshot.
fn staged(
    a: &PipelineArgs,
    run: impl FnOnce(&std::path::Path, &mut dyn FnMut(&str)) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let quiet = a.quiet;
    let stage = Staging::new(&a.out_dir)?;
    run(stage.path(), &mut |line| {
        if !quiet {
            crate::out::noteln!("pipeline: {line}");
        }
    })?;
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
    let format = a.plots_format;
    if logpipeline::names_a_log(&a.config)? {
        let cfg = LogPipelineConfig::load(&a.config)?;
        return staged(&a, |d, p| {
            Ok(logpipeline::run_and_report(&cfg, d, format, p)?)
        });
    }
    if vp::names_a_vehicle(&a.config)? {
        let cfg = vp::VehiclePipelineConfig::load(&a.config)?;
        return staged(&a, |d, p| {
            Ok(vehiclereport::run_and_report(&cfg, d, format, p)?)
        });
    }
    // Everything is checked before the first stage writes, and written into a stage
    // moved into --out-dir only at the end: a failing run leaves the directory as it was.
    let cfg = PipelineConfig::load(&a.config)?;
    let mut outcome = None;
    staged(&a, |dir, progress| {
        let mut loader = super::host::loader(dir.join(".build"))?;
        let o = run_pipeline(&cfg, dir, &mut loader, &mut |s, detail| {
            progress(&format!("{:<9} {:>7.2} s  {detail}", s.name, s.seconds))
        })?;
        report::write(dir, &report::render(&o, a.plots_format)?)?;
        outcome = Some(o);
        Ok(())
    })?;
    outcome.map_or(Ok(()), |o| super::verify::finish(&o.verification))
}
