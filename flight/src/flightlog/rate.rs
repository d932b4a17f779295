//! The rate loops of a flight log: per body axis, what the vehicle's rate controller saw
//! and commanded — e = ω_sp − ω [rad/s], the integral term as the controller held it, the
//! derivative of the measured rate as the controller filtered it [rad/s²], the output —
//! on the airborne part, one row per logged controller output; and the vehicle's own
//! rate PID replayed on those inputs with the gains from the log's parameters.
//!
//! PX4 (mc_rate_control, `RateControl::update`, PX4 v1.12 and later): torque =
//! K·P·e + ∫ − K·D·ω̇_f + FF·ω_sp per axis, where ∫ is the integrator (which already holds
//! K·I), ω̇_f the gyro derivative low-pass filtered at IMU_DGYRO_CUTOFF that
//! `vehicle_angular_velocity` publishes as `xyz_derivative`, and, where the parameter
//! exists (v1.15+), the yaw output low-pass filtered at MC_YAW_TQ_CUTOFF (an AlphaFilter,
//! α = dt/(dt + 1/(2π·f_c))). Rows: `vehicle_torque_setpoint`, each joined to the
//! `vehicle_angular_velocity` sample it was computed from (equal `timestamp_sample`;
//! rows without one are dropped), the last `vehicle_rates_setpoint` at or before it,
//! and `rate_ctrl_status`'s integrators interpolated in time (PX4 logs them at ≈ 5 Hz;
//! a log without them has the integral rebuilt from the logged errors).
//! Airborne: `vehicle_land_detected.landed` false.
//!
//! ArduPilot (Copter 3.x, `AC_AttitudeControl::rate_bf_to_motor_*` with `AC_PID`): out =
//! P·e + ∫I·e dt (limited to ±IMAX) + D·ė_f, in centidegrees/s, ė_f the error's
//! derivative low-pass filtered at RATE_*_FILT_HZ; the `RATE` message logs RDes, R
//! (centidegrees/s — the values show it: R follows IMU.GyrX × 5,730) and *Out. The log
//! has no PID terms, so ∫ and ė_f are rebuilt from the logged errors at the log's own
//! ≈ 10 Hz — a 400-Hz loop seen at 10 Hz, which bounds how well any replay can fit.
//! Airborne: CTUN.ThrOut above 10 % (of 0–1000).

use std::path::Path;

use super::{Autopilot, FlightLog};
use anfis::error::{Error, Result};

/// A body axis of the rate loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum RateAxis {
    /// x.
    Roll,
    /// y.
    Pitch,
    /// z.
    Yaw,
}

impl RateAxis {
    /// Every axis, with its name.
    pub const ALL: [(RateAxis, &'static str); 3] = [
        (RateAxis::Roll, "roll"),
        (RateAxis::Pitch, "pitch"),
        (RateAxis::Yaw, "yaw"),
    ];

    /// `roll`, `pitch` or `yaw`.
    pub fn name(self) -> &'static str {
        Self::ALL[self.index()].1
    }

    /// 0, 1, 2.
    pub fn index(self) -> usize {
        self as usize
    }

    /// `roll,pitch,yaw` (any of them, each once); `None` is all three. Errors name the
    /// field `axis`.
    pub fn parse_list(text: Option<&str>) -> Result<Vec<RateAxis>> {
        let Some(text) = text else {
            return Ok(Self::ALL.iter().map(|a| a.0).collect());
        };
        let mut axes = Vec::new();
        for s in text.split(',') {
            let (a, _) = Self::ALL
                .iter()
                .find(|(_, n)| *n == s.trim())
                .ok_or_else(|| {
                    Error::at(
                        "axis",
                        format!("`{}`: expected roll, pitch or yaw", anfis::error::clip(s)),
                    )
                })?;
            if !axes.contains(a) {
                axes.push(*a);
            }
        }
        Ok(axes)
    }
}

/// Which part of the log to take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// Every airborne row.
    Airborne,
    /// Airborne rows with t0 ≤ t ≤ t1 [s since the log's first controller output].
    Window(f64, f64),
}

impl Segment {
    /// `airborne` (or nothing) or `T0:T1` with T0 < T1; errors name the field `segment`.
    pub fn parse(text: Option<&str>) -> Result<Segment> {
        let bad = || Error::at("segment", "expected airborne or T0:T1 (seconds, T0 < T1)");
        match text {
            None | Some("airborne") => Ok(Segment::Airborne),
            Some(t) => {
                let (a, b) = t.split_once(':').ok_or_else(bad)?;
                let a: f64 = a.trim().parse().map_err(|_| bad())?;
                let b: f64 = b.trim().parse().map_err(|_| bad())?;
                if a.is_finite() && b.is_finite() && a < b {
                    Ok(Segment::Window(a, b))
                } else {
                    Err(bad())
                }
            }
        }
    }
}

/// One axis's rows, in log order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AxisRows {
    /// Time [s since the log's first controller output].
    pub t: Vec<f64>,
    /// Rate error ω_sp − ω [rad/s].
    pub e: Vec<f64>,
    /// The integral term as the controller held it (output units).
    pub i: Vec<f64>,
    /// The measured rate's derivative as the controller filtered it [rad/s²] (ArduPilot:
    /// the error's, as its PID differentiates the error).
    pub dw: Vec<f64>,
    /// The logged controller output.
    pub u: Vec<f64>,
    /// The rate setpoint [rad/s].
    pub sp: Vec<f64>,
    /// The vehicle's own PID on these inputs, over every row (its filters warm from the
    /// log's first row).
    pub replay: Vec<f64>,
    /// Whether the row is in the segment asked for.
    pub keep: Vec<bool>,
}

impl AxisRows {
    /// The rows in the segment asked for, in log order.
    pub fn kept(&self) -> Vec<usize> {
        (0..self.t.len()).filter(|&k| self.keep[k]).collect()
    }

    /// The kept rows after fraction `from` of them (the chronological split's second part).
    pub fn kept_after(&self, from: f64) -> Vec<usize> {
        let kept = self.kept();
        kept[split_point(kept.len(), from)..].to_vec()
    }
}

/// Where fraction `f` of `n` chronological rows ends: the first row of the second part.
pub fn split_point(n: usize, f: f64) -> usize {
    ((n as f64 * f).floor() as usize).min(n)
}

/// A log's rate loops.
#[derive(Debug, Clone, PartialEq)]
pub struct RateLog {
    /// Who flew it.
    pub autopilot: Autopilot,
    /// Per axis asked for.
    pub axes: Vec<(RateAxis, AxisRows)>,
    /// Rows dropped because no rate sample matched the output (PX4).
    pub unmatched: usize,
    /// Samples dropped, summed over the axes, because a logged value they use (rate,
    /// setpoint, derivative, integrator, output) was NaN or infinite; the filters the
    /// replay rebuilds step over them.
    pub nonfinite: usize,
    /// Median controller-output rate in the log [Hz].
    pub rate_hz: f64,
    /// The gains used, by parameter name.
    pub gains: Vec<(String, f64)>,
    /// How "airborne" was decided.
    pub airborne_rule: &'static str,
}

/// The index of the last `times` entry ≤ `t` (times ascending), if any.
fn last_at(times: &[f64], t: f64) -> Option<usize> {
    times.partition_point(|&x| x <= t).checked_sub(1)
}

/// Linear interpolation of (xs, ys) at x, held at the ends.
fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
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

/// The rate loops of `log` (read from `path`) on `segment`.
pub fn extract(
    path: &Path,
    log: &FlightLog,
    axes: &[RateAxis],
    segment: Segment,
) -> Result<RateLog> {
    let mut r = match log.autopilot {
        Autopilot::Px4 => px4(path, log, axes)?,
        Autopilot::ArduPilot => ardupilot(path, log, axes)?,
    };
    for (_, a) in &mut r.axes {
        if let Segment::Window(t0, t1) = segment {
            for (k, t) in a.t.iter().enumerate() {
                a.keep[k] &= (t0..=t1).contains(t);
            }
        }
    }
    if r.axes.iter().all(|(_, a)| !a.keep.iter().any(|&k| k)) {
        return Err(Error::file(
            path,
            None,
            "no airborne controller output in the segment asked for",
        ));
    }
    Ok(r)
}

fn median_rate(t: &[f64]) -> f64 {
    let mut d: Vec<f64> = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).map_or(0.0, |m| 1.0 / m)
}

fn px4(path: &Path, log: &FlightLog, axes: &[RateAxis]) -> Result<RateLog> {
    const TQ: &str = "vehicle_torque_setpoint";
    const AV: &str = "vehicle_angular_velocity";
    let t_out = log.column(path, TQ, "timestamp")?;
    let s_out = log.column(path, TQ, "timestamp_sample")?;
    let s_av = log.column(path, AV, "timestamp_sample")?;
    let sp_t = log.column(path, "vehicle_rates_setpoint", "timestamp")?;
    let land_t = log.column(path, "vehicle_land_detected", "timestamp")?;
    let landed = log.column(path, "vehicle_land_detected", "landed")?;
    let integ = log.topics.get("rate_ctrl_status");
    // Rows: outputs whose rate sample is in the log.
    let mut rows = Vec::new();
    for k in 0..t_out.len() {
        let j = s_av.partition_point(|&x| x < s_out[k]);
        if j < s_av.len() && s_av[j] == s_out[k] {
            rows.push((k, j));
        }
    }
    let t0 = t_out.first().copied().unwrap_or(0.0);
    let names = [
        ("ROLL", "RR", "roll", "rollspeed_integ"),
        ("PITCH", "PR", "pitch", "pitchspeed_integ"),
        ("YAW", "YR", "yaw", "yawspeed_integ"),
    ];
    let mut gains = Vec::new();
    let mut out = Vec::new();
    let mut nonfinite = 0;
    for &ax in axes {
        let a = ax.index();
        let (n, _, spn, intn) = names[a];
        let g = |s: &str| -> Result<f64> {
            let name = format!("MC_{n}RATE_{s}");
            log.param(path, &name)
        };
        let (k, p, i, d, ff) = (g("K")?, g("P")?, g("I")?, g("D")?, g("FF")?);
        for (s, v) in [("K", k), ("P", p), ("I", i), ("D", d), ("FF", ff)] {
            gains.push((format!("MC_{n}RATE_{s}"), v));
        }
        let yaw_cut = (ax == RateAxis::Yaw && log.params.contains_key("MC_YAW_TQ_CUTOFF"))
            .then(|| log.param_nonnegative(path, "MC_YAW_TQ_CUTOFF"))
            .transpose()?
            .filter(|c| *c > 0.0);
        if let Some(c) = yaw_cut {
            gains.push(("MC_YAW_TQ_CUTOFF".into(), c));
        }
        let w = log.column(path, AV, &format!("xyz[{a}]"))?;
        let dwc = log.column(path, AV, &format!("xyz_derivative[{a}]"))?;
        let u = log.column(path, TQ, &format!("xyz[{a}]"))?;
        let spc = log.column(path, "vehicle_rates_setpoint", spn)?;
        let ic = integ.map(|t| (t.column("timestamp"), t.column(intn)));
        let mut rowsd = AxisRows::default();
        let mut lpf: Option<f64> = None;
        let mut last_s = None;
        let (mut rebuilt, mut last_t) = (0.0f64, None);
        let lim = log.param_nonnegative(path, &format!("MC_{}_INT_LIM", names[a].1))?;
        for &(kk, j) in &rows {
            let t = t_out[kk];
            let Some(si) = last_at(sp_t, t) else { continue };
            let e = spc[si] - w[j];
            if !(e.is_finite() && dwc[j].is_finite() && u[kk].is_finite()) {
                nonfinite += 1;
                continue;
            }
            let air = last_at(land_t, t).is_some_and(|l| landed[l] == 0.0);
            let int = match ic {
                Some((Some(ts), Some(vs))) => interp(ts, vs, t),
                _ => {
                    // Not logged: PX4's `RateControl::updateIntegral` rebuilt at the log's
                    // rate — i_factor = max(0, 1 − (e / 400°/s)²), K·I·e·dt, limited to
                    // ±INT_LIM, frozen on the ground.
                    let dt = last_t.map_or(0.0, |t0: f64| (t - t0) * 1e-6);
                    if air {
                        let f = (1.0 - (e / 400f64.to_radians()).powi(2)).max(0.0);
                        rebuilt = (rebuilt + f * k * i * e * dt).clamp(-lim, lim);
                    }
                    rebuilt
                }
            };
            last_t = Some(t);
            if !int.is_finite() {
                nonfinite += 1;
                continue;
            }
            let raw = k * p * e + int - k * d * dwc[j] + ff * spc[si];
            let y = match yaw_cut {
                Some(c) => {
                    let dt = last_s.map_or(0.0, |s0: f64| (s_out[kk] - s0) * 1e-6);
                    let prev = lpf.unwrap_or(u[kk]);
                    let alpha = dt / (dt + 1.0 / (2.0 * std::f64::consts::PI * c));
                    let v = prev + alpha * (raw - prev);
                    lpf = Some(v);
                    v
                }
                None => raw,
            };
            last_s = Some(s_out[kk]);
            rowsd.t.push((t - t0) * 1e-6);
            rowsd.e.push(e);
            rowsd.i.push(int);
            rowsd.dw.push(dwc[j]);
            rowsd.u.push(u[kk]);
            rowsd.sp.push(spc[si]);
            rowsd.replay.push(y);
            rowsd.keep.push(air);
        }
        out.push((ax, rowsd));
    }
    let rate_hz = median_rate(t_out) * 1e6;
    Ok(RateLog {
        autopilot: Autopilot::Px4,
        axes: out,
        unmatched: t_out.len() - rows.len(),
        nonfinite,
        rate_hz,
        gains,
        airborne_rule: "vehicle_land_detected.landed = false",
    })
}

fn ardupilot(path: &Path, log: &FlightLog, axes: &[RateAxis]) -> Result<RateLog> {
    let t = log.column(path, "RATE", "timestamp")?;
    let ct = log.column(path, "CTUN", "timestamp")?;
    let thr = log.column(path, "CTUN", "ThrOut")?;
    let names = [("R", "RLL"), ("P", "PIT"), ("Y", "YAW")];
    let t0 = t.first().copied().unwrap_or(0.0);
    let deg = std::f64::consts::PI / 180.0;
    let mut gains = Vec::new();
    let mut out = Vec::new();
    let mut nonfinite = 0;
    for &ax in axes {
        let (col, par) = names[ax.index()];
        let g = |s: &str| log.param(path, &format!("RATE_{par}_{s}"));
        let limit = |s: &str| log.param_nonnegative(path, &format!("RATE_{par}_{s}"));
        let (p, i, d) = (g("P")?, g("I")?, g("D")?);
        let (imax, fhz) = (limit("IMAX")?, limit("FILT_HZ")?);
        for (s, v) in [
            ("P", p),
            ("I", i),
            ("D", d),
            ("IMAX", imax),
            ("FILT_HZ", fhz),
        ] {
            gains.push((format!("RATE_{par}_{s}"), v));
        }
        let des = log.column(path, "RATE", &format!("{col}Des"))?;
        let act = log.column(path, "RATE", col)?;
        let u = log.column(path, "RATE", &format!("{col}Out"))?;
        let mut r = AxisRows::default();
        let (mut integ, mut deriv) = (0.0f64, 0.0f64);
        // The last sample with finite values, (time, error): a non-finite sample is
        // dropped and the filters step over it, so a NaN never enters their state.
        let mut last: Option<(f64, f64)> = None;
        let mut after_gap = false;
        for k in 0..t.len() {
            let e = des[k] - act[k]; // centidegrees/s
            if !(e.is_finite() && u[k].is_finite()) {
                nonfinite += 1;
                after_gap = true;
                continue;
            }
            let dt = last.map_or(0.0, |(t0, _)| (t[k] - t0) * 1e-6);
            let air = last_at(ct, t[k]).is_some_and(|c| thr[c] > 100.0);
            if air && dt > 0.0 {
                integ = (integ + e * i * dt).clamp(-imax, imax);
            }
            if let (Some((_, e0)), true) = (last, dt > 0.0) {
                let raw = (e - e0) / dt;
                let alpha = dt / (dt + 1.0 / (2.0 * std::f64::consts::PI * fhz));
                deriv += alpha * (raw - deriv);
            }
            last = Some((t[k], e));
            r.t.push((t[k] - t0) * 1e-6);
            r.e.push(e * 0.01 * deg);
            r.i.push(integ);
            r.dw.push(deriv * 0.01 * deg);
            r.u.push(u[k]);
            r.sp.push(des[k] * 0.01 * deg);
            r.replay
                .push((p * e + integ + d * deriv).clamp(-5000.0, 5000.0));
            // The first row after a dropped sample differentiates across the gap: not kept.
            r.keep.push(air && !after_gap);
            after_gap = false;
        }
        out.push((ax, r));
    }
    Ok(RateLog {
        autopilot: Autopilot::ArduPilot,
        axes: out,
        unmatched: 0,
        nonfinite,
        rate_hz: median_rate(t) * 1e6,
        gains,
        airborne_rule: "CTUN.ThrOut > 100 (10 % of 0–1000)",
    })
}

/// How well `replay` reproduces `logged` on the rows of `keep`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Fit {
    /// 1 − SS_res/SS_tot.
    pub r2: f64,
    /// Root-mean-square error (output units).
    pub rmse: f64,
    /// Largest |error|.
    pub max_abs: f64,
    /// Rows compared.
    pub n: usize,
}

/// The fit of `y_hat` to `y` over the rows where `keep` holds.
pub fn fit(y: &[f64], y_hat: &[f64], keep: &[bool]) -> Fit {
    let pairs: Vec<(f64, f64)> = y
        .iter()
        .zip(y_hat)
        .zip(keep)
        .filter(|(_, k)| **k)
        .map(|((a, b), _)| (*a, *b))
        .collect();
    let n = pairs.len();
    let mean = pairs.iter().map(|p| p.0).sum::<f64>() / n.max(1) as f64;
    let ss_tot: f64 = pairs.iter().map(|p| (p.0 - mean).powi(2)).sum();
    let ss_res: f64 = pairs.iter().map(|p| (p.0 - p.1).powi(2)).sum();
    Fit {
        r2: if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else {
            f64::NAN
        },
        rmse: (ss_res / n.max(1) as f64).sqrt(),
        max_abs: pairs.iter().map(|p| (p.0 - p.1).abs()).fold(0.0, f64::max),
        n,
    }
}
