//! `anfis pipeline`.

use anfis_study::pipeline::{run as run_pipeline, PipelineConfig};
use anfis_study::report;

use crate::args::PipelineArgs;

pub fn run(a: PipelineArgs) -> anyhow::Result<()> {
    // Everything is checked before the first stage writes.
    let cfg = PipelineConfig::load(&a.config)?;
    let mut loader = super::host::loader(a.out_dir.join(".build"))?;
    let quiet = a.quiet;
    let outcome = run_pipeline(&cfg, &a.out_dir, &mut loader, &mut |s, detail| {
        if !quiet {
            crate::out::noteln!("pipeline: {:<9} {:>7.2} s  {detail}", s.name, s.seconds);
        }
    })?;
    report::write(&a.out_dir, &report::render(&outcome))?;
    if !a.quiet {
        crate::out::noteln!(
            "pipeline: report in {}",
            a.out_dir.join("report.md").display()
        );
    }
    super::verify::finish(&outcome.verification)
}
