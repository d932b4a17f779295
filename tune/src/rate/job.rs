//! `tune --plant plant.json --loop rate`: per axis, the tuning and judging sets of the
//! identified vehicle, the PID (and, for `anfis`, the ANFIS) tuned on the former, every
//! contender — the vehicle's own gains, PX4 autotune's, the tuned PID, the ANFIS —
//! judged on the latter.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anfis::error::{Error, Result};
use anfis_flight::flightlog::rate::RateAxis;
use anfis_flight::ratemodel::identify::{segment, AxisPlant, PlantFile};
use anfis_flight::ratemodel::series::{self, AxisGains, AxisSeries, Run};
use serde::Serialize;

use super::flights::{calibrate, judging_set, tuning_set, Gust};
use super::laws::{anfis_of, anfis_start, pid_of, AnfisRate, Contender, ANFIS_COORDINATES};
use super::search::{fly_all, judge, search, Judged, RateSearch};
use anfis_firmware::rate_module::{
    RateAnfisAxis, RateAnfisFile, RatePidFile, ANFIS_FILE, PID_FILE,
};

use crate::models::ControllerKind;
use crate::tune::config::CostSpec;

/// A rate tuning run's inputs.
#[derive(Debug, Clone)]
pub struct RateTuneJob {
    /// The plant file.
    pub plant: PathBuf,
    /// The log (`None`: the one the plant file names; its SHA-256 must match).
    pub log: Option<PathBuf>,
    /// Axes (`None`: the plant's).
    pub axes: Option<Vec<RateAxis>>,
    /// What to tune (`anfis` tunes the PID beside it: the baseline is tuned the same
    /// way).
    pub controller: ControllerKind,
    /// The optimizer's settings.
    pub search: RateSearch,
    /// Flight and set cost weights.
    pub cost: CostSpec,
}

/// A tuned axis.
#[derive(Debug, Clone, Serialize)]
pub struct AxisTuned {
    /// The disturbance flown (calibrated).
    pub disturbance: Gust,
    /// The step amplitude of the sets [rad/s].
    pub step_amplitude: f64,
    /// Tuning flights.
    pub tuning_flights: usize,
    /// Judging flights.
    pub judging_flights: usize,
    /// The tuned PID.
    pub pd: AxisGains,
    /// Its tuning-set cost at the start (the vehicle's gains) and at the end.
    pub pd_cost: [f64; 2],
    /// The ANFIS's integral gain and input box, when tuned.
    pub anfis: Option<AnfisSummary>,
    /// Judged on the held-out flights: `vehicle`, `px4_autotune` (when PX4's estimate
    /// gave gains), `pd`, `anfis`.
    pub comparison: BTreeMap<String, Judged>,
    /// The ANFIS system (written to `rate_<axis>.json`).
    #[serde(skip)]
    pub anfis_fis: Option<AnfisRate>,
}

/// The tuned ANFIS's figures.
#[derive(Debug, Clone, Serialize)]
pub struct AnfisSummary {
    /// K_i.
    pub ki: f64,
    /// The input box [e, de].
    pub ranges: [[f64; 2]; 2],
    /// Tuning-set cost at the start (the vehicle's PID as an ANFIS) and the end.
    pub cost: [f64; 2],
}

/// A rate tuning run's result.
#[derive(Debug, Clone, Serialize)]
pub struct RateTuned {
    /// The plant file.
    pub plant: String,
    /// The log flown.
    pub log: String,
    /// Per axis.
    pub axes: BTreeMap<String, AxisTuned>,
}

/// The ANFIS input box from the fitted rows: ±2 × the 99th percentile of |e| (≥ 0.1
/// rad/s) and of |ω̇_f| (≥ 1 rad/s²).
fn ranges(s: &AxisSeries, fitted: &[Run]) -> [[f64; 2]; 2] {
    let pct = |f: &dyn Fn(usize) -> f64, floor: f64| {
        let mut v: Vec<f64> = fitted
            .iter()
            .flat_map(|&(a, b)| a..b)
            .map(|k| f(k).abs())
            .collect();
        v.sort_by(f64::total_cmp);
        let p = v.get(v.len() * 99 / 100).copied().unwrap_or(0.0);
        (2.0 * p).max(floor)
    };
    let e = pct(&|k| series::hold(&s.sp_t, &s.sp, s.t[k]) - s.w[k], 0.1);
    let d = pct(&|k| s.dw[k], 1.0);
    [[-e, e], [-d, d]]
}

/// PX4 autotune's gains flown as PX4 would (the vehicle's FF, limits and filters), when
/// its estimate gave finite ones.
pub fn px4_gains(p: &AxisPlant) -> Option<AxisGains> {
    let g = p.px4_autotune?;
    [g.p, g.i, g.d]
        .iter()
        .all(|v| v.is_finite())
        .then_some(AxisGains {
            p: g.p,
            i: g.i,
            d: g.d,
            ..p.vehicle
        })
}

/// Tunes and judges one axis.
fn axis(
    job: &RateTuneJob,
    p: &AxisPlant,
    s: &AxisSeries,
    split: f64,
    gyro: &series::GyroPath,
) -> Result<AxisTuned> {
    let (_, fitted, held) = segment(s, split);
    let tuning = tuning_set(p, s, &fitted, job.search.seed);
    let judging = judging_set(p, s, &fitted, &held, job.search.seed);
    if judging.is_empty() {
        return Err(Error::at(
            "split",
            "the held-out part is shorter than one judging window",
        ));
    }
    let gust = calibrate(p, gyro, &tuning);
    let v = p.vehicle;
    let pid = search(
        &|x| Ok(Contender::Pid(pid_of(&v, x))),
        vec![0.0; 3],
        &tuning,
        &gust,
        gyro,
        &job.cost,
        &job.search,
    )?;
    let pd = pid_of(&v, &pid.best);
    let mut contenders = vec![("vehicle", Contender::Pid(v))];
    if let Some(g) = px4_gains(p) {
        contenders.push(("px4_autotune", Contender::Pid(g)));
    }
    contenders.push(("pd", Contender::Pid(pd)));
    let mut anfis = None;
    let mut anfis_fis = None;
    if job.controller == ControllerKind::Anfis {
        let box_ = ranges(s, &fitted);
        let make = |x: &[f64]| Ok(Contender::Anfis(anfis_of(&v, box_, x)?));
        let x0 = anfis_start(&v);
        debug_assert_eq!(x0.len(), ANFIS_COORDINATES);
        let r = search(&make, x0, &tuning, &gust, gyro, &job.cost, &job.search)?;
        let a = anfis_of(&v, box_, &r.best)?;
        anfis = Some(AnfisSummary {
            ki: a.ki,
            ranges: box_,
            cost: [r.start_cost, r.best_cost],
        });
        contenders.push(("anfis", Contender::Anfis(a.clone())));
        anfis_fis = Some(a);
    }
    let cs: Vec<Contender> = contenders.iter().map(|c| c.1.clone()).collect();
    let flown = fly_all(&cs, &judging, &gust, gyro, &job.cost, job.search.threads);
    let comparison = contenders
        .iter()
        .zip(&flown)
        .map(|((n, _), f)| (n.to_string(), judge(f, &judging)))
        .collect();
    Ok(AxisTuned {
        step_amplitude: super::flights::step_amplitude(s, &fitted),
        disturbance: gust,
        tuning_flights: tuning.len(),
        judging_flights: judging.len(),
        pd,
        pd_cost: [pid.start_cost, pid.best_cost],
        anfis,
        comparison,
        anfis_fis,
    })
}

impl RateTuneJob {
    /// A job with the default cost and CMA-ES's default population on every core; axes as
    /// `roll,pitch,yaw` text (`None`: the plant's); `generations` must be 1…1000 (errors
    /// name the field).
    pub fn new(
        plant: &Path,
        log: Option<PathBuf>,
        axes: Option<&str>,
        controller: ControllerKind,
        generations: usize,
        seed: u64,
    ) -> Result<RateTuneJob> {
        if !(1..=1000).contains(&generations) {
            return Err(Error::at("generations", "must be 1…1000"));
        }
        let axes = axes.map(|t| RateAxis::parse_list(Some(t))).transpose()?;
        Ok(RateTuneJob {
            plant: plant.to_path_buf(),
            log,
            axes,
            controller,
            search: RateSearch {
                generations,
                population: None,
                sigma: 0.3,
                seed,
                threads: anfis::par::threads(),
            },
            cost: CostSpec::default(),
        })
    }

    /// [`run`], its [`files`] written into `dir`.
    pub fn run_into(&self, dir: &Path) -> Result<RateTuned> {
        let r = run(self)?;
        write(dir, &files(&r)?)?;
        Ok(r)
    }
}

/// Runs `job`.
pub fn run(job: &RateTuneJob) -> Result<RateTuned> {
    let plant = PlantFile::read(&job.plant)?;
    let log_path = job.log.clone().unwrap_or_else(|| PathBuf::from(&plant.log));
    let bytes = anfis::io::read_bytes(&log_path)?;
    if anfis::io::sha256_hex(&bytes) != plant.sha256 {
        return Err(Error::file(
            &log_path,
            None,
            format!(
                "is not the log {} was identified on (SHA-256 differs)",
                job.plant.display()
            ),
        ));
    }
    let log = anfis_flight::flightlog::parse(&log_path, &bytes)?;
    let axes: Vec<RateAxis> = match &job.axes {
        Some(a) => a.clone(),
        None => RateAxis::ALL
            .iter()
            .map(|x| x.0)
            .filter(|x| plant.axes.contains_key(x.name()))
            .collect(),
    };
    let rs = series::extract(&log_path, &log, &axes)?;
    let mut out = BTreeMap::new();
    for (ax, s) in &rs.axes {
        let p = plant
            .axes
            .get(ax.name())
            .ok_or_else(|| Error::at("axis", format!("the plant has no {} axis", ax.name())))?;
        out.insert(
            ax.name().to_string(),
            axis(job, p, s, plant.split, &plant.gyro)?,
        );
    }
    Ok(RateTuned {
        plant: job.plant.display().to_string(),
        log: log_path.display().to_string(),
        axes: out,
    })
}

/// The files of a rate tuning run, (name, bytes): `rate-tuned.json` (the report),
/// `rate-pd.json` (the tuned PID per axis) and, for the ANFIS, `rate_<axis>.json` (the
/// system) and `rate-anfis.json` (per axis its K_i and input box and the vehicle's FF,
/// integrator limit and output filter).
pub fn files(r: &RateTuned) -> Result<Vec<(String, Vec<u8>)>> {
    let mut out = vec![("rate-tuned.json".to_string(), pretty(r))];
    let pd: RatePidFile = r.axes.iter().map(|(k, a)| (k.clone(), a.pd)).collect();
    out.push((PID_FILE.into(), pretty(&pd)));
    let mut meta = RateAnfisFile::new();
    for (name, a) in &r.axes {
        if let Some(f) = &a.anfis_fis {
            out.push((
                format!("rate_{name}.json"),
                anfis::format::model::to_json(&f.fis, None).into_bytes(),
            ));
            let entry = RateAnfisAxis {
                model: format!("rate_{name}.json"),
                ki: f.ki,
                vehicle: f.vehicle,
            };
            meta.insert(name.clone(), entry);
        }
    }
    if !meta.is_empty() {
        out.push((ANFIS_FILE.into(), pretty(&meta)));
    }
    Ok(out)
}

/// Pretty JSON, newline-terminated.
fn pretty<T: Serialize>(v: &T) -> Vec<u8> {
    let mut s = serde_json::to_string_pretty(v).unwrap_or_default();
    s.push('\n');
    s.into_bytes()
}

/// Writes `files` into `dir` (each atomically).
pub fn write(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    for (n, b) in files {
        anfis::io::write_atomic(&dir.join(n), b)?;
    }
    Ok(())
}
