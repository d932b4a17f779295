//! The flights a rate loop is tuned and judged on, made from an identified vehicle: the
//! logged rate-setpoint sequences (the fitted part's for tuning, the held-out part's for
//! judging) and rate steps, each flown on a plant drawn within the identified parameters'
//! uncertainty, with the identified disturbance.
//!
//! * A draw: from the fit's joint covariance (the parameters trade against each other:
//!   independent draws would make plants the data rule out), z clipped to ±2, then to
//!   the fit's bounds (b at least 30 % of b̂) — the vehicle as the data allow it to be.
//! * The disturbance: a first-order Gauss–Markov angular acceleration at the identified
//!   corner f_c, δₖ₊₁ = φ·δₖ + √(1 − φ²)·σ_δ·nₖ with φ = exp(−2π·f_c·h), its rms σ_δ
//!   calibrated so that it leaves, in a closed-loop flight of the nominal plant under the
//!   vehicle's own PID, the rate residual the replay left on the fitted part — the
//!   equation error's own rms is dominated by differentiating a 50-Hz log and would
//!   overstate it.
//! * Each flight starts trimmed: rate at the setpoint, the integrator holding the torque
//!   that balances the offset c.

use anfis_flight::ratemodel::closedloop::{fly, AxisModel, Drive, Px4Pid, Start};
use anfis_flight::ratemodel::fit::BOUNDS;
use anfis_flight::ratemodel::identify::AxisPlant;
use anfis_flight::ratemodel::series::{AxisSeries, GyroPath, Run};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Length of a setpoint-sequence flight [s].
pub const WINDOW_S: f64 = 5.0;
/// A step flight: hold 0.5 s, step, hold 1.5 s, back, hold 1.5 s [s].
pub const STEP_S: [f64; 3] = [0.5, 2.0, 3.5];
/// Draws per held-out window (the first is the nominal plant).
pub const JUDGE_DRAWS: usize = 4;

/// One flight.
#[derive(Debug, Clone, PartialEq)]
pub struct RateFlight {
    /// What it is (`log 12.0–17.0 s`, `step +0.42 rad/s`), for tables.
    pub label: String,
    /// Setpoint times [s from the flight's start] and values [rad/s].
    pub sp_t: Vec<f64>,
    /// Setpoint values.
    pub sp: Vec<f64>,
    /// Duration [s].
    pub duration: f64,
    /// The plant flown.
    pub model: AxisModel,
    /// Disturbance seed.
    pub seed: u64,
}

/// The disturbance model flown.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Gust {
    /// rms [rad/s²] (calibrated, see the module's notes).
    pub rms: f64,
    /// Corner [Hz].
    pub corner_hz: f64,
}

impl Gust {
    /// The disturbance per tick of `h` over `ticks`, seeded.
    pub fn series(&self, h: f64, ticks: usize, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let phi = (-2.0 * std::f64::consts::PI * self.corner_hz * h).exp();
        let k = (1.0 - phi * phi).sqrt() * self.rms;
        let mut d = self.rms * normal(&mut rng);
        (0..ticks)
            .map(|_| {
                d = phi * d + k * normal(&mut rng);
                d
            })
            .collect()
    }
}

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    // Box–Muller: two uniforms in (0, 1].
    let u1: f64 = 1.0 - rng.gen::<f64>();
    let u2: f64 = rng.gen::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// A plant drawn within `p`'s uncertainty (see the module's notes): q̂ + L·z in the fit's
/// coordinates (ln b, a, c, ln τ, d), L the covariance's Cholesky factor, z standard
/// normal clipped to ±2, then clamped to the fit's bounds.
pub fn draw(p: &AxisPlant, rng: &mut ChaCha8Rng) -> AxisModel {
    let m = &p.model;
    let q = [m.b.ln(), m.a, m.c, m.tau.ln(), m.delay];
    let l = cholesky(&p.covariance);
    let z: Vec<f64> = (0..5).map(|_| normal(rng).clamp(-2.0, 2.0)).collect();
    let x: Vec<f64> = (0..5)
        .map(|r| {
            let v = q[r] + (0..=r).map(|c| l[r][c] * z[c]).sum::<f64>();
            v.clamp(BOUNDS[r].0, BOUNDS[r].1)
        })
        .collect();
    AxisModel {
        b: x[0].exp().max(0.3 * m.b),
        a: x[1],
        c: x[2],
        tau: x[3].exp(),
        delay: x[4],
    }
}

/// The lower Cholesky factor of a 5 × 5 covariance (a non-positive pivot — a direction
/// the fit did not determine — contributes nothing).
fn cholesky(c: &[Vec<f64>]) -> [[f64; 5]; 5] {
    let mut l = [[0.0; 5]; 5];
    for i in 0..5 {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            let v = c.get(i).and_then(|r| r.get(j)).copied().unwrap_or(0.0) - s;
            if i == j {
                l[i][j] = if v > 0.0 && v.is_finite() {
                    v.sqrt()
                } else {
                    0.0
                };
            } else if l[j][j] > 0.0 {
                l[i][j] = v / l[j][j];
            }
        }
    }
    l
}

/// The start of a flight of `m` at setpoint `sp0`, trimmed.
pub fn trimmed(m: &AxisModel, sp0: f64) -> Start {
    let u = ((m.a * sp0 - m.c) / m.b).clamp(-1.0, 1.0);
    Start {
        w: sp0,
        dw: 0.0,
        i: u,
        u,
    }
}

/// Setpoint windows of [`WINDOW_S`] over `runs` of `s`, times from each window's start.
fn windows(s: &AxisSeries, runs: &[Run]) -> Vec<(String, Vec<f64>, Vec<f64>)> {
    let mut out = Vec::new();
    for &(a, b) in runs {
        if b <= a {
            continue;
        }
        let (t0, t1) = (s.t[a], s.t[b - 1]);
        let mut w0 = t0;
        while w0 + WINDOW_S <= t1 {
            let lo = s.sp_t.partition_point(|&t| t < w0);
            let hi = s.sp_t.partition_point(|&t| t <= w0 + WINDOW_S);
            if hi > lo + 1 {
                let t: Vec<f64> = s.sp_t[lo..hi].iter().map(|t| t - w0).collect();
                out.push((
                    format!("log {w0:.1}–{:.1} s", w0 + WINDOW_S),
                    t,
                    s.sp[lo..hi].to_vec(),
                ));
            }
            w0 += WINDOW_S;
        }
    }
    out
}

/// The step amplitude: the 90th percentile of |setpoint| on `runs`, at least 0.2 rad/s.
pub fn step_amplitude(s: &AxisSeries, runs: &[Run]) -> f64 {
    let mut v: Vec<f64> = runs
        .iter()
        .flat_map(|&(a, b)| a..b)
        .map(|k| anfis_flight::ratemodel::series::hold(&s.sp_t, &s.sp, s.t[k]).abs())
        .collect();
    v.sort_by(f64::total_cmp);
    v.get(v.len() * 9 / 10).copied().unwrap_or(0.0).max(0.2)
}

/// A step flight of `amp` rad/s on `model`, with no disturbance seed of its own (0).
pub fn step_flight(amp: f64, model: AxisModel) -> RateFlight {
    let (label, sp_t, sp) = step(amp);
    RateFlight {
        label,
        duration: STEP_S[2],
        sp_t,
        sp,
        model,
        seed: 0,
    }
}

fn step(amp: f64) -> (String, Vec<f64>, Vec<f64>) {
    let e = 1e-6;
    (
        format!("step {amp:+.2} rad/s"),
        vec![
            0.0,
            STEP_S[0],
            STEP_S[0] + e,
            STEP_S[1],
            STEP_S[1] + e,
            STEP_S[2],
        ],
        vec![0.0, 0.0, amp, amp, 0.0, 0.0],
    )
}

/// The tuning set: every fitted-part window and steps of ±A and ±2A, each on its own
/// draw; seeded by `seed`.
pub fn tuning_set(p: &AxisPlant, s: &AxisSeries, fitted: &[Run], seed: u64) -> Vec<RateFlight> {
    let amp = step_amplitude(s, fitted);
    let mut shapes = windows(s, fitted);
    for k in [1.0, -1.0, 2.0, -2.0] {
        shapes.push(step(k * amp));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    shapes
        .into_iter()
        .map(|(label, sp_t, sp)| RateFlight {
            duration: *sp_t.last().unwrap_or(&0.0),
            label,
            sp_t,
            sp,
            model: draw(p, &mut rng),
            seed: rng.gen(),
        })
        .collect()
}

/// The judging set: every held-out window on the nominal plant and on
/// [`JUDGE_DRAWS`] − 1 draws, and steps of ±A on the nominal plant; seeded by `seed`
/// (another stream than the tuning set's).
pub fn judging_set(
    p: &AxisPlant,
    s: &AxisSeries,
    fitted: &[Run],
    held: &[Run],
    seed: u64,
) -> Vec<RateFlight> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15);
    let mut out = Vec::new();
    for (label, sp_t, sp) in windows(s, held) {
        for d in 0..JUDGE_DRAWS {
            let model = if d == 0 { p.model } else { draw(p, &mut rng) };
            out.push(RateFlight {
                label: format!(
                    "{label}, {}",
                    if d == 0 {
                        "nominal".to_string()
                    } else {
                        format!("draw {d}")
                    }
                ),
                duration: *sp_t.last().unwrap_or(&0.0),
                sp_t: sp_t.clone(),
                sp: sp.clone(),
                model,
                seed: rng.gen(),
            });
        }
    }
    let amp = step_amplitude(s, fitted);
    for k in [1.0, -1.0] {
        let (label, sp_t, sp) = step(k * amp);
        out.push(RateFlight {
            label: format!("{label}, nominal"),
            duration: STEP_S[2],
            sp_t,
            sp,
            model: p.model,
            seed: rng.gen(),
        });
    }
    out
}

/// The disturbance calibrated on the fitted part (see the module's notes): the
/// identified corner, the rms that makes the nominal plant under the vehicle's PID leave
/// the replay's rate residual (a linear loop: the residual scales with the rms; measured
/// over the tuning windows with a unit disturbance).
pub fn calibrate(p: &AxisPlant, g: &GyroPath, set: &[RateFlight]) -> Gust {
    let unit = Gust {
        rms: 1.0,
        corner_hz: p.disturbance.corner_hz,
    };
    let h = 1.0 / g.rate_hz;
    let (mut ss, mut n) = (0.0, 0usize);
    for f in set.iter().filter(|f| f.label.starts_with("log")) {
        let ticks = (f.duration / h).ceil() as usize + 2;
        let rows: Vec<f64> = (0..ticks).map(|k| k as f64 * h).collect();
        let with = unit.series(h, ticks, f.seed);
        let run = |d: Option<&[f64]>| {
            let mut pid = Px4Pid::new(p.vehicle);
            let drive = Drive {
                sp_t: &f.sp_t,
                sp: &f.sp,
                t: &rows,
                dist: d,
            };
            fly(&p.model, g, &mut pid, trimmed(&p.model, f.sp[0]), drive).w
        };
        let (a, b) = (run(Some(&with)), run(None));
        for (x, y) in a.iter().zip(&b) {
            if (x - y).is_finite() {
                ss += (x - y).powi(2);
                n += 1;
            }
        }
    }
    let per_unit = (ss / n.max(1) as f64).sqrt();
    Gust {
        rms: if per_unit > 0.0 {
            p.disturbance.rate_residual_rms / per_unit
        } else {
            0.0
        },
        corner_hz: p.disturbance.corner_hz,
    }
}
