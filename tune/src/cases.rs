//! The flights of the study: the thesis's closed-loop case and its two ANFIS cases
//! (setpoint 0, 20 s, Ts 0.01 s), and a seeded random set held out from training.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use anfis_flight::quad::InitialCondition;

/// A named initial condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case {
    /// Name.
    pub name: String,
    /// Where the flight starts.
    pub init: InitialCondition,
}

impl Case {
    fn new(name: &str, z: f64, phi: f64, theta: f64, psi: f64) -> Case {
        Case {
            name: name.into(),
            init: InitialCondition::attitude(z, phi, theta, psi),
        }
    }
}

/// The thesis's cases: "Closed-loop behaviour" (2 m, 15°, 15°, 15°), ANFIS Case I
/// (2 m, 30°, −30°, 0°) and Case II (0 m, 70°, −60°, 20°).
pub fn thesis_cases() -> Vec<Case> {
    vec![
        Case::new("thesis-15deg", 2.0, 15.0, 15.0, 15.0),
        Case::new("case-1", 2.0, 30.0, -30.0, 0.0),
        Case::new("case-2", 0.0, 70.0, -60.0, 20.0),
    ]
}

/// Mixed into the sweep's seed so the random set is never the training sweep's draws.
pub const RANDOM_SEED_SALT: u64 = 0x005e_ed0f_7e57;

/// Most random cases one verification flies.
pub const MAX_RANDOM: usize = 10_000;

/// Ranges of the random set's draws.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RandomRanges {
    /// z₀ [m].
    pub z_m: [f64; 2],
    /// φ₀ [deg].
    pub phi: [f64; 2],
    /// θ₀ [deg].
    pub theta: [f64; 2],
    /// ψ₀ [deg].
    pub psi: [f64; 2],
}

/// The random set: z ∈ [−3, 3] m, φ, θ ∈ [−45°, 45°], ψ ∈ [−30°, 30°].
pub const RANDOM_RANGES: RandomRanges = RandomRanges {
    z_m: [-3.0, 3.0],
    phi: [-45.0, 45.0],
    theta: [-45.0, 45.0],
    psi: [-30.0, 30.0],
};

/// A seeded set of random initial conditions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RandomSet {
    /// Number of cases.
    pub n: usize,
    /// The generator's seed (the sweep's seed mixed with [`RANDOM_SEED_SALT`]).
    pub seed: u64,
    /// Ranges of the draws.
    #[serde(rename = "ranges_deg")]
    pub ranges: RandomRanges,
}

impl RandomSet {
    /// `n` cases held out from the sweep seeded with `sweep_seed`; `n` is bounded by
    /// [`MAX_RANDOM`] (the error names the field `random`).
    pub fn new(n: usize, sweep_seed: u64) -> anfis::Result<RandomSet> {
        RandomSet::check(n)?;
        Ok(RandomSet {
            n,
            seed: sweep_seed ^ RANDOM_SEED_SALT,
            ranges: RANDOM_RANGES,
        })
    }

    /// Checks a case count against [`MAX_RANDOM`] (the error names the field `random`).
    pub fn check(n: usize) -> anfis::Result<()> {
        if n > MAX_RANDOM {
            return Err(anfis::Error::at(
                "random",
                format!("{n} random cases is more than the {MAX_RANDOM} one verification flies"),
            ));
        }
        Ok(())
    }

    /// The cases, `random-0` … in draw order (z, φ, θ, ψ per case).
    pub fn cases(&self) -> Vec<Case> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let r = self.ranges;
        (0..self.n)
            .map(|k| {
                let mut v = [0.0; 4];
                for (x, r) in v.iter_mut().zip([r.z_m, r.phi, r.theta, r.psi]) {
                    *x = rng.gen_range(r[0]..=r[1]);
                }
                Case::new(&format!("random-{k}"), v[0], v[1], v[2], v[3])
            })
            .collect()
    }
}

/// The thesis's Case I figures (chapter "Closed-loop response", Case I): settling times [s]
/// of its PD and fuzzy controllers and the improvements it states.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThesisCase1 {
    /// PD altitude settling time.
    pub pd_z_settling: f64,
    /// Fuzzy altitude settling time.
    pub anfis_z_settling: f64,
    /// PD roll settling time.
    pub pd_phi_settling: f64,
    /// Fuzzy roll settling time.
    pub anfis_phi_settling: f64,
    /// Stated altitude improvement ("43 %").
    pub z_reduction: f64,
    /// Stated roll improvement ("58 %").
    pub phi_reduction: f64,
}

/// The thesis's Case I: z 14 s vs 8 s (43 %), φ 12 s vs 5 s (58 %).
pub const THESIS_CASE1: ThesisCase1 = ThesisCase1 {
    pd_z_settling: 14.0,
    anfis_z_settling: 8.0,
    pd_phi_settling: 12.0,
    anfis_phi_settling: 5.0,
    z_reduction: 0.43,
    phi_reduction: 0.58,
};
