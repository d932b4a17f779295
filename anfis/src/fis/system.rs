//! A Sugeno fuzzy inference system and its evaluation with MATLAB `evalfis` semantics.
//!
//! For input x, rule r fires with strength
//!   wᵣ = weightᵣ · AND/OR over its antecedents of μ (NOT: 1 − μ; don't-care: skipped),
//! with AND = prod or min and OR = probor (a + b − ab) or max. Its output is
//! zᵣ = p·x + r (linear) or c (constant). The system's output is Σ wᵣzᵣ / Σ wᵣ (wtaver,
//! the default) or Σ wᵣzᵣ (wtsum). When Σ wᵣ = 0 — no rule fires — the output is the
//! midpoint of the output range, which is what MATLAB's `evalfis` returns (with a
//! warning). Inputs are not clamped to their ranges, as in MATLAB.

use super::mf::Mf;
use crate::error::{Error, Result};

/// AND operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AndMethod {
    /// Product (MATLAB default for Sugeno).
    Prod,
    /// Minimum.
    Min,
}

/// OR operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrMethod {
    /// Probabilistic OR, a + b − ab (MATLAB default).
    ProbOr,
    /// Maximum.
    Max,
}

/// Defuzzification of a Sugeno system.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Defuzz {
    /// Weighted average (MATLAB default).
    WtAver,
    /// Weighted sum.
    WtSum,
}

/// A rule's connective.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Connective {
    /// All antecedents (MATLAB code 1).
    And,
    /// Any antecedent (MATLAB code 2).
    Or,
}

/// A named input membership function.
#[derive(Debug, Clone, PartialEq)]
pub struct InputMf {
    /// Name (e.g. `in1mf1`).
    pub name: String,
    /// The function.
    pub mf: Mf,
}

/// An input variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    /// Name.
    pub name: String,
    /// [lo, hi].
    pub range: [f64; 2],
    /// Membership functions.
    pub mfs: Vec<InputMf>,
}

/// A Sugeno consequent.
#[derive(Debug, Clone, PartialEq)]
pub enum Consequent {
    /// z = p₁x₁ + … + pₙxₙ + r; params [p₁ … pₙ r].
    Linear(Vec<f64>),
    /// z = c.
    Constant(f64),
}

impl Consequent {
    /// z at x.
    #[inline]
    pub fn eval(&self, x: &[f64]) -> f64 {
        match self {
            Consequent::Constant(c) => *c,
            Consequent::Linear(p) => {
                let n = x.len();
                let mut z = p[n];
                for i in 0..n {
                    z += p[i] * x[i];
                }
                z
            }
        }
    }

    /// MATLAB type name.
    pub fn type_name(&self) -> &'static str {
        match self {
            Consequent::Linear(_) => "linear",
            Consequent::Constant(_) => "constant",
        }
    }

    /// Parameters as a list.
    pub fn params(&self) -> Vec<f64> {
        match self {
            Consequent::Linear(p) => p.clone(),
            Consequent::Constant(c) => vec![*c],
        }
    }
}

/// A named output membership function (a consequent).
#[derive(Debug, Clone, PartialEq)]
pub struct OutputMf {
    /// Name (e.g. `out1mf1`).
    pub name: String,
    /// The consequent.
    pub consequent: Consequent,
}

/// The output variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Name.
    pub name: String,
    /// [lo, hi]; its midpoint is the no-rule-fires output.
    pub range: [f64; 2],
    /// Consequents.
    pub mfs: Vec<OutputMf>,
}

/// A rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// Per input: MF index (1-based), 0 = don't care, negative = NOT.
    pub antecedent: Vec<i32>,
    /// Output MF index (1-based); 0 = no consequent (the rule contributes nothing).
    pub consequent: usize,
    /// Weight in [0, 1].
    pub weight: f64,
    /// AND or OR.
    pub connective: Connective,
}

/// A checked Sugeno system: every index in range, every parameter valid. Construct with
/// [`Fis::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct Fis {
    /// System name.
    pub name: String,
    /// Inputs.
    pub inputs: Vec<Input>,
    /// Output.
    pub output: Output,
    /// Rules.
    pub rules: Vec<Rule>,
    /// AND operator.
    pub and_method: AndMethod,
    /// OR operator.
    pub or_method: OrMethod,
    /// Defuzzification.
    pub defuzz: Defuzz,
}

/// Most inputs a system may have (a grid partition of 32 inputs already has 2³² rules).
pub const MAX_INPUTS: usize = 32;
/// Most MFs of one input or of the output.
pub const MAX_MFS: usize = 1024;
/// Most rules of a system.
pub const MAX_RULES: usize = 1 << 20;
/// Longest name, in characters.
pub const MAX_NAME_CHARS: usize = 256;

/// Checks that a name is one line of printable text: names reach generated sources,
/// `.fis` files and messages, and a newline, a control character or a bidirectional
/// override there could end a comment or make text display as something it is not.
pub fn check_label(at: &str, name: &str) -> Result<()> {
    if name.chars().count() > MAX_NAME_CHARS {
        return Err(Error::at(
            at,
            format!("is longer than {MAX_NAME_CHARS} characters"),
        ));
    }
    let bad = name.chars().find(|&c| !crate::error::is_shown(c));
    if let Some(c) = bad {
        return Err(Error::at(
            at,
            format!(
                "`{}` contains U+{:04X}, which is not printable text: names must be one line of printable characters",
                crate::error::clip(name),
                c as u32
            ),
        ));
    }
    Ok(())
}

impl Fis {
    /// Checks and builds a system; errors name the offending part (`input 2 MF 3`, `rule 7`).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: String,
        inputs: Vec<Input>,
        output: Output,
        rules: Vec<Rule>,
        and_method: AndMethod,
        or_method: OrMethod,
        defuzz: Defuzz,
    ) -> Result<Fis> {
        let fis = Fis {
            name,
            inputs,
            output,
            rules,
            and_method,
            or_method,
            defuzz,
        };
        fis.validate()?;
        Ok(fis)
    }

    /// Re-checks every invariant (used after training steps and by [`Fis::new`]).
    pub fn validate(&self) -> Result<()> {
        let n = self.inputs.len();
        if n == 0 {
            return Err(Error::at("inputs", "a system needs at least one input"));
        }
        if n > MAX_INPUTS {
            return Err(Error::at(
                "inputs",
                format!("{n} inputs: at most {MAX_INPUTS} are supported"),
            ));
        }
        if self.rules.is_empty() {
            return Err(Error::at(
                "rules",
                "a system needs at least one rule (with none it outputs a constant)",
            ));
        }
        if self.rules.len() > MAX_RULES {
            return Err(Error::at(
                "rules",
                format!(
                    "{} rules: at most {MAX_RULES} are supported",
                    self.rules.len()
                ),
            ));
        }
        check_label("name", &self.name)?;
        check_label("output name", &self.output.name)?;
        for (i, inp) in self.inputs.iter().enumerate() {
            check_label(&format!("input {} name", i + 1), &inp.name)?;
            if inp.mfs.len() > MAX_MFS {
                return Err(Error::at(
                    format!("input {}", i + 1),
                    format!(
                        "{} MFs: at most {MAX_MFS} per input are supported",
                        inp.mfs.len()
                    ),
                ));
            }
            for (j, m) in inp.mfs.iter().enumerate() {
                check_label(&format!("input {} MF {} name", i + 1, j + 1), &m.name)?;
            }
        }
        if self.output.mfs.len() > MAX_MFS {
            return Err(Error::at(
                "output",
                format!(
                    "{} MFs: at most {MAX_MFS} are supported",
                    self.output.mfs.len()
                ),
            ));
        }
        for (j, m) in self.output.mfs.iter().enumerate() {
            check_label(&format!("output MF {} name", j + 1), &m.name)?;
        }
        for (i, inp) in self.inputs.iter().enumerate() {
            let at = format!("input {} (`{}`)", i + 1, crate::error::clip(&inp.name));
            if !(inp.range[0].is_finite()
                && inp.range[1].is_finite()
                && inp.range[0] <= inp.range[1])
            {
                return Err(Error::at(at, "range must be finite with lo <= hi"));
            }
            for (j, m) in inp.mfs.iter().enumerate() {
                if let Some(why) = m.mf.invalid() {
                    return Err(Error::at(
                        format!("{at} MF {} (`{}`)", j + 1, crate::error::clip(&m.name)),
                        why,
                    ));
                }
            }
        }
        let o = &self.output;
        if !(o.range[0].is_finite() && o.range[1].is_finite() && o.range[0] <= o.range[1]) {
            return Err(Error::at("output", "range must be finite with lo <= hi"));
        }
        for (j, m) in o.mfs.iter().enumerate() {
            let at = format!("output MF {} (`{}`)", j + 1, crate::error::clip(&m.name));
            match &m.consequent {
                Consequent::Linear(p) if p.len() != n + 1 => {
                    return Err(Error::at(at, format!("linear consequent needs {} parameters (one per input and a constant), got {}", n + 1, p.len())))
                }
                Consequent::Linear(p) if p.iter().any(|v| !v.is_finite()) => {
                    return Err(Error::at(at, "parameters must be finite"))
                }
                Consequent::Constant(c) if !c.is_finite() => return Err(Error::at(at, "parameter must be finite")),
                _ => {}
            }
        }
        for (r, rule) in self.rules.iter().enumerate() {
            let at = format!("rule {}", r + 1);
            if rule.antecedent.len() != n {
                return Err(Error::at(
                    at,
                    format!(
                        "needs {n} antecedent indices, got {}",
                        rule.antecedent.len()
                    ),
                ));
            }
            for (i, &a) in rule.antecedent.iter().enumerate() {
                if a.unsigned_abs() as usize > self.inputs[i].mfs.len() {
                    return Err(Error::at(
                        at,
                        format!(
                            "input {} MF index {a} out of range 0..={}",
                            i + 1,
                            self.inputs[i].mfs.len()
                        ),
                    ));
                }
            }
            if rule.consequent > o.mfs.len() {
                return Err(Error::at(
                    at,
                    format!(
                        "output MF index {} out of range 0..={}",
                        rule.consequent,
                        o.mfs.len()
                    ),
                ));
            }
            if !(0.0..=1.0).contains(&rule.weight) {
                return Err(Error::at(
                    at,
                    format!("weight {} must be in [0, 1]", rule.weight),
                ));
            }
        }
        Ok(())
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.inputs.len()
    }

    /// Total number of input MFs.
    pub fn n_input_mfs(&self) -> usize {
        self.inputs.iter().map(|i| i.mfs.len()).sum()
    }

    /// The no-rule-fires output: the midpoint of the output range.
    pub fn default_output(&self) -> f64 {
        0.5 * (self.output.range[0] + self.output.range[1])
    }

    /// Evaluates one input vector (allocates scratch; use [`Evaluator`] in loops).
    pub fn eval(&self, x: &[f64]) -> f64 {
        Evaluator::new(self).eval(x)
    }

    /// The firmware's input rule, applied in place: each input clamped to its range, a
    /// NaN input replaced by its range's midpoint. The generated code applies exactly this
    /// (in single precision) before evaluating, and every controller that stands for the
    /// firmware in the loop applies it too; plain [`Fis::eval`] does not, as in MATLAB.
    pub fn firmware_inputs(&self, x: &mut [f64]) {
        for (v, i) in x.iter_mut().zip(&self.inputs) {
            let [lo, hi] = i.range;
            *v = if v.is_nan() {
                0.5 * (lo + hi)
            } else {
                v.clamp(lo, hi)
            };
        }
    }
}

/// Reusable evaluation scratch for one system: no allocation per row.
pub struct Evaluator<'a> {
    fis: &'a Fis,
    offsets: Vec<usize>,
    mu: Vec<f64>,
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
        Evaluator {
            fis,
            offsets,
            mu: vec![0.0; total],
        }
    }

    /// The system's output at x (`x.len()` must be the number of inputs).
    pub fn eval(&mut self, x: &[f64]) -> f64 {
        let fis = self.fis;
        for (i, inp) in fis.inputs.iter().enumerate() {
            let o = self.offsets[i];
            for (j, m) in inp.mfs.iter().enumerate() {
                self.mu[o + j] = m.mf.eval(x[i]);
            }
        }
        let (mut num, mut den) = (0.0, 0.0);
        for rule in &fis.rules {
            let w = self.strength(rule);
            if rule.consequent == 0 {
                continue;
            }
            let z = fis.output.mfs[rule.consequent - 1].consequent.eval(x);
            num += w * z;
            den += w;
        }
        if den == 0.0 {
            return fis.default_output();
        }
        match fis.defuzz {
            Defuzz::WtAver => num / den,
            Defuzz::WtSum => num,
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

    /// Evaluates `rows` (row-major, `n_inputs` columns) into `out`.
    pub fn eval_batch(&mut self, rows: &[f64], out: &mut [f64]) {
        let n = self.fis.n_inputs();
        for (x, y) in rows.chunks_exact(n).zip(out.iter_mut()) {
            *y = self.eval(x);
        }
    }
}
