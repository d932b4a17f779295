//! ns per evaluation of a Mamdani system with two inputs, three outputs and 5×5 rules
//! (tests/data/mamdani_3out.fis: centroid over 101 points of each output): the generated
//! no_std Rust (eval: implication, aggregation and defuzzification in f32; lut: one
//! 33×33 table per output) and the core's f64 evaluator. The C on a Cortex-M4F is
//! measured in instructions by the emulator test (`tests/cortex_m.rs`).

#[allow(dead_code)]
#[rustfmt::skip]
#[path = "../../tests/golden/mamdani3_eval.rs"]
mod mamdani3_eval;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "../../tests/golden/mamdani3_lut.rs"]
mod mamdani3_lut;

use std::hint::black_box;
use std::path::Path;

use anfis::fis::Evaluator;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/mamdani_3out.fis");
    let fis = anfis::format::read_fis(&path).unwrap();
    let (a, b) = (fis.inputs[0].range, fis.inputs[1].range);
    let xs: Vec<[f32; 2]> = (0..1024)
        .map(|k| {
            let u = (k as f64 * 0.618_033_988_75).fract();
            let v = (k as f64 * 0.414_213_562_37).fract();
            [
                (a[0] + (a[1] - a[0]) * u) as f32,
                (b[0] + (b[1] - b[0]) * v) as f32,
            ]
        })
        .collect();
    let xs64: Vec<[f64; 2]> = xs.iter().map(|x| [x[0] as f64, x[1] as f64]).collect();
    let mut g = c.benchmark_group("mamdani_2in_3out_25_rules");
    g.throughput(Throughput::Elements(xs.len() as u64));
    g.bench_function("generated_rust_eval", |bch| {
        bch.iter(|| {
            xs.iter()
                .map(|x| mamdani3_eval::eval_all(black_box(x))[2])
                .sum::<f32>()
        })
    });
    g.bench_function("generated_rust_lut", |bch| {
        bch.iter(|| {
            xs.iter()
                .map(|x| mamdani3_lut::eval_all(black_box(x))[2])
                .sum::<f32>()
        })
    });
    let mut ev = Evaluator::new(&fis);
    let mut out = [0.0; 3];
    g.bench_function("core_f64", |bch| {
        bch.iter(|| {
            xs64.iter()
                .map(|x| {
                    ev.eval_all(black_box(x), &mut out);
                    out[2]
                })
                .sum::<f64>()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
