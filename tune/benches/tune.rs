//! Tuning throughput: simulated flights per wall second while `anfis tune` searches, on
//! the committed tuning configuration (datasets/tune.json) cut to 16 drawn 10-s flights
//! on perturbed airframes, one generation per round and no validation draws — the
//! workload this bench measured before the envelope rounds, so the figures compare.
//! Throughput is reported in flights (elements) per second.

use std::path::Path;

use anfis_flight::control::Filtering;
use anfis_flight::quad::Plant;
use anfis_tune::models::ControllerModels;
use anfis_tune::tune::{tune_anfis, tune_pd, CheckedTune, TuneConfig};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn config(plant: &Plant, pd: usize, scale: usize) -> CheckedTune {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut raw: TuneConfig = anfis::io::json::read(&root.join("datasets/tune.json")).unwrap();
    raw.flights = 16;
    raw.vertex_flights = 0;
    raw.duration = 10.0;
    raw.rounds.validation_flights = 0;
    raw.rounds.add_worst = 0;
    raw.pd_search.generations = pd;
    raw.anfis_scale_search.generations = scale;
    raw.anfis_search.generations = 0;
    raw.check(plant).unwrap()
}

fn tuning(c: &mut Criterion) {
    let plant = Plant::default();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let models = ControllerModels::load(&root.join("datasets/models")).unwrap();
    let mut g = c.benchmark_group("tune_generation");
    g.sample_size(10);

    let pd = config(&plant, 1, 1);
    let filtering = Filtering::from(&models.filter);
    let flights = tune_pd(&pd, &plant, &filtering, None, None, &mut |_| {})
        .unwrap()
        .run
        .flights_flown;
    g.throughput(Throughput::Elements(flights as u64));
    g.bench_function("pd_16_flights", |b| {
        b.iter(|| tune_pd(&pd, &plant, &filtering, None, None, &mut |_| {}).unwrap())
    });

    let anfis = config(&plant, 1, 1);
    let flights = tune_anfis(&anfis, &plant, &models, None, None, &mut |_| {})
        .unwrap()
        .run
        .flights_flown;
    g.throughput(Throughput::Elements(flights as u64));
    g.bench_function("anfis_16_flights", |b| {
        b.iter(|| tune_anfis(&anfis, &plant, &models, None, None, &mut |_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, tuning);
criterion_main!(benches);
