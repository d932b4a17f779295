//! `anfis simulate`.

use std::io::Write;

use anfis::control::{FilterInit, PdController};
use anfis::metrics::flight_metrics;
use anfis::quad::openloop::{SignalGenerator, OPEN_LOOP_DURATION};
use anfis::quad::{simulate, Controller, Flight, SimConfig, THESIS_DURATION};
use anfis::{Error, AXES};
use anfis_study::controllers::AnfisController;
use anfis_study::models::ControllerModels;

use crate::args::{ControllerKind, FilterInitArg, SimulateArgs};
use crate::parse;

/// The CSV header; the first 17 columns are fixed by the issue tracker's contract.
pub const HEADER: &str =
    "t,x,y,z,vx,vy,vz,phi,theta,psi,p,q,r,w1,w2,w3,w4,pwm1,pwm2,pwm3,pwm4,u1,u2,u3,u4";

pub fn filter_init(a: FilterInitArg) -> FilterInit {
    match a {
        FilterInitArg::Error => FilterInit::Error,
        FilterInitArg::Zero => FilterInit::Zero,
    }
}

pub fn run(a: SimulateArgs) -> anyhow::Result<()> {
    let plant = parse::plant(a.plant.as_deref())?;
    let init = parse::init(&a.init)?.state();
    let setpoint = parse::setpoint(&a.setpoint)?;
    if !a.open_loop && a.controller.is_none() {
        return Err(Error::flag("--controller", "give --controller pd or --open-loop").into());
    }
    let duration = a.duration.unwrap_or(if a.open_loop {
        OPEN_LOOP_DURATION
    } else {
        THESIS_DURATION
    });
    let cfg = SimConfig {
        sample_time: a.sample_time,
        substeps: a.substeps,
        duration,
    };
    cfg.check().map_err(|e| e.as_flag(parse::flag_of))?;
    let models = if a.controller == Some(ControllerKind::Anfis) {
        Some(ControllerModels::load(&a.models)?)
    } else {
        None
    };
    let mut controller: Box<dyn Controller> = if a.open_loop {
        Box::new(SignalGenerator {
            hover_rpm: plant.hover_rpm(),
        })
    } else if let Some(m) = &models {
        Box::new(AnfisController::new(
            &m.altitude.fis,
            &m.attitude.fis,
            m.filter,
            0.0,
            setpoint,
        ))
    } else {
        let gains = parse::gains(a.gains.as_deref())?;
        Box::new(PdController::new(
            &plant,
            &gains,
            a.sample_time,
            filter_init(a.filter_init),
            setpoint,
        ))
    };
    let flight = simulate(&plant, &cfg, &init, controller.as_mut())?;
    if let Some(out) = &a.out {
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
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        let last = flight.rows.last().expect("at least the initial row");
        println!("simulated {:.2} s in {} rows", last.t, flight.rows.len());
        for (name, axis) in AXES.iter().zip(m.axes()) {
            println!(
                "{name:<6} settling {:>7.2} s  overshoot {:>6.2} %  max|e| {:>9.4}  ITAE {:>9.4}",
                axis.settling_time, axis.overshoot_pct, axis.max_abs_error, axis.itae
            );
        }
        println!(
            "PWM {:.1}..{:.1} us, {:.2} s at a limit",
            m.pwm_min, m.pwm_max, m.saturated_s
        );
    }
    if let Some((t, why)) = &flight.diverged {
        return Err(Error::Diverged {
            t: *t,
            reason: why.clone(),
        }
        .into());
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
