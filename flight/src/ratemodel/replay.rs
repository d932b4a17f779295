//! The closed-loop replay an identified axis is judged by: the model flown under the
//! vehicle's own PX4 rate PID ([`Px4Pid`], the log's gains, at the gyro rate), driven only
//! by the logged rate setpoint, its state and integrator taken from the log once at the
//! start of each compared run — compared with the logged rate, tracking error and torque,
//! beside the references ([`super::refs`]) of what a setpoint-driven prediction can reach.

use super::closedloop::{AxisModel, Flown};
use super::fit::Runs;
use super::refs::{r2, references};
use super::series::{interp, AxisSeries, GyroPath};

/// A closed-loop replay's figures on some rows.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Compared {
    /// Rows compared.
    pub rows: usize,
    /// R² of the replayed rate against the logged rate.
    #[serde(with = "nan_null")]
    pub r2: f64,
    /// R² of the replayed tracking error ω_sp − ω against the logged one.
    #[serde(with = "nan_null")]
    pub r2_error: f64,
    /// R² of the replayed torque against the logged torque.
    #[serde(with = "nan_null")]
    pub r2_torque: f64,
    /// RMS rate error [rad/s].
    #[serde(with = "nan_null")]
    pub rmse: f64,
    /// R² of the best-lag delayed setpoint on these rows.
    #[serde(with = "nan_null")]
    pub r2_delayed_setpoint: f64,
    /// That lag [s].
    pub delayed_setpoint_lag_s: f64,
    /// R² of the 16-tap FIR (fitted on the fitted part) on these rows.
    #[serde(with = "nan_null")]
    pub r2_fir: f64,
    /// Share of controller ticks at the ±1 torque limit.
    pub saturated: f64,
}

/// One compared row of a replay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// `vehicle_angular_velocity.timestamp` [µs].
    pub timestamp_us: u64,
    /// The logged setpoint at the row [rad/s].
    pub setpoint: f64,
    /// The logged rate [rad/s].
    pub logged: f64,
    /// The replayed rate [rad/s].
    pub replayed: f64,
    /// The logged torque.
    pub logged_torque: f64,
    /// The replayed torque.
    pub replayed_torque: f64,
}

/// The replay of `m` on the `compared` runs of `s`, row by row.
pub fn rows(
    s: &AxisSeries,
    gyro: &GyroPath,
    m: &AxisModel,
    compared: &[(usize, usize)],
) -> (Vec<Row>, Vec<Flown>) {
    let flown = Runs {
        s,
        gyro,
        runs: compared,
    }
    .fly(m);
    let mut out = Vec::new();
    for (f, &(a, _)) in flown.iter().zip(compared) {
        for j in 0..f.w.len() {
            let k = a + j;
            out.push(Row {
                timestamp_us: s.t_us[k],
                setpoint: interp(&s.sp_t, &s.sp, s.t[k]),
                logged: s.w[k],
                replayed: f.w[j],
                logged_torque: s.u[k],
                replayed_torque: f.u[j],
            });
        }
    }
    (out, flown)
}

/// The figures of the replay of `m` on `compared`, references with the FIR fitted on
/// `fitted`.
pub fn compare(
    s: &AxisSeries,
    gyro: &GyroPath,
    m: &AxisModel,
    fitted: &[(usize, usize)],
    compared: &[(usize, usize)],
) -> Compared {
    let (rs, flown) = rows(s, gyro, m, compared);
    let col = |f: fn(&Row) -> f64| rs.iter().map(f).collect::<Vec<f64>>();
    let (y, p) = (col(|r| r.logged), col(|r| r.replayed));
    let n = rs.len().max(1) as f64;
    let rmse = (y.iter().zip(&p).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / n).sqrt();
    let refs = references(s, fitted, compared);
    let ticks: usize = flown.iter().map(|f| f.ticks).sum();
    let sat: usize = flown.iter().map(|f| f.saturated).sum();
    Compared {
        rows: rs.len(),
        r2: r2(&y, &p),
        r2_error: r2(
            &col(|r| r.setpoint - r.logged),
            &col(|r| r.setpoint - r.replayed),
        ),
        r2_torque: r2(&col(|r| r.logged_torque), &col(|r| r.replayed_torque)),
        rmse,
        r2_delayed_setpoint: refs.r2_delayed_setpoint,
        delayed_setpoint_lag_s: refs.delayed_setpoint_lag_s,
        r2_fir: refs.r2_fir,
        saturated: sat as f64 / ticks.max(1) as f64,
    }
}

/// Figures that may be NaN (a diverged replay, a constant signal): JSON `null` both ways.
pub mod nan_null {
    use serde::{Deserialize, Deserializer, Serializer};

    /// Writes a non-finite value as `null`.
    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else {
            s.serialize_none()
        }
    }

    /// Reads `null` as NaN.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}
