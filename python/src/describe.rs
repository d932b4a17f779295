//! A system's parts as plain Python values (lists and dicts of str, float, int): what
//! `Fis.inputs`, `Fis.outputs`, `Fis.rules` and `Fis.training` return and `repr` shows.

use anfis::fis::{Connective, Consequent, Fis, FisType};
use anfis::format::model::Provenance;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// MATLAB's name of a system type.
pub fn type_name(fis: &Fis) -> &'static str {
    match fis.kind {
        FisType::Sugeno => "sugeno",
        FisType::Mamdani => "mamdani",
    }
}

/// The family and parameters of an output MF: `linear`/`constant` for Sugeno, the
/// set's family for Mamdani.
pub fn consequent(c: &Consequent) -> (&'static str, Vec<f64>) {
    match c {
        Consequent::Linear(p) => ("linear", p.clone()),
        Consequent::Constant(v) => ("constant", vec![*v]),
        Consequent::Set(m) => (m.kind.name(), m.params().to_vec()),
    }
}

fn mf<'py>(
    py: Python<'py>,
    name: &str,
    family: &str,
    params: &[f64],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", name)?;
    d.set_item("type", family)?;
    d.set_item("params", params.to_vec())?;
    Ok(d)
}

fn variable<'py>(
    py: Python<'py>,
    name: &str,
    range: [f64; 2],
    mfs: Vec<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", name)?;
    d.set_item("range", (range[0], range[1]))?;
    d.set_item("mfs", PyList::new(py, mfs)?)?;
    Ok(d)
}

/// `[{"name", "range": (lo, hi), "mfs": [{"name", "type", "params"}]}]` per input.
pub fn inputs<'py>(py: Python<'py>, fis: &Fis) -> PyResult<Bound<'py, PyList>> {
    let items = fis
        .inputs
        .iter()
        .map(|i| {
            let mfs = i
                .mfs
                .iter()
                .map(|m| mf(py, &m.name, m.mf.kind.name(), m.mf.params()))
                .collect::<PyResult<Vec<_>>>()?;
            variable(py, &i.name, i.range, mfs)
        })
        .collect::<PyResult<Vec<_>>>()?;
    PyList::new(py, items)
}

/// The same per output; an output MF's type is `linear`, `constant` or a set's family.
pub fn outputs<'py>(py: Python<'py>, fis: &Fis) -> PyResult<Bound<'py, PyList>> {
    let items = fis
        .outputs
        .iter()
        .map(|o| {
            let mfs = o
                .mfs
                .iter()
                .map(|m| {
                    let (family, params) = consequent(&m.consequent);
                    mf(py, &m.name, family, &params)
                })
                .collect::<PyResult<Vec<_>>>()?;
            variable(py, &o.name, o.range, mfs)
        })
        .collect::<PyResult<Vec<_>>>()?;
    PyList::new(py, items)
}

/// MATLAB's rule list as dicts: `antecedent` and `consequent` hold 1-based MF indices (0
/// for none, negative for NOT), with `weight` and `connective` (`and`/`or`).
pub fn rules<'py>(py: Python<'py>, fis: &Fis) -> PyResult<Bound<'py, PyList>> {
    let items = fis
        .rules
        .iter()
        .map(|r| {
            let d = PyDict::new(py);
            d.set_item("antecedent", r.antecedent.clone())?;
            d.set_item("consequent", r.consequents.clone())?;
            d.set_item("weight", r.weight)?;
            d.set_item(
                "connective",
                match r.connective {
                    Connective::And => "and",
                    Connective::Or => "or",
                },
            )?;
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    PyList::new(py, items)
}

/// The training record of a provenance: `train_rmse`, `validation_rmse` (or `None`) and
/// `step_size` per epoch, `best_epoch` (1-based), `best_train_rmse`,
/// `best_validation_rmse`, `selected_by` — the figures `anfis train --json` prints.
pub fn training<'py>(py: Python<'py>, p: &Provenance) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("epochs", p.epochs.len())?;
    d.set_item(
        "train_rmse",
        p.epochs.iter().map(|e| e.train_rmse).collect::<Vec<_>>(),
    )?;
    let val: Option<Vec<f64>> = p.epochs.iter().map(|e| e.validation_rmse).collect();
    d.set_item("validation_rmse", val)?;
    d.set_item(
        "step_size",
        p.epochs.iter().map(|e| e.step_size).collect::<Vec<_>>(),
    )?;
    d.set_item("best_epoch", p.best_epoch)?;
    d.set_item("best_train_rmse", p.best_train_rmse)?;
    d.set_item("best_validation_rmse", p.best_validation_rmse)?;
    d.set_item(
        "selected_by",
        match p.selected_by {
            anfis::train::Select::Validation => "validation",
            _ => "train",
        },
    )?;
    Ok(d)
}

/// One line a user can read: name, type, inputs with their MF counts and families,
/// outputs, rules.
pub fn summary(fis: &Fis) -> String {
    let families = |mfs: Vec<&str>| {
        let first = mfs.first().copied().unwrap_or("none");
        if mfs.iter().all(|f| *f == first) {
            format!("{} {first}", mfs.len())
        } else {
            format!("{} mixed", mfs.len())
        }
    };
    let ins: Vec<String> = fis
        .inputs
        .iter()
        .map(|i| {
            let f = families(i.mfs.iter().map(|m| m.mf.kind.name()).collect());
            format!("{} [{f}]", i.name)
        })
        .collect();
    let outs: Vec<String> = fis
        .outputs
        .iter()
        .map(|o| {
            let f = families(o.mfs.iter().map(|m| consequent(&m.consequent).0).collect());
            format!("{} [{f}]", o.name)
        })
        .collect();
    format!(
        "<anfis.Fis {:?}: {}, inputs {}; outputs {}; {} rules>",
        fis.name,
        type_name(fis),
        ins.join(", "),
        outs.join(", "),
        fis.rules.len()
    )
}

/// A record's JSON (`serde_json::to_string`) as the Python object `json.loads` makes of it.
pub fn json_value(py: Python<'_>, json: serde_json::Result<String>) -> PyResult<Bound<'_, PyAny>> {
    let text = json.map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}
