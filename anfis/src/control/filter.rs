//! The derivative filter of the thesis's PD form, u = Kp·e + Kd·N·s/(s+N)·e, discretized
//! exactly at the control rate.
//!
//! The filter state x_f obeys ẋ_f = N(e − x_f) and the filtered derivative is
//! ė = N(e − x_f). With e held over a period Ts (zero-order hold) the exact update is
//! x_f ← a·x_f + (1 − a)·e with a = exp(−N·Ts).
//!
//! ė is the continuous filter's output sampled at the start of each period, just after
//! the new error sample is applied. For a slowly varying error this sampled-data filter
//! has a low-frequency gain of N·Ts/(1 − e^{−N·Ts}) (≈ 1.678 for the thesis's N = 114.286
//! and Ts = 0.01 s) rather than the continuous filter's 1: part of the difference between
//! this discrete controller and the thesis's continuous Simulink one.
//!
//! This is the simulator's only implementation of ė: datasets, the PD and ANFIS
//! controllers compute it here; the generated firmware re-implements the same update in
//! single precision (anfis-codegen), and a test holds the two together.

use serde::{Deserialize, Serialize};

/// The thesis's filter coefficient N (Table "Coefficient values for the PD controllers").
pub const THESIS_N: f64 = 114.286;

/// Initial filter state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FilterInit {
    /// x_f(0) = e(0): ė(0) = 0, no derivative kick (the default).
    #[default]
    Error,
    /// x_f(0) = 0: ė(0) = N·e(0), Simulink's default initial condition.
    Zero,
}

/// How a controller computes ė: the filter every flight of a dataset used, recorded in
/// the model's provenance so the closed loop and the firmware compute ė the same way.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilterSettings {
    /// Filter coefficient N [1/s].
    pub n: f64,
    /// Controller sample time [s].
    pub sample_time: f64,
    /// Initial filter state.
    #[serde(rename = "filter_init")]
    pub init: FilterInit,
}

impl FilterSettings {
    /// Checks N > 0 and Ts > 0 (finite); errors name the field.
    pub fn check(&self) -> crate::Result<()> {
        for (name, v) in [("n", self.n), ("sample_time", self.sample_time)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(crate::Error::at(
                    name,
                    format!("must be a finite number > 0, got {v}"),
                ));
            }
        }
        Ok(())
    }

    /// Four filters (z, φ, θ, ψ) with these settings, holding `setpoint`.
    pub fn signals(&self, setpoint: [f64; 4]) -> ErrorSignals {
        ErrorSignals::new([self.n; 4], self.sample_time, self.init, setpoint)
    }
}

/// One filtered differentiator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DerivativeFilter {
    n: f64,
    a: f64,
    xf: f64,
    init: FilterInit,
}

impl DerivativeFilter {
    /// A filter with coefficient `n` [1/s] sampled every `ts` seconds.
    pub fn new(n: f64, ts: f64, init: FilterInit) -> Self {
        DerivativeFilter {
            n,
            a: (-n * ts).exp(),
            xf: 0.0,
            init,
        }
    }

    /// Sets the state from the first error sample.
    pub fn reset(&mut self, e0: f64) {
        self.xf = match self.init {
            FilterInit::Error => e0,
            FilterInit::Zero => 0.0,
        };
    }

    /// Returns ė for this tick's error and advances the state by one period.
    #[inline]
    pub fn step(&mut self, e: f64) -> f64 {
        let de = self.n * (e - self.xf);
        self.xf = self.a * self.xf + (1.0 - self.a) * e;
        de
    }

    /// The current filter state x_f.
    pub fn state(&self) -> f64 {
        self.xf
    }
}

/// Errors and filters for the four controlled axes (z, φ, θ, ψ), shared by every
/// controller that needs (e, ė).
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorSignals {
    filters: [DerivativeFilter; 4],
    /// Desired (z, φ, θ, ψ).
    pub setpoint: [f64; 4],
}

impl ErrorSignals {
    /// Four filters with coefficients `n` per axis.
    pub fn new(n: [f64; 4], ts: f64, init: FilterInit, setpoint: [f64; 4]) -> Self {
        ErrorSignals {
            filters: n.map(|n| DerivativeFilter::new(n, ts, init)),
            setpoint,
        }
    }

    /// Resets from the first measurement of (z, φ, θ, ψ).
    pub fn reset(&mut self, y: [f64; 4]) {
        for k in 0..4 {
            self.filters[k].reset(self.setpoint[k] - y[k]);
        }
    }

    /// e = desired − actual and ė for this tick.
    #[inline]
    pub fn step(&mut self, y: [f64; 4]) -> ([f64; 4], [f64; 4]) {
        let e: [f64; 4] = std::array::from_fn(|k| self.setpoint[k] - y[k]);
        let de = std::array::from_fn(|k| self.filters[k].step(e[k]));
        (e, de)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_derivative_has_the_sampled_data_gain() {
        // A sampled ramp e = s·t held over each period: in steady state
        // e − x_f = s·Ts/(1 − a), so ė = s·N·Ts/(1 − a) (≈ 1.678·s at the thesis's N, Ts).
        let ts = 0.01;
        let slope = 2.0;
        let mut f = DerivativeFilter::new(THESIS_N, ts, FilterInit::Error);
        f.reset(0.0);
        let mut de = 0.0;
        for k in 0..200 {
            de = f.step(slope * k as f64 * ts);
        }
        let gain = THESIS_N * ts / (1.0 - (-THESIS_N * ts).exp());
        assert!((gain - 1.678).abs() < 1e-3, "{gain}");
        assert!((de - slope * gain).abs() < 1e-9, "{de}");
    }

    #[test]
    fn init_options() {
        let mut a = DerivativeFilter::new(THESIS_N, 0.01, FilterInit::Error);
        a.reset(0.5);
        assert_eq!(a.step(0.5), 0.0);
        let mut b = DerivativeFilter::new(THESIS_N, 0.01, FilterInit::Zero);
        b.reset(0.5);
        assert!((b.step(0.5) - THESIS_N * 0.5).abs() < 1e-12);
    }

    #[test]
    fn exact_discretization_matches_fine_integration() {
        // Integrate ẋ = N(e − x) for one period with a tiny Euler step.
        let (n, ts, e) = (THESIS_N, 0.01, 1.0);
        let mut f = DerivativeFilter::new(n, ts, FilterInit::Zero);
        f.reset(e);
        f.step(e);
        let mut x = 0.0;
        let steps = 1_000_000;
        for _ in 0..steps {
            x += ts / steps as f64 * n * (e - x);
        }
        assert!((f.state() - x).abs() < 1e-5, "{} vs {x}", f.state());
    }
}
