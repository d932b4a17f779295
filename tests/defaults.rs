//! The committed defaults are what the committed configs produce: datasets/ byte for byte;
//! datasets/models/ with every parameter within 1e-9 relative (byte for byte on a machine
//! whose SIMD kernels round as the one that made them; another machine's faer kernels may
//! change last digits); generated/ byte for byte, or — when the models differ in last
//! digits — byte for byte but the header line holding the model file's SHA-256.
//! `UPDATE_GOLDEN=1 cargo test --release -p anfis-cli --test tests defaults` rewrites
//! them.

use std::path::Path;

use crate::support::*;

fn files(dir: &Path) -> Vec<String> {
    files_under(dir)
        .iter()
        .map(|p| p.strip_prefix(dir).unwrap().to_string_lossy().into_owned())
        .collect()
}

fn numbers(v: &serde_json::Value, out: &mut Vec<f64>) {
    match v {
        serde_json::Value::Number(n) => out.push(n.as_f64().unwrap()),
        serde_json::Value::Array(a) => a.iter().for_each(|x| numbers(x, out)),
        serde_json::Value::Object(o) => o.values().for_each(|x| numbers(x, out)),
        _ => {}
    }
}

#[test]
fn pipeline_reproduces_the_committed_defaults() {
    let out = tmpdir("defaults");
    let cfg = root().join("datasets/pipeline.json");
    let o = anfis(&[
        "pipeline",
        "--config",
        cfg.to_str().unwrap(),
        "--out-dir",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let update = crate::support::golden::updating();
    let pairs = [
        ("datasets", "datasets"),
        ("models", "datasets/models"),
        ("generated", "generated"),
    ];
    if update {
        for (from, to) in pairs {
            for f in files(&out.join(from)) {
                let dst = root().join(to).join(&f);
                std::fs::create_dir_all(dst.parent().unwrap()).unwrap();
                std::fs::copy(out.join(from).join(&f), dst).unwrap();
            }
        }
        return;
    }
    let mut models_identical = true;
    for (from, to) in pairs {
        let fresh_files = files(&out.join(from));
        assert!(!fresh_files.is_empty());
        for f in fresh_files {
            let fresh = std::fs::read_to_string(out.join(from).join(&f)).unwrap();
            let committed = std::fs::read_to_string(root().join(to).join(&f)).unwrap_or_default();
            if fresh == committed {
                continue;
            }
            if from == "models" {
                // Tolerate last-digit differences from another machine's SIMD kernels.
                let (mut a, mut b) = (Vec::new(), Vec::new());
                numbers(&serde_json::from_str(&fresh).unwrap(), &mut a);
                numbers(&serde_json::from_str(&committed).unwrap(), &mut b);
                assert_eq!(a.len(), b.len(), "{to}/{f}: structure differs");
                for (x, y) in a.iter().zip(&b) {
                    assert!(
                        (x - y).abs() <= 1e-9 * (1.0 + x.abs().max(y.abs())),
                        "{to}/{f}: {x} vs {y}"
                    );
                }
                models_identical = false;
                continue;
            }
            if from == "generated" && !models_identical {
                // The header carries the model's SHA-256, which changes with any last digit.
                let strip = |s: &str| {
                    s.lines()
                        .filter(|l| !l.contains("SHA-256"))
                        .collect::<Vec<_>>()
                        .join("\n")
                };
                if strip(&fresh) == strip(&committed) {
                    continue;
                }
            }
            let line = crate::support::golden::first_difference(&committed, &fresh).map(|d| d.0);
            panic!(
                "{to}/{f} differs from what datasets/pipeline.json produces (first differing line {line:?}); rerun with UPDATE_GOLDEN=1 if intended"
            );
        }
    }
}
