//! The thesis's open-loop signal generator (chapter "Open-loop behaviour", section
//! "Open-loop simulation"): ωᵢ = ω_e + Aᵢ(t)·sin(πt) in four 2-second stages, 8 s in all.

use super::sim::{Actuation, Command, Controller, Measurement};

/// Duration of the thesis's open-loop experiment [s].
pub const OPEN_LOOP_DURATION: f64 = 8.0;

/// Amplitudes [rpm] of (ω₁, ω₂, ω₃, ω₄) per stage, from the thesis's piecewise equations:
/// stage 1 (0–2 s) climb, stage 2 (2–4 s) roll, stage 3 (4–6 s) pitch, stage 4 (6–8 s) yaw.
const STAGES: [[f64; 4]; 4] = [
    [2000.0, 2000.0, 2000.0, 2000.0],
    [500.0, 250.0, 250.0, 500.0],
    [500.0, 500.0, 250.0, 250.0],
    [500.0, 250.0, 500.0, 250.0],
];

/// Motor speeds [rpm] at time t. Stage boundaries belong to the later stage; past 8 s
/// the last stage continues.
pub fn open_loop_rpm(hover_rpm: f64, t: f64) -> [f64; 4] {
    let stage = ((t / 2.0).floor().max(0.0) as usize).min(3);
    let s = (std::f64::consts::PI * t).sin();
    STAGES[stage].map(|a| hover_rpm + a * s)
}

/// The signal generator as a controller of the simulator.
#[derive(Debug, Clone)]
pub struct SignalGenerator {
    /// ω_e [rpm].
    pub hover_rpm: f64,
}

impl Controller for SignalGenerator {
    fn reset(&mut self, _m: &Measurement) {}

    fn step(&mut self, m: &Measurement) -> Command {
        Command {
            actuation: Actuation::Rpm(open_loop_rpm(self.hover_rpm, m.t)),
            e: [0.0; 4],
            de: [0.0; 4],
        }
    }
}
