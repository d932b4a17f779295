//! What PX4's multicopter autotune (`mc_autotune_attitude_control`) would estimate from a
//! rate loop's data and the gains it would compute from that estimate — the PX4 views an
//! identified vehicle is reported beside.
//!
//! Semantics followed (PX4-Autopilot, read for behaviour; this is our own code):
//! * `lib/system_identification`: the input (torque setpoint × input scale, the scale
//!   1/(MC_*RATE_P · MC_*RATE_K)) and the output (body rate) are each low-passed by a
//!   second-order Butterworth (`LowPassFilter2p`) at IMU_GYRO_CUTOFF, then high-passed at
//!   0.5 Hz (y ← α·y + α·(x − x₋₁), α = fs/(fs + 2π·0.5)), the filters initialized on the
//!   first sample; `ArxRls<2, 2, 1>` — recursive least squares of the ARX model
//!   y(k) = −a₁y(k−1) − a₂y(k−2) + b₀u(k−1) + b₁u(k−2) + b₂u(k−3) with covariance
//!   started at 10⁴·I, forgetting factor λ = 1 − model_dt/60 s, no update until its
//!   registers are full — updated every `scaler`-th filtered sample, model_dt = scaler ×
//!   the sample interval, scaler = max(⌊max(1/(2·IMU_GYRO_CUTOFF), dt)/dt⌋, 1).
//! * the module rescales b₀…b₂ by the input scale: num = (b₀, b₁, b₂), den = (1, a₁, a₂);
//! * `lib/pid_design::computePidGmvc(num, den, model_dt, σ, δ = 0, λ = 0.7)` (Yamamoto,
//!   Fujii and Kaneda 1998), σ = MC_AT_RISE_TIME (0.14 s by default) for roll and pitch,
//!   0.2 s for yaw; a kd in (−0.001, 0) becomes 0; rate gains P = kc, I = kc·ki,
//!   D = kc·kd; attitude P = clamp(1/(rad(60°)·kc), 2, 6.5).
//!
//! PX4 computes in f32; this in f64 (the gains agree to float precision).

use serde::{Deserialize, Serialize};

/// PX4's default MC_AT_RISE_TIME [s] (roll and pitch).
pub const RISE_TIME_S: f64 = 0.14;
/// The rise time PX4's autotune uses for yaw [s].
pub const YAW_RISE_TIME_S: f64 = 0.2;
/// The RLS forgetting time constant [s].
pub const FORGETTING_S: f64 = 60.0;
/// The band-pass's high-pass corner [Hz].
pub const HIGH_PASS_HZ: f64 = 0.5;

/// PX4's `LowPassFilter2p`: a second-order Butterworth low-pass in direct form II;
/// disabled (a pass-through) when the cut-off is not inside (0, fs/2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowPass2 {
    b: [f64; 3],
    a: [f64; 2],
    d: [f64; 2],
}

impl LowPass2 {
    /// The filter for sample rate `fs` and cut-off `fc` [Hz].
    pub fn new(fs: f64, fc: f64) -> LowPass2 {
        if !(fs > 0.0 && fc > 0.0 && fc < fs / 2.0) {
            return LowPass2 {
                b: [1.0, 0.0, 0.0],
                a: [0.0; 2],
                d: [0.0; 2],
            };
        }
        let ohm = (std::f64::consts::PI * fc / fs).tan();
        let k = 2.0 * std::f64::consts::FRAC_PI_4.cos() * ohm;
        let c = 1.0 + k + ohm * ohm;
        let b0 = ohm * ohm / c;
        LowPass2 {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (ohm * ohm - 1.0) / c, (1.0 - k + ohm * ohm) / c],
            d: [0.0; 2],
        }
    }

    /// One sample in, one out (a non-finite state is replaced by the sample, as PX4 does).
    pub fn apply(&mut self, x: f64) -> f64 {
        let mut d0 = x - self.d[0] * self.a[0] - self.d[1] * self.a[1];
        if !d0.is_finite() {
            d0 = x;
        }
        let y = d0 * self.b[0] + self.d[0] * self.b[1] + self.d[1] * self.b[2];
        self.d = [d0, self.d[0]];
        y
    }

    /// The state of a filter that has seen `x` forever.
    pub fn reset(&mut self, x: f64) {
        let g = self.b.iter().sum::<f64>();
        let v = if g.abs() > 0.0 { x / g } else { x };
        self.d = [v, v];
    }
}

/// PX4's `ArxRls<2, 2, 1>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ArxRls {
    p: [[f64; 5]; 5],
    theta: [f64; 5],
    u: [f64; 4],
    y: [f64; 3],
    samples: usize,
    lambda: f64,
}

impl ArxRls {
    /// Started from θ = 0, P = 10⁴·I, with forgetting factor `lambda`.
    pub fn new(lambda: f64) -> ArxRls {
        let mut p = [[0.0; 5]; 5];
        for (i, row) in p.iter_mut().enumerate() {
            row[i] = 1e4;
        }
        ArxRls {
            p,
            theta: [0.0; 5],
            u: [0.0; 4],
            y: [0.0; 3],
            samples: 0,
            lambda,
        }
    }

    /// [a₁, a₂, b₀, b₁, b₂].
    pub fn coefficients(&self) -> [f64; 5] {
        self.theta
    }

    /// The diagonal of P (PX4's convergence test reads it).
    pub fn variances(&self) -> [f64; 5] {
        std::array::from_fn(|i| self.p[i][i])
    }

    /// One input/output pair.
    pub fn update(&mut self, u: f64, y: f64) {
        self.y = [self.y[1], self.y[2], y];
        self.u = [self.u[1], self.u[2], self.u[3], u];
        if self.samples <= 5 {
            self.samples += 1;
        }
        // PX4 waits until its registers (M + N + D + 1 = 6 samples) are full.
        if self.samples <= 5 {
            return;
        }
        let phi = [-self.y[1], -self.y[0], self.u[2], self.u[1], self.u[0]];
        let pphi: [f64; 5] = std::array::from_fn(|i| (0..5).map(|j| self.p[i][j] * phi[j]).sum());
        let denom = self.lambda + (0..5).map(|i| phi[i] * pphi[i]).sum::<f64>();
        // P ← (P − P·φ·φᵀ·P / (λ + φᵀPφ)) / λ, with P symmetric so φᵀP = (Pφ)ᵀ.
        for i in 0..5 {
            for j in 0..5 {
                self.p[i][j] = (self.p[i][j] - pphi[i] * pphi[j] / denom) / self.lambda;
            }
        }
        let innovation = self.y[2] - (0..5).map(|i| phi[i] * self.theta[i]).sum::<f64>();
        let gain: [f64; 5] = std::array::from_fn(|i| (0..5).map(|j| self.p[i][j] * phi[j]).sum());
        for (t, g) in self.theta.iter_mut().zip(gain) {
            *t += g * innovation;
        }
    }
}

/// The ARX(2, 2, 1) model as PX4's autotune reports it, b rescaled by the input scale.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arx {
    /// Denominator 1 + a₁q⁻¹ + a₂q⁻².
    pub a1: f64,
    /// See `a1`.
    pub a2: f64,
    /// Numerator b₀ + b₁q⁻¹ + b₂q⁻² (after one sample of delay).
    pub b0: f64,
    /// See `b0`.
    pub b1: f64,
    /// See `b0`.
    pub b2: f64,
    /// Its sample time, model_dt [s].
    pub dt: f64,
}

/// The gains PX4's autotune computes from an [`Arx`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AutotuneGains {
    /// Standard-form gain.
    pub kc: f64,
    /// Integral gain 1/Tᵢ (after PX4's division by 5).
    pub ki: f64,
    /// Derivative time T_d.
    pub kd: f64,
    /// Rate P (parallel form) = kc.
    pub p: f64,
    /// Rate I = kc·ki.
    pub i: f64,
    /// Rate D = kc·kd.
    pub d: f64,
    /// Attitude P = clamp(1/(rad(60°)·kc), 2, 6.5).
    pub att_p: f64,
}

/// `computePidGmvc`: [kc, ki, kd] of the General Minimum Variance Control design for the
/// plant num/den at `dt`, rise time `sigma` (clamped to [0.01, 1]), damping index `delta`
/// ([0, 1]) and detuning `lambda` ([0, 10]); zeros when ν vanishes, as PX4 returns.
pub fn compute_pid_gmvc(
    num: [f64; 3],
    den: [f64; 3],
    dt: f64,
    sigma: f64,
    delta: f64,
    lambda: f64,
) -> [f64; 3] {
    let sigma = sigma.clamp(0.01, 1.0);
    let delta = delta.clamp(0.0, 1.0);
    let lambda = lambda.clamp(0.0, 10.0);
    let (a1, a2) = (den[1], den[2]);
    let rho = dt / sigma;
    let mu = 0.25 * (1.0 - delta) + 0.51 * delta;
    let p1 = -2.0 * (-rho / (2.0 * mu)).exp() * ((4.0 * mu - 1.0).sqrt() * rho / (2.0 * mu)).cos();
    let p2 = (-rho / mu).exp();
    let e1 = -a1 + p1 + 1.0;
    let f0 = -a1 * e1 + a1 - a2 + e1 + p2;
    let f1 = a1 * e1 - a2 * e1 + a2;
    let f2 = a2 * e1;
    let nu = lambda + (e1 + 1.0) * (num[0] + num[1] + num[2]);
    if nu.abs() < f32::EPSILON as f64 {
        return [0.0; 3];
    }
    let kc = -(f1 + 2.0 * f2) / nu;
    // PX4 divides ki by 5: "not part of the original implementation but is required to
    // produce reasonable gains".
    let ki = -(f0 + f1 + f2) / (dt * (f1 + 2.0 * f2)) / 5.0;
    let kd = -dt * f2 / (f1 + 2.0 * f2);
    [kc, ki, kd]
}

/// The gains PX4's autotune computes from `arx` with rise time `sigma` (σ = 0.14 s roll
/// and pitch by default, [`YAW_RISE_TIME_S`] for yaw), δ = 0, λ = 0.7.
pub fn autotune_gains(arx: &Arx, sigma: f64) -> AutotuneGains {
    let [kc, ki, mut kd] = compute_pid_gmvc(
        [arx.b0, arx.b1, arx.b2],
        [1.0, arx.a1, arx.a2],
        arx.dt,
        sigma,
        0.0,
        0.7,
    );
    if kd < 0.0 && kd > -0.001 {
        kd = 0.0;
    }
    AutotuneGains {
        kc,
        ki,
        kd,
        p: kc,
        i: kc * ki,
        d: kc * kd,
        att_p: (1.0 / (60f64.to_radians() * kc)).clamp(2.0, 6.5),
    }
}

/// PX4's system identification fed one axis of a rate loop: `u` the torque setpoint,
/// `y` the body rate, sampled every `dt` seconds; `gyro_cutoff` IMU_GYRO_CUTOFF [Hz];
/// `input_scale` 1/(MC_*RATE_P·MC_*RATE_K). The model PX4 would hold after the last
/// sample, or `None` for fewer samples than its registers need.
pub fn estimate(u: &[f64], y: &[f64], dt: f64, gyro_cutoff: f64, input_scale: f64) -> Option<Arx> {
    if !(dt > 0.0 && dt.is_finite()) || u.len() != y.len() {
        return None;
    }
    let fs = 1.0 / dt;
    let scaler = (((1.0 / (2.0 * gyro_cutoff)).max(dt) / dt) as usize).max(1);
    let model_dt = scaler as f64 * dt;
    let alpha = fs / (fs + 2.0 * std::f64::consts::PI * HIGH_PASS_HZ);
    let (mut lu, mut ly) = (
        LowPass2::new(fs, gyro_cutoff),
        LowPass2::new(fs, gyro_cutoff),
    );
    let mut rls = ArxRls::new(1.0 - model_dt / FORGETTING_S);
    let (mut hu, mut hy, mut pu, mut py) = (0.0, 0.0, 0.0, 0.0);
    let mut updates = 0usize;
    for (k, (&uk, &yk)) in u.iter().zip(y).enumerate() {
        let uk = input_scale * uk;
        if k == 0 {
            lu.reset(uk);
            ly.reset(yk);
            (pu, py) = (uk, yk);
        } else {
            let (fu, fy) = (lu.apply(uk), ly.apply(yk));
            hu = alpha * hu + alpha * (fu - pu);
            hy = alpha * hy + alpha * (fy - py);
            (pu, py) = (fu, fy);
        }
        // The module counts every sample and updates the model on each scaler-th one.
        if (k + 1) % scaler == 0 {
            rls.update(hu, hy);
            updates += 1;
        }
    }
    if updates <= 5 {
        return None;
    }
    let c = rls.coefficients();
    Some(Arx {
        a1: c[0],
        a2: c[1],
        b0: c[2] * input_scale,
        b1: c[3] * input_scale,
        b2: c[4] * input_scale,
        dt: model_dt,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gmvc_matches_px4s_own_unit_test() {
        // PX4's pid_design_test: num (0.0098, −0.162, 0.147), den (1, −1.814, 0.822),
        // dt 0.004, σ 0.1, δ 1, λ 0.5 → kc 0.129 (±0.001), ki 11.911/5 (±0.001),
        // kd 0.0463 (±0.0001).
        let [kc, ki, kd] = compute_pid_gmvc(
            [0.0098, -0.162, 0.147],
            [1.0, -1.814, 0.822],
            0.004,
            0.1,
            1.0,
            0.5,
        );
        assert!((kc - 0.129).abs() < 0.001, "{kc}");
        assert!((ki - 11.911 / 5.0).abs() < 0.001, "{ki}");
        assert!((kd - 0.0463).abs() < 0.0001, "{kd}");
    }

    #[test]
    fn rls_recovers_a_known_arx_system() {
        // y(k) = 1.6y(k−1) − 0.64y(k−2) + 0.02u(k−1) + 0.01u(k−2) + 0.005u(k−3), driven
        // by a seeded ±1 sequence.
        let mut rls = ArxRls::new(1.0);
        let (mut y, mut u) = ([0.0f64; 3], [0.0f64; 4]);
        let mut s = 12345u64;
        for _ in 0..4000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let uk = if s >> 63 == 1 { 1.0 } else { -1.0 };
            let yk = 1.6 * y[2] - 0.64 * y[1] + 0.02 * u[3] + 0.01 * u[2] + 0.005 * u[1];
            rls.update(uk, yk);
            y = [y[1], y[2], yk];
            u = [u[1], u[2], u[3], uk];
        }
        let c = rls.coefficients();
        let want = [-1.6, 0.64, 0.02, 0.01, 0.005];
        // Noise-free data: what is left is the prior P₀ = 10⁴·I, ~1e-4 relative here.
        for (a, b) in c.iter().zip(want) {
            assert!((a - b).abs() < 1e-3 * b.abs(), "{c:?}");
        }
        assert!(rls.variances().iter().all(|v| *v < 1.0));
    }

    #[test]
    fn the_low_pass_is_butterworth_and_resets_to_steady_state() {
        let mut f = LowPass2::new(1000.0, 50.0);
        f.reset(2.0);
        assert!((f.apply(2.0) - 2.0).abs() < 1e-12);
        // −3 dB at the cut-off: a 50 Hz sine settles to 1/√2 of its amplitude.
        let mut g = LowPass2::new(1000.0, 50.0);
        let peak = (0..4000)
            .map(|k| g.apply((2.0 * std::f64::consts::PI * 50.0 * k as f64 / 1000.0).sin()))
            .skip(3000)
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            (peak - std::f64::consts::FRAC_1_SQRT_2).abs() < 0.01,
            "{peak}"
        );
        assert_eq!(LowPass2::new(100.0, 80.0).apply(3.0), 3.0);
    }

    #[test]
    fn autotune_gains_follow_pxs_rules() {
        let arx = Arx {
            a1: -1.814,
            a2: 0.822,
            b0: 0.0098,
            b1: -0.162,
            b2: 0.147,
            dt: 0.004,
        };
        let g = autotune_gains(&arx, RISE_TIME_S);
        let [kc, ki, kd] = compute_pid_gmvc(
            [0.0098, -0.162, 0.147],
            [1.0, -1.814, 0.822],
            0.004,
            0.14,
            0.0,
            0.7,
        );
        assert_eq!((g.kc, g.ki), (kc, ki));
        assert_eq!(g.kd, if kd < 0.0 && kd > -0.001 { 0.0 } else { kd });
        assert_eq!((g.p, g.i, g.d), (kc, kc * ki, kc * g.kd));
        assert!((2.0..=6.5).contains(&g.att_p));
    }
}
