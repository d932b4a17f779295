//! `--structure auto`, the default: MATLAB's grid kept where sound (byte for byte what
//! `--structure grid` writes on the thesis data), a structure chosen by held-out error
//! elsewhere (the real PX4 logs, many inputs), the warning when a model loses to a line,
//! and the structure options' errors.

use std::path::Path;

use crate::support::{anfis, root, tmpdir};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn train(args: &[&str]) -> (serde_json::Value, String) {
    let mut all = vec!["train", "--json"];
    all.extend_from_slice(args);
    let o = anfis(&all);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    (serde_json::from_slice(&o.stdout).unwrap(), err)
}

fn read_json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// Rows of a seeded function of `n` inputs, as a CSV.
fn csv(path: &Path, rows: usize, n: usize, f: impl Fn(&[f64]) -> f64) {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut text: String = (1..=n).map(|i| format!("x{i},")).collect::<String>() + "y\n";
    for _ in 0..rows {
        let x: Vec<f64> = (0..n).map(|_| next()).collect();
        let y = f(&x);
        for v in &x {
            text += &format!("{v},");
        }
        text += &format!("{y}\n");
    }
    std::fs::write(path, text).unwrap();
}

#[test]
fn matlabs_grid_is_kept_on_the_thesis_data_byte_for_byte() {
    let dir = tmpdir("auto-thesis");
    let data = root().join("datasets/altitude.csv");
    let (auto_out, grid_out) = (dir.join("auto.json"), dir.join("grid.json"));
    let (v, _) = train(&[
        "--data",
        s(&data),
        "--epochs",
        "2",
        "--name",
        "m",
        "--out",
        s(&auto_out),
    ]);
    train(&[
        "--data",
        s(&data),
        "--epochs",
        "2",
        "--name",
        "m",
        "--structure",
        "grid",
        "--mfs",
        "5",
        "--out",
        s(&grid_out),
    ]);
    assert_eq!(
        std::fs::read(&auto_out).unwrap(),
        std::fs::read(&grid_out).unwrap()
    );
    assert_eq!(v["structure"]["requested"], "auto");
    assert_eq!(v["structure"]["chosen"]["mfs"], serde_json::json!([5, 5]));
    assert!(v["structure"]["why"].as_str().unwrap().contains("kept"));
    assert!(read_json(&auto_out)["provenance"]
        .get("structure")
        .is_none());
    // The PD's output is linear in (e, ė): the line wins on the training rows, and the
    // user is told so (the provenance keeps held-out comparisons only).
    assert_eq!(v["linear"]["on"], "training");
}

/// R² of `model` on the CSV `check` (inputs, then the target).
fn r2(model: &Path, check: &Path, dir: &Path) -> f64 {
    let text = std::fs::read_to_string(check).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let n = header.len() - 1;
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let input = dir.join("inputs.csv");
    let mut t = header[..n].join(",") + "\n";
    for r in &rows {
        t += &(r[..n]
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(",")
            + "\n");
    }
    std::fs::write(&input, t).unwrap();
    let o = anfis(&["eval", "--model", s(model), "--input", s(&input)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let pred: Vec<f64> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .skip(1)
        .map(|l| l.parse().unwrap())
        .collect();
    let y: Vec<f64> = rows.iter().map(|r| r[n]).collect();
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let ss: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let res: f64 = y.iter().zip(&pred).map(|(a, b)| (a - b).powi(2)).sum();
    1.0 - res / ss
}

#[test]
fn the_default_generalizes_on_every_axis_of_the_real_px4_logs() {
    let dir = tmpdir("auto-logs");
    for name in ["battery_brownout", "gps_interference", "ekf_failure"] {
        let log = root().join(format!("../shared/data/logs/px4/{name}.ulg"));
        let out = dir.join(name);
        // A split of this test's own (the issue measured 0.65).
        let o = anfis(&[
            "collect",
            "--from-log",
            s(&log),
            "--loop",
            "rate",
            "--split",
            "0.6",
            "--out-dir",
            s(&out),
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        for axis in ["roll", "pitch", "yaw"] {
            let train_csv = out.join(format!("rate_{axis}.train.csv"));
            let check = out.join(format!("rate_{axis}.check.csv"));
            let model = out.join(format!("{axis}.json"));
            // No --mfs, no --structure, no --validation: cross-validation chooses.
            let (v, err) = train(&["--data", s(&train_csv), "--out", s(&model)]);
            assert_eq!(
                v["structure"]["held_out"], "cross_validation",
                "{name} {axis}"
            );
            assert_eq!(v["structure"]["folds"], 5);
            let chosen = &v["structure"]["chosen"];
            assert!(chosen["unknowns"].as_u64() <= v["structure"]["unknown_bound"].as_u64());
            let prov = &read_json(&model)["provenance"];
            assert_eq!(prov["structure"]["chosen"], *chosen);
            let got = r2(&model, &check, &out);
            let lin = crate::flightlog::linear_r2(&train_csv, &check);
            let warned = err.contains("warning:");
            assert!(got >= 0.9, "{name} {axis}: held-out R² {got} ({chosen})");
            assert!(
                got >= lin - 0.02 || warned,
                "{name} {axis}: {got} vs linear {lin}"
            );
        }
    }
}

#[test]
fn many_inputs_train_by_default_within_the_rows_bound() {
    let dir = tmpdir("auto-many");
    let data = dir.join("ten.csv");
    csv(&data, 300, 10, |x| {
        x.iter()
            .enumerate()
            .map(|(i, v)| (i as f64 + 1.0) * v)
            .sum::<f64>()
            + (3.0 * x[0]).sin()
    });
    let out = dir.join("m.json");
    let (v, err) = train(&["--data", s(&data), "--out", s(&out)]);
    let st = &v["structure"];
    assert!(st["unknown_bound"].as_u64().unwrap() >= 11);
    assert!(st["chosen"]["unknowns"].as_u64() <= st["unknown_bound"].as_u64());
    // Every candidate is listed, compared or skipped with a reason; the 5-MF grid of ten
    // inputs is skipped for its size, never built.
    let cands = st["candidates"].as_array().unwrap();
    assert!(cands.iter().any(|c| c["structure"] == "one_rule"));
    assert!(cands
        .iter()
        .all(|c| c.get("held_out_rmse").is_some() || c.get("skipped").is_some()));
    assert!(
        v["linear"]["rmse"].as_f64().unwrap()
            <= v["linear"]["linear_rmse"].as_f64().unwrap() * 1.000001
            || err.contains("warning:")
    );
    // Not quiet, not --json: the choice is one line on stderr.
    let o = anfis(&["train", "--data", s(&data), "--out", s(&out)]);
    let text = String::from_utf8_lossy(&o.stderr);
    assert!(
        text.contains("structure: ") && text.contains("5-fold"),
        "{text}"
    );
}

#[test]
fn a_model_worse_than_a_line_on_held_out_rows_warns_and_is_recorded() {
    let dir = tmpdir("auto-warn");
    let (tr, ck) = (dir.join("train.csv"), dir.join("check.csv"));
    let line = |x: &[f64]| 2.0 * x[0] - x[1] + 0.5;
    csv(&tr, 60, 2, line);
    csv(&ck, 400, 2, |x| line(&[1.5 * x[0], 1.5 * x[1]]));
    let out = dir.join("m.json");
    let (v, err) = train(&[
        "--data",
        s(&tr),
        "--validation",
        s(&ck),
        "--structure",
        "grid",
        "--mfs",
        "6",
        "--out",
        s(&out),
    ]);
    assert!(
        err.contains("warning:") && err.contains("linear fit"),
        "{err}"
    );
    let l = &v["linear"];
    assert_eq!(l["on"], "validation");
    assert!(l["rmse"].as_f64().unwrap() > l["linear_rmse"].as_f64().unwrap());
    assert_eq!(read_json(&out)["provenance"]["linear"], *l);
    // The default on the same rows: not worse than the line, so no warning.
    let (v, err) = train(&["--data", s(&tr), "--validation", s(&ck), "--out", s(&out)]);
    assert!(!err.contains("warning:"), "{err}");
    assert_eq!(v["structure"]["held_out"], "validation");
}

#[test]
fn structure_options_are_checked_by_flag() {
    let dir = tmpdir("auto-flags");
    let data = dir.join("d.csv");
    csv(&data, 50, 2, |x| x[0] * x[1]);
    let out = dir.join("m.json");
    for (args, flag) in [
        (vec!["--structure", "fcm"], "--clusters"),
        (vec!["--structure", "subclust", "--radius", "2"], "--radius"),
        (vec!["--radius", "0.5"], "--radius"),
        (vec!["--structure", "subclust", "--mfs", "3"], "--mfs"),
        (vec!["--structure", "fcm", "--clusters", "1"], "--clusters"),
    ] {
        let mut all = vec!["train", "--data", s(&data), "--out", s(&out)];
        all.extend(args.iter().copied());
        let o = anfis(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
        assert!(!out.exists());
    }
}
