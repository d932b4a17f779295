//! Input and output scaling baked into a system: the tuned models stay plain Sugeno
//! systems, so export, codegen and eval work on them unchanged.
//!
//! For input gains kᵢ > 0 and an output gain G around the level U₀,
//! f'(x) = U₀ + G·(f(k ⊙ x) − U₀). Each input MF is rewritten so μ'(x) = μ(k·x) (centres
//! and widths divided by k; sigmoid slopes multiplied), each range divided by k, each
//! linear consequent's input coefficients multiplied by kᵢ, and every consequent mapped
//! z ↦ U₀ + G·(z − U₀). The last step needs the normalized firing strengths to sum to 1:
//! weighted-average defuzzification only.

use super::defuzz::Defuzz;
use super::mf::{Mf, MfKind};
use super::types::{Consequent, Fis};
use crate::error::{Error, Result};

/// Smallest gain a loop may apply to a shared model.
pub const MIN_GAIN: f64 = 1e-6;
/// Largest gain a loop may apply to a shared model.
pub const MAX_GAIN: f64 = 1e6;

impl Mf {
    /// The MF of x where μ'(x) = μ(k·x), for k > 0.
    pub fn rescaled(&self, k: f64) -> Mf {
        let p = self.p;
        let q = match self.kind {
            // [a b c]: |(kx − c)/a| = |(x − c/k)/(a/k)|.
            MfKind::GBell => [p[0] / k, p[1], p[2] / k, 0.0],
            // [σ c] and [σ₁ c₁ σ₂ c₂].
            MfKind::Gauss => [p[0] / k, p[1] / k, 0.0, 0.0],
            MfKind::Gauss2 => [p[0] / k, p[1] / k, p[2] / k, p[3] / k],
            // Breakpoints.
            MfKind::Tri => [p[0] / k, p[1] / k, p[2] / k, 0.0],
            MfKind::Trap | MfKind::Pi => [p[0] / k, p[1] / k, p[2] / k, p[3] / k],
            MfKind::S | MfKind::Z => [p[0] / k, p[1] / k, 0.0, 0.0],
            // a(kx − c) = (a·k)(x − c/k).
            MfKind::Sig => [p[0] * k, p[1] / k, 0.0, 0.0],
            MfKind::DSig | MfKind::PSig => [p[0] * k, p[1] / k, p[2] * k, p[3] / k],
        };
        Mf {
            kind: self.kind,
            p: q,
        }
    }
}

impl Fis {
    /// U₀ + G·(f(k ⊙ x) − U₀) as a system of the same structure; errors for gains that
    /// are not finite and positive, or a weighted-sum system.
    pub fn scaled(&self, output_gain: f64, input_gains: &[f64], level: f64) -> Result<Fis> {
        let n = self.n_inputs();
        if input_gains.len() != n {
            return Err(Error::at(
                "input_gains",
                format!("{} gains for {n} inputs", input_gains.len()),
            ));
        }
        if !self.is_single_sugeno() {
            return Err(Error::at(
                "type",
                "output scaling needs a single-output Sugeno system",
            ));
        }
        if self.defuzz != Defuzz::WtAver {
            return Err(Error::at(
                "defuzz_method",
                "output scaling needs weighted-average defuzzification",
            ));
        }
        let names = ["output_gain".to_string()]
            .into_iter()
            .chain((0..n).map(|i| format!("input_gains[{i}]")));
        let gains = std::iter::once(output_gain).chain(input_gains.iter().copied());
        for (name, g) in names.zip(gains) {
            if !(g.is_finite() && (MIN_GAIN..=MAX_GAIN).contains(&g)) {
                return Err(Error::at(
                    name,
                    format!(
                        "must be a number in [{MIN_GAIN:e}, {MAX_GAIN:e}], got {}",
                        crate::error::num(g)
                    ),
                ));
            }
        }
        let mut out = self.clone();
        for (inp, &k) in out.inputs.iter_mut().zip(input_gains) {
            inp.range = [inp.range[0] / k, inp.range[1] / k];
            for m in &mut inp.mfs {
                m.mf = m.mf.rescaled(k);
            }
        }
        let map = |z: f64| level + output_gain * (z - level);
        for m in &mut out.output_mut().mfs {
            m.consequent = match &m.consequent {
                Consequent::Linear(p) => {
                    let mut q: Vec<f64> = (0..n)
                        .map(|i| output_gain * p[i] * input_gains[i])
                        .collect();
                    q.push(map(p[n]));
                    Consequent::Linear(q)
                }
                Consequent::Constant(c) => Consequent::Constant(map(*c)),
                Consequent::Set(s) => Consequent::Set(*s),
            };
        }
        out.output_mut().range = [map(self.output().range[0]), map(self.output().range[1])];
        // Within the gain bounds a valid system stays valid but for overflow in its
        // consequents: said as the gains', not as an MF's parameter.
        out.validate().map_err(|e| {
            Error::at(
                "output_gain",
                format!("scales the system out of double precision ({e})"),
            )
        })?;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_family_rescales_exactly() {
        let params: &[(MfKind, &[f64])] = &[
            (MfKind::GBell, &[0.8, 2.5, 0.3]),
            (MfKind::Gauss, &[0.7, 0.2]),
            (MfKind::Gauss2, &[0.4, -0.5, 0.6, 0.8]),
            (MfKind::Tri, &[-1.0, 0.2, 1.5]),
            (MfKind::Trap, &[-1.5, -0.5, 0.5, 2.0]),
            (MfKind::Sig, &[3.0, 0.5]),
            (MfKind::DSig, &[4.0, -1.0, 4.0, 1.0]),
            (MfKind::PSig, &[4.0, -1.0, -4.0, 1.0]),
            (MfKind::Pi, &[-1.5, -0.5, 0.5, 2.0]),
            (MfKind::S, &[-1.0, 1.0]),
            (MfKind::Z, &[-1.0, 1.0]),
        ];
        for (kind, p) in params {
            let m = Mf::new(*kind, p);
            for k in [0.25, 3.0] {
                let r = m.rescaled(k);
                for i in 0..=100 {
                    let x = -3.0 + 6.0 * i as f64 / 100.0;
                    assert!(
                        (r.eval(x) - m.eval(k * x)).abs() < 1e-12,
                        "{kind:?} k {k} x {x}"
                    );
                }
            }
        }
    }
}
