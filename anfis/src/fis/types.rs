//! The parts of a fuzzy inference system — Sugeno or Mamdani, any number of outputs —
//! and [`Fis`], the checked whole ([`super::validate`] holds its invariants,
//! [`super::eval`] its MATLAB `evalfis` semantics, [`super::defuzz`] the
//! defuzzification methods).

use super::defuzz::Defuzz;
use super::limits::DEFAULT_SAMPLE_POINTS;
use super::mf::Mf;
use crate::error::Result;

/// Inference type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FisType {
    /// Takagi–Sugeno–Kang: consequents are functions of the inputs.
    Sugeno,
    /// Mamdani: consequents are fuzzy sets over the output range, defuzzified.
    Mamdani,
}

/// AND operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AndMethod {
    /// Product (MATLAB default for Sugeno).
    Prod,
    /// Minimum (MATLAB default for Mamdani).
    Min,
}

/// OR operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrMethod {
    /// Probabilistic OR, a + b − ab (MATLAB default for Sugeno).
    ProbOr,
    /// Maximum (MATLAB default for Mamdani).
    Max,
}

/// Implication of a Mamdani rule: how its firing strength w shapes its output set μ(y).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImpMethod {
    /// min(w, μ(y)) (MATLAB default): the set is clipped.
    Min,
    /// w·μ(y): the set is scaled.
    Prod,
}

/// Aggregation of the rules' implied sets of one Mamdani output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AggMethod {
    /// Maximum (MATLAB default).
    Max,
    /// Sum (may exceed 1).
    Sum,
    /// Probabilistic OR, a + b − ab.
    ProbOr,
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

/// An output membership function: a Sugeno consequent or a Mamdani fuzzy set.
#[derive(Debug, Clone, PartialEq)]
pub enum Consequent {
    /// Sugeno: z = p₁x₁ + … + pₙxₙ + r; params [p₁ … pₙ r].
    Linear(Vec<f64>),
    /// Sugeno: z = c.
    Constant(f64),
    /// Mamdani: a fuzzy set over the output range.
    Set(Mf),
}

impl Consequent {
    /// A Sugeno consequent's z at x (a Mamdani set has no value at x: NaN).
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
            Consequent::Set(_) => f64::NAN,
        }
    }

    /// MATLAB type name (`linear`, `constant`, or the set's family).
    pub fn type_name(&self) -> &'static str {
        match self {
            Consequent::Linear(_) => "linear",
            Consequent::Constant(_) => "constant",
            Consequent::Set(m) => m.kind.name(),
        }
    }

    /// Parameters as a list.
    pub fn params(&self) -> Vec<f64> {
        match self {
            Consequent::Linear(p) => p.clone(),
            Consequent::Constant(c) => vec![*c],
            Consequent::Set(m) => m.params().to_vec(),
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

/// An output variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Name.
    pub name: String,
    /// [lo, hi]; its midpoint is the output when no rule for it fires, and a Mamdani
    /// output is defuzzified over it.
    pub range: [f64; 2],
    /// Consequents.
    pub mfs: Vec<OutputMf>,
}

impl Output {
    /// The midpoint of the range.
    pub fn midpoint(&self) -> f64 {
        0.5 * (self.range[0] + self.range[1])
    }
}

/// A rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// Per input: MF index (1-based), 0 = don't care, negative = NOT.
    pub antecedent: Vec<i32>,
    /// Per output: MF index (1-based); 0 = none (the rule does not act on that output);
    /// negative = NOT (Mamdani only: the set 1 − μ).
    pub consequents: Vec<i32>,
    /// Weight in [0, 1].
    pub weight: f64,
    /// AND or OR.
    pub connective: Connective,
}

impl Rule {
    /// The 0-based output MF this rule names for output `j`, if any (the index of a NOT
    /// consequent is that of the MF it complements).
    pub fn consequent_mf(&self, j: usize) -> Option<usize> {
        match self.consequents[j] {
            0 => None,
            c => Some(c.unsigned_abs() as usize - 1),
        }
    }
}

/// A checked fuzzy inference system: every index in range, every parameter valid, the
/// consequents of the kind its type needs. Construct with [`Fis::new`] (single-output
/// Sugeno) or [`Fis::check`].
#[derive(Debug, Clone, PartialEq)]
pub struct Fis {
    /// System name.
    pub name: String,
    /// Sugeno or Mamdani.
    pub kind: FisType,
    /// Inputs.
    pub inputs: Vec<Input>,
    /// Outputs (at least one).
    pub outputs: Vec<Output>,
    /// Rules.
    pub rules: Vec<Rule>,
    /// AND operator.
    pub and_method: AndMethod,
    /// OR operator.
    pub or_method: OrMethod,
    /// Implication (Mamdani; a Sugeno system keeps what its file said, unapplied, as
    /// MATLAB does).
    pub imp_method: ImpMethod,
    /// Aggregation (Mamdani; as `imp_method` for Sugeno).
    pub agg_method: AggMethod,
    /// Defuzzification.
    pub defuzz: Defuzz,
    /// Points a Mamdani output range is sampled at for defuzzification: 101, MATLAB's
    /// `evalfisOptions` `NumSamplePoints` default, unless set.
    pub num_sample_points: usize,
}

impl Fis {
    /// Checks and builds a single-output Sugeno system (what MATLAB's `anfis` trains);
    /// errors name the offending part (`input 2 MF 3`, `rule 7`).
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
        Fis {
            name,
            kind: FisType::Sugeno,
            inputs,
            outputs: vec![output],
            rules,
            and_method,
            or_method,
            imp_method: ImpMethod::Prod,
            agg_method: AggMethod::Sum,
            defuzz,
            num_sample_points: DEFAULT_SAMPLE_POINTS,
        }
        .check()
    }

    /// Checks a system built field by field, returning it when valid.
    pub fn check(self) -> Result<Fis> {
        self.validate()?;
        Ok(self)
    }

    /// The first output — the only one of a single-output system.
    pub fn output(&self) -> &Output {
        &self.outputs[0]
    }

    /// The first output, mutably.
    pub fn output_mut(&mut self) -> &mut Output {
        &mut self.outputs[0]
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Whether this is a single-output Sugeno system, the kind MATLAB's `anfis` trains
    /// and the closed-loop controllers fly.
    pub fn is_single_sugeno(&self) -> bool {
        self.kind == FisType::Sugeno && self.outputs.len() == 1
    }

    /// Every name of the system with where it is (`input 2 MF 3 name`), for the checks a
    /// file format's syntax needs.
    pub fn labels(&self) -> Vec<(String, &str)> {
        let mut v = vec![("name".to_string(), self.name.as_str())];
        for (i, inp) in self.inputs.iter().enumerate() {
            v.push((format!("input {} name", i + 1), inp.name.as_str()));
            for (j, m) in inp.mfs.iter().enumerate() {
                v.push((
                    format!("input {} MF {} name", i + 1, j + 1),
                    m.name.as_str(),
                ));
            }
        }
        for (o, out) in self.outputs.iter().enumerate() {
            v.push((format!("output {} name", o + 1), out.name.as_str()));
            for (j, m) in out.mfs.iter().enumerate() {
                v.push((
                    format!("output {} MF {} name", o + 1, j + 1),
                    m.name.as_str(),
                ));
            }
        }
        v
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.inputs.len()
    }

    /// Total number of input MFs.
    pub fn n_input_mfs(&self) -> usize {
        self.inputs.iter().map(|i| i.mfs.len()).sum()
    }

    /// The first output's no-rule-fires value: the midpoint of its range.
    pub fn default_output(&self) -> f64 {
        self.output().midpoint()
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

    /// The points yₖ a Mamdani output is sampled at: MATLAB's
    /// `linspace(lo, hi, N)`, yₖ = lo + k·(hi − lo)/(N − 1), the last exactly hi.
    pub fn sample_points(&self, output: usize) -> Vec<f64> {
        let [lo, hi] = self.outputs[output].range;
        let n = self.num_sample_points;
        let d = (n - 1) as f64;
        (0..n)
            .map(|k| {
                if k + 1 == n {
                    hi
                } else {
                    lo + k as f64 * (hi - lo) / d
                }
            })
            .collect()
    }
}
