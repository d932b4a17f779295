//! Python values in, checked: array-likes as contiguous float64 numpy arrays (any real
//! dtype accepted, others refused naming the argument), and counts given as one int or
//! one per input.

use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

fn bad(field: &str, message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{field}: {message}"))
}

/// `x` as a C-contiguous float64 array; bool, int, unsigned and float dtypes convert,
/// anything else (strings, objects, complex) is refused.
fn float_array<'py>(
    py: Python<'py>,
    field: &str,
    x: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let a = np
        .call_method1("asarray", (x,))
        .map_err(|e| bad(field, format!("not an array of numbers ({e})")))?;
    let dtype = a.getattr("dtype")?;
    let kind: String = dtype.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u" | "b") {
        return Err(bad(
            field,
            format!("dtype {dtype} is not a real number type"),
        ));
    }
    np.call_method1("ascontiguousarray", (a, "float64"))
}

/// A (rows, columns) matrix. With `cols` (a system's inputs, checked) a vector is one row
/// of values, or a column for a one-input system, as MATLAB's `evalfis` reads it;
/// without (training data) it must be 2-D.
pub fn matrix<'py>(
    py: Python<'py>,
    field: &str,
    x: &Bound<'py, PyAny>,
    cols: Option<usize>,
) -> PyResult<PyReadonlyArray2<'py, f64>> {
    let a = float_array(py, field, x)?;
    let ndim: usize = a.getattr("ndim")?.extract()?;
    let a = match ndim {
        1 if cols == Some(1) => a.call_method1("reshape", (-1, 1))?,
        1 if cols.is_some() => a.call_method1("reshape", (1, -1))?,
        2 => a,
        _ => {
            return Err(bad(
                field,
                format!("expected a 2-D array (rows, inputs), got {ndim} dimensions"),
            ))
        }
    };
    let a: PyReadonlyArray2<f64> = a.extract()?;
    if let Some(c) = cols {
        let d = a.shape()[1];
        if d != c {
            return Err(bad(
                field,
                format!("has {d} columns, the system has {c} inputs"),
            ));
        }
    }
    Ok(a)
}

/// A vector of targets: shape (n,) or (n, 1).
pub fn vector<'py>(
    py: Python<'py>,
    field: &str,
    y: &Bound<'py, PyAny>,
) -> PyResult<PyReadonlyArray1<'py, f64>> {
    let a = float_array(py, field, y)?;
    let shape: Vec<usize> = a.getattr("shape")?.extract()?;
    let a = match shape[..] {
        [_] => a,
        [_, 1] => a.call_method0("ravel")?,
        _ => {
            return Err(bad(
                field,
                format!("expected shape (n,) or (n, 1), got {shape:?}"),
            ))
        }
    };
    a.extract()
}

/// One non-negative count for all `n` inputs, or a sequence of them (its length is the
/// core's to check).
pub fn counts(field: &str, v: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<usize>> {
    let each: Vec<i64> = match v.extract::<i64>() {
        Ok(one) => vec![one; n],
        Err(_) => v
            .extract::<Vec<i64>>()
            .map_err(|_| bad(field, "expected an int or a sequence of ints"))?,
    };
    each.iter()
        .map(|&c| usize::try_from(c).map_err(|_| bad(field, format!("{c} is negative"))))
        .collect()
}
