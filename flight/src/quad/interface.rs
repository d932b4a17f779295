//! What passes between a controller and the simulator, whichever physics flies: the
//! controller interface (measurement in, command out), the flight's settings, its rows
//! and the sensor. [`super::sim`] flies the thesis's model, [`super::aero`] an airframe's.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::dynamics::{idx, NX};
use super::loss::{runaway, Loss, LossReason, Watch};
use super::params::Plant;
use anfis::error::{Error, Result};

/// The thesis's controller sample time [s] ("a sample time of 0.01 seconds").
pub const THESIS_SAMPLE_TIME: f64 = 0.01;

/// The thesis's closed-loop flight length [s] ("the simulation progress at a sample time
/// of 0.01 seconds to a total of 20 seconds"): every verification flight lasts this long.
pub const THESIS_DURATION: f64 = 20.0;

/// Default RK4 sub-steps per control period (h = 5 ms). The inputs are held over each
/// period, so RK4 is already converged: the test `substep_convergence` (tests/plant.rs)
/// shows halving h changes z and the Euler angles of the 20 s thesis flights by < 1e-6
/// (measured: ~1e-13). Two sub-steps rather than one keep RK4 well inside its stability
/// region when the optional motor lag (time constants down to ~5 ms) is switched on.
pub const DEFAULT_SUBSTEPS: usize = 2;

/// What the controller sees each tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Time [s].
    pub t: f64,
    /// Altitude z [m] (with sensor noise when enabled).
    pub z: f64,
    /// Euler angles (φ, θ, ψ) [rad] (with sensor noise when enabled).
    pub euler: [f64; 3],
}

impl Measurement {
    /// The four controlled quantities (z, φ, θ, ψ).
    pub fn controlled(&self) -> [f64; 4] {
        [self.z, self.euler[0], self.euler[1], self.euler[2]]
    }
}

/// What a controller asks of the actuators for one period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Actuation {
    /// U = (F, τφ, τθ, τψ), converted by the mixer.
    Forces([f64; 4]),
    /// Motor speeds [rpm] directly (open-loop signal generator).
    Rpm([f64; 4]),
}

/// One controller output: the actuation and the per-axis (e, ė) it was computed from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// What to apply over the next period.
    pub actuation: Actuation,
    /// Errors e = desired − actual for (z, φ, θ, ψ); zero for open-loop.
    pub e: [f64; 4],
    /// Filtered error derivatives ė for (z, φ, θ, ψ).
    pub de: [f64; 4],
}

/// A discrete-time controller in the loop.
pub trait Controller {
    /// Called once before the first tick with the initial measurement.
    fn reset(&mut self, m: &Measurement);
    /// One control tick.
    fn step(&mut self, m: &Measurement) -> Command;
}

/// Simulation settings.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Control period [s].
    pub sample_time: f64,
    /// RK4 sub-steps per period.
    pub substeps: usize,
    /// Flight duration [s].
    pub duration: f64,
    /// The altitude a controlled flight holds [m]: what its loss is judged against
    /// ([`super::loss`]); `None` for a flight with no controller (the open-loop signal
    /// generator), judged by the model's domain alone.
    pub z_setpoint: Option<f64>,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            sample_time: THESIS_SAMPLE_TIME,
            substeps: DEFAULT_SUBSTEPS,
            duration: THESIS_DURATION,
            z_setpoint: Some(0.0),
        }
    }
}

impl SimConfig {
    /// Checks that the settings describe a runnable flight.
    pub fn check(&self) -> Result<()> {
        if !(self.sample_time.is_finite() && self.sample_time > 0.0) {
            return Err(Error::at("sample_time", "must be a finite number > 0"));
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(Error::at("duration", "must be a finite number > 0"));
        }
        if self.substeps == 0 || self.substeps > 10_000 {
            return Err(Error::at("substeps", "must be between 1 and 10000"));
        }
        if self.z_setpoint.is_some_and(|z| !z.is_finite()) {
            return Err(Error::at("z_setpoint", "must be finite"));
        }
        // A flight keeps every row in memory (about 260 bytes each): 1e7 rows ≈ 2.6 GB.
        if self.duration / self.sample_time > 1.0e7 {
            return Err(Error::at(
                "duration",
                "more than 1e7 control periods in one flight",
            ));
        }
        Ok(())
    }

    /// Number of control periods (rows are one more: t = 0 … duration).
    pub fn periods(&self) -> usize {
        (self.duration / self.sample_time - 1e-9).ceil() as usize
    }
}

/// One row of a flight log, taken at the start of a control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Time [s].
    pub t: f64,
    /// Rigid-body state at t.
    pub state: [f64; NX],
    /// Motor speeds [rpm] at t (equal to the command when there is no motor lag).
    pub omega: [f64; 4],
    /// PWM commands [µs] held over [t, t + Ts), clamped to the limits.
    pub pwm: [f64; 4],
    /// The controller's U (for open-loop: thrust and torques of the commanded speeds).
    pub u: [f64; 4],
    /// e per axis (z, φ, θ, ψ).
    pub e: [f64; 4],
    /// ė per axis.
    pub de: [f64; 4],
}

/// A simulated flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Flight {
    /// Rows at t = 0, Ts, 2Ts, …; never contains a non-finite value.
    pub rows: Vec<Row>,
    /// Time spent with any motor at a PWM limit [s].
    pub saturated_s: f64,
    /// Set when the flight was lost ([`super::loss`]); rows stop before that point.
    pub lost: Option<Loss>,
}

impl Flight {
    /// Turns a lost flight into an error.
    pub fn into_result(self) -> Result<Flight> {
        match &self.lost {
            Some(l) => Err(Error::Lost(l.to_string())),
            None => Ok(self),
        }
    }
}

/// The sensor: the state's z and Euler angles, with the plant's noise.
struct Sensor {
    rng: Option<(ChaCha8Rng, Normal<f64>, Normal<f64>)>,
}

impl Sensor {
    fn new(plant: &Plant) -> Sensor {
        let n = &plant.noise;
        let rng = (n.z > 0.0 || n.angle > 0.0).then(|| {
            (
                ChaCha8Rng::seed_from_u64(n.seed),
                Normal::new(0.0, n.z).expect("checked sigma"),
                Normal::new(0.0, n.angle).expect("checked sigma"),
            )
        });
        Sensor { rng }
    }

    fn measure(&mut self, t: f64, s: &[f64; NX]) -> Measurement {
        let mut m = Measurement {
            t,
            z: s[idx::Z],
            euler: [s[idx::PHI], s[idx::THETA], s[idx::PSI]],
        };
        if let Some((rng, nz, na)) = &mut self.rng {
            m.z += nz.sample(rng);
            for a in &mut m.euler {
                *a += na.sample(rng);
            }
        }
        m
    }
}

/// What one period's command does to the vehicle, as its row records it.
pub(super) struct Applied {
    /// PWM [µs] per motor, clamped.
    pub pwm: [f64; 4],
    /// The controller's U (open loop: the thrust and torques of the commanded speeds).
    pub u: [f64; 4],
    /// Motor speeds [rpm] at the period's start.
    pub omega: [f64; 4],
    /// Whether a motor is at a PWM limit.
    pub saturated: bool,
}

/// A physics the fixed-step loop ([`fly`]) flies: the thesis's model or an airframe's.
pub(super) trait Vehicle {
    /// The state as the thesis writes it (position, velocity, Z-Y-X Euler angles, rates).
    fn state(&self) -> [f64; NX];
    /// Takes the period's actuation, held until the next.
    fn command(&mut self, a: &Actuation) -> Applied;
    /// Integrates one control period under the held command.
    fn advance(&mut self, cfg: &SimConfig);
}

/// The one closed loop: each period the sensor reads the vehicle, the controller
/// answers, the row is logged at the period's start, the vehicle flies the period; the
/// loss rule stops the flight.
pub(super) fn fly(
    plant: &Plant,
    cfg: &SimConfig,
    vehicle: &mut dyn Vehicle,
    controller: &mut dyn Controller,
) -> Result<Flight> {
    let periods = cfg.periods();
    let mut sensor = Sensor::new(plant);
    if let Some(reason) = runaway(&vehicle.state()) {
        return Err(Error::at(
            "init",
            format!("initial state invalid: {reason}"),
        ));
    }
    let m0 = sensor.measure(0.0, &vehicle.state());
    controller.reset(&m0);
    let (mut rows, mut saturated, mut lost) = (Vec::with_capacity(periods + 1), 0usize, None);
    let mut watch = Watch::new(cfg.z_setpoint);
    for k in 0..=periods {
        let t = k as f64 * cfg.sample_time;
        let s = vehicle.state();
        if let Some(l) = watch.check(t, &s) {
            lost = Some(l);
            break;
        }
        let m = if k == 0 { m0 } else { sensor.measure(t, &s) };
        let cmd = controller.step(&m);
        let a = vehicle.command(&cmd.actuation);
        if !(a
            .u
            .iter()
            .chain(&cmd.e)
            .chain(&cmd.de)
            .all(|v| v.is_finite()))
        {
            lost = Some(Loss {
                t,
                reason: LossReason::ControllerOutput,
            });
            break;
        }
        rows.push(Row {
            t,
            state: s,
            omega: a.omega,
            pwm: a.pwm,
            u: a.u,
            e: cmd.e,
            de: cmd.de,
        });
        if k == periods {
            break;
        }
        saturated += a.saturated as usize;
        vehicle.advance(cfg);
    }
    Ok(Flight {
        rows,
        saturated_s: saturated as f64 * cfg.sample_time,
        lost,
    })
}
