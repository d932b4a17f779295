//! MATLAB `evalfis` semantics, allocation-free per row: the one evaluator that training,
//! code generation and closed-loop verification all go through.

use super::defuzz::{defuzzify, Defuzz};
use super::types::{
    AggMethod, AndMethod, Connective, Consequent, Fis, FisType, ImpMethod, OrMethod, Rule,
};

impl Fis {
    /// Evaluates one input vector and returns the first output — the only one of a
    /// single-output system (allocates scratch; use [`Evaluator`] in loops, and
    /// [`Fis::eval_all`] for every output).
    pub fn eval(&self, x: &[f64]) -> f64 {
        Evaluator::new(self).eval(x)
    }

    /// Every output at x.
    pub fn eval_all(&self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.outputs.len()];
        Evaluator::new(self).eval_all(x, &mut out);
        out
    }
}

/// Reusable evaluation scratch for one system: no allocation per row.
///
/// For input x, rule r fires with strength
///   wᵣ = weightᵣ · AND/OR over its antecedents of μ (NOT: 1 − μ; don't-care: skipped),
/// with AND = prod or min and OR = probor (a + b − ab) or max. Output j then takes only
/// the rules whose consequent for j is not 0 (R2018b-and-later `evalfis`, which reports
/// "no rules fired for output j" per output): when their Σ wᵣ is 0 the output is the
/// midpoint of its range. Otherwise
/// - Sugeno: zᵣ = p·x + r or c; the output is Σ wᵣzᵣ / Σ wᵣ (wtaver) or Σ wᵣzᵣ (wtsum);
///   MATLAB does not apply ImpMethod/AggMethod to Sugeno systems, and neither does this.
/// - Mamdani: each rule's set μᵣ(y) (1 − μ for a NOT consequent) is implied by wᵣ
///   (min or prod), the sets aggregated (max, sum or probor) at the sample points, and
///   the aggregate defuzzified ([`Defuzz`]); an aggregate that is 0 everywhere gives the
///   midpoint too (MATLAB's "empty output fuzzy set").
///
/// Inputs are not clamped to their ranges, as in MATLAB.
pub struct Evaluator<'a> {
    fis: &'a Fis,
    offsets: Vec<usize>,
    mu: Vec<f64>,
    w: Vec<f64>,
    /// Mamdani: per output, the sample points.
    ys: Vec<Vec<f64>>,
    /// Mamdani: per output, per MF, μ at the sample points.
    sets: Vec<Vec<Vec<f64>>>,
    agg: Vec<f64>,
    /// Sugeno: per output, Σ wᵣzᵣ and Σ wᵣ; then the outputs.
    num: Vec<f64>,
    den: Vec<f64>,
    out: Vec<f64>,
    /// The plain single-output Sugeno system the controllers and training fly, laid out
    /// flat (`None` for any other): the same arithmetic in the same order, without the
    /// general path's per-antecedent dispatch.
    plain: Option<Plain>,
}

/// A single-output Sugeno system whose rules all AND (prod) every input with weight 1 and
/// no NOT, each naming an output MF: per rule its inputs' MF indices into `mu`, and its
/// consequent as coefficients.
struct Plain {
    /// rules × inputs indices into `mu`.
    ante: Vec<u32>,
    /// rules × (inputs + 1) coefficients [p₁ … pₙ r] of linear consequents.
    coef: Vec<f64>,
    /// Per rule: a constant consequent (then `coef`'s last entry is it).
    constant: Vec<bool>,
    wtsum: bool,
}

impl Plain {
    fn of(fis: &Fis, offsets: &[usize]) -> Option<Plain> {
        let plain = fis.is_single_sugeno()
            && fis.and_method == AndMethod::Prod
            && fis.rules.iter().all(|r| {
                r.connective == Connective::And
                    && r.weight == 1.0
                    && r.antecedent.iter().all(|&a| a > 0)
                    && r.consequents[0] > 0
            });
        if !plain {
            return None;
        }
        let n = fis.n_inputs();
        let (mut ante, mut coef, mut constant) = (Vec::new(), Vec::new(), Vec::new());
        for r in &fis.rules {
            for (i, &a) in r.antecedent.iter().enumerate() {
                ante.push((offsets[i] + a as usize - 1) as u32);
            }
            match &fis.output().mfs[r.consequents[0] as usize - 1].consequent {
                Consequent::Linear(p) => {
                    coef.extend_from_slice(p);
                    constant.push(false);
                }
                Consequent::Constant(c) => {
                    coef.extend(std::iter::repeat_n(0.0, n));
                    coef.push(*c);
                    constant.push(true);
                }
                Consequent::Set(_) => return None,
            }
        }
        Some(Plain {
            ante,
            coef,
            constant,
            wtsum: fis.defuzz == Defuzz::WtSum,
        })
    }

    /// Σ wᵣzᵣ / Σ wᵣ (or Σ wᵣzᵣ) with wᵣ the product of the rule's memberships in input
    /// order, as the general path computes it (1·w for the weight).
    fn eval(&self, mu: &[f64], x: &[f64], midpoint: f64) -> f64 {
        let n = x.len();
        let (mut num, mut den) = (0.0, 0.0);
        let rules = self
            .ante
            .chunks_exact(n)
            .zip(self.coef.chunks_exact(n + 1))
            .zip(&self.constant);
        for ((ante, p), &constant) in rules {
            let mut w = 1.0;
            for &k in ante {
                w *= mu[k as usize];
            }
            let (last, slopes) = (p[n], &p[..n]);
            let z = if constant {
                last
            } else {
                let mut z = last;
                for (c, v) in slopes.iter().zip(x) {
                    z += c * v;
                }
                z
            };
            num += w * z;
            den += w;
        }
        if den == 0.0 {
            midpoint
        } else if self.wtsum {
            num
        } else {
            num / den
        }
    }
}

impl<'a> Evaluator<'a> {
    /// Scratch sized for `fis`.
    pub fn new(fis: &'a Fis) -> Self {
        let mut offsets = Vec::with_capacity(fis.inputs.len());
        let mut total = 0;
        for i in &fis.inputs {
            offsets.push(total);
            total += i.mfs.len();
        }
        let (mut ys, mut sets) = (Vec::new(), Vec::new());
        if fis.kind == FisType::Mamdani {
            for (o, out) in fis.outputs.iter().enumerate() {
                let y = fis.sample_points(o);
                sets.push(
                    out.mfs
                        .iter()
                        .map(|m| match &m.consequent {
                            Consequent::Set(mf) => y.iter().map(|&v| mf.eval(v)).collect(),
                            _ => vec![0.0; y.len()],
                        })
                        .collect(),
                );
                ys.push(y);
            }
        }
        Evaluator {
            fis,
            mu: vec![0.0; total],
            w: vec![0.0; fis.rules.len()],
            agg: vec![
                0.0;
                if ys.is_empty() {
                    0
                } else {
                    fis.num_sample_points
                }
            ],
            ys,
            sets,
            num: vec![0.0; fis.outputs.len()],
            den: vec![0.0; fis.outputs.len()],
            out: vec![0.0; fis.outputs.len()],
            plain: Plain::of(fis, &offsets),
            offsets,
        }
    }

    /// The first output at x — the only one of a single-output system (`x.len()` must
    /// be the number of inputs).
    pub fn eval(&mut self, x: &[f64]) -> f64 {
        if let Some(p) = &self.plain {
            // (`fuzzify` borrows all of self; the plain path needs only `mu`.)
            let fis = self.fis;
            for (i, inp) in fis.inputs.iter().enumerate() {
                let o = self.offsets[i];
                for (j, m) in inp.mfs.iter().enumerate() {
                    self.mu[o + j] = m.mf.eval(x[i]);
                }
            }
            return p.eval(&self.mu, x, fis.output().midpoint());
        }
        let mut out = std::mem::take(&mut self.out);
        self.eval_all(x, &mut out);
        let y = out[0];
        self.out = out;
        y
    }

    /// Every output at x into `out` (one per output).
    pub fn eval_all(&mut self, x: &[f64], out: &mut [f64]) {
        if self.plain.is_some() {
            out[0] = self.eval(x);
            return;
        }
        if self.fis.kind == FisType::Sugeno {
            self.fuzzify(x);
            self.sugeno(x, out);
            return;
        }
        self.fire(x);
        for (j, y) in out.iter_mut().enumerate() {
            *y = self.mamdani(j);
        }
    }

    /// Sugeno in one pass over the rules: each strength is used as it is computed.
    fn sugeno(&mut self, x: &[f64], out: &mut [f64]) {
        let fis = self.fis;
        self.num.iter_mut().for_each(|v| *v = 0.0);
        self.den.iter_mut().for_each(|v| *v = 0.0);
        for rule in &fis.rules {
            let w = self.strength(rule);
            for (j, o) in fis.outputs.iter().enumerate() {
                if let Some(k) = rule.consequent_mf(j) {
                    self.num[j] += w * o.mfs[k].consequent.eval(x);
                    self.den[j] += w;
                }
            }
        }
        for (j, y) in out.iter_mut().enumerate() {
            let (num, den) = (self.num[j], self.den[j]);
            *y = if den == 0.0 {
                fis.outputs[j].midpoint()
            } else if fis.defuzz == Defuzz::WtSum {
                num
            } else {
                num / den
            };
        }
    }

    /// A Mamdani output's aggregated set at x, sampled at [`Fis::sample_points`] (what
    /// is defuzzified); `None` for a Sugeno system.
    pub fn aggregate(&mut self, x: &[f64], j: usize) -> Option<&[f64]> {
        if self.fis.kind != FisType::Mamdani {
            return None;
        }
        self.fire(x);
        self.aggregate_fired(j);
        Some(&self.agg)
    }

    fn fuzzify(&mut self, x: &[f64]) {
        let fis = self.fis;
        for (i, inp) in fis.inputs.iter().enumerate() {
            let o = self.offsets[i];
            for (j, m) in inp.mfs.iter().enumerate() {
                self.mu[o + j] = m.mf.eval(x[i]);
            }
        }
    }

    fn fire(&mut self, x: &[f64]) {
        self.fuzzify(x);
        let fis = self.fis;
        for r in 0..fis.rules.len() {
            self.w[r] = self.strength(&fis.rules[r]);
        }
    }

    /// A Mamdani output from the current strengths.
    fn mamdani(&mut self, j: usize) -> f64 {
        let fis = self.fis;
        let out = &fis.outputs[j];
        let fired: f64 = fis
            .rules
            .iter()
            .zip(&self.w)
            .filter(|(r, _)| r.consequents[j] != 0)
            .map(|(_, w)| w)
            .sum();
        if fired == 0.0 {
            return out.midpoint();
        }
        self.aggregate_fired(j);
        defuzzify(fis.defuzz, &self.ys[j], &self.agg).unwrap_or_else(|| out.midpoint())
    }

    /// Fills `agg` with output j's aggregate from the current strengths.
    fn aggregate_fired(&mut self, j: usize) {
        let fis = self.fis;
        self.agg.iter_mut().for_each(|a| *a = 0.0);
        for (r, &w) in fis.rules.iter().zip(&self.w) {
            let c = r.consequents[j];
            // A rule that does not fire implies the empty set, which changes no aggregate.
            if c == 0 || w <= 0.0 {
                continue;
            }
            let set = &self.sets[j][c.unsigned_abs() as usize - 1];
            for (a, &m) in self.agg.iter_mut().zip(set) {
                let m = if c < 0 { 1.0 - m } else { m };
                let v = match fis.imp_method {
                    ImpMethod::Min => w.min(m),
                    ImpMethod::Prod => w * m,
                };
                *a = match fis.agg_method {
                    AggMethod::Max => a.max(v),
                    AggMethod::Sum => *a + v,
                    AggMethod::ProbOr => *a + v - *a * v,
                };
            }
        }
    }

    #[inline]
    fn strength(&self, rule: &Rule) -> f64 {
        let fis = self.fis;
        let mut acc = match rule.connective {
            Connective::And => 1.0,
            Connective::Or => 0.0,
        };
        for (i, &a) in rule.antecedent.iter().enumerate() {
            if a == 0 {
                continue;
            }
            let m = self.mu[self.offsets[i] + a.unsigned_abs() as usize - 1];
            let m = if a < 0 { 1.0 - m } else { m };
            acc = match (rule.connective, fis.and_method, fis.or_method) {
                (Connective::And, AndMethod::Prod, _) => acc * m,
                (Connective::And, AndMethod::Min, _) => acc.min(m),
                (Connective::Or, _, OrMethod::ProbOr) => acc + m - acc * m,
                (Connective::Or, _, OrMethod::Max) => acc.max(m),
            };
        }
        rule.weight * acc
    }

    /// Evaluates `rows` (row-major, `n_inputs` columns) into `out`, the first output
    /// of each row.
    pub fn eval_batch(&mut self, rows: &[f64], out: &mut [f64]) {
        let n = self.fis.n_inputs();
        for (x, y) in rows.chunks_exact(n).zip(out.iter_mut()) {
            *y = self.eval(x);
        }
    }

    /// Evaluates `rows` into `out`, row-major with one column per output.
    pub fn eval_batch_all(&mut self, rows: &[f64], out: &mut [f64]) {
        let n = self.fis.n_inputs();
        let m = self.fis.n_outputs();
        for (x, y) in rows.chunks_exact(n).zip(out.chunks_exact_mut(m)) {
            self.eval_all(x, y);
        }
    }
}
