//! `anfis tune`: flags → a [`TuneJob`] → its run, with a progress bar.

use anfis_study::tune::{self, TuneJob};

use anfis_study::rate::job::RateTuneJob;

use crate::args::TuneArgs;
use crate::{parse, progress};

pub fn run(a: TuneArgs) -> anyhow::Result<()> {
    if let (Some(plant), Some(_)) = (&a.plant, &a.loop_) {
        return rate(&a, plant);
    }
    if a.budget_s.is_some_and(|b| !(b.is_finite() && b > 0.0)) {
        return Err(anfis::Error::flag("--budget-s", "must be a number of seconds > 0").into());
    }
    let job = TuneJob {
        controller: a.controller,
        config: &a.config,
        models: &a.models,
        out_dir: &a.out_dir,
        plant: parse::plant(a.plant.as_deref())?,
        budget_s: a.budget_s,
    };
    let loaded = job.load()?;
    // The bar's length grows when an extra round runs.
    let generations = job.planned_generations(&loaded.cfg);
    let pb = progress::bar(generations as u64, a.quiet || a.json, "tune");
    let mut report = |p: &tune::Progress| {
        pb.set_length(p.generations as u64);
        pb.set_position(p.generation as u64);
        pb.set_message(format!("best cost {:.4} σ {:.3}", p.best, p.sigma));
    };
    let outcome = job.run(&loaded, None, &mut report)?;
    pb.finish_and_clear();
    let run = &outcome.run;
    if a.json {
        crate::out::outln!("{}", serde_json::to_string_pretty(&outcome.summary())?);
    } else if !a.quiet {
        let lost = run.rounds.last().map_or(0, |r| r.validation_lost);
        crate::out::noteln!(
            "tune: {} rounds, {} generations ({:?}), set cost {:.4} → {:.4} ({} → {} tuning flights), last validation lost {lost} of {}; wrote {}",
            run.rounds.len(),
            run.curve.len(),
            run.stop,
            run.start_cost,
            run.best_cost,
            outcome.start_flights,
            run.set.len(),
            run.rounds.last().map_or(0, |r| r.validation_flights),
            a.out_dir.display()
        );
    }
    Ok(())
}

/// `tune --plant --loop rate`.
fn rate(a: &TuneArgs, plant: &std::path::Path) -> anyhow::Result<()> {
    let (log, axes) = (a.log.clone(), a.axis.as_deref());
    let job = RateTuneJob::new(plant, log, axes, a.controller, a.generations, a.seed)
        .map_err(|e| e.as_flag(crate::parse::flag_of))?;
    let r = job.run_into(&a.out_dir)?;
    let quiet = a.quiet && !a.json;
    crate::out::report(a.json, &r, || {
        if quiet {
            String::new()
        } else {
            anfis_study::vehicle::tune_text(&r)
        }
    })
}
