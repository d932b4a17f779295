//! Training data from a flight log and replays against it: what `anfis collect
//! --from-log` and `anfis replay` execute. The rate loops come from
//! [`crate::flightlog::rate`]; this writes them as ordinary training CSVs (columns `e`,
//! `i`, `dw`, then `u`) with a manifest, and measures how well a controller — the
//! vehicle's own PID, or trained models — reproduces the logged output.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::flightlog::rate::{
    extract, fit, split_point, AxisRows, Fit, RateAxis, RateLog, Segment,
};
use crate::flightlog::{parse, Autopilot, FlightLog};
use anfis::dataset::{DataFile, Source};
use anfis::error::{Error, Result};
use anfis::fis::Fis;

/// The CSV header of every rate file: the controller's inputs, then its output.
pub const RATE_COLUMNS: [&str; 4] = ["e", "i", "dw", "u"];
/// What a rate file's `u` is.
const RATE_OUTPUT: &str =
    "the rate controller's output as logged (PX4: normalized torque setpoint; ArduPilot: *Out)";

/// Per axis: the rows written, and where the split fell.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisSummary {
    /// Rows in `rate_<axis>.csv`.
    pub rows: usize,
    /// Rows in the training part (with `--split`).
    pub train_rows: Option<usize>,
    /// Rows in the checking part (with `--split`).
    pub check_rows: Option<usize>,
    /// First and last time written [s since the log's first controller output].
    pub t: [f64; 2],
}

/// A log collection's own fields of its dataset's manifest (the schema and writer are
/// the core's `anfis::dataset`, with `"source": "log"`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LogManifest {
    /// The log's file name.
    pub log: String,
    /// Its SHA-256.
    pub sha256: String,
    /// `px4` or `ardupilot`.
    pub autopilot: &'static str,
    /// The vehicle as the log names it (PX4: `ver_hw`, `sys_name`).
    pub vehicle: Option<String>,
    /// The firmware version (PX4: `ver_sw_release` decoded; ArduPilot: its MSG).
    pub firmware: Option<String>,
    /// `airborne` or `T0:T1`.
    pub segment: String,
    /// How airborne rows were chosen.
    pub airborne_rule: &'static str,
    /// Median controller-output rate in the log [Hz].
    pub rate_hz: f64,
    /// Rows dropped because no rate sample matched the output.
    pub unmatched_rows: usize,
    /// Samples dropped, over all axes, because a logged value they use was NaN or
    /// infinite (the filters the replay rebuilds step over them).
    pub nonfinite_rows: usize,
    /// Training fraction of `--split`.
    pub split: Option<f64>,
    /// The CSV columns.
    pub columns: [&'static str; 4],
    /// The gains found in the log's parameters.
    pub gains: BTreeMap<String, f64>,
    /// Per axis.
    pub axes: BTreeMap<String, AxisSummary>,
}

/// PX4's `ver_sw_release` (0xMMmmpp TT) as `v1.15.1`.
fn px4_version(v: &str) -> Option<String> {
    let n = v.parse::<f64>().ok()? as u32;
    Some(format!(
        "v{}.{}.{}",
        n >> 24,
        (n >> 16) & 0xff,
        (n >> 8) & 0xff
    ))
}

fn identity(log: &FlightLog) -> (Option<String>, Option<String>) {
    match log.autopilot {
        Autopilot::Px4 => {
            let hw = log.info.get("ver_hw").cloned();
            let name = log.info.get("sys_name").cloned();
            let vehicle = match (hw, name) {
                (Some(h), Some(n)) => Some(format!("{n} on {h}")),
                (h, n) => h.or(n),
            };
            let fw = log.info.get("ver_sw_release").and_then(|v| px4_version(v));
            (vehicle, fw.map(|v| format!("PX4 {v}")))
        }
        Autopilot::ArduPilot => (None, log.info.get("firmware").cloned()),
    }
}

fn csv(rows: &AxisRows, pick: &[usize]) -> String {
    let mut out = RATE_COLUMNS.join(",").into_bytes();
    out.push(b'\n');
    for &k in pick {
        // Writing to a Vec cannot fail.
        let _ =
            anfis::io::csvfmt::write_row(&mut out, [rows.e[k], rows.i[k], rows.dw[k], rows.u[k]]);
    }
    String::from_utf8(out).unwrap_or_default()
}

/// What to collect.
#[derive(Debug, Clone)]
pub struct LogCollect<'a> {
    /// The log.
    pub log: &'a Path,
    /// Axes.
    pub axes: Vec<RateAxis>,
    /// Part of the flight.
    pub segment: Segment,
    /// Chronological training fraction, 0 < F < 1.
    pub split: Option<f64>,
    /// Output directory.
    pub out_dir: &'a Path,
}

/// A flight log read once: its topics, its rate loops on a segment, and its SHA-256.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedLog {
    /// The log file.
    pub path: PathBuf,
    /// What the log holds.
    pub flight: FlightLog,
    /// Its rate loops.
    pub rates: RateLog,
    /// The file's SHA-256.
    pub sha256: String,
}

/// Reads `log` once and takes its rate loops on `segment`: the first step of every job
/// here, shared by the log pipeline's stages.
pub fn load(log: &Path, axes: &[RateAxis], segment: Segment) -> Result<LoadedLog> {
    let bytes = anfis::io::read_bytes(log)?;
    let flight = parse(log, &bytes)?;
    let rates = extract(log, &flight, axes, segment)?;
    Ok(LoadedLog {
        path: log.to_path_buf(),
        flight,
        rates,
        sha256: anfis::io::sha256_hex(&bytes),
    })
}

fn check_collect(job: &LogCollect) -> Result<()> {
    if let Some(f) = job.split {
        if !(f > 0.0 && f < 1.0) {
            return Err(Error::at(
                "split",
                format!("must be between 0 and 1 (exclusive), got {f}"),
            ));
        }
    }
    anfis::io::check_output_dir(job.out_dir)
}

/// Writes `rate_<axis>.csv` (and with a split `.train.csv` / `.check.csv`) per axis and
/// `manifest.json` last, as one set; returns the manifest and the files.
pub fn collect_log(job: &LogCollect) -> Result<(LogManifest, Vec<PathBuf>)> {
    check_collect(job)?;
    write_collection(job, &load(job.log, &job.axes, job.segment)?)
}

/// [`collect_log`] of a log already loaded (its segment and axes, not the job's).
pub fn collect_loaded(job: &LogCollect, log: &LoadedLog) -> Result<(LogManifest, Vec<PathBuf>)> {
    check_collect(job)?;
    write_collection(job, log)
}

fn write_collection(job: &LogCollect, log: &LoadedLog) -> Result<(LogManifest, Vec<PathBuf>)> {
    let (l, r) = (&log.flight, &log.rates);
    let mut files: Vec<(String, String, usize)> = Vec::new();
    let mut axes = BTreeMap::new();
    for (ax, rows) in &r.axes {
        let kept = rows.kept();
        let name = ax.name();
        files.push((rate_file(name, ""), csv(rows, &kept), kept.len()));
        let cut = job.split.map(|f| split_point(kept.len(), f));
        if let Some(c) = cut {
            files.push((rate_file(name, ".train"), csv(rows, &kept[..c]), c));
            files.push((
                rate_file(name, ".check"),
                csv(rows, &kept[c..]),
                kept.len() - c,
            ));
        }
        let span = |k: Option<&usize>| k.map_or(0.0, |&k| rows.t[k]);
        axes.insert(
            name.to_string(),
            AxisSummary {
                rows: kept.len(),
                train_rows: cut,
                check_rows: cut.map(|c| kept.len() - c),
                t: [span(kept.first()), span(kept.last())],
            },
        );
    }
    let (vehicle, firmware) = identity(l);
    let manifest = LogManifest {
        log: job
            .log
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
        sha256: log.sha256.clone(),
        autopilot: l.autopilot.name(),
        vehicle,
        firmware,
        segment: match job.segment {
            Segment::Airborne => "airborne".into(),
            Segment::Window(a, b) => {
                format!("{}:{}", anfis::io::float_text(a), anfis::io::float_text(b))
            }
        },
        airborne_rule: r.airborne_rule,
        rate_hz: r.rate_hz,
        unmatched_rows: r.unmatched,
        nonfinite_rows: r.nonfinite,
        split: job.split,
        columns: RATE_COLUMNS,
        gains: r.gains.iter().cloned().collect(),
        axes,
    };
    let data: Vec<DataFile<'_>> = files
        .iter()
        .map(|(name, text, rows)| DataFile {
            name: name.clone(),
            bytes: text.as_bytes(),
            rows: *rows,
            columns: RATE_COLUMNS.iter().map(|c| c.to_string()).collect(),
            u: RATE_OUTPUT.into(),
            loops: Vec::new(),
        })
        .collect();
    anfis::dataset::write(job.out_dir, Source::Log, None, &data, &manifest)?;
    let mut paths: Vec<PathBuf> = files.iter().map(|(n, _, _)| job.out_dir.join(n)).collect();
    paths.push(job.out_dir.join(anfis::dataset::MANIFEST));
    Ok((manifest, paths))
}

/// The stem of every file of a rate axis (`roll`, `pitch`, `yaw`): `rate_roll`, the one
/// spelling of these names ([`rate_file`], [`rate_model`], the figures' and generated
/// sets' names).
pub fn rate_stem(axis: &str) -> String {
    format!("rate_{axis}")
}

/// The rate file of `axis` with a part suffix (`""`, `.train`, `.check`):
/// `rate_roll.train.csv`.
pub fn rate_file(axis: &str, part: &str) -> String {
    format!("{}{part}.csv", rate_stem(axis))
}

/// The trained model file of `axis`: `rate_roll.json`.
pub fn rate_model(axis: &str) -> String {
    format!("{}.json", rate_stem(axis))
}

/// The controller a replay runs.
#[derive(Debug, Clone, PartialEq)]
pub enum ReplayController {
    /// The vehicle's own rate PID (named by its autopilot, which must be the log's).
    Vehicle(Autopilot),
    /// A directory of trained models `rate_<axis>.json` on inputs (e, i, dw).
    Models(PathBuf),
}

impl ReplayController {
    /// `px4`, `ardupilot` or a directory of trained models; errors name the field
    /// `controller`.
    pub fn parse(text: &str) -> Result<ReplayController> {
        Ok(match text {
            "px4" => ReplayController::Vehicle(Autopilot::Px4),
            "ardupilot" => ReplayController::Vehicle(Autopilot::ArduPilot),
            dir if Path::new(dir).is_dir() => ReplayController::Models(dir.into()),
            other => {
                return Err(Error::at(
                    "controller",
                    format!(
                        "`{}`: expected px4, ardupilot or a directory of rate_<axis>.json models",
                        anfis::error::clip(other)
                    ),
                ))
            }
        })
    }
}

/// What `anfis replay --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReplayReport {
    /// The log's file name.
    pub log: String,
    /// `px4`, `ardupilot` or the models' directory.
    pub controller: String,
    /// The fraction of the airborne rows after which the comparison starts.
    pub from: f64,
    /// Per axis.
    pub axes: BTreeMap<String, Fit>,
}

fn check_from(from: f64) -> Result<()> {
    if (0.0..1.0).contains(&from) {
        Ok(())
    } else {
        Err(Error::at("from", format!("must be in [0, 1), got {from}")))
    }
}

/// Replays `controller` on the log's airborne rows after fraction `from` of them.
pub fn replay_log(
    log: &Path,
    axes: &[RateAxis],
    controller: &ReplayController,
    from: f64,
) -> Result<ReplayReport> {
    Ok(replay_keeping_log(log, axes, controller, from)?.0)
}

/// [`replay_log`], returning the loaded log too (for a plot of the same rows).
pub fn replay_keeping_log(
    log: &Path,
    axes: &[RateAxis],
    controller: &ReplayController,
    from: f64,
) -> Result<(ReplayReport, LoadedLog)> {
    check_from(from)?;
    let loaded = load(log, axes, Segment::Airborne)?;
    Ok((replay_loaded(&loaded, controller, from)?, loaded))
}

/// The trained model `rate_<axis>.json` of `dir`, refused unless it takes (e, i, dw).
pub fn read_rate_model(dir: &Path, axis: RateAxis) -> Result<Fis> {
    let path = dir.join(rate_model(axis.name()));
    let fis = anfis::format::read_fis(&path)?;
    if fis.n_inputs() != 3 {
        return Err(Error::file(
            &path,
            None,
            format!("has {} inputs; a rate model takes e, i, dw", fis.n_inputs()),
        ));
    }
    Ok(fis)
}

/// A rate model on every row of `rows` (inputs e, i, dw).
pub fn rate_model_outputs(fis: &Fis, rows: &AxisRows) -> Vec<f64> {
    let mut ev = anfis::fis::Evaluator::new(fis);
    (0..rows.t.len())
        .map(|k| ev.eval(&[rows.e[k], rows.i[k], rows.dw[k]]))
        .collect()
}

/// The trained model `rate_<axis>.json` of `dir` on every row of `rows`.
pub fn model_outputs(dir: &Path, axis: RateAxis, rows: &AxisRows) -> Result<Vec<f64>> {
    Ok(rate_model_outputs(&read_rate_model(dir, axis)?, rows))
}

/// [`replay_log`] of a log already loaded (its airborne segment).
pub fn replay_loaded(
    log: &LoadedLog,
    controller: &ReplayController,
    from: f64,
) -> Result<ReplayReport> {
    check_from(from)?;
    let (l, r) = (&log.flight, &log.rates);
    let mut out = BTreeMap::new();
    for (ax, rows) in &r.axes {
        let mut keep = vec![false; rows.t.len()];
        for k in rows.kept_after(from) {
            keep[k] = true;
        }
        let y_hat = match controller {
            ReplayController::Vehicle(a) if *a == l.autopilot => rows.replay.clone(),
            ReplayController::Vehicle(a) => {
                return Err(Error::at(
                    "controller",
                    format!(
                        "{} is not the autopilot that wrote {} ({})",
                        a.name(),
                        log.path.display(),
                        l.autopilot.name()
                    ),
                ))
            }
            ReplayController::Models(dir) => model_outputs(dir, *ax, rows)?,
        };
        out.insert(ax.name().to_string(), fit(&rows.u, &y_hat, &keep));
    }
    Ok(ReplayReport {
        log: log
            .path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
        controller: match controller {
            ReplayController::Vehicle(a) => a.name().into(),
            ReplayController::Models(d) => d.display().to_string(),
        },
        from,
        axes: out,
    })
}
