//! `codegen --target ardupilot`: the AC_CustomControl backend for the shipped attitude
//! model — golden files, a build with ArduPilot's warning flags against the stand-in
//! headers in `tests/support/ardupilot` (the documented interface only; not ArduPilot
//! code), and the backend's arithmetic flown through scripted ticks against the core:
//! the training's derivative filter at the autopilot's dt, the per-loop model, the
//! normalization by the full-scale torque, the clamp and the reset on the ground.

use std::path::{Path, PathBuf};
use std::process::Command;

use anfis::fis::Evaluator;
use anfis_flight::control::{DerivativeFilter, FilterInit};

use crate::support::{
    anfis, check_golden_files, hex_triples, root, run_with_input, stated_bound, tmpdir,
};

/// ArduPilot's warning flags the issue names, on top of strict warnings.
const ARDUPILOT_FLAGS: &[&str] = &[
    "-std=gnu++11",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-Werror=float-equal",
    "-fsingle-precision-constant",
    "-Werror=missing-declarations",
    "-Werror=undef",
    "-Werror=suggest-override",
    "-Wdouble-promotion",
];

fn model() -> PathBuf {
    root().join("datasets/models/attitude.json")
}

fn generate(out: &Path) -> serde_json::Value {
    let o = anfis(&[
        "codegen",
        "--target",
        "ardupilot",
        "--model",
        model().to_str().unwrap(),
        "--out-dir",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn ardupilot_backend_matches_golden_builds_with_its_flags_and_flies_like_the_core() {
    let dir = tmpdir("ardupilot");
    let out = dir.join("AC_CustomControl");
    let j = generate(&out);
    let mut files: Vec<String> = j["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            Path::new(f.as_str().unwrap())
                .file_name()
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    files.sort();
    for name in [
        "AC_CustomControl_Anfis.cpp",
        "AC_CustomControl_Anfis.h",
        "README.md",
        "anfis_roll.cpp",
        "anfis_pitch.h",
        "anfis_yaw.cpp",
    ] {
        assert!(
            files.iter().any(|f| f == name),
            "{name} missing from {files:?}"
        );
    }
    check_golden_files(&out, &files, "ardupilot");

    // Build: the backend, the three evaluators (as C++) and the stand-in driver.
    let standin = root().join("tests/support/ardupilot");
    let exe = dir.join("drive");
    let mut cc = Command::new("c++");
    cc.args(ARDUPILOT_FLAGS)
        .arg("-O2")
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

    // Fly scripted ticks: errors on all three axes, then the ground (spool 1) resets.
    let dt = 0.0025f32;
    let ticks: Vec<([f32; 3], i32)> = (0..800)
        .map(|k| {
            let t = k as f32 * dt;
            let e = [
                0.3 * (2.0 * t).sin(),
                -0.2 * (1.3 * t + 0.5).cos(),
                0.5 * (0.7 * t).sin() + 0.05,
            ];
            (e, if (400..420).contains(&k) { 1 } else { 3 })
        })
        .collect();
    let input: String = ticks
        .iter()
        .map(|(e, s)| format!("{:?} {:?} {:?} 0.1 -0.2 0.3 {s}\n", e[0], e[1], e[2]))
        .collect();
    let got = hex_triples(&run_with_input(
        Command::new(&exe).arg(format!("{dt:?}")),
        input,
    ));
    assert_eq!(got.len(), ticks.len());

    // The same in f64 through the core.
    let m = anfis::format::model::read(&model()).unwrap();
    let settings = m.filter_settings(&model()).unwrap();
    let init = if m.loop_init(&model()).unwrap() == FilterInit::Zero {
        FilterInit::Zero
    } else {
        FilterInit::Error
    };
    let (tmax_rp, tmax_y) =
        anfis_firmware::autopilot::full_scale_torques(&anfis_flight::quad::Plant::default());
    let mut worst = 0.0f64;
    for axis in 0..3 {
        let fis =
            anfis_firmware::axis_model(&m, &model(), Some(anfis::Axis::ATTITUDE[axis])).unwrap();
        let mut ev = Evaluator::new(&fis);
        let eval_text = std::fs::read_to_string(
            out.join(format!("anfis_{}.cpp", ["roll", "pitch", "yaw"][axis])),
        )
        .unwrap();
        let tmax = if axis == 2 { tmax_y } else { tmax_rp };
        // The evaluator's stated error, the f32 filter against the f64 one, output rounding.
        let tol = stated_bound(&eval_text) / tmax + 2e-4;
        let mut filt = DerivativeFilter::new(settings.n, dt as f64, settings.derivative, init);
        let mut primed = false;
        for (k, (e, spool)) in ticks.iter().enumerate() {
            if *spool == 1 {
                primed = false; // reset(); the tick still runs with fresh state
            }
            let ek = e[axis] as f64;
            if !primed {
                filt.reset(ek);
                primed = true;
            }
            let de = filt.step(ek);
            // The firmware's input rule (clamp to the box, NaN → midpoint) is part of the contract.
            let mut x = [ek, de];
            fis.firmware_inputs(&mut x);
            let u = (ev.eval(&x) / tmax).clamp(-1.0, 1.0);
            let diff = (got[k][axis] as f64 - u).abs();
            worst = worst.max(diff);
            assert!(
                diff <= tol,
                "axis {axis} tick {k}: backend {} vs core {u} (tol {tol})",
                got[k][axis]
            );
        }
    }
    eprintln!("ardupilot backend vs core: max |Δ| {worst:.3e} (normalized)");
}

#[test]
fn ardupilot_target_refuses_what_it_cannot_fly() {
    let dir = tmpdir("ardupilot-bad");
    let out = dir.join("out");
    let single = root().join("tests/data/mixed.fis");
    for (args, flag) in [
        (
            vec!["--target", "ardupilot", "--model", single.to_str().unwrap()],
            "--target",
        ),
        (
            vec![
                "--target",
                "ardupilot",
                "--model",
                model().to_str().unwrap(),
                "--precision",
                "q15",
            ],
            "--target",
        ),
        (
            vec![
                "--target",
                "ardupilot",
                "--lang",
                "rust",
                "--model",
                model().to_str().unwrap(),
            ],
            "--lang",
        ),
    ] {
        let mut a = vec!["codegen"];
        a.extend(args.iter());
        a.extend(["--out-dir", out.to_str().unwrap()]);
        let o = anfis(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{a:?}: {err}");
        assert!(err.contains(flag), "{a:?}: {err}");
        assert!(!out.exists(), "{a:?} wrote {}", out.display());
    }
}
