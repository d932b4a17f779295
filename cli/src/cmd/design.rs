//! `anfis design`.

use anfis::design::{design, DesignSummary, THESIS_STEP};

use crate::args::DesignArgs;
use crate::parse;

pub fn run(a: DesignArgs) -> anyhow::Result<()> {
    let plant = parse::plant(a.plant.as_deref())?;
    let gains = parse::gains(a.gains.as_deref())?;
    let choices = parse::specs(&a.specs)?;
    let report = design(&plant, &gains, &choices)?;
    if let Some(dir) = &a.plots {
        std::fs::create_dir_all(dir).map_err(|e| anfis::Error::io(dir, e))?;
        let files: Vec<(std::path::PathBuf, Vec<u8>)> =
            anfis_study::report::plots::root_loci(&report)
                .into_iter()
                .map(|(name, svg)| (dir.join(name), svg.into_bytes()))
                .collect();
        let set: Vec<(std::path::PathBuf, &[u8])> =
            files.iter().map(|(p, b)| (p.clone(), &b[..])).collect();
        anfis::io::atomic::write_set(&set)?;
    }
    if a.json {
        let s = DesignSummary {
            report: &report,
            thesis_step_response: THESIS_STEP,
        };
        crate::out::outln!("{}", serde_json::to_string_pretty(&s)?);
    } else {
        crate::out::write(&anfis_study::report::text::design(&report))?;
    }
    Ok(())
}
