//! `anfis tune`: closed-loop tuning. A controller's parameters are moved by CMA-ES
//! ([`anfis::optim::Cmaes`]) to minimize the mean cost of a seeded set of flights on
//! perturbed airframes ([`crate::sets`]); the ANFIS models and a PID get the same
//! optimizer, the same flights and the same structural allowance (integral action on U₁),
//! so the comparison between them is fair.
//!
//! Cost of one flight (all terms from `anfis::metrics`, errors against its setpoint):
//! Σ_axes wₐ·ITAEₐ + w_u·effort + w_sat·(time at a PWM limit) + (divergence penalty if it
//! left the model's domain). The set's cost is the mean over its flights.
//!
//! * PID: the natural logarithms of Kp, Kd of each loop and Ki of the z loop.
//! * ANFIS: every consequent coefficient of both models, each scaled by the median
//!   magnitude of its kind (pₑ, p_ė, r) in its model, and ln Ki of U₁'s integral.
//!   Premises are kept: the tuned models stay the trained systems with new consequents,
//!   valid for JSON/.fis export, codegen and eval.

use std::time::Instant;

use anfis::control::{Filtering, Integral, PdController, PdGains, PdSet};
use anfis::fis::{Consequent, Fis};
use anfis::io::model::{AxisGains, AxisScale, TuningRecord};
use anfis::metrics::{control_effort, flight_metrics};
use anfis::optim::Cmaes;
use anfis::quad::{simulate, Controller, Plant, SimConfig};
use anfis::sweep::config::VariantSpec;
use serde::{Deserialize, Serialize};

use crate::controllers::AnfisController;
use crate::models::ControllerModels;
use crate::sets::{SetFlight, SetSpec, TUNE_SALT};

/// The cost of one flight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CostSpec {
    /// Weights of the ITAE of z [m·s²], φ, θ, ψ [rad·s²].
    pub itae_weights: [f64; 4],
    /// Weight of ∫Σ((pwm − pwm_hover)/span)² dt.
    pub effort_weight: f64,
    /// Weight per second at a PWM limit.
    pub saturation_weight: f64,
    /// Added when the flight leaves the model's domain.
    pub divergence_penalty: f64,
}

impl Default for CostSpec {
    fn default() -> Self {
        CostSpec {
            itae_weights: [1.0; 4],
            effort_weight: 0.05,
            saturation_weight: 1.0,
            divergence_penalty: 1000.0,
        }
    }
}

/// The optimizer's settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SearchSpec {
    /// Most generations (the run is deterministic when it stops here, not on the clock).
    pub generations: usize,
    /// Initial step size in the scaled coordinates.
    pub sigma: f64,
    /// Population per generation (default: CMA-ES's 4 + ⌊3 ln n⌋).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub population: Option<usize>,
}

impl Default for SearchSpec {
    fn default() -> Self {
        SearchSpec {
            generations: 100,
            sigma: 0.3,
            population: None,
        }
    }
}

/// A tuning configuration (`datasets/tune.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TuneConfig {
    /// Seed of the tuning set (mixed with [`TUNE_SALT`]).
    pub seed: u64,
    /// Flights in the tuning set.
    pub flights: usize,
    /// Length of each flight [s].
    pub duration: f64,
    /// What the flights are drawn from.
    pub set: SetSpec,
    /// The cost of a flight.
    pub cost: CostSpec,
    /// Integral action on U₁ for both controllers, its anti-windup limit as a fraction of
    /// the nominal weight m·g (0: no integral action).
    pub z_integral_limit: f64,
    /// Where the PID starts (a sweep variant's gains or design; default: the thesis's).
    pub pd_start: VariantSpec,
    /// The optimizer, for the PID.
    pub pd_search: SearchSpec,
    /// The optimizer, for the ANFIS models' input and output gains (first stage).
    pub anfis_scale_search: SearchSpec,
    /// The optimizer, for those gains and every consequent (second stage; 0 generations
    /// skips it).
    pub anfis_search: SearchSpec,
}

impl Default for TuneConfig {
    fn default() -> Self {
        TuneConfig {
            seed: 1,
            flights: 24,
            duration: 10.0,
            set: SetSpec::default(),
            cost: CostSpec::default(),
            z_integral_limit: 0.3,
            pd_start: VariantSpec {
                name: "start".into(),
                gains: None,
                design: None,
            },
            pd_search: SearchSpec::default(),
            anfis_scale_search: SearchSpec::default(),
            anfis_search: SearchSpec::default(),
        }
    }
}

/// A checked configuration.
#[derive(Debug, Clone)]
pub struct CheckedTune {
    /// As read.
    pub raw: TuneConfig,
    /// The tuning set.
    pub set: Vec<SetFlight>,
    /// Where the PID starts.
    pub pd_start: PdSet,
}

/// Most flights a tuning set may hold.
pub const MAX_FLIGHTS: usize = 10_000;

impl TuneConfig {
    /// Reads and checks a tuning file; errors name the file and the field.
    pub fn load(path: &std::path::Path, plant: &Plant) -> anfis::Result<CheckedTune> {
        let raw: TuneConfig = anfis::io::json::read(path)?;
        raw.check(plant).map_err(|e| e.in_file(path))
    }

    /// Checks every value and draws the tuning set.
    pub fn check(self, plant: &Plant) -> anfis::Result<CheckedTune> {
        use anfis::Error;
        if self.flights == 0 || self.flights > MAX_FLIGHTS {
            return Err(Error::at(
                "flights",
                format!("must be between 1 and {MAX_FLIGHTS}"),
            ));
        }
        if !(self.duration.is_finite() && self.duration > 0.0 && self.duration <= 600.0) {
            return Err(Error::at(
                "duration",
                "must be a number of seconds in (0, 600]",
            ));
        }
        self.set.check().map_err(|e| e.within("set"))?;
        let c = &self.cost;
        if c.itae_weights.iter().any(|w| !(w.is_finite() && *w >= 0.0)) {
            return Err(Error::at(
                "cost.itae_weights",
                "must be finite numbers >= 0",
            ));
        }
        for (name, v) in [
            ("cost.effort_weight", c.effort_weight),
            ("cost.saturation_weight", c.saturation_weight),
            ("cost.divergence_penalty", c.divergence_penalty),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::at(
                    name,
                    format!("must be a finite number >= 0, got {v}"),
                ));
            }
        }
        if !(self.z_integral_limit.is_finite() && (0.0..=1.0).contains(&self.z_integral_limit)) {
            return Err(Error::at(
                "z_integral_limit",
                "must be a fraction of m·g in [0, 1]",
            ));
        }
        for (name, s) in [
            ("pd_search", &self.pd_search),
            ("anfis_scale_search", &self.anfis_scale_search),
            ("anfis_search", &self.anfis_search),
        ] {
            let least = if name == "anfis_search" { 0 } else { 1 };
            if s.generations < least || s.generations > 100_000 {
                return Err(Error::at(
                    format!("{name}.generations"),
                    format!("must be between {least} and 100000"),
                ));
            }
            if !(s.sigma.is_finite() && s.sigma > 0.0) {
                return Err(Error::at(
                    format!("{name}.sigma"),
                    "must be a finite number > 0",
                ));
            }
            if s.population.is_some_and(|p| !(2..=1000).contains(&p)) {
                return Err(Error::at(
                    format!("{name}.population"),
                    "must be between 2 and 1000",
                ));
            }
        }
        let pd_start = self
            .pd_start
            .resolve(plant, 0)
            .map_err(|e| match e {
                Error::Input {
                    message,
                    origin: anfis::error::Origin::Field(f),
                } => Error::at(f.replacen("variants[0]", "pd_start", 1), message),
                other => other,
            })?
            .gains;
        let set = self.set.draw("tune", self.flights, self.seed ^ TUNE_SALT);
        Ok(CheckedTune {
            raw: self,
            set,
            pd_start,
        })
    }
}

/// Cost of one flown flight.
pub fn flight_cost(
    cost: &CostSpec,
    plant: &Plant,
    sim: &SimConfig,
    f: &SetFlight,
    c: &mut dyn Controller,
) -> anfis::Result<f64> {
    let airframe = f.perturbation.apply(plant.params())?;
    let cfg = f.perturbation.sim_config(sim);
    let flight = simulate(&airframe, &cfg, &f.init.state(), c)?;
    let m = flight_metrics(&flight, f.setpoint, cfg.sample_time);
    let itae: f64 = m
        .axes()
        .iter()
        .zip(cost.itae_weights)
        .map(|(a, w)| w * a.itae)
        .sum();
    let mut j = itae
        + cost.effort_weight * control_effort(&flight, &airframe, cfg.sample_time)
        + cost.saturation_weight * flight.saturated_s;
    if flight.diverged.is_some() {
        j += cost.divergence_penalty;
    }
    Ok(if j.is_finite() {
        j
    } else {
        cost.divergence_penalty * 10.0
    })
}

/// A point of the search made ready to fly: it builds its controller for each flight.
pub trait Candidate: Sync {
    /// The controller for flight `f`.
    fn controller(&self, f: &SetFlight) -> Box<dyn Controller + '_>;
}

struct PdCandidate<'a> {
    gains: PdSet,
    plant: &'a Plant,
    filtering: &'a Filtering,
}

impl Candidate for PdCandidate<'_> {
    fn controller(&self, f: &SetFlight) -> Box<dyn Controller + '_> {
        Box::new(PdController::new(
            self.plant,
            &self.gains,
            self.filtering,
            f.setpoint,
        ))
    }
}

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

/// What a tuning run reports after each generation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Generations done.
    pub generation: usize,
    /// Of at most.
    pub generations: usize,
    /// Best mean cost so far.
    pub best: f64,
    /// Step size.
    pub sigma: f64,
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stop {
    /// The configured number of generations (deterministic).
    Generations,
    /// The wall-clock budget ran out first (the generation count says where).
    Budget,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct Run {
    /// The best point, in the optimizer's coordinates.
    pub best: Vec<f64>,
    /// Its mean cost.
    pub best_cost: f64,
    /// The start point's mean cost.
    pub start_cost: f64,
    /// Best cost after each generation.
    pub curve: Vec<f64>,
    /// Why it stopped.
    pub stop: Stop,
    /// Flights simulated.
    pub flights_flown: usize,
}

/// Minimizes the mean cost of `cfg.set` over the parameters `x0` (scaled so σ is the same
/// everywhere): `prepare` turns a point into what its controllers need (once per point),
/// `controller` builds one for a flight. Candidates × flights run in parallel; the result
/// does not depend on the thread count.
#[allow(clippy::too_many_arguments)]
pub fn optimize<P: Candidate, F: Fn(&[f64]) -> P>(
    cfg: &CheckedTune,
    search: &SearchSpec,
    plant: &Plant,
    sim: &SimConfig,
    x0: Vec<f64>,
    prepare: F,
    budget_s: Option<f64>,
    progress: &mut dyn FnMut(&Progress),
) -> anfis::Result<Run> {
    let set = &cfg.set;
    let cost = &cfg.raw.cost;
    let mean_cost = |points: &[Vec<f64>]| -> anfis::Result<Vec<f64>> {
        let nf = set.len();
        let prepared: Vec<P> = points.iter().map(|x| prepare(x)).collect();
        let per = anfis::par::map_chunks(points.len() * nf, 1, |k, _| {
            let (p, f) = (k / nf, k % nf);
            let mut c = prepared[p].controller(&set[f]);
            flight_cost(cost, plant, sim, &set[f], c.as_mut())
        });
        let mut out = vec![0.0; points.len()];
        for (k, j) in per.into_iter().enumerate() {
            out[k / nf] += j? / nf as f64;
        }
        Ok(out)
    };
    let start = Instant::now();
    let start_cost = mean_cost(std::slice::from_ref(&x0))?[0];
    let mut es = Cmaes::new(x0.clone(), search.sigma, search.population, cfg.raw.seed)?;
    let (mut best, mut best_cost) = (x0, start_cost);
    let mut curve = Vec::with_capacity(search.generations);
    let mut stop = Stop::Generations;
    let mut flown = set.len();
    for g in 0..search.generations {
        if budget_s.is_some_and(|b| start.elapsed().as_secs_f64() >= b) {
            stop = Stop::Budget;
            break;
        }
        let points = es.ask().to_vec();
        let costs = mean_cost(&points)?;
        flown += points.len() * set.len();
        es.tell(&costs)?;
        if let Some((f, x)) = es.best() {
            if f < best_cost {
                best_cost = f;
                best = x.to_vec();
            }
        }
        curve.push(best_cost);
        progress(&Progress {
            generation: g + 1,
            generations: search.generations,
            best: best_cost,
            sigma: es.sigma(),
        });
    }
    Ok(Run {
        best,
        best_cost,
        start_cost,
        curve,
        stop,
        flights_flown: flown,
    })
}

/// The tuning record of a run.
pub fn record(cfg: &CheckedTune, run: &Run, tuned: &[&str]) -> TuningRecord {
    TuningRecord {
        tuned: tuned.iter().map(|s| s.to_string()).collect(),
        seed: cfg.raw.seed,
        flights: cfg.set.len(),
        generations: run.curve.len(),
        start_cost: run.start_cost,
        best_cost: run.best_cost,
        best_cost_per_generation: run.curve.clone(),
    }
}

fn sim(cfg: &CheckedTune, sample_time: f64) -> SimConfig {
    SimConfig {
        sample_time,
        duration: cfg.raw.duration,
        ..SimConfig::default()
    }
}

fn z_integral(cfg: &CheckedTune, plant: &Plant, ki: f64) -> Option<Integral> {
    (cfg.raw.z_integral_limit > 0.0).then(|| Integral {
        ki,
        limit: cfg.raw.z_integral_limit * plant.weight(),
    })
}

/// A tuned PID.
#[derive(Debug, Clone)]
pub struct TunedPd {
    /// The gains (a `--gains` file).
    pub gains: PdSet,
    /// The run.
    pub run: Run,
}

/// The PID's coordinates: ln of Kp, Kd per loop, then ln Ki of z when integral action is
/// allowed.
fn pd_point(g: &PdSet, with_ki: bool, ki: f64) -> Vec<f64> {
    let mut x: Vec<f64> = g
        .loops()
        .iter()
        .flat_map(|l| [l.kp.ln(), l.kd.ln()])
        .collect();
    if with_ki {
        x.push(ki.ln());
    }
    x
}

fn pd_gains(x: &[f64], start: &PdSet, integral: impl Fn(f64) -> Option<Integral>) -> PdSet {
    let l = start.loops();
    let g = |k: usize, integral: Option<Integral>| PdGains {
        kp: x[2 * k].exp(),
        kd: x[2 * k + 1].exp(),
        n: l[k].n,
        integral,
    };
    PdSet {
        z: g(0, x.get(8).and_then(|ki| integral(ki.exp()))),
        phi: g(1, None),
        theta: g(2, None),
        psi: g(3, None),
    }
}

/// Starting Ki of z [N/(m·s)]: Ki = Kp (integral time 1 s), so a 15 % weight error is
/// worked off within the 10-s tuning flights. Starting at a tenth of that, both tuners
/// kept an integral too slow to matter, and the flights on heavy airframes set the cost.
fn start_ki(kp: f64) -> f64 {
    kp.max(1e-3)
}

/// Tunes the PID on `plant` (the nominal airframe; each flight perturbs it).
pub fn tune_pd(
    cfg: &CheckedTune,
    plant: &Plant,
    filtering: &Filtering,
    budget_s: Option<f64>,
    progress: &mut dyn FnMut(&Progress),
) -> anfis::Result<TunedPd> {
    let with_ki = cfg.raw.z_integral_limit > 0.0;
    let start = cfg.pd_start;
    if start.loops().iter().any(|l| l.kp <= 0.0 || l.kd <= 0.0) {
        return Err(anfis::Error::at(
            "pd_start",
            "tuning works on ln Kp and ln Kd: every start gain must be > 0",
        ));
    }
    let x0 = pd_point(&start, with_ki, start_ki(start.z.kp));
    let sim = sim(cfg, filtering.sample_time);
    let integral = |ki: f64| z_integral(cfg, plant, ki);
    let prepare = |x: &[f64]| PdCandidate {
        gains: pd_gains(x, &start, integral),
        plant,
        filtering,
    };
    let run = optimize(
        cfg,
        &cfg.raw.pd_search,
        plant,
        &sim,
        x0,
        prepare,
        budget_s,
        progress,
    )?;
    Ok(TunedPd {
        gains: pd_gains(&run.best, &start, integral),
        run,
    })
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
    pub run: Run,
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
            z_integral(cfg, plant, x[GLOBALS].exp())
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
    let sim = sim(cfg, models.filter.sample_time);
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
        run = Run {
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

/// `tune-<controller>.json`: the run and the configuration it ran.
#[derive(Debug, Clone, Serialize)]
pub struct RunFile<'a> {
    /// `anfis` or `pd`.
    pub controller: &'a str,
    /// Why it stopped.
    pub stop: Stop,
    /// Generations run.
    pub generations: usize,
    /// Flights simulated.
    pub flights_flown: usize,
    /// Mean cost of the start point.
    pub start_cost: f64,
    /// Mean cost of the result.
    pub best_cost: f64,
    /// Best cost after each generation.
    pub best_cost_per_generation: &'a [f64],
    /// The configuration.
    pub config: &'a TuneConfig,
}

fn run_file(controller: &str, run: &Run, cfg: &CheckedTune) -> String {
    let f = RunFile {
        controller,
        stop: run.stop,
        generations: run.curve.len(),
        flights_flown: run.flights_flown,
        start_cost: run.start_cost,
        best_cost: run.best_cost,
        best_cost_per_generation: &run.curve,
        config: &cfg.raw,
    };
    let mut s = serde_json::to_string_pretty(&f).expect("a run serializes");
    s.push('\n');
    s
}

/// The tuned models with their provenance: the trained models' own, plus the integral
/// action and the tuning record.
pub fn tuned_models(
    models: &ControllerModels,
    t: &TunedAnfis,
    cfg: &CheckedTune,
) -> [anfis::io::model::Model; 2] {
    let mut tuned = vec!["input_gains", "output_gains", "axis_gains"];
    if cfg.raw.anfis_search.generations > 0 {
        tuned.push("consequents");
    }
    if t.z_integral.is_some() {
        tuned.push("z_integral");
    }
    let rec = record(cfg, &t.run, &tuned);
    let with = |m: &anfis::io::model::Model,
                fis: &Fis,
                integral: Option<Integral>,
                axes: Option<AxisGains>| {
        let provenance = m.provenance.clone().map(|mut p| {
            p.integral = integral;
            p.axis_gains = axes;
            p.tuning = Some(rec.clone());
            p
        });
        anfis::io::model::Model {
            fis: fis.clone(),
            provenance,
            warnings: Vec::new(),
        }
    };
    [
        with(&models.altitude, &t.altitude, t.z_integral, None),
        with(&models.attitude, &t.attitude, None, Some(t.axis_gains)),
    ]
}

/// Writes `altitude.json`, `attitude.json` and `tune-anfis.json` into `dir`, as a set.
pub fn write_anfis(
    dir: &std::path::Path,
    names: [&str; 2],
    models: &ControllerModels,
    t: &TunedAnfis,
    cfg: &CheckedTune,
) -> anfis::Result<()> {
    let [alt, att] = tuned_models(models, t, cfg);
    let texts = [
        anfis::io::model::to_json(&alt.fis, alt.provenance.as_ref()),
        anfis::io::model::to_json(&att.fis, att.provenance.as_ref()),
        run_file("anfis", &t.run, cfg),
    ];
    write_set(dir, &[names[0], names[1], "tune-anfis.json"], &texts)
}

/// Writes `pd-tuned.json` (a `--gains` file) and `tune-pd.json` into `dir`, as a set.
pub fn write_pd(dir: &std::path::Path, t: &TunedPd, cfg: &CheckedTune) -> anfis::Result<()> {
    let mut gains = serde_json::to_string_pretty(&t.gains).expect("gains serialize");
    gains.push('\n');
    write_set(
        dir,
        &["pd-tuned.json", "tune-pd.json"],
        &[gains, run_file("pd", &t.run, cfg)],
    )
}

fn write_set(dir: &std::path::Path, names: &[&str], texts: &[String]) -> anfis::Result<()> {
    if dir.exists() && !dir.is_dir() {
        return Err(anfis::Error::file(dir, None, "is a file, not a directory"));
    }
    std::fs::create_dir_all(dir).map_err(|e| anfis::Error::io(dir, e))?;
    let set: Vec<(std::path::PathBuf, &[u8])> = names
        .iter()
        .zip(texts)
        .map(|(n, t)| (dir.join(n), t.as_bytes()))
        .collect();
    anfis::io::atomic::write_set(&set)
}
