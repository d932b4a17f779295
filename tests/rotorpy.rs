//! RotorPy, someone else's physics: its own virtual environment (RotorPy needs numpy ≥ 2,
//! a tool elsewhere may pin numpy < 2) made by `pip install ./python[rotorpy]` into a fresh
//! venv, as a user sets it up; then
//! * the shipped Hummingbird airframe equals RotorPy's `hummingbird_params`, and our
//!   multirotor reproduces RotorPy's `Multirotor` open loop (same start, same motor-speed
//!   commands, aero and wind on);
//! * the Python bridge (`anfis.rotorpy`) flies short flights in RotorPy (python/tests,
//!   `test_rotorpy.py`, run by pytest in that venv).
//!
//! Skips with a note when the venv cannot be made (no network); under CI=true it fails.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use anfis_flight::multirotor::{dynamics, euler_zyx, AirframeParams, State};
use serde_json::Value;

use crate::support::{on_ci, root};

/// The venv's python, made once per test run.
fn rotorpy_python() -> Option<PathBuf> {
    static PY: OnceLock<Option<PathBuf>> = OnceLock::new();
    PY.get_or_init(|| {
        let work = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rotorpy");
        let venv = work.join("venv");
        let py = venv.join("bin").join("python");
        let ready = |py: &Path| {
            Command::new(py)
                .args(["-c", "import rotorpy, anfis.rotorpy"])
                .output()
                .is_ok_and(|o| o.status.success())
        };
        let _ = std::fs::remove_dir_all(&venv);
        let made = Command::new("python3")
            .args(["-m", "venv"])
            .arg(&venv)
            .status()
            .is_ok_and(|s| s.success());
        let installed = made
            && Command::new(&py)
                .args(["-m", "pip", "install", "-q", "--disable-pip-version-check"])
                .arg(format!("{}[rotorpy,test]", root().join("python").display()))
                // The Python test's target directory: the extension is built once.
                .env(
                    "CARGO_TARGET_DIR",
                    Path::new(env!("CARGO_TARGET_TMPDIR"))
                        .join("python")
                        .join("target"),
                )
                .env_remove("CARGO_BUILD_TARGET")
                .status()
                .is_ok_and(|s| s.success());
        let ok = installed && ready(&py);
        assert!(
            ok || !on_ci(),
            "pip install ./python[rotorpy] into a fresh venv failed"
        );
        if !ok {
            eprintln!("skipped: could not make the RotorPy venv (pip install ./python[rotorpy])");
        }
        ok.then_some(py)
    })
    .clone()
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

fn vec3(v: &Value) -> [f64; 3] {
    std::array::from_fn(|i| f(&v[i]))
}

fn rotorpy_open_loop(py: &Path, rtol: &str) -> Value {
    let o = Command::new(py)
        .arg(root().join("tests/support/rotorpy/openloop.py"))
        .arg(rtol)
        .output()
        .expect("run openloop.py");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("openloop.py prints JSON")
}

#[test]
fn the_hummingbird_is_rotorpys_and_our_multirotor_reproduces_its_open_loop() {
    let Some(py) = rotorpy_python() else { return };
    let af = AirframeParams::from_file(&root().join("datasets/hummingbird/plant.json")).unwrap();
    let tight = rotorpy_open_loop(&py, "1e-10");
    // The file holds RotorPy's numbers.
    let p = &tight["params"];
    let same = |ours: f64, theirs: &Value, what: &str| {
        let t = f(theirs);
        assert!(
            (ours - t).abs() <= 1e-9 * t.abs().max(1e-12),
            "{what}: {ours} vs {t}"
        );
    };
    same(af.mass, &p["mass"], "mass");
    same(af.inertia.ixx, &p["Ixx"], "Ixx");
    same(af.inertia.iyy, &p["Iyy"], "Iyy");
    same(af.inertia.izz, &p["Izz"], "Izz");
    same(af.k_eta, &p["k_eta"], "k_eta");
    same(af.k_m, &p["k_m"], "k_m");
    same(af.tau_m, &p["tau_m"], "tau_m");
    same(af.rotor_speed_max, &p["rotor_speed_max"], "rotor_speed_max");
    for (k, n) in ["c_Dx", "c_Dy", "c_Dz", "k_d", "k_z", "k_h"]
        .iter()
        .enumerate()
    {
        let a = af.aero;
        same([a.c_dx, a.c_dy, a.c_dz, a.k_d, a.k_z, a.k_h][k], &p[n], n);
    }
    for (k, r) in af.rotors.iter().enumerate() {
        let pos = vec3(&p["rotor_pos"][k]);
        for i in 0..3 {
            assert!((r.position[i] - pos[i]).abs() < 1e-12, "rotor {k}");
        }
        assert_eq!(
            r.direction,
            f(&p["rotor_directions"][k]),
            "rotor {k} direction"
        );
    }
    // The same flight in our physics, RK4 at 1 ms (four sub-steps of RotorPy's 4 ms).
    let start = &tight["traj"][0];
    let mut s = State {
        x: vec3(&start["x"]),
        v: vec3(&start["v"]),
        q: std::array::from_fn(|i| f(&start["q"][i])),
        w: vec3(&start["w"]),
        rotor: (0..4).map(|i| f(&start["rotor_speeds"][i])).collect(),
    };
    let wind = vec3(&tight["wind"]);
    let dt = f(&tight["dt"]);
    let cmds = tight["cmds"].as_array().unwrap();
    let mut ours = vec![s.clone()];
    for c in cmds {
        let c: Vec<f64> = c.as_array().unwrap().iter().map(f).collect();
        s = dynamics::step(&af, &s, &c, &wind, true, dt, 4);
        ours.push(s.clone());
    }
    let default = rotorpy_open_loop(&py, "0");
    let mut worst = [0.0f64; 4];
    for (name, theirs, tol_x, tol_att) in [
        // RK45 at 1e-10 against RK4 at 1 ms: the physics, to integration error.
        ("tight", &tight, 1e-6, 1e-6),
        // RotorPy as its users run it (scipy's RK45 at rtol 1e-3): its own integration
        // error, a few µm after 2 s here.
        ("default", &default, 1e-4, 1e-4),
    ] {
        let traj = theirs["traj"].as_array().unwrap();
        assert_eq!(traj.len(), ours.len());
        for (k, (t, o)) in traj.iter().zip(&ours).enumerate() {
            let x = vec3(&t["x"]);
            let e_ours = euler_zyx(&o.q);
            let q: [f64; 4] = std::array::from_fn(|i| f(&t["q"][i]));
            let e_theirs = euler_zyx(&q);
            let dx = (0..3).map(|i| (x[i] - o.x[i]).abs()).fold(0.0, f64::max);
            let da = (0..3)
                .map(|i| (e_ours[i] - e_theirs[i]).abs())
                .fold(0.0, f64::max);
            let dw = (0..3)
                .map(|i| (f(&t["w"][i]) - o.w[i]).abs())
                .fold(0.0, f64::max);
            let dr = (0..4)
                .map(|i| (f(&t["rotor_speeds"][i]) - o.rotor[i]).abs())
                .fold(0.0, f64::max);
            assert!(
                dx <= tol_x && da <= tol_att,
                "{name}: step {k}: position off by {dx:.3e} m, attitude by {da:.3e} rad"
            );
            if name == "tight" {
                worst = [
                    worst[0].max(dx),
                    worst[1].max(da),
                    worst[2].max(dw),
                    worst[3].max(dr),
                ];
            }
        }
    }
    // The flight must have gone somewhere: a reproduction of hovering proves little.
    let end = ours.last().unwrap();
    let tilt = euler_zyx(&end.q);
    assert!(
        end.x.iter().map(|v| v * v).sum::<f64>().sqrt() > 1.0
            && tilt[0].abs().max(tilt[1].abs()) > 0.1,
        "the open-loop flight barely moved: {end:?}"
    );
    println!(
        "RotorPy {}: worst difference over 2 s: position {:.2e} m, attitude {:.2e} rad, rates {:.2e} rad/s, rotors {:.2e} rad/s",
        tight["rotorpy"], worst[0], worst[1], worst[2], worst[3]
    );
}

#[test]
fn the_rotorpy_bridge_flies_in_rotorpy() {
    let Some(py) = rotorpy_python() else { return };
    let o = Command::new(&py)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
        .arg(root().join("python/tests/test_rotorpy.py"))
        .env("ANFIS_REPO", root())
        .env("ANFIS_BIN", env!("CARGO_BIN_EXE_anfis"))
        .output()
        .expect("run pytest");
    assert!(
        o.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    println!("{}", String::from_utf8_lossy(&o.stdout));
}
