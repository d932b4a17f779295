//! A recorded tuning run checked against what it shipped: the shipped controller flown
//! on the run's last tuning set — rebuilt from the recorded configuration and the
//! flights each round let join ([`CheckedTune::set_after`]) — must cost what the run
//! recorded as its best. With the first generations re-run from the same configuration
//! (same seeds, same start), this is how a test shows that committed models are what a
//! committed configuration produces without repeating a long tuning run.

use anfis_flight::control::{Filtering, PdSet};
use anfis_flight::quad::{Controller, Plant};

use super::config::CheckedTune;
use super::cost::set_cost;
use super::files::RunFile;
use super::pd::PdCandidate;
use super::search::{Arena, Candidate, Space};
use crate::models::ControllerModels;
use crate::sets::SetFlight;

struct Shipped<'a>(&'a ControllerModels);

impl Candidate for Shipped<'_> {
    fn controller(&self, f: &SetFlight) -> Box<dyn Controller + '_> {
        Box::new(self.0.controller(f.setpoint))
    }
}

/// A space of one point: the shipped controller, whatever the coordinates.
struct Fixed<P>(P);

struct Borrowed<'a, P>(&'a P);

impl<P: Candidate> Candidate for Borrowed<'_, P> {
    fn controller(&self, f: &SetFlight) -> Box<dyn Controller + '_> {
        self.0.controller(f)
    }
}

impl<P: Candidate> Space for Fixed<P> {
    fn candidate(&self, _x: &[f64]) -> Box<dyn Candidate + '_> {
        Box::new(Borrowed(&self.0))
    }
}

fn replay<P: Candidate>(run: &RunFile, plant: &Plant, dt: f64, c: P) -> anfis::Result<f64> {
    let cfg: CheckedTune = run.config.clone().check(plant)?;
    let set = cfg.set_after(&run.rounds)?;
    let sim = cfg.sim(dt);
    let space = Fixed(c);
    let arena = Arena {
        plant,
        sim: &sim,
        cost: &cfg.raw.cost,
        space: &space,
        executor: None,
    };
    let costs: Vec<f64> = arena.fly_all(&[Vec::new()], &set)?[0]
        .iter()
        .map(|f| f.cost)
        .collect();
    Ok(set_cost(&cfg.raw.cost, &costs))
}

/// The set cost of the tuned ANFIS `models` on the last tuning set of `run`.
pub fn replay_anfis(run: &RunFile, plant: &Plant, models: &ControllerModels) -> anfis::Result<f64> {
    replay(run, plant, models.filter.sample_time, Shipped(models))
}

/// The set cost of the tuned PID `gains` (derivative filter `filtering`) on the last
/// tuning set of `run`.
pub fn replay_pd(
    run: &RunFile,
    plant: &Plant,
    gains: &PdSet,
    filtering: &Filtering,
) -> anfis::Result<f64> {
    let c = PdCandidate {
        gains: *gains,
        plant,
        filtering,
    };
    replay(run, plant, filtering.sample_time, c)
}
