//! The thesis's flights reproduced: the Simulink-faithful PD (trapezoidal filter, the
//! thesis preset) against an independent implementation's figures, the earlier
//! zero-order-hold flights byte for byte, the trapezoidal PD against the continuous one,
//! both open-loop readings, the bifilar pendulum, and bad input.

use std::path::Path;

use sha2::{Digest, Sha256};

use crate::support::*;

/// (column → values) of a flight CSV.
fn flight(args: &[&str], tag: &str) -> (Vec<String>, Vec<Vec<f64>>, String) {
    let dir = tmpdir(tag);
    let out = dir.join("f.csv");
    let mut a = vec!["simulate"];
    a.extend_from_slice(args);
    a.extend(["--out", out.to_str().unwrap()]);
    let o = anfis(&a);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (
        header,
        rows,
        String::from_utf8_lossy(&o.stdout).into_owned(),
    )
}

fn col(h: &[String], name: &str) -> usize {
    h.iter().position(|c| c == name).unwrap()
}

fn settling(stdout: &str, axis: &str) -> f64 {
    let line = stdout.lines().find(|l| l.starts_with(axis)).unwrap();
    line.split_whitespace().nth(2).unwrap().parse().unwrap()
}

#[test]
fn defaults_reproduce_the_independent_trapezoidal_reading() {
    // An independent implementation of the same equations (RK4, 2 sub-steps, PWM clamp,
    // trapezoidal filter, z = error and φ/θ/ψ = zero) gives (issue "Reproduce the thesis's
    // flights"): 15° case x(20) = 16.2 m, y = −9.0 m, attitude settling 10.5–13.0 s,
    // max 7,361 rpm; Case I z settling 14.3 s, φ 11.9 s, ψ peak 3.9°.
    let (h, rows, out) = flight(
        &["--controller", "pd", "--init", "z=2,phi=15,theta=15,psi=15"],
        "th15",
    );
    let last = rows.last().unwrap();
    assert!(
        (last[col(&h, "x")] - 16.2).abs() < 0.05,
        "x {}",
        last[col(&h, "x")]
    );
    assert!(
        (last[col(&h, "y")] + 9.0).abs() < 0.05,
        "y {}",
        last[col(&h, "y")]
    );
    let w: Vec<usize> = (1..=4).map(|k| col(&h, &format!("w{k}"))).collect();
    let peak = rows
        .iter()
        .flat_map(|r| w.iter().map(|&k| r[k]))
        .fold(0.0, f64::max);
    assert!((peak - 7361.0).abs() < 1.0, "{peak}");
    for axis in ["phi", "theta", "psi"] {
        let s = settling(&out, axis);
        assert!((10.5 - 0.05..=13.0 + 0.05).contains(&s), "{axis} {s}");
    }
    let (h, rows, out) = flight(
        &["--controller", "pd", "--init", "z=2,phi=30,theta=-30,psi=0"],
        "thc1",
    );
    assert!((settling(&out, "z") - 14.3).abs() < 0.05, "{out}");
    assert!((settling(&out, "phi") - 11.9).abs() < 0.05, "{out}");
    let psi = rows
        .iter()
        .map(|r| r[col(&h, "psi")].abs())
        .fold(0.0, f64::max)
        .to_degrees();
    assert!((psi - 3.9).abs() < 0.05, "{psi}");
}

#[test]
fn zoh_with_error_init_reproduces_the_earlier_flights_byte_for_byte() {
    // SHA-256 of `anfis simulate --controller pd --init … --out` written by this project's
    // previous release (commit 323c24a, whose only filter was the zero-order hold with
    // x(0) = e(0)).
    let zoh = |init: &str, out: &std::path::Path| {
        anfis(&[
            "simulate",
            "--controller",
            "pd",
            "--init",
            init,
            "--derivative",
            "zoh",
            "--filter-init",
            "error",
            "--out",
            out.to_str().unwrap(),
        ])
    };
    for (init, sha) in [
        (
            "z=2,phi=15,theta=15,psi=15",
            "2166716ec3b59ff5851c5569718238f1264a1b9ecc2c22e06128dff69a416890",
        ),
        (
            "z=2,phi=30,theta=-30,psi=0",
            "1ff1dc57336cfaf8c83938f791c4831f0e8de7eb65f9f8fc07f6b41296fd3c6f",
        ),
    ] {
        let dir = tmpdir("zoh");
        let out = dir.join("f.csv");
        let o = zoh(init, &out);
        assert!(o.status.success());
        let got = format!("{:x}", Sha256::digest(std::fs::read(&out).unwrap()));
        assert_eq!(got, sha, "{init}");
    }
    // Case II under that reading fell 42.7 m in 20 s; a flight is now lost once the
    // altitude error passes 10 m, so it stops there (the earlier log's SHA no longer
    // applies): exit 1, the log up to the loss, the reason on stderr.
    let dir = tmpdir("zoh-lost");
    let out = dir.join("f.csv");
    let o = zoh("z=0,phi=70,theta=-60,psi=20", &out);
    assert_eq!(o.status.code(), Some(1));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("lost at t = 1.80 s") && e.contains("altitude error"),
        "{e}"
    );
    let log = std::fs::read_to_string(&out).unwrap();
    let last = log.lines().last().unwrap();
    assert_eq!(
        log.lines().count(),
        181,
        "header and the rows up to the loss"
    );
    assert!(last.starts_with("1.79,"), "{last}");
}

#[test]
fn trapezoidal_pd_stays_close_to_the_continuous_one() {
    // Measured: at most 0.137 m in z and 1.03° in the angles (case-2, where the attitude
    // filters start at 0 under 70° of error); the issue's independent check found
    // "within 0.14 m and 1°". Bound: 0.15 m and 1.1°.
    for init in [
        "z=2,phi=15,theta=15,psi=15",
        "z=2,phi=30,theta=-30,psi=0",
        "z=0,phi=70,theta=-60,psi=20",
    ] {
        let (h, d, _) = flight(&["--controller", "pd", "--init", init], "tus");
        let (_, c, _) = flight(
            &[
                "--controller",
                "pd",
                "--init",
                init,
                "--derivative",
                "continuous",
            ],
            "cont",
        );
        assert_eq!(d.len(), c.len());
        let worst = |name: &str| {
            let k = col(&h, name);
            d.iter()
                .zip(&c)
                .map(|(a, b)| (a[k] - b[k]).abs())
                .fold(0.0, f64::max)
        };
        assert!(worst("z") < 0.15, "{init}: z {}", worst("z"));
        for a in ["phi", "theta", "psi"] {
            assert!(
                worst(a).to_degrees() < 1.1,
                "{init}: {a} {}",
                worst(a).to_degrees()
            );
        }
    }
}

#[test]
fn open_loop_readings() {
    // The text's numbers (z ≈ 0.29 m after 0.5 s, φ ≈ 11.7°, θ ≈ 10°, ψ ≈ 10° at the ends
    // of the following 0.5-s stages) come back with 0.5-s stages; the printed 2-s equations
    // tip the vehicle over.
    let (h, rows, _) = flight(&["--open-loop", "--stage-length", "0.5"], "ol05");
    assert_eq!(rows.len(), 201, "four 0.5-s stages at 0.01 s");
    let at = |t: f64, c: &str| rows[(t * 100.0).round() as usize][col(&h, c)];
    assert!((at(0.5, "z") - 0.29).abs() < 0.01);
    assert!((at(1.0, "phi").to_degrees() - 11.7).abs() < 0.1);
    assert!((at(1.5, "theta").to_degrees() - 10.0).abs() < 0.2);
    assert!((at(2.0, "psi").to_degrees() - 10.0).abs() < 0.3);
    let (h, rows, _) = flight(&["--open-loop"], "ol2");
    assert_eq!(rows.len(), 801);
    assert!(
        rows[400][col(&h, "phi")].to_degrees() > 90.0,
        "the printed equations tip it over"
    );
}

#[test]
fn bifilar_identification() {
    let o = anfis(&["identify", "bifilar", "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // I = m·g·T²·d²/(16π²·L) with the thesis's timings; Izz 37 % above its table.
    assert!((v["inertias"]["ixx"]["inertia"].as_f64().unwrap() - 1.5233e-2).abs() < 1e-6);
    assert!(
        (v["inertias"]["izz"]["relative_difference"]
            .as_f64()
            .unwrap()
            - 0.368)
            .abs()
            < 0.005
    );
    let dir = tmpdir("bifilar");
    let f = dir.join("t.json");
    std::fs::write(&f, r#"{"mass": 1.2, "string_length": 0.5, "string_distance": 0.3, "timings": {"x": [10.0], "y": [11.0], "z": [12.0]}}"#).unwrap();
    let o = anfis(&[
        "identify",
        "bifilar",
        "--timings",
        f.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let want = 1.2 * 9.81 * 1.0 * 0.09 / (16.0 * std::f64::consts::PI.powi(2) * 0.5);
    assert!((v["inertias"]["ixx"]["inertia"].as_f64().unwrap() - want).abs() < 1e-12);
    std::fs::write(&f, r#"{"mass": 1.2, "string_length": 0.5, "string_distance": 0.3, "timings": {"x": [10.0], "y": [], "z": [12.0]}}"#).unwrap();
    let o = anfis(&["identify", "bifilar", "--timings", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("timings.y"));
}

#[test]
fn bad_discretization_input_exits_2_naming_the_flag_or_field() {
    for (args, needle) in [
        (
            vec![
                "simulate",
                "--controller",
                "pd",
                "--derivative",
                "trapezium",
            ],
            "--derivative",
        ),
        (
            vec!["simulate", "--controller", "pd", "--filter-init", "w=zero"],
            "--filter-init",
        ),
        (
            vec!["simulate", "--controller", "pd", "--filter-init", "z=maybe"],
            "--filter-init",
        ),
        (
            vec!["simulate", "--open-loop", "--stage-length", "-1"],
            "--stage-length",
        ),
    ] {
        let o = anfis(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(needle),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let dir = tmpdir("badsweep");
    let base = std::fs::read_to_string(root().join("tests/data/sweep_small.json")).unwrap();
    for (key, value, needle) in [
        ("\"filter_init\"", "{\"w\": \"zero\"}", "unknown loop `w`"),
        ("\"derivative\"", "\"trapezium\"", "field `derivative`"),
    ] {
        let cfg = dir.join("s.json");
        std::fs::write(
            &cfg,
            base.replacen("\"seed\"", &format!("{key}: {value},\n  \"seed\""), 1),
        )
        .unwrap();
        let out = dir.join("out");
        let o = anfis(&[
            "collect",
            "--config",
            cfg.to_str().unwrap(),
            "--out-dir",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2));
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains("s.json") && e.contains(needle), "{e}");
        assert!(!Path::new(&out).exists());
    }
}
