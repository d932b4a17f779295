//! `anfis replay`.

use anfis_flight::flightlog::rate::RateAxis;
use anfis_flight::logdata::{replay_keeping_log, ReplayController};
use anfis_flight::ratemodel::validate::from_files as closed_loop_replay;

use crate::args::ReplayArgs;

pub fn run(a: ReplayArgs) -> anyhow::Result<()> {
    let axes =
        RateAxis::parse_list(a.axis.as_deref()).map_err(|e| e.as_flag(crate::parse::flag_of))?;
    let controller =
        ReplayController::parse(&a.controller).map_err(|e| e.as_flag(crate::parse::flag_of))?;
    if let Some(plant) = &a.plant {
        return closed_loop(&a, plant, &axes);
    }
    if a.out.is_some() {
        return Err(anfis::Error::flag("--out", "needs --plant (a closed-loop replay)").into());
    }
    let from = a.from.unwrap_or(0.0);
    let (r, log) = replay_keeping_log(&a.log, &axes, &controller, from)
        .map_err(|e| e.as_flag(crate::parse::flag_of))?;
    if let Some(dir) = &a.plots {
        let models = match &controller {
            ReplayController::Models(d) => {
                anfis_study::logpipeline::read_rate_models(d, &log.rates)?
            }
            ReplayController::Vehicle(_) => Default::default(),
        };
        let figure = anfis_study::logpipeline::replay_plot(&log.rates, from, &models);
        anfis_study::report::write_figures(dir, vec![("replay".into(), figure)], a.plots_format)?;
    }
    crate::out::report(a.json, &r, || anfis_study::logpipeline::replay_text(&r))?;
    Ok(())
}

/// `replay --plant`: the identified plant flown under the vehicle's own rate PID.
fn closed_loop(a: &ReplayArgs, plant: &std::path::Path, axes: &[RateAxis]) -> anyhow::Result<()> {
    if a.controller != "px4" {
        let why = "with --plant: px4 (the vehicle's own rate PID, gains from the log)";
        return Err(anfis::Error::flag("--controller", why).into());
    }
    let axes = a.axis.as_ref().map(|_| axes);
    let r = closed_loop_replay(&a.log, plant, axes, a.from)
        .map_err(|e| e.as_flag(crate::parse::flag_of))?;
    if let Some(dir) = &a.plots {
        let figure = anfis_study::vehicle::closed_loop_plot(&r);
        anfis_study::report::write_figures(dir, vec![("replay".into(), figure)], a.plots_format)?;
    }
    if let Some(out) = &a.out {
        anfis::io::write_atomic(out, r.csv().as_bytes())?;
    }
    crate::out::report(a.json, &r, || anfis_study::vehicle::replay_text(&r))?;
    Ok(())
}
