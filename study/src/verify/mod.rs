//! `anfis verify`: the thesis cases flown by the thesis PD, the ANFIS models and the
//! generated code; a held-out random set flown by the thesis PD, the ANFIS models and
//! every fixed-gain PD of the sweep; a robustness set on perturbed airframes; the
//! envelope — every vertex of the perturbation box from a fixed hard set of starts; how
//! faithfully each stage reproduces the one before; the thesis's claims and the tuning
//! goal. Generated code reaches the flights only through a [`FirmwareLoader`].

mod config;
pub mod envelope;
pub mod goal;
mod lineup;
pub mod random;
pub mod robust;

use std::collections::BTreeMap;
use std::path::Path;

use anfis_flight::control::{ErrorSignals, Filtering, PdController, PdSet};
use serde::Serialize;

pub use config::{RobustSpec, VerifyConfig};
pub use envelope::EnvelopeReport;
pub use goal::Goal;
pub use random::{RandomReport, Winner};
pub use robust::RobustReport;

use crate::cases::{thesis_cases, RandomSet};
use crate::claims::Claims;
use crate::controllers::StepController;
use crate::flight::{deviation, fly, CaseReport, CaseRun};
use crate::models::ControllerModels;
use crate::thesis::{FidelityRow, Reading};
use anfis_firmware::{FirmwareLoader, FirmwareRun};
use config::{filterings, sim_config};
use lineup::contenders;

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
        let sweep = anfis_flight::sweep::SweepConfig::load(self.sweep)?;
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

/// An axis of a run whose error grew beyond where it started (see
/// [`anfis_flight::metrics::excursions`]).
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
    /// The envelope.
    pub envelope: EnvelopeReport,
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
    /// Thesis-case and random-set flights that were lost, each with when and why (a
    /// measurement, reported; the ANFIS and generated runs of the thesis cases also fail
    /// the verification).
    pub lost_flights: Vec<String>,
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
            for (run, why) in &c.lost {
                if crate::criteria::is_ours(run) {
                    out.push(format!("{} / {run} lost: {why}", c.name));
                }
            }
        }
        out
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

    let mut lost_flights = Vec::new();
    let mut cases = Vec::new();
    let mut flights = Vec::new();
    for case in thesis_cases() {
        let mut runs: BTreeMap<String, CaseRun> = BTreeMap::new();
        let mut lost = BTreeMap::new();
        let mut record = |name: &str, run: CaseRun, fault: Option<&str>| {
            let why = match (fault, run.lost()) {
                (Some(fault), _) => Some(format!("generated code failed: {fault}")),
                (None, Some(l)) => Some(l.reason.to_string()),
                (None, None) => None,
            };
            if let Some(why) = why {
                let t = run.lost().map_or(0.0, |l| l.t);
                lost_flights.push(format!(
                    "{} / {name}: stopped at t = {t:.2} s ({why})",
                    case.name
                ));
                lost.insert(name.to_string(), why);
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
            let mut c = StepController::new(steps.as_mut(), ErrorSignals::of(&f, [0.0; 4]));
            let flown = fly(plant, &sim, &case, &mut c)?;
            record(run.name(), flown, c.fault());
        }
        cases.push(CaseReport {
            name: case.name.clone(),
            init: case.init,
            runs: runs.iter().map(|(k, r)| (k.clone(), r.metrics)).collect(),
            lost,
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
            for x in anfis_flight::metrics::excursions(&run.flight, [0.0; 4]) {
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
    let (random, best_fixed) = random::random_set(cfg, &mut lost_flights)?;
    let robust = robust::robust_set(cfg, best_fixed)?;
    let envelope = envelope::envelope(cfg, best_fixed)?;
    let monotone =
        [&m.altitude.fis, &m.attitude.fis].map(|f| Some(crate::surface::monotonicity(f).share));
    let goal = Goal::measure(&random, &robust, &envelope, monotone);
    let claims = Claims::measure(&cases, &fidelity);
    Ok(VerifyReport {
        cases,
        fidelity,
        random,
        robust,
        envelope,
        goal,
        claims,
        thesis_fidelity: crate::thesis::fidelity(plant, &flights)?,
        readings: crate::thesis::readings(plant, sim.sample_time)?,
        excursions,
        lost_flights,
        failures,
        flights,
    })
}
