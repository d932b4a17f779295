//! The PID's search space: the natural logarithms of Kp, Kd of each loop and Ki of the z
//! loop, from the configuration's start gains.

use anfis_flight::control::{Filtering, Integral, PdController, PdGains, PdSet};
use anfis_flight::quad::{Controller, Plant};

use super::config::CheckedTune;
use super::rounds::{run_rounds, Stage, TuneRun};
use super::search::{Arena, Candidate, Progress, Space};
use super::task::Executor;
use crate::sets::SetFlight;

/// A PID ready to fly a set: its gains, the nominal airframe its feed-forward believes,
/// its derivative filter.
pub(super) struct PdCandidate<'a> {
    pub(super) gains: PdSet,
    pub(super) plant: &'a Plant,
    pub(super) filtering: &'a Filtering,
}

impl Candidate for PdCandidate<'_> {
    fn controller(&self, f: &SetFlight) -> Box<dyn Controller + '_> {
        Box::new(PdController::new(
            self.plant,
            &self.gains,
            self.filtering,
            f.setpoint,
        ))
    }
}

/// A tuned PID.
#[derive(Debug, Clone)]
pub struct TunedPd {
    /// The gains (a `--gains` file).
    pub gains: PdSet,
    /// The run.
    pub run: TuneRun,
}

/// The PID's coordinates: ln of Kp, Kd per loop, then ln Ki of z when integral action is
/// allowed.
fn pd_point(g: &PdSet, with_ki: bool, ki: f64) -> Vec<f64> {
    let mut x: Vec<f64> = g
        .loops()
        .iter()
        .flat_map(|l| [l.kp.ln(), l.kd.ln()])
        .collect();
    if with_ki {
        x.push(ki.ln());
    }
    x
}

fn pd_gains(x: &[f64], start: &PdSet, integral: impl Fn(f64) -> Option<Integral>) -> PdSet {
    let l = start.loops();
    let g = |k: usize, integral: Option<Integral>| PdGains {
        kp: x[2 * k].exp(),
        kd: x[2 * k + 1].exp(),
        n: l[k].n,
        integral,
    };
    PdSet {
        z: g(0, x.get(8).and_then(|ki| integral(ki.exp()))),
        phi: g(1, None),
        theta: g(2, None),
        psi: g(3, None),
    }
}

/// Starting Ki of z [N/(m·s)]: Ki = Kp (integral time 1 s), so a 15 % weight error is
/// worked off within the 10-s tuning flights. Starting at a tenth of that, both tuners
/// kept an integral too slow to matter, and the flights on heavy airframes set the cost.
pub(super) fn start_ki(kp: f64) -> f64 {
    kp.max(1e-3)
}

/// The PID's search space: a point's gains from the configuration's start.
pub struct PdSpace<'a> {
    start: PdSet,
    cfg: &'a CheckedTune,
    plant: &'a Plant,
    filtering: &'a Filtering,
}

impl<'a> PdSpace<'a> {
    /// The space of `cfg`'s PID on `plant` with `filtering`; its start gains must be > 0.
    pub fn new(
        cfg: &'a CheckedTune,
        plant: &'a Plant,
        filtering: &'a Filtering,
    ) -> anfis::Result<PdSpace<'a>> {
        let start = cfg.pd_start;
        if start.loops().iter().any(|l| l.kp <= 0.0 || l.kd <= 0.0) {
            return Err(anfis::Error::at(
                "pd_start",
                "tuning works on ln Kp and ln Kd: every start gain must be > 0",
            ));
        }
        Ok(PdSpace {
            start,
            cfg,
            plant,
            filtering,
        })
    }

    fn with_ki(&self) -> bool {
        self.cfg.raw.z_integral_limit > 0.0
    }

    /// The start point.
    fn x0(&self) -> Vec<f64> {
        pd_point(&self.start, self.with_ki(), start_ki(self.start.z.kp))
    }

    /// The gains of point `x`.
    fn gains(&self, x: &[f64]) -> PdSet {
        pd_gains(x, &self.start, |ki| self.cfg.z_integral(self.plant, ki))
    }
}

impl Space for PdSpace<'_> {
    fn candidate(&self, x: &[f64]) -> Box<dyn Candidate + '_> {
        Box::new(PdCandidate {
            gains: self.gains(x),
            plant: self.plant,
            filtering: self.filtering,
        })
    }
}

/// Tunes the PID on `plant` (the nominal airframe; each flight perturbs it): two rounds
/// of `pd_search` and the extra ones ([`super::rounds`]), as many as the ANFIS tuner's;
/// the flights flown by `executor` (this process's threads when `None`).
pub fn tune_pd(
    cfg: &CheckedTune,
    plant: &Plant,
    filtering: &Filtering,
    budget_s: Option<f64>,
    executor: Option<&dyn Executor>,
    progress: &mut dyn FnMut(&Progress),
) -> anfis::Result<TunedPd> {
    let space = PdSpace::new(cfg, plant, filtering)?;
    let x0 = space.x0();
    let sim = cfg.sim(filtering.sample_time);
    let arena = Arena {
        plant,
        sim: &sim,
        cost: &cfg.raw.cost,
        space: &space,
        executor,
    };
    let stage = Stage {
        name: "pd",
        search: &cfg.raw.pd_search,
        dims: x0.len(),
    };
    let run = run_rounds(cfg, &arena, &[stage, stage], x0, budget_s, progress)?;
    Ok(TunedPd {
        gains: space.gains(&run.best),
        run,
    })
}
