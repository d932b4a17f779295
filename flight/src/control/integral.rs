//! Integral action, for the tuned controllers (a heavier airframe hovers below its
//! setpoint without it): u_I = Ki·s with s the running sum of Ts·e, updated after use
//! (u_I,k = Ki·s_k, s_{k+1} = s_k + Ts·e_k, forward Euler) and clamped so |Ki·s| ≤ limit
//! (anti-windup). The generated controller step implements the same update.

pub use anfis::format::controller::Integral;

/// One loop's integral state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegralState {
    ki: f64,
    bound: f64,
    ts: f64,
    s: f64,
}

impl IntegralState {
    /// A zeroed integrator sampled every `ts`.
    pub fn new(i: Integral, ts: f64) -> IntegralState {
        let bound = if i.ki > 0.0 { i.limit / i.ki } else { 0.0 };
        IntegralState {
            ki: i.ki,
            bound,
            ts,
            s: 0.0,
        }
    }

    /// Ki·s for this tick, then s advances by Ts·e (clamped).
    #[inline]
    pub fn step(&mut self, e: f64) -> f64 {
        let u = self.ki * self.s;
        self.s = (self.s + self.ts * e).clamp(-self.bound, self.bound);
        u
    }

    /// Back to zero.
    pub fn reset(&mut self) {
        self.s = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_then_clamps() {
        let mut s = IntegralState::new(
            Integral {
                ki: 2.0,
                limit: 1.0,
            },
            0.1,
        );
        assert_eq!(s.step(1.0), 0.0);
        assert!((s.step(1.0) - 0.2).abs() < 1e-12);
        for _ in 0..100 {
            s.step(1.0);
        }
        assert!((s.step(-1.0) - 1.0).abs() < 1e-12, "clamped at the limit");
        assert!(Integral {
            ki: -1.0,
            limit: 1.0
        }
        .check()
        .is_err());
        assert!(Integral {
            ki: 1.0,
            limit: 0.0
        }
        .check()
        .is_err());
    }
}
