//! A vehicle's own rate dynamics from its log (`identify --from-log --loop rate`), judged
//! by the closed-loop replay under its own PID (`replay --plant`): on the three real PX4
//! logs, against references computed here from the log by pyulog, and PX4 autotune's
//! gains against an independent transcription of `computePidGmvc`.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::support::{anfis, hex_triples, python_has, root, run_with_input, stated_bound, tmpdir};

fn log(name: &str) -> PathBuf {
    root().join("../shared/data/logs/px4").join(name)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const REAL: [&str; 3] = [
    "battery_brownout.ulg",
    "gps_interference.ulg",
    "ekf_failure.ulg",
];

fn identify(name: &str, split: &str, dir: &Path) -> (PathBuf, serde_json::Value) {
    let out = dir.join(name.replace(".ulg", ".json"));
    let o = anfis(&[
        "identify",
        "--from-log",
        s(&log(name)),
        "--loop",
        "rate",
        "--split",
        split,
        "--out",
        s(&out),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let file: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(v, file, "--json prints the plant file");
    (out, v)
}

/// The best-lag delayed setpoint's R² on the held-out rows, computed by pyulog from the
/// log: rows are gyro samples with a torque of the same sample time, the segment the
/// longest run with landed = 0, the first `split` of its rows fitted.
fn delayed_reference(name: &str, split: f64, axis: usize) -> f64 {
    let script = format!(
        r#"
import numpy as np
from pyulog import ULog
u = ULog({path:?})
d = {{x.name: x.data for x in u.data_list if x.multi_id == 0}}
av, tq, sp, ld = d['vehicle_angular_velocity'], d['vehicle_torque_setpoint'], d['vehicle_rates_setpoint'], d['vehicle_land_detected']
keep = np.isin(av['timestamp_sample'], tq['timestamp_sample'])
ts = av['timestamp_sample'][keep].astype(float)
w = av['xyz[{axis}]'][keep].astype(float)
i = np.searchsorted(ld['timestamp'], ts, side='right') - 1
air = (i >= 0) & (ld['landed'][np.maximum(i, 0)] == 0)
best, start, k = (0, 0), None, 0
for k in range(len(ts) + 1):
    on = k < len(ts) and air[k] and (start is None or ts[k] - ts[k - 1] <= 2e5)
    if on and start is None: start = k
    if not on and start is not None:
        if k - start > best[1] - best[0]: best = (start, k)
        start = k if (k < len(ts) and air[k]) else None
a, b = best
h = a + int((b - a) * {split})
spv = sp[{name:?}].astype(float); spt = sp['timestamp'].astype(float)
y = w[h:b]
r = max(1 - np.sum((y - np.interp(ts[h:b] - L * 1e6, spt, spv))**2) / np.sum((y - y.mean())**2) for L in np.arange(0, 0.3001, 0.005))
print(r)
"#,
        path = s(&log(name)),
        name = ["roll", "pitch", "yaw"][axis],
    );
    let o = Command::new("python3")
        .arg("-c")
        .arg(script)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).trim().parse().unwrap()
}

/// PX4's `computePidGmvc` and the autotune module's rules, transcribed from its
/// documented formulas (Yamamoto et al. 1998 GMVC; δ = 0, λ = 0.7).
fn gmvc(arx: &serde_json::Value, sigma: f64) -> [f64; 4] {
    let g = |k: &str| arx[k].as_f64().unwrap();
    let (a1, a2, dt) = (g("a1"), g("a2"), g("dt"));
    let bsum = g("b0") + g("b1") + g("b2");
    let rho = dt / sigma;
    let mu = 0.25f64;
    let p1 =
        -2.0 * (-rho / (2.0 * mu)).exp() * ((4.0 * mu - 1.0f64).sqrt() * rho / (2.0 * mu)).cos();
    let p2 = (-rho / mu).exp();
    let e1 = -a1 + p1 + 1.0;
    let f0 = -a1 * e1 + a1 - a2 + e1 + p2;
    let f1 = a1 * e1 - a2 * e1 + a2;
    let f2 = a2 * e1;
    let nu = 0.7 + (e1 + 1.0) * bsum;
    let kc = -(f1 + 2.0 * f2) / nu;
    let ki = -(f0 + f1 + f2) / (dt * (f1 + 2.0 * f2)) / 5.0;
    let mut kd = -dt * f2 / (f1 + 2.0 * f2);
    if kd < 0.0 && kd > -0.001 {
        kd = 0.0;
    }
    [
        kc,
        ki,
        kd,
        (1.0 / (60f64.to_radians() * kc)).clamp(2.0, 6.5),
    ]
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-12)
}

#[test]
fn the_identified_plant_replays_in_closed_loop_near_what_the_data_allow() {
    let dir = tmpdir("vehicle-identify");
    let pyulog = python_has("pyulog, numpy");
    for name in REAL {
        let (plant, v) = identify(name, "0.6", &dir);
        assert_eq!(v["format"], "anfis-rate-plant");
        assert_eq!(v["sha256"].as_str().unwrap().len(), 64);
        for (k, axis) in ["roll", "pitch", "yaw"].iter().enumerate() {
            let a = &v["axes"][axis];
            let h = &a["held_out"];
            let (r2, fir, del) = (
                h["r2"].as_f64().unwrap(),
                h["r2_fir"].as_f64().unwrap(),
                h["r2_delayed_setpoint"].as_f64().unwrap(),
            );
            assert!(a["model"]["b"].as_f64().unwrap() > 0.0, "{name} {axis}");
            for p in ["b", "a", "tau", "delay"] {
                let sd = a["sigma"][p].as_f64().unwrap();
                assert!(sd.is_finite() && sd >= 0.0, "{name} {axis} σ {p}");
            }
            if pyulog {
                let mine = delayed_reference(name, 0.6, k);
                assert!(
                    (mine - del).abs() < 0.02,
                    "{name} {axis}: delayed reference {del} vs {mine} from pyulog"
                );
            }
            // PX4 autotune's gains are computePidGmvc of the reported ARX estimate.
            let sigma = if *axis == "yaw" { 0.2 } else { 0.14 };
            let want = gmvc(&a["arx"], sigma);
            let got = &a["px4_autotune"];
            for (f, w) in ["kc", "ki", "kd", "att_p"].iter().zip(want) {
                let g = got[f].as_f64().unwrap();
                assert!(
                    close(g, w, 1e-5) || (g - w).abs() < 1e-12,
                    "{name} {axis} {f}: {g} vs {w}"
                );
            }
            if *axis == "yaw" {
                continue; // reported, not held to the ceiling: see the README
            }
            assert!(
                a["at_bound"].as_array().unwrap().is_empty(),
                "{name} {axis}: {}",
                a["at_bound"]
            );
            assert!(
                r2 >= fir - 0.05,
                "{name} {axis}: closed-loop R² {r2} vs FIR ceiling {fir}"
            );
            assert!(
                r2 >= del - 0.01,
                "{name} {axis}: closed-loop R² {r2} vs delayed setpoint {del}"
            );
        }
        // `replay --plant` on the same log compares the held-out part by default and gives
        // the figures identify recorded; --out has a row per compared sample and axis.
        let csv = dir.join("replay.csv");
        let o = anfis(&[
            "replay",
            "--log",
            s(&log(name)),
            "--loop",
            "rate",
            "--plant",
            s(&plant),
            "--controller",
            "px4",
            "--out",
            s(&csv),
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(r["from"].as_f64(), Some(0.6));
        let text = std::fs::read_to_string(&csv).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next(),
            Some("timestamp_us,axis,setpoint,logged,replayed")
        );
        let body: Vec<&str> = lines.collect();
        for axis in ["roll", "pitch", "yaw"] {
            assert_eq!(
                r["axes"][axis], v["axes"][axis]["held_out"],
                "{name} {axis}"
            );
            let n = body
                .iter()
                .filter(|l| l.split(',').nth(1) == Some(axis))
                .count();
            assert_eq!(n as u64, r["axes"][axis]["rows"].as_u64().unwrap());
        }
    }
}

#[test]
fn identify_and_the_plant_file_refuse_bad_input_and_write_nothing() {
    let dir = tmpdir("vehicle-bad");
    let out = dir.join("plant.json");
    let bb = log("battery_brownout.ulg");
    let ardu = root().join("../shared/data/logs/ardupilot/log171.bin");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "--from-log",
                s(&bb),
                "--loop",
                "rate",
                "--split",
                "1.5",
                "--out",
                s(&out),
            ],
            "--split",
        ),
        (vec!["--from-log", s(&bb), "--loop", "rate"], "--out"),
        (vec!["--from-log", s(&bb), "--out", s(&out)], "--loop"),
        (
            vec!["--from-log", s(&ardu), "--loop", "rate", "--out", s(&out)],
            "PX4 ULog",
        ),
        (
            vec![
                "--from-log",
                s(&bb),
                "--loop",
                "rate",
                "--axis",
                "spin",
                "--out",
                s(&out),
            ],
            "--axis",
        ),
    ];
    for (args, says) in cases {
        let mut all = vec!["identify"];
        all.extend(args);
        let o = anfis(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{all:?}: {err}");
        assert!(err.contains(says), "{all:?}: {err}");
        assert!(!out.exists(), "{all:?} wrote {}", out.display());
    }
    // A plant file edited to a non-physical value is refused by replay, naming the field.
    let (plant, _) = identify("battery_brownout.ulg", "0.7", &dir);
    let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(&plant).unwrap()).unwrap();
    v["axes"]["roll"]["model"]["b"] = serde_json::json!(-3.0);
    std::fs::write(&plant, serde_json::to_string(&v).unwrap()).unwrap();
    let csv = dir.join("r.csv");
    let o = anfis(&[
        "replay",
        "--log",
        s(&bb),
        "--loop",
        "rate",
        "--plant",
        s(&plant),
        "--controller",
        "px4",
        "--out",
        s(&csv),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("axes.roll.model.b"), "{err}");
    assert!(!csv.exists());
}

#[test]
fn tuning_on_the_identified_vehicle_writes_its_controllers_and_judges_every_contender() {
    let dir = tmpdir("vehicle-tune");
    let (plant, _) = identify("battery_brownout.ulg", "0.6", &dir);
    let run = |out: &Path| {
        let o = anfis(&[
            "tune",
            "--plant",
            s(&plant),
            "--loop",
            "rate",
            "--controller",
            "anfis",
            "--axis",
            "roll,pitch",
            "--generations",
            "3",
            "--out-dir",
            s(out),
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let (a, b) = (dir.join("a"), dir.join("b"));
    let v = run(&a);
    run(&b);
    for f in [
        "rate-tuned.json",
        "rate-pd.json",
        "rate-anfis.json",
        "rate_roll.json",
        "rate_pitch.json",
    ] {
        let x = std::fs::read(a.join(f)).unwrap();
        assert_eq!(
            x,
            std::fs::read(b.join(f)).unwrap(),
            "{f}: the same inputs give the same bytes"
        );
    }
    for axis in ["roll", "pitch"] {
        let t = &v["axes"][axis];
        let c = &t["comparison"];
        for who in ["vehicle", "px4_autotune", "pd", "anfis"] {
            assert!(c[who]["mean_itae"].as_f64().unwrap() > 0.0, "{axis} {who}");
            assert_eq!(c[who]["flights"], t["judging_flights"], "{axis} {who}");
        }
        for who in ["pd", "anfis"] {
            assert_eq!(c[who]["diverged"], 0, "{axis} {who}");
        }
        // The search keeps its best: never worse than where it started (the vehicle's gains).
        let pd = t["pd_cost"].as_array().unwrap();
        assert!(pd[1].as_f64() <= pd[0].as_f64(), "{axis}: {pd:?}");
        let an = t["anfis"]["cost"].as_array().unwrap();
        assert!(an[1].as_f64() <= an[0].as_f64(), "{axis}: {an:?}");
        // The ANFIS file is a model the other commands read: zero command at zero error,
        // more torque for more error (the monotone structure).
        let csv = dir.join("x.csv");
        std::fs::write(&csv, "e,de\n0,0\n0.1,0\n0,1\n").unwrap();
        let o = anfis(&[
            "eval",
            "--model",
            s(&a.join(format!("rate_{axis}.json"))),
            "--input",
            s(&csv),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let y: Vec<f64> = String::from_utf8_lossy(&o.stdout)
            .lines()
            .filter_map(|l| l.trim().parse().ok())
            .collect();
        assert_eq!(y.len(), 3, "{:?}", String::from_utf8_lossy(&o.stdout));
        assert!(
            y[0].abs() < 1e-9 && y[1] > y[0] && y[2] > y[0],
            "{axis}: {y:?}"
        );
    }
    // A log other than the one identified on is refused, naming it; nothing written.
    let other = dir.join("c");
    let o = anfis(&[
        "tune",
        "--plant",
        s(&plant),
        "--loop",
        "rate",
        "--controller",
        "pd",
        "--log",
        s(&log("gps_interference.ulg")),
        "--out-dir",
        s(&other),
    ]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("SHA-256"));
    assert!(!other.exists());
}

/// The recorded inputs of the held-out part of `name`: per gyro sample (setpoint, rate,
/// derivative) × 3 axes as f32, and the sample time [µs].
fn recorded(name: &str) -> Vec<([[f32; 3]; 3], u64)> {
    use anfis_flight::flightlog::rate::RateAxis;
    use anfis_flight::ratemodel::{identify::segment, series};
    let path = log(name);
    let l = anfis_flight::flightlog::read(&path).unwrap();
    let axes = [RateAxis::Roll, RateAxis::Pitch, RateAxis::Yaw];
    let rs = series::extract(&path, &l, &axes).unwrap();
    let s0 = &rs.axes[0].1;
    let (_, _, held) = segment(s0, 0.6);
    let (a, b) = held[0];
    (a..b.min(a + 600))
        .map(|k| {
            let per = |j: usize| {
                let s = &rs.axes[j].1;
                [
                    series::hold(&s.sp_t, &s.sp, s.t[k]) as f32,
                    s.w[k] as f32,
                    s.dw[k] as f32,
                ]
            };
            (
                [per(0), per(1), per(2)],
                1_000_000 + (s0.t[k] * 1e6).round() as u64,
            )
        })
        .collect()
}

#[test]
fn the_px4_rate_module_builds_strictly_and_steps_like_the_core_on_recorded_inputs() {
    use anfis_flight::ratemodel::closedloop::{Px4Pid, RateInput, RateLaw};
    use anfis_study::rate::laws::{AnfisLaw, AnfisRate};
    let dir = tmpdir("vehicle-px4");
    let (plant, _) = identify("battery_brownout.ulg", "0.6", &dir);
    let tuned = dir.join("tuned");
    let o = anfis(&[
        "tune",
        "--plant",
        s(&plant),
        "--loop",
        "rate",
        "--controller",
        "anfis",
        "--generations",
        "3",
        "--out-dir",
        s(&tuned),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // ANFIS on roll and pitch, the tuned PID on yaw (whose model is poor on this log).
    let anfis_file = tuned.join("rate-anfis.json");
    let mut meta: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&anfis_file).unwrap()).unwrap();
    meta.as_object_mut().unwrap().remove("yaw");
    std::fs::write(&anfis_file, serde_json::to_string_pretty(&meta).unwrap()).unwrap();
    let out = dir.join("anfis_rate_control");
    let o = anfis(&[
        "codegen",
        "--target",
        "px4",
        "--loop",
        "rate",
        "--model",
        s(&anfis_file),
        "--out-dir",
        s(&out),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let yaml = std::fs::read_to_string(out.join("module.yaml")).unwrap();
    for p in ["ANFR_EN", "ANFR_LIM_RP", "ANFR_R_KI", "ANFR_ILIM_Y"] {
        assert!(yaml.contains(p), "{p} missing from module.yaml");
    }
    let cpp = std::fs::read_to_string(out.join("AnfisRateControl.cpp")).unwrap();
    assert!(
        cpp.contains("vehicle_rates_setpoint")
            && cpp.contains("_vehicle_torque_setpoint_pub.publish")
    );
    assert!(cpp.contains("anfis_rate_roll_eval") && !cpp.contains("anfis_rate_yaw_eval"));

    let standin = root().join("tests/support/px4");
    let exe = dir.join("drive");
    let mut cc = Command::new("c++");
    cc.args([
        "-std=gnu++14",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-Wdouble-promotion",
        "-Wfloat-equal",
        "-Wmissing-declarations",
        "-O2",
    ])
    .arg(format!("-I{}", standin.display()))
    .arg(format!("-I{}", out.display()))
    .arg(standin.join("standin_rate.cpp"));
    for e in std::fs::read_dir(&out).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "cpp") {
            cc.arg(p);
        }
    }
    let o = cc
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("a C++ compiler (c++)");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let meta: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&anfis_file).unwrap()).unwrap();
    let pid: serde_json::Value =
        serde_json::from_slice(&std::fs::read(tuned.join("rate-pd.json")).unwrap()).unwrap();
    let gains = |v: &serde_json::Value| -> anfis_flight::ratemodel::series::AxisGains {
        serde_json::from_value(v.clone()).unwrap()
    };
    let ki_of = |a: &str| meta[a]["ki"].as_f64().unwrap();
    let yaw = gains(&pid["yaw"]);
    let params = [
        "1".to_string(),
        "1".into(),
        "1".into(),
        format!("{:?}", ki_of("roll") as f32),
        format!("{:?}", ki_of("pitch") as f32),
        format!("{:?}", yaw.i as f32),
        format!("{:?}", gains(&meta["roll"]["vehicle"]).int_lim as f32),
        format!("{:?}", yaw.int_lim as f32),
    ];
    let rec = recorded("battery_brownout.ulg");
    let input: String = rec
        .iter()
        .map(|(x, t)| {
            let f = |j: usize, k: usize| format!("{:?}", x[j][k]);
            format!(
                "{} {} {} {} {} {} {} {} {} {t}\n",
                f(0, 0),
                f(1, 0),
                f(2, 0),
                f(0, 1),
                f(1, 1),
                f(2, 1),
                f(0, 2),
                f(1, 2),
                f(2, 2)
            )
        })
        .collect();
    let got = hex_triples(&run_with_input(Command::new(&exe).args(&params), input));
    assert_eq!(got.len(), rec.len(), "one torque setpoint per sample");

    // The core: AnfisLaw (the tuner's) on roll and pitch, PX4's PID on yaw, the module's
    // parameters as f32, dt as the module bounds it.
    let f32v = |v: f64| v as f32 as f64;
    let mut worst = 0.0f64;
    for (axis, name) in ["roll", "pitch", "yaw"].iter().enumerate() {
        let rate = (*name != "yaw").then(|| {
            let model = tuned.join(format!("rate_{name}.json"));
            let fis = anfis::format::model::read(&model).unwrap().fis;
            let mut vehicle = gains(&meta[*name]["vehicle"]);
            vehicle.int_lim = f32v(vehicle.int_lim);
            AnfisRate {
                fis,
                ki: f32v(ki_of(name)),
                vehicle,
            }
        });
        let mut law: Box<dyn RateLaw + '_> = match &rate {
            Some(r) => Box::new(AnfisLaw::new(r)),
            None => {
                let mut g = yaw;
                g.i = f32v(g.i);
                g.int_lim = f32v(g.int_lim);
                Box::new(Px4Pid::new(g))
            }
        };
        let tol = if *name == "yaw" {
            1e-4
        } else {
            let text = std::fs::read_to_string(out.join(format!("anfis_rate_{name}.cpp"))).unwrap();
            stated_bound(&text) + 1e-4
        };
        law.reset(0.0, 0.0);
        let mut last: Option<u64> = None;
        for (k, (x, t)) in rec.iter().enumerate() {
            let dt = last.map_or(0.00125, |l| ((t - l) as f64 * 1e-6).clamp(0.000125, 0.02));
            last = Some(*t);
            let [sp, w, dw] = x[axis].map(f64::from);
            let u = law.step(RateInput { sp, w, dw, dt }).clamp(-1.0, 1.0);
            let d = (u - got[k][axis] as f64).abs();
            worst = worst.max(d);
            assert!(
                d <= tol,
                "{name} sample {k}: module {} vs core {u} (tolerance {tol:.2e})",
                got[k][axis]
            );
        }
    }
    assert!(worst > 0.0 || rec.is_empty());
    // A module needs all three axes: without yaw in either file it is refused, nothing written.
    std::fs::remove_file(tuned.join("rate-pd.json")).unwrap();
    let none = dir.join("none");
    let o = anfis(&[
        "codegen",
        "--target",
        "px4",
        "--loop",
        "rate",
        "--model",
        s(&anfis_file),
        "--out-dir",
        s(&none),
    ]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("no yaw axis"));
    assert!(!none.exists());
}

#[test]
fn the_vehicle_pipeline_runs_every_stage_and_does_not_trust_what_it_did_not_validate() {
    let dir = tmpdir("vehicle-pipeline");
    let out = dir.join("out");
    let cfg = root().join("datasets/pipeline-vehicle.json");
    let o = anfis(&[
        "pipeline",
        "--config",
        s(&cfg),
        "--out-dir",
        s(&out),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    for who in ["vehicle", "px4_autotune", "pd", "anfis"] {
        let c = &r["comparison"][who];
        for f in ["mean_itae", "worst_itae", "diverged"] {
            assert!(c[f].is_number(), "comparison.{who}.{f}: {c}");
        }
    }
    // What the closed-loop replay did not confirm is neither compared nor shipped.
    for (axis, t) in r["trust"].as_object().unwrap() {
        let h = &r["plant"]["axes"][axis]["held_out"];
        let (r2, del) = (
            h["r2"].as_f64().unwrap(),
            h["r2_delayed_setpoint"].as_f64().unwrap(),
        );
        if r2 < del - 0.01 {
            assert_eq!(t["trusted"], false, "{axis}");
        }
        let module = r["module"][axis].as_str().unwrap();
        assert_eq!(
            module.contains("ANFIS"),
            t["trusted"].as_bool().unwrap(),
            "{axis}: {module}"
        );
    }
    // battery_brownout's yaw model is at its bounds: the module flies the vehicle's yaw PID.
    assert_eq!(r["trust"]["yaw"]["trusted"], false);
    let cpp =
        std::fs::read_to_string(out.join("px4/anfis_rate_control/AnfisRateControl.cpp")).unwrap();
    assert!(cpp.contains("anfis_rate_roll_eval") && !cpp.contains("anfis_rate_yaw_eval"));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("## Verdict") && md.contains("**not** on yaw"),
        "{md}"
    );
    for f in [
        "report.html",
        "plant.json",
        "plots/replay.svg",
        "plots/steps.svg",
        "tuned/rate-pd.json",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // A bad config: exit 2 naming the field, --out-dir left as it was.
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"vehicle": {"log": "x.ulg", "split": 1.5}}"#).unwrap();
    let o = anfis(&[
        "pipeline",
        "--config",
        s(&bad),
        "--out-dir",
        s(&out),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("vehicle.split"));
    assert!(out.join("report.json").exists());
}
