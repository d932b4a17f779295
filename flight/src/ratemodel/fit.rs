//! Identifying one axis's [`AxisModel`] from a PX4 log by closed-loop simulation error.
//!
//! The data come from a closed loop: the vehicle's PID turned every disturbance into
//! torque, so the logged torque is correlated with what the model cannot explain, and an
//! output-error or least-squares fit from the logged torque is biased (here: b low by an
//! order of magnitude, or negative). The setpoint is the exogenous signal. So, following
//! the indirect approach to closed-loop identification (Ljung, *System Identification*,
//! 2nd ed., 1999, §13.5; Söderström and Stoica, *System Identification*, 1989, ch. 10),
//! the model is flown *with the vehicle's own, known controller* ([`Px4Pid`] with the
//! log's gains), driven only by the logged rate setpoint, and its parameters minimize the
//! simulation error of that closed loop: the filtered rate and the torque, each scaled by
//! its logged standard deviation, over every fitted row. Each contiguous airborne run is
//! flown once from its logged state (rate, derivative, integrator, torque).
//!
//! Minimized by Levenberg–Marquardt (Marquardt 1963) on (ln b, a, c, ln τ, d) within
//! bounds, from the best few points of a coarse grid; the Jacobian by forward
//! differences. Uncertainty: the Gauss–Newton covariance s²·(JᵀJ)⁻¹, inflated by
//! n / n_eff for the residual's autocorrelation (n_eff = n / (1 + 2 Σ ρ_k), the sum up to
//! the first lag whose ρ falls below 0.05) — the residual is a coloured disturbance, not
//! white noise, and treating it as white would claim far too much certainty.

use super::closedloop::{fly, AxisModel, Drive, Flown, Px4Pid, Start};
use super::series::{interp, AxisSeries, GyroPath};

/// The parameters' bounds, (ln b, a, c, ln τ, d): b in 1…10⁵ rad/s², a in 0…40 1/s, c in
/// ±500 rad/s², τ in 2…250 ms (multicopter motors: ≈ 10–100 ms), d in 0…80 ms.
pub const BOUNDS: [(f64, f64); 5] = [
    (0.0, 11.512_925_464_970_229),
    (0.0, 40.0),
    (-500.0, 500.0),
    (-6.214_608_098_422_191, -1.386_294_361_119_890_6),
    (0.0, 0.08),
];

/// A fitted axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Fitted {
    /// The parameters.
    pub model: AxisModel,
    /// One standard deviation of each, in [`AxisModel`]'s order and units.
    pub sigma: AxisModel,
    /// Which parameters ended within 0.5 % of a bound that is a guess, not physics (b, a,
    /// c, τ, d): b's and c's either way, the upper ones of a, τ and d.
    pub at_bound: [bool; 5],
    /// Which of a, τ, d ended at their physical floor (no damping, a lag below 2 ms, no
    /// dead time): the data show none, so the model has none of it — a simpler nested
    /// model, not a bound the fit is pinned against.
    pub absent: [bool; 3],
    /// The covariance of the fit's coordinates (ln b, a, c, ln τ, d), inflated as `sigma`
    /// is: the parameters are correlated (a longer dead time trades against a larger b),
    /// so a plant drawn within the uncertainty is drawn from this, not from `sigma` alone.
    pub covariance: [[f64; 5]; 5],
    /// The fitted rows.
    pub rows: usize,
    /// The autocorrelation inflation n / n_eff applied to the covariance.
    pub inflation: f64,
    /// Levenberg–Marquardt iterations of the winning start.
    pub iterations: usize,
}

/// The data a fit flies: one run per contiguous part.
pub struct Runs<'a> {
    /// The axis's series.
    pub s: &'a AxisSeries,
    /// The gyro path.
    pub gyro: &'a GyroPath,
    /// Row ranges `[a, b)`.
    pub runs: &'a [(usize, usize)],
}

/// The start of a replay at row `k`: the logged rate, derivative, torque and the
/// integrator (from `rate_ctrl_status`, interpolated; without it, what makes the PID's
/// output equal the logged torque at that row).
pub fn start_at(s: &AxisSeries, k: usize) -> Start {
    let g = &s.gains;
    let sp = interp(&s.sp_t, &s.sp, s.t[k]);
    let i = if s.int_t.is_empty() {
        s.u[k] - g.p * (sp - s.w[k]) + g.d * s.dw[k] - g.ff * sp
    } else {
        interp(&s.int_t, &s.int_v, s.t[k])
    };
    Start {
        w: s.w[k],
        dw: s.dw[k],
        i,
        u: s.u[k],
    }
}

impl Runs<'_> {
    /// Flies `m` under the vehicle's PID on each run.
    pub fn fly(&self, m: &AxisModel) -> Vec<Flown> {
        self.runs
            .iter()
            .map(|&(a, b)| {
                let mut pid = Px4Pid::new(self.s.gains);
                let drive = Drive {
                    sp_t: &self.s.sp_t,
                    sp: &self.s.sp,
                    t: &self.s.t[a..b],
                    dist: None,
                };
                fly(m, self.gyro, &mut pid, start_at(self.s, a), drive)
            })
            .collect()
    }

    fn rows(&self) -> usize {
        self.runs.iter().map(|r| r.1 - r.0).sum()
    }

    fn scales(&self) -> (f64, f64) {
        let sd = |v: &dyn Fn(usize) -> f64| {
            let n = self.rows().max(1) as f64;
            let idx = || self.runs.iter().flat_map(|&(a, b)| a..b);
            let m = idx().map(v).sum::<f64>() / n;
            (idx().map(|k| (v(k) - m).powi(2)).sum::<f64>() / n)
                .sqrt()
                .max(1e-9)
        };
        (sd(&|k| self.s.w[k]), sd(&|k| self.s.u[k]))
    }

    /// The scaled residuals of `m`: rate errors, then torque errors.
    fn residuals(&self, m: &AxisModel, scales: (f64, f64)) -> Vec<f64> {
        let flown = self.fly(m);
        let mut r = Vec::with_capacity(2 * self.rows());
        for (f, &(a, _)) in flown.iter().zip(self.runs) {
            for (j, w) in f.w.iter().enumerate() {
                r.push(finite_or((w - self.s.w[a + j]) / scales.0));
            }
        }
        for (f, &(a, _)) in flown.iter().zip(self.runs) {
            for (j, u) in f.u.iter().enumerate() {
                r.push(finite_or((u - self.s.u[a + j]) / scales.1));
            }
        }
        r
    }
}

fn finite_or(v: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        1e3
    }
}

fn model_of(q: &[f64; 5]) -> AxisModel {
    AxisModel {
        b: q[0].exp(),
        a: q[1],
        c: q[2],
        tau: q[3].exp(),
        delay: q[4],
    }
}

fn clamp(mut q: [f64; 5]) -> [f64; 5] {
    for (v, (lo, hi)) in q.iter_mut().zip(BOUNDS) {
        *v = v.clamp(lo, hi);
    }
    q
}

fn sse(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// Solves the symmetric positive system `a x = b` (n ≤ 5) by Gaussian elimination with
/// partial pivoting; `None` when singular.
fn solve(mut a: [[f64; 5]; 5], mut b: [f64; 5]) -> Option<[f64; 5]> {
    for c in 0..5 {
        let p = (c..5).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..5 {
            let f = a[r][c] / a[c][c];
            for k in c..5 {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 5];
    for c in (0..5).rev() {
        let s: f64 = (c + 1..5).map(|k| a[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    Some(x)
}

fn jacobian(runs: &Runs, q: &[f64; 5], r0: &[f64], scales: (f64, f64)) -> Vec<[f64; 5]> {
    let mut j = vec![[0.0; 5]; r0.len()];
    for p in 0..5 {
        let step = [1e-4, 1e-3, 1e-3, 1e-4, 1e-5][p];
        let mut qp = *q;
        // Step inward at an upper bound so the difference stays inside the box.
        let h = if qp[p] + step > BOUNDS[p].1 {
            -step
        } else {
            step
        };
        qp[p] += h;
        let rp = runs.residuals(&model_of(&qp), scales);
        for (row, (a, b)) in j.iter_mut().zip(rp.iter().zip(r0)) {
            row[p] = (a - b) / h;
        }
    }
    j
}

fn normal(j: &[[f64; 5]], r: &[f64]) -> ([[f64; 5]; 5], [f64; 5]) {
    let mut h = [[0.0; 5]; 5];
    let mut g = [0.0; 5];
    for (row, &ri) in j.iter().zip(r) {
        for a in 0..5 {
            g[a] += row[a] * ri;
            for b in 0..5 {
                h[a][b] += row[a] * row[b];
            }
        }
    }
    (h, g)
}

/// Levenberg–Marquardt from `q`; (parameters, residuals, iterations).
fn levenberg_marquardt(
    runs: &Runs,
    q0: [f64; 5],
    scales: (f64, f64),
) -> ([f64; 5], Vec<f64>, usize) {
    let mut q = clamp(q0);
    let mut r = runs.residuals(&model_of(&q), scales);
    let mut cost = sse(&r);
    let mut lambda = 1e-3;
    let mut it = 0;
    while it < 60 {
        it += 1;
        let j = jacobian(runs, &q, &r, scales);
        let (h, g) = normal(&j, &r);
        let mut improved = false;
        while lambda < 1e10 {
            let mut a = h;
            for d in 0..5 {
                a[d][d] += lambda * h[d][d].max(1e-12);
            }
            let Some(step) = solve(a, g.map(|v| -v)) else {
                lambda *= 10.0;
                continue;
            };
            let mut qn = q;
            for d in 0..5 {
                qn[d] += step[d];
            }
            let qn = clamp(qn);
            let rn = runs.residuals(&model_of(&qn), scales);
            let cn = sse(&rn);
            if cn < cost {
                let gain = (cost - cn) / cost.max(1e-300);
                (q, r, cost) = (qn, rn, cn);
                lambda = (lambda / 3.0).max(1e-9);
                improved = gain > 1e-9;
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    (q, r, it)
}

/// n / n_eff of the rate residuals (the first half of `r`), ≥ 1.
fn inflation(r: &[f64], runs: &[(usize, usize)]) -> f64 {
    let n = r.len() / 2;
    let rate = &r[..n];
    let mean = rate.iter().sum::<f64>() / n.max(1) as f64;
    let var = rate.iter().map(|v| (v - mean).powi(2)).sum::<f64>();
    if var <= 0.0 {
        return 1.0;
    }
    let longest = runs.iter().map(|r| r.1 - r.0).max().unwrap_or(0);
    let mut sum = 0.0;
    for lag in 1..longest.min(500) {
        let c: f64 = (lag..n)
            .map(|k| (rate[k] - mean) * (rate[k - lag] - mean))
            .sum::<f64>()
            / var;
        if c < 0.05 {
            break;
        }
        sum += c;
    }
    (1.0 + 2.0 * sum).max(1.0)
}

/// Fits the axis on `runs` (see the module's notes).
pub fn fit(runs: &Runs) -> Fitted {
    let scales = runs.scales();
    let p = runs.s.gains.p.abs().max(1e-3);
    // Coarse grid: loop gains b·P of 1…300 rad/s, lags and delays through their ranges.
    let mut starts = Vec::new();
    for kb in [1.0f64, 3.0, 10.0, 30.0, 100.0, 300.0] {
        for tau in [0.01f64, 0.03, 0.08] {
            for d in [0.0, 0.01, 0.025, 0.05] {
                let q = clamp([(kb / p).ln(), 0.0, 0.0, tau.ln(), d]);
                let c = sse(&runs.residuals(&model_of(&q), scales));
                starts.push((c, q));
            }
        }
    }
    starts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best: Option<([f64; 5], Vec<f64>, usize)> = None;
    for (_, q) in starts.iter().take(3) {
        let cand = levenberg_marquardt(runs, *q, scales);
        if best.as_ref().is_none_or(|b| sse(&cand.1) < sse(&b.1)) {
            best = Some(cand);
        }
    }
    let (q, r, iterations) = best.expect("the grid is not empty");
    let infl = inflation(&r, runs.runs);
    let j = jacobian(runs, &q, &r, scales);
    let (h, _) = normal(&j, &r);
    let dof = (r.len().saturating_sub(5)).max(1) as f64;
    let s2 = sse(&r) / dof * infl;
    let mut cov = [[f64::INFINITY; 5]; 5];
    for d in 0..5 {
        let mut e = [0.0; 5];
        e[d] = 1.0;
        if let Some(col) = solve(h, e) {
            for (r, v) in col.iter().enumerate() {
                cov[r][d] = v * s2;
            }
        }
    }
    let var: [f64; 5] = std::array::from_fn(|d| cov[d][d].max(0.0));
    let m = model_of(&q);
    let sd = var.map(f64::sqrt);
    let near = |d: usize| {
        let (lo, hi) = BOUNDS[d];
        let tol = 0.005 * (hi - lo);
        (q[d] - lo < tol, hi - q[d] < tol)
    };
    let at_bound = std::array::from_fn(|d| match d {
        0 | 2 => near(d).0 || near(d).1,
        _ => near(d).1,
    });
    let absent = [near(1).0, near(3).0, near(4).0];
    Fitted {
        model: m,
        sigma: AxisModel {
            b: m.b * sd[0],
            a: sd[1],
            c: sd[2],
            tau: m.tau * sd[3],
            delay: sd[4],
        },
        at_bound,
        absent,
        covariance: cov,
        rows: runs.rows(),
        inflation: infl,
        iterations,
    }
}
