//! A fuzzy inference system — Sugeno or Mamdani, any number of outputs — and its
//! evaluation with MATLAB `evalfis` semantics (stated on [`Evaluator`]).

use super::mf::Mf;
use crate::error::{Error, Result};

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

/// Defuzzification. Sugeno systems use [`Defuzz::WtAver`] or [`Defuzz::WtSum`]; Mamdani
/// systems one of the others, over the output range sampled at
/// [`Fis::num_sample_points`] points yₖ (MATLAB's `defuzz`):
///
/// | method | output |
/// |---|---|
/// | centroid | Σ μₖyₖ / Σ μₖ |
/// | bisector | the first yₖ where the running sum of μ reaches half of Σ μ |
/// | mom | mean of the yₖ where μ is largest |
/// | som | of the yₖ where μ is largest, the one smallest in magnitude |
/// | lom | of the yₖ where μ is largest, the one largest in magnitude |
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Defuzz {
    /// Weighted average (MATLAB's Sugeno default).
    WtAver,
    /// Weighted sum.
    WtSum,
    /// Centre of area (MATLAB's Mamdani default).
    Centroid,
    /// Bisector of area.
    Bisector,
    /// Mean of maximum.
    Mom,
    /// Smallest (in magnitude) of maximum.
    Som,
    /// Largest (in magnitude) of maximum.
    Lom,
}

impl Defuzz {
    /// Whether this is a Sugeno method (wtaver, wtsum).
    pub fn is_sugeno(self) -> bool {
        matches!(self, Defuzz::WtAver | Defuzz::WtSum)
    }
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

/// MATLAB's default number of sample points of a Mamdani output (`evalfisOptions`).
pub const DEFAULT_SAMPLE_POINTS: usize = 101;
/// Most sample points of a Mamdani output.
pub const MAX_SAMPLE_POINTS: usize = 100_000;
/// Most inputs a system may have (a grid partition of 32 inputs already has 2³² rules).
pub const MAX_INPUTS: usize = 32;
/// Most outputs a system may have.
pub const MAX_OUTPUTS: usize = 32;
/// Most MFs of one input or of one output.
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

    /// Re-checks every invariant (used after training steps and by [`Fis::check`]).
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
        let m = self.outputs.len();
        if m == 0 {
            return Err(Error::at("outputs", "a system needs at least one output"));
        }
        if m > MAX_OUTPUTS {
            return Err(Error::at(
                "outputs",
                format!("{m} outputs: at most {MAX_OUTPUTS} are supported"),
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
        let sugeno = self.kind == FisType::Sugeno;
        if sugeno != self.defuzz.is_sugeno() {
            return Err(Error::at(
                "defuzz_method",
                if sugeno {
                    "a Sugeno system is defuzzified by wtaver or wtsum"
                } else {
                    "a Mamdani system is defuzzified by centroid, bisector, mom, som or lom"
                },
            ));
        }
        if !(2..=MAX_SAMPLE_POINTS).contains(&self.num_sample_points) {
            return Err(Error::at(
                "num_sample_points",
                format!(
                    "{} must be between 2 and {MAX_SAMPLE_POINTS}",
                    self.num_sample_points
                ),
            ));
        }
        for (i, inp) in self.inputs.iter().enumerate() {
            if inp.mfs.len() > MAX_MFS {
                return Err(Error::at(
                    format!("input {}", i + 1),
                    format!(
                        "{} MFs: at most {MAX_MFS} per input are supported",
                        inp.mfs.len()
                    ),
                ));
            }
        }
        for (o, out) in self.outputs.iter().enumerate() {
            if out.mfs.len() > MAX_MFS {
                return Err(Error::at(
                    format!("output {}", o + 1),
                    format!("{} MFs: at most {MAX_MFS} are supported", out.mfs.len()),
                ));
            }
        }
        for (at, name) in self.labels() {
            check_label(&at, name)?;
        }
        // Data columns are matched to inputs, and eval's columns named after outputs, by
        // name (MATLAB's fis objects refuse duplicate variable names too).
        for (what, names) in [
            (
                "input",
                self.inputs.iter().map(|i| &i.name).collect::<Vec<_>>(),
            ),
            ("output", self.outputs.iter().map(|o| &o.name).collect()),
        ] {
            for (j, n) in names.iter().enumerate() {
                if let Some(k) = names[..j].iter().position(|m| m == n) {
                    return Err(Error::at(
                        format!("{what} {} name", j + 1),
                        format!(
                            "`{}` is also the name of {what} {}: names must be unique",
                            crate::error::clip(n),
                            k + 1
                        ),
                    ));
                }
            }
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
        for (o, out) in self.outputs.iter().enumerate() {
            let oat = format!("output {} (`{}`)", o + 1, crate::error::clip(&out.name));
            if !(out.range[0].is_finite()
                && out.range[1].is_finite()
                && out.range[0] <= out.range[1])
            {
                return Err(Error::at(oat, "range must be finite with lo <= hi"));
            }
            for (j, mf) in out.mfs.iter().enumerate() {
                let at = format!("{oat} MF {} (`{}`)", j + 1, crate::error::clip(&mf.name));
                match (&mf.consequent, sugeno) {
                    (Consequent::Linear(p), true) if p.len() != n + 1 => {
                        return Err(Error::at(at, format!("linear consequent needs {} parameters (one per input and a constant), got {}", n + 1, p.len())))
                    }
                    (Consequent::Linear(p), true) if p.iter().any(|v| !v.is_finite()) => {
                        return Err(Error::at(at, "parameters must be finite"))
                    }
                    (Consequent::Constant(c), true) if !c.is_finite() => {
                        return Err(Error::at(at, "parameter must be finite"))
                    }
                    (Consequent::Linear(_) | Consequent::Constant(_), true) => {}
                    (Consequent::Set(m), false) => {
                        if let Some(why) = m.invalid() {
                            return Err(Error::at(at, why));
                        }
                    }
                    (Consequent::Set(m), true) => {
                        return Err(Error::at(at, format!("a Sugeno output MF is linear or constant, not {}", m.kind.name())))
                    }
                    (c, false) => {
                        return Err(Error::at(at, format!("a Mamdani output MF is a membership function (trimf, gaussmf, …), not {}", c.type_name())))
                    }
                }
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
            if rule.consequents.len() != m {
                return Err(Error::at(
                    at,
                    format!(
                        "needs {m} consequent indices (one per output), got {}",
                        rule.consequents.len()
                    ),
                ));
            }
            for (o, &c) in rule.consequents.iter().enumerate() {
                let k = self.outputs[o].mfs.len();
                if c.unsigned_abs() as usize > k {
                    return Err(Error::at(
                        at,
                        format!("output {} MF index {c} out of range 0..={k}", o + 1),
                    ));
                }
                if c < 0 && sugeno {
                    return Err(Error::at(
                        at,
                        format!("output {} MF index {c}: a Sugeno consequent cannot be negated (NOT applies to Mamdani sets)", o + 1),
                    ));
                }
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
            offsets,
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
        }
    }

    /// The first output at x — the only one of a single-output system (`x.len()` must
    /// be the number of inputs).
    pub fn eval(&mut self, x: &[f64]) -> f64 {
        let mut out = std::mem::take(&mut self.out);
        self.eval_all(x, &mut out);
        let y = out[0];
        self.out = out;
        y
    }

    /// Every output at x into `out` (one per output).
    pub fn eval_all(&mut self, x: &[f64], out: &mut [f64]) {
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

/// Defuzzifies an aggregated set μ sampled at points y (MATLAB's `defuzz`, the table on
/// [`Defuzz`]); `None` when μ is 0 everywhere (the caller uses the range's midpoint) or
/// the method is a Sugeno one.
pub fn defuzzify(method: Defuzz, y: &[f64], mu: &[f64]) -> Option<f64> {
    let peak = mu.iter().copied().fold(0.0f64, f64::max);
    if peak <= 0.0 {
        return None;
    }
    let at_peak = || {
        y.iter()
            .zip(mu)
            .filter(|(_, &m)| m == peak)
            .map(|(&v, _)| v)
    };
    match method {
        Defuzz::WtAver | Defuzz::WtSum => None,
        Defuzz::Centroid => {
            let (mut num, mut den) = (0.0, 0.0);
            for (&v, &m) in y.iter().zip(mu) {
                num += m * v;
                den += m;
            }
            Some(num / den)
        }
        Defuzz::Bisector => {
            let half = mu.iter().sum::<f64>() / 2.0;
            let mut acc = 0.0;
            for (&v, &m) in y.iter().zip(mu) {
                acc += m;
                if acc >= half {
                    return Some(v);
                }
            }
            y.last().copied()
        }
        Defuzz::Mom => {
            let (sum, count) = at_peak().fold((0.0, 0usize), |(s, c), v| (s + v, c + 1));
            Some(sum / count as f64)
        }
        // The first in sampling order wins a tie in magnitude, as MATLAB's min/max do.
        Defuzz::Som => at_peak().fold(None, |best: Option<f64>, v| match best {
            Some(b) if b.abs() <= v.abs() => Some(b),
            _ => Some(v),
        }),
        Defuzz::Lom => at_peak().fold(None, |best: Option<f64>, v| match best {
            Some(b) if b.abs() >= v.abs() => Some(b),
            _ => Some(v),
        }),
    }
}
