//! Conversions from raw flag values to checked library types; library errors in fields
//! become errors of the flags that set them.

use std::path::Path;

use anfis::io::kv::flag_of as kv_flag;
use anfis::Result;
use anfis_flight::control::{LoopInits, PdSet};
use anfis_flight::design::LoopChoice;
use anfis_flight::quad::{InitialCondition, Plant, PlantParams};

/// The flag of a library field with the same name: `step_size` → `--step-size`.
pub fn flag_of(field: &str) -> Option<String> {
    Some(format!("--{}", field.replace('_', "-")))
}

/// Every long flag of every command (`variant`, `lut-size`, …).
fn long_flags() -> std::collections::BTreeSet<String> {
    fn walk(c: &clap::Command, out: &mut std::collections::BTreeSet<String>) {
        out.extend(
            c.get_arguments()
                .filter_map(|a| a.get_long().map(str::to_string)),
        );
        for s in c.get_subcommands() {
            walk(s, out);
        }
    }
    let mut out = std::collections::BTreeSet::new();
    walk(
        &<crate::args::Cli as clap::CommandFactory>::command(),
        &mut out,
    );
    out
}

/// A library's message as the command line says it: the libraries name options by
/// their fields (`` field `lut_size` ``, `` `variant` ``), and in an error about the
/// command line a field that is one of this binary's flags is spelled as the flag
/// (`--lut-size`, `--variant`). Other back-quoted text, and errors in files, are left
/// as they are.
pub fn render_options(message: &str) -> String {
    // Only an error about the command line (an unanchored field, or a flag) speaks in
    // flags; one in a file names that file's fields, which stay as they are.
    let body = message.strip_prefix("anfis: error: ").unwrap_or(message);
    if !(body.starts_with("field `") || body.starts_with("--") || body.starts_with('`')) {
        return message.to_string();
    }
    let flags = long_flags();
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(open) = rest.find('`') {
        let Some(len) = rest[open + 1..].find('`') else {
            break;
        };
        let name = &rest[open + 1..open + 1 + len];
        let kebab = name.replace('_', "-");
        let is_flag = !name.is_empty()
            && name.bytes().all(|b| b.is_ascii_lowercase() || b == b'_')
            && flags.contains(&kebab);
        let before = &rest[..open];
        if is_flag {
            out.push_str(before.strip_suffix("field ").unwrap_or(before));
            out.push_str("--");
            out.push_str(&kebab);
        } else {
            out.push_str(&rest[..open + len + 2]);
        }
        rest = &rest[open + len + 2..];
    }
    out.push_str(rest);
    out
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
    anfis_flight::quad::parse_setpoint(text)
        .map_err(|e| e.as_flag(|f| Some(kv_flag("--setpoint", f))))
}

/// `--perturb` on `plant`: the airframe the flight sees (`None`: the plant as it is).
pub fn perturbation(text: &str, plant: &Plant) -> Result<anfis_flight::quad::Perturbation> {
    anfis_flight::quad::Perturbation::parse(text, plant.params())
        .map_err(|e| e.as_flag(|f| Some(kv_flag("--perturb", f))))
}

/// `--spec AXIS:KEY=V,…` values into per-axis design choices.
pub fn specs(values: &[String]) -> Result<[LoopChoice; 4]> {
    anfis_flight::design::parse_specs(values).map_err(|e| e.as_flag(|f| Some(kv_flag("--spec", f))))
}

/// `--filter-init`: `error`, `zero` or `z=error,phi=zero,…`.
pub fn filter_init(text: &str) -> Result<LoopInits> {
    LoopInits::parse(text).map_err(|e| e.as_flag(|_| Some("--filter-init".into())))
}
