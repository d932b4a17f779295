//! Hover linearization as a numerical Jacobian of the nonlinear model.
//!
//! With the mixer exactly inverting the thrust/torque map, the model's input can be taken
//! as U = (F, τφ, τθ, τψ). At hover (x = 0, U = (mg, 0, 0, 0)) the Jacobians A = ∂f/∂x and
//! B = ∂f/∂U are computed by central differences; analytically (thesis section
//! "Linearization") z̈ = ΔU₁/m, φ̈ = U₂/Ixx, θ̈ = U₃/Iyy, ψ̈ = U₄/Izz, ẍ = gθ, ÿ = −gφ.

use serde::Serialize;

use crate::quad::dynamics::derivative;
use crate::quad::{idx, Plant, NX};

/// The linearized model ẋ = A·x + B·ΔU around hover.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Linearization {
    /// ∂f/∂x, row-major 12×12.
    pub a: Vec<Vec<f64>>,
    /// ∂f/∂U, row-major 12×4.
    pub b: Vec<Vec<f64>>,
}

impl Linearization {
    /// The double-integrator gain b of each controlled axis: ÿ = b·U for (z, φ, θ, ψ).
    pub fn axis_gains(&self) -> [f64; 4] {
        [
            self.b[idx::VZ][0],
            self.b[idx::P][1],
            self.b[idx::Q][2],
            self.b[idx::R][3],
        ]
    }
}

/// Central-difference Jacobians at hover, step 1e-6 (relative to max(1, |value|)).
pub fn linearize_hover(plant: &Plant) -> Linearization {
    let x0 = [0.0; NX];
    let u0 = [plant.weight(), 0.0, 0.0, 0.0];
    let h = |v: f64| 1e-6 * v.abs().max(1.0);
    let mut a = vec![vec![0.0; NX]; NX];
    for j in 0..NX {
        let (mut xp, mut xm) = (x0, x0);
        let hj = h(x0[j]);
        xp[j] += hj;
        xm[j] -= hj;
        let (fp, fm) = (derivative(plant, &xp, &u0), derivative(plant, &xm, &u0));
        for i in 0..NX {
            a[i][j] = (fp[i] - fm[i]) / (2.0 * hj);
        }
    }
    let mut b = vec![vec![0.0; 4]; NX];
    for j in 0..4 {
        let (mut up, mut um) = (u0, u0);
        let hj = h(u0[j]);
        up[j] += hj;
        um[j] -= hj;
        let (fp, fm) = (derivative(plant, &x0, &up), derivative(plant, &x0, &um));
        for i in 0..NX {
            b[i][j] = (fp[i] - fm[i]) / (2.0 * hj);
        }
    }
    Linearization { a, b }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_matches_analytic() {
        let plant = Plant::default();
        let lin = linearize_hover(&plant);
        let mut a = vec![vec![0.0; NX]; NX];
        a[idx::X][idx::VX] = 1.0;
        a[idx::Y][idx::VY] = 1.0;
        a[idx::Z][idx::VZ] = 1.0;
        a[idx::VX][idx::THETA] = plant.gravity;
        a[idx::VY][idx::PHI] = -plant.gravity;
        a[idx::PHI][idx::P] = 1.0;
        a[idx::THETA][idx::Q] = 1.0;
        a[idx::PSI][idx::R] = 1.0;
        let mut b = vec![vec![0.0; 4]; NX];
        b[idx::VZ][0] = 1.0 / plant.mass;
        b[idx::P][1] = 1.0 / plant.ixx;
        b[idx::Q][2] = 1.0 / plant.iyy;
        b[idx::R][3] = 1.0 / plant.izz;
        for i in 0..NX {
            for j in 0..NX {
                assert!(
                    (lin.a[i][j] - a[i][j]).abs() < 1e-7,
                    "A[{i}][{j}] = {}",
                    lin.a[i][j]
                );
            }
            for j in 0..4 {
                let tol = 1e-7 * b[i][j].abs().max(1.0);
                assert!(
                    (lin.b[i][j] - b[i][j]).abs() < tol,
                    "B[{i}][{j}] = {}",
                    lin.b[i][j]
                );
            }
        }
    }
}
