//! Controllers the study flies besides the core's PD: the ANFIS models (thesis chapter
//! "Advanced Stabilization Controller") and generated firmware behind [`AxisSteps`].

use anfis::fis::{Evaluator, Fis};
use anfis_flight::control::{ErrorSignals, FilterSettings, Integral, IntegralState};
use anfis_flight::quad::{Actuation, Command, Controller, Measurement};

use anfis_firmware::AxisSteps;

/// The ANFIS controller in the loop: the altitude model gives U₁ from (e_z, ė_z); the
/// attitude model gives U₂, U₃, U₄ from each angle's (e, ė) — the thesis shares one
/// attitude controller; tuning may give each angle its own input and output gains, which
/// [`crate::models::ControllerModels`] bakes into one scaled copy of the model per axis.
/// ė comes from the same derivative filter as the PD loops, with the settings the models'
/// training data was flown with. Inputs go through the firmware's input rule
/// ([`Fis::firmware_inputs`]) and each output is clamped to its model's output range,
/// exactly as the generated controller step does: the deployed controller must be the one
/// that was verified.
pub struct AnfisController<'a> {
    models: [&'a Fis; 4],
    evaluators: [Evaluator<'a>; 4],
    state: AnfisState,
}

/// What an [`AnfisController`] remembers between ticks — its derivative filters and
/// integral — apart from the models it borrows: a host that cannot keep the borrow (the
/// Python binding) keeps this and resumes the controller each tick.
#[derive(Debug, Clone)]
pub struct AnfisState {
    signals: ErrorSignals,
    feed_forward: f64,
    z_integral: Option<IntegralState>,
}

impl<'a> AnfisController<'a> {
    /// A controller from one two-input (e, ė) model per axis (z, φ, θ, ψ; checked by
    /// [`crate::models::ControllerModels`]); `feed_forward` is added to U₁ (0 when the
    /// altitude model was trained on U₁ including m·g, as `anfis collect` writes it).
    pub fn new(
        models: [&'a Fis; 4],
        filter: FilterSettings,
        feed_forward: f64,
        setpoint: [f64; 4],
    ) -> Self {
        AnfisController {
            models,
            evaluators: models.map(Evaluator::new),
            state: AnfisState {
                signals: ErrorSignals::of(&filter, setpoint),
                feed_forward,
                z_integral: None,
            },
        }
    }

    /// Adds integral action to U₁ (the tuned structure: U₁ = model(e, ė) + Ki·∫e, as the
    /// tuned PID's z loop), sampled at the filter's rate.
    pub fn with_z_integral(mut self, i: Option<Integral>, sample_time: f64) -> Self {
        self.state.z_integral = i.map(|i| IntegralState::new(i, sample_time));
        self
    }

    /// The controller of `models` with a state an earlier one left ([`Self::into_state`]).
    pub fn resume(models: [&'a Fis; 4], state: AnfisState) -> Self {
        AnfisController {
            models,
            evaluators: models.map(Evaluator::new),
            state,
        }
    }

    /// Its state, to [`Self::resume`] later.
    pub fn into_state(self) -> AnfisState {
        self.state
    }
}

impl Controller for AnfisController<'_> {
    fn reset(&mut self, m: &Measurement) {
        self.state.signals.reset(m.controlled());
        if let Some(i) = &mut self.state.z_integral {
            i.reset();
        }
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let (e, de) = self.state.signals.step(m.controlled());
        let integral = self.state.z_integral.as_mut().map_or(0.0, |i| i.step(e[0]));
        let u: [f64; 4] = std::array::from_fn(|k| {
            let fis = self.models[k];
            let mut x = [e[k], de[k]];
            fis.firmware_inputs(&mut x);
            let mut u = self.evaluators[k].eval(&x);
            if k == 0 {
                u += self.state.feed_forward + integral;
            }
            u.clamp(fis.output().range[0], fis.output().range[1])
        });
        Command {
            actuation: Actuation::Forces(u),
            e,
            de,
        }
    }
}

/// [`AxisSteps`] in the loop: U = steps(setpoint, measurement) in single precision, as
/// the firmware sees them; (e, ė) are recomputed here only for the log. The first fault
/// of the steps (a crash of generated code in its host process) is kept, and every
/// later tick commands NaN, which ends the flight as diverged; [`StepController::fault`]
/// says why.
pub struct StepController<'a> {
    steps: &'a mut dyn AxisSteps,
    signals: ErrorSignals,
    fault: Option<String>,
}

impl<'a> StepController<'a> {
    /// `signals` logs (e, ė) as the simulator computes them.
    pub fn new(steps: &'a mut dyn AxisSteps, signals: ErrorSignals) -> Self {
        StepController {
            steps,
            signals,
            fault: None,
        }
    }

    /// The first fault of the steps, if any.
    pub fn fault(&self) -> Option<&str> {
        self.fault.as_deref()
    }
}

impl Controller for StepController<'_> {
    fn reset(&mut self, m: &Measurement) {
        if let Err(e) = self.steps.reset() {
            self.fault.get_or_insert(e.to_string());
        }
        self.signals.reset(m.controlled());
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let y = m.controlled();
        let (e, de) = self.signals.step(y);
        let sp = self.signals.setpoint.map(|v| v as f32);
        let u = match &self.fault {
            Some(_) => [f64::NAN; 4],
            None => match self.steps.step(sp, y.map(|v| v as f32)) {
                Ok(u) => u.map(|v| v as f64),
                Err(why) => {
                    self.fault = Some(why.to_string());
                    [f64::NAN; 4]
                }
            },
        };
        Command {
            actuation: Actuation::Forces(u),
            e,
            de,
        }
    }
}
