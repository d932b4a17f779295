//! The tuning goal — this project's target for the shipped (tuned) ANFIS against the
//! tuned PID, reported, not a verification failure (it is not a claim of the thesis):
//!
//! * on each of the random, robustness and envelope sets: no flight lost, mean ITAE at
//!   most [`GOAL_RATIO`] × the tuned PID's, worst ITAE at most the PID's worst (or the
//!   PID lost a flight there, which is worse than any flown);
//! * robust success at least the tuned PID's and at least [`GOAL_SUCCESS`], envelope
//!   success at least [`GOAL_SUCCESS`];
//! * both shipped surfaces monotone (∂U/∂e ≥ 0 and ∂U/∂ė ≥ 0) on at least
//!   [`GOAL_MONOTONE`] of the 101 × 101 grid ([`crate::surface::monotonicity`]).

use serde::Serialize;

use super::envelope::EnvelopeReport;
use super::random::RandomReport;
use super::robust::RobustReport;
use crate::contenders::PerController;
use crate::criteria::{GOAL_MONOTONE, GOAL_RATIO, GOAL_SUCCESS};

/// One set's part of the goal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SetGoal {
    /// mean ITAE(anfis) / mean ITAE(tuned-pd) (`null`: one of them not measured).
    pub itae_ratio: Option<f64>,
    /// Flights the shipped ANFIS lost.
    pub anfis_lost: Option<usize>,
    /// Flights the tuned PID lost.
    pub tuned_pd_lost: Option<usize>,
    /// The ANFIS's worst ITAE is at most the PID's (or the PID lost a flight).
    pub worst_within_pid: bool,
}

impl SetGoal {
    fn of(
        mean: &PerController<f64>,
        worst: &PerController<f64>,
        lost: &PerController<usize>,
    ) -> SetGoal {
        let ratio = Some(mean.anfis.zip(mean.tuned_pd).map(|(a, p)| a / p)).flatten();
        let worst_within_pid = match (worst.anfis, worst.tuned_pd, lost.tuned_pd) {
            (_, _, Some(n)) if n > 0 => true,
            (Some(a), Some(p), _) => a <= p,
            _ => false,
        };
        SetGoal {
            itae_ratio: ratio.filter(|r| r.is_finite()),
            anfis_lost: lost.anfis,
            tuned_pd_lost: lost.tuned_pd,
            worst_within_pid,
        }
    }

    fn misses(&self, set: &str, out: &mut Vec<String>) {
        match self.anfis_lost {
            Some(0) => {}
            Some(n) => out.push(format!("{set} set: the shipped ANFIS lost {n} flight(s)")),
            None => out.push(format!("{set} set: not flown")),
        }
        if !self.itae_ratio.is_some_and(|r| r <= GOAL_RATIO) {
            out.push(format!(
                "{set} set: mean ITAE ratio to the tuned PID {} (goal ≤ {GOAL_RATIO})",
                self.itae_ratio
                    .map_or_else(|| "not measured".into(), |r| format!("{r:.3}"))
            ));
        }
        if !self.worst_within_pid {
            out.push(format!("{set} set: worst ITAE above the tuned PID's worst"));
        }
    }
}

/// The goal, measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Goal {
    /// mean ITAE(anfis) / mean ITAE(tuned-pd) on the random set.
    pub random_itae_ratio: Option<f64>,
    /// The same on the robustness set.
    pub robust_itae_ratio: Option<f64>,
    /// The same on the envelope.
    pub envelope_itae_ratio: Option<f64>,
    /// The random set's part.
    pub random: SetGoal,
    /// The robustness set's part.
    pub robust: SetGoal,
    /// The envelope's part.
    pub envelope: SetGoal,
    /// The ANFIS's robust success rate.
    pub anfis_success_rate: Option<f64>,
    /// The tuned PID's.
    pub tuned_pd_success_rate: Option<f64>,
    /// The ANFIS's envelope success rate.
    pub envelope_success_rate: Option<f64>,
    /// Share of the 101 × 101 grid where the shipped altitude surface is monotone.
    pub altitude_monotone_share: Option<f64>,
    /// The same for the shipped attitude surface.
    pub attitude_monotone_share: Option<f64>,
    /// Every part met.
    pub met: bool,
}

impl Goal {
    /// The goal measured on the three sets and the shipped surfaces' monotone shares.
    pub fn measure(
        random: &RandomReport,
        robust: &RobustReport,
        envelope: &EnvelopeReport,
        monotone: [Option<f64>; 2],
    ) -> Goal {
        let r = SetGoal::of(&random.mean_itae, &random.worst_itae, &random.lost);
        let b = SetGoal::of(&robust.mean_itae, &robust.worst_itae, &robust.lost);
        let e = SetGoal::of(&envelope.mean_itae, &envelope.worst_itae, &envelope.lost);
        let mut g = Goal {
            random_itae_ratio: r.itae_ratio,
            robust_itae_ratio: b.itae_ratio,
            envelope_itae_ratio: e.itae_ratio,
            random: r,
            robust: b,
            envelope: e,
            anfis_success_rate: robust.success_rate.anfis,
            tuned_pd_success_rate: robust.success_rate.tuned_pd,
            envelope_success_rate: envelope.success_rate.anfis,
            altitude_monotone_share: monotone[0],
            attitude_monotone_share: monotone[1],
            met: false,
        };
        g.met = g.misses().is_empty();
        g
    }

    /// Each part of the goal missed, one line (a part not measured is missed).
    pub fn misses(&self) -> Vec<String> {
        let pct = |v: Option<f64>| {
            v.map_or_else(|| "not measured".into(), |v| format!("{:.1} %", 100.0 * v))
        };
        let mut out = Vec::new();
        self.random.misses("random", &mut out);
        self.robust.misses("robustness", &mut out);
        self.envelope.misses("envelope", &mut out);
        let robust_ok = match (self.anfis_success_rate, self.tuned_pd_success_rate) {
            (Some(a), Some(p)) => a >= p && a >= GOAL_SUCCESS,
            _ => false,
        };
        if !robust_ok {
            out.push(format!(
                "robust success {} vs the tuned PID's {} (goal ≥ both {:.0} % and the PID's)",
                pct(self.anfis_success_rate),
                pct(self.tuned_pd_success_rate),
                100.0 * GOAL_SUCCESS
            ));
        }
        if !self
            .envelope_success_rate
            .is_some_and(|s| s >= GOAL_SUCCESS)
        {
            out.push(format!(
                "envelope success {} (goal ≥ {:.0} %)",
                pct(self.envelope_success_rate),
                100.0 * GOAL_SUCCESS
            ));
        }
        for (name, s) in [
            ("altitude", self.altitude_monotone_share),
            ("attitude", self.attitude_monotone_share),
        ] {
            if !s.is_some_and(|s| s >= GOAL_MONOTONE) {
                out.push(format!(
                    "the shipped {name} surface is monotone on {} of the grid (goal ≥ {:.0} %)",
                    pct(s),
                    100.0 * GOAL_MONOTONE
                ));
            }
        }
        out
    }

    /// How many parts the goal has (for the verdict's count).
    pub const PARTS: usize = 3 * 3 + 2 + 2;
}
