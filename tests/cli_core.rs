//! `train`, `eval`, `export` end to end, MATLAB .fis interop and bad input.

use std::path::{Path, PathBuf};

use crate::support::{anfis, png_size, svg_size, tmpdir};
use std::process::Output;

use anfis::fis::{Connective, Evaluator};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn write_sinc(path: &Path, n: usize, offset: f64) {
    let mut t = String::from("x,y,z\n");
    for i in 0..n {
        for j in 0..n {
            let a = -10.0 + 20.0 * i as f64 / (n - 1) as f64 + offset;
            let b = -10.0 + 20.0 * j as f64 / (n - 1) as f64 - offset;
            let sinc = |v: f64| if v == 0.0 { 1.0 } else { v.sin() / v };
            t.push_str(&format!("{a:?},{b:?},{:?}\n", sinc(a) * sinc(b)));
        }
    }
    std::fs::write(path, t).unwrap();
}

#[test]
fn mixed_matlab_fis_evaluates_with_evalfis_semantics() {
    let fis = anfis::format::read_fis(&data("mixed.fis")).unwrap();
    assert_eq!(fis.rules[0].connective, Connective::Or);
    assert_eq!(fis.rules[0].antecedent, vec![1, -1, 0]);
    // x = (5, 5, 0) by hand: rule 1 OR(max) of poor(5) = e^{−(5/1.5)²/2} and NOT rancid(5) = 1 → 1;
    // rule 2 min(gauss2 = 1, pimf(5) = 1, trimf(0) = 1)·0.8 = 0.8; rule 3 min(sig(5), smf(5) = 0) = 0;
    // rule 4 0.5·dsig(0) = 0.5·|σ(−2) − σ(−9)|.
    let x = [5.0, 5.0, 0.0];
    let sig = |a: f64, c: f64, v: f64| 1.0 / (1.0 + (-a * (v - c)).exp());
    let w4 = 0.5 * (sig(10.0, 0.2, 0.0) - sig(10.0, 0.9, 0.0)).abs();
    let z2 = 1.0 * 5.0 + 0.5 * 5.0 + 2.0 * 0.0 + 10.0;
    let want = (1.0 * 5.0 + 0.8 * z2 + w4 * 25.0) / (1.0 + 0.8 + w4);
    assert!(
        (fis.eval(&x) - want).abs() < 1e-12,
        "{} vs {want}",
        fis.eval(&x)
    );
}

#[test]
fn fis_round_trip_is_identical() {
    let dir = tmpdir("roundtrip");
    let a = dir.join("a.fis");
    let j = dir.join("a.json");
    let b = dir.join("b.fis");
    assert!(anfis(&[
        "export",
        "--model",
        s(&data("mixed.fis")),
        "--format",
        "fis",
        "--out",
        s(&a)
    ])
    .status
    .success());
    assert!(anfis(&[
        "export",
        "--model",
        s(&a),
        "--format",
        "json",
        "--out",
        s(&j)
    ])
    .status
    .success());
    assert!(anfis(&[
        "export",
        "--model",
        s(&j),
        "--format",
        "fis",
        "--out",
        s(&b)
    ])
    .status
    .success());
    let (fa, fb) = (
        anfis::format::read_fis(&a).unwrap(),
        anfis::format::read_fis(&b).unwrap(),
    );
    assert_eq!(fa, fb);
    assert_eq!(fa, anfis::format::read_fis(&data("mixed.fis")).unwrap());
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn eval_writes_round_trip_values() {
    let dir = tmpdir("eval");
    let out = dir.join("y.csv");
    let o = anfis(&[
        "eval",
        "--model",
        s(&data("mixed.fis")),
        "--input",
        s(&data("mixed_inputs.csv")),
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("tip"));
    let fis = anfis::format::read_fis(&data("mixed.fis")).unwrap();
    let inputs = anfis::io::csvfmt::read_table(&data("mixed_inputs.csv")).unwrap();
    let mut ev = Evaluator::new(&fis);
    for (i, l) in lines.enumerate() {
        let v: f64 = l.parse().unwrap();
        assert_eq!(v, ev.eval(inputs.row(i)), "row {i}");
    }
    // stdout when --out is absent.
    let o = anfis(&[
        "eval",
        "--model",
        s(&data("mixed.fis")),
        "--input",
        s(&data("mixed_inputs.csv")),
    ]);
    assert_eq!(String::from_utf8(o.stdout).unwrap(), text);
}

#[test]
fn train_json_and_determinism() {
    let dir = tmpdir("train");
    let d = dir.join("train.csv");
    let c = dir.join("check.csv");
    write_sinc(&d, 15, 0.0);
    write_sinc(&c, 11, 0.3);
    let (m1, m2) = (dir.join("m1.json"), dir.join("m2.json"));
    let o = anfis(&[
        "train",
        "--data",
        s(&d),
        "--validation",
        s(&c),
        "--epochs",
        "12",
        // MATLAB's sinc example: its grid of 5 MFs asked for (225 rows are too few for
        // `auto` to keep it).
        "--structure",
        "grid",
        "--out",
        s(&m1),
        "--json",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let epochs = v["epochs"].as_array().unwrap();
    assert_eq!(epochs.len(), 12);
    for (k, e) in epochs.iter().enumerate() {
        assert_eq!(e["epoch"].as_u64(), Some(k as u64 + 1));
        for key in ["train_rmse", "validation_rmse", "step_size"] {
            assert!(e[key].is_f64(), "{key}");
        }
    }
    let best = v["best_epoch"].as_u64().unwrap() as usize;
    let min_val = epochs
        .iter()
        .map(|e| e["validation_rmse"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(v["best_validation_rmse"].as_f64(), Some(min_val));
    assert_eq!(epochs[best - 1]["validation_rmse"].as_f64(), Some(min_val));
    assert_eq!(v["model"].as_str(), Some(s(&m1)));
    let o = anfis(&[
        "train",
        "--data",
        s(&d),
        "--validation",
        s(&c),
        "--epochs",
        "12",
        // MATLAB's sinc example: its grid of 5 MFs asked for (225 rows are too few for
        // `auto` to keep it).
        "--structure",
        "grid",
        "--out",
        s(&m2),
        "--quiet",
        "--name",
        "m1",
    ]);
    assert!(o.status.success());
    // Same data and options give the same model; only the recorded output path may differ.
    let strip = |p: &Path| std::fs::read_to_string(p).unwrap();
    assert_eq!(strip(&m1), strip(&m2));
    let model: serde_json::Value = serde_json::from_str(&strip(&m1)).unwrap();
    assert_eq!(model["format"], "anfis-model");
    assert_eq!(model["version"], 1);
    assert_eq!(model["inputs"][0]["mfs"].as_array().unwrap().len(), 5);
    assert_eq!(model["rules"].as_array().unwrap().len(), 25);
    assert_eq!(
        model["provenance"]["data"]["sha256"]
            .as_str()
            .unwrap()
            .len(),
        64
    );
    // The model loads and evaluates; its recorded training RMSE is reproduced by `eval`.
    let fis = anfis::format::read_fis(&m1).unwrap();
    let train = anfis::train::Dataset::read(&d).unwrap();
    let mut ev = Evaluator::new(&fis);
    let rmse = ((0..train.rows())
        .map(|j| (train.y[j] - ev.eval(train.row(j))).powi(2))
        .sum::<f64>()
        / train.rows() as f64)
        .sqrt();
    assert!((rmse - v["best_train_rmse"].as_f64().unwrap()).abs() < 1e-12);
}

#[test]
fn train_plots_are_matlabs_views_of_the_model() {
    let dir = tmpdir("train-plots");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (d, c) = (dir.join("train.csv"), dir.join("check.csv"));
    write_sinc(&d, 9, 0.0);
    write_sinc(&c, 7, 0.3);
    let plots = dir.join("plots");
    let train = |format: &str, plots: &Path, out: &Path| {
        anfis(&[
            "train",
            "--data",
            s(&d),
            "--validation",
            s(&c),
            "--epochs",
            "6",
            "--mfs",
            "3",
            "--out",
            s(out),
            "--json",
            "--quiet",
            "--plots",
            s(plots),
            "--plots-format",
            format,
        ])
    };
    let o = train("svg", &plots, &dir.join("sinc.json"));
    assert!(o.status.success(), "{}", err(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let best = v["best_epoch"].as_u64().unwrap();
    let svg = |name: &str| std::fs::read_to_string(plots.join(name)).unwrap();
    let curve = svg("sinc-training.svg");
    for text in [
        "training RMSE",
        "validation RMSE",
        &format!("saved (epoch {best})"),
    ] {
        assert!(curve.contains(text), "{text}");
    }
    // plotmf: one panel per input, each MF named at its peak.
    let mfs = svg("sinc-mfs.svg");
    for text in [
        "input 1 (x)",
        "input 2 (y)",
        "in1mf1",
        "in1mf3",
        "in2mf3",
        "degree of membership",
    ] {
        assert!(mfs.contains(text), "{text}");
    }
    assert!(svg("sinc-surface.svg").contains("sinc: output surface z(x, y)"));
    assert!(svg("sinc-surface3d.svg").starts_with("<svg"));
    let o = train("png", &plots, &dir.join("sinc.json"));
    assert!(o.status.success(), "{}", err(&o));
    for name in [
        "sinc-mfs",
        "sinc-training",
        "sinc-surface",
        "sinc-surface3d",
    ] {
        let png = std::fs::read(plots.join(format!("{name}.png"))).unwrap();
        assert_eq!(
            png_size(&png),
            svg_size(&svg(&format!("{name}.svg"))),
            "{name}"
        );
    }
    // A name with a path in it names the figures inside the directory, never beside it.
    let o = anfis(&[
        "train",
        "--data",
        s(&d),
        "--epochs",
        "1",
        "--name",
        "../evil",
        "--out",
        s(&dir.join("evil.json")),
        "--quiet",
        "--plots",
        s(&plots),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    assert!(plots.join("_evil-mfs.svg").exists() && !dir.join("evil-mfs.svg").exists());
    assert!(svg("_evil-mfs.svg").contains("../evil: membership functions"));
    // A plots directory that is a file is refused before training: no model written.
    let model = dir.join("not-written.json");
    let o = train("svg", &d, &model);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err(&o).contains("train.csv") && !model.exists(),
        "{}",
        err(&o)
    );
}

#[test]
fn per_input_mf_counts_and_types() {
    let dir = tmpdir("perinput");
    let d = dir.join("train.csv");
    write_sinc(&d, 9, 0.0);
    let m = dir.join("m.json");
    let o = anfis(&[
        "train",
        "--data",
        s(&d),
        "--mfs",
        "3,4",
        "--mf-type",
        "gauss,trap",
        "--epochs",
        "2",
        "--out",
        s(&m),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let fis = anfis::format::read_fis(&m).unwrap();
    assert_eq!(fis.inputs[0].mfs.len(), 3);
    assert_eq!(fis.inputs[1].mfs.len(), 4);
    assert_eq!(fis.inputs[1].mfs[0].mf.kind.name(), "trapmf");
    assert_eq!(fis.rules.len(), 12);
}

#[test]
fn bad_data_exits_2_without_a_model() {
    let dir = tmpdir("baddata");
    let cases: &[(&str, &str, &str)] = &[
        ("ragged.csv", "a,b,y\n1,2,3\n4,5\n", ":3"),
        ("text.csv", "a,b,y\n1,2,3\n4,x,6\n", ":3"),
        ("nan.csv", "a,b,y\n1,2,3\n4,NaN,6\n", ":3"),
        ("inf.csv", "a,b,y\n1,2,3\n4,inf,6\n", ":3"),
        ("onecol.csv", "y\n1\n2\n", "two columns"),
        ("empty.csv", "a,b,y\n", "no data rows"),
        ("const.csv", "a,b,y\n1,2,3\n1,3,4\n1,5,6\n", "constant"),
    ];
    for (name, text, needle) in cases {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        let out = dir.join(format!("{name}.json"));
        // A constant column cannot be gridded; `auto` trains a structure that can.
        let o = anfis(&[
            "train",
            "--data",
            s(&p),
            "--out",
            s(&out),
            "--quiet",
            "--structure",
            "grid",
        ]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        let e = err(&o);
        assert!(e.contains(name) && e.contains(needle), "{name}: {e}");
        assert!(!out.exists(), "{name}: model written");
    }
    // A failed run must not replace an existing model either.
    let good = dir.join("good.csv");
    write_sinc(&good, 5, 0.0);
    let out = dir.join("keep.json");
    std::fs::write(&out, "previous").unwrap();
    let o = anfis(&[
        "train",
        "--data",
        s(&dir.join("ragged.csv")),
        "--out",
        s(&out),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous");
}

#[test]
fn bad_models_exit_2_naming_file_and_line() {
    let dir = tmpdir("badmodel");
    let base = std::fs::read_to_string(data("mixed.fis")).unwrap();
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "nosys.fis",
            base.replace("[System]", "[Sistem]"),
            "[System]",
        ),
        (
            "norules.fis",
            base.split("[Rules]").next().unwrap().to_string(),
            "[Rules]",
        ),
        (
            "unknownmf.fis",
            base.replace("'gaussmf'", "'wavymf'"),
            ":18",
        ),
        (
            "paramcount.fis",
            base.replace("[1.5 0]", "[1.5 0 2]"),
            ":18",
        ),
        (
            "ruleidx.fis",
            base.replace("3 3 0, 3 (1) : 1", "4 3 0, 3 (1) : 1"),
            "rule 3",
        ),
        (
            "type.fis",
            base.replace("Type='sugeno'", "Type='tsk'"),
            ":3",
        ),
    ];
    for (name, text, needle) in &cases {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        let out = dir.join(format!("{name}.json"));
        let o = anfis(&[
            "export",
            "--model",
            s(&p),
            "--format",
            "json",
            "--out",
            s(&out),
        ]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        let e = err(&o);
        assert!(e.contains(name) && e.contains(needle), "{name}: {e}");
        assert!(!out.exists());
    }
    let m = dir.join("v2.json");
    let good = dir.join("good.json");
    assert!(anfis(&[
        "export",
        "--model",
        s(&data("mixed.fis")),
        "--format",
        "json",
        "--out",
        s(&good)
    ])
    .status
    .success());
    std::fs::write(
        &m,
        std::fs::read_to_string(&good)
            .unwrap()
            .replace("\"version\": 1", "\"version\": 3"),
    )
    .unwrap();
    let o = anfis(&[
        "eval",
        "--model",
        s(&m),
        "--input",
        s(&data("mixed_inputs.csv")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("version 3"), "{}", err(&o));
}

fn data(name: &str) -> PathBuf {
    crate::support::root().join("tests/data").join(name)
}
