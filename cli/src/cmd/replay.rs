//! `anfis replay`.

use anfis_flight::flightlog::rate::RateAxis;
use anfis_flight::flightlog::Autopilot;
use anfis_flight::logdata::{replay_keeping_log, ReplayController};

use crate::args::ReplayArgs;

pub fn run(a: ReplayArgs) -> anyhow::Result<()> {
    let axes =
        RateAxis::parse_list(a.axis.as_deref()).map_err(|e| e.as_flag(crate::parse::flag_of))?;
    let controller = match a.controller.as_str() {
        "px4" => ReplayController::Vehicle(Autopilot::Px4),
        "ardupilot" => ReplayController::Vehicle(Autopilot::ArduPilot),
        dir if std::path::Path::new(dir).is_dir() => ReplayController::Models(dir.into()),
        other => {
            return Err(anfis::Error::flag(
                "--controller",
                format!(
                    "`{}`: expected px4, ardupilot or a directory of rate_<axis>.json models",
                    anfis::error::clip(other)
                ),
            )
            .into())
        }
    };
    let (r, log) = replay_keeping_log(&a.log, &axes, &controller, a.from)
        .map_err(|e| e.as_flag(crate::parse::flag_of))?;
    if let Some(dir) = &a.plots {
        let models = match &controller {
            ReplayController::Models(d) => {
                anfis_study::logpipeline::read_rate_models(d, &log.rates)?
            }
            ReplayController::Vehicle(_) => Default::default(),
        };
        let figure = anfis_study::logpipeline::replay_plot(&log.rates, a.from, &models);
        anfis_study::report::write_figures(dir, vec![("replay".into(), figure)], a.plots_format)?;
    }
    if a.json {
        crate::out::outln!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        crate::out::outln!(
            "replay of {} by {} (airborne rows after {:.0} %):",
            r.log,
            r.controller,
            r.from * 100.0
        );
        for (axis, f) in &r.axes {
            crate::out::outln!(
                "  {axis:5}  R² {:7.4}  RMSE {:.4e}  max |error| {:.4e}  n {}",
                f.r2,
                f.rmse,
                f.max_abs,
                f.n
            );
        }
    }
    Ok(())
}
