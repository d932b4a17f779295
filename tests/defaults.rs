//! The committed defaults are what the committed configs produce, link by link:
//!
//! * `datasets/` is what `datasets/sweep.json` flies, byte for byte, and the imitation
//!   models are what `datasets/pipeline.json`'s training makes of it — every parameter
//!   within 1e-9 relative (byte for byte on a machine whose SIMD kernels round as the one
//!   that made them);
//! * the shipped models and the tuned PID are what `datasets/tune.json` makes of the
//!   imitation models: their `tune-*.json` ran exactly that configuration, its first
//!   generation re-run here lands where the record starts, and the committed controllers
//!   flown on the record's last tuning set cost exactly the recorded best (the full run
//!   takes ≈ 8 minutes; README, "Reproducing the shipped models");
//! * `generated/` is what the shipped models generate, byte for byte.
//!
//! `UPDATE_GOLDEN=1 cargo test --release -p anfis-cli --test tests defaults` rewrites
//! `datasets/` and `generated/` (not the shipped models: they come from the full run).

use std::path::Path;

use anfis_flight::control::Filtering;
use anfis_flight::quad::Plant;
use anfis_study::models::{ControllerKind, ControllerModels, IMITATION};
use anfis_study::pipeline::{collect_stage, generate_all, train_stage, PipelineConfig};
use anfis_study::tune::files::RunFile;
use anfis_study::tune::{replay_anfis, replay_pd, TuneConfig, TuneJob};

use crate::support::*;

fn files(dir: &Path) -> Vec<String> {
    files_under(dir)
        .iter()
        .map(|p| p.strip_prefix(dir).unwrap().to_string_lossy().into_owned())
        .collect()
}

fn numbers(v: &serde_json::Value, out: &mut Vec<f64>) {
    match v {
        serde_json::Value::Number(n) => out.push(n.as_f64().unwrap()),
        serde_json::Value::Array(a) => a.iter().for_each(|x| numbers(x, out)),
        serde_json::Value::Object(o) => o.values().for_each(|x| numbers(x, out)),
        _ => {}
    }
}

/// `fresh` against `committed/<same name>` for every file of `fresh`; `close` allows
/// last-digit differences in JSON numbers.
fn compare(fresh: &Path, committed: &Path, names: &[String], close: bool) {
    assert!(!names.is_empty(), "{}: nothing produced", fresh.display());
    for f in names {
        let new = std::fs::read_to_string(fresh.join(f)).unwrap();
        let old = std::fs::read_to_string(committed.join(f)).unwrap_or_default();
        if new == old {
            continue;
        }
        if close {
            // Tolerate last-digit differences from another machine's SIMD kernels.
            let (mut a, mut b) = (Vec::new(), Vec::new());
            numbers(&serde_json::from_str(&new).unwrap(), &mut a);
            numbers(&serde_json::from_str(&old).unwrap(), &mut b);
            assert_eq!(a.len(), b.len(), "{f}: structure differs");
            for (x, y) in a.iter().zip(&b) {
                assert!(
                    (x - y).abs() <= 1e-9 * (1.0 + x.abs().max(y.abs())),
                    "{f}: {x} vs {y}"
                );
            }
            continue;
        }
        let line = crate::support::golden::first_difference(&old, &new).map(|d| d.0);
        panic!(
            "{} differs from what the committed configs produce (first differing line {line:?}); rerun with UPDATE_GOLDEN=1 if intended",
            committed.join(f).display()
        );
    }
}

fn copy_into(fresh: &Path, committed: &Path, names: &[String]) {
    for f in names {
        let dst = committed.join(f);
        std::fs::create_dir_all(dst.parent().unwrap()).unwrap();
        std::fs::copy(fresh.join(f), dst).unwrap();
    }
}

/// `config`'s sweep and training, in a temporary directory; (datasets, models) dirs.
fn train_into(config: &str, tag: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let out = tmpdir(tag);
    let cfg = PipelineConfig::load(&root().join(config)).unwrap();
    let (data, models) = (out.join("datasets"), out.join("models"));
    collect_stage(&cfg, &data).unwrap();
    for k in 0..2 {
        train_stage(&cfg, &data, &models, IMITATION, k).unwrap();
    }
    (data, models)
}

#[test]
fn the_sweep_and_training_reproduce_the_datasets_and_imitation_models() {
    let (data, models) = train_into("datasets/pipeline.json", "defaults-train");
    let (data_files, model_files) = (files(&data), files(&models));
    assert_eq!(model_files.len(), 2, "{model_files:?}");
    if crate::support::golden::updating() {
        copy_into(&data, &root().join("datasets"), &data_files);
        copy_into(&models, &root().join("datasets/models"), &model_files);
        return;
    }
    compare(&data, &root().join("datasets"), &data_files, false);
    compare(&models, &root().join("datasets/models"), &model_files, true);
}

#[test]
fn the_hummingbirds_sweep_and_training_reproduce_its_imitation_models() {
    // Its datasets are not committed (4.7 MB that the sweep remakes in a second).
    let (_, models) = train_into("datasets/hummingbird/pipeline.json", "defaults-train-hb");
    let model_files = files(&models);
    let committed = root().join("datasets/hummingbird/models");
    if crate::support::golden::updating() {
        copy_into(&models, &committed, &model_files);
        return;
    }
    compare(&models, &committed, &model_files, true);
}

/// `models` generate `generated` byte for byte, and nothing more is committed there (but
/// under `other`, another set's directory).
fn generates(models: &str, generated: &str, tag: &str, other: Option<&str>) {
    let out = tmpdir(tag);
    generate_all(&root().join(models), &out).unwrap();
    let names = files(&out);
    let committed = root().join(generated);
    if crate::support::golden::updating() {
        copy_into(&out, &committed, &names);
        return;
    }
    compare(&out, &committed, &names, false);
    // And nothing committed that the models no longer generate.
    let mut old = files(&committed);
    old.retain(|f| {
        !f.starts_with("rust/target")
            && !f.ends_with("Cargo.lock")
            && other.is_none_or(|o| !f.starts_with(o))
    });
    let mut new = names.clone();
    new.sort();
    old.sort();
    assert_eq!(
        old, new,
        "{generated}/ holds files the shipped models do not generate"
    );
}

#[test]
fn the_shipped_models_generate_the_committed_sources() {
    // The thesis's set; the Hummingbird's lives in its own directory below it.
    generates(
        "datasets/models",
        "generated",
        "defaults-generated",
        Some("hummingbird/"),
    );
}

#[test]
fn the_hummingbirds_models_generate_its_committed_sources() {
    generates(
        "datasets/hummingbird/models",
        "generated/hummingbird",
        "defaults-generated-hb",
        None,
    );
}

/// `datasets/tune.json` cut to its first generation (and no extra round).
fn first_generation(dir: &Path, tune: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join(tune)).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["pd_search"]["generations"] = 1.into();
    v["anfis_scale_search"]["generations"] = 1.into();
    v["anfis_search"]["generations"] = 0.into();
    v["rounds"]["extra"] = 0.into();
    let p = dir.join("tune-first.json");
    std::fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    p
}

#[test]
fn the_shipped_controllers_are_what_tune_json_makes_of_the_imitation_models() {
    tuned_from_imitation(
        "datasets/models",
        "datasets/tune.json",
        None,
        "defaults-tune",
    );
}

#[test]
fn the_hummingbirds_controllers_are_what_its_tune_json_makes_of_its_imitation_models() {
    tuned_from_imitation(
        "datasets/hummingbird/models",
        "datasets/hummingbird/tune.json",
        Some("datasets/hummingbird/plant.json"),
        "defaults-tune-hb",
    );
}

/// `models`' tuned controllers: their records ran `tune` exactly, its first generation
/// re-run from the imitation models lands where the record starts, and the committed
/// controllers on the record's last tuning set cost exactly the recorded best.
fn tuned_from_imitation(models: &str, tune: &str, plant_file: Option<&str>, tag: &str) {
    let dir = tmpdir(tag);
    let plant = plant_file.map_or_else(Plant::default, |p| {
        anfis_flight::quad::PlantParams::from_file(&root().join(p)).unwrap()
    });
    let models_dir = root().join(models);
    let full: TuneConfig = anfis::io::json::read(&root().join(tune)).unwrap();
    let imitation = dir.join("imitation");
    std::fs::create_dir_all(&imitation).unwrap();
    for (from, to) in IMITATION.iter().zip(["altitude.json", "attitude.json"]) {
        std::fs::copy(models_dir.join(from), imitation.join(to)).unwrap();
    }
    let cut = first_generation(&dir, tune);
    let shipped = ControllerModels::load(&models_dir).unwrap();
    for controller in ["pd", "anfis"] {
        let recorded = RunFile::load(&models_dir.join(format!("tune-{controller}.json"))).unwrap();
        assert_eq!(
            recorded.config, full,
            "tune-{controller}.json ran another configuration"
        );
        assert!(
            recorded.rounds.len() >= 2,
            "{controller}: {:?}",
            recorded.rounds
        );
        // The first generation again, from the imitation models and the same seeds.
        let out = dir.join(controller);
        // The library's job, as `anfis tune` runs it, with this airframe.
        let kind = ControllerKind::ALL
            .iter()
            .find(|(_, n)| *n == controller)
            .unwrap()
            .0;
        let job = TuneJob {
            controller: kind,
            config: &cut,
            models: &imitation,
            out_dir: &out,
            plant: plant.clone(),
            budget_s: None,
        };
        let loaded = job.load().unwrap();
        job.run(&loaded, None, &mut |_| {}).unwrap();
        let again = RunFile::load(&out.join(format!("tune-{controller}.json"))).unwrap();
        assert_eq!(
            again.rounds[0].start_cost, recorded.rounds[0].start_cost,
            "{controller}"
        );
        assert_eq!(
            again.best_cost_per_generation[0], recorded.best_cost_per_generation[0],
            "{controller}: the first generation moved"
        );
        // The committed controller on the recorded last tuning set.
        let cost = match controller {
            "pd" => {
                let gains = anfis::io::json::read(&models_dir.join("pd-tuned.json")).unwrap();
                replay_pd(&recorded, &plant, &gains, &Filtering::from(&shipped.filter)).unwrap()
            }
            _ => replay_anfis(&recorded, &plant, &shipped).unwrap(),
        };
        assert_eq!(
            cost, recorded.best_cost,
            "{controller}: the committed controller is not the recorded best"
        );
    }
}
