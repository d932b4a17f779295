//! What the data allow: predictions of the logged rate from the logged setpoint alone, the
//! references a closed-loop replay is judged beside.
//!
//! * the setpoint delayed by the lag (0…300 ms, 5-ms steps) that fits the compared rows
//!   best — the strongest "the loop just tracks" baseline;
//! * the best causal linear predictor: a 16-tap FIR on the setpoint as sampled at the
//!   rows (the last logged setpoint at or before each), plus a constant, fitted by least
//!   squares on the fitted part's rows and evaluated on the compared rows. Anything driven
//!   only by the setpoint and linear can at best approach it; what it leaves is the
//!   disturbance.

use super::series::{hold, interp, AxisSeries};

/// FIR taps.
pub const FIR_TAPS: usize = 16;

/// The references on one axis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct References {
    /// R² of the delayed setpoint on the compared rows.
    pub r2_delayed_setpoint: f64,
    /// Its lag [s].
    pub delayed_setpoint_lag_s: f64,
    /// R² of the FIR on the compared rows.
    pub r2_fir: f64,
}

/// 1 − SS_res/SS_tot of `pred` against `y` (NaN when y is constant).
pub fn r2(y: &[f64], pred: &[f64]) -> f64 {
    let n = y.len().max(1) as f64;
    let m = y.iter().sum::<f64>() / n;
    let tot: f64 = y.iter().map(|v| (v - m).powi(2)).sum();
    let res: f64 = y.iter().zip(pred).map(|(a, b)| (a - b).powi(2)).sum();
    if tot > 0.0 {
        1.0 - res / tot
    } else {
        f64::NAN
    }
}

fn rows(runs: &[(usize, usize)]) -> Vec<usize> {
    runs.iter().flat_map(|&(a, b)| a..b).collect()
}

/// The setpoint as sampled at row `k`, `j` rows earlier within its run (or the run's
/// first row's).
fn sp_back(s: &AxisSeries, run: (usize, usize), k: usize, j: usize) -> f64 {
    let r = k.saturating_sub(j).max(run.0);
    hold(&s.sp_t, &s.sp, s.t[r])
}

fn fir_design(s: &AxisSeries, runs: &[(usize, usize)]) -> Vec<(Vec<f64>, f64)> {
    let mut out = Vec::new();
    for &run in runs {
        for k in run.0 + FIR_TAPS - 1..run.1 {
            let mut x: Vec<f64> = (0..FIR_TAPS).map(|j| sp_back(s, run, k, j)).collect();
            x.push(1.0);
            out.push((x, s.w[k]));
        }
    }
    out
}

/// Least squares by the normal equations (ridge 1e-9 of the trace for conditioning).
fn least_squares(rows: &[(Vec<f64>, f64)]) -> Option<Vec<f64>> {
    let p = rows.first()?.0.len();
    let mut a = vec![vec![0.0; p]; p];
    let mut b = vec![0.0; p];
    for (x, y) in rows {
        for i in 0..p {
            b[i] += x[i] * y;
            for j in 0..p {
                a[i][j] += x[i] * x[j];
            }
        }
    }
    let tr: f64 = (0..p).map(|i| a[i][i]).sum::<f64>() / p as f64;
    for (i, row) in a.iter_mut().enumerate() {
        row[i] += 1e-9 * tr.max(1e-300);
    }
    // Gaussian elimination with partial pivoting.
    for c in 0..p {
        let piv = (c..p).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[piv][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, piv);
        b.swap(c, piv);
        for r in c + 1..p {
            let f = a[r][c] / a[c][c];
            for k in c..p {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; p];
    for c in (0..p).rev() {
        let s: f64 = (c + 1..p).map(|k| a[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    Some(x)
}

/// The references for rows `compared`, the FIR fitted on rows `fitted`.
pub fn references(
    s: &AxisSeries,
    fitted: &[(usize, usize)],
    compared: &[(usize, usize)],
) -> References {
    let idx = rows(compared);
    let y: Vec<f64> = idx.iter().map(|&k| s.w[k]).collect();
    let (mut best, mut lag) = (f64::NEG_INFINITY, 0.0);
    for step in 0..=60 {
        let l = step as f64 * 0.005;
        let pred: Vec<f64> = idx
            .iter()
            .map(|&k| interp(&s.sp_t, &s.sp, s.t[k] - l))
            .collect();
        let v = r2(&y, &pred);
        if v > best {
            (best, lag) = (v, l);
        }
    }
    let r2_fir = least_squares(&fir_design(s, fitted)).map_or(f64::NAN, |h| {
        let mut ys = Vec::new();
        let mut pred = Vec::new();
        for &run in compared {
            for k in run.0..run.1 {
                let v: f64 = (0..FIR_TAPS)
                    .map(|j| h[j] * sp_back(s, run, k, j))
                    .sum::<f64>()
                    + h[FIR_TAPS];
                ys.push(s.w[k]);
                pred.push(v);
            }
        }
        r2(&ys, &pred)
    });
    References {
        r2_delayed_setpoint: best,
        delayed_setpoint_lag_s: lag,
        r2_fir,
    }
}
