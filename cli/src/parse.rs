//! Conversions from raw flag values to checked library types; library errors in fields
//! become errors of the flags that set them.

use std::path::Path;

use anfis::control::{LoopInits, PdSet};
use anfis::design::LoopChoice;
use anfis::io::kv::flag_of as kv_flag;
use anfis::quad::{InitialCondition, Plant, PlantParams};
use anfis::Result;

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
    let g: PdSet = anfis::io::json::read(path)?;
    g.check().map_err(|e| e.in_file(path))?;
    Ok(g)
}

/// `--init`: keys x,y,z [m], vx,vy,vz [m/s], phi,theta,psi [deg], p,q,r [deg/s].
pub fn init(text: &str) -> Result<InitialCondition> {
    InitialCondition::parse(text).map_err(|e| e.as_flag(|f| Some(kv_flag("--init", f))))
}

/// `--setpoint`: (z [m], φ, θ, ψ [deg]) → (m, rad).
pub fn setpoint(text: &str) -> Result<[f64; 4]> {
    anfis::quad::parse_setpoint(text).map_err(|e| e.as_flag(|f| Some(kv_flag("--setpoint", f))))
}

/// `--perturb`: the airframe the flight sees (default: the nominal one).
pub fn perturbation(text: Option<&str>) -> Result<anfis::quad::Perturbation> {
    match text {
        None => Ok(anfis::quad::Perturbation::NONE),
        Some(t) => anfis::quad::Perturbation::parse(t)
            .map_err(|e| e.as_flag(|f| Some(kv_flag("--perturb", f)))),
    }
}

/// `--spec AXIS:KEY=V,…` values into per-axis design choices.
pub fn specs(values: &[String]) -> Result<[LoopChoice; 4]> {
    anfis::design::parse_specs(values).map_err(|e| e.as_flag(|f| Some(kv_flag("--spec", f))))
}

/// `--filter-init`: `error`, `zero` or `z=error,phi=zero,…`.
pub fn filter_init(text: &str) -> Result<LoopInits> {
    LoopInits::parse(text).map_err(|e| e.as_flag(|_| Some("--filter-init".into())))
}
