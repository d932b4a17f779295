//! The model file: JSON with `"format": "anfis-model"`.
//!
//! Version 2 holds any system — Sugeno or Mamdani, any number of outputs:
//! ```json
//! {"format": "anfis-model", "version": 2, "name": "tipper", "type": "mamdani",
//!  "and_method": "min", "or_method": "max", "imp_method": "min", "agg_method": "max",
//!  "defuzz_method": "centroid", "num_sample_points": 101,
//!  "inputs": [{"name": "service", "range": [lo, hi], "mfs": [{"name", "type": "gaussmf", "params": [σ, c]}]}],
//!  "outputs": [{"name": "tip", "range": [lo, hi], "mfs": [{"name", "type": "trimf", "params": [a, b, c]}]}],
//!  "rules": [{"antecedent": [1, -2], "consequent": [1, 0], "weight": 1.0, "connective": "and"}],
//!  "provenance": {…}}
//! ```
//! A rule's `consequent` has one index per output (0 = none, negative = NOT for
//! Mamdani; a bare number is read as a single-output system's one index); `num_sample_points` (MATLAB's `evalfisOptions` `NumSamplePoints`) is
//! written only when it is not 101. Version 1 is the single-output Sugeno form with
//! `"output": {…}` and a scalar `consequent`; it is read as before, and a single-output
//! Sugeno system is still written as version 1 (every earlier build reads it, and the
//! committed models and the hashes in the generated sources stay as they are).
//!
//! `provenance` ([`Provenance`]) records how a trained model was made: the data's
//! SHA-256, the options, per-epoch errors, and the derivative-filter settings of the
//! flights the data came from. It is typed and strict; models made elsewhere (an imported
//! `.fis`, a hand-written JSON) have none.

use std::path::Path;

use serde::{Deserialize, Serialize};

pub use super::provenance::{AxisGains, AxisScale, DataRef, Provenance, TuningRecord};
use super::terms::{
    agg_name, and_name, defuzz_name, imp_name, make_consequent, make_mf, or_name, parse_methods,
    type_name,
};
use crate::error::{clip, Error, Result};
use crate::fis::{
    AggMethod, Connective, Fis, ImpMethod, Input, InputMf, Output, OutputMf, Rule,
    DEFAULT_SAMPLE_POINTS,
};
use crate::format::controller::{FilterInit, FilterSettings};

/// The format tag.
pub const FORMAT: &str = "anfis-model";
/// The newest version this build reads and writes (it reads 1 and 2).
pub const VERSION: u32 = 2;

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
struct RuleJsonV1 {
    antecedent: Vec<i32>,
    consequent: usize,
    #[serde(default = "one")]
    weight: f64,
    #[serde(default = "and")]
    connective: String,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RuleJson {
    antecedent: Vec<i32>,
    consequent: Indices,
    #[serde(default = "one")]
    weight: f64,
    #[serde(default = "and")]
    connective: String,
}

/// A rule's consequent indices: a list, one per output; a bare number is read as the
/// list of a single-output system's one index.
#[derive(Serialize, Deserialize)]
#[serde(transparent)]
struct Indices(serde_json::Value);

impl Indices {
    fn into_vec(self, path: &Path, r: usize) -> Result<Vec<i32>> {
        let int = |v: &serde_json::Value| v.as_i64().and_then(|k| i32::try_from(k).ok());
        match &self.0 {
            serde_json::Value::Array(a) => a.iter().map(int).collect(),
            v => int(v).map(|k| vec![k]),
        }
        .ok_or_else(|| {
            Error::field(
                path,
                format!("rules[{r}].consequent"),
                "expected a list of integers, one output MF index per output",
            )
        })
    }
}

fn one() -> f64 {
    1.0
}
fn and() -> String {
    "and".into()
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelJsonV1 {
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
    rules: Vec<RuleJsonV1>,
    #[serde(default, skip_serializing_if = "serde_json::Value::is_null")]
    provenance: serde_json::Value,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelJson {
    format: String,
    version: u32,
    name: String,
    #[serde(rename = "type")]
    kind: String,
    and_method: Option<String>,
    or_method: Option<String>,
    imp_method: Option<String>,
    agg_method: Option<String>,
    defuzz_method: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    num_sample_points: Option<usize>,
    inputs: Vec<VarJson>,
    outputs: Vec<VarJson>,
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
        if self.fis.n_outputs() != 1 {
            return Err(Error::field(
                path,
                "outputs",
                format!(
                    "a controller's model has one output (the command it flies); this one has {}",
                    self.fis.n_outputs()
                ),
            ));
        }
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

    /// Whether tuning gave each attitude loop its own gains on this (shared) model.
    pub fn has_axis_gains(&self) -> bool {
        self.provenance
            .as_ref()
            .is_some_and(|p| p.axis_gains.is_some())
    }

    /// Checks that this model was trained for (some of) the loops `flies`: the loops its
    /// training data came from (recorded by `anfis collect`'s manifest) must be among
    /// them, so that an altitude model is not flown as the attitude controller or the two
    /// swapped. A model without that record (trained elsewhere) passes.
    pub fn check_loops(&self, path: &Path, flies: &[crate::Axis], role: &str) -> Result<()> {
        let loops = self.provenance.as_ref().map_or(&[][..], |p| &p.loops[..]);
        if let Some(l) = loops
            .iter()
            .find(|l| !flies.iter().any(|a| a.name() == l.as_str()))
        {
            return Err(Error::field(
                path,
                "provenance.loops",
                format!(
                    "the model was trained on the {} loop's data ({}); {role} flies {}",
                    clip(l),
                    loops.join(", "),
                    flies
                        .iter()
                        .map(|a| a.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
        Ok(())
    }

    /// The initial filter state of the loops this model controls (all loops when the
    /// provenance does not name them): one state, or an error when they differ, since a
    /// generated controller step has one.
    pub fn loop_init(&self, path: &Path) -> Result<FilterInit> {
        let f = self.filter_settings(path)?;
        let loops = self.provenance.as_ref().map_or(&[][..], |p| &p.loops[..]);
        let inits: Vec<FilterInit> = crate::Axis::ALL
            .iter()
            .zip(f.init.0)
            .filter(|(a, _)| loops.is_empty() || loops.iter().any(|l| l == a.name()))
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

fn var_json(name: &str, range: [f64; 2], mfs: Vec<MfJson>) -> VarJson {
    VarJson {
        name: name.to_string(),
        range,
        mfs,
    }
}

fn connective_name(c: Connective) -> String {
    match c {
        Connective::And => "and".into(),
        Connective::Or => "or".into(),
    }
}

/// Serializes a model to pretty JSON (floats in shortest round-trip form): version 1 for
/// a single-output Sugeno system with MATLAB's Sugeno implication and aggregation,
/// version 2 otherwise.
pub fn to_json(fis: &Fis, provenance: Option<&Provenance>) -> String {
    let var_in = |i: &Input| {
        var_json(
            &i.name,
            i.range,
            i.mfs
                .iter()
                .map(|m| MfJson {
                    name: m.name.clone(),
                    kind: m.mf.kind.name().into(),
                    params: m.mf.params().to_vec(),
                })
                .collect(),
        )
    };
    let var_out = |o: &Output| {
        var_json(
            &o.name,
            o.range,
            o.mfs
                .iter()
                .map(|m| MfJson {
                    name: m.name.clone(),
                    kind: m.consequent.type_name().into(),
                    params: m.consequent.params(),
                })
                .collect(),
        )
    };
    // Through a `Value` so the provenance's keys come out sorted.
    let provenance = provenance.map_or(serde_json::Value::Null, |p| {
        serde_json::to_value(p).expect("provenance serializes")
    });
    let v1 = fis.is_single_sugeno()
        && fis.imp_method == ImpMethod::Prod
        && fis.agg_method == AggMethod::Sum
        && fis.num_sample_points == DEFAULT_SAMPLE_POINTS;
    let mut s = if v1 {
        let m = ModelJsonV1 {
            format: FORMAT.into(),
            version: 1,
            name: fis.name.clone(),
            kind: "sugeno".into(),
            and_method: and_name(fis.and_method).into(),
            or_method: or_name(fis.or_method).into(),
            imp_method: "prod".into(),
            agg_method: "sum".into(),
            defuzz_method: defuzz_name(fis.defuzz).into(),
            inputs: fis.inputs.iter().map(var_in).collect(),
            output: var_out(fis.output()),
            rules: fis
                .rules
                .iter()
                .map(|r| RuleJsonV1 {
                    antecedent: r.antecedent.clone(),
                    consequent: r.consequents[0].unsigned_abs() as usize,
                    weight: r.weight,
                    connective: connective_name(r.connective),
                })
                .collect(),
            provenance,
        };
        serde_json::to_string_pretty(&m).expect("model serializes")
    } else {
        let m = ModelJson {
            format: FORMAT.into(),
            version: 2,
            name: fis.name.clone(),
            kind: type_name(fis.kind).into(),
            and_method: Some(and_name(fis.and_method).into()),
            or_method: Some(or_name(fis.or_method).into()),
            imp_method: Some(imp_name(fis.imp_method).into()),
            agg_method: Some(agg_name(fis.agg_method).into()),
            defuzz_method: Some(defuzz_name(fis.defuzz).into()),
            num_sample_points: (fis.num_sample_points != DEFAULT_SAMPLE_POINTS)
                .then_some(fis.num_sample_points),
            inputs: fis.inputs.iter().map(var_in).collect(),
            outputs: fis.outputs.iter().map(var_out).collect(),
            rules: fis
                .rules
                .iter()
                .map(|r| RuleJson {
                    antecedent: r.antecedent.clone(),
                    consequent: Indices(serde_json::json!(r.consequents)),
                    weight: r.weight,
                    connective: connective_name(r.connective),
                })
                .collect(),
            provenance,
        };
        serde_json::to_string_pretty(&m).expect("model serializes")
    };
    s.push('\n');
    s
}

/// Reads a model JSON file.
pub fn read(path: &Path) -> Result<Model> {
    let text = crate::io::read_text(path)?;
    parse(path, &text)
}

/// What both versions hold, before the system is built.
struct Parts {
    name: String,
    kind: String,
    methods: [Option<String>; 5],
    num_sample_points: Option<usize>,
    inputs: Vec<VarJson>,
    /// (field path for messages, variable).
    outputs: Vec<(String, VarJson)>,
    rules: Vec<(Vec<i32>, Vec<i32>, f64, String)>,
    provenance: serde_json::Value,
}

/// Parses model JSON text (version 1 or 2); `path` is for messages.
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
    let parts = match v.get("version").and_then(|f| f.as_u64()) {
        Some(1) => {
            let m: ModelJsonV1 = crate::io::json::from_str(path, text)?;
            if m.kind != "sugeno" {
                return Err(Error::field(
                    path,
                    "type",
                    format!(
                        "`{}`: a version 1 model is a Sugeno system (write other types as version 2)",
                        clip(&m.kind)
                    ),
                ));
            }
            Parts {
                name: m.name,
                kind: m.kind,
                methods: [
                    Some(m.and_method),
                    Some(m.or_method),
                    Some(m.imp_method),
                    Some(m.agg_method),
                    Some(m.defuzz_method),
                ],
                num_sample_points: None,
                inputs: m.inputs,
                outputs: vec![("output".into(), m.output)],
                rules: m
                    .rules
                    .into_iter()
                    .map(|r| {
                        let c = i32::try_from(r.consequent).unwrap_or(i32::MAX);
                        (r.antecedent, vec![c], r.weight, r.connective)
                    })
                    .collect(),
                provenance: m.provenance,
            }
        }
        Some(2) => {
            let m: ModelJson = crate::io::json::from_str(path, text)?;
            Parts {
                name: m.name,
                kind: m.kind,
                methods: [
                    m.and_method,
                    m.or_method,
                    m.imp_method,
                    m.agg_method,
                    m.defuzz_method,
                ],
                num_sample_points: m.num_sample_points,
                inputs: m.inputs,
                outputs: m
                    .outputs
                    .into_iter()
                    .enumerate()
                    .map(|(j, o)| (format!("outputs[{j}]"), o))
                    .collect(),
                rules: m
                    .rules
                    .into_iter()
                    .enumerate()
                    .map(|(k, r)| {
                        Ok((
                            r.antecedent,
                            r.consequent.into_vec(path, k)?,
                            r.weight,
                            r.connective,
                        ))
                    })
                    .collect::<Result<_>>()?,
                provenance: m.provenance,
            }
        }
        Some(other) => {
            return Err(Error::field(
                path,
                "version",
                format!(
                "version {other} is not supported by this build (reads versions 1 and {VERSION})"
            ),
            ))
        }
        None => return Err(Error::field(path, "version", "missing or not an integer")),
    };
    build(path, parts)
}

fn build(path: &Path, m: Parts) -> Result<Model> {
    let kind = super::terms::fis_type(&m.kind).ok_or_else(|| {
        Error::field(
            path,
            "type",
            format!("`{}` is not supported (sugeno or mamdani)", clip(&m.kind)),
        )
    })?;
    let [and, or, imp, agg, defuzz] = &m.methods;
    let methods = parse_methods(
        kind,
        [
            and.as_deref(),
            or.as_deref(),
            imp.as_deref(),
            agg.as_deref(),
            defuzz.as_deref(),
        ],
    )
    .map_err(|(f, msg)| {
        let field = match f.as_str() {
            "AndMethod" => "and_method",
            "OrMethod" => "or_method",
            "ImpMethod" => "imp_method",
            "AggMethod" => "agg_method",
            _ => "defuzz_method",
        };
        Error::field(path, field, msg)
    })?;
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
    let mut outputs = Vec::with_capacity(m.outputs.len());
    for (at, o) in m.outputs {
        let mut omfs = Vec::with_capacity(o.mfs.len());
        for (j, mf) in o.mfs.into_iter().enumerate() {
            let c = make_consequent(kind, &mf.kind, &mf.params, n)
                .map_err(|msg| Error::field(path, format!("{at}.mfs[{j}]"), msg))?;
            omfs.push(OutputMf {
                name: mf.name,
                consequent: c,
            });
        }
        outputs.push(Output {
            name: o.name,
            range: o.range,
            mfs: omfs,
        });
    }
    let mut rules = Vec::with_capacity(m.rules.len());
    for (r, (antecedent, consequents, weight, connective)) in m.rules.into_iter().enumerate() {
        let connective = match connective.as_str() {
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
            antecedent,
            consequents,
            weight,
            connective,
        });
    }
    let fis = Fis {
        name: m.name,
        kind,
        inputs,
        outputs,
        rules,
        and_method: methods.and,
        or_method: methods.or,
        imp_method: methods.imp,
        agg_method: methods.agg,
        defuzz: methods.defuzz,
        num_sample_points: m.num_sample_points.unwrap_or(DEFAULT_SAMPLE_POINTS),
    }
    .check()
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
