//! `anfis.train` and `anfis.read`: data in memory trained exactly as `anfis train` trains
//! a CSV (the same `anfis::job::fit`), and systems read from any format the CLI reads.

use std::path::PathBuf;

use anfis::format::model::DataRef;
use anfis::train::{Dataset, Method, Order, PerInput, Structure, TrainOptions, TrainSpec};
use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{counts, matrix, vector};
use crate::errors::{guarded, to_py, to_py_renamed};
use crate::fis::PyFis;

/// The binding's names for the core's option fields (the keyword arguments).
const RENAMES: [(&str, &str); 3] = [
    ("decrease_rate", "step_decrease"),
    ("increase_rate", "step_increase"),
    ("init_model", "init"),
];

/// `anfis train`'s defaults, read from the core's one owner of them
/// (`TrainSpec::default()`, i.e. `TrainOptions::MATLAB` and genfis1's 5 gbellmf).
pub fn defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let s = TrainSpec::default();
    let o = &s.options;
    let d = PyDict::new(py);
    d.set_item("structure", name_of(&Structure::ALL, s.structure))?;
    match &s.mfs {
        Some(PerInput::All(m)) => d.set_item("mfs", m)?,
        Some(PerInput::Each(v)) => d.set_item("mfs", v.clone())?,
        None => d.set_item("mfs", py.None())?,
    }
    d.set_item("radius", s.radius)?;
    d.set_item("clusters", s.clusters)?;
    match &s.mf_type {
        PerInput::All(m) => d.set_item("mf_type", m)?,
        PerInput::Each(v) => d.set_item("mf_type", v.clone())?,
    }
    d.set_item("order", name_of(&Order::ALL, s.order))?;
    d.set_item("epochs", o.epochs)?;
    d.set_item("error_goal", o.error_goal)?;
    d.set_item("step_size", o.step_size)?;
    d.set_item("step_decrease", o.decrease_rate)?;
    d.set_item("step_increase", o.increase_rate)?;
    d.set_item("method", name_of(&Method::ALL, o.method))?;
    d.set_item("ridge", o.ridge)?;
    Ok(d)
}

fn name_of<T: PartialEq + Copy>(all: &[(T, &'static str)], v: T) -> &'static str {
    all.iter().find(|(k, _)| *k == v).map_or("", |(_, n)| n)
}

fn parse_name<T: Copy>(field: &str, all: &[(T, &'static str)], text: &str) -> anfis::Result<T> {
    all.iter()
        .find(|(_, n)| *n == text)
        .map(|(k, _)| *k)
        .ok_or_else(|| {
            let names: Vec<&str> = all.iter().map(|(_, n)| *n).collect();
            anfis::Error::at(
                field,
                format!(
                    "`{}`: expected {}",
                    anfis::error::clip(text),
                    names.join(" or ")
                ),
            )
        })
}

/// Rows of `x` with targets `y` as a training set named like genfis1's defaults; every
/// value must be finite (the CSV reader's rule), named by row and column.
fn dataset(
    field: &str,
    x: &[f64],
    d: usize,
    y: &[f64],
    names: &[String],
    target: &str,
) -> anfis::Result<Dataset> {
    let rows = y.len();
    if d == 0 || x.len() != rows * d {
        return Err(anfis::Error::at(
            field,
            format!(
                "X has {} rows, y has {rows}",
                x.len().checked_div(d).unwrap_or(0)
            ),
        ));
    }
    if rows == 0 {
        return Err(anfis::Error::at(field, "has no rows"));
    }
    if let Some(k) = x.iter().position(|v| !v.is_finite()) {
        return Err(anfis::Error::at(
            field,
            format!(
                "row {}, column {} is {}: training data must be finite",
                k / d,
                k % d,
                x[k]
            ),
        ));
    }
    if let Some(k) = y.iter().position(|v| !v.is_finite()) {
        return Err(anfis::Error::at(
            if field == "X" { "y" } else { field },
            format!("row {k} is {}: training data must be finite", y[k]),
        ));
    }
    Ok(Dataset {
        n_inputs: d,
        names: names.to_vec(),
        target: target.to_string(),
        x: x.to_vec(),
        y: y.to_vec(),
    })
}

/// The data's identity in the provenance: no file, so the SHA-256 of the rows as
/// little-endian float64 (inputs then target, row by row).
fn data_ref(d: &Dataset) -> DataRef {
    let mut bytes = Vec::with_capacity(d.x.len() * 8 + d.y.len() * 8);
    for j in 0..d.rows() {
        for v in d.row(j) {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        bytes.extend_from_slice(&d.y[j].to_le_bytes());
    }
    DataRef {
        file: "<array>".into(),
        rows: d.rows(),
        sha256: anfis::io::sha256_hex(&bytes),
    }
}

/// The core of `anfis.train` (the Python wrapper supplies the defaults and names).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (x, y, *, names, target, name, structure, mfs, mf_type, order, radius, clusters, epochs, error_goal, step_size, step_decrease, step_increase, method, ridge, validation, init))]
pub fn _train<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    y: &Bound<'py, PyAny>,
    names: Vec<String>,
    target: String,
    name: String,
    structure: &str,
    mfs: &Bound<'py, PyAny>,
    mf_type: Vec<String>,
    order: &str,
    radius: Option<f64>,
    clusters: Option<i64>,
    epochs: i64,
    error_goal: f64,
    step_size: f64,
    step_decrease: f64,
    step_increase: f64,
    method: &str,
    ridge: f64,
    validation: Option<(Bound<'py, PyAny>, Bound<'py, PyAny>)>,
    init: Option<PyRef<'py, PyFis>>,
) -> PyResult<PyFis> {
    let err = |e| to_py_renamed(e, &RENAMES);
    let xa = matrix(py, "X", x, None)?;
    let d = xa.shape()[1];
    let ya = vector(py, "y", y)?;
    // The wrapper names the inputs when it can see their count; else MATLAB's defaults.
    let names = if names.len() == d {
        names
    } else {
        (1..=d).map(|i| format!("input{i}")).collect()
    };
    let data = dataset("X", xa.as_slice()?, d, ya.as_slice()?, &names, &target).map_err(err)?;
    let val = match &validation {
        Some((xv, yv)) => {
            let xv = matrix(py, "validation", xv, Some(d))?;
            let yv = vector(py, "validation", yv)?;
            Some(
                dataset(
                    "validation",
                    xv.as_slice()?,
                    d,
                    yv.as_slice()?,
                    &names,
                    &target,
                )
                .map_err(err)?,
            )
        }
        None => None,
    };
    let mfs = if mfs.is_none() {
        None
    } else {
        Some(PerInput::Each(counts("mfs", mfs, 1)?))
    };
    let spec = TrainSpec {
        structure: parse_name("structure", &Structure::ALL, structure).map_err(err)?,
        mfs,
        mf_type: PerInput::Each(mf_type),
        order: parse_name("order", &Order::ALL, order).map_err(err)?,
        radius,
        // A negative count is out of range as 0 is: the core says what the range is.
        clusters: clusters.map(|k| usize::try_from(k).unwrap_or(0)),
        options: TrainOptions {
            // A negative count is out of range as 0 is: the core says what the range is.
            epochs: usize::try_from(epochs).unwrap_or(0),
            error_goal,
            step_size,
            decrease_rate: step_decrease,
            increase_rate: step_increase,
            method: parse_name("method", &Method::ALL, method).map_err(err)?,
            ridge,
            select: anfis::train::Select::Auto,
        },
    };
    let checked = match &init {
        Some(_) => spec.check_for_init(),
        None => spec.check(d),
    }
    .map_err(err)?;
    let start = init.as_ref().map(|f| f.fis.clone());
    let init_name = init.as_ref().map(|f| f.source_name());
    let fitted = py.detach(|| {
        guarded(|| anfis::job::fit(&data, val.as_ref(), start, &checked, &mut |_| {}).map_err(err))
    })?;
    let mut fis = fitted.result.fis.clone();
    fis.name = name;
    fis.validate().map_err(err)?;
    let provenance = anfis::job::provenance(
        data_ref(&data),
        val.as_ref().map(data_ref),
        init_name,
        &fitted,
    );
    if fitted.linear.worse() {
        warn(py, &fitted.linear.warning())?;
    }
    Ok(PyFis::trained(
        fis,
        provenance,
        fitted.choice,
        fitted.linear,
    ))
}

/// A `UserWarning` with `text`.
fn warn(py: Python<'_>, text: &str) -> PyResult<()> {
    PyErr::warn(
        py,
        &py.get_type::<pyo3::exceptions::PyUserWarning>(),
        &std::ffi::CString::new(text).unwrap_or_default(),
        1,
    )
}

/// `anfis.read(path, axis=None)`: a `.fis`, model `.json`, `.fll` or `.fcl` file (by
/// extension, else by content); `axis` picks an attitude loop of a model whose tuning
/// gave each loop its own gains, as `anfis eval --axis`. What the reader noticed but did
/// not refuse is a `UserWarning`.
#[pyfunction]
#[pyo3(signature = (path, *, axis = None))]
pub fn read(py: Python<'_>, path: PathBuf, axis: Option<&str>) -> PyResult<PyFis> {
    let axis = axis
        .map(|a| parse_name("axis", &anfis::Axis::ATTITUDE_NAMED, a).map_err(to_py))
        .transpose()?;
    let (model, fis, bytes) = guarded(|| {
        let model = anfis::format::read_model(&path).map_err(to_py)?;
        let fis = anfis_firmware::axis_model(&model, &path, axis)
            .map_err(crate::errors::firmware_to_py)?;
        let bytes = anfis::io::read_bytes(&path).map_err(to_py)?;
        Ok((model, fis, bytes))
    })?;
    for w in &model.warnings {
        warn(py, &format!("{}: {w}", path.display()))?;
    }
    let provenance = if axis.is_some() {
        None
    } else {
        model.provenance
    };
    let f = PyFis::new(fis, provenance, None);
    f.remember(&path, &bytes);
    Ok(f)
}
