//! The ANFIS models' search space, monotone by construction ([`super::monotone`]).
//!
//! Both models start as the monotone structure at the trained models' linearization at
//! hover ([`Monotone::linearized`]; the trained premises are replaced by genfis1's
//! equal-width gaussmf grid on the same ranges). A point: ln G, ln kₑ, ln k_ė of the altitude model (G about its hover
//! output U₀ = f(0, 0)); the same three for each of φ, θ, ψ on the shared attitude model;
//! ln Ki of U₁'s integral; then, in the second stage, each model's change of
//! [`Monotone::coordinates`] (ln p, ln q and its nine offsets). Every point decodes to a system with ∂U/∂e ≥ 0 and
//! ∂U/∂ė ≥ 0 on its whole input box, valid for JSON/.fis export, codegen and eval.

use anfis::fis::Fis;
use anfis::format::model::{AxisGains, AxisScale};
use anfis_flight::control::Integral;
use anfis_flight::quad::loss::{MAX_ALTITUDE_ERROR_M, MAX_TILT_DEG};
use anfis_flight::quad::{Controller, Plant};

use super::config::CheckedTune;
use super::monotone::{Monotone, COORDINATES, MFS};
use super::pd::start_ki;
use super::rounds::{run_rounds, Stage, TuneRun};
use super::search::{Arena, Candidate, Progress, Space};
use super::task::Executor;
use crate::controllers::AnfisController;
use crate::models::ControllerModels;
use crate::sets::SetFlight;

struct AnfisCandidate {
    /// z, φ, θ, ψ as they fly.
    models: [Fis; 4],
    ki: Option<Integral>,
    filter: anfis_flight::control::FilterSettings,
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
    /// Altitude model (monotone structure, its gains baked in).
    pub altitude: Fis,
    /// Attitude model (monotone structure, shared by φ, θ, ψ).
    pub attitude: Fis,
    /// The gains each angle applies to it.
    pub axis_gains: AxisGains,
    /// U₁'s integral action.
    pub z_integral: Option<Integral>,
    /// The run.
    pub run: TuneRun,
}

/// Gains: altitude (3) and three attitude axes (3 each).
const GLOBALS: usize = 12;

/// One model's start: its trained system (names, output), the structure's input box,
/// the linearized start and the scale of its offsets in the optimizer's coordinates (1 %
/// of the output range: an offset is a rule's whole command, and at 5 % one σ = 0.2 of a
/// tuning step moved the attitude rules by 0.2 N·m — a bias no loop could hold, so the
/// second stage found nothing better than its start).
struct Surface<'a> {
    like: &'a Fis,
    ranges: [[f64; 2]; 2],
    start: Monotone,
    scale: f64,
}

/// The structure's input box: the trained model's box made symmetric about 0 and
/// stretched, both inputs by one factor, until e reaches `e_limit` — the loop's loss
/// limit, beyond which the flight is lost anyway. The trained box holds only what the
/// sweep's PD flights reached, and the firmware clamps every input to the box: on the
/// trained box the altitude loop's ė saturated at 2.2 m/s, and flights from the
/// envelope's corners fell through it.
fn input_box(like: &Fis, e_limit: f64) -> [[f64; 2]; 2] {
    let half = |k: usize| {
        like.inputs[k].range[0]
            .abs()
            .max(like.inputs[k].range[1].abs())
    };
    let stretch = (e_limit / half(0)).max(1.0);
    [0, 1].map(|k| [-half(k) * stretch, half(k) * stretch])
}

impl<'a> Surface<'a> {
    fn new(like: &'a Fis, e_limit: f64) -> anfis::Result<Surface<'a>> {
        let r = like.output().range;
        let scale = (0.01 * (r[1] - r[0])).max(1e-9);
        Ok(Surface {
            like,
            ranges: input_box(like, e_limit),
            start: Monotone::linearized(like)?,
            scale,
        })
    }

    /// The system at coordinate change `dx` (none: the start).
    fn fis(&self, dx: Option<&[f64]>) -> anfis::Result<Fis> {
        match dx {
            Some(d) => {
                let x: Vec<f64> = (self.start.coordinates(self.scale).iter())
                    .zip(d)
                    .map(|(s, d)| s + d)
                    .collect();
                Monotone::from_coordinates(&x, self.scale)
                    .centred(self.start.f[MFS - 1])
                    .fis(self.like, self.ranges)
            }
            None => self.start.fis(self.like, self.ranges),
        }
    }
}

/// The ANFIS models' search space (see the module's doc).
pub struct AnfisSpace<'a> {
    surfaces: [Surface<'a>; 2],
    levels: [f64; 2],
    with_ki: bool,
    cfg: &'a CheckedTune,
    plant: &'a Plant,
    filter: anfis_flight::control::FilterSettings,
}

/// A decoded point.
struct Decoded {
    altitude: Fis,
    attitude: Fis,
    gains: AxisGains,
    ki: Option<Integral>,
}

impl<'a> AnfisSpace<'a> {
    /// The space of `models` under `cfg` on `plant`: both models' monotone starts and
    /// their hover levels.
    pub fn new(
        cfg: &'a CheckedTune,
        plant: &'a Plant,
        models: &'a ControllerModels,
    ) -> anfis::Result<AnfisSpace<'a>> {
        let surfaces = [
            Surface::new(&models.altitude.fis, MAX_ALTITUDE_ERROR_M)?,
            Surface::new(&models.attitude.fis, MAX_TILT_DEG.to_radians())?,
        ];
        let attitude_level = models
            .attitude
            .provenance
            .as_ref()
            .and_then(|p| p.axis_gains)
            .map(|g| g.level);
        let levels = [
            surfaces[0].fis(None)?.eval(&[0.0, 0.0]),
            match attitude_level {
                Some(l) => l,
                None => surfaces[1].fis(None)?.eval(&[0.0, 0.0]),
            },
        ];
        Ok(AnfisSpace {
            surfaces,
            levels,
            with_ki: cfg.raw.z_integral_limit > 0.0,
            cfg,
            plant,
            filter: models.filter,
        })
    }

    fn globals(&self) -> usize {
        GLOBALS + self.with_ki as usize
    }

    fn decode(&self, x: &[f64]) -> anfis::Result<Decoded> {
        let (cfg, plant) = (self.cfg, self.plant);
        let g = self.globals();
        let (da, dt) = if x.len() > g {
            (
                Some(&x[g..g + COORDINATES]),
                Some(&x[g + COORDINATES..g + 2 * COORDINATES]),
            )
        } else {
            (None, None)
        };
        let scale = |o: usize| AxisScale {
            output_gain: x[o].exp(),
            input_gains: [x[o + 1].exp(), x[o + 2].exp()],
        };
        let alt = scale(0);
        let altitude =
            self.surfaces[0]
                .fis(da)?
                .scaled(alt.output_gain, &alt.input_gains, self.levels[0])?;
        let attitude = self.surfaces[1].fis(dt)?;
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

impl Space for AnfisSpace<'_> {
    fn candidate(&self, x: &[f64]) -> Box<dyn Candidate + '_> {
        let c = self.decode(x).and_then(|d| {
            let [p, t, y] = d.gains.apply(&d.attitude)?;
            Ok(AnfisCandidate {
                models: [d.altitude, p, t, y],
                ki: d.ki,
                filter: self.filter,
            })
        });
        Box::new(c)
    }
}

impl Candidate for anfis::Result<AnfisCandidate> {
    fn controller(&self, f: &SetFlight) -> Box<dyn Controller + '_> {
        match self {
            Ok(c) => c.controller(f),
            // An invalid point (a gain outside Fis::scaled's range) flies nothing
            // sensible: a controller that commands NaN ends the flight at once, lost.
            Err(_) => Box::new(Nan),
        }
    }
}

struct Nan;

impl Controller for Nan {
    fn reset(&mut self, _m: &anfis_flight::quad::Measurement) {}
    fn step(&mut self, _m: &anfis_flight::quad::Measurement) -> anfis_flight::quad::Command {
        anfis_flight::quad::Command {
            actuation: anfis_flight::quad::Actuation::Forces([f64::NAN; 4]),
            e: [0.0; 4],
            de: [0.0; 4],
        }
    }
}

/// The start point's gains: the attitude model's per-axis gains when it was tuned before
/// (the altitude model's are baked in), else 1; then ln Ki.
fn start_point(models: &ControllerModels, with_ki: bool) -> anfis::Result<Vec<f64>> {
    let mut x0 = vec![0.0; GLOBALS];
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
        // The imitation model's local slope in e near hover stands in for Kp.
        let ki0 = models.z_integral.map_or_else(
            || start_ki(local_kp(&models.altitude.fis)),
            |i| i.ki.max(1e-6),
        );
        x0.push(ki0.ln());
    }
    Ok(x0)
}

/// Tunes the ANFIS models on `plant` in rounds ([`super::rounds`]): first the input and
/// output gains of both monotone models (and U₁'s integral gain), then those together
/// with every free parameter of both surfaces; the flights flown by `executor` (this
/// process's threads when `None`).
pub fn tune_anfis(
    cfg: &CheckedTune,
    plant: &Plant,
    models: &ControllerModels,
    budget_s: Option<f64>,
    executor: Option<&dyn Executor>,
    progress: &mut dyn FnMut(&Progress),
) -> anfis::Result<TunedAnfis> {
    let space = AnfisSpace::new(cfg, plant, models)?;
    let x0 = start_point(models, space.with_ki)?;
    let sim = cfg.sim(models.filter.sample_time);
    let arena = Arena {
        plant,
        sim: &sim,
        cost: &cfg.raw.cost,
        space: &space,
        executor,
    };
    let g = space.globals();
    let stages = [
        Stage {
            name: "gains",
            search: &cfg.raw.anfis_scale_search,
            dims: g,
        },
        Stage {
            name: "surfaces",
            search: &cfg.raw.anfis_search,
            dims: g + 2 * COORDINATES,
        },
    ];
    let run = run_rounds(cfg, &arena, &stages, x0, budget_s, progress)?;
    let d = space.decode(&run.best)?;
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
