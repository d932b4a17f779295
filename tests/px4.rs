//! `codegen --target px4`: the out-of-tree module for the shipped attitude model — golden
//! files, a strict C++ build against the stand-in headers in `tests/support/px4` (the
//! interface the module uses only; not PX4 code), and the module flown through scripted
//! uORB samples against the core: the attitude error from the quaternions, the training's
//! derivative filter at the sample period, the per-loop model, normalization and clamp.

use std::path::PathBuf;
use std::process::Command;

use anfis::fis::Evaluator;
use anfis_flight::control::{DerivativeFilter, FilterInit};

use crate::support::{
    anfis, check_golden_files, hex_triples, root, run_with_input, stated_bound, tmpdir,
};

fn model() -> PathBuf {
    root().join("datasets/models/attitude.json")
}

/// Hamilton product (w, x, y, z).
fn mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// Unit quaternion of ZYX Euler angles (roll φ, pitch θ, yaw ψ).
fn euler(phi: f64, theta: f64, psi: f64) -> [f64; 4] {
    let (cr, sr) = ((phi / 2.0).cos(), (phi / 2.0).sin());
    let (cp, sp) = ((theta / 2.0).cos(), (theta / 2.0).sin());
    let (cy, sy) = ((psi / 2.0).cos(), (psi / 2.0).sin());
    [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ]
}

#[test]
fn px4_module_matches_golden_builds_strictly_and_flies_like_the_core() {
    let dir = tmpdir("px4");
    let out = dir.join("anfis_att_control");
    let o = anfis(&[
        "codegen",
        "--target",
        "px4",
        "--model",
        model().to_str().unwrap(),
        "--out-dir",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["target"], "px4");
    let mut files: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    for name in [
        "AnfisAttControl.cpp",
        "AnfisAttControl.hpp",
        "CMakeLists.txt",
        "Kconfig",
        "module.yaml",
        "README.md",
        "anfis_roll.cpp",
        "anfis_yaw.h",
    ] {
        assert!(
            files.iter().any(|f| f == name),
            "{name} missing from {files:?}"
        );
    }
    check_golden_files(&out, &files, "px4");
    let cmake = std::fs::read_to_string(out.join("CMakeLists.txt")).unwrap();
    assert!(cmake.contains("px4_add_module(") && cmake.contains("MODULE_CONFIG"));
    let yaml = std::fs::read_to_string(out.join("module.yaml")).unwrap();
    for p in ["ANFIS_IN_SCALE", "ANFIS_TMAX_RP", "ANFIS_DMODE"] {
        assert!(yaml.contains(p), "{p} missing from module.yaml");
    }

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
    .arg(standin.join("standin.cpp"));
    for f in files.iter().filter(|f| f.ends_with(".cpp")) {
        cc.arg(out.join(f));
    }
    let o = cc
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("a C++ compiler (c++)");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    // Scripted samples at 400 Hz: a body attitude wandering around a fixed setpoint.
    let (tmax_rp, tmax_y) =
        anfis_firmware::autopilot::full_scale_torques(&anfis_flight::quad::Plant::default());
    let params = [
        "1",
        "1",
        "1",
        "1",
        &format!("{tmax_rp:.6}"),
        &format!("{tmax_y:.6}"),
        "0",
    ];
    let dt = 0.0025f64;
    let setpoint = euler(0.05, -0.02, 0.3);
    let ticks: Vec<[f64; 4]> = (0..800)
        .map(|k| {
            let t = k as f64 * dt;
            euler(
                0.3 * (2.0 * t).sin(),
                -0.2 * (1.3 * t).cos(),
                0.3 + 0.4 * (0.7 * t).sin(),
            )
        })
        .collect();
    let f32s = |q: [f64; 4]| q.map(|v| v as f32);
    let input: String = ticks
        .iter()
        .enumerate()
        .map(|(k, q)| {
            let (q, qd) = (f32s(*q), f32s(setpoint));
            format!(
                "{:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} 0.1 -0.2 0.3 {}\n",
                q[0],
                q[1],
                q[2],
                q[3],
                qd[0],
                qd[1],
                qd[2],
                qd[3],
                1_000_000 + k as u64 * 2500
            )
        })
        .collect();
    let got = hex_triples(&run_with_input(Command::new(&exe).args(params), input));
    assert_eq!(got.len(), ticks.len(), "one torque setpoint per sample");

    let m = anfis::format::model::read(&model()).unwrap();
    let settings = m.filter_settings(&model()).unwrap();
    let init = if m.loop_init(&model()).unwrap() == FilterInit::Zero {
        FilterInit::Zero
    } else {
        FilterInit::Error
    };
    let tmax = [
        params[4].parse::<f32>().unwrap() as f64,
        params[4].parse::<f32>().unwrap() as f64,
        params[5].parse::<f32>().unwrap() as f64,
    ];
    let q_d = setpoint.map(|v| v as f32 as f64);
    let mut worst = 0.0f64;
    for axis in 0..3 {
        let fis =
            anfis_firmware::axis_model(&m, &model(), Some(anfis::Axis::ATTITUDE[axis])).unwrap();
        let mut ev = Evaluator::new(&fis);
        let eval_text = std::fs::read_to_string(
            out.join(format!("anfis_{}.cpp", ["roll", "pitch", "yaw"][axis])),
        )
        .unwrap();
        let tol = stated_bound(&eval_text) / tmax[axis] + 2e-4;
        let mut filt = DerivativeFilter::new(settings.n, dt, settings.derivative, init);
        for (k, q) in ticks.iter().enumerate() {
            let q = q.map(|v| v as f32 as f64);
            let inv = [q[0], -q[1], -q[2], -q[3]];
            let mut qe = mul(inv, q_d);
            if qe[0] < 0.0 {
                qe = qe.map(|v| -v);
            }
            let e = 2.0 * qe[axis + 1];
            if k == 0 {
                filt.reset(e);
            }
            let de = filt.step(e);
            // The firmware's input rule (clamp to the box, NaN → midpoint) is part of the contract.
            let mut x = [e, de];
            fis.firmware_inputs(&mut x);
            let u = (ev.eval(&x) / tmax[axis]).clamp(-1.0, 1.0);
            let diff = (got[k][axis] as f64 - u).abs();
            worst = worst.max(diff);
            assert!(
                diff <= tol,
                "axis {axis} sample {k}: module {} vs core {u} (tol {tol})",
                got[k][axis]
            );
        }
    }
    eprintln!("px4 module vs core: max |Δ| {worst:.3e} (normalized)");
}

#[test]
fn px4_target_refuses_a_model_it_cannot_fly() {
    let dir = tmpdir("px4-bad");
    let out = dir.join("out");
    let mixed = root().join("tests/data/mixed.fis");
    let o = anfis(&[
        "codegen",
        "--target",
        "px4",
        "--model",
        mixed.to_str().unwrap(),
        "--out-dir",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--target") && err.contains("2-input"), "{err}");
    assert!(!out.exists());
    // An unknown target is a usage error naming the flag and the known values.
    let o = anfis(&[
        "codegen",
        "--target",
        "betaflight",
        "--model",
        model().to_str().unwrap(),
        "--out-dir",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--target") && err.contains("px4"), "{err}");
    assert!(!out.exists());
}
