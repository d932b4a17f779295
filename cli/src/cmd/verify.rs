//! `anfis verify`.

use anfis::Error;
use anfis_flight::control::{Filtering, LoopInits};
use anfis_study::verify::{VerifyReport, VerifyRequest};
use anfis_study::VerificationFailed;

use crate::args::VerifyArgs;
use crate::parse::{self, flag_of};

pub fn run(a: VerifyArgs) -> anyhow::Result<()> {
    let thesis_pd = Filtering {
        derivative: a.derivative.unwrap_or(Filtering::THESIS.derivative),
        init: a
            .filter_init
            .as_deref()
            .map(parse::filter_init)
            .transpose()?
            .unwrap_or(LoopInits::THESIS),
        ..Filtering::THESIS
    };
    let request = VerifyRequest {
        models: &a.models,
        generated: &a.generated,
        sweep: &a.sweep,
        random: a.random,
        robust: a.robust,
        thesis_pd,
        firmware: a.firmware.clone(),
    };
    let scratch = a.build_dir.clone().unwrap_or_else(|| {
        let d = std::env::temp_dir().join(format!("anfis-verify-{}", std::process::id()));
        anfis::io::atomic::register_temporary(&d);
        d
    });
    if !(a.quiet || a.json) {
        crate::out::noteln!("verify: building the generated C and Rust and flying them…");
    }
    let mut loader = super::host::loader(scratch.clone())?;
    let report = request.run(&mut loader).map_err(|e| e.as_flag(flag_of));
    if a.build_dir.is_none() {
        let _ = std::fs::remove_dir_all(&scratch);
        anfis::io::atomic::release_temporary(&scratch);
    }
    let report = report?;
    if a.json {
        let j = anfis_study::verdict::VerifyJson::new(&report);
        crate::out::outln!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        crate::out::write(&anfis_study::report::text::summary(&report))?;
    }
    finish(&report)
}

/// The exit status of a finished verification, as its verdict says: runs that could not
/// be done (exit 2), then claims and bounds not met (exit 1).
pub fn finish(report: &VerifyReport) -> anyhow::Result<()> {
    let v = anfis_study::verdict::Verdict::of(report);
    match v.exit_code {
        0 => Ok(()),
        1 => Err(VerificationFailed {
            failed: v.claims.not_met,
        }
        .into()),
        _ => Err(Error::Numeric(format!(
            "{} run(s) could not be done: {}",
            v.not_done.len(),
            v.not_done.join("; ")
        ))
        .into()),
    }
}
