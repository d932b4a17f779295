//! One axis of a multicopter's rate loop flown in closed loop at the gyro's rate: the
//! identified rate dynamics ([`AxisModel`]), the gyro path PX4 filters the rate through
//! and a rate controller ([`RateLaw`]: the vehicle's own PX4 PID, or any other), driven
//! by a rate-setpoint signal.
//!
//! The plant, per axis, from the normalized torque setpoint u to the body rate ω:
//!
//!   ω̇ = b·x − a·ω + c + δ(t),   τ·ẋ = u(t − d) − x,
//!
//! a rigid body's rate (the torque-to-acceleration gain b, rotor and air damping a, a
//! constant torque offset c — trim, centre-of-mass offset — and a disturbance δ) behind
//! the motors' first-order lag τ and a dead time d (ESC, motor and gyro-path latency
//! lumped together: a closed loop cannot tell them apart). Integrated exactly over each
//! tick for u held; the dead time interpolates the held outputs linearly, so a fit sees a
//! smooth cost in d.

use super::series::{AxisGains, GyroPath};
use crate::px4_autotune::LowPass2;

/// The identified rate dynamics of one axis (SI units; see the module's equation).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AxisModel {
    /// Control effectiveness b [rad/s² per unit of normalized torque].
    pub b: f64,
    /// Damping a [1/s].
    pub a: f64,
    /// Constant angular-acceleration offset c [rad/s²].
    pub c: f64,
    /// Actuator time constant τ [s].
    pub tau: f64,
    /// Dead time d [s].
    pub delay: f64,
}

/// What a rate controller sees each tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateInput {
    /// Rate setpoint [rad/s].
    pub sp: f64,
    /// Filtered rate [rad/s].
    pub w: f64,
    /// Filtered rate derivative [rad/s²].
    pub dw: f64,
    /// Tick [s].
    pub dt: f64,
}

/// A rate controller run at the gyro's rate.
pub trait RateLaw {
    /// Its state as the log had it at the start of a replay: the integrator `i` and the
    /// last output `u`.
    fn reset(&mut self, i: f64, u: f64);
    /// One tick: the normalized torque (before the ±1 limit).
    fn step(&mut self, x: RateInput) -> f64;
}

/// PX4's multicopter rate PID on one axis (`lib/rate_control` `RateControl::update` and
/// `updateIntegral`, `mc_rate_control`'s yaw output filter; PX4 v1.14–v1.16):
/// torque = P·e + ∫ − D·ω̇_f + FF·ω_sp with e = ω_sp − ω_f; after the output, the
/// integrator adds i_factor·I·e·dt, i_factor = max(0, 1 − (e/400°/s)²), limited to
/// ±INT_LIM, and does not integrate further into a saturated side (the allocator's
/// saturation flags, here |torque| ≥ 1 on the previous tick); yaw's output is low-passed
/// at MC_YAW_TQ_CUTOFF by an AlphaFilter (α = dt/(dt + 1/(2π·f_c))).
#[derive(Debug, Clone, PartialEq)]
pub struct Px4Pid {
    /// The gains.
    pub gains: AxisGains,
    integ: f64,
    out: f64,
    last: f64,
}

impl Px4Pid {
    /// The PID with zero state.
    pub fn new(gains: AxisGains) -> Px4Pid {
        Px4Pid {
            gains,
            integ: 0.0,
            out: 0.0,
            last: 0.0,
        }
    }
}

impl RateLaw for Px4Pid {
    fn reset(&mut self, i: f64, u: f64) {
        self.integ = i.clamp(-self.gains.int_lim, self.gains.int_lim);
        self.out = u;
        self.last = u;
    }

    fn step(&mut self, x: RateInput) -> f64 {
        let g = &self.gains;
        let mut e = x.sp - x.w;
        let raw = g.p * e + self.integ - g.d * x.dw + g.ff * x.sp;
        if self.last >= 1.0 {
            e = e.min(0.0);
        } else if self.last <= -1.0 {
            e = e.max(0.0);
        }
        let f = (1.0 - (e / 400f64.to_radians()).powi(2)).max(0.0);
        let next = self.integ + f * g.i * e * x.dt;
        if next.is_finite() {
            self.integ = next.clamp(-g.int_lim, g.int_lim);
        }
        self.out = if g.out_cutoff_hz > 0.0 {
            let alpha = x.dt / (x.dt + 1.0 / (2.0 * std::f64::consts::PI * g.out_cutoff_hz));
            self.out + alpha * (raw - self.out)
        } else {
            raw
        };
        self.last = self.out;
        self.out
    }
}

/// PX4's gyro path on one axis: the rate through a second-order Butterworth, its
/// derivative (backward difference of the filtered rate) through a first-order
/// AlphaFilter (`VehicleAngularVelocity::FilterAngularVelocity`/`FilterAngularAcceleration`).
#[derive(Debug, Clone)]
pub struct Gyro {
    lp: LowPass2,
    alpha: f64,
    prev: f64,
    dw: f64,
    fs: f64,
}

impl Gyro {
    /// The path at `g`'s rate and cut-offs.
    pub fn new(g: &GyroPath) -> Gyro {
        let dt = 1.0 / g.rate_hz;
        let alpha = if g.dgyro_cutoff_hz > 0.0 {
            dt / (dt + 1.0 / (2.0 * std::f64::consts::PI * g.dgyro_cutoff_hz))
        } else {
            1.0
        };
        Gyro {
            lp: LowPass2::new(g.rate_hz, g.gyro_cutoff_hz),
            alpha,
            prev: 0.0,
            dw: 0.0,
            fs: g.rate_hz,
        }
    }

    /// Settled at rate `w` with derivative `dw`.
    pub fn reset(&mut self, w: f64, dw: f64) {
        self.lp.reset(w);
        self.prev = w;
        self.dw = dw;
    }

    /// One gyro sample of the true rate: (filtered rate, filtered derivative).
    pub fn sample(&mut self, w: f64) -> (f64, f64) {
        let wf = self.lp.apply(w);
        let raw = (wf - self.prev) * self.fs;
        self.prev = wf;
        self.dw += self.alpha * (raw - self.dw);
        (wf, self.dw)
    }
}

/// The state of one axis's plant, its actuator lag and dead time.
#[derive(Debug, Clone)]
pub struct Plant {
    m: AxisModel,
    h: f64,
    lag: f64,
    decay: f64,
    /// Held outputs, newest last (enough for the dead time plus one tick).
    held: std::collections::VecDeque<f64>,
    /// Body rate [rad/s].
    pub w: f64,
    /// Actuator state.
    pub x: f64,
}

impl Plant {
    /// The plant of `m` ticked every `h` seconds, at rate `w` with the actuators settled
    /// at torque `u`.
    pub fn new(m: AxisModel, h: f64, w: f64, u: f64) -> Plant {
        let n = (m.delay / h).ceil() as usize + 2;
        Plant {
            m,
            h,
            lag: 1.0 - (-h / m.tau.max(1e-9)).exp(),
            decay: (-m.a * h).exp(),
            held: std::iter::repeat_n(u, n).collect(),
            w,
            x: u,
        }
    }

    /// The torque command of `m.delay` seconds ago.
    fn delayed(&self) -> f64 {
        let q = self.m.delay / self.h;
        let (k, f) = (q.floor() as usize, q - q.floor());
        let n = self.held.len();
        let at = |j: usize| self.held[n - 1 - j.min(n - 1)];
        at(k) * (1.0 - f) + at(k + 1) * f
    }

    /// One tick with torque `u` held and disturbance `dist` [rad/s²].
    pub fn step(&mut self, u: f64, dist: f64) {
        self.held.pop_front();
        self.held.push_back(u);
        let ud = self.delayed();
        self.x += self.lag * (ud - self.x);
        let m = &self.m;
        let acc = m.b * self.x + m.c + dist;
        // ω over the tick with the acceleration held: exact for the linear damping.
        self.w = if m.a.abs() * self.h > 1e-12 {
            self.w * self.decay + (1.0 - self.decay) / m.a * acc
        } else {
            self.w + self.h * acc
        };
    }
}

/// A replay's inputs: the setpoint signal and the rows (gyro-sample times) to record at.
#[derive(Debug, Clone, Copy)]
pub struct Drive<'a> {
    /// Setpoint times [s].
    pub sp_t: &'a [f64],
    /// Setpoint values [rad/s].
    pub sp: &'a [f64],
    /// The rows' times [s]; the flight starts at the first.
    pub t: &'a [f64],
    /// Disturbance per tick [rad/s²], if any (missing ticks are 0).
    pub dist: Option<&'a [f64]>,
}

/// The start state: rate, its filtered derivative, the integrator and torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Start {
    /// Rate [rad/s].
    pub w: f64,
    /// Filtered derivative [rad/s²].
    pub dw: f64,
    /// Integrator.
    pub i: f64,
    /// Torque.
    pub u: f64,
}

/// What a flight recorded at each row: the filtered rate and the torque the controller
/// commanded (after the ±1 limit), and how many ticks were saturated.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Flown {
    /// Filtered rate per row [rad/s].
    pub w: Vec<f64>,
    /// Torque per row.
    pub u: Vec<f64>,
    /// Ticks with |torque| ≥ 1.
    pub saturated: usize,
    /// Ticks flown.
    pub ticks: usize,
}

/// Flies `law` on plant `m` at gyro path `g` from `start`, driven by `drive`'s setpoint
/// (linearly interpolated between logged samples: PX4 computes it faster than it logs it),
/// recording at each row. A rate beyond 1,000 rad/s stops the flight (the remaining rows
/// record NaN: a diverged flight).
pub fn fly(
    m: &AxisModel,
    g: &GyroPath,
    law: &mut dyn RateLaw,
    start: Start,
    drive: Drive,
) -> Flown {
    let h = 1.0 / g.rate_hz;
    let mut gyro = Gyro::new(g);
    gyro.reset(start.w, start.dw);
    law.reset(start.i, start.u);
    let mut plant = Plant::new(*m, h, start.w, start.u);
    let t0 = drive.t.first().copied().unwrap_or(0.0);
    let mut out = Flown {
        w: Vec::with_capacity(drive.t.len()),
        u: Vec::with_capacity(drive.t.len()),
        ..Default::default()
    };
    let mut row = 0;
    let mut tick = 0usize;
    let mut wf = start.w;
    let mut u = start.u;
    while row < drive.t.len() {
        let t = t0 + tick as f64 * h;
        if tick > 0 {
            let (w, dw) = gyro.sample(plant.w);
            wf = w;
            let sp = super::series::interp(drive.sp_t, drive.sp, t);
            u = law.step(RateInput { sp, w, dw, dt: h });
        }
        let lim = u.clamp(-1.0, 1.0);
        out.saturated += usize::from(u.abs() >= 1.0);
        while row < drive.t.len() && drive.t[row] <= t + 0.5 * h {
            out.w.push(wf);
            out.u.push(lim);
            row += 1;
        }
        let dist = drive.dist.and_then(|d| d.get(tick)).copied().unwrap_or(0.0);
        plant.step(if lim.is_finite() { lim } else { 0.0 }, dist);
        tick += 1;
        if !plant.w.is_finite() || plant.w.abs() > 1_000.0 {
            out.w.resize(drive.t.len(), f64::NAN);
            out.u.resize(drive.t.len(), f64::NAN);
            break;
        }
    }
    out.ticks = tick;
    out
}
