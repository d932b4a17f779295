//! Conversions from raw flag values to checked library types.

use std::path::Path;

use anfis::control::{Derivative, LoopInits, PdSet};

use crate::args::DerivativeArg;
use anfis::design::{LoopChoice, LoopSpec};
use anfis::quad::{InitialCondition, Plant, PlantParams};
use anfis::{Error, Result};

/// The flag of a library field with the same name: `step_size` → `--step-size`.
pub fn flag_of(field: &str) -> Option<String> {
    Some(format!("--{}", field.replace('_', "-")))
}

/// The plant from `--plant`, or the thesis's.
pub fn plant(path: Option<&Path>) -> Result<Plant> {
    match path {
        Some(p) => PlantParams::from_file(p),
        None => Ok(Plant::default()),
    }
}

/// The gain set from `--gains`, or the thesis's.
pub fn gains(path: Option<&Path>) -> Result<PdSet> {
    let Some(path) = path else {
        return Ok(PdSet::THESIS);
    };
    let text = anfis::io::read_text(path)?;
    let g: PdSet = anfis::io::json::from_str(path, &text)?;
    g.check().map_err(|e| e.in_file(path))?;
    Ok(g)
}

/// Splits `a=1,b=2` into pairs; `flag` names the flag in errors.
pub fn key_values(flag: &str, text: &str) -> Result<Vec<(String, f64)>> {
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (k, v) = part
            .split_once('=')
            .ok_or_else(|| Error::flag(flag, format!("`{part}` is not KEY=VALUE")))?;
        let v: f64 = v
            .trim()
            .parse()
            .map_err(|_| Error::flag(flag, format!("`{v}` is not a number (in `{part}`)")))?;
        if !v.is_finite() {
            return Err(Error::flag(flag, format!("`{part}`: value must be finite")));
        }
        let k = k.trim().to_string();
        if out.iter().any(|(o, _): &(String, f64)| *o == k) {
            return Err(Error::flag(flag, format!("`{k}` given twice")));
        }
        out.push((k, v));
    }
    Ok(out)
}

/// `--init`: keys x,y,z [m], vx,vy,vz [m/s], phi,theta,psi [deg], p,q,r [deg/s].
pub fn init(text: &str) -> Result<InitialCondition> {
    let mut ic = InitialCondition::default();
    for (k, v) in key_values("--init", text)? {
        ic.set(&k, v)
            .map_err(|e| e.as_flag(|f| Some(format!("--init {f}"))))?;
    }
    ic.check()
        .map_err(|e| e.as_flag(|f| Some(format!("--init {f}"))))?;
    Ok(ic)
}

/// `--setpoint`: (z [m], φ, θ, ψ [deg]) → (m, rad).
pub fn setpoint(text: &str) -> Result<[f64; 4]> {
    let mut sp = [0.0; 4];
    for (k, v) in key_values("--setpoint", text)? {
        match k.as_str() {
            "z" => sp[0] = v,
            "phi" => sp[1] = v.to_radians(),
            "theta" => sp[2] = v.to_radians(),
            "psi" => sp[3] = v.to_radians(),
            _ => {
                return Err(Error::flag(
                    "--setpoint",
                    format!("unknown key `{k}` (expected z, phi, theta, psi)"),
                ))
            }
        }
    }
    Ok(sp)
}

/// `--spec AXIS:KEY=V,…` values into per-axis design choices.
pub fn specs(values: &[String]) -> Result<[LoopChoice; 4]> {
    let mut out = [LoopChoice::Given; 4];
    for v in values {
        let (axis, rest) = v
            .split_once(':')
            .ok_or_else(|| Error::flag("--spec", format!("`{v}` is not AXIS:KEY=VALUE,…")))?;
        let axes: &[usize] = match axis.trim() {
            "z" => &[0],
            "phi" => &[1],
            "theta" => &[2],
            "psi" => &[3],
            "attitude" => &[1, 2, 3],
            other => {
                return Err(Error::flag(
                    "--spec",
                    format!("unknown axis `{other}` (expected z, phi, theta, psi, attitude)"),
                ))
            }
        };
        let kv = key_values("--spec", rest)?;
        let get = |k: &str| kv.iter().find(|(n, _)| n == k).map(|(_, v)| *v);
        for (k, _) in &kv {
            if !["wn", "zeta", "ts", "os", "n"].contains(&k.as_str()) {
                return Err(Error::flag(
                    "--spec",
                    format!("unknown key `{k}` (expected wn, zeta, ts, os, n)"),
                ));
            }
        }
        let n = get("n").unwrap_or(anfis::control::THESIS_N);
        let spec = match (get("wn"), get("zeta"), get("ts"), get("os")) {
            (Some(wn), Some(zeta), None, None) => LoopSpec::Poles { wn, zeta, n },
            (None, None, Some(ts), Some(os)) => LoopSpec::Response {
                settling_time: ts,
                overshoot_pct: os,
                n,
            },
            _ => {
                return Err(Error::flag(
                    "--spec",
                    format!("`{v}`: give wn and zeta, or ts and os"),
                ))
            }
        };
        spec.wn_zeta_n()
            .map_err(|e| e.as_flag(|f| Some(format!("--spec {axis} {f}"))))?;
        for &a in axes {
            out[a] = LoopChoice::Design(spec);
        }
    }
    Ok(out)
}

/// `--derivative`; `None` for `continuous`, which only the PD reference flight has.
pub fn derivative(a: DerivativeArg) -> Option<Derivative> {
    match a {
        DerivativeArg::Tustin => Some(Derivative::Tustin),
        DerivativeArg::Zoh => Some(Derivative::Zoh),
        DerivativeArg::ForwardEuler => Some(Derivative::ForwardEuler),
        DerivativeArg::BackwardEuler => Some(Derivative::BackwardEuler),
        DerivativeArg::Continuous => None,
    }
}

/// `--filter-init`: `error`, `zero` or `z=error,phi=zero,…`.
pub fn filter_init(text: &str) -> Result<LoopInits> {
    LoopInits::parse(text).map_err(|e| e.as_flag(|_| Some("--filter-init".into())))
}
