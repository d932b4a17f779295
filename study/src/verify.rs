//! `anfis verify`: the thesis cases flown by the thesis PD, the ANFIS models and the
//! generated code; a held-out random set flown by the thesis PD, the ANFIS models and
//! every fixed-gain PD of the sweep; how faithfully each stage reproduces the one before;
//! and the thesis's claims. Generated code reaches the flights only through a
//! [`FirmwareLoader`].

use std::collections::BTreeMap;
use std::path::Path;

use anfis::control::{Filtering, PdController, PdSet};
use anfis::quad::{SimConfig, THESIS_DURATION};
use anfis::sweep::Sweep;
use serde::Serialize;

use crate::cases::{thesis_cases, RandomSet};
use crate::claims::Claims;
use crate::contenders::{figures, fly_set, Contender, SetFigures};
use crate::controllers::StepController;
use crate::criteria::{GOAL_RATIO, GOAL_SUCCESS};
use crate::firmware::{FirmwareLoader, FirmwareRun};
use crate::flight::{deviation, fly, CaseReport, CaseRun};
use crate::models::ControllerModels;
use crate::sets::{SetFlight, SetSpec};
use crate::thesis::{FidelityRow, Reading};

/// What to verify.
pub struct VerifyConfig<'a> {
    /// The controller models.
    pub models: &'a ControllerModels,
    /// The sweep: its plant, its seed (the random set is held out from it) and its gain
    /// variants (which compete as fixed-gain PD controllers).
    pub sweep: &'a Sweep,
    /// The generated sets, laid out as `generated/`.
    pub generated: &'a Path,
    /// The random set.
    pub random: RandomSet,
    /// The generated runs to fly.
    pub firmware: Vec<FirmwareRun>,
    /// How the thesis PD computes ė ([`Filtering::THESIS`] for the thesis's Simulink
    /// model); its sample time is the models'.
    pub thesis_pd: Filtering,
    /// The ANFIS models before tuning, when the shipped ones are tuned.
    pub imitation: Option<&'a ControllerModels>,
    /// The tuned PID (it computes ė as the models do).
    pub tuned_pd: Option<PdSet>,
    /// The robustness set: its size and what it is drawn from.
    pub robust: RobustSpec,
}

/// What `anfis verify` is asked, before its files are read.
#[derive(Debug, Clone)]
pub struct VerifyRequest<'a> {
    /// The models' directory: the shipped models, and the imitation models and the tuned
    /// PID's gains when they are there.
    pub models: &'a Path,
    /// The generated sets, laid out as `generated/`.
    pub generated: &'a Path,
    /// The sweep configuration.
    pub sweep: &'a Path,
    /// Random initial conditions.
    pub random: usize,
    /// Robustness flights.
    pub robust: usize,
    /// How the thesis PD computes ė.
    pub thesis_pd: Filtering,
    /// The generated runs to fly.
    pub firmware: Vec<FirmwareRun>,
}

impl VerifyRequest<'_> {
    /// Reads every file the request names and flies everything (see [`verify`]).
    pub fn run(&self, loader: &mut dyn FirmwareLoader) -> anfis::Result<VerifyReport> {
        RandomSet::check(self.random)?;
        if self.robust > crate::cases::MAX_RANDOM {
            return Err(anfis::Error::at(
                "robust",
                format!("at most {} flights", crate::cases::MAX_RANDOM),
            ));
        }
        let models = ControllerModels::load(self.models)?;
        let sweep = anfis::sweep::SweepConfig::load(self.sweep)?;
        let imitation = ControllerModels::load_imitation(self.models)?;
        let tuned_path = self.models.join(crate::models::TUNED_PD);
        let tuned_pd = if tuned_path.is_file() {
            let g: PdSet = anfis::io::json::read(&tuned_path)?;
            g.check().map_err(|e| e.in_file(&tuned_path))?;
            Some(g)
        } else {
            None
        };
        let cfg = VerifyConfig {
            models: &models,
            sweep: &sweep,
            generated: self.generated,
            random: RandomSet::new(self.random, sweep.raw.seed)?,
            firmware: self.firmware.clone(),
            thesis_pd: self.thesis_pd,
            imitation: imitation.as_ref(),
            tuned_pd,
            robust: RobustSpec {
                n: self.robust,
                ..RobustSpec::default()
            },
        };
        verify(&cfg, loader)
    }
}

/// The robustness set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustSpec {
    /// Flights.
    pub n: usize,
    /// What they are drawn from.
    pub spec: SetSpec,
}

impl Default for RobustSpec {
    /// 100 flights: a third of them setpoint steps, every one on its own airframe.
    fn default() -> Self {
        RobustSpec {
            n: 100,
            spec: SetSpec::default(),
        }
    }
}

/// One figure per compared controller (`null` when it was not flown: no tuned PID, no
/// imitation models).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PerController<T> {
    /// The thesis PD.
    pub pd: Option<T>,
    /// The best single fixed-gain PD of the sweep.
    #[serde(rename = "best-fixed-pd")]
    pub best_fixed_pd: Option<T>,
    /// The tuned PID.
    #[serde(rename = "tuned-pd")]
    pub tuned_pd: Option<T>,
    /// The ANFIS models before tuning.
    #[serde(rename = "anfis-imitation")]
    pub anfis_imitation: Option<T>,
    /// The shipped ANFIS models.
    pub anfis: Option<T>,
}

impl<T: Copy> PerController<T> {
    fn from_fn(f: impl Fn(&str) -> Option<T>) -> Self {
        PerController {
            pd: f("pd"),
            best_fixed_pd: f("best-fixed-pd"),
            tuned_pd: f("tuned-pd"),
            anfis_imitation: f("anfis-imitation"),
            anfis: f("anfis"),
        }
    }

    /// (name, value) pairs in report order.
    pub fn entries(&self) -> [(&'static str, Option<T>); 5] {
        [
            ("pd", self.pd),
            ("best-fixed-pd", self.best_fixed_pd),
            ("tuned-pd", self.tuned_pd),
            ("anfis-imitation", self.anfis_imitation),
            ("anfis", self.anfis),
        ]
    }
}

/// The robustness set's results.
#[derive(Debug, Clone, Serialize)]
pub struct RobustReport {
    /// Flights.
    pub n: usize,
    /// The generator's seed (the sweep's, mixed with [`crate::sets::ROBUST_SALT`]).
    pub seed: u64,
    /// What the airframes (`perturbations`), initial conditions (`init`) and setpoint
    /// steps (`steps`) are drawn from; flattened into the JSON object.
    #[serde(flatten)]
    pub set: SetSpec,
    /// Share of flights flown successfully: 20 s without divergence, every axis inside its
    /// 2 % band from 10 s on, at most 0.5 s at a PWM limit.
    pub success_rate: PerController<f64>,
    /// Mean summed ITAE of the flights that did not diverge.
    pub mean_itae: PerController<f64>,
    /// The largest.
    pub worst_itae: PerController<f64>,
    /// Flights that diverged.
    pub diverged: PerController<usize>,
}

impl Goal {
    /// Each part of the goal missed, one line (a part not measured is missed).
    pub fn misses(&self) -> Vec<String> {
        let pct = |v: Option<f64>| {
            v.map_or_else(|| "not measured".into(), |v| format!("{:.0} %", 100.0 * v))
        };
        let ratio = |v: Option<f64>| v.map_or_else(|| "not measured".into(), |v| format!("{v:.3}"));
        let mut out = Vec::new();
        for (set, r) in [
            ("random", self.random_itae_ratio),
            ("robustness", self.robust_itae_ratio),
        ] {
            if !r.is_some_and(|r| r <= GOAL_RATIO) {
                out.push(format!(
                    "{set} set: mean ITAE ratio to the tuned PID {} (goal ≤ {GOAL_RATIO})",
                    ratio(r)
                ));
            }
        }
        let ok = match (self.anfis_success_rate, self.tuned_pd_success_rate) {
            (Some(a), Some(p)) => a >= p && a >= GOAL_SUCCESS,
            _ => false,
        };
        if !ok {
            out.push(format!(
                "robust success {} vs the tuned PID's {} (goal ≥ both {:.0} % and the PID's)",
                pct(self.anfis_success_rate),
                pct(self.tuned_pd_success_rate),
                100.0 * GOAL_SUCCESS
            ));
        }
        out
    }
}

/// The tuning goal: on the random and robustness sets the shipped ANFIS's mean ITAE at
/// most 0.8 × the tuned PID's, its robust success rate at least the tuned PID's and at
/// least 99 %. Reported, not a verification failure: it is this project's target, not a
/// claim of the thesis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Goal {
    /// mean ITAE(anfis) / mean ITAE(tuned-pd) on the random set.
    pub random_itae_ratio: Option<f64>,
    /// The same on the robustness set.
    pub robust_itae_ratio: Option<f64>,
    /// The ANFIS's robust success rate.
    pub anfis_success_rate: Option<f64>,
    /// The tuned PID's.
    pub tuned_pd_success_rate: Option<f64>,
    /// Every part met.
    pub met: bool,
}

/// Which controller has the lower mean ITAE on the random set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Winner {
    /// The ANFIS models.
    Anfis,
    /// The best fixed-gain PD.
    BestFixedPd,
    /// Not every controller completed the set.
    Undecided,
}

/// The random set's results.
#[derive(Debug, Clone, Serialize)]
pub struct RandomReport {
    /// The set.
    #[serde(flatten)]
    pub set: RandomSet,
    /// Mean ITAE per controller.
    pub mean_itae: PerController<f64>,
    /// The sweep variant with the lowest mean ITAE.
    pub best_fixed_variant: Option<String>,
    /// Mean ITAE of every variant that completed the set.
    pub variants_mean_itae: BTreeMap<String, f64>,
    /// Who wins.
    pub winner: Winner,
}

/// An axis of a run whose error grew beyond where it started (see
/// [`anfis::metrics::excursions`]).
#[derive(Debug, Clone, Serialize)]
pub struct ExcursionRecord {
    /// Case.
    pub case: String,
    /// Controller.
    pub run: String,
    /// The axis.
    pub axis: anfis::Axis,
    /// max |e| [m or rad].
    pub max_abs_error: f64,
    /// When [s].
    pub t: f64,
}

/// Everything `verify` measured; `verify --json` prints it.
#[derive(Debug, Clone, Serialize)]
pub struct VerifyReport {
    /// The thesis cases.
    pub cases: Vec<CaseReport>,
    /// Largest deviation of each generated run from the ANFIS run (and of the ANFIS run
    /// from its teacher when that is a single PD), over the thesis cases; `null` when the
    /// run could not fly.
    pub fidelity: BTreeMap<String, Option<f64>>,
    /// The random set.
    pub random: RandomReport,
    /// The robustness set.
    pub robust: RobustReport,
    /// The tuning goal.
    pub goal: Goal,
    /// The thesis's headline claims, measured.
    pub claims: Claims,
    /// Every checkable claim of the thesis against this reproduction.
    pub thesis_fidelity: Vec<FidelityRow>,
    /// The thesis PD's figures under each documented reading of its Simulink model.
    pub readings: Vec<Reading>,
    /// Axes of the thesis cases' runs whose error grew beyond where it started.
    pub excursions: Vec<ExcursionRecord>,
    /// Flights that stopped early (a measurement, reported; the ANFIS and generated runs
    /// of the thesis cases also fail the verification).
    pub divergences: Vec<String>,
    /// What could not be run at all (generated code that does not build or load).
    pub failures: Vec<String>,
    /// The flights of each thesis case, by controller (for plots).
    #[serde(skip)]
    pub flights: Vec<BTreeMap<String, CaseRun>>,
}

impl VerifyReport {
    /// What was checked and not met, one line each (empty: the verification passed).
    pub fn unmet(&self) -> Vec<String> {
        let mut out = self.claims.unmet();
        for c in &self.cases {
            for (run, why) in &c.diverged {
                if crate::criteria::is_ours(run) {
                    out.push(format!("{} / {run} stopped early: {why}", c.name));
                }
            }
        }
        out
    }
}

/// How the PDs compute ė: the thesis PD as the thesis simulated it (trapezoidal filter,
/// the thesis preset), the sweep's variants as they flew for the training data; both at
/// the flights' sample time.
fn filterings(cfg: &VerifyConfig, sim: &SimConfig) -> (Filtering, Filtering) {
    let thesis = Filtering {
        sample_time: sim.sample_time,
        ..cfg.thesis_pd
    };
    let variants = Filtering {
        sample_time: sim.sample_time,
        ..cfg.sweep.filtering
    };
    (thesis, variants)
}

fn sim_config(models: &ControllerModels) -> SimConfig {
    SimConfig {
        sample_time: models.filter.sample_time,
        duration: THESIS_DURATION,
        ..SimConfig::default()
    }
}

/// Flies everything. Failures to build or load generated code are recorded in the report
/// (the other runs still fly); bad input is an error.
pub fn verify(cfg: &VerifyConfig, loader: &mut dyn FirmwareLoader) -> anfis::Result<VerifyReport> {
    let m = cfg.models;
    let plant = &cfg.sweep.plant;
    let sim = sim_config(m);
    let f = m.filter;
    let (thesis, variants) = filterings(cfg, &sim);
    let thesis_pd = || PdController::new(plant, &PdSet::THESIS, &thesis, [0.0; 4]);
    let pd = |gains: &PdSet| PdController::new(plant, gains, &variants, [0.0; 4]);
    let anfis = || m.controller([0.0; 4]);

    let mut failures = Vec::new();
    let mut firmware = Vec::new();
    for run in &cfg.firmware {
        match loader.load(cfg.generated, *run) {
            Ok(steps) => firmware.push((*run, steps)),
            Err(why) => failures.push(format!("{}: {why}", run.name())),
        }
    }

    let mut divergences = Vec::new();
    let mut cases = Vec::new();
    let mut flights = Vec::new();
    for case in thesis_cases() {
        let mut runs: BTreeMap<String, CaseRun> = BTreeMap::new();
        let mut diverged = BTreeMap::new();
        let mut record = |name: &str, run: CaseRun, fault: Option<&str>| {
            let why = match (fault, run.diverged()) {
                (Some(fault), _) => Some(format!("generated code failed: {fault}")),
                (None, Some(why)) => Some(why.to_string()),
                (None, None) => None,
            };
            if let Some(why) = why {
                let t = run.flight.diverged.as_ref().map_or(0.0, |(t, _)| *t);
                divergences.push(format!(
                    "{} / {name}: stopped at t = {t:.2} s ({why})",
                    case.name
                ));
                diverged.insert(name.to_string(), why);
            }
            runs.insert(name.to_string(), run);
        };
        record("pd", fly(plant, &sim, &case, &mut thesis_pd())?, None);
        record("anfis", fly(plant, &sim, &case, &mut anfis())?, None);
        for (name, c) in contenders(cfg, &sim) {
            if matches!(name, "tuned-pd" | "anfis-imitation") {
                let mut ctl = c.controller(plant, [0.0; 4]);
                record(name, fly(plant, &sim, &case, ctl.as_mut())?, None);
            }
        }
        for (run, steps) in firmware.iter_mut() {
            let mut c = StepController::new(steps.as_mut(), f.signals([0.0; 4]));
            let flown = fly(plant, &sim, &case, &mut c)?;
            record(run.name(), flown, c.fault());
        }
        cases.push(CaseReport {
            name: case.name.clone(),
            init: case.init,
            runs: runs.iter().map(|(k, r)| (k.clone(), r.metrics)).collect(),
            diverged,
        });
        flights.push(runs);
    }

    // Fidelity: each generated run against the ANFIS run, worst over the thesis cases.
    let mut fidelity = BTreeMap::new();
    for run in &cfg.firmware {
        let name = run.name();
        let worst = flights
            .iter()
            .map(|runs| {
                Some(deviation(
                    &runs.get(name)?.flight,
                    &runs.get("anfis")?.flight,
                ))
            })
            .try_fold(0.0f64, |m, d| d.map(|d| m.max(d)));
        fidelity.insert(name.to_string(), worst);
    }
    // The ANFIS run against its teacher, when the teacher is a single PD.
    if let [teacher] = cfg.sweep.variants.as_slice() {
        let mut worst = 0.0f64;
        for (case, runs) in thesis_cases().iter().zip(&flights) {
            let t = fly(plant, &sim, case, &mut pd(&teacher.gains))?;
            worst = worst.max(deviation(&t.flight, &runs["anfis"].flight));
        }
        fidelity.insert("anfis-vs-teacher".into(), Some(worst));
    }

    let mut excursions = Vec::new();
    for (case, runs) in cases.iter().zip(&flights) {
        for (name, run) in runs {
            for x in anfis::metrics::excursions(&run.flight, [0.0; 4]) {
                excursions.push(ExcursionRecord {
                    case: case.name.clone(),
                    run: name.clone(),
                    axis: anfis::Axis::ALL[x.axis],
                    max_abs_error: x.max_abs_error,
                    t: x.t,
                });
            }
        }
    }
    let (random, best_fixed) = random_set(cfg, &mut divergences)?;
    let robust = robust_set(cfg, best_fixed)?;
    let goal = goal(&random, &robust);
    let claims = Claims::measure(&cases, &fidelity);
    Ok(VerifyReport {
        cases,
        fidelity,
        random,
        robust,
        goal,
        claims,
        thesis_fidelity: crate::thesis::fidelity(plant, &flights)?,
        readings: crate::thesis::readings(plant, sim.sample_time)?,
        excursions,
        divergences,
        failures,
        flights,
    })
}

/// The contenders other than the sweep's variants, by name, as this verification has them.
fn contenders<'a>(cfg: &'a VerifyConfig, sim: &SimConfig) -> Vec<(&'static str, Contender<'a>)> {
    let (thesis, _) = filterings(cfg, sim);
    let mut out = vec![(
        "pd",
        Contender::Pd {
            gains: PdSet::THESIS,
            filtering: thesis,
        },
    )];
    if let Some(g) = cfg.tuned_pd {
        out.push((
            "tuned-pd",
            Contender::Pd {
                gains: g,
                filtering: Filtering {
                    sample_time: sim.sample_time,
                    ..cfg.models.filter.filtering()
                },
            },
        ));
    }
    if let Some(m) = cfg.imitation {
        out.push(("anfis-imitation", Contender::Anfis(m)));
    }
    out.push(("anfis", Contender::Anfis(cfg.models)));
    out
}

/// The random set (nominal airframe, regulation from random initial conditions): every
/// contender and every sweep variant, in parallel (the result does not depend on the
/// thread count). Returns the report and the best variant's gains.
fn random_set(
    cfg: &VerifyConfig,
    divergences: &mut Vec<String>,
) -> anfis::Result<(RandomReport, Option<PdSet>)> {
    let plant = &cfg.sweep.plant;
    let sim = sim_config(cfg.models);
    let (_, variant_filter) = filterings(cfg, &sim);
    let mut named: Vec<(String, Contender)> = contenders(cfg, &sim)
        .into_iter()
        .map(|(n, c)| (n.to_string(), c))
        .collect();
    for v in &cfg.sweep.variants {
        named.push((
            format!("variant:{}", v.name),
            Contender::Pd {
                gains: v.gains,
                filtering: variant_filter,
            },
        ));
    }
    let names: Vec<&str> = named.iter().map(|(n, _)| n.as_str()).collect();
    let set: Vec<SetFlight> = cfg
        .random
        .cases()
        .into_iter()
        .map(|c| SetFlight {
            name: c.name,
            init: c.init,
            setpoint: [0.0; 4],
            perturbation: anfis::quad::Perturbation::NONE,
        })
        .collect();
    let refs: Vec<&Contender> = named.iter().map(|(_, c)| c).collect();
    let outcomes = fly_set(plant, &sim, &set, &refs)?;
    let mut itae: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
    for (&name, runs) in names.iter().zip(&outcomes) {
        for (case, o) in set.iter().zip(runs) {
            if o.diverged {
                divergences.push(format!("{} / {name}: diverged", case.name));
            } else {
                itae.entry(name).or_default().push(o.itae);
            }
        }
    }
    let mean = |name: &str| {
        itae.get(name)
            .filter(|v| v.len() == set.len() && !v.is_empty())
            .map(|v| v.iter().sum::<f64>() / v.len() as f64)
    };
    let variants_mean_itae: BTreeMap<String, f64> = cfg
        .sweep
        .variants
        .iter()
        .filter_map(|v| Some((v.name.clone(), mean(&format!("variant:{}", v.name))?)))
        .collect();
    let best = variants_mean_itae
        .iter()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, v)| (k.clone(), *v));
    let best_gains = best
        .as_ref()
        .and_then(|(n, _)| cfg.sweep.variants.iter().find(|v| &v.name == n))
        .map(|v| v.gains);
    let mean_itae = PerController::from_fn(|n| match n {
        "best-fixed-pd" => best.as_ref().map(|b| b.1),
        n => mean(n),
    });
    let winner = match (mean_itae.anfis, mean_itae.best_fixed_pd) {
        (Some(a), Some(b)) if a < b => Winner::Anfis,
        (Some(_), Some(_)) => Winner::BestFixedPd,
        _ => Winner::Undecided,
    };
    Ok((
        RandomReport {
            set: cfg.random.clone(),
            mean_itae,
            best_fixed_variant: best.map(|b| b.0),
            variants_mean_itae,
            winner,
        },
        best_gains,
    ))
}

/// The robustness set: the five controllers on perturbed airframes, regulation and
/// setpoint steps.
fn robust_set(cfg: &VerifyConfig, best_fixed: Option<PdSet>) -> anfis::Result<RobustReport> {
    let plant = &cfg.sweep.plant;
    let sim = sim_config(cfg.models);
    let (_, variant_filter) = filterings(cfg, &sim);
    let mut named = contenders(cfg, &sim);
    if let Some(g) = best_fixed {
        named.push((
            "best-fixed-pd",
            Contender::Pd {
                gains: g,
                filtering: variant_filter,
            },
        ));
    }
    let seed = cfg.sweep.raw.seed ^ crate::sets::ROBUST_SALT;
    let set = cfg.robust.spec.draw("robust", cfg.robust.n, seed);
    let refs: Vec<&Contender> = named.iter().map(|(_, c)| c).collect();
    let outcomes = fly_set(plant, &sim, &set, &refs)?;
    let figs: BTreeMap<&str, SetFigures> = named
        .iter()
        .zip(&outcomes)
        .map(|((n, _), o)| (*n, figures(o)))
        .collect();
    Ok(RobustReport {
        n: set.len(),
        seed,
        set: cfg.robust.spec.clone(),
        success_rate: PerController::from_fn(|n| figs.get(n).and_then(|f| f.success_rate)),
        mean_itae: PerController::from_fn(|n| figs.get(n).and_then(|f| f.mean_itae)),
        worst_itae: PerController::from_fn(|n| figs.get(n).and_then(|f| f.worst_itae)),
        diverged: PerController::from_fn(|n| figs.get(n).map(|f| f.diverged)),
    })
}

/// The tuning goal, measured.
fn goal(random: &RandomReport, robust: &RobustReport) -> Goal {
    let ratio = |a: Option<f64>, b: Option<f64>| Some(a? / b?).filter(|r| r.is_finite());
    let g = Goal {
        random_itae_ratio: ratio(random.mean_itae.anfis, random.mean_itae.tuned_pd),
        robust_itae_ratio: ratio(robust.mean_itae.anfis, robust.mean_itae.tuned_pd),
        anfis_success_rate: robust.success_rate.anfis,
        tuned_pd_success_rate: robust.success_rate.tuned_pd,
        met: false,
    };
    let met = g.random_itae_ratio.is_some_and(|r| r <= GOAL_RATIO)
        && g.robust_itae_ratio.is_some_and(|r| r <= GOAL_RATIO)
        && match (g.anfis_success_rate, g.tuned_pd_success_rate) {
            (Some(a), Some(p)) => a >= p && a >= GOAL_SUCCESS,
            _ => false,
        };
    Goal { met, ..g }
}
