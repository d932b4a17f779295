//! What a model records of the controller it was trained under and flies in: the
//! derivative filter's settings (N, sample time, discretization, each loop's initial
//! state) and the integral action closed-loop tuning added. Plain records, checked where
//! they are read; the filter and the integrator that run them are `anfis-flight`'s
//! (`control`), and the generated controller step implements the same updates.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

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
}

/// Integral gain and anti-windup limit of one loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Integral {
    /// Ki [U per (unit of e)·s].
    pub ki: f64,
    /// Largest |Ki·∫e| [U].
    pub limit: f64,
}

impl Integral {
    /// Checks Ki ≥ 0 and limit > 0 (finite); errors name the field.
    pub fn check(&self) -> Result<()> {
        if !(self.ki.is_finite() && self.ki >= 0.0) {
            return Err(Error::at(
                "ki",
                format!("must be a finite number >= 0, got {}", self.ki),
            ));
        }
        if !(self.limit.is_finite() && self.limit > 0.0) {
            return Err(Error::at(
                "limit",
                format!("must be a finite number > 0, got {}", self.limit),
            ));
        }
        Ok(())
    }
}
