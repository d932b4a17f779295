//! The core's errors as Python exceptions, and the guard that keeps a Rust panic from
//! unwinding into the interpreter.
//!
//! Bad input (`anfis::Error::Input`, a numerical failure the data caused) is a
//! `ValueError` with the core's message; a file the system cannot read or write is an
//! `OSError` carrying the errno (so Python raises `FileNotFoundError`, `PermissionError`,
//! …); a panic — a bug, never the user's input — is a `RuntimeError`.

use std::panic::{catch_unwind, AssertUnwindSafe};

use anfis::error::Origin;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

/// The Python spelling of a place the core names: a flag `--lut-size` is the keyword
/// argument `lut_size`; `renames` maps the core's field names to the binding's.
fn origin_text(origin: &Origin, renames: &[(&str, &str)]) -> String {
    let rename = |f: &str| {
        renames
            .iter()
            .find(|(core, _)| *core == f)
            .map_or(f.to_string(), |(_, py)| py.to_string())
    };
    match origin {
        Origin::Flag(f) => rename(&f.trim_start_matches('-').replace('-', "_")),
        Origin::Field(f) => rename(f),
        other => other.to_string(),
    }
}

/// `e` as the exception a Python caller expects; `renames` as in [`origin_text`].
pub fn to_py_renamed(e: anfis::Error, renames: &[(&str, &str)]) -> PyErr {
    match e {
        anfis::Error::Input { origin, message } => {
            PyValueError::new_err(format!("{}: {message}", origin_text(&origin, renames)))
        }
        anfis::Error::Io { path, error } => {
            // OSError(errno, strerror, filename): Python picks the subclass by errno
            // (FileNotFoundError, PermissionError, …) and prints the path itself.
            match error.raw_os_error() {
                Some(code) => {
                    PyOSError::new_err((code, error.to_string(), path.display().to_string()))
                }
                None => PyOSError::new_err(format!("{}: {error}", path.display())),
            }
        }
        anfis::Error::Numeric(m) => PyValueError::new_err(format!(
            "training failed: {m} (look for constant or duplicated columns, or values of extreme magnitude)"
        )),
        anfis::Error::Lost(m) => PyRuntimeError::new_err(format!("flight {m}")),
    }
}

/// `e` as a Python exception.
pub fn to_py(e: anfis::Error) -> PyErr {
    to_py_renamed(e, &[])
}

/// A firmware-bridge error as a Python exception: the generator's refusal of a system or
/// request is a `ValueError`.
pub fn firmware_to_py(e: anfis_firmware::Error) -> PyErr {
    match e {
        anfis_firmware::Error::Core(e) => to_py(e),
        other => PyValueError::new_err(other.to_string()),
    }
}

/// Runs `f`, turning a panic into a `RuntimeError` instead of letting it unwind across
/// the FFI boundary.
pub fn guarded<T>(f: impl FnOnce() -> Result<T, PyErr>) -> Result<T, PyErr> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let why = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(PyRuntimeError::new_err(format!(
                "internal error in anfis (a bug; please report it): {why}"
            )))
        }
    }
}
