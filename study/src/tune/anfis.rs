//! The ANFIS models' search space. The point: ln G, ln kₑ, ln k_ė of the altitude model
//! (G about its hover output U₀ = f(0, 0)); the same three for each of φ, θ, ψ on the
//! shared attitude model; ln Ki of U₁'s integral; then, in the second stage, every
//! consequent coefficient's change, each scaled by the median magnitude of its kind
//! (pₑ, p_ė, r) in its model. Premises are kept: the tuned models stay the trained
//! systems with new consequents, valid for JSON/.fis export, codegen and eval.

use std::time::Instant;

use anfis::control::Integral;
use anfis::fis::{Consequent, Fis};
use anfis::format::model::{AxisGains, AxisScale};
use anfis::quad::{Controller, Plant};

use super::config::CheckedTune;
use super::pd::start_ki;
use super::search::{optimize, Candidate, Progress, Stop, TuneRun};
use crate::controllers::AnfisController;
use crate::models::ControllerModels;
use crate::sets::SetFlight;

struct AnfisCandidate {
    /// z, φ, θ, ψ as they fly.
    models: [Fis; 4],
    ki: Option<Integral>,
    filter: anfis::control::FilterSettings,
}

impl Candidate for AnfisCandidate {
    fn controller(&self, f: &SetFlight) -> Box<dyn Controller + '_> {
        let [a, b, c, d] = &self.models;
        Box::new(
            AnfisController::new([a, b, c, d], self.filter, 0.0, f.setpoint)
                .with_z_integral(self.ki, self.filter.sample_time),
        )
    }
}

/// Tuned ANFIS models.
#[derive(Debug, Clone)]
pub struct TunedAnfis {
    /// Altitude model with tuned consequents.
    pub altitude: Fis,
    /// Attitude model with tuned consequents (shared by φ, θ, ψ).
    pub attitude: Fis,
    /// The gains each angle applies to it.
    pub axis_gains: AxisGains,
    /// U₁'s integral action.
    pub z_integral: Option<Integral>,
    /// The run.
    pub run: TuneRun,
}

/// Every consequent coefficient of a model, and its scale (the median |value| of its kind
/// in the model, so that one σ moves pₑ, p_ė and r alike).
fn consequents(f: &Fis) -> (Vec<f64>, Vec<f64>) {
    let n = f.n_inputs();
    let values: Vec<Vec<f64>> = f
        .output()
        .mfs
        .iter()
        .map(|m| m.consequent.params())
        .collect();
    let width = values.first().map_or(0, |v| v.len());
    let median: Vec<f64> = (0..width)
        .map(|k| {
            let mut v: Vec<f64> = values
                .iter()
                .filter_map(|p| p.get(k))
                .map(|x| x.abs())
                .collect();
            v.sort_by(f64::total_cmp);
            v.get(v.len() / 2).copied().unwrap_or(0.0).max(1e-9)
        })
        .collect();
    let mut x = Vec::new();
    let mut s = Vec::new();
    for p in &values {
        for (k, v) in p.iter().enumerate() {
            x.push(*v);
            // Slopes move in proportion to themselves (a rule's gain, in its own units);
            // offsets by a tenth of their kind's median, since an offset in every rule is
            // a steady error the attitude loops cannot integrate away.
            let slope = k < n && width == n + 1;
            s.push(if slope {
                v.abs().max(0.1 * median[k])
            } else {
                0.1 * median[k]
            });
        }
    }
    (x, s)
}

fn with_consequents(f: &Fis, values: &[f64]) -> Fis {
    let mut out = f.clone();
    let mut it = values.iter().copied();
    for m in &mut out.output_mut().mfs {
        m.consequent = match &m.consequent {
            Consequent::Linear(p) => {
                Consequent::Linear(p.iter().map(|_| it.next().unwrap_or(0.0)).collect())
            }
            Consequent::Constant(_) => Consequent::Constant(it.next().unwrap_or(0.0)),
            Consequent::Set(s) => Consequent::Set(*s),
        };
    }
    out
}

/// The ANFIS point: ln G, ln kₑ, ln k_ė of the altitude model (G about its hover output
/// U₀ = f(0, 0)); the same three for each of φ, θ, ψ on the shared attitude model; ln Ki
/// of U₁'s integral; then, in the second stage, every consequent coefficient's change in
/// units of its kind's median.
struct AnfisSpace<'a> {
    models: &'a ControllerModels,
    base: [(Vec<f64>, Vec<f64>); 2],
    levels: [f64; 2],
    with_ki: bool,
}

/// Gains: altitude (3) and three attitude axes (3 each).
const GLOBALS: usize = 12;

/// A decoded point.
struct Decoded {
    altitude: Fis,
    attitude: Fis,
    gains: AxisGains,
    ki: Option<Integral>,
}

impl AnfisSpace<'_> {
    fn globals(&self) -> usize {
        GLOBALS + self.with_ki as usize
    }

    fn residuals(&self) -> usize {
        self.base[0].0.len() + self.base[1].0.len()
    }

    fn decode(&self, x: &[f64], cfg: &CheckedTune, plant: &Plant) -> anfis::Result<Decoded> {
        let g = self.globals();
        let na = self.base[0].0.len();
        let consequents = |k: usize, res: Option<&[f64]>| -> Vec<f64> {
            let (theta, scale) = &self.base[k];
            match res {
                Some(r) => theta
                    .iter()
                    .zip(scale)
                    .zip(r)
                    .map(|((t, s), y)| t + s * y)
                    .collect(),
                None => theta.clone(),
            }
        };
        let (ra, rt) = if x.len() > g {
            (Some(&x[g..g + na]), Some(&x[g + na..]))
        } else {
            (None, None)
        };
        let scale = |o: usize| AxisScale {
            output_gain: x[o].exp(),
            input_gains: [x[o + 1].exp(), x[o + 2].exp()],
        };
        let alt_scale = scale(0);
        let altitude = with_consequents(&self.models.altitude.fis, &consequents(0, ra)).scaled(
            alt_scale.output_gain,
            &alt_scale.input_gains,
            self.levels[0],
        )?;
        let attitude = with_consequents(&self.models.attitude.fis, &consequents(1, rt));
        let gains = AxisGains {
            level: self.levels[1],
            phi: scale(3),
            theta: scale(6),
            psi: scale(9),
        };
        let ki = if self.with_ki {
            cfg.z_integral(plant, x[GLOBALS].exp())
        } else {
            None
        };
        Ok(Decoded {
            altitude,
            attitude,
            gains,
            ki,
        })
    }
}

impl Candidate for anfis::Result<AnfisCandidate> {
    fn controller(&self, f: &SetFlight) -> Box<dyn Controller + '_> {
        match self {
            Ok(c) => c.controller(f),
            // An invalid point (a gain overflowing to infinity) flies nothing sensible:
            // a controller that commands NaN ends the flight at once, at full penalty.
            Err(_) => Box::new(Nan),
        }
    }
}

struct Nan;

impl Controller for Nan {
    fn reset(&mut self, _m: &anfis::quad::Measurement) {}
    fn step(&mut self, _m: &anfis::quad::Measurement) -> anfis::quad::Command {
        anfis::quad::Command {
            actuation: anfis::quad::Actuation::Forces([f64::NAN; 4]),
            e: [0.0; 4],
            de: [0.0; 4],
        }
    }
}

/// Tunes the ANFIS models on `plant` in two stages: first the input and output gains of
/// both models (and U₁'s integral gain), then those together with every consequent.
pub fn tune_anfis(
    cfg: &CheckedTune,
    plant: &Plant,
    models: &ControllerModels,
    budget_s: Option<f64>,
    progress: &mut dyn FnMut(&Progress),
) -> anfis::Result<TunedAnfis> {
    let with_ki = cfg.raw.z_integral_limit > 0.0;
    let space = AnfisSpace {
        models,
        base: [
            consequents(&models.altitude.fis),
            consequents(&models.attitude.fis),
        ],
        levels: [
            models.altitude.fis.eval(&[0.0, 0.0]),
            models
                .attitude
                .provenance
                .as_ref()
                .and_then(|p| p.axis_gains)
                .map_or_else(|| models.attitude.fis.eval(&[0.0, 0.0]), |g| g.level),
        ],
        with_ki,
    };
    // The imitation model's local slope in e near hover stands in for Kp.
    let ki0 = models.z_integral.map_or_else(
        || start_ki(local_kp(&models.altitude.fis)),
        |i| i.ki.max(1e-6),
    );
    let mut x0 = vec![0.0; GLOBALS];
    // Models tuned before start where they fly: the altitude model's gains are baked in,
    // the attitude model's per-axis gains are the start of its three.
    let prior = models
        .attitude
        .provenance
        .as_ref()
        .and_then(|p| p.axis_gains);
    if let Some(g) = prior {
        for (k, a) in g.axes().iter().enumerate() {
            let ln = [a.output_gain, a.input_gains[0], a.input_gains[1]].map(f64::ln);
            if ln.iter().any(|v| !v.is_finite()) {
                return Err(anfis::Error::field(
                    &models.paths[1],
                    "provenance.axis_gains",
                    "every gain must be a finite number > 0",
                ));
            }
            x0[3 + 3 * k..6 + 3 * k].copy_from_slice(&ln);
        }
    }
    if with_ki {
        x0.push(ki0.ln());
    }
    let sim = cfg.sim(models.filter.sample_time);
    let filter = models.filter;
    let prepare = |x: &[f64]| -> anfis::Result<AnfisCandidate> {
        let d = space.decode(x, cfg, plant)?;
        let [p, t, y] = d.gains.apply(&d.attitude)?;
        Ok(AnfisCandidate {
            models: [d.altitude, p, t, y],
            ki: d.ki,
            filter,
        })
    };
    let start = Instant::now();
    let left = |b: Option<f64>| b.map(|b| (b - start.elapsed().as_secs_f64()).max(0.0));
    let mut stage1 = optimize(
        cfg,
        &cfg.raw.anfis_scale_search,
        plant,
        &sim,
        x0,
        prepare,
        budget_s,
        progress,
    )?;
    let mut run = stage1.clone();
    if cfg.raw.anfis_search.generations > 0 && stage1.stop == Stop::Generations {
        let mut x1 = stage1.best.clone();
        x1.extend(std::iter::repeat_n(0.0, space.residuals()));
        let offset = stage1.curve.len();
        let mut p2 = |p: &Progress| {
            progress(&Progress {
                generation: offset + p.generation,
                generations: offset + p.generations,
                ..*p
            })
        };
        let stage2 = optimize(
            cfg,
            &cfg.raw.anfis_search,
            plant,
            &sim,
            x1,
            prepare,
            left(budget_s),
            &mut p2,
        )?;
        stage1
            .curve
            .extend(stage2.curve.iter().map(|c| c.min(stage1.best_cost)));
        run = TuneRun {
            best: if stage2.best_cost < stage1.best_cost {
                stage2.best.clone()
            } else {
                stage1.best.clone()
            },
            best_cost: stage2.best_cost.min(stage1.best_cost),
            start_cost: stage1.start_cost,
            curve: stage1.curve.clone(),
            stop: stage2.stop,
            flights_flown: stage1.flights_flown + stage2.flights_flown,
        };
    }
    let d = space.decode(&run.best, cfg, plant)?;
    Ok(TunedAnfis {
        altitude: d.altitude,
        attitude: d.attitude,
        axis_gains: d.gains,
        z_integral: d.ki,
        run,
    })
}

/// ∂U/∂e of a model at e = ė = 0, by central difference over 1 % of the e range.
pub fn local_kp(f: &Fis) -> f64 {
    let h = 0.01 * (f.inputs[0].range[1] - f.inputs[0].range[0]);
    (f.eval(&[h, 0.0]) - f.eval(&[-h, 0.0])) / (2.0 * h)
}
