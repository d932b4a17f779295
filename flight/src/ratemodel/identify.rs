//! `identify --from-log --loop rate`: per axis, the closed-loop fit ([`super::fit`]) on
//! the first part of the flight, its closed-loop replay on the rest, the references, the
//! disturbance the fit leaves, and PX4 autotune's views of the same data — written as one
//! plant file.

use std::collections::BTreeMap;
use std::path::Path;

use super::closedloop::AxisModel;
use super::fit::{self, Runs};
use super::replay::{compare, Compared};
use super::series::{self, AxisGains, AxisSeries, GyroPath};
use crate::flightlog::rate::RateAxis;
use crate::flightlog::FlightLog;
use crate::px4_autotune::{self, Arx, AutotuneGains};
use anfis::error::{Error, Result};

/// The plant file's `format`.
pub const FORMAT: &str = "anfis-rate-plant";
/// A gap between gyro samples that ends a run [s].
pub const MAX_GAP_S: f64 = 0.2;
/// Least fitted flight per axis [s].
pub const MIN_FIT_S: f64 = 5.0;
/// Least setpoint excitation on the fitted part (standard deviation) [rad/s].
pub const MIN_EXCITATION: f64 = 1e-3;

/// The segment identified: the longest contiguous airborne run.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentInfo {
    /// Start [s since the first controlled gyro sample].
    pub t0: f64,
    /// End [s].
    pub t1: f64,
    /// Where the fitted part ends and the held-out part starts [s].
    pub t_split: f64,
    /// How it was chosen.
    pub rule: String,
}

/// A first-order (Gauss–Markov) model of the angular-acceleration disturbance the fit
/// leaves: δ̇ = −2π·f_c·δ + w, stationary rms `rms`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disturbance {
    /// Its rms [rad/s²].
    pub rms: f64,
    /// Its corner frequency [Hz].
    pub corner_hz: f64,
    /// The rms of the rate residual it leaves in the closed-loop replay of the fitted part
    /// [rad/s].
    pub rate_residual_rms: f64,
}

/// One identified axis.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisPlant {
    /// The parameters.
    pub model: AxisModel,
    /// One standard deviation of each.
    pub sigma: AxisModel,
    /// The covariance of (ln b, a, c, ln τ, d), row by row (see
    /// [`fit::Fitted::covariance`]).
    pub covariance: Vec<Vec<f64>>,
    /// Parameters pinned at a bound that is not physics (none in a trustworthy fit).
    pub at_bound: Vec<String>,
    /// Parameters the data show none of (fixed at their physical floor).
    pub absent: Vec<String>,
    /// The covariance's autocorrelation inflation n / n_eff.
    pub inflation: f64,
    /// The disturbance model.
    pub disturbance: Disturbance,
    /// The vehicle's own rate PID on this axis.
    pub vehicle: AxisGains,
    /// The closed-loop replay of the fitted part.
    pub fit: Compared,
    /// The closed-loop replay of the held-out part.
    pub held_out: Compared,
    /// PX4 autotune's ARX(2,2,1) estimate from the fitted part.
    pub arx: Option<Arx>,
    /// The gains PX4 autotune computes from it.
    pub px4_autotune: Option<AutotuneGains>,
}

/// A plant file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantFile {
    /// [`FORMAT`].
    pub format: String,
    /// 1.
    pub version: u32,
    /// The log, as given.
    pub log: String,
    /// Its SHA-256.
    pub sha256: String,
    /// The part of the log used.
    pub segment: SegmentInfo,
    /// The fraction of the segment's rows fitted.
    pub split: f64,
    /// The gyro path the loop ran on.
    pub gyro: GyroPath,
    /// The identification method, in a line.
    pub method: String,
    /// Per axis identified, by name.
    pub axes: BTreeMap<String, AxisPlant>,
}

/// The segment: the longest airborne run of `s`; (its range, the fitted runs, the held-out
/// runs).
pub fn segment(s: &AxisSeries, split: f64) -> (series::Run, Vec<series::Run>, Vec<series::Run>) {
    let runs = series::airborne_runs(s, MAX_GAP_S);
    let seg = runs
        .iter()
        .copied()
        .max_by_key(|r| (r.1 - r.0, std::cmp::Reverse(r.0)))
        .unwrap_or((0, 0));
    let (fit, held) = series::split_runs(&[seg], split);
    (seg, fit, held)
}

fn names(flags: &[bool], of: &[&str]) -> Vec<String> {
    flags
        .iter()
        .zip(of)
        .filter(|(f, _)| **f)
        .map(|(_, n)| n.to_string())
        .collect()
}

/// The disturbance from the equation error δ = ω̇ − (b·x − a·ω + c) at the rows of
/// `runs` (ω̇ by central differences of the logged rate, x the model's actuator state
/// driven by the logged torque held between rows), with a first-order spectrum from its
/// lag-one autocorrelation.
fn disturbance(s: &AxisSeries, m: &AxisModel, runs: &[(usize, usize)]) -> (f64, f64) {
    let mut d = Vec::new();
    let mut dt = Vec::new();
    for &(a, b) in runs {
        let mut x = s.u[a];
        let mut hist: Vec<(f64, f64)> = vec![(s.t[a], s.u[a])];
        for k in a + 1..b.saturating_sub(1) {
            hist.push((s.t[k], s.u[k]));
            let h = s.t[k] - s.t[k - 1];
            let ud = {
                let tt = s.t[k] - m.delay;
                let j = hist.partition_point(|p| p.0 <= tt).saturating_sub(1);
                hist[j].1
            };
            x += (1.0 - (-h / m.tau).exp()) * (ud - x);
            let wd = (s.w[k + 1] - s.w[k - 1]) / (s.t[k + 1] - s.t[k - 1]).max(1e-6);
            d.push(wd - (m.b * x - m.a * s.w[k] + m.c));
            dt.push(h);
        }
    }
    let n = d.len().max(2) as f64;
    let mean = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    let c1 = d
        .windows(2)
        .map(|w| (w[0] - mean) * (w[1] - mean))
        .sum::<f64>()
        / n;
    let rho = if var > 0.0 { c1 / var } else { 0.0 };
    dt.sort_by(f64::total_cmp);
    let step = dt.get(dt.len() / 2).copied().unwrap_or(0.02).max(1e-4);
    let corner = if rho > 0.0 && rho < 1.0 {
        -rho.ln() / (2.0 * std::f64::consts::PI * step)
    } else {
        0.5 / step
    };
    (var.sqrt(), corner.min(0.5 / step))
}

/// PX4 autotune's estimate and gains from the fitted rows (the log's rate, ≈ 50 Hz: the
/// band PX4's own estimator would see at that rate).
fn px4_views(
    path: &Path,
    log: &FlightLog,
    axis: RateAxis,
    s: &AxisSeries,
    runs: &[(usize, usize)],
    g: &GyroPath,
) -> (Option<Arx>, Option<AutotuneGains>) {
    let idx: Vec<usize> = runs.iter().flat_map(|&(a, b)| a..b).collect();
    let mut steps: Vec<f64> = idx.windows(2).map(|w| s.t[w[1]] - s.t[w[0]]).collect();
    steps.sort_by(f64::total_cmp);
    let Some(&dt) = steps.get(steps.len() / 2) else {
        return (None, None);
    };
    let u: Vec<f64> = idx.iter().map(|&k| s.u[k]).collect();
    let y: Vec<f64> = idx.iter().map(|&k| s.w[k]).collect();
    let scale = 1.0 / s.gains.p.abs().max(1e-9);
    let arx = px4_autotune::estimate(&u, &y, dt, g.gyro_cutoff_hz, scale);
    // σ: MC_AT_RISE_TIME for roll and pitch (0.14 s by default), 0.2 s for yaw (PX4's
    // mc_autotune_attitude_control).
    let sigma = match axis {
        RateAxis::Yaw => px4_autotune::YAW_RISE_TIME_S,
        _ => log
            .param(path, "MC_AT_RISE_TIME")
            .unwrap_or(px4_autotune::RISE_TIME_S),
    };
    (arx, arx.map(|a| px4_autotune::autotune_gains(&a, sigma)))
}

/// Identifies `axes` of the PX4 log at `path` (bytes `bytes`, read as `log`), fitting
/// fraction `split` of the segment.
pub fn identify(
    path: &Path,
    bytes: &[u8],
    log: &FlightLog,
    axes: &[RateAxis],
    split: f64,
) -> Result<PlantFile> {
    if !(split > 0.0 && split < 1.0) {
        return Err(Error::at(
            "split",
            "must be a fraction strictly between 0 and 1",
        ));
    }
    let rs = series::extract(path, log, axes)?;
    let mut out = BTreeMap::new();
    let mut seg_info = None;
    for (axis, s) in &rs.axes {
        let (seg, fitr, held) = segment(s, split);
        let span = |r: &[(usize, usize)]| {
            r.iter()
                .map(|&(a, b)| if b > a { s.t[b - 1] - s.t[a] } else { 0.0 })
                .sum::<f64>()
        };
        if span(&fitr) < MIN_FIT_S || held.iter().all(|r| r.1 - r.0 < 50) {
            return Err(Error::file(
                path,
                None,
                format!(
                    "{}: the longest airborne part is {:.1} s; identifying needs at least {MIN_FIT_S} s fitted and 50 rows held out (`split` {split})",
                    axis.name(),
                    span(&[seg])
                ),
            ));
        }
        let sp: Vec<f64> = fitr
            .iter()
            .flat_map(|&(a, b)| a..b)
            .map(|k| series::hold(&s.sp_t, &s.sp, s.t[k]))
            .collect();
        let m = sp.iter().sum::<f64>() / sp.len() as f64;
        let sd = (sp.iter().map(|v| (v - m).powi(2)).sum::<f64>() / sp.len() as f64).sqrt();
        if sd < MIN_EXCITATION {
            return Err(Error::file(
                path,
                None,
                format!(
                    "{}: the rate setpoint barely moves on the fitted part (sd {sd:.2e} rad/s): no excitation to identify from",
                    axis.name()
                ),
            ));
        }
        let runs = Runs {
            s,
            gyro: &rs.gyro,
            runs: &fitr,
        };
        let f = fit::fit(&runs);
        if f.at_bound[0] {
            return Err(Error::file(
                path,
                None,
                format!(
                    "{}: degenerate fit: the control effectiveness b = {:.3e} sits at its bound",
                    axis.name(),
                    f.model.b
                ),
            ));
        }
        let (rms, corner_hz) = disturbance(s, &f.model, &fitr);
        let fit_cmp = compare(s, &rs.gyro, &f.model, &fitr, &fitr);
        let held_cmp = compare(s, &rs.gyro, &f.model, &fitr, &held);
        let (arx, px4) = px4_views(path, log, *axis, s, &fitr, &rs.gyro);
        seg_info.get_or_insert(SegmentInfo {
            t0: s.t[seg.0],
            t1: s.t[seg.1 - 1],
            t_split: held.first().map_or(s.t[seg.1 - 1], |r| s.t[r.0]),
            rule: "the longest contiguous run with vehicle_land_detected.landed false (gaps over 0.2 s end a run)".into(),
        });
        out.insert(
            axis.name().to_string(),
            AxisPlant {
                model: f.model,
                sigma: f.sigma,
                covariance: f.covariance.iter().map(|r| r.to_vec()).collect(),
                at_bound: names(&f.at_bound, &["b", "a", "c", "tau", "delay"]),
                absent: names(&f.absent, &["a", "tau", "delay"]),
                inflation: f.inflation,
                disturbance: Disturbance {
                    rms,
                    corner_hz,
                    rate_residual_rms: fit_cmp.rmse,
                },
                vehicle: s.gains,
                fit: fit_cmp,
                held_out: held_cmp,
                arx,
                px4_autotune: px4,
            },
        );
    }
    Ok(PlantFile {
        format: FORMAT.into(),
        version: 1,
        log: path.display().to_string(),
        sha256: anfis::io::sha256_hex(bytes),
        segment: seg_info.expect("at least one axis"),
        split,
        gyro: rs.gyro,
        method: "closed-loop simulation error (indirect closed-loop identification, Ljung 1999 §13.5): the model flown under the vehicle's own PX4 rate PID at the gyro rate, driven by the logged rate setpoint; Levenberg-Marquardt on rate and torque errors".into(),
        axes: out,
    })
}

/// [`identify`] of the log at `path`, axes as `roll,pitch,yaw` text (`None`: all).
pub fn identify_file(path: &Path, axes: Option<&str>, split: f64) -> Result<PlantFile> {
    let axes = RateAxis::parse_list(axes)?;
    let bytes = anfis::io::read_bytes(path)?;
    let log = crate::flightlog::parse(path, &bytes)?;
    identify(path, &bytes, &log, &axes, split)
}

impl PlantFile {
    /// Reads and checks a plant file: its format, and every axis's parameters physical
    /// (b > 0, a ≥ 0, τ > 0, 0 ≤ d ≤ 1 s, all finite); errors name the file and field.
    pub fn read(path: &Path) -> Result<PlantFile> {
        let text = anfis::io::read_text(path)?;
        let p: PlantFile = serde_json::from_str(&text)
            .map_err(|e| Error::file(path, Some(e.line()), format!("not a plant file: {e}")))?;
        if p.format != FORMAT || p.version != 1 {
            return Err(Error::field(
                path,
                "format",
                format!(
                    "expected \"{FORMAT}\" version 1 (a plant file `identify` writes from a log)"
                ),
            ));
        }
        for (name, a) in &p.axes {
            if RateAxis::ALL.iter().all(|(_, n)| n != name) {
                return Err(Error::field(
                    path,
                    format!("axes.{}", anfis::error::clip(name)),
                    "expected roll, pitch or yaw",
                ));
            }
            let cov_ok = a.covariance.len() == 5
                && a.covariance
                    .iter()
                    .all(|r| r.len() == 5 && r.iter().all(|v| v.is_finite()));
            if !cov_ok {
                return Err(Error::field(
                    path,
                    format!("axes.{name}.covariance"),
                    "must be 5 rows of 5 finite numbers",
                ));
            }
            let m = &a.model;
            let checks = [
                ("b", m.b, m.b > 0.0),
                ("a", m.a, m.a >= 0.0),
                ("c", m.c, true),
                ("tau", m.tau, m.tau > 0.0),
                ("delay", m.delay, (0.0..=1.0).contains(&m.delay)),
            ];
            for (f, v, ok) in checks {
                if !(v.is_finite() && ok) {
                    return Err(Error::field(
                        path,
                        format!("axes.{name}.model.{f}"),
                        format!("{} is not a physical value", anfis::error::num(v)),
                    ));
                }
            }
        }
        if !(p.gyro.rate_hz >= 50.0 && p.gyro.rate_hz <= 10_000.0) {
            return Err(Error::field(path, "gyro.rate_hz", "must be 50…10000"));
        }
        Ok(p)
    }
}
