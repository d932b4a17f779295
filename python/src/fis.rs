//! `anfis.Fis`: a checked fuzzy inference system with what the core knows of it — its
//! training provenance, and the file it was last read from or written to (which the
//! generated headers name).

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anfis::fis::{Evaluator, Fis};
use anfis::format::model::Provenance;
use anfis::train::{Choice, LinearCheck};
use anfis_codegen::{Options, Source};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyType};

use crate::describe;
use crate::errors::{firmware_to_py, guarded, to_py};

/// Rows per evaluation task: below two tasks' worth a batch runs on the calling thread.
const EVAL_CHUNK: usize = 4096;

/// The largest `gensurf` grid per side: 2,000² evaluations, 32 MB per array.
const MAX_GENSURF_GRID: usize = 2000;

/// A fuzzy inference system (Sugeno or Mamdani, any number of inputs and outputs), as
/// MATLAB's Fuzzy Logic Toolbox holds it.
///
/// >>> import anfis
/// >>> fis = anfis.read("tests/data/tipper.fis")
/// >>> fis.type, [i["name"] for i in fis.inputs], len(fis.rules)
/// ('mamdani', ['service', 'food'], 3)
/// >>> round(float(fis.evalfis([[1.0, 2.0]])[0]), 4)
/// 5.5586
#[pyclass(name = "Fis", module = "anfis", frozen)]
pub struct PyFis {
    pub(crate) fis: Fis,
    pub(crate) provenance: Option<Provenance>,
    /// The file last read or written (name and SHA-256), for generated headers.
    pub(crate) source: Mutex<Option<Source>>,
    /// For a system `anfis.train` returned: the structure trained and why, and the
    /// comparison with a linear fit (the provenance keeps them only when held out).
    pub(crate) fit: Option<(Option<Choice>, LinearCheck)>,
}

impl PyFis {
    pub(crate) fn new(fis: Fis, provenance: Option<Provenance>, source: Option<Source>) -> Self {
        PyFis {
            fis,
            provenance,
            source: Mutex::new(source),
            fit: None,
        }
    }

    /// A system `anfis.train` returned, with what its training decided.
    pub(crate) fn trained(
        fis: Fis,
        provenance: Provenance,
        choice: Option<Choice>,
        linear: LinearCheck,
    ) -> Self {
        PyFis {
            fit: Some((choice, linear)),
            ..PyFis::new(fis, Some(provenance), None)
        }
    }

    /// The name a provenance records for this system as a starting point: the file it
    /// came from, else its own name.
    pub(crate) fn source_name(&self) -> String {
        match self.source.lock().map(|s| s.clone()) {
            Ok(Some(s)) => s.file,
            _ => format!("<Fis {}>", self.fis.name),
        }
    }

    fn json(&self) -> String {
        anfis::format::model::to_json(&self.fis, self.provenance.as_ref())
    }

    /// The model file a generated header names: the one last read or written, else the
    /// JSON `write` would produce, as `NAME.json`.
    fn source(&self) -> Source {
        let known = self.source.lock().map(|s| s.clone()).unwrap_or(None);
        known.unwrap_or_else(|| Source {
            file: format!("{}.json", self.fis.name),
            sha256: anfis::io::sha256_hex(self.json().as_bytes()),
        })
    }

    pub(crate) fn remember(&self, path: &Path, bytes: &[u8]) {
        if let Ok(mut s) = self.source.lock() {
            *s = Some(Source {
                file: path
                    .file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                sha256: anfis::io::sha256_hex(bytes),
            });
        }
    }
}

/// What a pickled system holds: its model JSON and, for one `anfis.train` returned, the
/// JSON of what its training decided.
type Pickled = (String, Option<String>);

/// The text of `fis` in the format `path`'s extension names.
fn text_for(path: &Path, fis: &Fis, provenance: Option<&Provenance>) -> anfis::Result<String> {
    use anfis::format::Format;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let format =
        match ext.as_str() {
            "json" => Format::Json,
            "fis" => Format::Fis,
            "fll" => Format::Fll,
            "fcl" => {
                return Err(anfis::Error::file(
                    path,
                    None,
                    "FCL is read, not written, by anfis: write .fis, .json or .fll",
                ))
            }
            _ => return Err(anfis::Error::file(
                path,
                None,
                "unknown extension: write .fis (MATLAB), .json (anfis model) or .fll (fuzzylite)",
            )),
        };
    format.write(fis, provenance)
}

/// Evaluates `rows` (row-major, `n` inputs) into one row of `m` outputs each, in
/// parallel over fixed chunks of rows; every row is independent, so the result does not
/// depend on the thread count.
fn evaluate(fis: &Fis, rows: &[f64], n: usize, m: usize) -> Vec<f64> {
    let count = rows.len() / n.max(1);
    let parts = anfis::par::map_chunks(count, EVAL_CHUNK, |_, r| {
        let mut ev = Evaluator::new(fis);
        let mut out = vec![0.0; r.len() * m];
        ev.eval_batch_all(&rows[r.start * n..r.end * n], &mut out);
        out
    });
    parts.concat()
}

#[pymethods]
impl PyFis {
    /// The system's name.
    #[getter]
    fn name(&self) -> &str {
        &self.fis.name
    }

    /// `"sugeno"` or `"mamdani"`.
    #[getter]
    fn r#type(&self) -> &'static str {
        describe::type_name(&self.fis)
    }

    /// Per input: `{"name", "range": (lo, hi), "mfs": [{"name", "type", "params"}]}`,
    /// MF types by MATLAB's names (`gbellmf`, …) with MATLAB's parameter order.
    #[getter]
    fn inputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        describe::inputs(py, &self.fis)
    }

    /// Per output, as `inputs`; a Sugeno output MF's type is `linear` (params p₁ … pₙ r)
    /// or `constant`.
    #[getter]
    fn outputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        describe::outputs(py, &self.fis)
    }

    /// MATLAB's rule list: per rule `{"antecedent", "consequent", "weight",
    /// "connective"}` with 1-based MF indices (0 none, negative NOT).
    #[getter]
    fn rules<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        describe::rules(py, &self.fis)
    }

    /// How the system was trained (`None` for one made elsewhere): per-epoch
    /// `train_rmse`, `validation_rmse`, `step_size`, and `best_epoch`, `best_train_rmse`,
    /// `best_validation_rmse`, `selected_by`; `structure` (what was trained and why, as
    /// `anfis train --json` says) and `linear` (its RMSE beside a linear fit's, and where
    /// both were measured) when known.
    #[getter]
    fn training<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(p) = self.provenance.as_ref() else {
            return Ok(None);
        };
        let d = describe::training(py, p)?;
        let (choice, linear) = match &self.fit {
            Some((c, l)) => (c.as_ref(), Some(l)),
            None => (p.structure.as_ref(), p.linear.as_ref()),
        };
        if let Some(c) = choice {
            d.set_item(
                "structure",
                describe::json_value(py, serde_json::to_string(c))?,
            )?;
        }
        if let Some(l) = linear {
            d.set_item(
                "linear",
                describe::json_value(py, serde_json::to_string(l))?,
            )?;
        }
        Ok(Some(d))
    }

    /// MATLAB `evalfis`: `X` of shape (n, d) (or one row of d values), any real dtype;
    /// returns shape (n,) for one output, (n, k) for k outputs. Runs without the GIL, in
    /// parallel for large n; the same numbers whatever the thread count.
    ///
    /// >>> import anfis
    /// >>> anfis.read("tests/data/tipper.fis").evalfis([[1.0, 2.0], [5.0, 5.0]]).shape
    /// (2,)
    #[pyo3(signature = (x, /))]
    fn evalfis<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let x = crate::arrays::matrix(py, "X", x, Some(self.fis.n_inputs()))?;
        let (n, d) = (x.shape()[0], x.shape()[1]);
        let m = self.fis.n_outputs();
        let rows = x.as_slice()?;
        let fis = &self.fis;
        let out = py.detach(|| guarded(|| Ok(evaluate(fis, rows, d, m))))?;
        if m == 1 {
            Ok(out.into_pyarray(py).into_any())
        } else {
            let a = Array2::from_shape_vec((n, m), out)
                .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
            Ok(a.into_pyarray(py).into_any())
        }
    }

    /// MATLAB `[X, Y, Z] = gensurf(fis)`: the first output over an `n` × `n` grid of the
    /// first two inputs' ranges, every other input at the midpoint of its range (MATLAB's
    /// default reference inputs); three arrays of shape (n, n), rows along the second
    /// input as `meshgrid` lays them out. `n` defaults to 15, MATLAB's grid (and the Octave
    /// fuzzy-logic-toolkit's `gensurf`, `grids = [15 15]`).
    ///
    /// >>> import anfis
    /// >>> X, Y, Z = anfis.read("tests/data/tipper.fis").gensurf(n=3)
    /// >>> X.shape, float(X[0, 2]), float(Y[2, 0])
    /// ((3, 3), 10.0, 10.0)
    #[pyo3(signature = (n = 15))]
    #[allow(clippy::type_complexity)]
    fn gensurf<'py>(
        &self,
        py: Python<'py>,
        n: usize,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        if !(2..=MAX_GENSURF_GRID).contains(&n) {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "n: {n} grid points; expected 2 to {MAX_GENSURF_GRID}"
            )));
        }
        let fis = &self.fis;
        let surface = py.detach(|| guarded(|| Ok(anfis::fis::gensurf(fis, n))))?;
        let Some(s) = surface else {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "gensurf needs two inputs or more; the system has {}",
                fis.n_inputs()
            )));
        };
        let grid =
            |f: &dyn Fn(usize, usize) -> f64| Array2::from_shape_fn((n, n), |(j, i)| f(j, i));
        let x = grid(&|_, i| s.xs[i]).into_pyarray(py).into_any();
        let y = grid(&|j, _| s.ys[j]).into_pyarray(py).into_any();
        let z = grid(&|j, i| s.z[j * n + i]).into_pyarray(py).into_any();
        Ok((x, y, z))
    }

    /// Writes the system by `path`'s extension: `.fis` (MATLAB), `.json` (anfis model,
    /// with the training provenance) or `.fll` (fuzzylite); atomically.
    fn write(&self, path: PathBuf) -> PyResult<()> {
        guarded(|| {
            let text = text_for(&path, &self.fis, self.provenance.as_ref()).map_err(to_py)?;
            anfis::io::write_atomic(&path, text.as_bytes()).map_err(to_py)?;
            self.remember(&path, text.as_bytes());
            Ok(())
        })
    }

    /// The anfis model JSON of the system (what `write("x.json")` writes).
    fn to_json(&self) -> String {
        self.json()
    }

    /// Generates firmware sources into `out_dir`, exactly as `anfis codegen`: `lang` `c`
    /// or `rust`, `variant` `eval` or `lut` (a table of `lut_size` points per input — one
    /// int for all, or one per input — or the smallest meeting `lut_error`, else the
    /// default), `precision` `f32` or `q15` (lut only). Returns the dict `anfis codegen
    /// --json` prints; `cortex_m4f` is always `None` here (those figures need the ARM
    /// toolchain and QEMU, which only the CLI drives). The header names the file the
    /// system was last read from or written to, else `NAME.json` as `write` would make it.
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (out_dir, *, lang = "c", variant = "eval", name = None, lut_size = None, lut_error = None, precision = "f32"))]
    fn codegen<'py>(
        &self,
        py: Python<'py>,
        out_dir: PathBuf,
        lang: &str,
        variant: &str,
        name: Option<String>,
        lut_size: Option<&Bound<'py, PyAny>>,
        lut_error: Option<f64>,
        precision: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let lang = match lang {
            "c" => anfis_codegen::Lang::C,
            "rust" => anfis_codegen::Lang::Rust,
            other => {
                return Err(to_py(anfis::Error::at(
                    "lang",
                    format!("`{}`: expected c or rust", anfis::error::clip(other)),
                )))
            }
        };
        let lut_size = lut_size
            .map(|s| crate::arrays::counts("lut_size", s, self.fis.n_inputs()))
            .transpose()?;
        let variant =
            anfis_firmware::variant_of(variant, precision, lut_size, lut_error).map_err(to_py)?;
        let src = self.source();
        let label = PathBuf::from(&src.file);
        let opts = Options {
            lang,
            variant,
            // `anfis codegen`'s default: the system's name made a C identifier.
            name: name.unwrap_or_else(|| anfis_codegen::names::c_identifier(&self.fis.name)),
            controller: None,
        };
        let fis = &self.fis;
        let (generated, paths) = py.detach(|| {
            guarded(|| {
                anfis_firmware::generate_with_source(&label, &src, fis, &opts, &out_dir)
                    .map_err(firmware_to_py)
            })
        })?;
        let s = anfis_firmware::CodegenSummary::new(&opts, &generated, paths);
        let text = serde_json::to_string(&s)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// Rebuilds a system from its model JSON and, for one `anfis.train` returned, the
    /// JSON of what its training decided (what pickling stores).
    #[classmethod]
    #[pyo3(signature = (text, fit = None))]
    fn _from_json(_cls: &Bound<'_, PyType>, text: &str, fit: Option<&str>) -> PyResult<PyFis> {
        guarded(|| {
            let m = anfis::format::model::parse(Path::new("<pickle>"), text).map_err(to_py)?;
            let fit = fit
                .map(serde_json::from_str::<(Option<Choice>, LinearCheck)>)
                .transpose()
                .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("<pickle>: {e}")))?;
            Ok(PyFis {
                fit,
                ..PyFis::new(m.fis, m.provenance, None)
            })
        })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Pickled)> {
        let f = slf.get_type().getattr("_from_json")?;
        let me = slf.get();
        let fit = me
            .fit
            .as_ref()
            .map(serde_json::to_string)
            .transpose()
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
        Ok((f, (me.json(), fit)))
    }

    fn __repr__(&self) -> String {
        describe::summary(&self.fis)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyFis>()
            .is_ok_and(|o| o.get().fis == self.fis && o.get().provenance == self.provenance)
    }
}
