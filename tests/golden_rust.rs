//! The generated Rust modules, compiled into this test on the host, against the core.

// The modules are compiled whole (this test uses part of each) and kept exactly as
// generated (rustfmt must not touch the golden files).
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "../generated/rust/src/altitude_eval.rs"]
mod altitude_eval;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "../generated/rust/src/altitude_lut.rs"]
mod altitude_lut;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "../generated/rust/src/attitude_phi_eval.rs"]
mod attitude_phi_eval;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "../generated/rust/src/attitude_phi_lut.rs"]
mod attitude_phi_lut;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "../generated/rust/src/attitude_theta_eval.rs"]
mod attitude_theta_eval;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "../generated/rust/src/attitude_theta_lut.rs"]
mod attitude_theta_lut;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "../generated/rust/src/attitude_psi_eval.rs"]
mod attitude_psi_eval;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "../generated/rust/src/attitude_psi_lut.rs"]
mod attitude_psi_lut;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "golden/mixed_eval.rs"]
mod mixed_eval;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "golden/mixed_lut.rs"]
mod mixed_lut;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "golden/hostile_eval.rs"]
mod hostile_eval;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "golden/hostile_lut.rs"]
mod hostile_lut;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "golden/single_eval.rs"]
mod single_eval;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "golden/single_lut.rs"]
mod single_lut;

#[allow(dead_code)]
#[rustfmt::skip]
#[path = "golden/mamdani3_eval.rs"]
mod mamdani3_eval;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "golden/mamdani3_lut.rs"]
mod mamdani3_lut;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "golden/sugeno2_eval.rs"]
mod sugeno2_eval;
#[allow(dead_code)]
#[rustfmt::skip]
#[path = "golden/sugeno2_lut.rs"]
mod sugeno2_lut;

use crate::support::*;

/// A generated module's `eval_all` against the core, output by output: within 1e-5 of
/// each output's span (eval) or the bound the file states for it (lut).
fn check_all<const N: usize, const M: usize>(
    fis: &anfis::fis::Fis,
    file: &str,
    eval_all: fn(&[f32; N]) -> [f32; M],
) {
    let text = std::fs::read_to_string(root().join(file)).unwrap();
    assert_eq!(fis.n_outputs(), M, "{file}");
    let tol: Vec<f64> = if text.contains("variant: lut") {
        stated_bounds(&text, M)
    } else {
        fis.outputs
            .iter()
            .map(|o| 1e-5 * (o.range[1] - o.range[0]))
            .collect()
    };
    let mut worst = [0.0f64; M];
    for v in vectors(fis) {
        let x: [f32; N] = v.clone().try_into().unwrap();
        let got = eval_all(&x);
        let want = reference_all(fis, &v);
        for j in 0..M {
            assert!(got[j].is_finite(), "{file}: non-finite at {v:?}");
            worst[j] = worst[j].max((got[j] as f64 - want[j]).abs());
        }
    }
    for j in 0..M {
        assert!(
            worst[j] <= tol[j],
            "{file} output {}: max error {} > {}",
            j + 1,
            worst[j],
            tol[j]
        );
    }
}

#[test]
fn generated_rust_matches_the_core_for_every_output() {
    let read = |f: &str| anfis::format::read_fis(&root().join("tests/data").join(f)).unwrap();
    let mamdani = read("mamdani_3out.fis");
    check_all(
        &mamdani,
        "tests/golden/mamdani3_eval.rs",
        mamdani3_eval::eval_all,
    );
    check_all(
        &mamdani,
        "tests/golden/mamdani3_lut.rs",
        mamdani3_lut::eval_all,
    );
    let sugeno = read("sugeno_2out.fis");
    check_all(
        &sugeno,
        "tests/golden/sugeno2_eval.rs",
        sugeno2_eval::eval_all,
    );
    check_all(
        &sugeno,
        "tests/golden/sugeno2_lut.rs",
        sugeno2_lut::eval_all,
    );
    // A single-output module's eval is its eval_all's only output.
    let mixed = read("mixed.fis");
    for v in vectors(&mixed) {
        let x: [f32; 3] = v.try_into().unwrap();
        assert_eq!(
            mixed_eval::eval(&x).to_bits(),
            mixed_eval::eval_all(&x)[0].to_bits()
        );
        assert_eq!(
            mixed_lut::eval(&x).to_bits(),
            mixed_lut::eval_all(&x)[0].to_bits()
        );
    }
}

fn check<const N: usize>(fis: &anfis::fis::Fis, file: &str, eval: fn(&[f32; N]) -> f32) {
    let text = std::fs::read_to_string(root().join(file)).unwrap();
    let span = fis.output().range[1] - fis.output().range[0];
    let tol = if text.contains("variant: lut") {
        stated_bound(&text)
    } else {
        1e-5 * span
    };
    let mut worst = 0.0f64;
    for v in vectors(fis) {
        let x: [f32; N] = v.clone().try_into().unwrap();
        let got = eval(&x) as f64;
        assert!(got.is_finite(), "{file}: non-finite at {v:?}");
        worst = worst.max((got - reference(fis, &v)).abs());
    }
    assert!(worst <= tol, "{file}: max error {worst} > {tol}");
}

#[test]
fn generated_rust_matches_the_core() {
    type Eval = fn(&[f32; 2]) -> f32;
    let sets: [(&str, Eval); 8] = [
        ("altitude_eval", altitude_eval::eval),
        ("altitude_lut", altitude_lut::eval),
        ("attitude_phi_eval", attitude_phi_eval::eval),
        ("attitude_phi_lut", attitude_phi_lut::eval),
        ("attitude_theta_eval", attitude_theta_eval::eval),
        ("attitude_theta_lut", attitude_theta_lut::eval),
        ("attitude_psi_eval", attitude_psi_eval::eval),
        ("attitude_psi_lut", attitude_psi_lut::eval),
    ];
    for (stem, eval) in sets {
        check(
            &default_set(stem).fis,
            &format!("generated/rust/src/{stem}.rs"),
            eval,
        );
    }
    let mixed = anfis::format::read_fis(&root().join("tests/data/mixed.fis")).unwrap();
    check(&mixed, "tests/golden/mixed_eval.rs", mixed_eval::eval);
    check(&mixed, "tests/golden/mixed_lut.rs", mixed_lut::eval);
    let hostile = anfis::format::read_fis(&root().join("tests/data/hostile.fis")).unwrap();
    check(&hostile, "tests/golden/hostile_eval.rs", hostile_eval::eval);
    check(&hostile, "tests/golden/hostile_lut.rs", hostile_lut::eval);
    let single = anfis::format::read_fis(&root().join("tests/data/single.fis")).unwrap();
    check(&single, "tests/golden/single_eval.rs", single_eval::eval);
    check(&single, "tests/golden/single_lut.rs", single_lut::eval);
}

#[test]
fn rust_controller_follows_the_filter() {
    let set = default_set("altitude_eval");
    let model = &set.model;
    let settings = model
        .filter_settings(std::path::Path::new("model"))
        .unwrap();
    let n = settings.n;
    let ts = settings.sample_time;
    let fis = &model.fis;
    let mut integral = set
        .integral
        .map(|i| anfis_flight::control::IntegralState::new(i, ts));
    assert!(
        integral.is_some(),
        "the shipped altitude model carries the tuned integral"
    );
    let mut c = altitude_eval::Controller::new();
    let mut filt = anfis_flight::control::DerivativeFilter::new(
        n,
        ts,
        settings.derivative,
        model.loop_init(std::path::Path::new("model")).unwrap(),
    );
    let span = fis.output().range[1] - fis.output().range[0];
    let mut worst = 0.0f64;
    for k in 0..300 {
        let y = (1.5 * (0.9 * k as f64 * ts).cos()) as f32;
        let e = (0.0f32 - y) as f64;
        if k == 0 {
            filt.reset(e);
        }
        let de = filt.step(e);
        let ui = integral.as_mut().map_or(0.0, |s| s.step(e));
        let want = (reference(fis, &[e as f32, de as f32]) + ui)
            .clamp(fis.output().range[0], fis.output().range[1]);
        worst = worst.max((c.step(0.0, y) as f64 - want).abs());
    }
    assert!(worst <= 1e-4 * span, "{worst}");
    // NaN measurements never poison the state.
    let u = c.step(0.0, f32::NAN);
    assert!(u.is_finite());
    assert!(c.step(0.0, 0.1).is_finite());
}
