//! Flying rate contenders on a set, pricing them, and the search: the same optimizer
//! (CMA-ES, [`anfis::optim::Cmaes`]) and the same risk-aware set cost ([`set_cost`]:
//! mean + CVaR of the worst tenth) as the thesis airframe's tuning, so the PID and the
//! ANFIS are tuned the same way on the same flights.
//!
//! A flight's cost: ITAE of the rate error ∫ t·|ω_sp − ω_f| dt (t from the flight's
//! start) + w_effort·∫ (u − u_trim)² dt + w_sat·(seconds at |u| = 1) + the lost penalty,
//! with [`CostSpec`]'s weights. Lost: diverged, or |ω_sp − ω_f| beyond
//! [`LOST_ERROR`] at any tick.

use anfis_flight::ratemodel::closedloop::{fly, Drive};
use anfis_flight::ratemodel::series::GyroPath;
use serde::Serialize;

use super::flights::{trimmed, Gust, RateFlight};
use super::laws::Contender;
use crate::tune::config::CostSpec;
use crate::tune::cost::set_cost;

/// A rate error that loses the flight [rad/s] (≈ 570°/s).
pub const LOST_ERROR: f64 = 10.0;

/// One flight's figures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Flight {
    /// ITAE of the rate error [rad].
    pub itae: f64,
    /// ∫ (u − u_trim)² dt [s].
    pub effort: f64,
    /// Seconds at the torque limit.
    pub saturated_s: f64,
    /// Lost (diverged).
    pub lost: bool,
    /// The flight's cost.
    pub cost: f64,
}

/// Flies `c` on `f` with disturbance `gust` through gyro path `g`.
pub fn fly_one(
    c: &Contender,
    f: &RateFlight,
    gust: &Gust,
    g: &GyroPath,
    cost: &CostSpec,
) -> Flight {
    let h = 1.0 / g.rate_hz;
    let n = (f.duration / h).floor() as usize + 1;
    let rows: Vec<f64> = (0..n).map(|k| k as f64 * h).collect();
    let dist = gust.series(h, n + 2, f.seed);
    let start = trimmed(&f.model, f.sp[0]);
    let mut law = c.law();
    let drive = Drive {
        sp_t: &f.sp_t,
        sp: &f.sp,
        t: &rows,
        dist: Some(&dist),
    };
    let out = fly(&f.model, g, law.as_mut(), start, drive);
    let (mut itae, mut effort, mut sat, mut lost) = (0.0, 0.0, 0usize, false);
    for (k, (&w, &u)) in out.w.iter().zip(&out.u).enumerate() {
        let t = rows[k];
        let e = anfis_flight::ratemodel::series::interp(&f.sp_t, &f.sp, t) - w;
        if !e.is_finite() || e.abs() > LOST_ERROR {
            // The rest of the flight counted at the losing error: a lower bound on what
            // it would have cost, so a lost flight never looks cheap.
            let end = f.duration;
            itae += LOST_ERROR * 0.5 * (end * end - t * t).max(0.0);
            lost = true;
            break;
        }
        itae += t * e.abs() * h;
        effort += (u - start.u).powi(2) * h;
        sat += usize::from(u.abs() >= 1.0);
    }
    let saturated_s = sat as f64 * h;
    let mut j = itae + cost.effort_weight * effort + cost.saturation_weight * saturated_s;
    if lost {
        j += cost.lost_penalty;
    }
    Flight {
        itae,
        effort,
        saturated_s,
        lost,
        cost: if j.is_finite() {
            j
        } else {
            10.0 * cost.lost_penalty
        },
    }
}

/// `c` flown on `f` without disturbance: (time [s], setpoint, filtered rate, torque) per
/// tick — a step response to show.
pub fn trace(c: &Contender, f: &RateFlight, g: &GyroPath) -> Vec<[f64; 4]> {
    let h = 1.0 / g.rate_hz;
    let n = (f.duration / h).floor() as usize + 1;
    let rows: Vec<f64> = (0..n).map(|k| k as f64 * h).collect();
    let mut law = c.law();
    let drive = Drive {
        sp_t: &f.sp_t,
        sp: &f.sp,
        t: &rows,
        dist: None,
    };
    let out = fly(&f.model, g, law.as_mut(), trimmed(&f.model, f.sp[0]), drive);
    rows.iter()
        .zip(out.w.iter().zip(&out.u))
        .map(|(&t, (&w, &u))| {
            [
                t,
                anfis_flight::ratemodel::series::interp(&f.sp_t, &f.sp, t),
                w,
                u,
            ]
        })
        .collect()
}

/// Every contender of `cs` on every flight of `set`, `out[c][f]`, on `threads` threads in
/// a fixed order (the same whatever the thread count).
pub fn fly_all(
    cs: &[Contender],
    set: &[RateFlight],
    gust: &Gust,
    g: &GyroPath,
    cost: &CostSpec,
    threads: usize,
) -> Vec<Vec<Flight>> {
    let n = set.len();
    let flat = anfis::par::map_chunks_on(threads, cs.len() * n, 1, |_, r| {
        let k = r.start;
        fly_one(&cs[k / n], &set[k % n], gust, g, cost)
    });
    flat.chunks(n.max(1)).map(<[Flight]>::to_vec).collect()
}

/// A search's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Searched {
    /// The best point.
    pub best: Vec<f64>,
    /// Its set cost.
    pub best_cost: f64,
    /// The start's set cost.
    pub start_cost: f64,
    /// Best cost after each generation.
    pub curve: Vec<f64>,
}

/// The optimizer's settings for a rate search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateSearch {
    /// Generations.
    pub generations: usize,
    /// Population (`None`: CMA-ES's default).
    pub population: Option<usize>,
    /// Initial step (in the coordinates).
    pub sigma: f64,
    /// Seed.
    pub seed: u64,
    /// Threads.
    pub threads: usize,
}

/// Minimizes the set cost of the contender `make(x)` on `set` from `x0`.
pub fn search(
    make: &(dyn Fn(&[f64]) -> anfis::Result<Contender> + Sync),
    x0: Vec<f64>,
    set: &[RateFlight],
    gust: &Gust,
    g: &GyroPath,
    cost: &CostSpec,
    s: &RateSearch,
) -> anfis::Result<Searched> {
    let price = |xs: &[Vec<f64>]| -> anfis::Result<Vec<f64>> {
        let cs = xs
            .iter()
            .map(|x| make(x))
            .collect::<anfis::Result<Vec<_>>>()?;
        Ok(fly_all(&cs, set, gust, g, cost, s.threads)
            .iter()
            .map(|fs| set_cost(cost, &fs.iter().map(|f| f.cost).collect::<Vec<_>>()))
            .collect())
    };
    let start_cost = price(std::slice::from_ref(&x0))?[0];
    let mut es = anfis::optim::Cmaes::new(x0.clone(), s.sigma, s.population, s.seed)?;
    let (mut best, mut best_cost) = (x0, start_cost);
    let mut curve = Vec::with_capacity(s.generations);
    for _ in 0..s.generations {
        let points = es.ask().to_vec();
        let costs = price(&points)?;
        es.tell(&costs)?;
        if let Some((f, x)) = es.best() {
            if f < best_cost {
                (best_cost, best) = (f, x.to_vec());
            }
        }
        curve.push(best_cost);
    }
    Ok(Searched {
        best,
        best_cost,
        start_cost,
        curve,
    })
}

/// A contender's figures on a judging set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Judged {
    /// Mean ITAE over the flights (a lost flight's rest counted at the losing error).
    pub mean_itae: f64,
    /// The worst flight's ITAE.
    pub worst_itae: f64,
    /// Which flight that was.
    pub worst_flight: String,
    /// Mean effort.
    pub mean_effort: f64,
    /// Share of flown time at the torque limit.
    pub saturated: f64,
    /// Flights lost.
    pub diverged: usize,
    /// Flights.
    pub flights: usize,
}

/// The figures of `flights` (one contender on `set`).
pub fn judge(flights: &[Flight], set: &[RateFlight]) -> Judged {
    let n = flights.len().max(1) as f64;
    let (k, worst) = flights
        .iter()
        .enumerate()
        .map(|(k, f)| (k, f.itae))
        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    let time: f64 = set.iter().map(|f| f.duration).sum();
    Judged {
        mean_itae: flights.iter().map(|f| f.itae).sum::<f64>() / n,
        worst_itae: worst.max(0.0),
        worst_flight: set.get(k).map_or_else(String::new, |f| f.label.clone()),
        mean_effort: flights.iter().map(|f| f.effort).sum::<f64>() / n,
        saturated: flights.iter().map(|f| f.saturated_s).sum::<f64>() / time.max(1e-9),
        diverged: flights.iter().filter(|f| f.lost).count(),
        flights: flights.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use anfis_flight::ratemodel::closedloop::AxisModel;
    use anfis_flight::ratemodel::series::AxisGains;

    fn set() -> Vec<RateFlight> {
        (0..5)
            .map(|k| RateFlight {
                label: format!("step {k}"),
                sp_t: vec![0.0, 0.5, 0.500001, 2.0],
                sp: vec![0.0, 0.0, 0.2 * (k as f64 - 2.0), 0.2 * (k as f64 - 2.0)],
                duration: 2.0,
                model: AxisModel {
                    b: 300.0 + 20.0 * k as f64,
                    a: 2.0,
                    c: 1.0,
                    tau: 0.03,
                    delay: 0.01,
                },
                seed: 7 + k,
            })
            .collect()
    }

    #[test]
    fn flights_are_the_same_whatever_the_thread_count_and_a_bad_gain_is_lost() {
        let g = GyroPath {
            rate_hz: 800.0,
            gyro_cutoff_hz: 40.0,
            dgyro_cutoff_hz: 30.0,
        };
        let gust = Gust {
            rms: 2.0,
            corner_hz: 1.0,
        };
        let good = AxisGains {
            p: 0.15,
            i: 0.2,
            d: 0.003,
            ff: 0.0,
            int_lim: 0.3,
            out_cutoff_hz: 0.0,
        };
        // Positive feedback: P < 0 must lose the flight, not come out cheap.
        let bad = AxisGains { p: -0.5, ..good };
        let cs = [Contender::Pid(good), Contender::Pid(bad)];
        let cost = CostSpec::default();
        let one = fly_all(&cs, &set(), &gust, &g, &cost, 1);
        let two = fly_all(&cs, &set(), &gust, &g, &cost, 2);
        assert_eq!(one, two);
        assert!(one[0].iter().all(|f| !f.lost && f.itae > 0.0));
        assert!(one[1].iter().all(|f| f.lost && f.cost > cost.lost_penalty));
        let j = judge(&one[1], &set());
        assert_eq!(j.diverged, 5);
        assert!(j.mean_itae > judge(&one[0], &set()).mean_itae);
    }
}
