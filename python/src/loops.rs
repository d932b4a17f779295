//! `_Loops`: the thesis's four loops (z, φ, θ, ψ → thrust and body torques) of a models
//! directory or a PID gains file, ticked from Python — what `anfis.rotorpy`'s controllers
//! fly in RotorPy. The loops are the core's own (`AnfisController`, `PdController`), the
//! same code our simulator and `verify` fly.

use std::path::Path;

use anfis_flight::control::{Filtering, PdController, PdSet};
use anfis_flight::quad::{Actuation, Controller, Measurement};
use anfis_tune::controllers::{AnfisController, AnfisState};
use anfis_tune::models::ControllerModels;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::errors::{guarded, to_py};

enum Inner {
    Anfis {
        models: Box<ControllerModels>,
        state: Option<Box<AnfisState>>,
    },
    Pd(Box<PdController>),
}

/// The loops, their sample time and whether `reset` has run.
#[pyclass(module = "anfis._anfis", name = "_Loops")]
pub struct Loops {
    inner: Inner,
    sample_time: f64,
}

fn measurement(t: f64, y: [f64; 4]) -> PyResult<Measurement> {
    if !(t.is_finite() && y.iter().all(|v| v.is_finite())) {
        return Err(PyValueError::new_err(format!(
            "state: not finite (t {t}, z {}, phi {}, theta {}, psi {})",
            y[0], y[1], y[2], y[3]
        )));
    }
    Ok(Measurement {
        t,
        z: y[0],
        euler: [y[1], y[2], y[3]],
    })
}

fn forces(a: Actuation) -> [f64; 4] {
    match a {
        Actuation::Forces(u) => u,
        Actuation::Rpm(_) => [f64::NAN; 4],
    }
}

impl Loops {
    fn with<T>(&mut self, f: impl FnOnce(&mut dyn Controller) -> T) -> T {
        match &mut self.inner {
            Inner::Pd(c) => f(&mut **c),
            Inner::Anfis { models, state } => {
                let m = &**models;
                let fis = [&m.altitude.fis, &m.axes[0], &m.axes[1], &m.axes[2]];
                let mut c = match state.take() {
                    Some(s) => AnfisController::resume(fis, *s),
                    None => m.controller([0.0; 4]),
                };
                let out = f(&mut c);
                *state = Some(Box::new(c.into_state()));
                out
            }
        }
    }
}

#[pymethods]
impl Loops {
    /// `_Loops.anfis(models, setpoint)`: DIR/altitude.json and DIR/attitude.json with their
    /// tuned structure and derivative filter.
    #[staticmethod]
    fn anfis(models: &str, setpoint: [f64; 4]) -> PyResult<Loops> {
        guarded(|| {
            let m = ControllerModels::load(Path::new(models)).map_err(to_py)?;
            let sample_time = m.filter.sample_time;
            let first = m.controller(setpoint).into_state();
            Ok(Loops {
                inner: Inner::Anfis {
                    models: Box::new(m),
                    state: Some(Box::new(first)),
                },
                sample_time,
            })
        })
    }

    /// `_Loops.pid(gains, weight, setpoint, models=None)`: a PID gains file with U₁'s
    /// feed-forward `weight` [N]; its derivative filter is the one the models in `models`
    /// were trained with (as `verify` flies the tuned PID), else the thesis's at 0.01 s.
    #[staticmethod]
    #[pyo3(signature = (gains, weight, setpoint, models = None))]
    fn pid(gains: &str, weight: f64, setpoint: [f64; 4], models: Option<&str>) -> PyResult<Loops> {
        guarded(|| {
            if !(weight.is_finite() && weight > 0.0) {
                return Err(PyValueError::new_err(format!(
                    "weight: must be a finite number > 0, got {weight}"
                )));
            }
            let path = Path::new(gains);
            let g: PdSet = anfis::io::json::read(path).map_err(to_py)?;
            g.check().map_err(|e| to_py(e.in_file(path)))?;
            let filtering = match models {
                Some(dir) => Filtering::from(
                    &ControllerModels::load(Path::new(dir))
                        .map_err(to_py)?
                        .filter,
                ),
                None => Filtering::THESIS,
            };
            Ok(Loops {
                inner: Inner::Pd(Box::new(PdController::for_weight(
                    weight, &g, &filtering, setpoint,
                ))),
                sample_time: filtering.sample_time,
            })
        })
    }

    /// The loops' sample time [s].
    #[getter]
    fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// Starts the filters (and clears the integrals) at measurement (z, φ, θ, ψ).
    fn reset(&mut self, t: f64, y: [f64; 4]) -> PyResult<()> {
        guarded(|| {
            let m = measurement(t, y)?;
            self.with(|c| c.reset(&m));
            Ok(())
        })
    }

    /// One tick: (thrust [N], τφ, τθ, τψ [N·m]) for measurement (z, φ, θ, ψ).
    fn step(&mut self, t: f64, y: [f64; 4]) -> PyResult<[f64; 4]> {
        guarded(|| {
            let m = measurement(t, y)?;
            Ok(forces(self.with(|c| c.step(&m)).actuation))
        })
    }
}
