//! Fixed-step closed-loop simulation: a controller sampled every `sample_time`, its
//! outputs held over the period (zero-order hold), the plant integrated with classic RK4
//! in `substeps` equal sub-steps per period.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::dynamics::{clip_squared, derivative, idx, mix, thrust_torques, NX};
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

/// Applies the actuator model: demanded actuation → clamped PWM → motor speed command.
fn actuate(plant: &Plant, a: &Actuation) -> ([f64; 4], [f64; 4], bool) {
    let w = match a {
        Actuation::Forces(u) => clip_squared(&mix(plant, u)),
        Actuation::Rpm(w) => w.map(|v| if v.is_finite() { v.max(0.0) } else { 0.0 }),
    };
    let mut pwm = [0.0; 4];
    let mut cmd = [0.0; 4];
    let mut sat = false;
    for k in 0..4 {
        let raw = plant.pwm_for_rpm(w[k]);
        let p = if raw.is_nan() {
            plant.pwm_min
        } else {
            raw.clamp(plant.pwm_min, plant.pwm_max)
        };
        sat |= p <= plant.pwm_min || p >= plant.pwm_max;
        pwm[k] = p;
        cmd[k] = plant.rpm_for_pwm(p);
    }
    (pwm, cmd, sat)
}

/// One classic Runge–Kutta step of length h for ẋ = f(x) (inputs held over the step):
/// x + h/6·(k₁ + 2k₂ + 2k₃ + k₄). The simulator's only integrator: the rigid body alone,
/// or the rigid body with the motor lag appended to the state.
#[inline]
pub fn rk4<const N: usize>(x: &[f64; N], h: f64, f: impl Fn(&[f64; N]) -> [f64; N]) -> [f64; N] {
    let axpy = |k: &[f64; N], a: f64| -> [f64; N] { std::array::from_fn(|i| x[i] + a * k[i]) };
    let k1 = f(x);
    let k2 = f(&axpy(&k1, 0.5 * h));
    let k3 = f(&axpy(&k2, 0.5 * h));
    let k4 = f(&axpy(&k3, h));
    std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Rigid body (12 states) followed by the four motor speeds (first-order lag
/// ω̇ = (ω_cmd − ω)/τ): the state the lagged simulation integrates.
const NL: usize = NX + 4;

fn with_lag(s: &[f64; NX], w: &[f64; 4]) -> [f64; NL] {
    std::array::from_fn(|i| if i < NX { s[i] } else { w[i - NX] })
}

fn lag_derivative(plant: &Plant, x: &[f64; NL], w_cmd: &[f64; 4]) -> [f64; NL] {
    let s: [f64; NX] = std::array::from_fn(|i| x[i]);
    let w: [f64; 4] = std::array::from_fn(|k| x[NX + k]);
    let ft = thrust_torques(plant, &w.map(|v| v * v));
    let ds = derivative(plant, &s, &ft);
    let tau = plant.motor_time_constant;
    std::array::from_fn(|i| {
        if i < NX {
            ds[i]
        } else {
            (w_cmd[i - NX] - w[i - NX]) / tau
        }
    })
}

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

/// Flies `controller` from `init` for `cfg.duration` seconds.
pub fn simulate(
    plant: &Plant,
    cfg: &SimConfig,
    init: &[f64; NX],
    controller: &mut dyn Controller,
) -> Result<Flight> {
    cfg.check()?;
    let periods = cfg.periods();
    let h = cfg.sample_time / cfg.substeps as f64;
    let lag = plant.motor_time_constant > 0.0;
    let mut sensor = Sensor::new(plant);
    let mut s = *init;
    let mut rows = Vec::with_capacity(periods + 1);
    let mut saturated = 0usize;
    if let Some(reason) = runaway(&s) {
        return Err(Error::at(
            "init",
            format!("initial state invalid: {reason}"),
        ));
    }
    let m0 = sensor.measure(0.0, &s);
    controller.reset(&m0);
    let mut omega: Option<[f64; 4]> = None;
    let mut lost = None;
    let mut watch = Watch::new(cfg.z_setpoint);
    for k in 0..=periods {
        let t = k as f64 * cfg.sample_time;
        if let Some(l) = watch.check(t, &s) {
            lost = Some(l);
            break;
        }
        let m = if k == 0 { m0 } else { sensor.measure(t, &s) };
        let cmd = controller.step(&m);
        let (pwm, w_cmd, sat) = actuate(plant, &cmd.actuation);
        // Without lag the motors follow the command at once; with lag they start at it.
        let w_now = if lag {
            *omega.get_or_insert(w_cmd)
        } else {
            w_cmd
        };
        let u = match cmd.actuation {
            Actuation::Forces(u) => u,
            Actuation::Rpm(_) => thrust_torques(plant, &w_cmd.map(|v| v * v)),
        };
        if !(u.iter().chain(&cmd.e).chain(&cmd.de).all(|v| v.is_finite())) {
            lost = Some(Loss {
                t,
                reason: LossReason::ControllerOutput,
            });
            break;
        }
        rows.push(Row {
            t,
            state: s,
            omega: w_now,
            pwm,
            u,
            e: cmd.e,
            de: cmd.de,
        });
        if k == periods {
            break;
        }
        saturated += sat as usize;
        if lag {
            let mut x = with_lag(&s, &w_now);
            for _ in 0..cfg.substeps {
                x = rk4(&x, h, |x| lag_derivative(plant, x, &w_cmd));
            }
            s = std::array::from_fn(|i| x[i]);
            omega = Some(std::array::from_fn(|k| x[NX + k]));
        } else {
            let ft = thrust_torques(plant, &w_cmd.map(|v| v * v));
            for _ in 0..cfg.substeps {
                s = rk4(&s, h, |s| derivative(plant, s, &ft));
            }
        }
    }
    Ok(Flight {
        rows,
        saturated_s: saturated as f64 * cfg.sample_time,
        lost,
    })
}

/// A controller in continuous time: its states integrate with the plant's, and its output
/// is evaluated at every integration stage (no sample-and-hold). The reference the
/// discrete realizations are measured against.
pub trait ContinuousController {
    /// The controller's states at t = 0 from the first measurement of (z, φ, θ, ψ).
    fn initial(&self, y: [f64; 4]) -> [f64; 4];
    /// (U, ẋ_c, e, ė) at measurement y and controller state x_c.
    fn output(&self, y: [f64; 4], xc: &[f64; 4]) -> ([f64; 4], [f64; 4], [f64; 4], [f64; 4]);
}

/// Flies a continuous-time controller from `init`: plant and controller states integrated
/// together by RK4 with `cfg.substeps` steps per `cfg.sample_time`, the actuators (mixer,
/// PWM clamp) applied at every stage; rows logged every `cfg.sample_time`. Motor lag and
/// sensor noise are not modelled here (an error names the plant field).
pub fn simulate_continuous(
    plant: &Plant,
    cfg: &SimConfig,
    init: &[f64; NX],
    controller: &dyn ContinuousController,
) -> Result<Flight> {
    cfg.check()?;
    if plant.motor_time_constant > 0.0 {
        return Err(Error::at(
            "motor_time_constant",
            "the continuous-time reference models no motor lag",
        ));
    }
    if plant.noise.z > 0.0 || plant.noise.angle > 0.0 {
        return Err(Error::at(
            "noise",
            "the continuous-time reference models no sensor noise",
        ));
    }
    if let Some(reason) = runaway(init) {
        return Err(Error::at(
            "init",
            format!("initial state invalid: {reason}"),
        ));
    }
    const NA: usize = NX + 4;
    let controlled = |s: &[f64; NA]| [s[idx::Z], s[idx::PHI], s[idx::THETA], s[idx::PSI]];
    let split = |x: &[f64; NA]| -> [f64; 4] { std::array::from_fn(|k| x[NX + k]) };
    let rhs = |x: &[f64; NA]| -> [f64; NA] {
        let (u, dxc, _, _) = controller.output(controlled(x), &split(x));
        let (_, w, _) = actuate(plant, &Actuation::Forces(u));
        let ft = thrust_torques(plant, &w.map(|v| v * v));
        let s: [f64; NX] = std::array::from_fn(|i| x[i]);
        let ds = derivative(plant, &s, &ft);
        std::array::from_fn(|i| if i < NX { ds[i] } else { dxc[i - NX] })
    };
    let xc0 = controller.initial([
        init[idx::Z],
        init[idx::PHI],
        init[idx::THETA],
        init[idx::PSI],
    ]);
    let mut x: [f64; NA] = std::array::from_fn(|i| if i < NX { init[i] } else { xc0[i - NX] });
    let periods = cfg.periods();
    let h = cfg.sample_time / cfg.substeps as f64;
    let mut rows = Vec::with_capacity(periods + 1);
    let (mut saturated, mut lost) = (0usize, None);
    let mut watch = Watch::new(cfg.z_setpoint);
    for k in 0..=periods {
        let t = k as f64 * cfg.sample_time;
        let s: [f64; NX] = std::array::from_fn(|i| x[i]);
        if let Some(l) = watch.check(t, &s) {
            lost = Some(l);
            break;
        }
        let (u, _, e, de) = controller.output(controlled(&x), &split(&x));
        if !(u.iter().chain(&e).chain(&de).all(|v| v.is_finite())) {
            lost = Some(Loss {
                t,
                reason: LossReason::ControllerOutput,
            });
            break;
        }
        let (pwm, w, sat) = actuate(plant, &Actuation::Forces(u));
        rows.push(Row {
            t,
            state: std::array::from_fn(|i| x[i]),
            omega: w,
            pwm,
            u,
            e,
            de,
        });
        if k == periods {
            break;
        }
        // Saturation is sampled at the period's start, as for the sampled controllers.
        saturated += sat as usize;
        for _ in 0..cfg.substeps {
            x = rk4(&x, h, rhs);
        }
    }
    Ok(Flight {
        rows,
        saturated_s: saturated as f64 * cfg.sample_time,
        lost,
    })
}
