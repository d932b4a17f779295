//! `anfis verify`: the thesis cases flown by the thesis PD, the ANFIS models and the
//! generated code; a held-out random set flown by the thesis PD, the ANFIS models and
//! every fixed-gain PD of the sweep; how faithfully each stage reproduces the one before;
//! and the thesis's claims. Generated code reaches the flights only through a
//! [`FirmwareLoader`].

use std::collections::BTreeMap;
use std::path::Path;

use anfis::control::{Filtering, PdController, PdSet};
use anfis::metrics::FlightMetrics;
use anfis::quad::{InitialCondition, SimConfig, THESIS_DURATION};
use anfis::sweep::Sweep;
use serde::Serialize;

use crate::cases::{thesis_cases, Case, RandomSet};
use crate::claims::Claims;
use crate::controllers::{AnfisController, StepController};
use crate::firmware::{FirmwareLoader, FirmwareRun};
use crate::flight::{deviation, fly, total_itae, Run};
use crate::models::ControllerModels;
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
}

/// Metrics of one case, by controller.
#[derive(Debug, Clone, Serialize)]
pub struct CaseReport {
    /// Case name.
    pub name: String,
    /// Initial condition.
    pub init: InitialCondition,
    /// Metrics per controller.
    pub runs: BTreeMap<String, FlightMetrics>,
    /// Controllers whose flight stopped early, with the reason.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub diverged: BTreeMap<String, String>,
}

/// Mean summed ITAE on the random set, per controller (`null` when a controller did not
/// complete every flight).
#[derive(Debug, Clone, Serialize)]
pub struct MeanItae {
    /// The thesis PD.
    pub pd: Option<f64>,
    /// The best single fixed-gain PD of the sweep.
    #[serde(rename = "best-fixed-pd")]
    pub best_fixed_pd: Option<f64>,
    /// The ANFIS models.
    pub anfis: Option<f64>,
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
    pub mean_itae: MeanItae,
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
    /// `z`, `phi`, `theta` or `psi`.
    pub axis: &'static str,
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
    pub flights: Vec<BTreeMap<String, Run>>,
}

impl VerifyReport {
    /// What was checked and not met, one line each (empty: the verification passed).
    pub fn unmet(&self) -> Vec<String> {
        let mut out = self.claims.unmet();
        for c in &self.cases {
            for (run, why) in &c.diverged {
                if run != "pd" {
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
    let anfis = || AnfisController::new(&m.altitude.fis, &m.attitude.fis, f, 0.0, [0.0; 4]);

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
        let mut runs: BTreeMap<String, Run> = BTreeMap::new();
        let mut diverged = BTreeMap::new();
        let mut record = |name: &str, run: Run, fault: Option<&str>| {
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
                    axis: anfis::AXES[x.axis],
                    max_abs_error: x.max_abs_error,
                    t: x.t,
                });
            }
        }
    }
    let random = random_set(cfg, &mut divergences)?;
    let claims = Claims::measure(&cases, &fidelity);
    Ok(VerifyReport {
        cases,
        fidelity,
        random,
        claims,
        thesis_fidelity: crate::thesis::fidelity(plant, &flights)?,
        readings: crate::thesis::readings(plant, sim.sample_time)?,
        excursions,
        divergences,
        failures,
        flights,
    })
}

/// The summed ITAE of every controller on every random case (in parallel, the result
/// independent of the thread count); flights that stop early have none.
fn random_set(cfg: &VerifyConfig, divergences: &mut Vec<String>) -> anfis::Result<RandomReport> {
    let m = cfg.models;
    let plant = &cfg.sweep.plant;
    let sim = sim_config(m);
    let f = m.filter;
    let set = cfg.random.cases();
    let mut names = vec!["pd".to_string(), "anfis".to_string()];
    names.extend(
        cfg.sweep
            .variants
            .iter()
            .map(|v| format!("variant:{}", v.name)),
    );
    let fly_all = |case: &Case| -> anfis::Result<Vec<Result<f64, String>>> {
        let (thesis, variants) = filterings(cfg, &sim);
        let pd = |g: &PdSet, f: &Filtering| PdController::new(plant, g, f, [0.0; 4]);
        let mut out = Vec::with_capacity(names.len());
        let mut push = |r: Run| {
            out.push(match r.diverged() {
                None => Ok(total_itae(&r.metrics)),
                Some(why) => Err(why.to_string()),
            })
        };
        push(fly(plant, &sim, case, &mut pd(&PdSet::THESIS, &thesis))?);
        let mut a = AnfisController::new(&m.altitude.fis, &m.attitude.fis, f, 0.0, [0.0; 4]);
        push(fly(plant, &sim, case, &mut a)?);
        for v in &cfg.sweep.variants {
            push(fly(plant, &sim, case, &mut pd(&v.gains, &variants))?);
        }
        Ok(out)
    };
    let results = anfis::par::map_chunks(set.len(), 1, |k, _| fly_all(&set[k]));
    let mut itae: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
    for (case, r) in set.iter().zip(results) {
        for (name, v) in names.iter().zip(r?) {
            match v {
                Ok(x) => itae.entry(name).or_default().push(x),
                Err(why) => divergences.push(format!("{} / {name}: {why}", case.name)),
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
    let mean_itae = MeanItae {
        pd: mean("pd"),
        best_fixed_pd: best.as_ref().map(|b| b.1),
        anfis: mean("anfis"),
    };
    let winner = match (mean_itae.anfis, mean_itae.best_fixed_pd) {
        (Some(a), Some(b)) if a < b => Winner::Anfis,
        (Some(_), Some(_)) => Winner::BestFixedPd,
        _ => Winner::Undecided,
    };
    Ok(RandomReport {
        set: cfg.random.clone(),
        mean_itae,
        best_fixed_variant: best.map(|b| b.0),
        variants_mean_itae,
        winner,
    })
}
