//! Exit codes (0 ok, 1 verification failed, 2 bad input or could not run), library
//! fields reported as the flags that set them, and generated code that crashes contained
//! in its host process and reported.

use std::path::{Path, PathBuf};

use crate::support::*;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A copy of generated/c with `edit` applied to one file.
fn sabotaged(tag: &str, file: &str, from: &str, to: &str) -> PathBuf {
    let dir = tmpdir(tag);
    std::fs::create_dir_all(dir.join("c")).unwrap();
    for e in std::fs::read_dir(root().join("generated/c")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, dir.join("c").join(p.file_name().unwrap())).unwrap();
    }
    let path = dir.join("c").join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains(from), "{file} has no `{from}`");
    std::fs::write(&path, text.replace(from, to)).unwrap();
    dir
}

fn verify_c_eval(generated: &Path, build: &Path) -> std::process::Output {
    let r = root();
    anfis(&[
        "verify",
        "--models",
        s(&r.join("datasets/models")),
        "--sweep",
        s(&r.join("datasets/sweep.json")),
        "--generated",
        s(generated),
        "--firmware",
        "c-eval",
        "--random",
        "1",
        "--build-dir",
        s(build),
        "--json",
    ])
}

#[test]
fn generated_code_off_by_one_percent_fails_the_verification_with_exit_1() {
    let gen = sabotaged(
        "sab-gain",
        "attitude_theta_eval.c",
        "outputs[o] /= den[o];",
        "outputs[o] /= den[o] / 1.01f;",
    );
    let o = verify_c_eval(&gen, &gen.join("build"));
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("verification failed") && e.contains("c-eval deviates"),
        "{e}"
    );
    // The report is complete all the same.
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["claims"]["c_eval_fidelity"]["met"], false);
    assert!(v["fidelity"]["c-eval"].as_f64().unwrap() > 1e-3);
}

#[test]
fn a_crash_in_generated_code_is_contained_and_reported() {
    let gen = sabotaged(
        "sab-crash",
        "altitude_eval.c",
        "    in[0] = e;",
        "    if (e < 1.5f) { volatile float *volatile nowhere = 0; *nowhere = e; }\n    in[0] = e;",
    );
    let o = verify_c_eval(&gen, &gen.join("build"));
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for case in v["cases"].as_array().unwrap() {
        // The other controllers flew every case to the end.
        assert!(case["runs"]["pd"]["pwm_max"].is_number());
        assert!(case["runs"]["anfis"]["pwm_max"].is_number());
        assert!(case.get("lost").is_none_or(|d| d.get("anfis").is_none()));
    }
    let why = v["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|c| c["lost"]["c-eval"].as_str())
        .collect::<Vec<_>>();
    assert!(!why.is_empty(), "{}", v["cases"]);
    assert!(
        why.iter().all(|w| w.contains("killed by signal")),
        "{why:?}"
    );
}

#[test]
fn library_fields_are_reported_as_flags_and_config_fields() {
    let dir = tmpdir("fields");
    let data = dir.join("d.csv");
    std::fs::write(&data, "a,b\n0,1\n1,2\n2,0\n").unwrap();
    let out = dir.join("m.json");
    let o = anfis(&[
        "train",
        "--data",
        s(&data),
        "--step-size=-1",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--step-size"));
    let o = anfis(&["train", "--data", s(&data), "--mfs", "1", "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--mfs"));
    assert!(!out.exists());
    let o = anfis(&["simulate", "--controller", "pd", "--init", "theta=95"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--init theta"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // A bad pipeline config is refused before any stage writes.
    let cfg = dir.join("p.json");
    std::fs::copy(
        root().join("tests/data/sweep_small.json"),
        dir.join("sweep_small.json"),
    )
    .unwrap();
    std::fs::write(
        &cfg,
        r#"{"sweep": "sweep_small.json", "train": {"mfs": 1}}"#,
    )
    .unwrap();
    let pout = dir.join("out");
    let o = anfis(&[
        "pipeline",
        "--config",
        s(&cfg),
        "--out-dir",
        s(&pout),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("p.json") && e.contains("train.mfs"), "{e}");
    assert!(!pout.exists());
    std::fs::write(
        &cfg,
        r#"{"sweep": "sweep_small.json", "verify": {"random": 99999999}}"#,
    )
    .unwrap();
    let o = anfis(&[
        "pipeline",
        "--config",
        s(&cfg),
        "--out-dir",
        s(&pout),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("verify.random"));
    let o = anfis(&["verify", "--random", "99999999"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--random"));
}
