//! `anfis tune`: determinism whatever the thread count, the tuned controllers stay usable
//! by every other command, and bad input exits 2 naming the field.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::support::*;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The committed tuning configuration, cut to a few short flights and generations.
fn tiny_config(dir: &Path, edit: impl FnOnce(&mut serde_json::Value)) -> PathBuf {
    let text = std::fs::read_to_string(root().join("datasets/tune.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["flights"] = 4.into();
    v["vertex_flights"] = 2.into();
    v["duration"] = 3.0.into();
    v["rounds"] = serde_json::json!({"validation_flights": 4, "add_worst": 1, "extra": 0});
    v["pd_search"] = serde_json::json!({"generations": 3, "sigma": 0.3, "population": 6});
    v["anfis_scale_search"] = serde_json::json!({"generations": 2, "sigma": 0.3, "population": 6});
    v["anfis_search"] = serde_json::json!({"generations": 2, "sigma": 0.05, "population": 6});
    edit(&mut v);
    let path = dir.join("tune.json");
    std::fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    path
}

/// The imitation models as a models directory (what the pipeline tunes).
fn imitation_models(dir: &Path) -> PathBuf {
    let m = dir.join("imitation");
    std::fs::create_dir_all(&m).unwrap();
    for (from, to) in [
        ("altitude-imitation.json", "altitude.json"),
        ("attitude-imitation.json", "attitude.json"),
    ] {
        std::fs::copy(root().join("datasets/models").join(from), m.join(to)).unwrap();
    }
    m
}

fn tune(controller: &str, models: &Path, config: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "tune",
        "--controller",
        controller,
        "--models",
        s(models),
        "--config",
        s(config),
        "--out-dir",
        s(out),
        "--quiet",
    ];
    args.extend_from_slice(extra);
    anfis(&args)
}

/// `anfis` pinned to one CPU (so it runs one worker thread), when taskset is there.
fn tune_on_one_cpu(args: &[&str]) -> Option<Output> {
    Command::new("taskset")
        .args(["-c", "0", env!("CARGO_BIN_EXE_anfis")])
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.code() != Some(127))
}

#[test]
fn tuning_is_deterministic_whatever_the_thread_count() {
    let dir = tmpdir("tune-det");
    let cfg = tiny_config(&dir, |_| {});
    let models = imitation_models(&dir);
    for controller in ["pd", "anfis"] {
        let (a, b) = (
            dir.join(format!("{controller}-a")),
            dir.join(format!("{controller}-b")),
        );
        let o = tune(controller, &models, &cfg, &a, &[]);
        assert!(o.status.success(), "{}", err(&o));
        let args = [
            "tune",
            "--controller",
            controller,
            "--models",
            s(&models),
            "--config",
            s(&cfg),
            "--out-dir",
            s(&b),
            "--quiet",
        ];
        let o = tune_on_one_cpu(&args).unwrap_or_else(|| anfis(&args));
        assert!(o.status.success(), "{}", err(&o));
        let mut names: Vec<_> = std::fs::read_dir(&a)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        assert!(names.len() >= 2, "{names:?}");
        for n in names {
            let (x, y) = (
                std::fs::read(a.join(&n)).unwrap(),
                std::fs::read(b.join(&n)).unwrap(),
            );
            assert!(x == y, "{controller}: {n:?} differs between runs");
        }
    }
}

#[test]
fn tuned_controllers_work_with_every_command() {
    let dir = tmpdir("tune-use");
    let cfg = tiny_config(&dir, |_| {});
    let models = imitation_models(&dir);
    let out = dir.join("tuned");
    let o = tune("anfis", &models, &cfg, &out, &["--json"]);
    assert!(o.status.success(), "{}", err(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["generations"], 4, "{v}");
    assert_eq!(v["rounds"], 2, "{v}");
    // 4 drawn + 2 on vertex airframes, then the first validation's worst flight.
    assert_eq!(v["training_flights"], 7, "{v}");
    let run = anfis_study::tune::files::RunFile::load(&out.join("tune-anfis.json")).unwrap();
    assert_eq!(run.rounds.len(), 2);
    assert_eq!(run.rounds[1].joined.len(), 1);
    assert!(
        run.rounds[1].joined[0].starts_with("validation0"),
        "{:?}",
        run.rounds[1].joined
    );
    for r in &run.rounds {
        // Each round starts from the previous best, which CMA-ES never loses.
        assert!(r.best_cost <= r.start_cost, "{r:?}");
        assert_eq!(r.validation_flights, 4);
    }
    assert_eq!(run.best_cost, run.rounds[1].best_cost);
    let att = out.join("attitude.json");
    let alt = out.join("altitude.json");
    // Monotone by construction, whatever the optimizer did.
    for f in [&alt, &att] {
        let fis = anfis::format::read_model(f).unwrap().fis;
        let m = anfis_study::surface::monotonicity(&fis);
        assert_eq!(m.share, 1.0, "{}: {m:?}", f.display());
    }
    let m = anfis::format::read_model(&att).unwrap();
    let p = m.provenance.as_ref().unwrap();
    assert!(p.axis_gains.is_some() && p.tuning.is_some());
    assert!(anfis::format::read_model(&alt)
        .unwrap()
        .provenance
        .unwrap()
        .integral
        .is_some());

    // codegen, eval and .fis export need the loop for the per-axis model …
    let csv = dir.join("in.csv");
    std::fs::write(&csv, "e,de\n0.1,0.0\n-0.2,0.5\n").unwrap();
    for args in [
        vec![
            "codegen",
            "--model",
            s(&att),
            "--lang",
            "c",
            "--variant",
            "eval",
            "--out-dir",
            s(&dir),
        ],
        vec!["eval", "--model", s(&att), "--input", s(&csv)],
        vec![
            "export",
            "--model",
            s(&att),
            "--format",
            "fis",
            "--out",
            s(&dir.join("x.fis")),
        ],
    ] {
        let o = anfis(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(err(&o).contains("--axis"), "{args:?}: {}", err(&o));
    }
    assert!(!dir.join("x.fis").exists());
    // … and with it give the same system three ways.
    let o = anfis(&[
        "eval",
        "--model",
        s(&att),
        "--input",
        s(&csv),
        "--axis",
        "theta",
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let fis = dir.join("theta.fis");
    let o = anfis(&[
        "export",
        "--model",
        s(&att),
        "--format",
        "fis",
        "--out",
        s(&fis),
        "--axis",
        "theta",
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let o2 = anfis(&["eval", "--model", s(&fis), "--input", s(&csv)]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(
        String::from_utf8_lossy(&o2.stdout),
        String::from_utf8_lossy(
            &anfis(&[
                "eval",
                "--model",
                s(&att),
                "--input",
                s(&csv),
                "--axis",
                "theta"
            ])
            .stdout
        )
    );
    for lang in ["c", "rust"] {
        let o = anfis(&[
            "codegen",
            "--model",
            s(&alt),
            "--lang",
            lang,
            "--variant",
            "eval",
            "--controller",
            "--out-dir",
            s(&dir.join(lang)),
        ]);
        assert!(o.status.success(), "{}", err(&o));
    }
    let c_text: String = std::fs::read_dir(dir.join("c"))
        .unwrap()
        .map(|e| std::fs::read_to_string(e.unwrap().path()).unwrap())
        .collect();
    assert!(
        c_text.contains("integral action"),
        "the generated step carries the integral"
    );

    // The tuned PID is a gains file `simulate --gains` flies.
    let pd = dir.join("pd");
    let o = tune("pd", &models, &cfg, &pd, &[]);
    assert!(o.status.success(), "{}", err(&o));
    let o = anfis(&[
        "simulate",
        "--controller",
        "pd",
        "--gains",
        s(&pd.join("pd-tuned.json")),
        "--init",
        "z=1,phi=10",
        "--json",
    ]);
    assert!(o.status.success(), "{}", err(&o));
}

#[test]
fn bad_tuning_input_exits_2_naming_the_field_and_writes_nothing() {
    let dir = tmpdir("tune-bad");
    let models = imitation_models(&dir);
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "unknown key",
            Box::new(|v| v["flihgts"] = 3.into()),
            "flihgts",
        ),
        (
            "unknown nested key",
            Box::new(|v| v["set"]["perturbations"]["masss"] = 0.1.into()),
            "masss",
        ),
        (
            "no flights",
            Box::new(|v| {
                v["flights"] = 0.into();
                v["vertex_flights"] = 0.into();
            }),
            "flights",
        ),
        (
            "reversed range",
            Box::new(|v| {
                v["set"]["perturbations"]["motor_time_constant_s"] = serde_json::json!([0.03, 0.0])
            }),
            "motor_time_constant_s",
        ),
        (
            "mass perturbation of 100 %",
            Box::new(|v| v["set"]["perturbations"]["mass"] = 1.0.into()),
            "mass",
        ),
        (
            "negative sigma",
            Box::new(|v| v["pd_search"]["sigma"] = (-0.1).into()),
            "pd_search.sigma",
        ),
        (
            "more flights to add than a validation draw holds",
            Box::new(|v| v["rounds"]["add_worst"] = 5.into()),
            "rounds.add_worst",
        ),
        (
            "CVaR share beyond 1",
            Box::new(|v| v["cost"]["cvar_fraction"] = 1.5.into()),
            "cost.cvar_fraction",
        ),
        (
            "the old divergence penalty",
            Box::new(|v| v["cost"]["divergence_penalty"] = 1.0.into()),
            "divergence_penalty",
        ),
        (
            "integral limit beyond m·g",
            Box::new(|v| v["z_integral_limit"] = 2.0.into()),
            "z_integral_limit",
        ),
    ];
    for (what, edit, field) in cases {
        let sub = dir.join(what.replace(' ', "-"));
        std::fs::create_dir_all(&sub).unwrap();
        let cfg = tiny_config(&sub, edit);
        let out = sub.join("out");
        let o = tune("pd", &models, &cfg, &out, &[]);
        assert_eq!(o.status.code(), Some(2), "{what}: {}", err(&o));
        let e = err(&o);
        assert!(e.contains(field) && e.contains("tune.json"), "{what}: {e}");
        assert!(
            !out.join("pd-tuned.json").exists(),
            "{what}: wrote a result"
        );
    }
    let cfg = tiny_config(&dir, |_| {});
    for budget in ["0", "-1", "nan"] {
        let o = tune("pd", &models, &cfg, &dir.join("b"), &["--budget-s", budget]);
        assert_eq!(o.status.code(), Some(2), "budget {budget}");
        assert!(err(&o).contains("--budget-s"), "{}", err(&o));
    }
    // A three-input "altitude" model cannot be tuned as an (e, ė) controller.
    let wrong = dir.join("wrong");
    std::fs::create_dir_all(&wrong).unwrap();
    let o = anfis(&[
        "export",
        "--model",
        s(&root().join("tests/data/mixed.fis")),
        "--format",
        "json",
        "--out",
        s(&wrong.join("altitude.json")),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    std::fs::copy(models.join("attitude.json"), wrong.join("attitude.json")).unwrap();
    let out = dir.join("wrong-out");
    let o = tune("anfis", &wrong, &cfg, &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("altitude.json"), "{}", err(&o));
    assert!(!out.exists() || std::fs::read_dir(&out).unwrap().next().is_none());
}
