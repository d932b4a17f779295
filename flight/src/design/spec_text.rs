//! `AXIS:KEY=V,…` design requests (`anfis design --spec`): `wn`, `zeta` or `ts`, `os`,
//! optionally `n`, for `z`, `phi`, `theta`, `psi` or `attitude` (all three angles).

use super::{LoopChoice, LoopSpec};
use anfis::error::{clip, Error, Result};

/// The loop choices `values` ask for, the others [`LoopChoice::Given`]. Errors name the
/// axis and the key as their field (`attitude wn`), or nothing for text that is not a
/// request at all.
pub fn parse_specs(values: &[String]) -> Result<[LoopChoice; 4]> {
    let mut out = [LoopChoice::Given; 4];
    for v in values {
        let (axis, rest) = v
            .split_once(':')
            .ok_or_else(|| Error::at("", format!("`{}` is not AXIS:KEY=VALUE,…", clip(v))))?;
        let axis = axis.trim();
        let axes: &[usize] = match axis {
            "z" => &[0],
            "phi" => &[1],
            "theta" => &[2],
            "psi" => &[3],
            "attitude" => &[1, 2, 3],
            other => {
                return Err(Error::at(
                    "",
                    format!(
                        "unknown axis `{}` (expected z, phi, theta, psi, attitude)",
                        clip(other)
                    ),
                ))
            }
        };
        let spec = spec(rest).map_err(|e| e.within_flag(axis))?;
        for &a in axes {
            out[a] = LoopChoice::Design(spec);
        }
    }
    Ok(out)
}

fn spec(text: &str) -> Result<LoopSpec> {
    let kv = anfis::io::kv::parse(text)?;
    let get = |k: &str| kv.iter().find(|(n, _)| n == k).map(|(_, v)| *v);
    if let Some((k, _)) = kv
        .iter()
        .find(|(k, _)| !["wn", "zeta", "ts", "os", "n"].contains(&k.as_str()))
    {
        return Err(Error::at(
            k.as_str(),
            "unknown key (expected wn, zeta, ts, os, n)",
        ));
    }
    let n = get("n").unwrap_or(crate::control::THESIS_N);
    let spec = match (get("wn"), get("zeta"), get("ts"), get("os")) {
        (Some(wn), Some(zeta), None, None) => LoopSpec::Poles { wn, zeta, n },
        (None, None, Some(ts), Some(os)) => LoopSpec::Response {
            settling_time: ts,
            overshoot_pct: os,
            n,
        },
        _ => {
            return Err(Error::at(
                "",
                format!("`{}`: give wn and zeta, or ts and os", clip(text)),
            ))
        }
    };
    spec.wn_zeta_n()?;
    Ok(spec)
}
