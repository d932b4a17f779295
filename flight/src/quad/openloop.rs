//! The thesis's open-loop signal generator (chapter "Open-loop behaviour", section
//! "Open-loop simulation"): ωᵢ = ω_e + Aᵢ(stage)·sin(2πt/T) in four stages of length T.
//!
//! Two readings of the text: its printed equations use 2-s stages and sin(πt) (T = 2 s,
//! 8 s in all, the default); its narrative ("for the first 0.5 seconds … ascend … 0.3 m",
//! then roll, pitch and yaw "in the next 0.5 seconds") describes 0.5-s stages, i.e.
//! ω_e + A·sin(2πt/0.5) and 2 s in all — which matches the numbers it reports.

use super::sim::{Actuation, Command, Controller, Measurement};

/// Stage length of the thesis's printed equations [s].
pub const THESIS_STAGE_LENGTH: f64 = 2.0;

/// Duration of the printed experiment [s] (four stages).
pub const OPEN_LOOP_DURATION: f64 = 4.0 * THESIS_STAGE_LENGTH;

/// Amplitudes [rpm] of (ω₁, ω₂, ω₃, ω₄) per stage, from the thesis's piecewise equations:
/// stage 1 climb, stage 2 roll, stage 3 pitch, stage 4 yaw.
const STAGES: [[f64; 4]; 4] = [
    [2000.0, 2000.0, 2000.0, 2000.0],
    [500.0, 250.0, 250.0, 500.0],
    [500.0, 500.0, 250.0, 250.0],
    [500.0, 250.0, 500.0, 250.0],
];

/// Motor speeds [rpm] at time t with stages of `stage_length` seconds. Stage boundaries
/// belong to the later stage; past the fourth stage the last continues.
pub fn open_loop_rpm(hover_rpm: f64, stage_length: f64, t: f64) -> [f64; 4] {
    let stage = ((t / stage_length).floor().max(0.0) as usize).min(3);
    let s = (2.0 * std::f64::consts::PI * t / stage_length).sin();
    STAGES[stage].map(|a| hover_rpm + a * s)
}

/// The signal generator as a controller of the simulator.
#[derive(Debug, Clone)]
pub struct SignalGenerator {
    /// ω_e [rpm].
    pub hover_rpm: f64,
    /// Stage length [s] ([`THESIS_STAGE_LENGTH`] for the printed equations).
    pub stage_length: f64,
}

impl Controller for SignalGenerator {
    fn reset(&mut self, _m: &Measurement) {}

    fn step(&mut self, m: &Measurement) -> Command {
        Command {
            actuation: Actuation::Rpm(open_loop_rpm(self.hover_rpm, self.stage_length, m.t)),
            e: [0.0; 4],
            de: [0.0; 4],
        }
    }
}
