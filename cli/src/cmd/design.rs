//! `anfis design`.

use anfis_flight::design::{design, DesignSummary, THESIS_STEP};

use crate::args::DesignArgs;
use crate::parse;

pub fn run(a: DesignArgs) -> anyhow::Result<()> {
    let plant = parse::plant(a.plant.as_deref())?;
    let gains = parse::gains(a.gains.as_deref())?;
    let choices = parse::specs(&a.specs)?;
    let report = design(&plant, &gains, &choices)?;
    if let Some(dir) = &a.plots {
        let figures = anfis_study::report::plots::root_loci(&report);
        anfis_study::report::write_figures(dir, figures, a.plots_format)?;
    }
    let s = DesignSummary {
        report: &report,
        thesis_step_response: THESIS_STEP,
    };
    crate::out::report(a.json, &s, || anfis_study::report::text::design(&report))
}
