//! Step responses of rational transfer functions and MATLAB `stepinfo` figures.
//!
//! Definitions (MATLAB `stepinfo` with its defaults, for a response starting at 0):
//! * rise time: from the first time y reaches 10 % of y_final to the first time it
//!   reaches 90 % (`RiseTimeLimits` [0.1 0.9]);
//! * settling time: the time after which |y − y_final| stays within 2 % of
//!   max_t |y(t) − y_final| (`SettlingTimeThreshold` 0.02); for a step from 0 that is
//!   2 % of |y_final| unless the overshoot exceeds 100 %;
//! * overshoot: 100·(max y − y_final)/y_final, floored at 0;
//! * peak: max |y| and the time it occurs.
//!
//! The response is computed exactly at the samples (state-space model discretized with
//! the matrix exponential) and crossing times are linearly interpolated between samples.

use serde::Serialize;

use super::poly;

/// `stepinfo` figures of one response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepInfo {
    /// 10–90 % rise time [s].
    pub rise_time: f64,
    /// 2 % settling time [s].
    pub settling_time: f64,
    /// Overshoot [%].
    pub overshoot_pct: f64,
    /// Peak |y|.
    pub peak: f64,
    /// Time of the peak [s].
    pub peak_time: f64,
    /// Steady-state value (DC gain).
    pub final_value: f64,
}

fn expm(a: &[f64], n: usize) -> Vec<f64> {
    // Scaling and squaring with a Taylor series; fine for the small, well-scaled
    // matrices (n ≤ 8) of loop transfer functions.
    let norm = (0..n)
        .map(|i| (0..n).map(|j| a[i * n + j].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut s = 0;
    while norm / f64::powi(2.0, s) > 0.5 {
        s += 1;
    }
    let scale = f64::powi(2.0, -s);
    let m: Vec<f64> = a.iter().map(|v| v * scale).collect();
    let mut result = vec![0.0; n * n];
    let mut term = vec![0.0; n * n];
    for i in 0..n {
        result[i * n + i] = 1.0;
        term[i * n + i] = 1.0;
    }
    for k in 1..30 {
        term = matmul(&term, &m, n);
        for v in &mut term {
            *v /= k as f64;
        }
        for (r, t) in result.iter_mut().zip(&term) {
            *r += t;
        }
    }
    for _ in 0..s {
        result = matmul(&result, &result, n);
    }
    result
}

fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for k in 0..n {
            let aik = a[i * n + k];
            for j in 0..n {
                c[i * n + j] += aik * b[k * n + j];
            }
        }
    }
    c
}

/// Samples of the unit-step response of num/den at t = 0, dt, …, steps·dt.
/// Requires deg num ≤ deg den.
pub fn step_response(num: &[f64], den: &[f64], dt: f64, steps: usize) -> Vec<f64> {
    let first = den.iter().position(|c| *c != 0.0).unwrap_or(0);
    let lead = den[first];
    let den: Vec<f64> = den[first..].iter().map(|c| c / lead).collect();
    let n = den.len() - 1;
    let mut b = vec![0.0; n + 1];
    for (i, v) in num.iter().rev().enumerate() {
        if i <= n {
            b[n - i] = v / lead;
        }
    }
    let d = b[0];
    // Controllable canonical form: x' = A x + B u, y = C x + D u.
    let c: Vec<f64> = (1..=n).map(|i| b[i] - d * den[i]).collect();
    let aug = n + 1;
    let mut m = vec![0.0; aug * aug];
    for j in 0..n {
        m[j] = -den[j + 1] * dt;
    }
    for i in 1..n {
        m[i * aug + (i - 1)] = dt;
    }
    m[n] = dt; // B = e₁ in the augmented column
    let e = expm(&m, aug);
    let mut x = vec![0.0; n];
    let mut out = Vec::with_capacity(steps + 1);
    for _ in 0..=steps {
        let y = d + c.iter().zip(&x).map(|(ci, xi)| ci * xi).sum::<f64>();
        out.push(y);
        let mut nx = vec![0.0; n];
        for i in 0..n {
            let mut v = e[i * aug + n];
            for j in 0..n {
                v += e[i * aug + j] * x[j];
            }
            nx[i] = v;
        }
        x = nx;
    }
    out
}

/// First time the samples cross `level` going in the direction of `final_value`.
fn first_crossing(y: &[f64], dt: f64, level: f64, rising: bool) -> f64 {
    for k in 1..y.len() {
        let hit = if rising { y[k] >= level } else { y[k] <= level };
        if hit {
            let (a, b) = (y[k - 1], y[k]);
            let frac = if b != a { (level - a) / (b - a) } else { 1.0 };
            return (k as f64 - 1.0 + frac.clamp(0.0, 1.0)) * dt;
        }
    }
    f64::NAN
}

/// `stepinfo` of samples y taken every dt from a response that starts at `y[0]` = 0.
pub fn step_info(y: &[f64], dt: f64, final_value: f64) -> StepInfo {
    let rising = final_value >= 0.0;
    let rise_time = first_crossing(y, dt, 0.9 * final_value, rising)
        - first_crossing(y, dt, 0.1 * final_value, rising);
    let max_err = y
        .iter()
        .map(|v| (v - final_value).abs())
        .fold(0.0, f64::max);
    let thr = 0.02 * max_err;
    let settling_time = match y.iter().rposition(|v| (v - final_value).abs() > thr) {
        None => 0.0,
        Some(k) if k + 1 >= y.len() => f64::NAN,
        Some(k) => {
            let (a, b) = ((y[k] - final_value).abs(), (y[k + 1] - final_value).abs());
            let frac = if a != b { (a - thr) / (a - b) } else { 0.0 };
            (k as f64 + frac.clamp(0.0, 1.0)) * dt
        }
    };
    let (kpk, peak) = y.iter().enumerate().fold((0, 0.0f64), |(ki, m), (k, v)| {
        if v.abs() > m {
            (k, v.abs())
        } else {
            (ki, m)
        }
    });
    let ymax = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let ymin = y.iter().copied().fold(f64::INFINITY, f64::min);
    let overshoot = if final_value == 0.0 {
        0.0
    } else if rising {
        (100.0 * (ymax - final_value) / final_value).max(0.0)
    } else {
        (100.0 * (ymin - final_value) / final_value).max(0.0)
    };
    StepInfo {
        rise_time,
        settling_time,
        overshoot_pct: overshoot,
        peak,
        peak_time: kpk as f64 * dt,
        final_value,
    }
}

/// `stepinfo` of the transfer function num/den, sampled finely over a horizon long
/// enough for the slowest pole to decay.
pub fn tf_step_info(num: &[f64], den: &[f64]) -> anfis::Result<StepInfo> {
    let poles = poly::roots(den)?;
    let slowest = poles
        .iter()
        .map(|p| -p.re)
        .filter(|s| *s > 0.0)
        .fold(f64::INFINITY, f64::min);
    let horizon = if slowest.is_finite() {
        (12.0 / slowest).clamp(1.0, 1.0e4)
    } else {
        100.0
    };
    let steps = 100_000;
    let dt = horizon / steps as f64;
    let y = step_response(num, den, dt, steps);
    let final_value = poly::eval(num, 0.0) / poly::eval(den, 0.0);
    Ok(step_info(&y, dt, final_value))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matlab_stepinfo_documentation_example() {
        // MATLAB stepinfo documentation: G = (8s² + 18s + 32)/(s³ + 6s² + 14s + 24) gives
        // RiseTime 0.2087, SettlingTime 3.4972, Overshoot 26.5302, Peak 1.6871 at 0.5987.
        // Rise and settling times are interpolated crossings and agree to 1e-4. MATLAB
        // reads the peak off its sample grid (0.5987 s); the continuous response's true
        // peak, from the partial-fraction solution, is 1.687246 at 0.60794 s, which is
        // what we report (overshoot 26.5435 %): within 2e-4 and 0.014 % of MATLAB's.
        let s = tf_step_info(&[8.0, 18.0, 32.0], &[1.0, 6.0, 14.0, 24.0]).unwrap();
        assert!((s.rise_time - 0.2087).abs() < 1e-4, "{s:?}");
        assert!((s.settling_time - 3.4972).abs() < 1e-4, "{s:?}");
        assert!((s.peak - 1.687_246_2).abs() < 1e-6, "{s:?}");
        assert!((s.peak_time - 0.60794).abs() < 2e-4, "{s:?}");
        assert!((s.overshoot_pct - 26.543_465).abs() < 1e-4, "{s:?}");
        assert!((s.peak - 1.6871).abs() < 2e-4 && (s.overshoot_pct - 26.5302).abs() < 0.015);
    }

    #[test]
    fn first_order_exact() {
        // 1/(s+1): rise time ln 9 = 2.1972, settling −ln 0.02 = 3.9120, no overshoot.
        let s = tf_step_info(&[1.0], &[1.0, 1.0]).unwrap();
        assert!((s.rise_time - 9f64.ln()).abs() < 1e-4, "{s:?}");
        assert!((s.settling_time + 0.02f64.ln()).abs() < 1e-4, "{s:?}");
        assert_eq!(s.overshoot_pct, 0.0);
    }
}
