//! `anfis genfis`: subtractive clustering against a case worked by hand, the clustered
//! systems' consequents against the least-squares identity, fuzzy c-means against
//! scikit-fuzzy's `cmeans`, many inputs end to end, and bad options exit 2 naming the
//! flag.

use std::path::{Path, PathBuf};
use std::process::Command;

use anfis::cluster::{subclust, SubclustOptions};
use rand::{Rng, SeedableRng};

use crate::support::*;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn write_csv(path: &Path, header: &str, rows: &[Vec<f64>]) {
    let mut t = format!("{header}\n");
    for r in rows {
        let line: Vec<String> = r.iter().map(|v| format!("{v:?}")).collect();
        t.push_str(&line.join(","));
        t.push('\n');
    }
    std::fs::write(path, t).unwrap();
}

/// Three points in the unit box (bounds given), radius 0.5, so exp(−4‖d/r‖²) =
/// exp(−16 d²). Potentials: P₁ = 1 + e^−0.16 + e^−32, P₂ = 1 + e^−0.16 + e^−28.96,
/// P₃ = 1 + e^−32 + e^−28.96 — P₂ is the largest, by the far point's 2.6e-13. Then
/// (squash 1.25: exp(−10.24 d²)) P₁ ← P₁ − P₂·e^−0.1024 = 0.18027…, P₃ ← P₃ − P₂·e^−18.5344,
/// ratio P₃/P₂ = 0.53992 > 0.5: the second centre. P₁ is left at ratio 0.09733 < 0.15.
#[test]
fn subclust_finds_the_centres_worked_by_hand() {
    let data = [0.0, 0.0, 0.1, 0.0, 1.0, 1.0];
    let mut o = SubclustOptions::matlab(2);
    o.bounds = Some((vec![0.0, 0.0], vec![1.0, 1.0]));
    let c = subclust(&data, 2, &o).unwrap();
    assert_eq!(c.centers, vec![vec![0.1, 0.0], vec![1.0, 1.0]]);
    let sigma = 0.5 / 8f64.sqrt();
    assert!(
        c.sigmas.iter().all(|v| (v - sigma).abs() < 1e-15),
        "{:?}",
        c.sigmas
    );
    // Accept 0.9 puts the second centre (ratio 0.54) in the grey zone, where its distance
    // ‖(0.9, 1)/0.5‖ = 2.69 accepts it; reject 0.05 puts P₁ (ratio 0.097) there too, and
    // its distance 0.1/0.5 = 0.2 (0.2 + 0.097 < 1) rejects it.
    o.accept = 0.9;
    o.reject = 0.05;
    assert_eq!(subclust(&data, 2, &o).unwrap().centers.len(), 2);
    // Reject 0.6 stops before the second centre.
    o.accept = 0.7;
    o.reject = 0.6;
    assert_eq!(
        subclust(&data, 2, &o).unwrap().centers,
        vec![vec![0.1, 0.0]]
    );
}

/// y = a smooth function of d inputs on seeded points.
fn dataset(dir: &Path, d: usize, n: usize, seed: u64) -> PathBuf {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let rows: Vec<Vec<f64>> = (0..n)
        .map(|_| {
            let x: Vec<f64> = (0..d).map(|_| rng.gen_range(-1.0..1.0)).collect();
            let y = x
                .iter()
                .enumerate()
                .map(|(i, v)| (v * (i + 1) as f64).sin())
                .sum::<f64>();
            x.into_iter().chain([y]).collect()
        })
        .collect();
    let header: Vec<String> = (1..=d)
        .map(|i| format!("x{i}"))
        .chain(["y".into()])
        .collect();
    let p = dir.join(format!("d{d}.csv"));
    write_csv(&p, &header.join(","), &rows);
    p
}

#[test]
fn clustered_consequents_solve_the_least_squares_and_ten_inputs_go_end_to_end() {
    let dir = tmpdir("genfis");
    let data = dataset(&dir, 10, 400, 3);
    let model = dir.join("m.json");
    let o = anfis(&[
        "genfis",
        "--data",
        s(&data),
        "--method",
        "subclust",
        "--radii",
        "0.9",
        "--out",
        s(&model),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rules = v["rules"].as_u64().unwrap() as usize;
    assert!(rules >= 2, "{v}");
    let fis = anfis::format::read_fis(&model).unwrap();
    assert_eq!(fis.n_inputs(), 10);
    assert_eq!(fis.rules.len(), rules);
    // Aᵀ(y − Aθ) = 0: the consequents are the least-squares solution on the data.
    let ds = anfis::train::Dataset::read(&data).unwrap();
    let theta: Vec<f64> = fis
        .output()
        .mfs
        .iter()
        .flat_map(|m| m.consequent.params())
        .collect();
    let mut ev = anfis::fis::Evaluator::new(&fis);
    let mut grad = vec![0.0; theta.len()];
    for j in 0..ds.rows() {
        let x = ds.row(j);
        let r = ds.y[j] - ev.eval(x);
        // Rule k's strength: the product of its gaussmf [σ c] on every input.
        let raw: Vec<f64> = (0..rules)
            .map(|k| {
                (0..10)
                    .map(|i| {
                        let p = fis.inputs[i].mfs[k].mf.p;
                        (-(x[i] - p[1]).powi(2) / (2.0 * p[0] * p[0])).exp()
                    })
                    .product()
            })
            .collect();
        let total: f64 = raw.iter().sum();
        let w: Vec<f64> = raw.iter().map(|v| v / total).collect();
        for (k, wk) in w.iter().enumerate() {
            for i in 0..=10 {
                let a = wk * if i < 10 { x[i] } else { 1.0 };
                grad[k * 11 + i] += a * r;
            }
        }
    }
    let worst = grad.iter().fold(0.0f64, |m, g| m.max(g.abs()));
    assert!(
        worst < 1e-8 * ds.rows() as f64,
        "normal equations off by {worst}"
    );
    // It trains, evaluates, exports and generates C.
    let trained = dir.join("t.json");
    let o = anfis(&[
        "train",
        "--data",
        s(&data),
        "--init-model",
        s(&model),
        "--epochs",
        "3",
        "--out",
        s(&trained),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = anfis(&["eval", "--model", s(&trained), "--input", s(&data)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 401);
    for (fmt, ext) in [("fis", "fis"), ("fll", "fll")] {
        let out = dir.join(format!("t.{ext}"));
        let o = anfis(&[
            "export",
            "--model",
            s(&trained),
            "--format",
            fmt,
            "--out",
            s(&out),
        ]);
        assert!(
            o.status.success(),
            "{fmt}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let codegen = |lang: &str, variant: &str| {
        let out = dir.join(format!("{lang}-{variant}"));
        let o = anfis(&[
            "codegen",
            "--model",
            s(&trained),
            "--lang",
            lang,
            "--variant",
            variant,
            "--out-dir",
            s(&out),
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        (v, String::from_utf8_lossy(&o.stderr).into_owned())
    };
    for lang in ["c", "rust"] {
        let (v, _) = codegen(lang, "eval");
        // f32 code against the f64 core over codegen's probe grid of the whole 10-D box,
        // where the linear consequents extrapolate far beyond the output range (83 % of
        // it): 3.9e-4 measured, under a bound of 1e-3 (the golden tests hold the generated
        // code's precision on in-range systems).
        assert!(v["max_abs_error"].as_f64().unwrap() < 1e-3, "{lang}: {v}");
    }
    // A default lookup table over 10 inputs is capped at 2 points per input; it is still
    // written (its header states the error) but the miss is said, not left to --json.
    let (v, err) = codegen("c", "lut");
    assert_eq!(v["table_size"], serde_json::json!(vec![2; 10]));
    let (e, t) = (
        v["max_abs_error"].as_f64().unwrap(),
        v["lut_error_target"].as_f64().unwrap(),
    );
    assert_eq!(
        e > t,
        err.contains("is above its target"),
        "{e} vs {t}: {err}"
    );
}

#[test]
fn fcm_centres_match_scikit_fuzzy_on_separated_clusters() {
    if !python_has("skfuzzy") {
        return;
    }
    let dir = tmpdir("genfis-fcm");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let centres = [[-2.0, 0.0, 1.0], [2.0, 1.0, -1.0], [0.0, 3.0, 2.0]];
    let rows: Vec<Vec<f64>> = (0..300)
        .map(|k| {
            centres[k % 3]
                .iter()
                .map(|c| c + rng.gen_range(-0.3..0.3))
                .collect()
        })
        .collect();
    let data = dir.join("blobs.csv");
    write_csv(&data, "a,b,y", &rows);
    let model = dir.join("fcm.json");
    let o = anfis(&[
        "genfis",
        "--data",
        s(&data),
        "--method",
        "fcm",
        "--clusters",
        "3",
        "--max-iterations",
        "1000",
        "--min-improvement",
        "1e-14",
        "--out",
        s(&model),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let fis = anfis::format::read_fis(&model).unwrap();
    let mut ours: Vec<[f64; 2]> = (0..3)
        .map(|k| [0, 1].map(|i| fis.inputs[i].mfs[k].mf.p[1]))
        .collect();
    let script = format!(
        "import numpy as np, skfuzzy as fuzz\nd = np.loadtxt({:?}, delimiter=',', skiprows=1)\nc, *_ = fuzz.cluster.cmeans(d.T, 3, 2.0, error=1e-12, maxiter=1000, seed=0)\nfor r in c: print(r[0], r[1])\n",
        s(&data)
    );
    let o = Command::new("python3")
        .args(["-c", &script])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut theirs: Vec<[f64; 2]> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1]]
        })
        .collect();
    ours.sort_by(|a, b| a[0].total_cmp(&b[0]));
    theirs.sort_by(|a, b| a[0].total_cmp(&b[0]));
    for (a, b) in ours.iter().zip(&theirs) {
        for i in 0..2 {
            assert!(
                (a[i] - b[i]).abs() < 1e-4,
                "{ours:?} vs scikit-fuzzy {theirs:?}"
            );
        }
    }
}

#[test]
fn bad_genfis_options_exit_2_naming_the_flag_and_write_nothing() {
    let dir = tmpdir("genfis-bad");
    let data = dataset(&dir, 2, 50, 5);
    let constant = dir.join("constant.csv");
    write_csv(
        &constant,
        "a,b,y",
        &(0..10)
            .map(|k| vec![k as f64, 1.0, k as f64])
            .collect::<Vec<_>>(),
    );
    let cases: [(&str, &[&str], &str); 10] = [
        (
            "radius 0",
            &["--method", "subclust", "--radii", "0"],
            "--radii",
        ),
        (
            "radius above 1",
            &["--method", "subclust", "--radii", "1.5"],
            "--radii",
        ),
        (
            "radii count",
            &["--method", "subclust", "--radii", "0.5,0.5"],
            "--radii",
        ),
        (
            "accept below reject",
            &["--method", "subclust", "--accept", "0.1", "--reject", "0.2"],
            "--accept",
        ),
        (
            "bad bounds",
            &["--method", "subclust", "--bounds", "0:1,x"],
            "--bounds",
        ),
        ("fcm without clusters", &["--method", "fcm"], "--clusters"),
        (
            "one cluster",
            &["--method", "fcm", "--clusters", "1"],
            "--clusters",
        ),
        (
            "more clusters than rows",
            &["--method", "fcm", "--clusters", "51"],
            "--clusters",
        ),
        (
            "exponent 1",
            &["--method", "fcm", "--clusters", "2", "--exponent", "1"],
            "--exponent",
        ),
        (
            "grid of one MF",
            &["--method", "grid", "--mfs", "1"],
            "--mfs",
        ),
    ];
    for (what, args, flag) in cases {
        let out = dir.join("m.json");
        let mut a = vec!["genfis", "--data", s(&data), "--out", s(&out)];
        a.extend_from_slice(args);
        let o = anfis(&a);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{what}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(flag), "{what}: {e}");
        assert!(!out.exists(), "{what}: wrote a model");
    }
    let out = dir.join("c.json");
    let o = anfis(&[
        "genfis",
        "--data",
        s(&constant),
        "--method",
        "subclust",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--bounds"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!out.exists());
}
