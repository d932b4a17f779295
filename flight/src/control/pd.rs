//! The thesis's four PD loops (section "Control system design"): parallel form with a
//! derivative filter, u = Kp·e + Kd·ė, ė = N·s/(s+N)·e; U₁ adds the mg feed-forward.

use serde::{Deserialize, Serialize};

use super::filter::{ErrorSignals, FilterInit, Filtering, LoopInits, THESIS_N};
use super::integral::{Integral, IntegralState};
use crate::quad::sim::ContinuousController;
use crate::quad::{Actuation, Command, Controller, Measurement, Plant};
use anfis::error::{Error, Result};

/// Gains of one loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PdGains {
    /// Proportional gain K_p.
    pub kp: f64,
    /// Derivative gain K_d.
    pub kd: f64,
    /// Filter coefficient N [1/s].
    #[serde(default = "thesis_n")]
    pub n: f64,
    /// Integral action (none in the thesis's PD).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integral: Option<Integral>,
}

fn thesis_n() -> f64 {
    THESIS_N
}

impl PdGains {
    /// Thesis altitude gains (Table "Coefficient values"): Kp 1.89e-1, Kd 8.78e-1, N 114.286.
    pub const THESIS_Z: PdGains = PdGains {
        kp: 0.189,
        kd: 0.878,
        n: THESIS_N,
        integral: None,
    };
    /// Thesis attitude gains (φ, θ, ψ share them): Kp 3.08e-3, Kd 1.43e-2, N 114.286.
    pub const THESIS_ATTITUDE: PdGains = PdGains {
        kp: 3.08e-3,
        kd: 1.43e-2,
        n: THESIS_N,
        integral: None,
    };

    /// Checks the gains: finite, Kp, Kd ≥ 0, N > 0.
    pub fn check(&self, what: &str) -> Result<()> {
        for (name, v, strict) in [
            ("kp", self.kp, false),
            ("kd", self.kd, false),
            ("n", self.n, true),
        ] {
            let ok = v.is_finite() && if strict { v > 0.0 } else { v >= 0.0 };
            if !ok {
                let bound = if strict { "> 0" } else { ">= 0" };
                return Err(Error::at(
                    format!("{what}.{name}"),
                    format!("must be a finite number {bound}, got {v}"),
                ));
            }
        }
        if let Some(i) = &self.integral {
            i.check()
                .map_err(|e| e.within(&format!("{what}.integral")))?;
        }
        Ok(())
    }
}

/// Gains of all four loops, (z, φ, θ, ψ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PdSet {
    /// Altitude loop.
    pub z: PdGains,
    /// Roll loop.
    pub phi: PdGains,
    /// Pitch loop.
    pub theta: PdGains,
    /// Yaw loop.
    pub psi: PdGains,
}

impl Default for PdSet {
    fn default() -> Self {
        PdSet::THESIS
    }
}

impl PdSet {
    /// The thesis's gain table.
    pub const THESIS: PdSet = PdSet {
        z: PdGains::THESIS_Z,
        phi: PdGains::THESIS_ATTITUDE,
        theta: PdGains::THESIS_ATTITUDE,
        psi: PdGains::THESIS_ATTITUDE,
    };

    /// The loops in axis order (z, φ, θ, ψ).
    pub fn loops(&self) -> [PdGains; 4] {
        [self.z, self.phi, self.theta, self.psi]
    }

    /// Checks every loop.
    pub fn check(&self) -> Result<()> {
        for (axis, g) in anfis::Axis::ALL.iter().zip(self.loops()) {
            g.check(axis.name())?;
        }
        Ok(())
    }
}

/// The thesis's PD controller in the loop (a PID on the loops whose gains have integral
/// action). U₁ adds the m·g feed-forward of the plant it is built for — the nominal one,
/// whatever airframe it then flies.
#[derive(Debug, Clone)]
pub struct PdController {
    gains: [PdGains; 4],
    signals: ErrorSignals,
    integrals: [Option<IntegralState>; 4],
    weight: f64,
}

impl PdController {
    /// A PD controller holding `setpoint` (z, φ, θ, ψ), its derivatives filtered as `f`
    /// says (each loop with its own N).
    pub fn new(plant: &Plant, gains: &PdSet, f: &Filtering, setpoint: [f64; 4]) -> Self {
        PdController::for_weight(plant.weight(), gains, f, setpoint)
    }

    /// The same loops with U₁'s feed-forward `weight` [N] — an airframe that is not a
    /// thesis [`Plant`] (a multirotor flown in another simulator).
    pub fn for_weight(weight: f64, gains: &PdSet, f: &Filtering, setpoint: [f64; 4]) -> Self {
        let loops = gains.loops();
        PdController {
            gains: loops,
            signals: ErrorSignals::new(loops.map(|g| g.n), f, setpoint),
            integrals: loops.map(|g| g.integral.map(|i| IntegralState::new(i, f.sample_time))),
            weight,
        }
    }
}

impl Controller for PdController {
    fn reset(&mut self, m: &Measurement) {
        self.signals.reset(m.controlled());
        for i in self.integrals.iter_mut().flatten() {
            i.reset();
        }
    }

    #[inline]
    fn step(&mut self, m: &Measurement) -> Command {
        let (e, de) = self.signals.step(m.controlled());
        let mut u: [f64; 4] =
            std::array::from_fn(|k| self.gains[k].kp * e[k] + self.gains[k].kd * de[k]);
        for (k, i) in self.integrals.iter_mut().enumerate() {
            if let Some(i) = i {
                u[k] += i.step(e[k]);
            }
        }
        u[0] += self.weight;
        Command {
            actuation: Actuation::Forces(u),
            e,
            de,
        }
    }
}

/// The thesis's PD in continuous time, as its Simulink model has it: per loop
/// u = Kp·e + Kd·ė with ė = N(e − x), ẋ = N(e − x), integrated with the plant
/// ([`crate::quad::sim::simulate_continuous`]). The reference the discrete realizations
/// are measured against.
#[derive(Debug, Clone)]
pub struct ContinuousPd {
    gains: [PdGains; 4],
    init: LoopInits,
    setpoint: [f64; 4],
    weight: f64,
}

impl ContinuousPd {
    /// The PD holding `setpoint`, each loop's filter starting as `init` says.
    pub fn new(plant: &Plant, gains: &PdSet, init: LoopInits, setpoint: [f64; 4]) -> Self {
        ContinuousPd {
            gains: gains.loops(),
            init,
            setpoint,
            weight: plant.weight(),
        }
    }
}

impl ContinuousController for ContinuousPd {
    fn initial(&self, y: [f64; 4]) -> [f64; 4] {
        std::array::from_fn(|k| match self.init.0[k] {
            FilterInit::Error => self.setpoint[k] - y[k],
            FilterInit::Zero => 0.0,
        })
    }

    fn output(&self, y: [f64; 4], xc: &[f64; 4]) -> ([f64; 4], [f64; 4], [f64; 4], [f64; 4]) {
        let e: [f64; 4] = std::array::from_fn(|k| self.setpoint[k] - y[k]);
        let de: [f64; 4] = std::array::from_fn(|k| self.gains[k].n * (e[k] - xc[k]));
        let mut u: [f64; 4] =
            std::array::from_fn(|k| self.gains[k].kp * e[k] + self.gains[k].kd * de[k]);
        u[0] += self.weight;
        (u, de, e, de)
    }
}
