//! The thesis's nonlinear quadcopter model (chapter "Quadcopter modelling", summary
//! equations) and its exact mixer.
//!
//! State x = (x, y, z, vx, vy, vz, φ, θ, ψ, p, q, r): world-frame position and velocity,
//! Z-Y-X Euler angles and body rates.
//!
//! * Newton in the world frame: ξ̈ = (0, 0, −g) + (F/m)·R·e₃ with R = Rz(ψ)·Ry(θ)·Rx(φ), so
//!   ẍ = F/m (cψ sθ cφ + sψ sφ), ÿ = F/m (sψ sθ cφ − cψ sφ), z̈ = F/m cθ cφ − g.
//! * Euler in the body frame: ṗ = ((Iyy − Izz) q r + τφ)/Ixx, q̇ = ((Izz − Ixx) p r + τθ)/Iyy,
//!   ṙ = ((Ixx − Iyy) p q + τψ)/Izz.
//! * Kinematics Θ̇ = η(Θ)·(p, q, r): φ̇ = p + sφ tθ q + cφ tθ r, θ̇ = cφ q − sφ r,
//!   ψ̇ = (sφ q + cφ r)/cθ.
//! * X configuration (thesis eq. "force" and "torques"), ω in rpm:
//!   F = C_T Σ ωᵢ², τφ = d C_T (ω₁² − ω₂² − ω₃² + ω₄²), τθ = d C_T (ω₁² + ω₂² − ω₃² − ω₄²),
//!   τψ = C_D (ω₁² − ω₂² + ω₃² − ω₄²).
//!
//! The plant knows nothing about controllers or fuzzy logic.

use super::params::Plant;

/// Number of rigid-body state variables.
pub const NX: usize = 12;

/// Indices into the state vector.
pub mod idx {
    /// x position [m].
    pub const X: usize = 0;
    /// y position [m].
    pub const Y: usize = 1;
    /// z position (altitude) [m].
    pub const Z: usize = 2;
    /// World-frame velocity x [m/s].
    pub const VX: usize = 3;
    /// World-frame velocity y [m/s].
    pub const VY: usize = 4;
    /// World-frame velocity z [m/s].
    pub const VZ: usize = 5;
    /// Roll φ [rad].
    pub const PHI: usize = 6;
    /// Pitch θ [rad].
    pub const THETA: usize = 7;
    /// Yaw ψ [rad].
    pub const PSI: usize = 8;
    /// Body rate p [rad/s].
    pub const P: usize = 9;
    /// Body rate q [rad/s].
    pub const Q: usize = 10;
    /// Body rate r [rad/s].
    pub const R: usize = 11;
}

/// Thrust F [N] and body torques (τφ, τθ, τψ) [N·m] from squared motor speeds [rpm²].
#[inline]
pub fn thrust_torques(plant: &Plant, w2: &[f64; 4]) -> [f64; 4] {
    let ct = plant.thrust_coeff;
    let dct = plant.arm_length * ct;
    [
        ct * (w2[0] + w2[1] + w2[2] + w2[3]),
        dct * (w2[0] - w2[1] - w2[2] + w2[3]),
        dct * (w2[0] + w2[1] - w2[2] - w2[3]),
        plant.drag_coeff * (w2[0] - w2[1] + w2[2] - w2[3]),
    ]
}

/// The thesis's mixer (section "Control system architecture"): squared motor speeds that
/// produce U = (F, τφ, τθ, τψ) exactly; the inverse of [`thrust_torques`].
///
/// ω₁² = U₁/(4C_T) + U₂/(4dC_T) + U₃/(4dC_T) + U₄/(4C_D), and so on with the thesis's signs.
/// Values may be negative (an infeasible demand); [`clip_squared`] is applied before use.
#[inline]
pub fn mix(plant: &Plant, u: &[f64; 4]) -> [f64; 4] {
    let a = u[0] / (4.0 * plant.thrust_coeff);
    let b = u[1] / (4.0 * plant.arm_length * plant.thrust_coeff);
    let c = u[2] / (4.0 * plant.arm_length * plant.thrust_coeff);
    let d = u[3] / (4.0 * plant.drag_coeff);
    [a + b + c + d, a - b + c - d, a - b - c + d, a + b - c - d]
}

/// Clips negative squared speeds to zero, then takes the square root: a motor cannot spin
/// with imaginary speed, and this never yields NaN.
#[inline]
pub fn clip_squared(w2: &[f64; 4]) -> [f64; 4] {
    w2.map(|v| if v > 0.0 { v.sqrt() } else { 0.0 })
}

/// Time derivative of the rigid-body state for thrust and torques `ft` = (F, τφ, τθ, τψ).
#[inline]
pub fn derivative(plant: &Plant, s: &[f64; NX], ft: &[f64; 4]) -> [f64; NX] {
    let (sphi, cphi) = s[idx::PHI].sin_cos();
    let (sth, cth) = s[idx::THETA].sin_cos();
    let (spsi, cpsi) = s[idx::PSI].sin_cos();
    let (p, q, r) = (s[idx::P], s[idx::Q], s[idx::R]);
    let f_m = ft[0] / plant.mass;
    let tth = sth / cth;
    [
        s[idx::VX],
        s[idx::VY],
        s[idx::VZ],
        f_m * (cpsi * sth * cphi + spsi * sphi),
        f_m * (spsi * sth * cphi - cpsi * sphi),
        f_m * (cth * cphi) - plant.gravity,
        p + sphi * tth * q + cphi * tth * r,
        cphi * q - sphi * r,
        (sphi * q + cphi * r) / cth,
        ((plant.iyy - plant.izz) * q * r + ft[1]) / plant.ixx,
        ((plant.izz - plant.ixx) * p * r + ft[2]) / plant.iyy,
        ((plant.ixx - plant.iyy) * p * q + ft[3]) / plant.izz,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mixer_inverts_torques() {
        let plant = Plant::default();
        for u in [
            [8.829, 0.0, 0.0, 0.0],
            [9.5, 0.02, -0.01, 0.003],
            [4.0, -0.1, 0.3, -0.05],
        ] {
            let back = thrust_torques(&plant, &mix(&plant, &u));
            for k in 0..4 {
                assert!(
                    (back[k] - u[k]).abs() <= 1e-12 * (1.0 + u[k].abs()),
                    "{k}: {} vs {}",
                    back[k],
                    u[k]
                );
            }
        }
    }

    #[test]
    fn clipping_never_nan() {
        let w = clip_squared(&[-1.0, 0.0, 4.0, f64::MIN]);
        assert_eq!(w, [0.0, 0.0, 2.0, 0.0]);
    }

    #[test]
    fn hover_speed_matches_thesis() {
        // Thesis eq. (we): ω_e = 6657.5 rpm.
        let w = Plant::default().hover_rpm();
        assert!((w - 6657.5).abs() < 0.05, "{w}");
    }
}
