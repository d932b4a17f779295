//! `anfis identify bifilar` and `anfis identify --from-log LOG --loop rate`.

use anfis_flight::flightlog::rate::RateAxis;
use anfis_flight::identify::{Bifilar, BifilarReport};
use anfis_flight::quad::PlantParams;
use anfis_flight::ratemodel::identify::identify;

use crate::args::{IdentifyArgs, IdentifyLogArgs, IdentifyWhat};

pub fn run(a: IdentifyArgs) -> anyhow::Result<()> {
    match a.what {
        Some(IdentifyWhat::Bifilar(b)) => {
            let exp = match &b.timings {
                Some(p) => Bifilar::read(p)?,
                None => Bifilar::thesis(),
            };
            let report = BifilarReport::new(exp, &PlantParams::default());
            if b.json {
                crate::out::outln!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                let text = anfis_study::report::text::bifilar(&report, b.timings.is_none());
                crate::out::write(&text)?;
            }
            Ok(())
        }
        None => from_log(a.log),
    }
}

fn from_log(a: IdentifyLogArgs) -> anyhow::Result<()> {
    // clap requires --loop and --out with --from-log, and a subcommand or --from-log.
    let (Some(path), Some(out)) = (a.from_log, a.out) else {
        return Err(anfis::Error::flag("--from-log", "needs --loop rate and --out FILE").into());
    };
    let axes =
        RateAxis::parse_list(a.axis.as_deref()).map_err(|e| e.as_flag(crate::parse::flag_of))?;
    let bytes = anfis::io::read_bytes(&path)?;
    let log = anfis_flight::flightlog::parse(&path, &bytes)?;
    let plant = identify(&path, &bytes, &log, &axes, a.split)
        .map_err(|e| e.as_flag(crate::parse::flag_of))?;
    let text = serde_json::to_string_pretty(&plant)? + "\n";
    anfis::io::write_atomic(&out, text.as_bytes())?;
    if a.json {
        crate::out::outln!("{}", text.trim_end());
    } else {
        crate::out::write(&anfis_study::vehicle::identify_text(&plant))?;
    }
    Ok(())
}
