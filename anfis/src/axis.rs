//! The four controlled axes, named once.

use serde::{Deserialize, Serialize};

/// A controlled axis, in the order used everywhere: altitude z, then the Euler angles
/// roll φ, pitch θ and yaw ψ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// Altitude [m].
    Z,
    /// Roll [rad].
    Phi,
    /// Pitch [rad].
    Theta,
    /// Yaw [rad].
    Psi,
}

impl Axis {
    /// Every axis, in order.
    pub const ALL: [Axis; 4] = [Axis::Z, Axis::Phi, Axis::Theta, Axis::Psi];
    /// The attitude axes, in order.
    pub const ATTITUDE: [Axis; 3] = [Axis::Phi, Axis::Theta, Axis::Psi];
    /// The attitude axes with their names (the choices of `--axis`).
    pub const ATTITUDE_NAMED: [(Axis, &'static str); 3] = [
        (Axis::Phi, "phi"),
        (Axis::Theta, "theta"),
        (Axis::Psi, "psi"),
    ];

    /// Its name in files, flags and reports (`z`, `phi`, `theta`, `psi`).
    pub fn name(self) -> &'static str {
        match self {
            Axis::Z => "z",
            Axis::Phi => "phi",
            Axis::Theta => "theta",
            Axis::Psi => "psi",
        }
    }

    /// The axis called `name`.
    pub fn from_name(name: &str) -> Option<Axis> {
        Axis::ALL.into_iter().find(|a| a.name() == name)
    }

    /// Its position in [`Axis::ALL`] (z 0 … ψ 3): the index of per-axis arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Its position among the attitude axes (φ 0, θ 1, ψ 2); `None` for z.
    pub fn attitude_index(self) -> Option<usize> {
        self.index().checked_sub(1)
    }
}

impl std::fmt::Display for Axis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
