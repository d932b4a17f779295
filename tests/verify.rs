//! `anfis verify` on the committed defaults: the JSON contract, the thesis's claims, the
//! fidelity of the generated code in the loop, and bad input.

use crate::support::*;

#[test]
fn verify_json_contract_and_claims() {
    let r = root();
    let build = tmpdir("verify-build");
    let o = anfis(&[
        "verify",
        "--models",
        r.join("datasets/models").to_str().unwrap(),
        "--generated",
        r.join("generated").to_str().unwrap(),
        "--sweep",
        r.join("datasets/sweep.json").to_str().unwrap(),
        "--random",
        "8",
        "--robust",
        "6",
        "--build-dir",
        build.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let cases = v["cases"].as_array().unwrap();
    let names: Vec<&str> = cases.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["thesis-15deg", "case-1", "case-2"]);
    assert_eq!(cases[1]["init"]["phi"], 30.0);
    assert_eq!(cases[2]["init"]["theta"], -60.0);
    for c in cases {
        for run in [
            "pd",
            "tuned-pd",
            "anfis-imitation",
            "anfis",
            "c-eval",
            "c-lut",
            "rust-eval",
            "rust-lut",
        ] {
            let m = &c["runs"][run];
            for axis in ["z", "phi", "theta", "psi"] {
                for key in [
                    "settling_time",
                    "overshoot_pct",
                    "rise_time",
                    "max_abs_error",
                    "iae",
                    "itae",
                ] {
                    assert!(
                        m[axis].get(key).is_some(),
                        "{}: {run}.{axis}.{key}",
                        c["name"]
                    );
                }
            }
            for key in ["pwm_min", "pwm_max", "saturated_s"] {
                assert!(m[key].is_number(), "{run}.{key}");
            }
            assert!(
                m["pwm_min"].as_f64().unwrap() >= 1000.0
                    && m["pwm_max"].as_f64().unwrap() <= 2000.0
            );
        }
    }
    for k in ["c-eval", "c-lut", "rust-eval", "rust-lut"] {
        assert!(v["fidelity"][k].is_number(), "fidelity.{k}");
    }
    // The generated eval code flies the ANFIS flight to within 1e-3 (issue: the goal).
    assert!(v["fidelity"]["c-eval"].as_f64().unwrap() <= 1e-3);
    assert!(v["fidelity"]["rust-eval"].as_f64().unwrap() <= 1e-3);
    assert_eq!(v["random"]["n"], 8);
    let controllers = [
        "pd",
        "best-fixed-pd",
        "tuned-pd",
        "anfis-imitation",
        "anfis",
    ];
    assert_eq!(
        v["random"]["mean_itae"].as_object().unwrap().len(),
        controllers.len()
    );
    let rb = &v["robust"];
    assert_eq!(rb["n"], 6);
    for k in [
        "mass",
        "inertia",
        "thrust_coeff",
        "motor_time_constant_s",
        "noise_z_m",
        "noise_angle_rad",
    ] {
        assert!(
            !rb["perturbations"][k].is_null(),
            "robust.perturbations.{k}"
        );
    }
    for k in controllers {
        assert!(v["random"]["mean_itae"][k].is_number(), "mean_itae.{k}");
        let rate = rb["success_rate"][k].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&rate), "robust.success_rate.{k}");
        let (mean, worst) = (
            rb["mean_itae"][k].as_f64().unwrap(),
            rb["worst_itae"][k].as_f64().unwrap(),
        );
        assert!(mean > 0.0 && worst >= mean, "robust.{k}: {mean} {worst}");
    }
    // The thesis PD regulates too slowly to settle by 10 s: it fails every robust flight,
    // and the tuned controllers fly them well enough to succeed on most.
    assert_eq!(rb["success_rate"]["pd"], 0.0);
    assert!(rb["success_rate"]["anfis"].as_f64().unwrap() >= 0.5);
    // The thesis's headline claims, measured on the committed defaults.
    let c = &v["claims"];
    assert_eq!(c["case1_z_settling"]["met"], true, "{c}");
    assert_eq!(c["case1_phi_settling"]["met"], true, "{c}");
    assert_eq!(c["case2_max_abs_ez"]["met"], true, "{c}");
    assert_eq!(c["within_pwm_limits"], true);
    assert_eq!(c["c_eval_fidelity"]["met"], true);
    assert!(v["failures"].as_array().unwrap().is_empty());
}

#[test]
fn verify_bad_input_exits_2() {
    let dir = tmpdir("verify-bad");
    let o = anfis(&[
        "verify",
        "--models",
        dir.join("missing").to_str().unwrap(),
        "--random",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("altitude.json"));
    // A three-input "altitude" model cannot be an (e, de) controller.
    let models = dir.join("models");
    std::fs::create_dir_all(&models).unwrap();
    let o = anfis(&[
        "export",
        "--model",
        root().join("tests/data/mixed.fis").to_str().unwrap(),
        "--format",
        "json",
        "--out",
        models.join("altitude.json").to_str().unwrap(),
    ]);
    assert!(o.status.success());
    std::fs::copy(
        root().join("datasets/models/attitude.json"),
        models.join("attitude.json"),
    )
    .unwrap();
    let o = anfis(&[
        "verify",
        "--models",
        models.to_str().unwrap(),
        "--sweep",
        root().join("datasets/sweep.json").to_str().unwrap(),
        "--random",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("three") || e.contains("3 inputs"), "{e}");
}
