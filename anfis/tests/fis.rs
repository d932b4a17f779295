//! The neuro-fuzzy core against hand-computed values, finite differences and identities.

use anfis::fis::*;
use anfis::train::{genfis1, sse_gradient, train, Dataset, Method, Order, TrainOptions};

fn mf(kind: MfKind, p: &[f64]) -> Mf {
    Mf::new(kind, p)
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn membership_functions_hand_values() {
    // Values worked by hand from MATLAB's definitions (Fuzzy Logic Toolbox reference pages).
    let cases: &[(MfKind, &[f64], f64, f64)] = &[
        (MfKind::GBell, &[2.0, 4.0, 6.0], 6.0, 1.0),
        (MfKind::GBell, &[2.0, 4.0, 6.0], 8.0, 0.5), // |(8−6)/2|^8 = 1
        (MfKind::GBell, &[2.0, 1.5, 0.0], 4.0, 1.0 / (1.0 + 8.0)), // (2²)^1.5 = 8
        (MfKind::Gauss, &[2.0, 5.0], 7.0, (-0.5f64).exp()),
        (MfKind::Gauss2, &[1.0, 3.0, 2.0, 5.0], 4.0, 1.0),
        (MfKind::Gauss2, &[1.0, 3.0, 2.0, 5.0], 2.0, (-0.5f64).exp()),
        (MfKind::Gauss2, &[1.0, 3.0, 2.0, 5.0], 7.0, (-0.5f64).exp()),
        (MfKind::Tri, &[3.0, 6.0, 8.0], 4.5, 0.5),
        (MfKind::Tri, &[3.0, 6.0, 8.0], 7.0, 0.5),
        (MfKind::Tri, &[3.0, 6.0, 8.0], 8.0, 0.0),
        (MfKind::Tri, &[3.0, 3.0, 8.0], 3.0, 1.0), // left shoulder: MATLAB gives 1 at x = a = b
        (MfKind::Tri, &[3.0, 3.0, 8.0], 2.9, 0.0),
        (MfKind::Trap, &[1.0, 5.0, 7.0, 8.0], 3.0, 0.5),
        (MfKind::Trap, &[1.0, 5.0, 7.0, 8.0], 6.0, 1.0),
        (MfKind::Trap, &[1.0, 5.0, 7.0, 8.0], 7.5, 0.5),
        (MfKind::Trap, &[1.0, 1.0, 7.0, 8.0], 1.0, 1.0),
        (MfKind::Sig, &[2.0, 4.0], 4.0, 0.5),
        (MfKind::Sig, &[2.0, 4.0], 5.0, 1.0 / (1.0 + (-2.0f64).exp())),
        (
            MfKind::DSig,
            &[5.0, 2.0, 5.0, 7.0],
            2.0,
            (0.5 - 1.0 / (1.0 + 25f64.exp())).abs(),
        ),
        (
            MfKind::PSig,
            &[2.0, 3.0, -5.0, 8.0],
            3.0,
            0.5 / (1.0 + (-25f64).exp()),
        ),
        (MfKind::S, &[1.0, 8.0], 1.0, 0.0),
        (MfKind::S, &[1.0, 8.0], 4.5, 0.5),
        (MfKind::S, &[1.0, 8.0], 2.75, 2.0 * 0.25 * 0.25),
        (MfKind::S, &[1.0, 8.0], 8.0, 1.0),
        (MfKind::S, &[5.0, 3.0], 4.0, 1.0), // a >= b: step at (a+b)/2, 1 at the step
        (MfKind::Z, &[3.0, 7.0], 5.0, 0.5),
        (MfKind::Z, &[3.0, 7.0], 6.0, 2.0 * 0.25 * 0.25),
        (MfKind::Z, &[3.0, 7.0], 2.0, 1.0),
        (MfKind::Pi, &[1.0, 4.0, 5.0, 10.0], 4.5, 1.0),
        (MfKind::Pi, &[1.0, 4.0, 5.0, 10.0], 2.5, 0.5),
        (MfKind::Pi, &[1.0, 4.0, 5.0, 10.0], 7.5, 0.5),
    ];
    for (k, p, x, want) in cases {
        let got = mf(*k, p).eval(*x);
        assert!(
            close(got, *want, 1e-15),
            "{}({x}; {p:?}) = {got}, want {want}",
            k.name()
        );
    }
}

#[test]
fn mf_gradients_match_finite_differences() {
    let cases: &[(MfKind, &[f64])] = &[
        (MfKind::GBell, &[1.3, 2.2, 0.4]),
        (MfKind::Gauss, &[0.8, 0.3]),
        (MfKind::Gauss2, &[0.7, -0.5, 0.9, 0.6]),
        (MfKind::Tri, &[-1.1, 0.2, 1.7]),
        (MfKind::Trap, &[-1.5, -0.4, 0.5, 1.6]),
        (MfKind::Sig, &[2.5, 0.2]),
        (MfKind::DSig, &[3.0, -0.6, 2.0, 0.8]),
        (MfKind::PSig, &[3.0, -0.6, -2.0, 0.8]),
        (MfKind::Pi, &[-1.7, -0.3, 0.4, 1.9]),
        (MfKind::S, &[-1.2, 1.4]),
        (MfKind::Z, &[-1.2, 1.4]),
    ];
    let xs = [-1.9, -1.3, -0.77, -0.21, 0.13, 0.58, 1.05, 1.52, 1.88];
    for (k, p) in cases {
        let f = mf(*k, p);
        for &x in &xs {
            let mut g = [0.0; 4];
            f.grad(x, &mut g);
            for j in 0..k.n_params() {
                let h = 1e-6;
                let mut fp = f;
                let mut fm = f;
                fp.p[j] += h;
                fm.p[j] -= h;
                let fd = (fp.eval(x) - fm.eval(x)) / (2.0 * h);
                assert!(
                    close(g[j], fd, 1e-6 * (1.0 + fd.abs())),
                    "{} d/dp{j} at x={x}: analytic {} vs fd {fd}",
                    k.name(),
                    g[j]
                );
            }
        }
    }
}

fn two_input_system(and: AndMethod, or: OrMethod, defuzz: Defuzz) -> Fis {
    let inp = |name: &str| Input {
        name: name.into(),
        range: [0.0, 10.0],
        mfs: vec![
            InputMf {
                name: "lo".into(),
                mf: Mf::new(MfKind::Tri, &[0.0, 0.0, 10.0]),
            },
            InputMf {
                name: "hi".into(),
                mf: Mf::new(MfKind::Tri, &[0.0, 10.0, 10.0]),
            },
        ],
    };
    Fis::new(
        "t".into(),
        vec![inp("a"), inp("b")],
        Output {
            name: "y".into(),
            range: [0.0, 20.0],
            mfs: vec![
                OutputMf {
                    name: "c".into(),
                    consequent: Consequent::Constant(2.0),
                },
                OutputMf {
                    name: "l".into(),
                    consequent: Consequent::Linear(vec![1.0, 2.0, 3.0]),
                },
            ],
        },
        vec![
            Rule {
                antecedent: vec![1, 2],
                consequents: vec![1],
                weight: 1.0,
                connective: Connective::And,
            },
            Rule {
                antecedent: vec![-1, 0],
                consequents: vec![2],
                weight: 0.5,
                connective: Connective::Or,
            },
        ],
        and,
        or,
        defuzz,
    )
    .unwrap()
}

#[test]
fn operators_and_defuzzification() {
    // x = (2, 6): μ_a,lo = 0.8, μ_b,hi = 0.6, NOT μ_a,lo = 0.2.
    let x = [2.0, 6.0];
    let z2 = 1.0 * 2.0 + 2.0 * 6.0 + 3.0; // 17
    for (and, or, defuzz, w1, w2) in [
        (
            AndMethod::Prod,
            OrMethod::ProbOr,
            Defuzz::WtAver,
            0.8 * 0.6,
            0.5 * 0.2,
        ),
        (
            AndMethod::Min,
            OrMethod::Max,
            Defuzz::WtAver,
            0.6,
            0.5 * 0.2,
        ),
        (
            AndMethod::Prod,
            OrMethod::Max,
            Defuzz::WtSum,
            0.8 * 0.6,
            0.5 * 0.2,
        ),
    ] {
        let fis = two_input_system(and, or, defuzz);
        let want = match defuzz {
            Defuzz::WtAver => (w1 * 2.0 + w2 * z2) / (w1 + w2),
            Defuzz::WtSum => w1 * 2.0 + w2 * z2,
            other => unreachable!("{other:?} is not a Sugeno method"),
        };
        let got = fis.eval(&x);
        assert!(
            close(got, want, 1e-12),
            "{and:?} {or:?} {defuzz:?}: {got} vs {want}"
        );
    }
}

#[test]
fn probor_folds_over_antecedents() {
    let mut fis = two_input_system(AndMethod::Prod, OrMethod::ProbOr, Defuzz::WtSum);
    fis.rules = vec![Rule {
        antecedent: vec![1, 2],
        consequents: vec![1],
        weight: 1.0,
        connective: Connective::Or,
    }];
    // probor(0.8, 0.6) = 0.8 + 0.6 − 0.48 = 0.92; output 0.92 · 2.
    assert!(close(fis.eval(&[2.0, 6.0]), 0.92 * 2.0, 1e-12));
}

#[test]
fn no_rule_fires_gives_range_midpoint() {
    let mut fis = two_input_system(AndMethod::Prod, OrMethod::ProbOr, Defuzz::WtAver);
    fis.rules.truncate(1);
    // a = 10 → μ_a,lo = 0: the only rule has zero strength (MATLAB: mean of the output range).
    assert_eq!(fis.eval(&[10.0, 6.0]), 10.0);
}

fn sinc_data(n: usize) -> Dataset {
    // Jang (1993), example 1: z = sinc(x)·sinc(y) on [−10, 10]².
    let sinc = |v: f64| if v == 0.0 { 1.0 } else { v.sin() / v };
    let mut x = Vec::new();
    let mut y = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let a = -10.0 + 20.0 * i as f64 / (n - 1) as f64;
            let b = -10.0 + 20.0 * j as f64 / (n - 1) as f64;
            x.extend([a, b]);
            y.push(sinc(a) * sinc(b));
        }
    }
    Dataset {
        n_inputs: 2,
        names: vec!["x".into(), "y".into()],
        target: "z".into(),
        x,
        y,
    }
}

#[test]
fn training_gradient_matches_finite_differences() {
    let data = sinc_data(11);
    for kind in [
        MfKind::GBell,
        MfKind::Gauss,
        MfKind::Gauss2,
        MfKind::DSig,
        MfKind::PSig,
    ] {
        let mut fis = genfis1(&data, &[3, 4], &[kind, kind], Order::First).unwrap();
        // Give the consequents something nonzero so the premise gradient is not trivial.
        for (k, m) in fis.output_mut().mfs.iter_mut().enumerate() {
            m.consequent = Consequent::Linear(vec![0.01 * k as f64, -0.02, 0.1 + 0.03 * k as f64]);
        }
        let (sse, g) = sse_gradient(&fis, &data).unwrap();
        let mut idx = 0;
        for i in 0..fis.inputs.len() {
            for j in 0..fis.inputs[i].mfs.len() {
                for k in 0..kind.n_params() {
                    let h = 1e-6 * (1.0 + fis.inputs[i].mfs[j].mf.p[k].abs());
                    let mut p = fis.clone();
                    p.inputs[i].mfs[j].mf.p[k] += h;
                    let mut m = fis.clone();
                    m.inputs[i].mfs[j].mf.p[k] -= h;
                    let fd = (sse_gradient(&p, &data).unwrap().0
                        - sse_gradient(&m, &data).unwrap().0)
                        / (2.0 * h);
                    assert!(
                        close(g[idx], fd, 1e-5 * (1.0 + fd.abs())),
                        "{} input {i} mf {j} p{k}: {} vs {fd} (sse {sse})",
                        kind.name(),
                        g[idx]
                    );
                    idx += 1;
                }
            }
        }
    }
}

#[test]
fn training_lowers_error_on_sinc() {
    let data = sinc_data(21);
    let init = genfis1(
        &data,
        &[5, 5],
        &[MfKind::GBell, MfKind::GBell],
        Order::First,
    )
    .unwrap();
    let opts = TrainOptions {
        epochs: 30,
        ..TrainOptions::default()
    };
    let r = train(init, &data, None, &opts, &mut |_| {}).unwrap();
    let first = r.epochs[0].train_rmse;
    assert!(
        r.best_train_rmse < 0.9 * first,
        "{first} -> {}",
        r.best_train_rmse
    );
    assert!(r
        .epochs
        .windows(2)
        .all(|w| w[1].train_rmse < w[0].train_rmse));
    // The errors decrease monotonically here, so the step size grows ×1.1 after epoch 5
    // and then every 4 epochs (MATLAB's rule): epochs 6–9 use 0.011.
    assert_eq!(r.epochs[4].step_size, 0.01);
    assert!(close(r.epochs[5].step_size, 0.011, 1e-15));
    assert!(close(r.epochs[9].step_size, 0.0121, 1e-15));
    // The saved model reproduces its recorded RMSE through the evaluator.
    let mut ev = Evaluator::new(&r.fis);
    let sse: f64 = (0..data.rows())
        .map(|j| (data.y[j] - ev.eval(data.row(j))).powi(2))
        .sum();
    assert!(close(
        (sse / data.rows() as f64).sqrt(),
        r.best_train_rmse,
        1e-12
    ));
}

#[test]
fn backprop_only_also_learns() {
    let data = sinc_data(11);
    let init = genfis1(&data, &[3, 3], &[MfKind::Gauss, MfKind::Gauss], Order::Zero).unwrap();
    let opts = TrainOptions {
        epochs: 20,
        method: Method::Backprop,
        step_size: 0.1,
        ..TrainOptions::default()
    };
    let r = train(init, &data, None, &opts, &mut |_| {}).unwrap();
    assert!(r.best_train_rmse < r.epochs[0].train_rmse);
}

#[test]
fn rules_that_never_fire_do_not_give_nan() {
    // Triangles with data only in one corner: most rules have zero strength everywhere.
    let mut d = sinc_data(5);
    for v in d.x.iter_mut() {
        *v = v.abs() * 0.1;
    }
    let mut init = genfis1(&d, &[3, 3], &[MfKind::Tri, MfKind::Tri], Order::First).unwrap();
    for inp in &mut init.inputs {
        inp.range = [-10.0, 10.0];
        for (j, m) in inp.mfs.iter_mut().enumerate() {
            let c = -10.0 + 10.0 * j as f64;
            m.mf = Mf::new(MfKind::Tri, &[c - 10.0, c, c + 10.0]);
        }
    }
    let r = train(init, &d, None, &TrainOptions::default(), &mut |_| {}).unwrap();
    for m in &r.fis.output().mfs {
        assert!(m.consequent.params().iter().all(|v| v.is_finite()));
    }
    assert!(r.best_train_rmse.is_finite());
}

#[test]
fn genfis1_matches_matlab_initial_parameters() {
    let data = sinc_data(5);
    let fis = genfis1(&data, &[5, 3], &[MfKind::GBell, MfKind::Tri], Order::First).unwrap();
    // gbellmf: a = (max − min)/(2(n − 1)) = 20/8 = 2.5, b = 2, c = linspace(−10, 10, 5).
    let c = [-10.0, -5.0, 0.0, 5.0, 10.0];
    for (j, m) in fis.inputs[0].mfs.iter().enumerate() {
        assert_eq!(m.mf.params(), &[2.5, 2.0, c[j]]);
    }
    // trimf with 3 MFs: a = 5, params [c − 2a, c, c + 2a].
    assert_eq!(fis.inputs[1].mfs[1].mf.params(), &[-10.0, 0.0, 10.0]);
    // Rules: all combinations, last input fastest.
    assert_eq!(fis.rules.len(), 15);
    assert_eq!(fis.rules[0].antecedent, vec![1, 1]);
    assert_eq!(fis.rules[1].antecedent, vec![1, 2]);
    assert_eq!(fis.rules[3].antecedent, vec![2, 1]);
    assert_eq!(
        fis.output().range,
        [data.y.iter().cloned().fold(f64::INFINITY, f64::min), 1.0]
    );
}

#[test]
fn training_is_deterministic() {
    let data = sinc_data(9);
    let run = || {
        let init = genfis1(
            &data,
            &[4, 4],
            &[MfKind::GBell, MfKind::GBell],
            Order::First,
        )
        .unwrap();
        let r = train(init, &data, None, &TrainOptions::default(), &mut |_| {}).unwrap();
        anfis::format::model::to_json(&r.fis, None)
    };
    assert_eq!(run(), run());
}

#[test]
fn validation_selection_picks_min_validation_epoch() {
    let data = sinc_data(9);
    let check = sinc_data(8);
    let init = genfis1(
        &data,
        &[4, 4],
        &[MfKind::GBell, MfKind::GBell],
        Order::First,
    )
    .unwrap();
    let r = train(
        init,
        &data,
        Some(&check),
        &TrainOptions {
            epochs: 12,
            ..TrainOptions::default()
        },
        &mut |_| {},
    )
    .unwrap();
    let min = r
        .epochs
        .iter()
        .map(|e| e.validation_rmse.unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(r.best_validation_rmse, Some(min));
    assert_eq!(r.epochs[r.best_epoch - 1].validation_rmse, Some(min));
}
