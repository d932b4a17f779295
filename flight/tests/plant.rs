//! Physics sanity of the thesis quadcopter, sub-step convergence and the PD loop.

use anfis_flight::control::{Filtering, PdController, PdSet};
use anfis_flight::quad::dynamics::{derivative, mix, thrust_torques};
use anfis_flight::quad::sim::{simulate, Actuation, Command, Controller, Measurement, SimConfig};
use anfis_flight::quad::{idx, Plant, PlantParams, NX};

/// A state from (z [m]; φ, θ, ψ [rad]).
fn initial_state(z: f64, phi: f64, theta: f64, psi: f64) -> [f64; NX] {
    let mut s = [0.0; NX];
    s[idx::Z] = z;
    s[idx::PHI] = phi;
    s[idx::THETA] = theta;
    s[idx::PSI] = psi;
    s
}

/// Holds fixed motor speeds (rpm).
struct Fixed([f64; 4]);

impl Controller for Fixed {
    fn reset(&mut self, _m: &Measurement) {}
    fn step(&mut self, _m: &Measurement) -> Command {
        Command {
            actuation: Actuation::Rpm(self.0),
            e: [0.0; 4],
            de: [0.0; 4],
        }
    }
}

fn cfg(duration: f64) -> SimConfig {
    SimConfig {
        duration,
        ..SimConfig::default()
    }
}

#[test]
fn hover_holds() {
    let plant = Plant::default();
    let w = plant.hover_rpm();
    let f = simulate(&plant, &cfg(10.0), &[0.0; NX], &mut Fixed([w; 4])).unwrap();
    let last = f.rows.last().unwrap();
    for (i, v) in last.state.iter().enumerate() {
        assert!(v.abs() < 1e-9, "state[{i}] drifted to {v}");
    }
    // Hover ≈ 1666 µs (issue: ω_max = 10,000 rpm).
    assert!((last.pwm[0] - 1665.75).abs() < 0.01, "{}", last.pwm[0]);
}

#[test]
fn free_fall() {
    let plant = Plant::default();
    // No setpoint is held (motors off): only the model's domain can end the flight; with
    // the default setpoint z = 0 it would be lost at once, 100 m away.
    let open = SimConfig {
        z_setpoint: None,
        ..cfg(2.0)
    };
    let f = simulate(
        &plant,
        &open,
        &initial_state(100.0, 0.0, 0.0, 0.0),
        &mut Fixed([0.0; 4]),
    )
    .unwrap();
    assert!(f.lost.is_none());
    let last = f.rows.last().unwrap();
    let want = 100.0 - 0.5 * 9.81 * 2.0 * 2.0;
    assert!(
        (last.state[idx::Z] - want).abs() < 1e-9,
        "{}",
        last.state[idx::Z]
    );
    assert!((last.state[idx::VZ] + 9.81 * 2.0).abs() < 1e-9);
    // Motors at 0 rpm are at the lower PWM limit the whole time.
    assert!((f.saturated_s - 2.0).abs() < 1e-9, "{}", f.saturated_s);
}

#[test]
fn pure_yaw_torque_changes_only_psi() {
    let plant = Plant::default();
    let w2 = mix(&plant, &[plant.weight(), 0.0, 0.0, 1e-3]);
    let w = w2.map(f64::sqrt);
    let f = simulate(&plant, &cfg(2.0), &[0.0; NX], &mut Fixed(w)).unwrap();
    let last = f.rows.last().unwrap();
    for (i, v) in last.state.iter().enumerate() {
        if i == idx::PSI || i == idx::R {
            continue;
        }
        assert!(v.abs() < 1e-9, "state[{i}] = {v}");
    }
    // ψ = ½ (τψ/Izz) t².
    let want = 0.5 * 1e-3 / plant.izz * 4.0;
    assert!(
        (last.state[idx::PSI] - want).abs() < 1e-9,
        "{}",
        last.state[idx::PSI]
    );
}

#[test]
fn symmetric_inputs_give_no_roll() {
    let plant = Plant::default();
    // ω1 = ω2 and ω3 = ω4: a pure pitch torque, so roll must stay exactly zero.
    let w = [7000.0, 7000.0, 6500.0, 6500.0];
    let ft = thrust_torques(&plant, &w.map(|v| v * v));
    assert_eq!(ft[1], 0.0);
    let f = simulate(&plant, &cfg(1.0), &[0.0; NX], &mut Fixed(w)).unwrap();
    for r in &f.rows {
        assert_eq!(r.state[idx::PHI], 0.0);
        assert_eq!(r.state[idx::P], 0.0);
    }
}

#[test]
fn gyroscopic_coupling_present() {
    // With p and q nonzero, ṙ = (Ixx − Iyy) p q / Izz even without torque.
    let plant = Plant::default();
    let mut s = [0.0; NX];
    s[idx::P] = 1.0;
    s[idx::Q] = 2.0;
    let d = derivative(&plant, &s, &[plant.weight(), 0.0, 0.0, 0.0]);
    assert!((d[idx::R] - (plant.ixx - plant.iyy) * 2.0 / plant.izz).abs() < 1e-15);
}

fn thesis_flight(substeps: usize, init: [f64; NX]) -> Vec<[f64; NX]> {
    let plant = Plant::default();
    let cfg = SimConfig {
        substeps,
        ..SimConfig::default()
    };
    let mut pd = PdController::new(&plant, &PdSet::THESIS, &Filtering::THESIS, [0.0; 4]);
    simulate(&plant, &cfg, &init, &mut pd)
        .unwrap()
        .rows
        .iter()
        .map(|r| r.state)
        .collect()
}

#[test]
fn substep_convergence() {
    let d = |a: f64| a.to_radians();
    for init in [
        initial_state(2.0, d(15.0), d(15.0), d(15.0)),
        initial_state(2.0, d(30.0), d(-30.0), 0.0),
        initial_state(0.0, d(70.0), d(-60.0), d(20.0)),
    ] {
        let base = thesis_flight(anfis_flight::quad::sim::DEFAULT_SUBSTEPS, init);
        let fine = thesis_flight(2 * anfis_flight::quad::sim::DEFAULT_SUBSTEPS, init);
        assert_eq!(base.len(), 2001);
        let worst = base
            .iter()
            .zip(&fine)
            .flat_map(|(a, b)| {
                [idx::Z, idx::PHI, idx::THETA, idx::PSI].map(|i| (a[i] - b[i]).abs())
            })
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-6,
            "halving the sub-step moved the flight by {worst}"
        );
    }
}

#[test]
fn pd_stabilises_thesis_case_within_limits() {
    let d = |a: f64| a.to_radians();
    let rows = thesis_flight(2, initial_state(2.0, d(15.0), d(15.0), d(15.0)));
    let last = rows.last().unwrap();
    assert!(last.state_abs_max() < 0.2, "{last:?}");
    trait AbsMax {
        fn state_abs_max(&self) -> f64;
    }
    impl AbsMax for [f64; NX] {
        fn state_abs_max(&self) -> f64 {
            [idx::Z, idx::PHI, idx::THETA, idx::PSI]
                .iter()
                .map(|&i| self[i].abs())
                .fold(0.0, f64::max)
        }
    }
}

#[test]
fn divergence_is_reported_without_nan_rows() {
    let plant = Plant::default();
    // Full thrust on two motors, none on the others: the vehicle flips.
    let f = simulate(
        &plant,
        &cfg(20.0),
        &[0.0; NX],
        &mut Fixed([10_000.0, 0.0, 0.0, 10_000.0]),
    )
    .unwrap();
    assert!(f.lost.is_some());
    assert!(f.rows.iter().all(|r| r.state.iter().all(|v| v.is_finite())));
    assert!(f.into_result().is_err());
}

#[test]
fn motor_lag_slows_the_response() {
    let base = Plant::default();
    let lagged = PlantParams {
        motor_time_constant: 0.05,
        ..PlantParams::default()
    }
    .check()
    .unwrap();
    // Hover for the first tick (the lagged motors start at that command), then +10 %.
    struct Step(f64);
    impl Controller for Step {
        fn reset(&mut self, _m: &Measurement) {}
        fn step(&mut self, m: &Measurement) -> Command {
            let w = if m.t < 0.005 { self.0 } else { 1.1 * self.0 };
            Command {
                actuation: Actuation::Rpm([w; 4]),
                e: [0.0; 4],
                de: [0.0; 4],
            }
        }
    }
    let w = base.hover_rpm();
    let a = simulate(&base, &cfg(0.2), &[0.0; NX], &mut Step(w)).unwrap();
    let b = simulate(&lagged, &cfg(0.2), &[0.0; NX], &mut Step(w)).unwrap();
    assert!(b.rows[5].omega[0] < a.rows[5].omega[0]);
    let (za, zb) = (
        a.rows.last().unwrap().state[idx::Z],
        b.rows.last().unwrap().state[idx::Z],
    );
    assert!(zb < za && zb > 0.0, "{za} {zb}");
}

#[test]
fn noise_is_seeded() {
    let noisy = PlantParams {
        noise: anfis_flight::quad::NoiseParams {
            z: 0.01,
            angle: 0.001,
            seed: 7,
        },
        ..PlantParams::default()
    }
    .check()
    .unwrap();
    let run = || {
        let mut pd = PdController::new(&noisy, &PdSet::THESIS, &Filtering::THESIS, [0.0; 4]);
        simulate(
            &noisy,
            &cfg(2.0),
            &initial_state(1.0, 0.0, 0.0, 0.0),
            &mut pd,
        )
        .unwrap()
    };
    let (a, b) = (run(), run());
    assert_eq!(a, b);
    let clean = thesis_flight(2, initial_state(1.0, 0.0, 0.0, 0.0));
    assert_ne!(a.rows[100].state, clean[100]);
}

#[test]
fn bad_plant_values_are_rejected() {
    for (p, field) in [
        (
            PlantParams {
                mass: 0.0,
                ..PlantParams::default()
            },
            "mass",
        ),
        (
            PlantParams {
                omega_max_rpm: 6000.0,
                ..PlantParams::default()
            },
            "omega_max_rpm",
        ),
        (
            PlantParams {
                ixx: f64::NAN,
                ..PlantParams::default()
            },
            "ixx",
        ),
    ] {
        let e = p.check().unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    }
}

#[test]
fn a_flight_is_lost_when_it_falls_and_says_when() {
    use anfis_flight::quad::LossReason;
    let plant = Plant::default();
    // Falls from its setpoint with the motors off: 10 m below after √(2·10/g) = 1.43 s.
    let f = simulate(
        &plant,
        &cfg(5.0),
        &initial_state(0.0, 0.0, 0.0, 0.0),
        &mut Fixed([0.0; 4]),
    )
    .unwrap();
    let loss = f.lost.clone().expect("lost");
    assert!(matches!(loss.reason, LossReason::Altitude { .. }), "{loss}");
    assert!(
        (loss.t - (20.0f64 / 9.81).sqrt()).abs() < 0.011,
        "{}",
        loss.t
    );
    assert!(
        f.rows.last().unwrap().t < loss.t,
        "rows stop before the loss"
    );
    assert!(f
        .into_result()
        .unwrap_err()
        .to_string()
        .contains("altitude error"));
}
