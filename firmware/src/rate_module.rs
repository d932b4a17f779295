//! `codegen --target px4 --loop rate`: a tuned rate controller (`tune --plant --loop
//! rate`'s `rate-anfis.json`, and `rate-pd.json` beside it for axes without an ANFIS) as
//! a PX4 module: one generated evaluator per ANFIS axis (`anfis_rate_<axis>`, C compiled
//! as C++) plus [`anfis_codegen::rate_glue`]'s module. This module owns the files' shape:
//! the tuner writes them with these types.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anfis_codegen::rate_glue::{RateGlueAxis, RateGlueSpec, RateLaw};
use anfis_codegen::{Lang, Options, Variant};
use anfis_flight::ratemodel::series::AxisGains;
use serde::{Deserialize, Serialize};

use super::write::source_of;
use crate::error::{Error, Result};

/// The ANFIS file's name beside the PID's.
pub const ANFIS_FILE: &str = "rate-anfis.json";
/// The tuned PID file's name.
pub const PID_FILE: &str = "rate-pd.json";

/// One axis of `rate-anfis.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RateAnfisAxis {
    /// The system's file, beside this one (`rate_<axis>.json`).
    pub model: String,
    /// Integral gain.
    pub ki: f64,
    /// The vehicle's PID (its FF, integrator limit and output filter are flown).
    pub vehicle: AxisGains,
}

/// `rate-anfis.json`: per axis name.
pub type RateAnfisFile = BTreeMap<String, RateAnfisAxis>;
/// `rate-pd.json`: per axis name.
pub type RatePidFile = BTreeMap<String, AxisGains>;

fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T> {
    let text = anfis::io::read_text(path)?;
    serde_json::from_str(&text).map_err(|e| {
        anfis::Error::file(
            path,
            Some(e.line()),
            format!("not a tuned rate controller: {e}"),
        )
        .into()
    })
}

fn pid_law(g: &AxisGains) -> RateGlueAxis {
    RateGlueAxis {
        law: RateLaw::Pid { p: g.p, d: g.d },
        ki: g.i,
        int_lim: g.int_lim,
        ff: g.ff,
        out_cutoff_hz: g.out_cutoff_hz,
    }
}

/// Writes the module for the tuned controller at `anfis_file` into `out_dir`.
pub fn write_rate_module(
    anfis_file: &Path,
    variant: Variant,
    out_dir: &Path,
) -> Result<Vec<PathBuf>> {
    let anfis: RateAnfisFile = read_json(anfis_file)?;
    let dir = anfis_file.parent().unwrap_or(Path::new("."));
    let pid_path = dir.join(PID_FILE);
    let pid: Option<RatePidFile> = pid_path
        .exists()
        .then(|| read_json(&pid_path))
        .transpose()?;
    for name in anfis.keys() {
        if !["roll", "pitch", "yaw"].contains(&name.as_str()) {
            return Err(anfis::Error::field(
                anfis_file,
                anfis::error::clip(name),
                "expected roll, pitch or yaw",
            )
            .into());
        }
    }
    anfis::io::check_output_dir(out_dir)?;
    let mut files: Vec<(String, String)> = Vec::new();
    let mut axes = Vec::new();
    for name in ["roll", "pitch", "yaw"] {
        let axis = match (anfis.get(name), pid.as_ref().and_then(|p| p.get(name))) {
            (Some(a), _) => {
                let path = dir.join(&a.model);
                let model = anfis::format::model::read(&path)?;
                if model.fis.n_inputs() != 2 {
                    return Err(anfis::Error::file(
                        &path,
                        None,
                        "the rate module flies a 2-input (e, de) system",
                    )
                    .into());
                }
                let evaluator = format!("anfis_rate_{name}");
                let opts = Options {
                    lang: Lang::C,
                    variant: variant.clone(),
                    name: evaluator.clone(),
                    controller: None,
                };
                let g = super::bridge::generate(&model.fis, &source_of(&path)?, &opts)
                    .map_err(|why| Error::codegen(&path, why))?;
                for (n, text) in g.files {
                    files.push((
                        n.strip_suffix(".c")
                            .map_or(n.clone(), |s| format!("{s}.cpp")),
                        text,
                    ));
                }
                RateGlueAxis {
                    law: RateLaw::Anfis { evaluator },
                    ki: a.ki,
                    int_lim: a.vehicle.int_lim,
                    ff: a.vehicle.ff,
                    out_cutoff_hz: a.vehicle.out_cutoff_hz,
                }
            }
            (None, Some(g)) => pid_law(g),
            (None, None) => {
                return Err(anfis::Error::file(
                    anfis_file,
                    None,
                    format!(
                    "no {name} axis here or in {PID_FILE} beside it: the module flies all three"
                ),
                )
                .into())
            }
        };
        axes.push(axis);
    }
    let src = source_of(anfis_file)?;
    let spec = RateGlueSpec {
        axes: axes
            .try_into()
            .map_err(|_| anfis::Error::at("axes", "three axes"))?,
        header: vec![format!(
            "Generated by anfis-codegen {} from `{}` (SHA-256 {}). Do not edit.",
            anfis_codegen::VERSION,
            src.file,
            src.sha256
        )],
    };
    files.extend(
        anfis_codegen::rate_glue::px4_rate(&spec).map_err(|why| Error::codegen(anfis_file, why))?,
    );
    anfis::io::output_dir(out_dir)?;
    let set: Vec<(PathBuf, &[u8])> = files
        .iter()
        .map(|(n, t)| (out_dir.join(n), t.as_bytes()))
        .collect();
    anfis::io::atomic::write_set(&set)?;
    Ok(set.into_iter().map(|(p, _)| p).collect())
}
