//! Closed-loop PD flight throughput: the thesis case (z 2 m, φ θ ψ 15°), 20 simulated
//! seconds at the default settings (Ts 0.01 s, RK4 sub-steps as default). Simulated
//! seconds per wall second = 20 / (time per iteration).

use anfis_flight::control::{Filtering, PdController, PdSet};
use anfis_flight::quad::{simulate, InitialCondition, Plant, SimConfig};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn thesis_flight(c: &mut Criterion) {
    let plant = Plant::default();
    let cfg = SimConfig::default();
    let init = InitialCondition::attitude(2.0, 15.0, 15.0, 15.0).state();
    let mut g = c.benchmark_group("pd_flight");
    // One "element" = one simulated second.
    g.throughput(Throughput::Elements(cfg.duration as u64));
    g.bench_function("thesis_20s", |b| {
        b.iter(|| {
            let mut pd = PdController::new(&plant, &PdSet::THESIS, &Filtering::THESIS, [0.0; 4]);
            simulate(&plant, &cfg, &init, &mut pd).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, thesis_flight);
criterion_main!(benches);
