//! Running a sweep: draw initial conditions, fly every variant from each, select, and
//! hold the (e, ė, U) datasets ([`Collected`]) that [`super::manifest::write_outputs`]
//! writes with their manifest.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::config::{Dist, Sweep};
use crate::control::PdController;
use crate::metrics::{control_effort, flight_metrics};
use crate::quad::{simulate, Flight, InitialCondition};
use anfis::error::Result;

/// Draws the sweep's initial conditions: grid components take the i-th element of the
/// grid product (cycling, last component fastest), range components are uniform draws
/// from a ChaCha8 generator seeded with the config's seed, in component order per flight.
pub fn initial_conditions(sweep: &Sweep) -> Vec<InitialCondition> {
    let comps = sweep.raw.init.components();
    let sizes: Vec<usize> = comps
        .iter()
        .map(|(_, d)| match d {
            Dist::Grid { grid } => grid.len(),
            _ => 1,
        })
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(sweep.raw.seed);
    (0..sweep.flights)
        .map(|i| {
            let mut rest = i;
            let mut grid_index = vec![0usize; comps.len()];
            for c in (0..comps.len()).rev() {
                grid_index[c] = rest % sizes[c];
                rest /= sizes[c];
            }
            let v: Vec<f64> = comps
                .iter()
                .enumerate()
                .map(|(c, (_, d))| match d {
                    Dist::Fixed(v) => *v,
                    Dist::Range { range: [lo, hi] } => {
                        if lo == hi {
                            *lo
                        } else {
                            rng.gen_range(*lo..=*hi)
                        }
                    }
                    Dist::Grid { grid } => grid[grid_index[c]],
                })
                .collect();
            InitialCondition {
                z: v[0],
                phi: v[1],
                theta: v[2],
                psi: v[3],
                vz: v[4],
                p: v[5],
                q: v[6],
                r: v[7],
                ..InitialCondition::default()
            }
        })
        .collect()
}

/// The fate of one simulated flight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRecord {
    /// Initial-condition index.
    pub flight: usize,
    /// Variant name.
    pub variant: String,
    /// Initial condition.
    pub init: InitialCondition,
    /// Selection cost (ITAE terms + effort), when computed.
    pub cost: f64,
    /// Time at a PWM limit [s].
    pub saturated_s: f64,
    /// Whether its rows are in the datasets.
    pub kept: bool,
    /// Why it was not kept.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// Counts for the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// Flights simulated (initial conditions × variants).
    pub simulated: usize,
    /// Flights whose rows were kept.
    pub kept: usize,
    /// Flights not kept.
    pub rejected: usize,
    /// Rows in altitude.csv.
    pub altitude_rows: usize,
    /// Rows in attitude.csv.
    pub attitude_rows: usize,
}

/// A finished sweep.
pub struct Collected {
    /// altitude.csv contents.
    pub altitude: Vec<u8>,
    /// attitude.csv contents.
    pub attitude: Vec<u8>,
    /// Per-flight records.
    pub runs: Vec<RunRecord>,
    /// Counts.
    pub summary: Summary,
}

fn fly(sweep: &Sweep, ic: &InitialCondition, v: usize) -> Result<Flight> {
    let mut c = PdController::new(
        &sweep.plant,
        &sweep.variants[v].gains,
        &sweep.filtering,
        [0.0; 4],
    );
    simulate(&sweep.plant, &sweep.sim, &ic.state(), &mut c)
}

fn cost(sweep: &Sweep, f: &Flight) -> f64 {
    let Some(sel) = &sweep.raw.selection else {
        return f64::NAN;
    };
    let m = flight_metrics(f, [0.0; 4], sweep.sim.sample_time);
    let itae: f64 = m
        .axes()
        .iter()
        .zip(sel.itae_weights)
        .map(|(a, w)| w * a.itae)
        .sum();
    itae + sel.effort_weight * control_effort(f, &sweep.plant, sweep.sim.sample_time)
}

/// Runs the sweep on up to `threads` threads; `progress` is called after each initial
/// condition. Results do not depend on the thread count.
pub fn collect(sweep: &Sweep, threads: usize, progress: &(dyn Fn() + Sync)) -> Result<Collected> {
    let ics = initial_conditions(sweep);
    let nv = sweep.variants.len();
    let threads = threads.clamp(1, ics.len());
    // Each worker takes a contiguous block so output order is the IC order.
    let chunk = ics.len().div_ceil(threads);
    let results: Vec<Result<Vec<(Flight, f64)>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = ics
            .chunks(chunk)
            .map(|block| {
                scope.spawn(move || {
                    let mut out = Vec::with_capacity(block.len() * nv);
                    for ic in block {
                        for v in 0..nv {
                            let f = fly(sweep, ic, v)?;
                            let c = cost(sweep, &f);
                            out.push((f, c));
                        }
                        progress();
                    }
                    Ok(out)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("sweep worker panicked"))
            .collect()
    });
    let mut flights = Vec::with_capacity(ics.len() * nv);
    for r in results {
        flights.extend(r?);
    }

    let mut runs = Vec::with_capacity(flights.len());
    let mut kept = vec![false; flights.len()];
    for (i, ic) in ics.iter().enumerate() {
        let mut best: Option<(usize, f64)> = None;
        for v in 0..nv {
            let k = i * nv + v;
            let (f, c) = &flights[k];
            let reason = if let Some(l) = &f.lost {
                Some(l.to_string())
            } else if let Some(limit) = sweep.raw.selection.as_ref().and_then(|s| s.max_saturated_s)
            {
                (f.saturated_s > limit)
                    .then(|| format!("at a PWM limit for {:.2} s > {limit} s", f.saturated_s))
            } else {
                None
            };
            if reason.is_none() {
                if sweep.raw.selection.is_some() {
                    if best.is_none_or(|(_, bc)| *c < bc) {
                        best = Some((k, *c));
                    }
                } else {
                    kept[k] = true;
                }
            }
            runs.push(RunRecord {
                flight: i,
                variant: sweep.variants[v].name.clone(),
                init: *ic,
                cost: *c,
                saturated_s: f.saturated_s,
                kept: false,
                reason,
            });
        }
        if let Some((k, _)) = best {
            kept[k] = true;
        }
    }
    for (k, r) in runs.iter_mut().enumerate() {
        r.kept = kept[k];
        if !r.kept && r.reason.is_none() {
            r.reason = Some("a variant with lower cost was kept".into());
        }
    }

    let mut altitude = b"e,de,u\n".to_vec();
    let mut attitude = b"e,de,u\n".to_vec();
    let (mut na, mut nt) = (0, 0);
    let every = sweep.raw.record_every;
    for (k, (f, _)) in flights.iter().enumerate() {
        if !kept[k] {
            continue;
        }
        for r in f.rows.iter().step_by(every) {
            write_row(&mut altitude, r.e[0], r.de[0], r.u[0]);
            na += 1;
        }
        for axis in 1..4 {
            for r in f.rows.iter().step_by(every) {
                write_row(&mut attitude, r.e[axis], r.de[axis], r.u[axis]);
                nt += 1;
            }
        }
    }
    let n_kept = kept.iter().filter(|k| **k).count();
    Ok(Collected {
        altitude,
        attitude,
        summary: Summary {
            simulated: flights.len(),
            kept: n_kept,
            rejected: flights.len() - n_kept,
            altitude_rows: na,
            attitude_rows: nt,
        },
        runs,
    })
}

fn write_row(out: &mut Vec<u8>, e: f64, de: f64, u: f64) {
    anfis::io::csvfmt::write_row(out, [e, de, u]).expect("writing to a Vec cannot fail");
}
