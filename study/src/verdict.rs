//! The verdict of a verification: every verdict the report holds, each with what it
//! checked and what it missed, and which of them the exit code stands for.
//!
//! * `claims` — the thesis's headline claims and the generated code's fidelity bound,
//!   and the flights of ours that must not stop early: what `verify` and `pipeline` are a
//!   verification of. Exit code 1 when any is not met.
//! * `thesis_fidelity` — every checkable claim of the thesis against this reproduction:
//!   a measurement of how far the reproduction follows the thesis, reported, not a
//!   failure (the thesis is inconsistent in places; ours is tuned past its controller).
//! * `tuning_goal` — this project's target for the tuned ANFIS against the tuned PID:
//!   reported, not a failure.
//! * `not_done` — runs that could not be done at all (exit code 2).

use serde::Serialize;

use crate::verify::VerifyReport;

/// What `verify --json` prints: the report with its verdict.
#[derive(Debug, Clone, Serialize)]
pub struct VerifyJson<'a> {
    /// Every figure.
    #[serde(flatten)]
    pub report: &'a VerifyReport,
    /// Every verdict the report holds.
    pub verdict: Verdict,
}

impl<'a> VerifyJson<'a> {
    /// `report` with its verdict.
    pub fn new(report: &'a VerifyReport) -> VerifyJson<'a> {
        VerifyJson {
            report,
            verdict: Verdict::of(report),
        }
    }
}

/// One verdict: how many checks, how many met, and a line for each one missed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Part {
    /// What was checked.
    pub checked: usize,
    /// How many were met.
    pub met: usize,
    /// Each one not met, one line.
    pub not_met: Vec<String>,
    /// Whether this part decides the exit code.
    pub decides_exit_code: bool,
}

impl Part {
    /// Every check met.
    pub fn all_met(&self) -> bool {
        self.not_met.is_empty()
    }
}

/// Every verdict of a report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// The headline claims, the fidelity bounds and our flights flown to the end.
    pub claims: Part,
    /// The thesis's claims one by one.
    pub thesis_fidelity: Part,
    /// This project's tuning goal.
    pub tuning_goal: Part,
    /// Runs that could not be done.
    pub not_done: Vec<String>,
    /// 0: every claim met; 1: a claim not met; 2: a run could not be done.
    pub exit_code: u8,
}

impl Verdict {
    /// The verdict of `v`.
    pub fn of(v: &VerifyReport) -> Verdict {
        let unmet = v.unmet();
        let ours: usize = v
            .cases
            .iter()
            .map(|c| {
                c.runs
                    .keys()
                    .filter(|r| crate::criteria::is_ours(r))
                    .count()
            })
            .sum();
        let checked = v.claims.checked() + ours;
        let claims = Part {
            checked,
            met: checked.saturating_sub(unmet.len()),
            not_met: unmet,
            decides_exit_code: true,
        };
        let rows = &v.thesis_fidelity;
        let thesis_fidelity = Part {
            checked: rows.len(),
            met: rows.iter().filter(|r| r.met).count(),
            not_met: rows
                .iter()
                .filter(|r| !r.met)
                .map(|r| format!("{}: {}", r.section, r.claim))
                .collect(),
            decides_exit_code: false,
        };
        let g = &v.goal;
        let misses = g.misses();
        let tuning_goal = Part {
            checked: crate::verify::Goal::PARTS,
            met: crate::verify::Goal::PARTS.saturating_sub(misses.len()),
            not_met: misses,
            decides_exit_code: false,
        };
        let exit_code = if !v.failures.is_empty() {
            2
        } else if !claims.all_met() {
            1
        } else {
            0
        };
        Verdict {
            claims,
            thesis_fidelity,
            tuning_goal,
            not_done: v.failures.clone(),
            exit_code,
        }
    }
}
