//! The thesis's headline claims, measured (chapter "Closed-loop response"): in Case I the
//! fuzzy controller settles z 43 % and φ 58 % faster than the PD (8 s vs 14 s, 5 s vs
//! 12 s); in Case II it has far less altitude overshoot (here: smaller max |e_z|); all
//! within the PWM limits; and the generated eval code reproduces the ANFIS flight.

use std::collections::BTreeMap;

use anfis_flight::metrics::FlightMetrics;
use anfis_flight::quad::THESIS_DURATION;
use serde::Serialize;

use crate::cases::THESIS_CASE1;
use crate::criteria::{EVAL_FIDELITY_BOUND, MAX_SATURATED_S};
use crate::flight::CaseReport;

/// A settling-time claim of Case I.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SettlingClaim {
    /// The thesis PD's settling time [s] (`null`: not settled within the flight).
    pub pd_s: Option<f64>,
    /// The ANFIS controller's [s].
    pub anfis_s: Option<f64>,
    /// 1 − anfis/pd, counting a flight that never settles as the full duration (then a
    /// lower bound).
    pub reduction: f64,
    /// What the thesis states.
    pub thesis_reduction: f64,
    /// reduction ≥ thesis_reduction.
    pub met: bool,
}

/// A smaller-is-better comparison.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Comparison {
    /// The thesis PD.
    pub pd: f64,
    /// The ANFIS controller.
    pub anfis: f64,
    /// anfis < pd.
    pub met: bool,
}

/// A fidelity bound.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FidelityClaim {
    /// Measured (`null`: the run could not fly).
    pub max_deviation: Option<f64>,
    /// The bound.
    pub bound: f64,
    /// Measured and within the bound.
    pub met: bool,
}

/// The claims, measured on the thesis cases.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claims {
    /// Case I altitude settling.
    pub case1_z_settling: Option<SettlingClaim>,
    /// Case I roll settling.
    pub case1_phi_settling: Option<SettlingClaim>,
    /// Case II max |e_z|.
    pub case2_max_abs_ez: Option<Comparison>,
    /// The ANFIS runs of Case I and II stay within the PWM limits: the actuator model
    /// clamps every command to 1000–2000 µs, so "within" means at a limit for at most
    /// [`MAX_SATURATED_S`].
    pub within_pwm_limits: bool,
    /// Time the ANFIS runs spent at a PWM limit [s], per case.
    pub anfis_saturated_s: BTreeMap<String, f64>,
    /// The generated C (eval) against the ANFIS flight (`null`: not asked to fly).
    pub c_eval_fidelity: Option<FidelityClaim>,
    /// The generated Rust (eval) against the ANFIS flight (`null`: not asked to fly).
    pub rust_eval_fidelity: Option<FidelityClaim>,
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// Settling time for comparisons: a flight that never settles counts as the full flight.
fn settle(m: &FlightMetrics, axis: usize) -> f64 {
    finite(m.axes()[axis].settling_time).unwrap_or(THESIS_DURATION)
}

fn settling(pd: &FlightMetrics, an: &FlightMetrics, axis: usize, thesis: f64) -> SettlingClaim {
    let reduction = 1.0 - settle(an, axis) / settle(pd, axis);
    SettlingClaim {
        pd_s: finite(pd.axes()[axis].settling_time),
        anfis_s: finite(an.axes()[axis].settling_time),
        reduction,
        thesis_reduction: thesis,
        met: reduction >= thesis,
    }
}

/// The claim of `run`, when it was asked to fly (the fidelity map has its key).
fn fidelity(fid: &BTreeMap<String, Option<f64>>, run: &str) -> Option<FidelityClaim> {
    let d = *fid.get(run)?;
    Some(FidelityClaim {
        max_deviation: d,
        bound: EVAL_FIDELITY_BOUND,
        met: d.is_some_and(|d| d <= EVAL_FIDELITY_BOUND),
    })
}

impl Claims {
    /// Measures the claims on the cases' metrics and the fidelity figures.
    pub fn measure(cases: &[CaseReport], fid: &BTreeMap<String, Option<f64>>) -> Claims {
        let get = |case: &str, run: &str| {
            cases
                .iter()
                .find(|c| c.name == case)
                .and_then(|c| c.runs.get(run))
                .copied()
        };
        let (pd1, an1, pd2, an2) = (
            get("case-1", "pd"),
            get("case-1", "anfis"),
            get("case-2", "pd"),
            get("case-2", "anfis"),
        );
        let t = THESIS_CASE1;
        let within = |m: &FlightMetrics| m.saturated_s <= MAX_SATURATED_S;
        let mut saturated = BTreeMap::new();
        for (name, m) in [("case-1", an1), ("case-2", an2)] {
            if let Some(m) = m {
                saturated.insert(name.to_string(), m.saturated_s);
            }
        }
        Claims {
            case1_z_settling: pd1
                .zip(an1)
                .map(|(p, a)| settling(&p, &a, 0, t.z_reduction)),
            case1_phi_settling: pd1
                .zip(an1)
                .map(|(p, a)| settling(&p, &a, 1, t.phi_reduction)),
            case2_max_abs_ez: pd2.zip(an2).map(|(p, a)| Comparison {
                pd: p.z.max_abs_error,
                anfis: a.z.max_abs_error,
                met: a.z.max_abs_error < p.z.max_abs_error,
            }),
            within_pwm_limits: an1.is_some_and(|m| within(&m)) && an2.is_some_and(|m| within(&m)),
            anfis_saturated_s: saturated,
            c_eval_fidelity: fidelity(fid, "c-eval"),
            rust_eval_fidelity: fidelity(fid, "rust-eval"),
        }
    }

    /// How many claims were checked: the four of the thesis cases, and each fidelity
    /// bound asked for.
    pub fn checked(&self) -> usize {
        let fidelity = [&self.c_eval_fidelity, &self.rust_eval_fidelity];
        // Case I (two), Case II and the PWM limits are always checked: a case not flown
        // is a claim not met.
        4 + fidelity.iter().filter(|f| f.is_some()).count()
    }

    /// The claims not met, one line each.
    pub fn unmet(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut check = |ok: bool, what: String| {
            if !ok {
                out.push(what);
            }
        };
        match &self.case1_z_settling {
            Some(c) => check(c.met, format!("case-1 altitude settling {:.0} % shorter than the thesis PD's (thesis: {:.0} %)", 100.0 * c.reduction, 100.0 * c.thesis_reduction)),
            None => check(false, "case-1 altitude settling: not measured".into()),
        }
        match &self.case1_phi_settling {
            Some(c) => check(
                c.met,
                format!(
                    "case-1 roll settling {:.0} % shorter than the thesis PD's (thesis: {:.0} %)",
                    100.0 * c.reduction,
                    100.0 * c.thesis_reduction
                ),
            ),
            None => check(false, "case-1 roll settling: not measured".into()),
        }
        match &self.case2_max_abs_ez {
            Some(c) => check(
                c.met,
                format!(
                    "case-2 max |e_z| {:.3} m not below the thesis PD's {:.3} m",
                    c.anfis, c.pd
                ),
            ),
            None => check(false, "case-2 max |e_z|: not measured".into()),
        }
        check(
            self.within_pwm_limits,
            format!("the ANFIS runs sit at a PWM limit for more than {MAX_SATURATED_S} s"),
        );
        for (name, c) in [
            ("c-eval", &self.c_eval_fidelity),
            ("rust-eval", &self.rust_eval_fidelity),
        ] {
            let Some(c) = c else { continue };
            let what = match c.max_deviation {
                Some(d) => format!(
                    "{name} deviates {d:.3e} from the ANFIS flight (bound {:e})",
                    c.bound
                ),
                None => format!("{name} did not fly"),
            };
            check(c.met, what);
        }
        out
    }
}
