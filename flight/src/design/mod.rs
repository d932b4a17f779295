//! `anfis design`: hover linearization, per-loop transfer functions, closed-loop poles,
//! step-response figures, and PD design by pole placement on the linearized plant.
//!
//! Each loop is a double integrator G(s) = b/s² (b from the Jacobian: 1/m, 1/Ixx, 1/Iyy,
//! 1/Izz) under C(s) = Kp + Kd·N·s/(s+N). The closed loop is
//! T(s) = b((Kp + Kd N)s + Kp N) / (s³ + N s² + b(Kp + Kd N) s + b Kp N).

pub mod linearize;
pub mod locus;
pub mod poly;
mod spec_text;
pub mod step;

use serde::{Deserialize, Serialize};

use crate::control::{PdGains, PdSet, THESIS_N};
use crate::quad::Plant;
use anfis::error::{Error, Result};
pub use linearize::{linearize_hover, Linearization};
pub use locus::{root_locus, Locus};
pub use spec_text::parse_specs;
pub use step::{tf_step_info, StepInfo};

/// What to design one loop for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged, deny_unknown_fields)]
pub enum LoopSpec {
    /// Dominant poles with natural frequency ωn [rad/s] and damping ζ.
    Poles {
        /// Natural frequency ωn [rad/s].
        wn: f64,
        /// Damping ratio ζ.
        zeta: f64,
        /// Filter coefficient N (default: the thesis's 114.286).
        #[serde(default = "thesis_n")]
        n: f64,
    },
    /// 2 % settling time [s] and overshoot [%] of the dominant second-order pair.
    Response {
        /// Settling time [s].
        settling_time: f64,
        /// Overshoot [%].
        overshoot_pct: f64,
        /// Filter coefficient N (default: the thesis's 114.286).
        #[serde(default = "thesis_n")]
        n: f64,
    },
}

/// Step-response figures of one loop, as the thesis tabulates them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThesisStep {
    /// Rise time [s].
    pub rise_time: f64,
    /// Settling time [s].
    pub settling_time: f64,
    /// Overshoot [%].
    pub overshoot_pct: f64,
    /// Peak.
    pub peak: f64,
}

/// The thesis's Table "Step response characteristics of the PD controllers".
pub const THESIS_STEP: ThesisStep = ThesisStep {
    rise_time: 1.53,
    settling_time: 12.0,
    overshoot_pct: 12.5,
    peak: 1.12,
};

fn thesis_n() -> f64 {
    THESIS_N
}

/// ωn a design may ask for [rad/s].
pub const WN_RANGE: (f64, f64) = (1e-3, 1e3);
/// ζ a design may ask for.
pub const ZETA_RANGE: (f64, f64) = (1e-3, 100.0);

impl LoopSpec {
    /// (ωn, ζ, N) for the spec. From settling time and overshoot the standard second-order
    /// relations are used: ζ = −ln(OS)/√(π² + ln²(OS)), ωn = 4/(ζ·Ts) (2 % criterion).
    pub fn wn_zeta_n(&self) -> Result<(f64, f64, f64)> {
        let (wn, zeta, n) = match *self {
            LoopSpec::Poles { wn, zeta, n } => (wn, zeta, n),
            LoopSpec::Response {
                settling_time,
                overshoot_pct,
                n,
            } => {
                if !(settling_time > 0.0 && settling_time.is_finite()) {
                    return Err(Error::at("settling_time", "must be a finite number > 0"));
                }
                if !(overshoot_pct > 0.0 && overshoot_pct < 100.0) {
                    return Err(Error::at(
                        "overshoot_pct",
                        "must be between 0 and 100 (exclusive)",
                    ));
                }
                let l = (overshoot_pct / 100.0).ln();
                let zeta = -l / (std::f64::consts::PI.powi(2) + l * l).sqrt();
                (4.0 / (zeta * settling_time), zeta, n)
            }
        };
        // Bounds a quadcopter loop can have: outside them the gains come out 0, subnormal
        // or unboundedly large, and every figure of the design is meaningless.
        if !(WN_RANGE.0..=WN_RANGE.1).contains(&wn) {
            return Err(Error::at(
                "wn",
                format!(
                    "ωn = {wn:.4e} rad/s is outside [{:e}, {:e}]",
                    WN_RANGE.0, WN_RANGE.1
                ),
            ));
        }
        if !(ZETA_RANGE.0..=ZETA_RANGE.1).contains(&zeta) {
            return Err(Error::at(
                "zeta",
                format!(
                    "ζ = {zeta:.4e} is outside [{:e}, {:e}]",
                    ZETA_RANGE.0, ZETA_RANGE.1
                ),
            ));
        }
        if !(n > 0.0 && n.is_finite() && n <= 1e6) {
            return Err(Error::at("n", "must be a number in (0, 1e6] 1/s"));
        }
        if n <= 2.0 * zeta * wn {
            return Err(Error::at(
                "n",
                format!(
                    "filter coefficient N = {n} must exceed 2ζωn = {:.6e}",
                    2.0 * zeta * wn
                ),
            ));
        }
        Ok((wn, zeta, n))
    }
}

/// Places the closed-loop poles of the loop b/s² with the filtered PD at
/// s² + 2ζωn s + ωn² (exactly) and a third real pole at −(N − 2ζωn).
///
/// Matching s³ + N s² + b(Kp + Kd N) s + b Kp N = (s² + 2ζωn s + ωn²)(s + c) gives
/// c = N − 2ζωn, Kp = c ωn²/(b N), Kd = (2ζωn c + ωn² − b Kp)/(b N).
pub fn place_poles(b: f64, spec: &LoopSpec) -> Result<PdGains> {
    let (wn, zeta, n) = spec.wn_zeta_n()?;
    let c = n - 2.0 * zeta * wn;
    let kp = c * wn * wn / (b * n);
    let kd = (2.0 * zeta * wn * c + wn * wn - b * kp) / (b * n);
    Ok(PdGains {
        kp,
        kd,
        n,
        integral: None,
    })
}

/// A transfer function num/den, coefficients highest power first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tf {
    /// Numerator.
    pub num: Vec<f64>,
    /// Denominator.
    pub den: Vec<f64>,
}

/// The analysis of one loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopReport {
    /// Proportional gain.
    pub kp: f64,
    /// Derivative gain.
    pub kd: f64,
    /// Filter coefficient.
    pub n: f64,
    /// Plant gain b in G(s) = b/s².
    pub plant_gain: f64,
    /// Open-loop C(s)·G(s).
    pub open_loop: Tf,
    /// Closed-loop T(s).
    pub closed_loop: Tf,
    /// Closed-loop poles as [re, im].
    pub poles: Vec<[f64; 2]>,
    /// Whether every pole has a negative real part.
    pub stable: bool,
    /// 10–90 % rise time [s].
    pub rise_time: f64,
    /// 2 % settling time [s].
    pub settling_time: f64,
    /// Overshoot [%].
    pub overshoot_pct: f64,
    /// Peak of the unit-step response.
    pub peak: f64,
    /// Time of the peak [s].
    pub peak_time: f64,
}

/// Analyses the filtered PD on the double integrator b/s².
pub fn analyse_loop(b: f64, g: &PdGains) -> Result<LoopReport> {
    let (kp, kd, n) = (g.kp, g.kd, g.n);
    // C(s) = ((Kp + Kd N) s + Kp N)/(s + N); G(s) = b/s².
    let cnum = [kp + kd * n, kp * n];
    let ol_num: Vec<f64> = cnum.iter().map(|c| b * c).collect();
    let ol_den = vec![1.0, n, 0.0, 0.0];
    let cl_den = poly::add(&ol_den, &ol_num);
    let poles = poly::roots(&cl_den)?;
    let stable = poles.iter().all(|p| p.re < 0.0);
    let info = if stable {
        tf_step_info(&ol_num, &cl_den)?
    } else {
        StepInfo {
            rise_time: f64::NAN,
            settling_time: f64::NAN,
            overshoot_pct: f64::NAN,
            peak: f64::NAN,
            peak_time: f64::NAN,
            final_value: f64::NAN,
        }
    };
    Ok(LoopReport {
        kp,
        kd,
        n,
        plant_gain: b,
        open_loop: Tf {
            num: ol_num.clone(),
            den: ol_den,
        },
        closed_loop: Tf {
            num: ol_num,
            den: cl_den,
        },
        poles: poles.iter().map(|p| [p.re, p.im]).collect(),
        stable,
        rise_time: info.rise_time,
        settling_time: info.settling_time,
        overshoot_pct: info.overshoot_pct,
        peak: info.peak,
        peak_time: info.peak_time,
    })
}

/// Per-axis design request: the thesis gains, given gains, or a spec to design for.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum LoopChoice {
    /// Use the gains from the gain set.
    #[default]
    Given,
    /// Design by pole placement.
    Design(LoopSpec),
}

/// The full design report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    /// Hover speed ω_e [rpm].
    pub hover_rpm: f64,
    /// PWM at hover [µs].
    pub hover_pwm: f64,
    /// The linearized model.
    pub linearization: Linearization,
    /// Loops by axis name.
    pub loops: Loops,
}

/// What `anfis design --json` prints: the report, and the thesis's step-response
/// figures beside it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignSummary<'a> {
    /// The report.
    #[serde(flatten)]
    pub report: &'a DesignReport,
    /// The thesis's Table "Step response characteristics".
    pub thesis_step_response: ThesisStep,
}

/// The four loops by name, in JSON as `{"z": …, "phi": …, "theta": …, "psi": …}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Loops {
    /// Altitude.
    pub z: LoopReport,
    /// Roll.
    pub phi: LoopReport,
    /// Pitch.
    pub theta: LoopReport,
    /// Yaw.
    pub psi: LoopReport,
}

impl Loops {
    /// The loops in axis order.
    pub fn all(&self) -> [&LoopReport; 4] {
        [&self.z, &self.phi, &self.theta, &self.psi]
    }

    /// The designed or given gains as a gain set.
    pub fn gains(&self) -> PdSet {
        let g = |l: &LoopReport| PdGains {
            kp: l.kp,
            kd: l.kd,
            n: l.n,
            integral: None,
        };
        PdSet {
            z: g(&self.z),
            phi: g(&self.phi),
            theta: g(&self.theta),
            psi: g(&self.psi),
        }
    }
}

/// Linearizes, designs where asked, and analyses all four loops.
pub fn design(plant: &Plant, gains: &PdSet, choices: &[LoopChoice; 4]) -> Result<DesignReport> {
    let lin = linearize_hover(plant);
    let b = lin.axis_gains();
    let given = gains.loops();
    let mut reports = Vec::with_capacity(4);
    for k in 0..4 {
        let g = match &choices[k] {
            LoopChoice::Given => given[k],
            LoopChoice::Design(spec) => {
                place_poles(b[k], spec).map_err(|e| prefix_field(e, anfis::Axis::ALL[k].name()))?
            }
        };
        reports.push(analyse_loop(b[k], &g)?);
    }
    let mut it = reports.into_iter();
    let mut next = || it.next().expect("four loops");
    let loops = Loops {
        z: next(),
        phi: next(),
        theta: next(),
        psi: next(),
    };
    Ok(DesignReport {
        hover_rpm: plant.hover_rpm(),
        hover_pwm: plant.pwm_for_rpm(plant.hover_rpm()),
        linearization: lin,
        loops,
    })
}

fn prefix_field(e: Error, axis: &str) -> Error {
    e.within(axis)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pole_placement_hits_the_poles() {
        let b = 1.0 / 0.9;
        let g = place_poles(
            b,
            &LoopSpec::Poles {
                wn: 1.2,
                zeta: 0.8,
                n: THESIS_N,
            },
        )
        .unwrap();
        let r = analyse_loop(b, &g).unwrap();
        let want_re = -0.8 * 1.2;
        let want_im = 1.2 * (1.0f64 - 0.64).sqrt();
        assert!(
            r.poles
                .iter()
                .any(|p| (p[0] - want_re).abs() < 1e-9 && (p[1] - want_im).abs() < 1e-9),
            "{:?}",
            r.poles
        );
        assert!(
            r.poles
                .iter()
                .any(|p| (p[0] + (THESIS_N - 2.0 * 0.8 * 1.2)).abs() < 1e-7),
            "{:?}",
            r.poles
        );
    }

    #[test]
    fn response_spec_converts() {
        let (wn, zeta, _) = LoopSpec::Response {
            settling_time: 4.0,
            overshoot_pct: 4.32,
            n: THESIS_N,
        }
        .wn_zeta_n()
        .unwrap();
        assert!((zeta - 0.7077).abs() < 1e-3, "{zeta}");
        assert!((wn - 4.0 / (zeta * 4.0)).abs() < 1e-12);
    }
}
