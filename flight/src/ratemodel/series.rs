//! A PX4 log's rate loop as time series, per body axis: the gyro samples the rate
//! controller ran on (`vehicle_angular_velocity`, with the torque it answered,
//! `vehicle_torque_setpoint`, joined on `timestamp_sample`), the rate setpoint with its own
//! timestamps, the logged integrators (`rate_ctrl_status`, ≈ 5 Hz), the collective thrust,
//! the airborne flag — and the vehicle's rate-controller configuration from its parameters.
//! Unlike [`crate::flightlog::rate`] (one row per controller output, for training and
//! open-loop replay), this keeps the setpoint as the exogenous signal a closed-loop replay is
//! driven by.

use std::path::Path;

use crate::flightlog::rate::RateAxis;
use crate::flightlog::{Autopilot, FlightLog};
use anfis::error::{Error, Result};

/// The vehicle's rate PID for one axis, as PX4's `mc_rate_control` configures it from
/// the log's parameters: P = K·MC_*RATE_P, I = K·MC_*RATE_I, D = K·MC_*RATE_D, FF =
/// MC_*RATE_FF (not scaled by K), the integrator limit MC_*R_INT_LIM and, for yaw, the
/// output low-pass MC_YAW_TQ_CUTOFF (v1.15+, 0 = off).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AxisGains {
    /// Proportional gain (K·P).
    pub p: f64,
    /// Integral gain (K·I).
    pub i: f64,
    /// Derivative gain on the measured rate (K·D).
    pub d: f64,
    /// Feed-forward of the setpoint.
    pub ff: f64,
    /// Integrator limit.
    pub int_lim: f64,
    /// Output low-pass cut-off [Hz] (0: none).
    pub out_cutoff_hz: f64,
}

/// The gyro path PX4 runs the rate loop on (`VehicleAngularVelocity`, v1.14+): the gyro at
/// IMU_GYRO_RATEMAX, a second-order Butterworth at IMU_GYRO_CUTOFF, and the derivative of
/// that filtered rate low-passed at IMU_DGYRO_CUTOFF by a first-order `AlphaFilter`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GyroPath {
    /// Loop rate [Hz].
    pub rate_hz: f64,
    /// IMU_GYRO_CUTOFF [Hz].
    pub gyro_cutoff_hz: f64,
    /// IMU_DGYRO_CUTOFF [Hz].
    pub dgyro_cutoff_hz: f64,
}

/// One axis's series.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AxisSeries {
    /// `vehicle_angular_velocity.timestamp` [µs] per row.
    pub t_us: Vec<u64>,
    /// The gyro sample's time, `timestamp_sample` [s since the first row].
    pub t: Vec<f64>,
    /// The logged (filtered) body rate [rad/s].
    pub w: Vec<f64>,
    /// The logged filtered rate derivative [rad/s²].
    pub dw: Vec<f64>,
    /// The logged normalized torque setpoint.
    pub u: Vec<f64>,
    /// Whether the vehicle was airborne at the row.
    pub air: Vec<bool>,
    /// Rate-setpoint times [s, same origin] and values [rad/s].
    pub sp_t: Vec<f64>,
    /// Rate-setpoint values [rad/s].
    pub sp: Vec<f64>,
    /// Logged integrator times [s] (empty when `rate_ctrl_status` is not logged).
    pub int_t: Vec<f64>,
    /// Logged integrator values.
    pub int_v: Vec<f64>,
    /// The vehicle's gains on this axis.
    pub gains: AxisGains,
}

/// A log's rate loops as series.
#[derive(Debug, Clone, PartialEq)]
pub struct RateSeries {
    /// Per axis asked for.
    pub axes: Vec<(RateAxis, AxisSeries)>,
    /// The gyro path.
    pub gyro: GyroPath,
    /// Collective thrust magnitude per row (|`vehicle_thrust_setpoint.xyz[2]`|), on the
    /// first axis's rows.
    pub thrust: Vec<f64>,
    /// Rows dropped for a non-finite logged value, summed over the axes.
    pub nonfinite: usize,
}

/// Linear interpolation of (xs, ys) at x, held at the ends.
pub fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    match xs.partition_point(|&v| v <= x) {
        0 => ys.first().copied().unwrap_or(0.0),
        k if k >= xs.len() => ys.last().copied().unwrap_or(0.0),
        k => {
            let (x0, x1) = (xs[k - 1], xs[k]);
            let w = if x1 > x0 { (x - x0) / (x1 - x0) } else { 0.0 };
            ys[k - 1] + w * (ys[k] - ys[k - 1])
        }
    }
}

/// The last value of (xs, ys) at or before x (the first one before the series starts).
pub fn hold(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let k = xs.partition_point(|&v| v <= x);
    ys.get(k.saturating_sub(1)).copied().unwrap_or(0.0)
}

/// The vehicle's gains on `axis` from the log's parameters (errors name the parameter).
pub fn gains(path: &Path, log: &FlightLog, axis: RateAxis) -> Result<AxisGains> {
    let (n, short) = [("ROLL", "RR"), ("PITCH", "PR"), ("YAW", "YR")][axis.index()];
    let g = |s: &str| log.param(path, &format!("MC_{n}RATE_{s}"));
    let k = g("K")?;
    let out_cutoff_hz = if axis == RateAxis::Yaw && log.params.contains_key("MC_YAW_TQ_CUTOFF") {
        log.param_nonnegative(path, "MC_YAW_TQ_CUTOFF")?
    } else {
        0.0
    };
    Ok(AxisGains {
        p: k * g("P")?,
        i: k * g("I")?,
        d: k * g("D")?,
        ff: g("FF")?,
        int_lim: log.param_nonnegative(path, &format!("MC_{short}_INT_LIM"))?,
        out_cutoff_hz,
    })
}

/// The gyro path from the log's parameters; IMU_GYRO_RATEMAX must be in 50…10,000 Hz.
pub fn gyro_path(path: &Path, log: &FlightLog) -> Result<GyroPath> {
    let rate_hz = log.param(path, "IMU_GYRO_RATEMAX")?;
    if !(50.0..=10_000.0).contains(&rate_hz) {
        return Err(Error::file(
            path,
            None,
            format!(
                "parameter IMU_GYRO_RATEMAX is {}: the rate loop's rate must be 50…10000 Hz",
                anfis::error::num(rate_hz)
            ),
        ));
    }
    Ok(GyroPath {
        rate_hz,
        gyro_cutoff_hz: log.param_nonnegative(path, "IMU_GYRO_CUTOFF")?,
        dgyro_cutoff_hz: log.param_nonnegative(path, "IMU_DGYRO_CUTOFF")?,
    })
}

/// The series of `axes` in a PX4 `log` read from `path`.
pub fn extract(path: &Path, log: &FlightLog, axes: &[RateAxis]) -> Result<RateSeries> {
    if log.autopilot != Autopilot::Px4 {
        return Err(Error::file(
            path,
            None,
            "identifying rate dynamics needs a PX4 ULog (vehicle_angular_velocity, vehicle_torque_setpoint, vehicle_rates_setpoint)",
        ));
    }
    const AV: &str = "vehicle_angular_velocity";
    const TQ: &str = "vehicle_torque_setpoint";
    const SP: &str = "vehicle_rates_setpoint";
    let av_t = log.column(path, AV, "timestamp")?;
    let av_s = log.column(path, AV, "timestamp_sample")?;
    let tq_s = log.column(path, TQ, "timestamp_sample")?;
    let sp_t = log.column(path, SP, "timestamp")?;
    let land_t = log.column(path, "vehicle_land_detected", "timestamp")?;
    let landed = log.column(path, "vehicle_land_detected", "landed")?;
    let gyro = gyro_path(path, log)?;
    // Rows: gyro samples the controller answered (a torque with the same sample time).
    let mut rows = Vec::new();
    for (j, &s) in av_s.iter().enumerate() {
        let k = tq_s.partition_point(|&x| x < s);
        if k < tq_s.len() && tq_s[k] == s {
            rows.push((j, k));
        }
    }
    let Some(&(j0, _)) = rows.first() else {
        return Err(Error::file(
            path,
            None,
            "no vehicle_torque_setpoint shares a timestamp_sample with vehicle_angular_velocity",
        ));
    };
    let origin = av_s[j0];
    let sec = |us: f64| (us - origin) * 1e-6;
    let thrust_c = log
        .topic(path, "vehicle_thrust_setpoint")
        .ok()
        .and_then(|t| Some((t.column("timestamp_sample")?, t.column("xyz[2]")?)));
    let integ = log.topics.get("rate_ctrl_status");
    let mut out = Vec::new();
    let mut thrust = Vec::new();
    let mut nonfinite = 0;
    for (n, &axis) in axes.iter().enumerate() {
        let a = axis.index();
        let w = log.column(path, AV, &format!("xyz[{a}]"))?;
        let dw = log.column(path, AV, &format!("xyz_derivative[{a}]"))?;
        let u = log.column(path, TQ, &format!("xyz[{a}]"))?;
        let spc = log.column(path, SP, ["roll", "pitch", "yaw"][a])?;
        let mut s = AxisSeries {
            gains: gains(path, log, axis)?,
            ..Default::default()
        };
        for (k, (&t, &v)) in sp_t.iter().zip(spc).enumerate() {
            if v.is_finite() && (k == 0 || t > sp_t[k - 1]) {
                s.sp_t.push(sec(t));
                s.sp.push(v);
            }
        }
        if let Some(tab) = integ {
            let name = ["rollspeed_integ", "pitchspeed_integ", "yawspeed_integ"][a];
            if let (Some(ts), Some(vs)) = (tab.column("timestamp"), tab.column(name)) {
                for (&t, &v) in ts.iter().zip(vs) {
                    if v.is_finite() {
                        s.int_t.push(sec(t));
                        s.int_v.push(v);
                    }
                }
            }
        }
        for &(j, k) in &rows {
            if !(w[j].is_finite() && dw[j].is_finite() && u[k].is_finite()) {
                nonfinite += 1;
                continue;
            }
            let l = land_t.partition_point(|&x| x <= av_s[j]);
            s.t_us.push(av_t[j] as u64);
            s.t.push(sec(av_s[j]));
            s.w.push(w[j]);
            s.dw.push(dw[j]);
            s.u.push(u[k]);
            s.air.push(l > 0 && landed[l - 1] == 0.0);
            if n == 0 {
                thrust.push(thrust_c.map_or(f64::NAN, |(tt, tz)| hold(tt, tz, av_s[j]).abs()));
            }
        }
        if s.sp.is_empty() {
            return Err(Error::file(
                path,
                None,
                format!("`{SP}` has no finite values"),
            ));
        }
        out.push((axis, s));
    }
    Ok(RateSeries {
        axes: out,
        gyro,
        thrust,
        nonfinite,
    })
}

/// Rows `[start, end)` of one contiguous flight.
pub type Run = (usize, usize);

/// Contiguous runs of airborne rows, as index ranges `[start, end)`: a run ends at a row
/// on the ground or where consecutive gyro samples are more than `max_gap_s` apart (a
/// dropout a closed-loop replay cannot fly through).
pub fn airborne_runs(s: &AxisSeries, max_gap_s: f64) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut start = None;
    for k in 0..s.t.len() {
        let gap = k > 0 && s.t[k] - s.t[k - 1] > max_gap_s;
        if let Some(s0) = start {
            if !s.air[k] || gap {
                runs.push((s0, k));
                start = None;
            }
        }
        if s.air[k] && start.is_none() {
            start = Some(k);
        }
    }
    if let Some(s0) = start {
        runs.push((s0, s.t.len()));
    }
    runs
}

/// The runs split at fraction `split` of their rows (counted together, in time order):
/// the fitted part's runs and the held-out part's.
pub fn split_runs(runs: &[Run], split: f64) -> (Vec<Run>, Vec<Run>) {
    let total: usize = runs.iter().map(|r| r.1 - r.0).sum();
    let mut left = crate::flightlog::rate::split_point(total, split);
    let (mut fit, mut held) = (Vec::new(), Vec::new());
    for &(a, b) in runs {
        let n = b - a;
        if left >= n {
            fit.push((a, b));
            left -= n;
        } else {
            if left > 0 {
                fit.push((a, a + left));
            }
            held.push((a + left, b));
            left = 0;
        }
    }
    (fit, held)
}
