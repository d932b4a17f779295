//! Controllers the study flies besides the core's PD: the ANFIS models (thesis chapter
//! "Advanced Stabilization Controller") and generated firmware behind [`AxisSteps`].

use anfis::control::{ErrorSignals, FilterSettings};
use anfis::fis::{Evaluator, Fis};
use anfis::quad::{Actuation, Command, Controller, Measurement};

use crate::firmware::AxisSteps;

/// The ANFIS controller in the loop: the altitude model gives U₁ from (e_z, ė_z); the
/// attitude model gives U₂, U₃, U₄ from each angle's (e, ė) — the thesis shares one
/// attitude controller. ė comes from the same derivative filter as the PD loops, with the
/// settings the models' training data was flown with. Inputs go through the firmware's
/// input rule ([`Fis::firmware_inputs`]) and each output is clamped to its model's output
/// range, exactly as the generated controller step does: the deployed controller must be
/// the one that was verified.
pub struct AnfisController<'a> {
    alt: Evaluator<'a>,
    att: Evaluator<'a>,
    alt_fis: &'a Fis,
    att_fis: &'a Fis,
    signals: ErrorSignals,
    feed_forward: f64,
}

impl<'a> AnfisController<'a> {
    /// A controller from two two-input (e, ė) models (checked by
    /// [`crate::models::ControllerModels`]); `feed_forward` is added to U₁ (0 when the
    /// altitude model was trained on U₁ including m·g, as `anfis collect` writes it).
    pub fn new(
        alt: &'a Fis,
        att: &'a Fis,
        filter: FilterSettings,
        feed_forward: f64,
        setpoint: [f64; 4],
    ) -> Self {
        AnfisController {
            alt: Evaluator::new(alt),
            att: Evaluator::new(att),
            alt_fis: alt,
            att_fis: att,
            signals: filter.signals(setpoint),
            feed_forward,
        }
    }
}

impl Controller for AnfisController<'_> {
    fn reset(&mut self, m: &Measurement) {
        self.signals.reset(m.controlled());
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let (e, de) = self.signals.step(m.controlled());
        let input = |fis: &Fis, k: usize| {
            let mut x = [e[k], de[k]];
            fis.firmware_inputs(&mut x);
            x
        };
        let clamp = |fis: &Fis, u: f64| u.clamp(fis.output.range[0], fis.output.range[1]);
        let (alt, att) = (self.alt_fis, self.att_fis);
        let u = [
            clamp(alt, self.alt.eval(&input(alt, 0)) + self.feed_forward),
            clamp(att, self.att.eval(&input(att, 1))),
            clamp(att, self.att.eval(&input(att, 2))),
            clamp(att, self.att.eval(&input(att, 3))),
        ];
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
            self.fault.get_or_insert(e);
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
                    self.fault = Some(why);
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
