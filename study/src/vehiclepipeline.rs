//! `anfis pipeline` on a config with a `vehicle` section: a vehicle's own log to a rate
//! controller for it — identify (closed loop) → validate (closed-loop replay of the
//! held-out part) → tune the PID and the ANFIS on the identified plant → the PX4 rate
//! module → a report. An axis whose closed-loop validation is poor is flown by the
//! vehicle's own gains in the module and left out of the headline comparison: tuned gains
//! on a model the data did not confirm are not presented as trustworthy.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anfis_flight::flightlog::rate::RateAxis;
use anfis_flight::ratemodel::identify::{identify_file, AxisPlant, PlantFile};
use anfis_flight::ratemodel::series::AxisGains;
use serde::{Deserialize, Serialize};

use crate::models::ControllerKind;
use crate::rate::job::{AxisTuned, RateTuneJob, RateTuned};
use crate::rate::search::Judged;

/// The `vehicle` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSection {
    /// The PX4 log, relative to the pipeline file.
    pub log: PathBuf,
    /// Fraction of the segment fitted (default 0.7).
    #[serde(default = "default_split")]
    pub split: f64,
    /// Axes (default all three).
    #[serde(default)]
    pub axes: Option<Vec<String>>,
}

fn default_split() -> f64 {
    0.7
}

/// The `tune` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleTune {
    /// CMA-ES generations per search.
    #[serde(default = "default_generations")]
    pub generations: usize,
    /// Seed.
    #[serde(default = "default_seed")]
    pub seed: u64,
}

fn default_generations() -> usize {
    30
}

fn default_seed() -> u64 {
    1
}

impl Default for VehicleTune {
    fn default() -> Self {
        VehicleTune {
            generations: default_generations(),
            seed: default_seed(),
        }
    }
}

/// A pipeline file with a `vehicle` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehiclePipelineConfig {
    /// The log and its split.
    pub vehicle: VehicleSection,
    /// The tuning.
    #[serde(default)]
    pub tune: VehicleTune,
}

/// A checked vehicle pipeline.
#[derive(Debug, Clone)]
pub struct CheckedVehiclePipeline {
    /// The log.
    pub log: PathBuf,
    /// The split.
    pub split: f64,
    /// `roll,pitch,yaw` text of the axes.
    pub axes: String,
    /// The tuning.
    pub tune: VehicleTune,
}

/// Whether the pipeline file at `path` has a `vehicle` section.
pub fn names_a_vehicle(path: &Path) -> anfis::Result<bool> {
    let v: serde_json::Value = anfis::io::json::from_str(path, &anfis::io::read_text(path)?)?;
    Ok(v.get("vehicle").is_some())
}

impl VehiclePipelineConfig {
    /// Reads and checks the file; errors name the field.
    pub fn load(path: &Path) -> anfis::Result<CheckedVehiclePipeline> {
        let cfg: VehiclePipelineConfig =
            anfis::io::json::from_str(path, &anfis::io::read_text(path)?)?;
        let s = cfg.vehicle.split;
        if !(s > 0.0 && s < 1.0) {
            return Err(anfis::Error::field(
                path,
                "vehicle.split",
                "must be between 0 and 1 (exclusive)",
            ));
        }
        let axes = cfg
            .vehicle
            .axes
            .clone()
            .unwrap_or_else(|| vec!["roll".into(), "pitch".into(), "yaw".into()])
            .join(",");
        RateAxis::parse_list(Some(&axes)).map_err(|e| e.within("vehicle").in_file(path))?;
        if !(1..=1000).contains(&cfg.tune.generations) {
            return Err(anfis::Error::field(
                path,
                "tune.generations",
                "must be 1…1000",
            ));
        }
        Ok(CheckedVehiclePipeline {
            log: path
                .parent()
                .unwrap_or(Path::new("."))
                .join(&cfg.vehicle.log),
            split: s,
            axes,
            tune: cfg.tune,
        })
    }
}

/// Why an axis's model is (not) trusted.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trust {
    /// Whether the tuned controllers of this axis are presented and shipped.
    pub trusted: bool,
    /// The reasons it is not (empty when trusted).
    pub why_not: Vec<String>,
}

/// The validation rule: the held-out closed-loop R² not below the delayed setpoint's
/// (−0.01), within 0.1 of the FIR ceiling, and no parameter pinned at a bound that is
/// not physics.
pub fn trust(p: &AxisPlant) -> Trust {
    let h = &p.held_out;
    let mut why = Vec::new();
    // A NaN figure (a diverged replay) is below anything.
    let below = |a: f64, b: f64| a.is_nan() || a < b;
    if below(h.r2, h.r2_delayed_setpoint - 0.01) {
        why.push(format!(
            "closed-loop R² {:.3} is below the delayed setpoint's {:.3}",
            h.r2, h.r2_delayed_setpoint
        ));
    }
    if below(h.r2, h.r2_fir - 0.1) {
        why.push(format!(
            "closed-loop R² {:.3} is more than 0.1 below the FIR ceiling {:.3}",
            h.r2, h.r2_fir
        ));
    }
    if !p.at_bound.is_empty() {
        why.push(format!("{} pinned at a bound", p.at_bound.join(", ")));
    }
    Trust {
        trusted: why.is_empty(),
        why_not: why,
    }
}

/// One contender over the trusted axes: every held-out flight pooled.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pooled {
    /// Mean ITAE over the pooled flights.
    pub mean_itae: f64,
    /// The worst flight's ITAE.
    pub worst_itae: f64,
    /// Flights lost.
    pub diverged: usize,
    /// Flights.
    pub flights: usize,
}

/// What the vehicle pipeline produced.
#[derive(Debug, Clone, Serialize)]
pub struct VehicleOutcome {
    /// The identified plant.
    pub plant: PlantFile,
    /// Per axis: the trust decision.
    pub trust: BTreeMap<String, Trust>,
    /// The tuning.
    pub tuned: RateTuned,
    /// `vehicle`, `px4_autotune`, `pd`, `anfis` over the trusted axes' held-out flights.
    pub comparison: BTreeMap<String, Pooled>,
    /// What the PX4 module flies per axis.
    pub module: BTreeMap<String, String>,
    /// The module's files.
    pub module_files: Vec<PathBuf>,
}

fn pool(axes: &[&AxisTuned], who: &str) -> Option<Pooled> {
    let js: Vec<&Judged> = axes.iter().filter_map(|a| a.comparison.get(who)).collect();
    if js.is_empty() || js.len() < axes.len() {
        return None;
    }
    let flights: usize = js.iter().map(|j| j.flights).sum();
    Some(Pooled {
        mean_itae: js
            .iter()
            .map(|j| j.mean_itae * j.flights as f64)
            .sum::<f64>()
            / flights.max(1) as f64,
        worst_itae: js.iter().map(|j| j.worst_itae).fold(0.0, f64::max),
        diverged: js.iter().map(|j| j.diverged).sum(),
        flights,
    })
}

/// Runs the pipeline into `out` (a stage), reporting progress lines.
pub fn run_vehicle(
    cfg: &CheckedVehiclePipeline,
    out: &Path,
    progress: &mut dyn FnMut(&str),
) -> crate::Result<VehicleOutcome> {
    let plant = identify_file(&cfg.log, Some(&cfg.axes), cfg.split)?;
    let plant_path = out.join("plant.json");
    let text = serde_json::to_string_pretty(&plant)
        .map_err(|e| anfis::Error::Numeric(e.to_string()))?
        + "\n";
    anfis::io::write_atomic(&plant_path, text.as_bytes())?;
    progress(&format!(
        "identify: {} axes of {}",
        plant.axes.len(),
        cfg.log.display()
    ));
    let trust: BTreeMap<String, Trust> = plant
        .axes
        .iter()
        .map(|(k, p)| (k.clone(), self::trust(p)))
        .collect();
    let job = RateTuneJob::new(
        &plant_path,
        Some(cfg.log.clone()),
        Some(&cfg.axes),
        ControllerKind::Anfis,
        cfg.tune.generations,
        cfg.tune.seed,
    )?;
    let tuned = job.run_into(&out.join("tuned"))?;
    progress("tune: PID and ANFIS on the identified plant");
    // The module: the ANFIS on trusted axes, the vehicle's own gains on the others.
    let stage = out.join("tuned");
    let mut anfis_file: anfis_firmware::rate_module::RateAnfisFile = serde_json::from_slice(
        &anfis::io::read_bytes(&stage.join(anfis_firmware::rate_module::ANFIS_FILE))?,
    )
    .map_err(|e| anfis::Error::Numeric(e.to_string()))?;
    let mut pid: BTreeMap<String, AxisGains> = BTreeMap::new();
    let mut module = BTreeMap::new();
    for (axis, p) in &plant.axes {
        if trust[axis].trusted {
            module.insert(axis.clone(), "tuned ANFIS".into());
        } else {
            anfis_file.remove(axis);
            pid.insert(axis.clone(), p.vehicle);
            module.insert(
                axis.clone(),
                "the vehicle's own PID (model not validated)".into(),
            );
        }
    }
    let gen = out.join("module-input");
    anfis::io::output_dir(&gen)?;
    for a in anfis_file.values() {
        anfis::io::write_atomic(
            &gen.join(&a.model),
            &anfis::io::read_bytes(&stage.join(&a.model))?,
        )?;
    }
    anfis::io::write_atomic(
        &gen.join(anfis_firmware::rate_module::ANFIS_FILE),
        &pretty(&anfis_file),
    )?;
    anfis::io::write_atomic(
        &gen.join(anfis_firmware::rate_module::PID_FILE),
        &pretty(&pid),
    )?;
    let module_files = anfis_firmware::rate_module::write_rate_module(
        &gen.join(anfis_firmware::rate_module::ANFIS_FILE),
        anfis_codegen::Variant::Eval,
        &out.join("px4").join("anfis_rate_control"),
    )?;
    progress("codegen: px4/anfis_rate_control");
    let trusted: Vec<&AxisTuned> = tuned
        .axes
        .iter()
        .filter(|(k, _)| trust.get(*k).is_some_and(|t| t.trusted))
        .map(|(_, a)| a)
        .collect();
    let comparison = ["vehicle", "px4_autotune", "pd", "anfis"]
        .iter()
        .filter_map(|w| pool(&trusted, w).map(|p| (w.to_string(), p)))
        .collect();
    Ok(VehicleOutcome {
        plant,
        trust,
        tuned,
        comparison,
        module,
        module_files,
    })
}

/// Pretty JSON bytes, newline-terminated.
fn pretty<T: Serialize>(v: &T) -> Vec<u8> {
    let mut s = serde_json::to_string_pretty(v).unwrap_or_default();
    s.push('\n');
    s.into_bytes()
}
