//! ns per evaluation: the generated no_std Rust (eval, lut) of the default altitude model
//! against the core's f64 evaluator, on inputs spread over the model's ranges.

#[allow(dead_code)]
#[rustfmt::skip]
#[path = "../../generated/rust/src/altitude_eval.rs"]
mod altitude_eval;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "../../generated/rust/src/altitude_lut.rs"]
mod altitude_lut;

use std::hint::black_box;
use std::path::Path;

use anfis::fis::Evaluator;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn inputs(fis: &anfis::fis::Fis, n: usize) -> Vec<[f32; 2]> {
    let (a, b) = (fis.inputs[0].range, fis.inputs[1].range);
    (0..n)
        .map(|k| {
            let u = (k as f64 * 0.618_033_988_75).fract();
            let v = (k as f64 * 0.414_213_562_37).fract();
            [
                (a[0] + (a[1] - a[0]) * u) as f32,
                (b[0] + (b[1] - b[0]) * v) as f32,
            ]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../datasets/models/altitude.json");
    let fis = anfis::format::read_fis(&path).unwrap();
    let xs = inputs(&fis, 1024);
    let xs64: Vec<[f64; 2]> = xs.iter().map(|x| [x[0] as f64, x[1] as f64]).collect();
    let mut g = c.benchmark_group("altitude_25_rules");
    g.throughput(Throughput::Elements(xs.len() as u64));
    g.bench_function("generated_rust_eval", |b| {
        b.iter(|| {
            xs.iter()
                .map(|x| altitude_eval::eval(black_box(x)))
                .sum::<f32>()
        })
    });
    g.bench_function("generated_rust_lut", |b| {
        b.iter(|| {
            xs.iter()
                .map(|x| altitude_lut::eval(black_box(x)))
                .sum::<f32>()
        })
    });
    let mut ev = Evaluator::new(&fis);
    g.bench_function("core_f64", |b| {
        b.iter(|| xs64.iter().map(|x| ev.eval(black_box(x))).sum::<f64>())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
