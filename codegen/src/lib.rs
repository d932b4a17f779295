//! # anfis-codegen
//!
//! Turns a fuzzy system of the anfis core (Sugeno or Mamdani, any number of outputs) into
//! standalone firmware sources: C99 (`.h` +
//! `.c`) or a `no_std` Rust module, as direct evaluation (`eval`) or a multilinear lookup
//! table (`lut`), optionally with the per-tick controller an autopilot calls.
//!
//! The pipeline is: [`emit::EmitModel`] (target-neutral tables, f32) → a per-language view
//! with every literal formatted to round-trip (`c`, `rust`) → askama templates that hold
//! layout only. The generated arithmetic is emulated here ([`measure`]) with the very
//! runtime code the Rust target ships, and with libm for C, to report the largest error
//! against the reference (the core's f64 evaluation). Codegen knows nothing about
//! training, quadcopters or the core's types: it is handed a [`SystemSpec`] and a
//! reference evaluator.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod autopilot;
mod c;
pub mod emit;
pub mod lut;
pub mod measure;
pub mod names;
pub mod package;
pub mod q15;
pub mod rate_glue;
pub mod rt;
mod rust;
pub mod spec;
pub mod tables;
mod view;

pub use emit::{ControllerSpec, DerivativeForm, EmitModel, IntegralSpec};
pub use spec::{
    Aggregation, ConsequentSpec, Defuzzification, Family, Inference, InputSpec, MfSpec, OutputSpec,
    Reference, RuleSpec, SystemSpec,
};

/// Generator version recorded in every file's header.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Errors of the code generator.
#[derive(Debug, thiserror::Error)]
pub enum CodegenError {
    /// The request or the model cannot be expressed by the target.
    #[error("{0}")]
    Unsupported(String),
    /// A bad option value.
    #[error("`{option}`: {message}")]
    Option {
        /// The option, by its field name (`lut_size`); each front end spells it (the
        /// CLI as a flag, Python as a keyword).
        option: String,
        /// What is wrong.
        message: String,
    },
    /// A template failed to render (a bug).
    #[error("template: {0}")]
    Template(#[from] askama::Error),
}

/// Target language.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Lang {
    /// C99 (also valid C++).
    C,
    /// `no_std` Rust.
    Rust,
}

impl Lang {
    /// Both languages, with their names in flags and JSON.
    pub const ALL: [(Lang, &'static str); 2] = [(Lang::C, "c"), (Lang::Rust, "rust")];

    /// Its name in flags and JSON (`c`, `rust`).
    pub fn name(self) -> &'static str {
        match self {
            Lang::C => "c",
            Lang::Rust => "rust",
        }
    }
}

/// How the generated code computes the output.
#[derive(Debug, Clone, PartialEq)]
pub enum Variant {
    /// Evaluate the fuzzy system.
    Eval,
    /// Interpolate in a table of the given size per input.
    Lut(LutSizing),
    /// Interpolate in a Q15 fixed-point table, integer arithmetic only (see [`q15`]); the
    /// size is chosen as for [`Variant::Lut`].
    LutQ15(LutSizing),
}

/// How the table size is chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum LutSizing {
    /// Grid points per input.
    Size(Vec<usize>),
    /// The smallest uniform grid whose measured error is at most this.
    MaxError(f64),
    /// The smallest uniform grid whose measured error is at most `error`, or, when that
    /// needs more than `max_per_input` points per input, that many (the file states the
    /// bound it then has).
    Budget {
        /// Target error.
        error: f64,
        /// Most points per input.
        max_per_input: usize,
    },
    /// The smallest uniform grid whose measured error is at most
    /// [`lut::DEFAULT_ERROR_FRACTION`] of each output's span, within
    /// [`lut::DEFAULT_MAX_ENTRIES`] entries per table (the cap itself when the target
    /// needs more; the file and `--json` state the target and the bound reached).
    Default,
}

/// Where the model came from, for the header comment.
#[derive(Debug, Clone, PartialEq)]
pub struct Source {
    /// The model file's name as given.
    pub file: String,
    /// SHA-256 of the model file's bytes (hex).
    pub sha256: String,
}

/// A generation request.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Target language.
    pub lang: Lang,
    /// Variant.
    pub variant: Variant,
    /// Base name of the files and symbols (a C identifier).
    pub name: String,
    /// Also emit the per-tick controller.
    pub controller: Option<ControllerSpec>,
}

/// The generated set.
#[derive(Debug, Clone, PartialEq)]
pub struct Generated {
    /// (file name, contents), in a fixed order.
    pub files: Vec<(String, String)>,
    /// Table points per input (lut only).
    pub table_size: Option<Vec<usize>>,
    /// Largest |generated − reference| found on the probe set (lut: plus a 10 % margin),
    /// the largest over the outputs. The reference is the contract the variant
    /// implements: the core's f64 evaluation for eval and lut (whose table holds the
    /// core's values; a controller step clamps after it), the core clamped to the output
    /// range for q15 (whose codes span that range, so its table saturates).
    pub max_abs_error: f64,
    /// The same, per output.
    pub output_errors: Vec<f64>,
    /// The error a table was sized for, in output units (the smallest over the outputs),
    /// when its size came from a target rather than `--lut-size`.
    pub error_target: Option<f64>,
    /// Per output, the share of the input box (a uniform grid of about 20,000 points)
    /// where the core's output leaves the output range.
    pub out_of_range_share: Vec<f64>,
    /// Number of probe points.
    pub probe_points: usize,
}

/// Generates the sources for `fis`; `reference` is the core's evaluator of the same system.
pub fn generate(
    fis: &SystemSpec,
    reference: Reference,
    src: &Source,
    opts: &Options,
) -> Result<Generated, CodegenError> {
    names::check_name(&opts.name)?;
    let out_of_range_share = measure::out_of_range_share(fis, &mut *reference);
    let Variant::LutQ15(sizing) = &opts.variant else {
        return generate_f32(fis, reference, src, opts, out_of_range_share);
    };
    // Q15 codes span the output range: the table saturates, so its contract is the core's
    // output clamped to that range, and that is what it is sized and measured against.
    let range = fis.outputs[0].range;
    let mut clamped = |x: &[f64], y: &mut [f64]| {
        reference(x, y);
        y[0] = y[0].clamp(range[0], range[1]);
    };
    generate_q15(fis, &mut clamped, src, opts, sizing, out_of_range_share)
}

fn generate_f32(
    fis: &SystemSpec,
    reference: Reference,
    src: &Source,
    opts: &Options,
    out_of_range_share: Vec<f64>,
) -> Result<Generated, CodegenError> {
    let (mut model, table_size) = emit::EmitModel::build(fis, reference, opts)?;
    let (output_errors, probe_points) = match &model.kind {
        emit::EmitKind::Eval(t) => {
            measure::eval_error(reference, t, &model.lo, &model.hi, opts.lang)
        }
        emit::EmitKind::Lut(t) => measure::lut_error_of(reference, t, &model.lo, &model.hi),
    };
    let max_abs_error = output_errors.iter().copied().fold(0.0, f64::max);
    let error_target = match &opts.variant {
        Variant::Lut(sizing) => lut::target_of(fis, sizing),
        _ => None,
    };
    let measured = emit::Measured {
        size: table_size.as_deref(),
        errors: &output_errors,
        probes: probe_points,
        target: error_target,
        out_of_range: &out_of_range_share,
    };
    model.header = emit::header_lines(fis, src, opts, &measured);
    let files = match opts.lang {
        Lang::C => c::render(&model)?,
        Lang::Rust => rust::render(&model)?,
    };
    Ok(Generated {
        files,
        table_size,
        max_abs_error,
        output_errors,
        error_target,
        out_of_range_share,
        probe_points,
    })
}

/// Points probed off the grid when measuring a Q15 table.
const Q15_PROBES: usize = 200_000;

fn generate_q15(
    fis: &SystemSpec,
    reference: Reference,
    src: &Source,
    opts: &Options,
    sizing: &LutSizing,
    out_of_range_share: Vec<f64>,
) -> Result<Generated, CodegenError> {
    q15::check(fis)?;
    if opts.controller.is_some() {
        return Err(CodegenError::Option {
            option: "controller".into(),
            message: "the q15 variant has no controller step (its inputs are already scaled codes); set `precision` to f32".into(),
        });
    }
    // The size is chosen as for the f32 table (the Q15 one is then measured on its own).
    let (lo, hi) = emit::ranges_f32(fis)?;
    let size = emit::lut_size(fis, reference, &lo, &hi, sizing)?;
    let table = q15::build(fis, reference, &size);
    let (max_abs_error, probe_points) = q15::error(&table, reference, Q15_PROBES);
    let error_target = lut::target_of(fis, sizing);
    let measured = emit::Measured {
        size: Some(&size),
        errors: &[max_abs_error],
        probes: probe_points,
        target: error_target,
        out_of_range: &out_of_range_share,
    };
    let header = emit::header_lines(fis, src, opts, &measured);
    Ok(Generated {
        files: q15::render(&table, &opts.name, &header, opts.lang)?,
        table_size: Some(size),
        max_abs_error,
        output_errors: vec![max_abs_error],
        error_target,
        out_of_range_share,
        probe_points,
    })
}
