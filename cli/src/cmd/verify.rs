//! `anfis verify`.

use anfis::control::{Filtering, LoopInits};
use anfis::sweep::SweepConfig;
use anfis::Error;
use anfis_study::cases::RandomSet;
use anfis_study::firmware::FirmwareRun;
use anfis_study::models::ControllerModels;
use anfis_study::verify::{verify, VerifyConfig, VerifyReport};
use anfis_study::VerificationFailed;

use crate::args::{FirmwareArg, VerifyArgs};
use crate::parse::{self, flag_of};

fn run_of(f: FirmwareArg) -> FirmwareRun {
    let [c_eval, c_lut, rust_eval, rust_lut] = FirmwareRun::ALL;
    match f {
        FirmwareArg::CEval => c_eval,
        FirmwareArg::CLut => c_lut,
        FirmwareArg::RustEval => rust_eval,
        FirmwareArg::RustLut => rust_lut,
    }
}

pub fn run(a: VerifyArgs) -> anyhow::Result<()> {
    RandomSet::check(a.random).map_err(|e| e.as_flag(flag_of))?;
    let models = ControllerModels::load(&a.models)?;
    let sweep = SweepConfig::load(&a.sweep)?;
    let random = RandomSet::new(a.random, sweep.raw.seed).map_err(|e| e.as_flag(flag_of))?;
    let scratch = a.build_dir.clone().unwrap_or_else(|| {
        let d = std::env::temp_dir().join(format!("anfis-verify-{}", std::process::id()));
        anfis::io::atomic::register_temporary(&d);
        d
    });
    if !(a.quiet || a.json) {
        crate::out::noteln!("verify: building the generated C and Rust and flying them…");
    }
    let mut loader = super::host::loader(scratch.clone())?;
    let thesis_pd = Filtering {
        derivative: match a.derivative {
            Some(d) => parse::derivative(d).ok_or_else(|| {
                Error::flag(
                    "--derivative",
                    "continuous is not a sampled controller; verify flies sampled ones",
                )
            })?,
            None => Filtering::THESIS.derivative,
        },
        init: a
            .filter_init
            .as_deref()
            .map(parse::filter_init)
            .transpose()?
            .unwrap_or(LoopInits::THESIS),
        ..Filtering::THESIS
    };
    let imitation = ControllerModels::load_imitation(&a.models)?;
    let tuned_path = a.models.join(anfis_study::models::TUNED_PD);
    let tuned_pd = if tuned_path.is_file() {
        Some(crate::parse::gains(Some(&tuned_path))?)
    } else {
        None
    };
    if a.robust > anfis_study::cases::MAX_RANDOM {
        return Err(Error::flag(
            "--robust",
            format!("at most {} flights", anfis_study::cases::MAX_RANDOM),
        )
        .into());
    }
    let cfg = VerifyConfig {
        models: &models,
        sweep: &sweep,
        generated: &a.generated,
        random,
        thesis_pd,
        imitation: imitation.as_ref(),
        tuned_pd,
        robust: anfis_study::verify::RobustSpec {
            n: a.robust,
            ..Default::default()
        },
        firmware: a.firmware.iter().map(|f| run_of(*f)).collect(),
    };
    let report = verify(&cfg, &mut loader);
    if a.build_dir.is_none() {
        let _ = std::fs::remove_dir_all(&scratch);
        anfis::io::atomic::release_temporary(&scratch);
    }
    let report = report?;
    if a.json {
        crate::out::outln!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        crate::out::write(&anfis_study::report::text::summary(&report))?;
    }
    finish(&report)
}

/// The exit status of a finished verification: runs that could not be done (exit 2),
/// then claims and bounds not met (exit 1).
pub fn finish(report: &VerifyReport) -> anyhow::Result<()> {
    if !report.failures.is_empty() {
        return Err(Error::Numeric(format!(
            "{} run(s) could not be done: {}",
            report.failures.len(),
            report.failures.join("; ")
        ))
        .into());
    }
    let unmet = report.unmet();
    if !unmet.is_empty() {
        return Err(VerificationFailed { failed: unmet }.into());
    }
    Ok(())
}
