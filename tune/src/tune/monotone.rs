//! The shipped ANFIS structure, monotone by construction.
//!
//! Per input, five Gaussian MFs of one width σ with ordered centres (genfis1's gaussmf
//! grid over the trained model's ranges); 25 rules, one per pair; rule (i, j)'s
//! consequent zᵢⱼ = p·e + q·ė + f(i + j) with slopes p, q > 0 shared by every rule and
//! f nondecreasing — the diagonal rule table of the classic fuzzy PD (MacVicar-Whelan,
//! "Fuzzy sets for man-machine interaction", Int. J. Man-Machine Studies 8, 1976): the
//! offset grows with i + j, a fuzzy sliding variable, and can saturate where a PD keeps
//! pushing. Nine offsets per model keep the search small enough for the same optimizer
//! budget as the PID's.
//!
//! Why that is monotone everywhere: the normalized strengths are āᵢ(e)·b̄ⱼ(ė), and
//! U = p·e + q·ė + Σᵢⱼ āᵢ b̄ⱼ rᵢⱼ with rᵢⱼ = f(i + j) nondecreasing in i and in j. For
//! Gaussians of one width, ∂ log aᵢ/∂e = (mᵢ − e)/σ² =: gᵢ grows with the centre mᵢ, and
//! ∂āᵢ/∂e = āᵢ(gᵢ − Σₖ āₖgₖ), so ∂U/∂e = p + Σⱼ b̄ⱼ Cov_ā(g, r·ⱼ) — and the covariance of
//! two sequences ordered alike is ≥ 0 (Chebyshev's sum inequality). The same holds for
//! ė. Input gains kₑ, k_ė > 0 and an output gain G > 0 ([`anfis::fis::Fis::scaled`])
//! keep both signs, and so do the firmware's input clamp and output clamp. (Gbell MFs
//! would not do: their log-slope falls again in the tails, which is where the trained
//! surfaces turn.)
//!
//! The optimizer's coordinates of a model: ln p, ln q and its nine offsets (scaled),
//! made nondecreasing by [`nondecreasing`].

use anfis::fis::{
    AndMethod, Consequent, Defuzz, Fis, Input, InputMf, MfKind, OrMethod, Output, OutputMf, Rule,
};
use anfis::train::genfis::initial_mfs;

/// MFs per input.
pub const MFS: usize = 5;

/// Offsets per model: one per value of i + j.
pub const OFFSETS: usize = 2 * MFS - 1;

/// The optimizer's coordinates per model: ln p, ln q and the offsets.
pub const COORDINATES: usize = 2 + OFFSETS;

/// A monotone model's free parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Monotone {
    /// Shared slope on e (> 0).
    pub p: f64,
    /// Shared slope on ė (> 0).
    pub q: f64,
    /// f(i + j), nondecreasing.
    pub f: [f64; OFFSETS],
}

/// `raw` made nondecreasing: the mean of its running maximum and of its running minimum
/// from the other end — both nondecreasing, and both `raw` itself when it already is.
pub fn nondecreasing(raw: &[f64]) -> [f64; OFFSETS] {
    let mut up = [0.0; OFFSETS];
    let mut down = [0.0; OFFSETS];
    for k in 0..OFFSETS {
        up[k] = if k == 0 {
            raw[0]
        } else {
            raw[k].max(up[k - 1])
        };
    }
    for k in (0..OFFSETS).rev() {
        down[k] = if k + 1 == OFFSETS {
            raw[k]
        } else {
            raw[k].min(down[k + 1])
        };
    }
    std::array::from_fn(|k| 0.5 * (up[k] + down[k]))
}

/// The premises on the input box `ranges` (`like`'s names): genfis1's gaussmf grid
/// (equal widths).
fn inputs(like: &Fis, ranges: [[f64; 2]; 2]) -> anfis::Result<Vec<Input>> {
    like.inputs
        .iter()
        .zip(ranges)
        .map(|(i, range)| {
            let mfs = initial_mfs(MfKind::Gauss, MFS, range[0], range[1])?;
            Ok(Input {
                name: i.name.clone(),
                range,
                mfs: mfs
                    .into_iter()
                    .enumerate()
                    .map(|(k, mf)| InputMf {
                        name: format!("{}mf{}", i.name, k + 1),
                        mf,
                    })
                    .collect(),
            })
        })
        .collect()
}

impl Monotone {
    /// The system of these parameters on the input box `ranges`, with `like`'s input
    /// names, output and name.
    pub fn fis(&self, like: &Fis, ranges: [[f64; 2]; 2]) -> anfis::Result<Fis> {
        if like.n_inputs() != 2 {
            return Err(anfis::Error::at(
                "inputs",
                "the monotone structure is a two-input (e, de) controller",
            ));
        }
        let out = like.output();
        let mfs = (0..MFS * MFS)
            .map(|k| OutputMf {
                name: format!("{}mf{}", out.name, k + 1),
                consequent: Consequent::Linear(vec![self.p, self.q, self.f[k / MFS + k % MFS]]),
            })
            .collect();
        let rules = (0..MFS * MFS)
            .map(|k| Rule {
                antecedent: vec![(k / MFS + 1) as i32, (k % MFS + 1) as i32],
                consequents: vec![k as i32 + 1],
                weight: 1.0,
                connective: anfis::fis::Connective::And,
            })
            .collect();
        Fis::new(
            like.name.clone(),
            inputs(like, ranges)?,
            Output {
                name: out.name.clone(),
                range: out.range,
                mfs,
            },
            rules,
            AndMethod::Prod,
            OrMethod::ProbOr,
            Defuzz::WtAver,
        )
    }

    /// Where tuning starts: the trained model's linearization at hover, p = ∂U/∂e and
    /// q = ∂U/∂ė at e = ė = 0 (central differences over 0.1 % of each range; a slope
    /// that is not positive becomes a millionth of the output span per input span) and
    /// every offset U(0, 0). The imitation models learnt PD flights, a linear law, inside
    /// their data; away from it their surfaces extrapolate wildly (±250 N·m on the
    /// attitude model's corners), so a least-squares fit over the whole box follows the
    /// extrapolation, not the law — it started every tuning flight lost.
    pub fn linearized(trained: &Fis) -> anfis::Result<Monotone> {
        if trained.n_inputs() != 2 {
            return Err(anfis::Error::at(
                "inputs",
                "the monotone structure is a two-input (e, de) controller",
            ));
        }
        let span = |k: usize| trained.inputs[k].range[1] - trained.inputs[k].range[0];
        let out = trained.output().range;
        let slope = |k: usize| {
            let h = 1e-3 * span(k);
            let mut x = [0.0; 2];
            x[k] = h;
            let up = trained.eval(&x);
            x[k] = -h;
            let s = (up - trained.eval(&x)) / (2.0 * h);
            let floor = 1e-6 * (out[1] - out[0]) / span(k);
            if s.is_finite() && s > floor {
                s
            } else {
                floor
            }
        };
        let level = trained.eval(&[0.0, 0.0]);
        if !level.is_finite() {
            return Err(anfis::Error::at(
                "output",
                "the model's U(0, 0) is not finite",
            ));
        }
        Ok(Monotone {
            p: slope(0),
            q: slope(1),
            f: [level; OFFSETS],
        })
    }

    /// The optimizer's coordinates: ln p, ln q, then the offsets divided by `scale`.
    pub fn coordinates(&self, scale: f64) -> [f64; COORDINATES] {
        let mut x = [0.0; COORDINATES];
        x[0] = self.p.ln();
        x[1] = self.q.ln();
        for (v, f) in x[2..].iter_mut().zip(self.f) {
            *v = f / scale;
        }
        x
    }

    /// This model with its offsets shifted together so that the middle one, f(MFS − 1) —
    /// the rule diagonal through e = ė = 0 — is `level`: moving the offsets changes the
    /// surface's shape, not its command at hover (monotonicity is kept: one shift for
    /// all).
    pub fn centred(mut self, level: f64) -> Monotone {
        let d = level - self.f[MFS - 1];
        for v in &mut self.f {
            *v += d;
        }
        self
    }

    /// The model of coordinates `x` (see [`Monotone::coordinates`]).
    pub fn from_coordinates(x: &[f64], scale: f64) -> Monotone {
        let raw: Vec<f64> = x[2..COORDINATES].iter().map(|v| v * scale).collect();
        Monotone {
            p: x[0].exp(),
            q: x[1].exp(),
            f: nondecreasing(&raw),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nondecreasing_orders_and_keeps_what_is_ordered() {
        let raw: Vec<f64> = (0..OFFSETS)
            .map(|k| ((k * 7919) % 13) as f64 - 6.0)
            .collect();
        let f = nondecreasing(&raw);
        assert!(f.windows(2).all(|w| w[1] >= w[0]), "{f:?}");
        let ordered: Vec<f64> = (0..OFFSETS).map(|k| (k * k) as f64).collect();
        assert_eq!(nondecreasing(&ordered).to_vec(), ordered);
    }

    #[test]
    fn every_structure_is_monotone_on_the_grid() {
        let data = anfis::train::Dataset {
            n_inputs: 2,
            names: vec!["e".into(), "de".into()],
            target: "u".into(),
            x: vec![-2.0, -3.0, 2.0, 3.0],
            y: vec![-500.0, 500.0],
        };
        let like = anfis::train::genfis::genfis1(
            &data,
            &[MFS, MFS],
            &[MfKind::Gauss, MfKind::Gauss],
            anfis::train::Order::First,
        )
        .unwrap();
        for seed in 0..20u64 {
            // Slopes near zero: the offsets alone must keep the signs.
            let mut x: Vec<f64> = vec![-20.0, -20.0];
            x.extend(
                (0..OFFSETS)
                    .map(|k| (((k as u64 + 3) * (seed + 11) * 2654435761) % 1000) as f64 - 500.0),
            );
            let m = Monotone::from_coordinates(&x, 0.1);
            let fis = m.fis(&like, [[-2.0, 2.0], [-3.0, 3.0]]).unwrap();
            let share = crate::surface::monotonicity(&fis).share;
            assert_eq!(share, 1.0, "seed {seed}: {:?}", m.f);
        }
    }
}
