//! `anfis tune`.

use anfis_flight::control::Filtering;
use anfis_flight::quad::Plant;
use anfis_study::models::{ControllerKind as TuneKind, ControllerModels, SHIPPED};
use anfis_study::tune::{self, TuneConfig};

use crate::args::TuneArgs;
use crate::progress;

pub fn run(a: TuneArgs) -> anyhow::Result<()> {
    if a.budget_s.is_some_and(|b| !(b.is_finite() && b > 0.0)) {
        return Err(anfis::Error::flag("--budget-s", "must be a number of seconds > 0").into());
    }
    let plant = Plant::default();
    let cfg = TuneConfig::load(&a.config, &plant)?;
    let models = match (a.controller, ControllerModels::load(&a.models)) {
        (_, Ok(m)) => Some(m),
        (TuneKind::Pd, Err(_)) => None,
        (TuneKind::Anfis, Err(e)) => return Err(e.into()),
    };
    // The bar's length grows when an extra round runs.
    let generations = match a.controller {
        TuneKind::Anfis => {
            cfg.raw.anfis_scale_search.generations + cfg.raw.anfis_search.generations
        }
        TuneKind::Pd => 2 * cfg.raw.pd_search.generations,
    };
    let pb = progress::bar(generations as u64, a.quiet || a.json, "tune");
    let mut report = |p: &tune::Progress| {
        pb.set_length(p.generations as u64);
        pb.set_position(p.generation as u64);
        pb.set_message(format!("best cost {:.4} σ {:.3}", p.best, p.sigma));
    };
    let (run, files) = match (a.controller, &models) {
        (TuneKind::Anfis, Some(m)) => {
            let t = tune::tune_anfis(&cfg, &plant, m, a.budget_s, &mut report)?;
            let files = tune::write_anfis(&a.out_dir, SHIPPED, m, &t, &cfg)?;
            (t.run, files)
        }
        (TuneKind::Pd, m) => {
            // The PID computes ė as the models' data did, or as the thesis's Simulink PD.
            let filtering = m
                .as_ref()
                .map_or(Filtering::THESIS, |m| Filtering::from(&m.filter));
            let t = tune::tune_pd(&cfg, &plant, &filtering, a.budget_s, &mut report)?;
            let files = tune::write_pd(&a.out_dir, &t, &cfg)?;
            (t.run, files)
        }
        (TuneKind::Anfis, None) => unreachable!("loaded above"),
    };
    pb.finish_and_clear();
    if a.json {
        let s = tune::TuneSummary::new(&run, files);
        crate::out::outln!("{}", serde_json::to_string_pretty(&s)?);
    } else if !a.quiet {
        let lost = run.rounds.last().map_or(0, |r| r.validation_lost);
        crate::out::noteln!(
            "tune: {} rounds, {} generations ({:?}), set cost {:.4} → {:.4} ({} → {} tuning flights), last validation lost {lost} of {}; wrote {}",
            run.rounds.len(),
            run.curve.len(),
            run.stop,
            run.start_cost,
            run.best_cost,
            cfg.set.len(),
            run.set.len(),
            run.rounds.last().map_or(0, |r| r.validation_flights),
            a.out_dir.display()
        );
    }
    Ok(())
}
