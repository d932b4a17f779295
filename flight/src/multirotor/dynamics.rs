//! The multirotor's equations of motion, with RotorPy's rotor and aerodynamic model.
//!
//! State: world position x and velocity v (z up), attitude q (unit quaternion, x-y-z-w,
//! body to world), body rates ω, rotor speeds Ω. With R = R(q), the body-frame airspeed
//! a = Rᵀ(v − wind), and each rotor's local airspeed aᵢ = a + ω × rᵢ:
//!
//! * rotor i: thrust Tᵢ = (k_η Ωᵢ² + k_h (aᵢₓ² + aᵢᵧ²)) e₃, rotor drag and induced inflow
//!   Hᵢ = −Ωᵢ diag(k_d, k_d, k_z) aᵢ, flapping Mᵢ = −k_flap Ωᵢ (aᵢ × e₃), drag torque
//!   sᵢ k_m Ωᵢ² e₃;
//! * the frame: parasitic drag D = −|a| diag(c_Dx, c_Dy, c_Dz) a at the centre of mass;
//! * F = Σ(Tᵢ + Hᵢ) + D, M = Σ rᵢ × (Tᵢ + Hᵢ) + Σ(sᵢ k_m Ωᵢ² e₃ + Mᵢ) in body axes;
//! * ẋ = v, v̇ = (R F)/m − g e₃, q̇ = ½ q ⊗ (ω, 0), ω̇ = I⁻¹(M − ω × Iω),
//!   Ω̇ = (Ω_cmd − Ω)/τ_m with Ω_cmd clipped to the speed range and held over a step.
//!
//! These are RotorPy's (rotorpy 3.0, `Multirotor._s_dot_fn` and `compute_body_wrench`),
//! written from its equations; the aerodynamic terms model rotor drag and inflow after
//! Svacha, Mohta and Kumar, "Improving quadrotor trajectory tracking by compensating for
//! aerodynamic effects", ICUAS 2017. Integrated here with classic RK4 at a fixed step and
//! the quaternion renormalized after each step (RotorPy renormalizes too).

use super::airframe::Airframe;
use super::{cross, inv3, mat_vec, rotation};

/// The state of a multirotor.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Position [m], world frame, z up.
    pub x: [f64; 3],
    /// Velocity [m/s], world frame.
    pub v: [f64; 3],
    /// Attitude, x-y-z-w, body to world.
    pub q: [f64; 4],
    /// Body rates [rad/s].
    pub w: [f64; 3],
    /// Rotor speeds [rad/s].
    pub rotor: Vec<f64>,
}

impl State {
    /// At rest, level, at `x`, rotors at hover speed.
    pub fn hover(af: &Airframe, x: [f64; 3]) -> State {
        State {
            x,
            v: [0.0; 3],
            q: [0.0, 0.0, 0.0, 1.0],
            w: [0.0; 3],
            rotor: vec![af.hover_speed(); af.rotors.len()],
        }
    }

    fn axpy(&self, h: f64, d: &Deriv) -> State {
        let add3 = |a: &[f64; 3], b: &[f64; 3]| std::array::from_fn(|i| a[i] + h * b[i]);
        State {
            x: add3(&self.x, &d.x),
            v: add3(&self.v, &d.v),
            q: std::array::from_fn(|i| self.q[i] + h * d.q[i]),
            w: add3(&self.w, &d.w),
            rotor: self
                .rotor
                .iter()
                .zip(&d.rotor)
                .map(|(a, b)| a + h * b)
                .collect(),
        }
    }
}

/// The time derivative of a [`State`].
#[derive(Debug, Clone, PartialEq)]
pub struct Deriv {
    x: [f64; 3],
    v: [f64; 3],
    q: [f64; 4],
    w: [f64; 3],
    rotor: Vec<f64>,
}

/// The body-frame force and moment on the vehicle (see the module's equations).
pub fn body_wrench(af: &Airframe, s: &State, wind: &[f64; 3], aero: bool) -> ([f64; 3], [f64; 3]) {
    let r = rotation(&s.q);
    let rel = [s.v[0] - wind[0], s.v[1] - wind[1], s.v[2] - wind[2]];
    // Rᵀ·rel: the airspeed in body axes.
    let a: [f64; 3] = std::array::from_fn(|i| (0..3).map(|k| r[k][i] * rel[k]).sum());
    let c = af.aero;
    let mut f = [0.0; 3];
    let mut m = [0.0; 3];
    if aero {
        let speed = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        f[0] -= speed * c.c_dx * a[0];
        f[1] -= speed * c.c_dy * a[1];
        f[2] -= speed * c.c_dz * a[2];
    }
    for (rot, &om) in af.rotors.iter().zip(&s.rotor) {
        let mut fi = [0.0, 0.0, af.k_eta * om * om];
        if aero {
            let wr = cross(&s.w, &rot.position);
            let ai = [a[0] + wr[0], a[1] + wr[1], a[2] + wr[2]];
            fi[2] += c.k_h * (ai[0] * ai[0] + ai[1] * ai[1]);
            fi[0] -= om * c.k_d * ai[0];
            fi[1] -= om * c.k_d * ai[1];
            fi[2] -= om * c.k_z * ai[2];
            // ai × e₃ = (ai_y, −ai_x, 0).
            m[0] -= c.k_flap * om * ai[1];
            m[1] += c.k_flap * om * ai[0];
        }
        let mi = cross(&rot.position, &fi);
        for k in 0..3 {
            f[k] += fi[k];
            m[k] += mi[k];
        }
        m[2] += rot.direction * af.k_m * om * om;
    }
    (f, m)
}

/// ṡ for commanded rotor speeds `cmd` (already clipped) and a wind velocity.
pub fn derivative(af: &Airframe, s: &State, cmd: &[f64], wind: &[f64; 3], aero: bool) -> Deriv {
    let (fb, mb) = body_wrench(af, s, wind, aero);
    let r = rotation(&s.q);
    let fw = mat_vec(&r, &fb);
    let inertia = af.inertia.matrix();
    let iw = mat_vec(&inertia, &s.w);
    let gyro = cross(&s.w, &iw);
    let rhs = [mb[0] - gyro[0], mb[1] - gyro[1], mb[2] - gyro[2]];
    let wdot = mat_vec(&inv3(&inertia), &rhs);
    let [qx, qy, qz, qw] = s.q;
    let [p, q, rr] = s.w;
    Deriv {
        x: s.v,
        v: [
            fw[0] / af.mass,
            fw[1] / af.mass,
            fw[2] / af.mass - af.gravity,
        ],
        q: [
            0.5 * (qw * p + qy * rr - qz * q),
            0.5 * (qw * q + qz * p - qx * rr),
            0.5 * (qw * rr + qx * q - qy * p),
            -0.5 * (qx * p + qy * q + qz * rr),
        ],
        w: wdot,
        rotor: cmd
            .iter()
            .zip(&s.rotor)
            .map(|(c, o)| (c - o) / af.tau_m)
            .collect(),
    }
}

/// Advances `s` by `dt` with the commanded speeds held (clipped to the airframe's range),
/// in `substeps` RK4 steps; renormalizes the quaternion.
pub fn step(
    af: &Airframe,
    s: &State,
    cmd: &[f64],
    wind: &[f64; 3],
    aero: bool,
    dt: f64,
    substeps: usize,
) -> State {
    let cmd: Vec<f64> = cmd
        .iter()
        .map(|c| c.clamp(af.rotor_speed_min, af.rotor_speed_max))
        .collect();
    let h = dt / substeps.max(1) as f64;
    let mut s = s.clone();
    for _ in 0..substeps.max(1) {
        let k1 = derivative(af, &s, &cmd, wind, aero);
        let k2 = derivative(af, &s.axpy(h / 2.0, &k1), &cmd, wind, aero);
        let k3 = derivative(af, &s.axpy(h / 2.0, &k2), &cmd, wind, aero);
        let k4 = derivative(af, &s.axpy(h, &k3), &cmd, wind, aero);
        let sum = Deriv {
            x: std::array::from_fn(|i| k1.x[i] + 2.0 * k2.x[i] + 2.0 * k3.x[i] + k4.x[i]),
            v: std::array::from_fn(|i| k1.v[i] + 2.0 * k2.v[i] + 2.0 * k3.v[i] + k4.v[i]),
            q: std::array::from_fn(|i| k1.q[i] + 2.0 * k2.q[i] + 2.0 * k3.q[i] + k4.q[i]),
            w: std::array::from_fn(|i| k1.w[i] + 2.0 * k2.w[i] + 2.0 * k3.w[i] + k4.w[i]),
            rotor: (0..cmd.len())
                .map(|i| k1.rotor[i] + 2.0 * k2.rotor[i] + 2.0 * k3.rotor[i] + k4.rotor[i])
                .collect(),
        };
        s = s.axpy(h / 6.0, &sum);
        let n = s.q.iter().map(|v| v * v).sum::<f64>().sqrt();
        if n > 0.0 && n.is_finite() {
            s.q = s.q.map(|v| v / n);
        }
    }
    s
}
