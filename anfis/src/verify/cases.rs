//! The flights `anfis verify` flies: the thesis's closed-loop study and its two ANFIS
//! cases (setpoint 0, 20 s, Ts 0.01 s), and a seeded random set.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// An initial condition (z [m]; angles [deg]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case {
    /// Name.
    pub name: String,
    /// Initial (z, φ, θ, ψ).
    pub init: Init,
}

/// Initial (z [m], φ, θ, ψ [deg]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Init {
    /// z₀ [m].
    pub z: f64,
    /// φ₀ [deg].
    pub phi: f64,
    /// θ₀ [deg].
    pub theta: f64,
    /// ψ₀ [deg].
    pub psi: f64,
}

impl Init {
    /// The plant state.
    pub fn state(&self) -> [f64; crate::quad::NX] {
        crate::quad::initial_state(
            self.z,
            self.phi.to_radians(),
            self.theta.to_radians(),
            self.psi.to_radians(),
        )
    }
}

/// The thesis's cases: "Closed-loop behaviour" (2 m, 15°, 15°, 15°), ANFIS Case I
/// (2 m, 30°, −30°, 0°) and Case II (0 m, 70°, −60°, 20°).
pub fn thesis_cases() -> Vec<Case> {
    let c = |name: &str, z, phi, theta, psi| Case {
        name: name.into(),
        init: Init { z, phi, theta, psi },
    };
    vec![
        c("thesis-15deg", 2.0, 15.0, 15.0, 15.0),
        c("case-1", 2.0, 30.0, -30.0, 0.0),
        c("case-2", 0.0, 70.0, -60.0, 20.0),
    ]
}

/// Seed of the random set: distinct from any training sweep's seed by construction (the
/// sweep seed is mixed with a constant), so verification flights are held out.
pub const RANDOM_SEED_SALT: u64 = 0x005e_ed0f_7e57;

/// Ranges of the random set: z ∈ [−3, 3] m, φ, θ ∈ [−45°, 45°], ψ ∈ [−30°, 30°].
pub const RANDOM_RANGES: [[f64; 2]; 4] = [[-3.0, 3.0], [-45.0, 45.0], [-45.0, 45.0], [-30.0, 30.0]];

/// `n` random initial conditions from `seed`.
pub fn random_cases(n: usize, seed: u64) -> Vec<Case> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ RANDOM_SEED_SALT);
    (0..n)
        .map(|k| {
            let mut v = [0.0; 4];
            for (x, r) in v.iter_mut().zip(RANDOM_RANGES) {
                *x = rng.gen_range(r[0]..=r[1]);
            }
            Case {
                name: format!("random-{k}"),
                init: Init {
                    z: v[0],
                    phi: v[1],
                    theta: v[2],
                    psi: v[3],
                },
            }
        })
        .collect()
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
