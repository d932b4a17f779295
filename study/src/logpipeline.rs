//! `anfis pipeline` on a flight log instead of a sweep (`{"log": {"file", "loop",
//! "split"}, "train": {…}}`): collect the rate loops, train one model per axis on the
//! first part, generate C for each, and measure on the held-out part the trained models
//! beside the vehicle's own PID and a linear fit on the same columns; `report.md`,
//! `report.json` and a plot per axis of logged against replayed output.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anfis::fis::Fis;
use anfis::job::TrainJob;
use anfis::train::{CheckedTrain, Dataset, TrainSpec};
use anfis_codegen::{Lang, Options, Variant};
use anfis_flight::flightlog::rate::{fit, Fit, RateAxis, RateLog, Segment};
use anfis_flight::logdata::{
    collect_loaded, load, rate_file, rate_model, rate_model_outputs, rate_stem, read_rate_model,
    replay_loaded, LogCollect, LogManifest, ReplayController,
};
use serde::{Deserialize, Serialize};

use anfis_plot::{Figure, ImageFormat, Panel, Series};

/// The `log` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogSection {
    /// The flight log, relative to the pipeline file.
    pub file: PathBuf,
    /// The loop (`rate`).
    #[serde(rename = "loop")]
    pub loop_: String,
    /// Chronological training fraction (default 0.7).
    #[serde(default = "default_split")]
    pub split: f64,
}

fn default_split() -> f64 {
    0.7
}

/// A pipeline file naming a log.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogPipelineConfig {
    /// The log.
    pub log: LogSection,
    /// Training of each axis's model on (e, i, dw).
    #[serde(default)]
    pub train: TrainSpec,
}

/// A checked log pipeline.
#[derive(Debug, Clone)]
pub struct CheckedLogPipeline {
    /// The log file.
    pub log: PathBuf,
    /// Training fraction.
    pub split: f64,
    /// Training, for three inputs.
    pub train: CheckedTrain,
}

/// Whether the pipeline file at `path` names a log (its top-level object has `log`).
pub fn names_a_log(path: &Path) -> anfis::Result<bool> {
    let v: serde_json::Value = anfis::io::json::from_str(path, &anfis::io::read_text(path)?)?;
    Ok(v.get("log").is_some())
}

impl LogPipelineConfig {
    /// Reads and checks the file; errors name the field.
    pub fn load(path: &Path) -> anfis::Result<CheckedLogPipeline> {
        let cfg: LogPipelineConfig = anfis::io::json::from_str(path, &anfis::io::read_text(path)?)?;
        if cfg.log.loop_ != "rate" {
            return Err(anfis::Error::field(
                path,
                "log.loop",
                "only the rate loop is read from logs (`rate`)",
            ));
        }
        if !(cfg.log.split > 0.0 && cfg.log.split < 1.0) {
            return Err(anfis::Error::field(
                path,
                "log.split",
                "must be between 0 and 1 (exclusive)",
            ));
        }
        let train = cfg
            .train
            .check(3)
            .map_err(|e| e.within("train").in_file(path))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Ok(CheckedLogPipeline {
            log: base.join(&cfg.log.file),
            split: cfg.log.split,
            train,
        })
    }
}

/// One axis's figures on the held-out part.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisResult {
    /// The vehicle's own PID.
    pub vehicle: Fit,
    /// The trained model.
    pub anfis: Fit,
    /// Least squares on the same columns.
    pub linear: Fit,
    /// The trained model's best epoch and training RMSE.
    pub best_epoch: usize,
    /// Its training RMSE.
    pub train_rmse: f64,
}

/// What the log pipeline found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LogOutcome {
    /// The collection's manifest.
    pub manifest: LogManifest,
    /// Per axis.
    pub axes: BTreeMap<String, AxisResult>,
    /// The generated C files, relative to the output directory.
    pub generated: Vec<PathBuf>,
    /// The log's rate loops, for the plot (not in report.json).
    #[serde(skip)]
    pub rates: RateLog,
}

fn rows_of(data: &Dataset) -> impl Iterator<Item = &[f64]> {
    (0..data.rows()).map(move |j| data.row(j))
}

/// Runs the log pipeline into `out_dir`.
pub fn run_log(
    cfg: &CheckedLogPipeline,
    out_dir: &Path,
    log: &mut dyn FnMut(&str),
) -> crate::Result<LogOutcome> {
    anfis::io::check_output_dir(out_dir)?;
    let axes: Vec<RateAxis> = RateAxis::ALL.iter().map(|a| a.0).collect();
    let data_dir = out_dir.join("datasets");
    let job = LogCollect {
        log: &cfg.log,
        axes: axes.clone(),
        segment: Segment::Airborne,
        split: Some(cfg.split),
        out_dir: &data_dir,
    };
    let loaded = load(&cfg.log, &axes, Segment::Airborne)?;
    let (manifest, _) = collect_loaded(&job, &loaded)?;
    log(&format!(
        "collect: {} rows per axis from {}",
        manifest.axes.values().map(|a| a.rows).max().unwrap_or(0),
        manifest.log
    ));
    let models = out_dir.join("models");
    anfis::io::output_dir(&models)?;
    let mut trained = BTreeMap::new();
    let mut generated = Vec::new();
    for ax in &axes {
        let name = ax.name();
        let data = data_dir.join(rate_file(name, ".train"));
        let out = models.join(rate_model(name));
        let t = anfis::job::train::run(
            &TrainJob {
                data: &data,
                validation: None,
                init_model: None,
                spec: cfg.train.clone(),
                name: rate_stem(name),
                out: &out,
            },
            &mut |_| {},
        )?;
        log(&format!(
            "train-{name}: best epoch {} train RMSE {:.4e}",
            t.result.best_epoch, t.result.best_train_rmse
        ));
        let opts = Options {
            lang: Lang::C,
            variant: Variant::Eval,
            name: rate_stem(name),
            controller: None,
        };
        let (_, files) = anfis_firmware::generate_fis_to(
            &out,
            &t.result.fis,
            &opts,
            &out_dir.join("generated"),
        )?;
        // Relative to the output directory: no machine's path in report.json.
        generated.extend(
            files
                .iter()
                .map(|f| f.strip_prefix(out_dir).unwrap_or(f).to_path_buf()),
        );
        trained.insert(name, t);
    }
    let vehicle = replay_loaded(
        &loaded,
        &ReplayController::Vehicle(loaded.flight.autopilot),
        cfg.split,
    )?;
    let models_fit = replay_loaded(
        &loaded,
        &ReplayController::Models(models.clone()),
        cfg.split,
    )?;
    let mut results = BTreeMap::new();
    for ax in &axes {
        let name = ax.name();
        let train = Dataset::read(&data_dir.join(rate_file(name, ".train")))?;
        let check = Dataset::read(&data_dir.join(rate_file(name, ".check")))?;
        let theta = anfis::train::linear::fit(&train)?;
        let pred: Vec<f64> = rows_of(&check)
            .map(|x| anfis::train::linear::eval(&theta, x))
            .collect();
        let t = &trained[name];
        results.insert(
            name.to_string(),
            AxisResult {
                vehicle: vehicle.axes[name],
                anfis: models_fit.axes[name],
                linear: fit(&check.y, &pred, &vec![true; check.rows()]),
                best_epoch: t.result.best_epoch,
                train_rmse: t.result.best_train_rmse,
            },
        );
    }
    log(&format!(
        "replay: {} axes on the held-out {:.0} %",
        results.len(),
        (1.0 - cfg.split) * 100.0
    ));
    Ok(LogOutcome {
        manifest,
        axes: results,
        generated,
        rates: loaded.rates,
    })
}

/// `report.md`, `report.html`, `report.json` and `plots/rate_fit.svg` (or `.png`, by
/// `format`) of a log pipeline.
pub fn report(
    o: &LogOutcome,
    cfg: &CheckedLogPipeline,
    out_dir: &Path,
    format: ImageFormat,
) -> crate::Result<()> {
    let m = &o.manifest;
    let mut md = format!(
        "# Rate loops from a flight log\n\n`{}` ({}, {}; SHA-256 `{}`), {} segment ({}), controller output logged at {:.0} Hz; first {:.0} % of the airborne rows train, the last {:.0} % are held out.\n\n",
        m.log,
        m.autopilot,
        m.firmware.as_deref().unwrap_or("firmware unknown"),
        &m.sha256[..16],
        m.segment,
        m.airborne_rule,
        m.rate_hz,
        cfg.split * 100.0,
        (1.0 - cfg.split) * 100.0
    );
    let wins: Vec<&str> = o
        .axes
        .iter()
        .filter(|(_, r)| r.anfis.r2 >= r.linear.r2)
        .map(|(a, _)| a.as_str())
        .collect();
    let vehicle: Vec<f64> = o.axes.values().map(|r| r.vehicle.r2).collect();
    let lo = vehicle.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = vehicle.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    md += &format!(
        "## Verdict\n\nOn the held-out part, ANFIS matches or beats the linear fit on {} of {} axes{}. The vehicle's own PID, replayed with the log's gains, reaches R² {:.4}–{:.4} (a high R² validates the import). Dropped before training: {} samples with NaN or infinite values, {} controller outputs with no matching rate sample.\n\n## Held-out fit\n\n",
        wins.len(),
        o.axes.len(),
        if wins.is_empty() { String::new() } else { format!(" ({})", wins.join(", ")) },
        lo,
        hi,
        m.nonfinite_rows,
        m.unmatched_rows
    );
    md += "| axis | held-out rows | vehicle's own PID R² | ANFIS R² | linear fit R² | ANFIS RMSE | linear RMSE | ANFIS ≥ linear |\n|---|---|---|---|---|---|---|---|\n";
    for (axis, r) in &o.axes {
        md += &format!(
            "| {axis} | {} | {:.4} | {:.4} | {:.4} | {:.3e} | {:.3e} | {} |\n",
            r.anfis.n,
            r.vehicle.r2,
            r.anfis.r2,
            r.linear.r2,
            r.anfis.rmse,
            r.linear.rmse,
            if r.anfis.r2 >= r.linear.r2 {
                "yes"
            } else {
                "**no**"
            }
        );
    }
    md += "\nThe vehicle's own PID is replayed with the gains in the log's parameters: a high R² there validates the import. ANFIS and the linear fit see the same columns (e, i, dw); the models are in `models/`, their C in `generated/`.\n\n![logged and replayed output](plots/rate_fit.svg)\n";
    let models = read_rate_models(&out_dir.join("models"), &o.rates)?;
    let mut figures = vec![(
        "rate_fit".to_string(),
        replay_plot(&o.rates, cfg.split, &models),
    )];
    // Each axis's model as the Fuzzy Logic Toolbox shows it: its MFs and its surface over
    // (e, i), dw at its range's midpoint.
    md += "\n## The trained models\n\n";
    for (axis, fis) in &models {
        let name = rate_stem(axis.name());
        figures.push((
            format!("{name}-mfs"),
            crate::report::model::plotmf(&name, None, fis, None),
        ));
        figures.extend(crate::report::model::surfaces(&name, fis));
        md += &format!("![{name} MFs](plots/{name}-mfs.svg)\n![{name} surface](plots/{name}-surface.svg)\n![{name} surface, 3-D](plots/{name}-surface3d.svg)\n\n");
    }
    let md = crate::report::with_format(&md, format);
    let plots = crate::report::render_all(figures, format)?;
    let json =
        serde_json::to_string_pretty(o).map_err(|e| anfis::Error::Numeric(e.to_string()))? + "\n";
    let report = crate::report::Report {
        html: crate::report::html::page("anfis: rate loops from a flight log", &md, &plots),
        markdown: md,
        json,
        plots,
    };
    Ok(crate::report::write(out_dir, &report)?)
}

/// The trained model of each axis of `rates` in `dir` (`rate_<axis>.json`), read once for
/// every figure that shows it.
pub fn read_rate_models(dir: &Path, rates: &RateLog) -> crate::Result<BTreeMap<RateAxis, Fis>> {
    let mut out = BTreeMap::new();
    for (ax, _) in &rates.axes {
        out.insert(*ax, read_rate_model(dir, *ax)?);
    }
    Ok(out)
}

/// Logged output, the vehicle's PID and the trained models in `models` (none: the vehicle
/// alone) over the airborne rows after fraction `from`, one panel per axis: what
/// `replay --plots` and the log pipeline's report draw.
pub fn replay_plot(rates: &RateLog, from: f64, models: &BTreeMap<RateAxis, Fis>) -> Figure {
    let mut ps = Vec::new();
    for (ax, rows) in &rates.axes {
        let held = rows.kept_after(from);
        let pts =
            |f: &dyn Fn(usize) -> f64| held.iter().map(|&k| (rows.t[k], f(k))).collect::<Vec<_>>();
        let mut pid = Series::line("vehicle PID", pts(&|k| rows.replay[k]));
        pid.dashed = true;
        let mut series = vec![Series::line("logged", pts(&|k| rows.u[k])), pid];
        if let Some(fis) = models.get(ax) {
            let y = rate_model_outputs(fis, rows);
            series.push(Series::line("ANFIS", pts(&|k| y[k])));
        }
        ps.push(Panel::new(
            format!(
                "{} ({:.0} % of the airborne rows on)",
                ax.name(),
                from * 100.0
            ),
            "t [s]",
            "controller output",
            series,
        ));
    }
    Figure::Panels {
        title: "Rate controller output: logged and replayed".into(),
        panels: ps,
        cols: 1,
    }
}

/// `replay --log`'s summary (the open-loop replay of a controller on a log's inputs).
pub fn replay_text(r: &anfis_flight::logdata::ReplayReport) -> String {
    let mut s = format!(
        "replay of {} by {} (airborne rows after {:.0} %):\n",
        r.log,
        r.controller,
        r.from * 100.0
    );
    for (axis, f) in &r.axes {
        s += &format!(
            "  {axis:5}  R² {:7.4}  RMSE {:.4e}  max |error| {:.4e}  n {}\n",
            f.r2, f.rmse, f.max_abs, f.n
        );
    }
    s
}

/// [`run_log`] into `out`, then its [`report`].
pub fn run_and_report(
    cfg: &CheckedLogPipeline,
    out: &Path,
    format: ImageFormat,
    progress: &mut dyn FnMut(&str),
) -> crate::Result<()> {
    let o = run_log(cfg, out, progress)?;
    report(&o, cfg, out, format)
}
