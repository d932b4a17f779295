//! `anfis identify bifilar` and `anfis identify --from-log LOG --loop rate`.

use anfis_flight::identify::{Bifilar, BifilarReport};
use anfis_flight::quad::PlantParams;
use anfis_flight::ratemodel::identify::identify_file;

use crate::args::{IdentifyArgs, IdentifyLogArgs, IdentifyWhat};

pub fn run(a: IdentifyArgs) -> anyhow::Result<()> {
    match a.what {
        Some(IdentifyWhat::Bifilar(b)) => {
            let exp = match &b.timings {
                Some(p) => Bifilar::read(p)?,
                None => Bifilar::thesis(),
            };
            let report = BifilarReport::new(exp, &PlantParams::default());
            let text = || anfis_study::report::text::bifilar(&report, b.timings.is_none());
            crate::out::report(b.json, &report, text)
        }
        None => from_log(a.log),
    }
}

fn from_log(a: IdentifyLogArgs) -> anyhow::Result<()> {
    // clap requires --loop and --out with --from-log, and a subcommand or --from-log.
    let (Some(path), Some(out)) = (a.from_log, a.out) else {
        return Err(anfis::Error::flag("--from-log", "needs --loop rate and --out FILE").into());
    };
    let plant = identify_file(&path, a.axis.as_deref(), a.split)
        .map_err(|e| e.as_flag(crate::parse::flag_of))?;
    anfis::io::write_atomic(
        &out,
        (serde_json::to_string_pretty(&plant)? + "\n").as_bytes(),
    )?;
    crate::out::report(a.json, &plant, || {
        anfis_study::vehicle::identify_text(&plant)
    })?;
    Ok(())
}
