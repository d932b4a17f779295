//! `anfis codegen` as library calls: the controller step a model's provenance describes
//! with the user's overrides merged in once ([`controller_with`]), the default base name,
//! the model's purpose checked before it is used as a controller, and the typed summary
//! `codegen --json` prints ([`CodegenSummary`]).

use std::path::{Path, PathBuf};

use anfis::format::model::Model;
use anfis::{Axis, Error};
use anfis_codegen::names::c_identifier;
use anfis_codegen::{ControllerSpec, Generated, LutSizing, Options, Variant};
use anfis_flight::control::{Derivative, FilterInit};
use serde::Serialize;

use super::write::{axis_model, derivative_form};
use crate::Result;

/// The variant a request names: `variant` `eval` or `lut`, `precision` `f32` or `q15`, a
/// table of `lut_size` points per input or sized for `lut_error` (else the default
/// sizing; a size wins over an error target). The one check of the combinations, for
/// `anfis codegen` and the Python package; errors name the fields (`lut_size`, …), which each front end spells as its own option.
pub fn variant_of(
    variant: &str,
    precision: &str,
    lut_size: Option<Vec<usize>>,
    lut_error: Option<f64>,
) -> anfis::Result<Variant> {
    let lut = match variant {
        "eval" => false,
        "lut" => true,
        other => {
            return Err(Error::at(
                "variant",
                format!("`{}`: expected eval or lut", anfis::error::clip(other)),
            ))
        }
    };
    let q15 = match precision {
        "f32" => false,
        "q15" => true,
        other => {
            return Err(Error::at(
                "precision",
                format!("`{}`: expected f32 or q15", anfis::error::clip(other)),
            ))
        }
    };
    let given = lut_size.is_some() || lut_error.is_some();
    let sizing = match (lut_size, lut_error) {
        (Some(s), _) => LutSizing::Size(s),
        (None, Some(e)) => LutSizing::MaxError(e),
        (None, None) => LutSizing::Default,
    };
    Ok(match (lut, q15) {
        (false, _) if given => {
            return Err(Error::at(
            "lut_size", "only applies when `variant` is lut"))
        }
        (false, true) => {
            return Err(Error::at(
            "precision",
                "q15 is a lookup table (`variant` lut only): a fixed-point evaluation of exp/pow-based MFs would not be honest to its error bound",
            ))
        }
        (false, false) => Variant::Eval,
        (true, false) => Variant::Lut(sizing),
        (true, true) => Variant::LutQ15(sizing),
    })
}

/// What the user set of the controller step; `None` keeps the model's own setting.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ControllerOverrides {
    /// Derivative-filter coefficient N [1/s] (`--filter-n`).
    pub n: Option<f64>,
    /// Sample time [s] (`--sample-time`).
    pub sample_time: Option<f64>,
    /// Discretization (`--derivative`).
    pub derivative: Option<Derivative>,
    /// Added to the model output (`--feed-forward`; default 0).
    pub feed_forward: Option<f64>,
    /// Output clamp (`--output-limits`; default: the model's output range).
    pub limits: Option<[f64; 2]>,
    /// Filter state after reset (`--filter-init`).
    pub filter_init: Option<FilterInit>,
}

impl ControllerOverrides {
    /// Whether any setting is given (they only mean something with a controller step).
    pub fn any(&self) -> bool {
        *self != ControllerOverrides::default()
    }
}

fn within(field: &str, v: f64, hi: f64) -> anfis::Result<f64> {
    if v.is_finite() && v > 0.0 && v <= hi {
        Ok(v)
    } else {
        Err(Error::at(
            field,
            format!(
                "must be a number in (0, {hi}], got {}",
                anfis::error::num(v)
            ),
        ))
    }
}

/// Largest filter coefficient of a controller step [1/s] (a 1 µs time constant).
const MAX_FILTER_N: f64 = 1e6;
/// Longest sample time of a controller step [s].
const MAX_SAMPLE_TIME: f64 = 10.0;

/// The controller step of the loop `axis` flies of `model` (read from `path`): the
/// filter N, sample time, discretization and initial state from the model's provenance,
/// its integral action, the output clamped to the loop's output range — each overridden
/// by `o` where given. A model without the provenance needs both `--filter-n` and
/// `--sample-time`; the error says so.
pub fn controller_with(
    model: &Model,
    path: &Path,
    axis: Option<Axis>,
    o: &ControllerOverrides,
) -> Result<ControllerSpec> {
    let fis = axis_model(model, path, axis)?;
    let settings = match (o.n, o.sample_time) {
        (Some(_), Some(_)) => model.filter_settings(path).ok(),
        _ => Some(model.filter_settings(path).map_err(|e| {
            Error::at(
                "controller",
                format!("{e}; give `filter_n` and `sample_time`"),
            )
        })?),
    };
    let n = match o.n {
        Some(v) => within("filter_n", v, MAX_FILTER_N)?,
        None => settings.map_or(0.0, |s| s.n),
    };
    let sample_time = match o.sample_time {
        Some(v) => within("sample_time", v, MAX_SAMPLE_TIME)?,
        None => settings.map_or(0.0, |s| s.sample_time),
    };
    let derivative = o
        .derivative
        .or(settings.map(|s| s.derivative))
        .unwrap_or_default();
    let init = match o.filter_init {
        Some(i) => i,
        None if settings.is_some() => model.loop_init(path)?,
        None => FilterInit::Error,
    };
    let limits = o.limits.unwrap_or(fis.output().range);
    if !(limits[0].is_finite() && limits[1].is_finite() && limits[0] < limits[1]) {
        return Err(Error::at(
            "output_limits",
            format!(
                "expected finite LO < HI, got {},{}",
                anfis::error::num(limits[0]),
                anfis::error::num(limits[1])
            ),
        )
        .into());
    }
    let feed_forward = o.feed_forward.unwrap_or(0.0);
    if !feed_forward.is_finite() {
        return Err(Error::at("feed_forward", "must be a finite number").into());
    }
    Ok(ControllerSpec {
        n,
        sample_time,
        derivative: derivative_form(derivative),
        feed_forward,
        limits,
        zero_init: init == FilterInit::Zero,
        integral: model.provenance.as_ref().and_then(|p| p.integral).map(|i| {
            anfis_codegen::IntegralSpec {
                ki: i.ki,
                limit: i.limit,
            }
        }),
    })
}

/// The base name of files and symbols when `--name` is not given: the name of the system
/// the loop flies, every character that cannot be in a C identifier made `_`.
pub fn default_name(model: &Model, path: &Path, axis: Option<Axis>) -> String {
    c_identifier(&axis_model(model, path, axis).map_or_else(|_| model.fis.name.clone(), |f| f.name))
}

/// What `codegen --json` prints for plain sources.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CodegenSummary {
    /// The files written.
    pub files: Vec<PathBuf>,
    /// `c` or `rust`.
    pub lang: &'static str,
    /// `eval` or `lut`.
    pub variant: &'static str,
    /// `f32` or `q15`.
    pub precision: &'static str,
    /// The base name of files and symbols.
    pub name: String,
    /// Table points per input (lut).
    pub table_size: Option<Vec<usize>>,
    /// Entries per table (lut).
    pub table_entries: Option<usize>,
    /// The error the table was sized for, in output units (lut sized by a target).
    pub lut_error_target: Option<f64>,
    /// Largest |generated − reference| on the probe set, the largest over the outputs, in
    /// output units: eval and lut against the core's f64 `evalfis`; q15 against the core
    /// clamped to the output range (its codes span that range, so its table saturates).
    pub max_abs_error: f64,
    /// The same, per output.
    pub output_errors: Vec<f64>,
    /// Per output, the share of the input box where the core leaves the output range
    /// (where a q15 table holds the clamped value, and a controller step clamps).
    pub out_of_range_share: Vec<f64>,
    /// Number of probe points.
    pub probe_points: usize,
    /// Whether the per-tick controller step was generated.
    pub controller: bool,
    /// Cortex-M4F figures of the C (`null` for Rust, or when the cross-compiler is missing).
    pub cortex_m4f: Option<CortexM4f>,
}

/// Size and cost of generated C on a Cortex-M4F.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CortexM4f {
    /// text + data [bytes].
    pub flash_bytes: u64,
    /// data + bss [bytes].
    pub ram_bytes: u64,
    /// `.text` [bytes].
    pub text: u64,
    /// `.data` [bytes].
    pub data: u64,
    /// `.bss` [bytes].
    pub bss: u64,
    /// Deepest stack an evaluation used on the emulated core (`null` without QEMU).
    pub stack_bytes: Option<u64>,
    /// Mean instructions per evaluation on the emulated core (`null` without QEMU).
    pub instructions_per_eval: Option<u64>,
    /// How the instructions were counted (`null` without QEMU).
    pub instructions_counted_by: Option<&'static str>,
}

impl CodegenSummary {
    /// The summary of `generated`, written as `files` for `opts`.
    pub fn new(opts: &Options, generated: &Generated, files: Vec<PathBuf>) -> CodegenSummary {
        CodegenSummary {
            files,
            lang: opts.lang.name(),
            variant: match opts.variant {
                Variant::Eval => "eval",
                Variant::Lut(_) | Variant::LutQ15(_) => "lut",
            },
            precision: match opts.variant {
                Variant::LutQ15(_) => "q15",
                _ => "f32",
            },
            name: opts.name.clone(),
            table_size: generated.table_size.clone(),
            table_entries: generated
                .table_size
                .as_ref()
                .map(|s| s.iter().product::<usize>()),
            lut_error_target: generated.error_target,
            max_abs_error: generated.max_abs_error,
            output_errors: generated.output_errors.clone(),
            out_of_range_share: generated.out_of_range_share.clone(),
            probe_points: generated.probe_points,
            controller: opts.controller.is_some(),
            cortex_m4f: None,
        }
    }

    /// The C file among the files (the one the Cortex-M figures are of).
    pub fn c_file(&self) -> Option<&Path> {
        match self.lang {
            "c" => self
                .files
                .iter()
                .find(|p| p.extension().is_some_and(|e| e == "c"))
                .map(PathBuf::as_path),
            _ => None,
        }
    }
}

/// What `codegen --target … --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TargetSummary {
    /// `ardupilot` or `px4`.
    pub target: &'static str,
    /// The files written.
    pub files: Vec<PathBuf>,
    /// `eval` or `lut` (of the evaluators).
    pub variant: &'static str,
}

impl TargetSummary {
    /// The summary of `files` written for `target` with evaluators of `variant`.
    pub fn of(target: &'static str, files: Vec<PathBuf>, variant: &Variant) -> TargetSummary {
        TargetSummary {
            target,
            files,
            variant: if *variant == Variant::Eval {
                "eval"
            } else {
                "lut"
            },
        }
    }
}

/// A table size like `33x33` (errors name the field `lut_size`).
pub fn parse_lut_size(text: &str) -> anfis::Result<Vec<usize>> {
    text.split('x')
        .map(|v| {
            v.trim().parse::<usize>().map_err(|_| {
                anfis::Error::at(
                    "lut_size",
                    format!("`{}` is not like 33x33", anfis::error::clip(text)),
                )
            })
        })
        .collect()
}

/// Output limits `LO,HI` (errors name the field `output_limits`).
pub fn parse_output_limits(text: &str) -> anfis::Result<[f64; 2]> {
    let v: Vec<f64> = text
        .split(',')
        .map(|s| {
            s.trim().parse::<f64>().map_err(|_| {
                anfis::Error::at(
                    "output_limits",
                    format!("`{}` is not a number", anfis::error::clip(s)),
                )
            })
        })
        .collect::<anfis::Result<_>>()?;
    match v[..] {
        [lo, hi] => Ok([lo, hi]),
        _ => Err(anfis::Error::at("output_limits", "expected LO,HI")),
    }
}
