//! The flight-side commands end to end: `simulate`, `design`, `collect`, bad input.

use std::path::{Path, PathBuf};

use crate::support::{anfis, png_size, svg_size, tmpdir};
use std::process::Output;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn simulate_writes_the_contract_columns() {
    let dir = tmpdir("sim");
    let out = dir.join("flight.csv");
    let o = anfis(&[
        "simulate",
        "--controller",
        "pd",
        "--init",
        "z=2,phi=15,theta=15,psi=15",
        "--duration",
        "20",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("t,x,y,z,vx,vy,vz,phi,theta,psi,p,q,r,w1,w2,w3,w4"),
        "{header}"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2001);
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[0][3], 2.0);
    assert!((rows[0][7] - 15f64.to_radians()).abs() < 1e-15);
    assert!((rows[2000][0] - 20.0).abs() < 1e-9);
}

#[test]
fn a_lost_flight_writes_its_log_says_why_and_exits_1() {
    let dir = tmpdir("lost");
    let out = dir.join("flight.csv");
    // A pitch inertia 1,700 times too small with a 0.2-s motor lag: the thesis PD overturns
    // the vehicle at once.
    let plant = dir.join("p.toml");
    std::fs::write(&plant, "iyy = 1e-5\nmotor_time_constant = 0.2\n").unwrap();
    let args = [
        "simulate",
        "--controller",
        "pd",
        "--plant",
        plant.to_str().unwrap(),
        "--init",
        "theta=30",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ];
    let o = anfis(&args);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("lost at t = "), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let t = v["lost"]["t"].as_f64().unwrap();
    assert!(
        v["lost"]["reason"].as_str().unwrap().contains("pitch"),
        "{v}"
    );
    // The log runs up to the loss.
    let rows = std::fs::read_to_string(&out).unwrap().lines().count() - 1;
    assert_eq!(rows, v["rows"].as_u64().unwrap() as usize);
    assert!(
        rows >= 1 && (rows as f64 - 1.0) * 0.01 < t + 1e-9,
        "{rows} rows, lost at {t}"
    );
    // A flight that holds: no loss, exit 0, `lost` null.
    let o = anfis(&["simulate", "--controller", "pd", "--init", "z=1", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["lost"].is_null(), "{v}");
}

#[test]
fn perturb_flies_another_airframe_with_the_nominal_controller() {
    let fly = |extra: &[&str]| {
        let mut a = vec!["simulate", "--controller", "pd", "--init", "z=1", "--json"];
        a.extend(extra);
        let o = anfis(&a);
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let nominal = fly(&[]);
    let same = fly(&["--perturb", "mass=1,inertia=1,thrust_coeff=1"]);
    assert_eq!(nominal, same, "unit factors are the nominal airframe");
    // 15 % heavier with the nominal feed-forward: the PD (no integral) settles low, so the
    // altitude's ITAE grows; a lag and noise change the flight again, reproducibly.
    let heavy = fly(&["--perturb", "mass=1.15"]);
    assert!(
        heavy["z"]["itae"].as_f64() > nominal["z"]["itae"].as_f64(),
        "{heavy}"
    );
    let a = fly(&[
        "--perturb",
        "motor_lag=0.03,noise_z=0.005,noise_angle=0.0017,seed=4",
    ]);
    let b = fly(&[
        "--perturb",
        "motor_lag=0.03,noise_z=0.005,noise_angle=0.0017,seed=4",
    ]);
    assert_eq!(a, b);
    assert_ne!(a, nominal);
}

#[test]
fn open_loop_runs_eight_seconds() {
    let dir = tmpdir("open");
    let out = dir.join("open.csv");
    let o = anfis(&["simulate", "--open-loop", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().count(), 802);
    // Stage 1 (thesis): all four motors at ω_e + 2000 sin(πt); at t = 0.5 s that is ω_e + 2000.
    let row: Vec<f64> = text
        .lines()
        .nth(51)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!((row[0] - 0.5).abs() < 1e-12);
    assert!((row[13] - (6657.5 + 2000.0)).abs() < 0.1, "{}", row[13]);
    // Climbs during the first half second (thesis: ascends, then ≈ 0.3 m).
    assert!(row[3] > 0.0);
}

#[test]
fn design_json_reproduces_thesis_figures() {
    let o = anfis(&["design", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["hover_rpm"].as_f64().unwrap() - 6657.5).abs() < 0.05);
    for axis in ["z", "phi", "theta", "psi"] {
        for key in [
            "kp",
            "kd",
            "n",
            "poles",
            "rise_time",
            "settling_time",
            "overshoot_pct",
            "peak",
        ] {
            assert!(
                !v["loops"][axis][key].is_null(),
                "missing loops.{axis}.{key}"
            );
        }
    }
    // Thesis Table "Step response characteristics": rise 1.53 s, settling 12 s,
    // overshoot 12.5 %, peak 1.12 (reported to the precision the thesis prints).
    let z = &v["loops"]["z"];
    assert!((z["rise_time"].as_f64().unwrap() - 1.53).abs() < 0.01);
    assert!((z["settling_time"].as_f64().unwrap() - 12.0).abs() < 0.1);
    assert!((z["overshoot_pct"].as_f64().unwrap() - 12.5).abs() < 0.05);
    assert!((z["peak"].as_f64().unwrap() - 1.12).abs() < 0.005);
}

#[test]
fn design_plots_come_as_svg_or_png_of_one_size() {
    let dir = tmpdir("design-plots");
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    for format in ["svg", "png"] {
        let o = anfis(&["design", "--plots", d, "--plots-format", format]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    for name in ["root-locus-open", "root-locus-pd"] {
        let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
        let png = std::fs::read(dir.join(format!("{name}.png"))).unwrap();
        assert_eq!(png_size(&png), svg_size(&svg), "{name}");
        // Every branch is in the legend, with the axis names.
        for axis in ["z", "phi", "theta", "psi"] {
            assert!(
                svg.contains(&format!("\n{axis}\n</text>")),
                "{name}: {axis}"
            );
        }
    }
    // An unknown format is refused before anything is written.
    let other = dir.join("other");
    let o = anfis(&[
        "design",
        "--plots",
        other.to_str().unwrap(),
        "--plots-format",
        "gif",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--plots-format"), "{}", stderr(&o));
    assert!(!other.exists());
}

#[test]
fn design_from_specs_places_poles() {
    let o = anfis(&[
        "design",
        "--json",
        "--spec",
        "z:wn=1,zeta=0.8",
        "--spec",
        "attitude:ts=4,os=5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let poles = v["loops"]["z"]["poles"].as_array().unwrap();
    assert!(
        poles
            .iter()
            .any(|p| (p[0].as_f64().unwrap() + 0.8).abs() < 1e-9
                && (p[1].as_f64().unwrap().abs() - 0.6).abs() < 1e-9),
        "{poles:?}"
    );
    assert!(v["loops"]["phi"]["kp"].as_f64().unwrap() != 3.08e-3);
}

fn collect(out: &Path, config: &Path) -> Output {
    anfis(&[
        "collect",
        "--config",
        config.to_str().unwrap(),
        "--out-dir",
        out.to_str().unwrap(),
        "--quiet",
    ])
}

#[test]
fn collect_is_deterministic_and_complete() {
    let dir = tmpdir("collect");
    let (a, b) = (dir.join("a"), dir.join("b"));
    let cfg = data("sweep_small.json");
    let o = collect(&a, &cfg);
    assert!(o.status.success(), "{}", stderr(&o));
    // A different thread count must not change a byte.
    let o = anfis(&[
        "collect",
        "--config",
        cfg.to_str().unwrap(),
        "--out-dir",
        b.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["altitude.csv", "attitude.csv", "manifest.json"] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{f} differs between runs");
    }
    let alt = std::fs::read_to_string(a.join("altitude.csv")).unwrap();
    let att = std::fs::read_to_string(a.join("attitude.csv")).unwrap();
    assert_eq!(alt.lines().next(), Some("e,de,u"));
    assert_eq!(att.lines().next(), Some("e,de,u"));
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("manifest.json")).unwrap()).unwrap();
    let kept = m["summary"]["kept"].as_u64().unwrap() as usize;
    assert_eq!(m["summary"]["simulated"].as_u64(), Some(18));
    // Selection keeps at most one variant per initial condition.
    assert!((1..=6).contains(&kept), "{kept}");
    // 3 s at 0.01 s → 301 rows, every 5th → 61 per flight and axis.
    assert_eq!(alt.lines().count() - 1, kept * 61);
    assert_eq!(att.lines().count() - 1, kept * 61 * 3);
    assert_eq!(
        m["summary"]["altitude_rows"].as_u64().unwrap() as usize,
        kept * 61
    );
    // U1 includes the mg feed-forward: near hover it is ≈ 8.83 N.
    let last_u: f64 = alt
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(2)
        .unwrap()
        .parse()
        .unwrap();
    assert!(last_u > 4.0 && last_u < 14.0, "{last_u}");
}

#[test]
fn bad_config_exits_2_and_writes_nothing() {
    let dir = tmpdir("badcfg");
    let cases = [
        (
            "unknown.json",
            r#"{"seed": 1, "duration": 2, "init": {}, "bogus": 1}"#,
            "bogus",
        ),
        (
            "neg.json",
            r#"{"seed": 1, "duration": -2, "init": {}}"#,
            "duration",
        ),
        (
            "filter.json",
            r#"{"seed": 1, "duration": 2, "init": {}, "variants": [{"name": "x", "gains": {"z": {"kp": 1, "kd": 1, "n": 0}}}]}"#,
            "n",
        ),
        (
            "syntax.json",
            r#"{"seed": 1, "duration": 2,"#,
            "syntax.json",
        ),
    ];
    for (name, text, needle) in cases {
        let cfg = dir.join(name);
        std::fs::write(&cfg, text).unwrap();
        let out = dir.join(format!("out-{name}"));
        let o = collect(&out, &cfg);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        let msg = stderr(&o);
        assert!(msg.contains(name) && msg.contains(needle), "{name}: {msg}");
        assert_eq!(msg.trim().lines().count(), 1, "one message: {msg}");
        assert!(!out.exists(), "{name}: output dir created");
    }
}

#[test]
fn bad_plant_file_names_field() {
    let dir = tmpdir("badplant");
    let plant = dir.join("plant.toml");
    std::fs::write(&plant, "mass = -1.0\n").unwrap();
    let o = anfis(&[
        "simulate",
        "--controller",
        "pd",
        "--plant",
        plant.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let msg = stderr(&o);
    assert!(msg.contains("plant.toml") && msg.contains("mass"), "{msg}");
    std::fs::write(&plant, "masss = 1.0\n").unwrap();
    let o = anfis(&[
        "simulate",
        "--controller",
        "pd",
        "--plant",
        plant.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("masss"), "{}", stderr(&o));
    let json = dir.join("plant.json");
    std::fs::write(&json, r#"{"omega_max_rpm": 5000}"#).unwrap();
    let out = dir.join("never.csv");
    let o = anfis(&[
        "simulate",
        "--controller",
        "pd",
        "--plant",
        json.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("omega_max_rpm"));
    assert!(!out.exists());
}

#[test]
fn bad_flags_exit_2() {
    for args in [
        vec!["simulate", "--controller", "pd", "--init", "z=abc"],
        vec!["simulate", "--controller", "pd", "--init", "w=1"],
        vec!["simulate", "--controller", "pd", "--duration", "0"],
        vec!["design", "--spec", "z:wn=1"],
    ] {
        let o = anfis(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
}

fn data(name: &str) -> PathBuf {
    crate::support::root().join("tests/data").join(name)
}
