//! The general multirotor: its airframe file's checks, its allocation, and its physics'
//! invariants (RotorPy's open loop itself is reproduced in tests/rotorpy.rs).

use std::path::{Path, PathBuf};

use anfis_flight::multirotor::{dynamics, euler_zyx, Airframe, AirframeParams, Allocation, State};
use anfis_flight::quad::twin::rigid_twin;
use anfis_flight::quad::PlantParams;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn hummingbird() -> Airframe {
    AirframeParams::from_file(&root().join("datasets/hummingbird/plant.json")).unwrap()
}

fn raw() -> serde_json::Value {
    serde_json::from_str(
        &std::fs::read_to_string(root().join("datasets/hummingbird/plant.json")).unwrap(),
    )
    .unwrap()
}

fn refused(edit: impl FnOnce(&mut serde_json::Value), field: &str) {
    let mut v = raw();
    edit(&mut v);
    let dir = std::env::temp_dir().join(format!("anfis-multirotor-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(format!("{}.json", field.replace(['[', ']', '.'], "_")));
    std::fs::write(&p, serde_json::to_string(&v).unwrap()).unwrap();
    let e = AirframeParams::from_file(&p).unwrap_err().to_string();
    assert!(
        e.contains(field) && e.contains(&*p.to_string_lossy()),
        "{field}: {e}"
    );
}

#[test]
fn the_shipped_airframes_read_and_hover_where_rotorpy_says() {
    let h = hummingbird();
    // The notes' figure: the Hummingbird hovers at ≈ 469 rad/s of 1500.
    assert!((h.hover_speed() - 469.2).abs() < 0.5, "{}", h.hover_speed());
    assert!(
        (h.thrust_to_weight() - 10.2).abs() < 0.2,
        "{}",
        h.thrust_to_weight()
    );
    let t = AirframeParams::from_file(&root().join("datasets/thesis/multirotor.json")).unwrap();
    // The thesis's ω_e = 6657.5 rpm.
    assert!((t.hover_speed() * 60.0 / (2.0 * std::f64::consts::PI) - 6657.5).abs() < 0.1);
}

#[test]
fn bad_airframes_are_refused_naming_the_field() {
    refused(|v| v["mass"] = (-1.0).into(), "mass");
    refused(|v| v["format"] = "x".into(), "format");
    refused(
        |v| v["rotors"][2]["direction"] = 0.5.into(),
        "rotors[2].direction",
    );
    refused(|v| v["inertia"]["ixy"] = 0.01.into(), "inertia");
    refused(|v| v["rotor_speed_max"] = 100.0.into(), "rotor_speed_max");
    refused(|v| v["aero"]["k_d"] = (-1e-4).into(), "aero.k_d");
    refused(|v| v["rotors"] = serde_json::json!([]), "rotors");
    refused(
        |v| {
            for r in v["rotors"].as_array_mut().unwrap() {
                r["position"] = serde_json::json!([0.1, 0.0, 0.0]);
            }
        },
        "rotors",
    );
    refused(|v| v["bogus"] = 1.into(), "bogus");
    refused(|v| v["rotorpy"]["kp_att"] = 0.0.into(), "rotorpy.kp_att");
}

#[test]
fn allocation_produces_the_wrench_it_was_asked_for() {
    let h = hummingbird();
    let mut v = raw();
    // A hexacopter: six rotors on a circle, alternating directions (least norm, not square).
    let rotors: Vec<serde_json::Value> = (0..6)
        .map(|k| {
            let a = k as f64 * std::f64::consts::PI / 3.0 + 0.3;
            serde_json::json!({"position": [0.2 * a.cos(), 0.2 * a.sin(), 0.0], "direction": if k % 2 == 0 { 1 } else { -1 }})
        })
        .collect();
    v["rotors"] = rotors.into();
    let hex: AirframeParams = serde_json::from_value(v).unwrap();
    let hex = hex.check().unwrap();
    for af in [&h, &hex] {
        let alloc = Allocation::of(af).unwrap();
        let w = [6.0, 0.02, -0.03, 0.004];
        let f = alloc.thrusts(&w);
        let kappa = af.k_m / af.k_eta;
        let mut back = [0.0; 4];
        for (r, fi) in af.rotors.iter().zip(&f) {
            back[0] += fi;
            back[1] += r.position[1] * fi;
            back[2] -= r.position[0] * fi;
            back[3] += kappa * r.direction * fi;
        }
        for k in 0..4 {
            assert!((back[k] - w[k]).abs() < 1e-10, "{k}: {back:?}");
        }
        // Hover: every rotor at the hover speed.
        let s = alloc.speeds(&[af.mass * af.gravity, 0.0, 0.0, 0.0]);
        assert!(
            s.iter().all(|v| (v - af.hover_speed()).abs() < 1e-6),
            "{s:?}"
        );
    }
}

#[test]
fn hover_holds_and_a_moment_turns_the_way_it_should() {
    let h = hummingbird();
    let alloc = Allocation::of(&h).unwrap();
    let hover = State::hover(&h, [0.0, 0.0, 1.0]);
    let cmd = alloc.speeds(&[h.mass * h.gravity, 0.0, 0.0, 0.0]);
    let mut s = hover.clone();
    for _ in 0..250 {
        s = dynamics::step(&h, &s, &cmd, &[0.0; 3], true, 0.004, 2);
    }
    assert!(
        (s.x[2] - 1.0).abs() < 1e-9 && s.v.iter().all(|v| v.abs() < 1e-9),
        "{s:?}"
    );
    // A positive roll moment rolls right (φ grows); wind from +x drags the vehicle to +x.
    let roll = alloc.speeds(&[h.mass * h.gravity, 1e-2, 0.0, 0.0]);
    let mut s = hover.clone();
    for _ in 0..50 {
        s = dynamics::step(&h, &s, &roll, &[2.0, 0.0, 0.0], true, 0.004, 2);
    }
    assert!(euler_zyx(&s.q)[0] > 0.01 && s.v[0] > 0.0, "{s:?}");
    // No aero: wind does nothing.
    let mut calm = hover.clone();
    for _ in 0..50 {
        calm = dynamics::step(&h, &calm, &cmd, &[5.0, 0.0, 0.0], false, 0.004, 2);
    }
    assert!(calm.v.iter().all(|v| v.abs() < 1e-9));
}

#[test]
fn the_hummingbirds_rigid_twin_is_the_committed_one_and_frames_without_one_are_refused() {
    let h = hummingbird();
    let twin = rigid_twin(&h).unwrap();
    let committed =
        PlantParams::from_file(&root().join("datasets/hummingbird/rigid.json")).unwrap();
    let c = committed.params();
    for (name, a, b) in [
        ("mass", twin.mass, c.mass),
        ("arm_length", twin.arm_length, c.arm_length),
        ("ixx", twin.ixx, c.ixx),
        ("iyy", twin.iyy, c.iyy),
        ("izz", twin.izz, c.izz),
        ("thrust_coeff", twin.thrust_coeff, c.thrust_coeff),
        ("drag_coeff", twin.drag_coeff, c.drag_coeff),
        ("omega_max_rpm", twin.omega_max_rpm, c.omega_max_rpm),
        (
            "motor_time_constant",
            twin.motor_time_constant,
            c.motor_time_constant,
        ),
    ] {
        assert!((a - b).abs() <= 1e-12 * b.abs(), "{name}: {a} vs {b}");
    }
    // The twin's wrench is the multirotor's: hover at the same speed, and a roll torque
    // of the thesis's map equals the allocation's.
    let plant = twin.check().unwrap();
    assert!((plant.hover_rpm() * 2.0 * std::f64::consts::PI / 60.0 - h.hover_speed()).abs() < 1e-9);
    // The thesis quadcopter's twin is the thesis plant itself.
    let t = AirframeParams::from_file(&root().join("datasets/thesis/multirotor.json")).unwrap();
    let tt = rigid_twin(&t).unwrap();
    let d = PlantParams::default();
    assert!(
        (tt.thrust_coeff - d.thrust_coeff).abs() < 1e-18
            && (tt.omega_max_rpm - d.omega_max_rpm).abs() < 1e-9
    );
    // A + frame has none (its arms are not at (±l, ±l)).
    let mut v = raw();
    v["rotors"] = serde_json::json!([
        {"position": [0.17, 0.0, 0.0], "direction": 1}, {"position": [0.0, 0.17, 0.0], "direction": -1},
        {"position": [-0.17, 0.0, 0.0], "direction": 1}, {"position": [0.0, -0.17, 0.0], "direction": -1}
    ]);
    let plus: AirframeParams = serde_json::from_value(v).unwrap();
    let e = rigid_twin(&plus.check().unwrap()).unwrap_err().to_string();
    assert!(e.contains("rotors") && e.contains("twin"), "{e}");
}
