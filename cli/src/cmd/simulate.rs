//! `anfis simulate`.

use std::io::Write;

use anfis::control::{ContinuousPd, Filtering, LoopInits, PdController};
use anfis::metrics::flight_metrics;
use anfis::quad::openloop::{SignalGenerator, THESIS_STAGE_LENGTH};
use anfis::quad::sim::simulate_continuous;
use anfis::quad::{simulate, Flight, SimConfig, THESIS_DURATION};
use anfis::{Error, AXES};
use anfis_study::controllers::AnfisController;
use anfis_study::models::ControllerModels;

use crate::args::{ControllerKind, DerivativeArg, SimulateArgs};
use crate::parse;

/// The CSV header; the first 17 columns are fixed by the issue tracker's contract.
pub const HEADER: &str =
    "t,x,y,z,vx,vy,vz,phi,theta,psi,p,q,r,w1,w2,w3,w4,pwm1,pwm2,pwm3,pwm4,u1,u2,u3,u4";

/// Sub-steps of the continuous-time reference: at 20 (h = 0.5 ms) it is converged on the
/// thesis cases (40 more change z by < 1e-3 m).
const CONTINUOUS_SUBSTEPS: usize = 20;

pub fn run(a: SimulateArgs) -> anyhow::Result<()> {
    let plant = parse::plant(a.plant.as_deref())?;
    let init = parse::init(&a.init)?.state();
    let setpoint = parse::setpoint(&a.setpoint)?;
    if !a.open_loop && a.controller.is_none() {
        return Err(Error::flag("--controller", "give --controller pd or --open-loop").into());
    }
    let stage_length = a.stage_length.unwrap_or(THESIS_STAGE_LENGTH);
    if !(stage_length.is_finite() && stage_length > 0.0) {
        return Err(Error::flag("--stage-length", "must be a finite number > 0").into());
    }
    let duration = a.duration.unwrap_or(if a.open_loop {
        4.0 * stage_length
    } else {
        THESIS_DURATION
    });
    let continuous = a.derivative == Some(DerivativeArg::Continuous);
    let cfg = SimConfig {
        sample_time: a.sample_time,
        substeps: a.substeps.unwrap_or(if continuous {
            CONTINUOUS_SUBSTEPS
        } else {
            anfis::quad::sim::DEFAULT_SUBSTEPS
        }),
        duration,
    };
    cfg.check().map_err(|e| e.as_flag(parse::flag_of))?;
    let init_flag = a
        .filter_init
        .as_deref()
        .map(parse::filter_init)
        .transpose()?;
    let continuous = a.derivative == Some(DerivativeArg::Continuous);
    let derivative = a.derivative.and_then(parse::derivative);
    if a.open_loop && (a.derivative.is_some() || init_flag.is_some()) {
        return Err(Error::flag("--derivative", "--open-loop has no controller to filter").into());
    }
    let models = if a.controller == Some(ControllerKind::Anfis) {
        if continuous {
            return Err(Error::flag(
                "--derivative",
                "continuous is the PD's reference flight; an ANFIS controller is sampled",
            )
            .into());
        }
        Some(ControllerModels::load(&a.models)?)
    } else {
        None
    };
    let filtering = Filtering {
        sample_time: a.sample_time,
        derivative: derivative.unwrap_or_default(),
        init: init_flag.unwrap_or(LoopInits::THESIS),
    };
    let flight = if a.open_loop {
        let mut g = SignalGenerator {
            hover_rpm: plant.hover_rpm(),
            stage_length,
        };
        simulate(&plant, &cfg, &init, &mut g)?
    } else if let Some(m) = &models {
        // The models' filter unless a flag overrides part of it.
        let mut f = m.filter;
        f.derivative = derivative.unwrap_or(f.derivative);
        f.init = init_flag.unwrap_or(f.init);
        f.sample_time = a.sample_time;
        let mut c = AnfisController::new(
            [&m.altitude.fis, &m.axes[0], &m.axes[1], &m.axes[2]],
            f,
            0.0,
            setpoint,
        )
        .with_z_integral(m.z_integral, f.sample_time);
        simulate(&plant, &cfg, &init, &mut c)?
    } else {
        let gains = parse::gains(a.gains.as_deref())?;
        if continuous {
            let c = ContinuousPd::new(&plant, &gains, filtering.init, setpoint);
            simulate_continuous(&plant, &cfg, &init, &c).map_err(|e| match a.plant.as_deref() {
                Some(p) => e.in_file(p),
                None => e,
            })?
        } else {
            let mut c = PdController::new(&plant, &gains, &filtering, setpoint);
            simulate(&plant, &cfg, &init, &mut c)?
        }
    };
    // A diverged flight is a failure: its partial log does not replace an existing one.
    if let (Some(out), None) = (&a.out, &flight.diverged) {
        anfis::io::write_atomic_with(out, |w| write_csv(w, &flight))?;
    }
    let m = flight_metrics(&flight, setpoint, a.sample_time);
    if a.json {
        let mut v = serde_json::to_value(m)?;
        v["rows"] = flight.rows.len().into();
        v["diverged"] = match &flight.diverged {
            Some((t, why)) => serde_json::json!({"t": t, "reason": why}),
            None => serde_json::Value::Null,
        };
        crate::out::outln!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        let last = flight.rows.last().expect("at least the initial row");
        crate::out::outln!("simulated {:.2} s in {} rows", last.t, flight.rows.len());
        for (name, axis) in AXES.iter().zip(m.axes()) {
            crate::out::outln!(
                "{name:<6} settling {:>7.2} s  overshoot {:>6.2} %  max|e| {:>9.4}  ITAE {:>9.4}",
                axis.settling_time,
                axis.overshoot_pct,
                axis.max_abs_error,
                axis.itae
            );
        }
        crate::out::outln!(
            "PWM {:.1}..{:.1} us, {:.2} s at a limit",
            m.pwm_min,
            m.pwm_max,
            m.saturated_s
        );
    }
    if let Some((t, why)) = &flight.diverged {
        let err = anyhow::Error::new(Error::Diverged {
            t: *t,
            reason: why.clone(),
        });
        return Err(match &a.out {
            Some(out) => err.context(format!("{}: not written", out.display())),
            None => err,
        });
    }
    Ok(())
}

/// Writes the flight log: one row per control period from t = 0.
pub fn write_csv(w: &mut dyn Write, f: &Flight) -> std::io::Result<()> {
    writeln!(w, "{HEADER}")?;
    for r in &f.rows {
        write!(w, "{:?}", r.t)?;
        for v in r.state.iter().chain(&r.omega).chain(&r.pwm).chain(&r.u) {
            write!(w, ",{v:?}")?;
        }
        writeln!(w)?;
    }
    Ok(())
}
