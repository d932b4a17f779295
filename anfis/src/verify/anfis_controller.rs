//! The ANFIS controller in the loop (thesis chapter "Advanced Stabilization Controller"):
//! the altitude model gives U₁ from (e_z, ė_z); the attitude model gives U₂, U₃, U₄ from each
//! angle's (e, ė) — the thesis shares one attitude controller. ė comes from the same
//! derivative filter as the PD loops. Inputs are clamped to each model's input ranges
//! before evaluation, exactly as the generated firmware does: beyond its training data a
//! model only extrapolates, and the deployed controller must be the one that was verified.

use crate::control::{ErrorSignals, FilterInit};
use crate::error::{Error, Result};
use crate::fis::{Evaluator, Fis};
use crate::quad::{Actuation, Command, Controller, Measurement};

/// Filter settings shared with the data the models were trained on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterSettings {
    /// N [1/s].
    pub n: f64,
    /// Sample time [s].
    pub sample_time: f64,
    /// Initial state.
    pub init: FilterInit,
}

/// Altitude and attitude models flying the quadcopter.
pub struct AnfisController<'a> {
    alt: Evaluator<'a>,
    att: Evaluator<'a>,
    alt_range: [[f64; 2]; 2],
    att_range: [[f64; 2]; 2],
    signals: ErrorSignals,
    feed_forward: f64,
}

impl<'a> AnfisController<'a> {
    /// A controller from two two-input models; `feed_forward` is added to U₁ (0 when the
    /// altitude model was trained on U₁ including m·g, as `anfis collect` writes it).
    pub fn new(
        alt: &'a Fis,
        att: &'a Fis,
        f: FilterSettings,
        feed_forward: f64,
        setpoint: [f64; 4],
    ) -> Result<Self> {
        for (what, m) in [("altitude", alt), ("attitude", att)] {
            if m.n_inputs() != 2 {
                return Err(Error::flag(
                    format!("{what} model"),
                    format!(
                        "`{}` has {} inputs; the controller needs two (e, de)",
                        m.name,
                        m.n_inputs()
                    ),
                ));
            }
        }
        let ranges = |m: &Fis| [m.inputs[0].range, m.inputs[1].range];
        let names = |m: &Fis| m.inputs.iter().map(|i| i.name.clone()).collect::<Vec<_>>();
        if names(alt) != names(att) {
            return Err(Error::flag(
                "models",
                format!("the altitude model's inputs {:?} and the attitude model's {:?} differ; both must be (e, de) of the same filter", names(alt), names(att)),
            ));
        }
        Ok(AnfisController {
            alt: Evaluator::new(alt),
            att: Evaluator::new(att),
            alt_range: ranges(alt),
            att_range: ranges(att),
            signals: ErrorSignals::new([f.n; 4], f.sample_time, f.init, setpoint),
            feed_forward,
        })
    }
}

impl Controller for AnfisController<'_> {
    fn reset(&mut self, m: &Measurement) {
        self.signals.reset(m.controlled());
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let (e, de) = self.signals.step(m.controlled());
        let clamp = |r: &[[f64; 2]; 2], k: usize| {
            [e[k].clamp(r[0][0], r[0][1]), de[k].clamp(r[1][0], r[1][1])]
        };
        let u = [
            self.alt.eval(&clamp(&self.alt_range, 0)) + self.feed_forward,
            self.att.eval(&clamp(&self.att_range, 1)),
            self.att.eval(&clamp(&self.att_range, 2)),
            self.att.eval(&clamp(&self.att_range, 3)),
        ];
        Command {
            actuation: Actuation::Forces(u),
            e,
            de,
        }
    }
}

/// Reads DIR/altitude.json and DIR/attitude.json and the filter settings their training
/// data used (from the provenance; the thesis's N and 0.01 s when absent).
pub fn load_models(
    dir: &std::path::Path,
) -> Result<(
    crate::io::model::Model,
    crate::io::model::Model,
    FilterSettings,
)> {
    let alt = crate::io::read_model(&dir.join("altitude.json"))?;
    let att = crate::io::read_model(&dir.join("attitude.json"))?;
    let c = &alt.provenance["controller"];
    let f = FilterSettings {
        n: c["n"].as_f64().unwrap_or(crate::control::THESIS_N),
        sample_time: c["sample_time"]
            .as_f64()
            .unwrap_or(crate::quad::sim::THESIS_SAMPLE_TIME),
        init: if c["filter_init"].as_str() == Some("zero") {
            FilterInit::Zero
        } else {
            FilterInit::Error
        },
    };
    Ok((alt, att, f))
}
