//! `anfis simulate`: flags → [`SimulateSpec`] → one flight, its log and its metrics.

use std::io::Write;

use anfis::Error;
use anfis_flight::control::{Filtering, LoopInits};
use anfis_flight::quad::openloop::THESIS_STAGE_LENGTH;
use anfis_flight::quad::{Flight, SimConfig, THESIS_DURATION};
use anfis_study::models::ControllerModels;
use anfis_study::simulate::{fly, Pilot, SimulateReport, SimulateSpec};

use anfis_study::models::ControllerKind;

use crate::args::SimulateArgs;
use crate::parse;

/// The CSV header; the first 17 columns are fixed by the issue tracker's contract.
pub const HEADER: &str =
    "t,x,y,z,vx,vy,vz,phi,theta,psi,p,q,r,w1,w2,w3,w4,pwm1,pwm2,pwm3,pwm4,u1,u2,u3,u4";

/// Sub-steps of the continuous-time reference: at 20 (h = 0.5 ms) it is converged on the
/// thesis cases (40 more change z by < 1e-3 m).
const CONTINUOUS_SUBSTEPS: usize = 20;

fn pilot(a: &SimulateArgs) -> anyhow::Result<Pilot> {
    let init = a
        .filter_init
        .as_deref()
        .map(parse::filter_init)
        .transpose()?;
    let continuous = a.derivative == Some(crate::args::SimDerivative(None));
    let derivative = a.derivative.and_then(|d| d.0);
    if a.open_loop {
        if a.derivative.is_some() || init.is_some() || a.gains.is_some() {
            return Err(Error::flag(
                "--open-loop",
                "the signal generator has no controller: --derivative, --filter-init and --gains do not apply",
            )
            .into());
        }
        let stage_length = a.stage_length.unwrap_or(THESIS_STAGE_LENGTH);
        if !(stage_length.is_finite() && stage_length > 0.0) {
            return Err(Error::flag("--stage-length", "must be a finite number > 0").into());
        }
        return Ok(Pilot::OpenLoop { stage_length });
    }
    if a.stage_length.is_some() {
        return Err(Error::flag(
            "--stage-length",
            "the stage length is the signal generator's: it applies with --open-loop",
        )
        .into());
    }
    match a.controller {
        None => Err(Error::flag("--controller", "give --controller pd or --open-loop").into()),
        Some(ControllerKind::Anfis) => {
            if continuous {
                return Err(Error::flag(
                    "--derivative",
                    "continuous is the PD's reference flight; an ANFIS controller is sampled",
                )
                .into());
            }
            if a.gains.is_some() {
                return Err(Error::flag(
                    "--gains",
                    "PD gains do not apply to --controller anfis (its models are in --models)",
                )
                .into());
            }
            let models = ControllerModels::load(&a.models)?;
            // The models' filter unless a flag overrides part of it.
            let mut filter = models.filter;
            filter.derivative = derivative.unwrap_or(filter.derivative);
            filter.init = init.unwrap_or(filter.init);
            filter.sample_time = a.sample_time;
            Ok(Pilot::Anfis {
                models: Box::new(models),
                filter,
            })
        }
        Some(ControllerKind::Pd) => {
            let gains = parse::gains(a.gains.as_deref())?;
            let filtering = Filtering {
                sample_time: a.sample_time,
                derivative: derivative.unwrap_or_default(),
                init: init.unwrap_or(LoopInits::THESIS),
            };
            Ok(if continuous {
                Pilot::ContinuousPd { gains, filtering }
            } else {
                Pilot::Pd { gains, filtering }
            })
        }
    }
}

fn spec(a: &SimulateArgs) -> anyhow::Result<SimulateSpec> {
    let pilot = pilot(a)?;
    let duration = a.duration.unwrap_or(match &pilot {
        Pilot::OpenLoop { stage_length } => 4.0 * stage_length,
        _ => THESIS_DURATION,
    });
    let continuous = matches!(pilot, Pilot::ContinuousPd { .. });
    let init = parse::init(&a.init)?;
    let setpoint = parse::setpoint(&a.setpoint)?;
    let sim = SimConfig {
        sample_time: a.sample_time,
        substeps: a.substeps.unwrap_or(if continuous {
            CONTINUOUS_SUBSTEPS
        } else {
            anfis_flight::quad::sim::DEFAULT_SUBSTEPS
        }),
        duration,
        z_setpoint: Some(setpoint[0]),
    };
    sim.check().map_err(|e| e.as_flag(parse::flag_of))?;
    let step = (setpoint[0] - init.z).abs();
    if step > anfis_flight::quad::loss::MAX_ALTITUDE_ERROR_M {
        return Err(Error::flag(
            "--setpoint z",
            format!(
                "{} m from --init z: a flight that far off its setpoint is lost from the start (at most {} m)",
                anfis::error::num(step),
                anfis_flight::quad::loss::MAX_ALTITUDE_ERROR_M
            ),
        )
        .into());
    }
    let plant = parse::plant(a.plant.as_deref())?;
    let perturb = a.perturb.as_deref().map(|t| parse::perturbation(t, &plant));
    Ok(SimulateSpec {
        perturbation: perturb.transpose()?,
        plant,
        init,
        setpoint,
        sim,
        pilot,
    })
}

pub fn run(a: SimulateArgs) -> anyhow::Result<()> {
    let spec = spec(&a)?;
    let flight = fly(&spec).map_err(|e| match (&spec.pilot, a.plant.as_deref()) {
        (Pilot::ContinuousPd { .. }, Some(p)) => e.in_file(p),
        _ => e,
    })?;
    // A lost flight's log is written up to the loss: the crash log is what one looks at.
    if let Some(out) = &a.out {
        anfis::io::write_atomic_with(out, |w| write_csv(w, &flight))?;
    }
    let report = SimulateReport::new(&flight, spec.setpoint, a.sample_time);
    let flown = flight.rows.last().map_or(0.0, |r| r.t);
    crate::out::report(a.json, &report, || {
        anfis_study::report::text::flight(&report, flown)
    })?;
    match flight.lost {
        Some(l) => Err(Error::Lost(l.to_string()).into()),
        None => Ok(()),
    }
}

/// Writes the flight log: one row per control period from t = 0.
pub fn write_csv(w: &mut dyn Write, f: &Flight) -> std::io::Result<()> {
    writeln!(w, "{HEADER}")?;
    for r in &f.rows {
        let values = r.state.iter().chain(&r.omega).chain(&r.pwm).chain(&r.u);
        anfis::io::csvfmt::write_row(w, std::iter::once(r.t).chain(values.copied()))?;
    }
    Ok(())
}
