//! The derivative filter of the thesis's PD form, u = Kp·e + Kd·N/(1 + N/s)·e, discretized
//! at the control rate Ts — the simulator's one implementation of ė. Datasets, the PD and
//! ANFIS controllers compute it here; the generated firmware re-implements the same
//! updates in single precision (anfis-codegen), and tests hold the two together.
//!
//! The continuous filter has state x with ẋ = N(e − x) and output ė = N(e − x). Each
//! realization computes ė_k from this tick's error sample e_k and the state x_k, then
//! advances the state:
//!
//! | method | ė_k | x_{k+1} |
//! |---|---|---|
//! | `tustin` (trapezoidal) | N(e_k − x_k)/(1 + N·Ts/2) | x_k + Ts·ė_k |
//! | `forward-euler` | N(e_k − x_k) | x_k + Ts·ė_k |
//! | `backward-euler` | N(e_k − x_k)/(1 + N·Ts) | x_k + Ts·ė_k |
//! | `zoh` (exact, e held) | N(e_k − x_k) | a·x_k + (1 − a)·e_k, a = e^(−N·Ts) |
//!
//! The first three are Simulink's discrete PID "Filter method" forms (Simulink PID
//! Controller block reference); their low-frequency derivative gain is 1, as the
//! continuous filter's. `tustin` is the default: the thesis simulates its continuous PD in
//! Simulink at 0.01 s, and the trapezoidal form at that rate reproduces it. `zoh` reads the
//! exactly discretized filter before its update, whose gain for a slowly varying error is
//! N·Ts/(1 − e^(−N·Ts)) ≈ 1.678 at the thesis's N and Ts: 68 % more derivative action than
//! the thesis's controller; it is kept because model files that name no discretization
//! were flown with it.

pub use anfis::format::controller::{Derivative, FilterInit, FilterSettings, LoopInits};

/// The thesis's filter coefficient N (Table "Coefficient values for the PD controllers").
pub const THESIS_N: f64 = 114.286;

/// How every loop's ė is computed, apart from each loop's N: the controller's sample
/// time, the discretization and each loop's initial state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Filtering {
    /// Controller sample time [s].
    pub sample_time: f64,
    /// Discretization.
    pub derivative: Derivative,
    /// Initial state per loop.
    pub init: LoopInits,
}

impl Filtering {
    /// The thesis's PD as it simulated it: trapezoidal filter at 0.01 s, the thesis preset.
    pub const THESIS: Filtering = Filtering {
        sample_time: crate::quad::sim::THESIS_SAMPLE_TIME,
        derivative: Derivative::Tustin,
        init: LoopInits::THESIS,
    };
}

impl From<&FilterSettings> for Filtering {
    /// The per-loop-independent part of a model's recorded filter.
    fn from(f: &FilterSettings) -> Filtering {
        Filtering {
            sample_time: f.sample_time,
            derivative: f.derivative,
            init: f.init,
        }
    }
}

/// One filtered differentiator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DerivativeFilter {
    n: f64,
    ts: f64,
    method: Derivative,
    /// zoh: e^(−N·Ts); others: 1/(1 + N·Ts/2), 1, 1/(1 + N·Ts).
    coef: f64,
    x: f64,
    init: FilterInit,
}

impl DerivativeFilter {
    /// A filter with coefficient `n` [1/s] sampled every `ts` seconds.
    pub fn new(n: f64, ts: f64, method: Derivative, init: FilterInit) -> Self {
        let coef = match method {
            Derivative::Zoh => (-n * ts).exp(),
            Derivative::Tustin => 1.0 / (1.0 + n * ts / 2.0),
            Derivative::ForwardEuler => 1.0,
            Derivative::BackwardEuler => 1.0 / (1.0 + n * ts),
        };
        DerivativeFilter {
            n,
            ts,
            method,
            coef,
            x: 0.0,
            init,
        }
    }

    /// Sets the state from the first error sample.
    pub fn reset(&mut self, e0: f64) {
        self.x = match self.init {
            FilterInit::Error => e0,
            FilterInit::Zero => 0.0,
        };
    }

    /// Returns ė for this tick's error and advances the state by one period.
    #[inline]
    pub fn step(&mut self, e: f64) -> f64 {
        match self.method {
            Derivative::Zoh => {
                let de = self.n * (e - self.x);
                self.x = self.coef * self.x + (1.0 - self.coef) * e;
                de
            }
            _ => {
                let de = self.n * (e - self.x) * self.coef;
                self.x += self.ts * de;
                de
            }
        }
    }

    /// The current filter state x.
    pub fn state(&self) -> f64 {
        self.x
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
    /// Four filters with coefficients `n` per axis, computed as `f` says.
    pub fn new(n: [f64; 4], f: &Filtering, setpoint: [f64; 4]) -> Self {
        ErrorSignals {
            filters: std::array::from_fn(|k| {
                DerivativeFilter::new(n[k], f.sample_time, f.derivative, f.init.0[k])
            }),
            setpoint,
        }
    }

    /// Four filters (z, φ, θ, ψ) with a model's recorded settings, holding `setpoint`.
    pub fn of(f: &FilterSettings, setpoint: [f64; 4]) -> Self {
        ErrorSignals::new([f.n; 4], &Filtering::from(f), setpoint)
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

    const TS: f64 = 0.01;

    /// ė of a sampled ramp e = s·t after the transient.
    fn ramp_gain(method: Derivative) -> f64 {
        let slope = 2.0;
        let mut f = DerivativeFilter::new(THESIS_N, TS, method, FilterInit::Error);
        f.reset(0.0);
        let mut de = 0.0;
        for k in 0..400 {
            de = f.step(slope * k as f64 * TS);
        }
        de / slope
    }

    #[test]
    fn zoh_has_the_sampled_data_gain_and_simulinks_forms_have_one() {
        // zoh: in steady state e − x = s·Ts/(1 − a), so ė = s·N·Ts/(1 − a) (≈ 1.678·s).
        let gain = THESIS_N * TS / (1.0 - (-THESIS_N * TS).exp());
        assert!((gain - 1.678).abs() < 1e-3, "{gain}");
        assert!((ramp_gain(Derivative::Zoh) - gain).abs() < 1e-9);
        for m in [
            Derivative::Tustin,
            Derivative::ForwardEuler,
            Derivative::BackwardEuler,
        ] {
            assert!((ramp_gain(m) - 1.0).abs() < 1e-9, "{m:?}: {}", ramp_gain(m));
        }
    }

    #[test]
    fn tustin_is_simulinks_trapezoidal_realization() {
        // ė_k = N(e_k − x_k)/(1 + N·Ts/2), x_{k+1} = x_k + Ts·ė_k, by hand for two ticks.
        let mut f = DerivativeFilter::new(THESIS_N, TS, Derivative::Tustin, FilterInit::Zero);
        f.reset(0.5);
        let d = 1.0 + THESIS_N * TS / 2.0;
        let de0 = THESIS_N * 0.5 / d;
        assert!((f.step(0.5) - de0).abs() < 1e-12);
        let x1 = TS * de0;
        assert!((f.step(0.4) - THESIS_N * (0.4 - x1) / d).abs() < 1e-12);
    }

    #[test]
    fn init_options() {
        let mut a = DerivativeFilter::new(THESIS_N, TS, Derivative::Zoh, FilterInit::Error);
        a.reset(0.5);
        assert_eq!(a.step(0.5), 0.0);
        let mut b = DerivativeFilter::new(THESIS_N, TS, Derivative::Zoh, FilterInit::Zero);
        b.reset(0.5);
        assert!((b.step(0.5) - THESIS_N * 0.5).abs() < 1e-12);
    }

    #[test]
    fn exact_discretization_matches_fine_integration() {
        // Integrate ẋ = N(e − x) for one period with a tiny Euler step.
        let (n, e) = (THESIS_N, 1.0);
        let mut f = DerivativeFilter::new(n, TS, Derivative::Zoh, FilterInit::Zero);
        f.reset(e);
        f.step(e);
        let mut x = 0.0;
        let steps = 1_000_000;
        for _ in 0..steps {
            x += TS / steps as f64 * n * (e - x);
        }
        assert!((f.state() - x).abs() < 1e-5, "{} vs {x}", f.state());
    }

    #[test]
    fn loop_inits_parse_and_serialize() {
        assert_eq!(
            LoopInits::parse("zero").unwrap(),
            LoopInits::all(FilterInit::Zero)
        );
        let l = LoopInits::parse("phi=error").unwrap();
        assert_eq!(
            l.0,
            [
                FilterInit::Error,
                FilterInit::Error,
                FilterInit::Zero,
                FilterInit::Zero
            ]
        );
        assert!(LoopInits::parse("x=zero")
            .unwrap_err()
            .to_string()
            .contains("`x`"));
        assert!(LoopInits::parse("z=maybe").is_err());
        assert!(LoopInits::parse("z=zero,z=error").is_err());
        let json = serde_json::to_string(&LoopInits::THESIS).unwrap();
        assert_eq!(
            json,
            r#"{"z":"error","phi":"zero","theta":"zero","psi":"zero"}"#
        );
        let back: LoopInits = serde_json::from_str(&json).unwrap();
        assert_eq!(back, LoopInits::THESIS);
        let one: LoopInits = serde_json::from_str(r#""error""#).unwrap();
        assert_eq!(one, LoopInits::all(FilterInit::Error));
        let e = serde_json::from_str::<LoopInits>(r#"{"w": "zero"}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown loop `w`"), "{e}");
        assert_eq!(
            LoopInits::THESIS.describe(),
            "z=error,phi=zero,theta=zero,psi=zero"
        );
    }

    #[test]
    fn settings_without_a_method_are_legacy_zoh() {
        let f: FilterSettings =
            serde_json::from_str(r#"{"filter_init": "error", "n": 114.286, "sample_time": 0.01}"#)
                .unwrap();
        assert_eq!(f.derivative, Derivative::Zoh);
        assert_eq!(f.init, LoopInits::all(FilterInit::Error));
    }
}
