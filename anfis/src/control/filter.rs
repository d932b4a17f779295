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

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The thesis's filter coefficient N (Table "Coefficient values for the PD controllers").
pub const THESIS_N: f64 = 114.286;

/// The discretization of N/(1 + N/s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Derivative {
    /// Simulink's trapezoidal form (the default).
    #[default]
    Tustin,
    /// The exact zero-order-hold discretization, read before the update.
    Zoh,
    /// Simulink's forward-Euler form.
    ForwardEuler,
    /// Simulink's backward-Euler form.
    BackwardEuler,
}

impl Derivative {
    /// Every method, with its name.
    pub const ALL: [(Derivative, &'static str); 4] = [
        (Derivative::Tustin, "tustin"),
        (Derivative::Zoh, "zoh"),
        (Derivative::ForwardEuler, "forward-euler"),
        (Derivative::BackwardEuler, "backward-euler"),
    ];

    /// The method's name.
    pub fn name(self) -> &'static str {
        Derivative::ALL
            .iter()
            .find(|(d, _)| *d == self)
            .map_or("tustin", |(_, n)| n)
    }

    /// Parses a name.
    pub fn parse(s: &str) -> Option<Derivative> {
        Derivative::ALL
            .iter()
            .find(|(_, n)| *n == s.trim())
            .map(|(d, _)| *d)
    }
}

/// Initial filter state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FilterInit {
    /// x(0) = e(0): ė(0) = 0, no derivative kick.
    #[default]
    Error,
    /// x(0) = 0: the first ė carries the whole initial error (Simulink's default).
    Zero,
}

impl FilterInit {
    /// Both states, with their names.
    pub const ALL: [(FilterInit, &'static str); 2] =
        [(FilterInit::Error, "error"), (FilterInit::Zero, "zero")];

    /// Parses `error` or `zero`.
    pub fn parse(s: &str) -> Option<FilterInit> {
        let s = s.trim();
        Self::ALL.iter().find(|(_, n)| *n == s).map(|(v, _)| *v)
    }

    /// The name.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(v, _)| *v == self)
            .map_or("", |(_, n)| n)
    }
}

/// The initial filter state of each loop (z, φ, θ, ψ). In files: one name for every loop
/// (`"zero"`) or one per loop (`{"z": "error", "phi": "zero", "theta": "zero", "psi":
/// "zero"}`, loops not named keep the thesis preset); written per loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoopInits(pub [FilterInit; 4]);

impl LoopInits {
    /// The thesis preset: the altitude loop starts at its error (the z loop adds the m·g
    /// feed-forward around a filter already at rest), the attitude loops at 0, Simulink's
    /// default initial condition. With the trapezoidal filter this reproduces the
    /// thesis's closed-loop figures.
    pub const THESIS: LoopInits = LoopInits([
        FilterInit::Error,
        FilterInit::Zero,
        FilterInit::Zero,
        FilterInit::Zero,
    ]);

    /// The same state for every loop.
    pub const fn all(init: FilterInit) -> LoopInits {
        LoopInits([init; 4])
    }

    /// Parses `error`, `zero`, or `z=error,phi=zero,…` (loops not named keep the thesis
    /// preset). Errors name the key.
    pub fn parse(text: &str) -> Result<LoopInits> {
        if let Some(one) = FilterInit::parse(text) {
            return Ok(LoopInits::all(one));
        }
        let mut out = LoopInits::THESIS;
        let mut seen = [false; 4];
        for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (k, v) = part.split_once('=').ok_or_else(|| {
                Error::at("filter_init", format!("`{part}` is not AXIS=error|zero"))
            })?;
            let axis = crate::Axis::from_name(k.trim())
                .map(crate::Axis::index)
                .ok_or_else(|| {
                    Error::at(
                        "filter_init",
                        format!("`{}` is not a loop (expected z, phi, theta, psi)", k.trim()),
                    )
                })?;
            if std::mem::replace(&mut seen[axis], true) {
                return Err(Error::at(
                    "filter_init",
                    format!("`{}` given twice", k.trim()),
                ));
            }
            out.0[axis] = FilterInit::parse(v).ok_or_else(|| {
                Error::at(
                    "filter_init",
                    format!(
                        "`{}` is not an initial state (expected error or zero)",
                        v.trim()
                    ),
                )
            })?;
        }
        Ok(out)
    }

    /// `z=error,phi=zero,…`.
    pub fn describe(&self) -> String {
        crate::Axis::ALL
            .iter()
            .zip(self.0)
            .map(|(a, i)| format!("{a}={}", i.name()))
            .collect::<Vec<_>>()
            .join(",")
    }
}

impl Default for LoopInits {
    fn default() -> Self {
        LoopInits::THESIS
    }
}

impl Serialize for LoopInits {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(4))?;
        for (axis, init) in crate::Axis::ALL.iter().zip(self.0) {
            m.serialize_entry(axis.name(), &init)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for LoopInits {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = LoopInits;

            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("\"error\", \"zero\", or an object {\"z\", \"phi\", \"theta\", \"psi\"} of them")
            }

            fn visit_str<E: serde::de::Error>(self, v: &str) -> std::result::Result<LoopInits, E> {
                FilterInit::parse(v).map(LoopInits::all).ok_or_else(|| {
                    E::custom(format!(
                        "`{v}` is not an initial state (expected error or zero)"
                    ))
                })
            }

            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut m: A,
            ) -> std::result::Result<LoopInits, A::Error> {
                use serde::de::Error as _;
                let mut out = LoopInits::THESIS;
                let mut seen = [false; 4];
                while let Some(key) = m.next_key::<String>()? {
                    let k = crate::Axis::from_name(&key)
                        .map(crate::Axis::index)
                        .ok_or_else(|| {
                            A::Error::custom(format!(
                                "unknown loop `{key}` (expected z, phi, theta, psi)"
                            ))
                        })?;
                    if std::mem::replace(&mut seen[k], true) {
                        return Err(A::Error::custom(format!("loop `{key}` given twice")));
                    }
                    out.0[k] = m.next_value()?;
                }
                Ok(out)
            }
        }
        d.deserialize_any(V)
    }
}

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

/// The derivative filter a dataset's flights used, recorded in a model's provenance so the
/// closed loop and the firmware compute ė the same way. A file without the `derivative`
/// key means the zero-order hold (the form such files were flown with).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilterSettings {
    /// Filter coefficient N [1/s] (every loop's).
    pub n: f64,
    /// Controller sample time [s].
    pub sample_time: f64,
    /// Discretization.
    #[serde(default = "legacy_zoh")]
    pub derivative: Derivative,
    /// Initial state per loop.
    #[serde(rename = "filter_init")]
    pub init: LoopInits,
}

fn legacy_zoh() -> Derivative {
    Derivative::Zoh
}

impl FilterSettings {
    /// Checks N > 0 and Ts > 0 (finite); errors name the field.
    pub fn check(&self) -> Result<()> {
        for (name, v) in [("n", self.n), ("sample_time", self.sample_time)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::at(
                    name,
                    format!("must be a finite number > 0, got {v}"),
                ));
            }
        }
        Ok(())
    }

    /// The per-loop-independent part.
    pub fn filtering(&self) -> Filtering {
        Filtering {
            sample_time: self.sample_time,
            derivative: self.derivative,
            init: self.init,
        }
    }

    /// Four filters (z, φ, θ, ψ) with these settings, holding `setpoint`.
    pub fn signals(&self, setpoint: [f64; 4]) -> ErrorSignals {
        ErrorSignals::new([self.n; 4], &self.filtering(), setpoint)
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
