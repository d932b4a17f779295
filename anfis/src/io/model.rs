//! The model file: JSON with `"format": "anfis-model"`, `"version": 1`.
//!
//! ```json
//! {"format": "anfis-model", "version": 1, "name": "altitude", "type": "sugeno",
//!  "and_method": "prod", "or_method": "probor", "imp_method": "prod", "agg_method": "sum",
//!  "defuzz_method": "wtaver",
//!  "inputs": [{"name": "e", "range": [lo, hi], "mfs": [{"name", "type": "gbellmf", "params": [a, b, c]}]}],
//!  "output": {"name": "u", "range": [lo, hi], "mfs": [{"name", "type": "linear", "params": [p1, …, pn, r]}]},
//!  "rules": [{"antecedent": [1, 1], "consequent": 1, "weight": 1.0, "connective": "and"}],
//!  "provenance": {…}}
//! ```
//! `provenance` ([`Provenance`]) records how a trained model was made: the data's
//! SHA-256, the options, per-epoch errors, and the derivative-filter settings of the
//! flights the data came from. It is typed and strict; models made elsewhere (an imported
//! `.fis`, a hand-written JSON) have none.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::control::{FilterInit, FilterSettings, Integral};
use crate::error::{clip, Error, Result};
use crate::fis::{
    AndMethod, Connective, Consequent, Defuzz, Fis, Input, InputMf, Mf, MfKind, OrMethod, Output,
    OutputMf, Rule,
};
use crate::train::{EpochRecord, Select, TrainOptions};

/// The format tag.
pub const FORMAT: &str = "anfis-model";
/// The only version this build reads and writes.
pub const VERSION: u32 = 1;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MfJson {
    name: String,
    #[serde(rename = "type")]
    kind: String,
    params: Vec<f64>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct VarJson {
    name: String,
    range: [f64; 2],
    mfs: Vec<MfJson>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RuleJson {
    antecedent: Vec<i32>,
    consequent: usize,
    #[serde(default = "one")]
    weight: f64,
    #[serde(default = "and")]
    connective: String,
}

fn one() -> f64 {
    1.0
}
fn and() -> String {
    "and".into()
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelJson {
    format: String,
    version: u32,
    name: String,
    #[serde(rename = "type", default = "sugeno")]
    kind: String,
    and_method: String,
    or_method: String,
    #[serde(default = "prod")]
    imp_method: String,
    #[serde(default = "sum")]
    agg_method: String,
    defuzz_method: String,
    inputs: Vec<VarJson>,
    output: VarJson,
    rules: Vec<RuleJson>,
    #[serde(default, skip_serializing_if = "serde_json::Value::is_null")]
    provenance: serde_json::Value,
}

fn sugeno() -> String {
    "sugeno".into()
}
fn prod() -> String {
    "prod".into()
}
fn sum() -> String {
    "sum".into()
}

/// A data file a model was trained or validated on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DataRef {
    /// File name (not the path: the same data gives the same model wherever it lives).
    pub file: String,
    /// Data rows.
    pub rows: usize,
    /// SHA-256 of the file's bytes (hex).
    pub sha256: String,
}

/// How a trained model was made. Written with its keys sorted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// `anfis`.
    pub tool: String,
    /// The training tool's version.
    pub version: String,
    /// The training data.
    pub data: DataRef,
    /// The validation (checking) data, if any.
    pub validation: Option<DataRef>,
    /// The file training started from instead of a grid partition, if any.
    pub init_model: Option<String>,
    /// The derivative filter of the flights the data came from (`None` when the data was
    /// not written by `anfis collect`, or its variants used different filters).
    pub controller: Option<FilterSettings>,
    /// The control loops the data's rows came from (`z`; `phi`, `theta`, `psi`), when
    /// the sweep's manifest says.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub loops: Vec<String>,
    /// MFs per input.
    pub mfs: Vec<usize>,
    /// MF family per input (MATLAB names).
    pub mf_types: Vec<String>,
    /// Training options.
    pub options: TrainOptions,
    /// Per-epoch figures.
    pub epochs: Vec<EpochRecord>,
    /// Epoch of the saved system.
    pub best_epoch: usize,
    /// Its training RMSE.
    pub best_train_rmse: f64,
    /// Its validation RMSE.
    pub best_validation_rmse: Option<f64>,
    /// What selected it.
    pub selected_by: Select,
    /// Integral action added to this model's output by closed-loop tuning (U = model +
    /// Ki·∫e); the controller in the loop and the generated step apply it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integral: Option<Integral>,
    /// Per-axis gains closed-loop tuning gave a model shared by several loops (the
    /// attitude model), when it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis_gains: Option<AxisGains>,
    /// How closed-loop tuning changed the trained model, when it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tuning: Option<TuningRecord>,
}

/// Input and output gains of one loop on a shared model: that loop flies
/// U₀ + G·(f(kₑ·e, k_ė·ė) − U₀) ([`Fis::scaled`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisScale {
    /// G.
    pub output_gain: f64,
    /// (kₑ, k_ė).
    pub input_gains: [f64; 2],
}

/// The attitude model's gains per angle, about its hover output U₀.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisGains {
    /// U₀ = f(0, 0) of the shared model.
    pub level: f64,
    /// Roll.
    pub phi: AxisScale,
    /// Pitch.
    pub theta: AxisScale,
    /// Yaw.
    pub psi: AxisScale,
}

impl AxisGains {
    /// The three loops' gains (φ, θ, ψ).
    pub fn axes(&self) -> [AxisScale; 3] {
        [self.phi, self.theta, self.psi]
    }

    /// The shared model as each loop flies it.
    pub fn apply(&self, fis: &Fis) -> Result<[Fis; 3]> {
        let one = |s: &AxisScale| fis.scaled(s.output_gain, &s.input_gains, self.level);
        Ok([one(&self.phi)?, one(&self.theta)?, one(&self.psi)?])
    }
}

/// A closed-loop tuning run (`anfis tune`): what it tuned, on which flights, how far it got.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuningRecord {
    /// The parameters tuned (`consequents`, `z_integral`, …).
    pub tuned: Vec<String>,
    /// The tuning configuration's seed.
    pub seed: u64,
    /// Flights in the tuning set.
    pub flights: usize,
    /// Generations run.
    pub generations: usize,
    /// Mean cost of the start point on the tuning set.
    pub start_cost: f64,
    /// Mean cost of the result.
    pub best_cost: f64,
    /// Best cost so far after each generation.
    pub best_cost_per_generation: Vec<f64>,
}

/// A model with its provenance.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The system.
    pub fis: Fis,
    /// How it was trained (`None` for systems made elsewhere).
    pub provenance: Option<Provenance>,
    /// What reading it noticed but did not refuse (settings MATLAB ignores too), one
    /// message each, for the caller to show.
    pub warnings: Vec<String>,
}

impl Model {
    /// The derivative-filter settings a controller around this model must use — the one
    /// place they are read, with the one error when they are missing. `path` names the
    /// model in the message.
    pub fn filter_settings(&self, path: &Path) -> Result<FilterSettings> {
        let settings = self.provenance.as_ref().and_then(|p| p.controller);
        let Some(f) = settings else {
            return Err(Error::field(
                path,
                "provenance.controller",
                "missing: the model was not trained on `anfis collect` data flown with one derivative filter, so the filter coefficient N and the sample time its controller needs are unknown",
            ));
        };
        f.check()
            .map_err(|e| e.within("provenance.controller").in_file(path))?;
        Ok(f)
    }

    /// The initial filter state of the loops this model controls (all loops when the
    /// provenance does not name them): one state, or an error when they differ, since a
    /// generated controller step has one.
    pub fn loop_init(&self, path: &Path) -> Result<FilterInit> {
        let f = self.filter_settings(path)?;
        let loops = self.provenance.as_ref().map_or(&[][..], |p| &p.loops[..]);
        let inits: Vec<FilterInit> = crate::AXES
            .iter()
            .zip(f.init.0)
            .filter(|(a, _)| loops.is_empty() || loops.iter().any(|l| l == *a))
            .map(|(_, i)| i)
            .collect();
        match inits.as_slice() {
            [first, rest @ ..] if rest.iter().all(|i| i == first) => Ok(*first),
            _ => Err(Error::field(
                path,
                "provenance.controller.filter_init",
                format!(
                    "the loops this model controls start their filters differently ({}); one controller step has one initial state",
                    f.init.describe()
                ),
            )),
        }
    }
}

/// Serializes a model to pretty JSON (floats in shortest round-trip form).
pub fn to_json(fis: &Fis, provenance: Option<&Provenance>) -> String {
    let var_in = |i: &Input| VarJson {
        name: i.name.clone(),
        range: i.range,
        mfs: i
            .mfs
            .iter()
            .map(|m| MfJson {
                name: m.name.clone(),
                kind: m.mf.kind.name().into(),
                params: m.mf.params().to_vec(),
            })
            .collect(),
    };
    let m = ModelJson {
        format: FORMAT.into(),
        version: VERSION,
        name: fis.name.clone(),
        kind: "sugeno".into(),
        and_method: and_name(fis.and_method).into(),
        or_method: or_name(fis.or_method).into(),
        imp_method: "prod".into(),
        agg_method: "sum".into(),
        defuzz_method: defuzz_name(fis.defuzz).into(),
        inputs: fis.inputs.iter().map(var_in).collect(),
        output: VarJson {
            name: fis.output.name.clone(),
            range: fis.output.range,
            mfs: fis
                .output
                .mfs
                .iter()
                .map(|m| MfJson {
                    name: m.name.clone(),
                    kind: m.consequent.type_name().into(),
                    params: m.consequent.params(),
                })
                .collect(),
        },
        rules: fis
            .rules
            .iter()
            .map(|r| RuleJson {
                antecedent: r.antecedent.clone(),
                consequent: r.consequent,
                weight: r.weight,
                connective: match r.connective {
                    Connective::And => "and".into(),
                    Connective::Or => "or".into(),
                },
            })
            .collect(),
        // Through a `Value` so the provenance's keys come out sorted.
        provenance: provenance.map_or(serde_json::Value::Null, |p| {
            serde_json::to_value(p).expect("provenance serializes")
        }),
    };
    let mut s = serde_json::to_string_pretty(&m).expect("model serializes");
    s.push('\n');
    s
}

/// MATLAB's name of an AND method.
pub fn and_name(m: AndMethod) -> &'static str {
    match m {
        AndMethod::Prod => "prod",
        AndMethod::Min => "min",
    }
}

/// MATLAB's name of an OR method.
pub fn or_name(m: OrMethod) -> &'static str {
    match m {
        OrMethod::ProbOr => "probor",
        OrMethod::Max => "max",
    }
}

/// MATLAB's name of a defuzzification method.
pub fn defuzz_name(m: Defuzz) -> &'static str {
    match m {
        Defuzz::WtAver => "wtaver",
        Defuzz::WtSum => "wtsum",
    }
}

/// Parses the method names shared by JSON and .fis.
pub fn parse_methods(
    and: &str,
    or: &str,
    defuzz: &str,
    imp: &str,
    agg: &str,
) -> std::result::Result<(AndMethod, OrMethod, Defuzz), (String, String)> {
    let and = match and {
        "prod" => AndMethod::Prod,
        "min" => AndMethod::Min,
        o => {
            return Err((
                "AndMethod".into(),
                format!("`{}` is not supported (prod or min)", clip(o)),
            ))
        }
    };
    let or = match or {
        "probor" => OrMethod::ProbOr,
        "max" => OrMethod::Max,
        o => {
            return Err((
                "OrMethod".into(),
                format!("`{}` is not supported (probor or max)", clip(o)),
            ))
        }
    };
    let d = match defuzz {
        "wtaver" => Defuzz::WtAver,
        "wtsum" => Defuzz::WtSum,
        o => {
            return Err((
                "DefuzzMethod".into(),
                format!(
                    "`{}` is not a Sugeno defuzzification (wtaver or wtsum)",
                    clip(o)
                ),
            ))
        }
    };
    // For Sugeno systems MATLAB's evaluation multiplies by the firing strength and sums,
    // whatever these say; accept only the values that describe that.
    if !matches!(imp, "prod" | "min") {
        return Err((
            "ImpMethod".into(),
            format!("`{}` is not supported", clip(imp)),
        ));
    }
    if !matches!(agg, "sum" | "max" | "probor") {
        return Err((
            "AggMethod".into(),
            format!("`{}` is not supported", clip(agg)),
        ));
    }
    Ok((and, or, d))
}

/// Builds an input MF, checking the family and the parameter count.
pub fn make_mf(kind: &str, params: &[f64]) -> std::result::Result<Mf, String> {
    let k = MfKind::parse(kind)
        .filter(|k| k.name() == kind)
        .ok_or_else(|| format!("unknown membership function type `{}`", clip(kind)))?;
    if params.len() != k.n_params() {
        return Err(format!(
            "{} takes {} parameters, got {}",
            k.name(),
            k.n_params(),
            params.len()
        ));
    }
    Ok(Mf::new(k, params))
}

/// Builds a consequent from a MATLAB output MF type.
pub fn make_consequent(
    kind: &str,
    params: &[f64],
    n_inputs: usize,
) -> std::result::Result<Consequent, String> {
    match kind {
        "linear" if params.len() == n_inputs + 1 => Ok(Consequent::Linear(params.to_vec())),
        "linear" => Err(format!(
            "linear takes {} parameters (one per input and a constant), got {}",
            n_inputs + 1,
            params.len()
        )),
        "constant" if params.len() == 1 => Ok(Consequent::Constant(params[0])),
        "constant" => Err(format!("constant takes 1 parameter, got {}", params.len())),
        other => Err(format!(
            "output MF type `{}` is not a Sugeno consequent (linear or constant)",
            clip(other)
        )),
    }
}

/// Reads a model JSON file.
pub fn read(path: &Path) -> Result<Model> {
    let text = crate::io::read_text(path)?;
    parse(path, &text)
}

/// Parses model JSON text; `path` is for messages.
pub fn parse(path: &Path, text: &str) -> Result<Model> {
    crate::io::json::check_unique_keys(path, text)?;
    let v: serde_json::Value =
        serde_json::from_str(text).map_err(|e| Error::file(path, Some(e.line()), e.to_string()))?;
    if v.get("format").and_then(|f| f.as_str()) != Some(FORMAT) {
        return Err(Error::field(
            path,
            "format",
            format!("expected \"{FORMAT}\""),
        ));
    }
    match v.get("version").and_then(|f| f.as_u64()) {
        Some(1) => {}
        Some(other) => {
            return Err(Error::field(
                path,
                "version",
                format!("version {other} is not supported by this build (reads version {VERSION})"),
            ))
        }
        None => return Err(Error::field(path, "version", "missing or not an integer")),
    }
    let m: ModelJson = crate::io::json::from_str(path, text)?;
    if m.kind != "sugeno" {
        return Err(Error::field(
            path,
            "type",
            format!("`{}`: only Sugeno systems are supported", clip(&m.kind)),
        ));
    }
    let (and, or, defuzz) = parse_methods(
        &m.and_method,
        &m.or_method,
        &m.defuzz_method,
        &m.imp_method,
        &m.agg_method,
    )
    .map_err(|(f, msg)| Error::field(path, f, msg))?;
    let n = m.inputs.len();
    let mut inputs = Vec::with_capacity(n);
    for (i, inp) in m.inputs.into_iter().enumerate() {
        let mut mfs = Vec::with_capacity(inp.mfs.len());
        for (j, mf) in inp.mfs.into_iter().enumerate() {
            let f = make_mf(&mf.kind, &mf.params)
                .map_err(|msg| Error::field(path, format!("inputs[{i}].mfs[{j}]"), msg))?;
            mfs.push(InputMf {
                name: mf.name,
                mf: f,
            });
        }
        inputs.push(Input {
            name: inp.name,
            range: inp.range,
            mfs,
        });
    }
    let mut omfs = Vec::with_capacity(m.output.mfs.len());
    for (j, mf) in m.output.mfs.into_iter().enumerate() {
        let c = make_consequent(&mf.kind, &mf.params, n)
            .map_err(|msg| Error::field(path, format!("output.mfs[{j}]"), msg))?;
        omfs.push(OutputMf {
            name: mf.name,
            consequent: c,
        });
    }
    let mut rules = Vec::with_capacity(m.rules.len());
    for (r, rule) in m.rules.into_iter().enumerate() {
        let connective = match rule.connective.as_str() {
            "and" => Connective::And,
            "or" => Connective::Or,
            o => {
                return Err(Error::field(
                    path,
                    format!("rules[{r}].connective"),
                    format!("`{}` (expected and, or)", clip(o)),
                ))
            }
        };
        rules.push(Rule {
            antecedent: rule.antecedent,
            consequent: rule.consequent,
            weight: rule.weight,
            connective,
        });
    }
    let fis = Fis::new(
        m.name,
        inputs,
        Output {
            name: m.output.name,
            range: m.output.range,
            mfs: omfs,
        },
        rules,
        and,
        or,
        defuzz,
    )
    .map_err(|e| e.in_file(path))?;
    let provenance = match m.provenance {
        serde_json::Value::Null => None,
        v => Some(crate::io::json::from_value::<Provenance>(
            path,
            "provenance",
            v,
        )?),
    };
    Ok(Model {
        fis,
        provenance,
        warnings: Vec::new(),
    })
}
