//! One hybrid training epoch of a 2-input × 5-MF (25-rule, first-order) model on 10,000,
//! 20,000 and 100,000 rows, of a 10-input system initialized by subtractive clustering
//! (genfis2), and batch evaluation throughput.

use anfis::cluster::SubclustOptions;
use anfis::fis::{Evaluator, MfKind};
use anfis::train::{genfis1, genfis2, train, Dataset, Order, TrainOptions};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rand::{Rng, SeedableRng};

fn data(rows: usize) -> Dataset {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut x = Vec::with_capacity(2 * rows);
    let mut y = Vec::with_capacity(rows);
    for _ in 0..rows {
        let a: f64 = rng.gen_range(-1.0..1.0);
        let b: f64 = rng.gen_range(-2.0..2.0);
        x.extend([a, b]);
        y.push((3.0 * a).sin() * b + 0.3 * a * a);
    }
    Dataset {
        n_inputs: 2,
        names: vec!["e".into(), "de".into()],
        target: "u".into(),
        x,
        y,
    }
}

fn epoch(c: &mut Criterion) {
    let mut g = c.benchmark_group("hybrid_epoch_2x5");
    g.sample_size(20);
    for rows in [10_000usize, 20_000, 100_000] {
        let d = data(rows);
        let init = genfis1(&d, &[5, 5], &[MfKind::GBell, MfKind::GBell], Order::First).unwrap();
        let opts = TrainOptions {
            epochs: 1,
            ..TrainOptions::default()
        };
        g.throughput(Throughput::Elements(rows as u64));
        g.bench_with_input(BenchmarkId::from_parameter(rows), &rows, |b, _| {
            b.iter(|| train(init.clone(), &d, None, &opts, &mut |_| {}).unwrap())
        });
    }
    g.finish();
}

/// 10 inputs, 5,000 rows around 8 random centres (spread 0.1 in a [−1, 1] box), y = Σ
/// sin(xᵢ)·(i+1)/10 + x₀x₁; subclust with MATLAB's defaults.
fn ten_inputs(c: &mut Criterion) {
    let (rows, n) = (5_000usize, 10usize);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let centres: Vec<f64> = (0..8 * n).map(|_| rng.gen_range(-0.8..0.8)).collect();
    let x: Vec<f64> = (0..rows * n)
        .map(|k| centres[(k / n % 8) * n + k % n] + rng.gen_range(-0.1..0.1))
        .collect();
    let y = (0..rows)
        .map(|j| {
            let r = &x[j * n..(j + 1) * n];
            r.iter()
                .enumerate()
                .map(|(i, v)| v.sin() * (i + 1) as f64 / 10.0)
                .sum::<f64>()
                + r[0] * r[1]
        })
        .collect();
    let d = Dataset {
        n_inputs: n,
        names: (0..n).map(|i| format!("x{i}")).collect(),
        target: "y".into(),
        x,
        y,
    };
    let opts = SubclustOptions::matlab(n + 1);
    let init = genfis2(&d, &opts).unwrap();
    let topts = TrainOptions {
        epochs: 1,
        ..TrainOptions::default()
    };
    let mut g = c.benchmark_group("hybrid_epoch_10_inputs_subclust");
    g.sample_size(20);
    g.throughput(Throughput::Elements(rows as u64));
    g.bench_function(format!("{}_rules_{rows}_rows", init.rules.len()), |b| {
        b.iter(|| train(init.clone(), &d, None, &topts, &mut |_| {}).unwrap())
    });
    g.finish();
}

fn batch_eval(c: &mut Criterion) {
    let d = data(100_000);
    let fis = train(
        genfis1(&d, &[5, 5], &[MfKind::GBell, MfKind::GBell], Order::First).unwrap(),
        &d,
        None,
        &TrainOptions {
            epochs: 2,
            ..TrainOptions::default()
        },
        &mut |_| {},
    )
    .unwrap()
    .fis;
    let mut out = vec![0.0; d.rows()];
    let mut g = c.benchmark_group("batch_eval_2x5");
    g.throughput(Throughput::Elements(d.rows() as u64));
    g.bench_function("100000_rows", |b| {
        let mut ev = Evaluator::new(&fis);
        b.iter(|| ev.eval_batch(&d.x, &mut out))
    });
    g.finish();
}

criterion_group!(benches, epoch, ten_inputs, batch_eval);
criterion_main!(benches);
