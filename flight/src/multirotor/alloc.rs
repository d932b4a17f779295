//! Control allocation: rotor speeds for a collective thrust and body moments.
//!
//! With rotor thrusts f (all along body z), the wrench is W = A f, A (4 × n) with columns
//! (1, r_y, −r_x, κ·s) for a rotor at r spinning in direction s, κ = k_m / k_η (the moment
//! of a thrust at r is r × f e₃; its drag torque s·k_m·ω² = s·κ·f). The least-norm
//! solution f = Aᵀ(AAᵀ)⁻¹ W is A⁻¹ W for four rotors — RotorPy's `TM_to_f` — and spreads
//! the load evenly over more. Speeds are sign(f)·√(|f| / k_η), as RotorPy's `cmd_ctbm`
//! abstraction computes them; the plant clips them to its speed range.

use super::airframe::Airframe;
use super::{gram, solve4, wrench_columns};

/// The allocation of one airframe.
#[derive(Debug, Clone, PartialEq)]
pub struct Allocation {
    /// n × 4: rotor thrust per unit of (thrust, m_x, m_y, m_z).
    pinv: Vec<[f64; 4]>,
    k_eta: f64,
}

impl Allocation {
    /// `None` when the rotors cannot produce every wrench (AAᵀ singular).
    pub fn of(af: &Airframe) -> Option<Allocation> {
        let cols = wrench_columns(&af.rotors, af.k_m / af.k_eta);
        let aat = gram(&cols);
        // Columns of (AAᵀ)⁻¹, one unit vector at a time.
        let mut inv = [[0.0; 4]; 4];
        for j in 0..4 {
            let mut e = [0.0; 4];
            e[j] = 1.0;
            let x = solve4(aat, e)?;
            for i in 0..4 {
                inv[i][j] = x[i];
            }
        }
        let pinv = cols
            .iter()
            .map(|c| std::array::from_fn(|j| (0..4).map(|i| c[i] * inv[i][j]).sum()))
            .collect();
        Some(Allocation {
            pinv,
            k_eta: af.k_eta,
        })
    }

    /// Rotor thrusts [N] for W = (thrust [N], moments [N·m] about body x, y, z).
    pub fn thrusts(&self, w: &[f64; 4]) -> Vec<f64> {
        self.pinv
            .iter()
            .map(|row| (0..4).map(|j| row[j] * w[j]).sum())
            .collect()
    }

    /// Commanded rotor speeds [rad/s] for W (not yet clipped).
    pub fn speeds(&self, w: &[f64; 4]) -> Vec<f64> {
        self.thrusts(w)
            .into_iter()
            .map(|f| {
                let s = f / self.k_eta;
                s.signum() * s.abs().sqrt()
            })
            .collect()
    }
}
