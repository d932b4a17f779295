//! A controller made of per-axis step functions, e.g. the generated firmware's
//! `<name>_step` called through FFI: U_k = step(k, setpoint_k, measurement_k).

use crate::control::ErrorSignals;
use crate::quad::{Actuation, Command, Controller, Measurement};

/// Per-axis step functions with their own state (axis 0 = z, 1–3 = φ, θ, ψ).
pub trait AxisSteps {
    /// Restarts every axis's state.
    fn reset(&mut self);
    /// U for `axis` at this tick.
    fn step(&mut self, axis: usize, setpoint: f32, measurement: f32) -> f32;
}

/// [`AxisSteps`] in the loop; (e, ė) are recomputed here only for the log.
pub struct StepController<'a> {
    steps: &'a mut dyn AxisSteps,
    signals: ErrorSignals,
}

impl<'a> StepController<'a> {
    /// `signals` logs (e, ė) as the simulator computes them.
    pub fn new(steps: &'a mut dyn AxisSteps, signals: ErrorSignals) -> Self {
        StepController { steps, signals }
    }
}

impl Controller for StepController<'_> {
    fn reset(&mut self, m: &Measurement) {
        self.steps.reset();
        self.signals.reset(m.controlled());
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let y = m.controlled();
        let (e, de) = self.signals.step(y);
        let sp = self.signals.setpoint;
        let u: [f64; 4] =
            std::array::from_fn(|k| self.steps.step(k, sp[k] as f32, y[k] as f32) as f64);
        Command {
            actuation: Actuation::Forces(u),
            e,
            de,
        }
    }
}
