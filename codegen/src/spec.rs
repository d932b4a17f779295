//! What the generator is given: a plain description of a Sugeno system (MATLAB's
//! families, parameter order and rule encoding) and, separately, a reference evaluator.
//! The generator depends on no other crate of the workspace.

/// Membership-function family, with MATLAB's parameter order. The discriminant is the
/// family code the generated tables hold; the C runtime names them `<NAME>_MF_<FAMILY>`
/// and the Rust runtime `MF_<FAMILY>` (a test holds both to these values).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Family {
    /// gbellmf [a b c].
    GBell = 0,
    /// gaussmf [σ c].
    Gauss = 1,
    /// gauss2mf [σ₁ c₁ σ₂ c₂].
    Gauss2 = 2,
    /// trimf [a b c].
    Tri = 3,
    /// trapmf [a b c d].
    Trap = 4,
    /// sigmf [a c].
    Sig = 5,
    /// dsigmf [a₁ c₁ a₂ c₂].
    DSig = 6,
    /// psigmf [a₁ c₁ a₂ c₂].
    PSig = 7,
    /// pimf [a b c d].
    Pi = 8,
    /// smf [a b].
    S = 9,
    /// zmf [a b].
    Z = 10,
}

impl Family {
    /// Every family, in code order.
    pub const ALL: [Family; 11] = [
        Family::GBell,
        Family::Gauss,
        Family::Gauss2,
        Family::Tri,
        Family::Trap,
        Family::Sig,
        Family::DSig,
        Family::PSig,
        Family::Pi,
        Family::S,
        Family::Z,
    ];

    /// The runtime's family code.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// The family with this code.
    pub fn from_code(code: u8) -> Option<Family> {
        Family::ALL.get(code as usize).copied()
    }

    /// The constant's name in the runtimes (`GBELL`, …).
    pub fn constant(self) -> &'static str {
        match self {
            Family::GBell => "GBELL",
            Family::Gauss => "GAUSS",
            Family::Gauss2 => "GAUSS2",
            Family::Tri => "TRI",
            Family::Trap => "TRAP",
            Family::Sig => "SIG",
            Family::DSig => "DSIG",
            Family::PSig => "PSIG",
            Family::Pi => "PI",
            Family::S => "S",
            Family::Z => "Z",
        }
    }
}

/// An input membership function.
#[derive(Debug, Clone, PartialEq)]
pub struct MfSpec {
    /// Family.
    pub family: Family,
    /// Parameters (MATLAB order).
    pub params: Vec<f64>,
}

/// An input variable.
#[derive(Debug, Clone, PartialEq)]
pub struct InputSpec {
    /// Name.
    pub name: String,
    /// [lo, hi].
    pub range: [f64; 2],
    /// Membership functions.
    pub mfs: Vec<MfSpec>,
}

/// An output MF: a Sugeno consequent ([p₁ … pₙ r] for linear, [c] for constant) or a
/// Mamdani fuzzy set.
#[derive(Debug, Clone, PartialEq)]
pub enum ConsequentSpec {
    /// Linear.
    Linear(Vec<f64>),
    /// Constant.
    Constant(f64),
    /// A Mamdani output set, with its membership at the output's sample points as the
    /// reference evaluates it (what the generated tables hold, rounded to f32; the
    /// generator has no f64 membership functions of its own).
    Set {
        /// The set.
        mf: MfSpec,
        /// μ at the `points` sample points of the output range.
        samples: Vec<f64>,
    },
}

/// An output variable.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSpec {
    /// Name.
    pub name: String,
    /// [lo, hi]; its midpoint is the output when no rule for it fires, and a Mamdani
    /// output is defuzzified over it.
    pub range: [f64; 2],
    /// Output MFs.
    pub terms: Vec<ConsequentSpec>,
}

impl OutputSpec {
    /// Midpoint of the range.
    pub fn midpoint(&self) -> f64 {
        0.5 * (self.range[0] + self.range[1])
    }
}

/// A rule in MATLAB's encoding.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleSpec {
    /// Per input: 1-based MF index, 0 don't care, negative NOT.
    pub antecedent: Vec<i32>,
    /// Per output: 1-based MF index of that output, 0 none, negative NOT (Mamdani).
    pub consequents: Vec<i32>,
    /// Weight.
    pub weight: f64,
    /// OR rule (else AND).
    pub or: bool,
}

/// Aggregation of a Mamdani output's implied sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Aggregation {
    /// Maximum.
    Max = 0,
    /// Sum.
    Sum = 1,
    /// Probabilistic OR.
    ProbOr = 2,
}

/// Defuzzification of a Mamdani output over its sampled range (MATLAB's `defuzz`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Defuzzification {
    /// Σ μₖyₖ / Σ μₖ.
    Centroid = 0,
    /// The first yₖ where the running sum reaches half of Σ μₖ.
    Bisector = 1,
    /// Mean of the maximizing yₖ.
    Mom = 2,
    /// The maximizing yₖ smallest in magnitude.
    Som = 3,
    /// The maximizing yₖ largest in magnitude.
    Lom = 4,
}

impl Defuzzification {
    /// MATLAB's name.
    pub fn name(self) -> &'static str {
        match self {
            Defuzzification::Centroid => "centroid",
            Defuzzification::Bisector => "bisector",
            Defuzzification::Mom => "mom",
            Defuzzification::Som => "som",
            Defuzzification::Lom => "lom",
        }
    }
}

/// How the rules' strengths become outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inference {
    /// Sugeno: weighted average (or sum) of the consequents' values.
    Sugeno {
        /// Weighted sum (else weighted average).
        wtsum: bool,
    },
    /// Mamdani: implied sets aggregated over `points` samples of each output range, then
    /// defuzzified.
    Mamdani {
        /// Implication is prod (else min).
        imp_prod: bool,
        /// Aggregation.
        agg: Aggregation,
        /// Defuzzification.
        defuzz: Defuzzification,
        /// Sample points per output range (MATLAB's default is 101).
        points: usize,
    },
}

/// A fuzzy system to generate code for.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemSpec {
    /// Model name (for the header).
    pub name: String,
    /// Inputs.
    pub inputs: Vec<InputSpec>,
    /// Outputs.
    pub outputs: Vec<OutputSpec>,
    /// Rules.
    pub rules: Vec<RuleSpec>,
    /// AND is min (else prod).
    pub and_min: bool,
    /// OR is max (else probor).
    pub or_max: bool,
    /// Sugeno or Mamdani, with its methods.
    pub inference: Inference,
}

impl SystemSpec {
    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.inputs.len()
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Total input MFs.
    pub fn n_input_mfs(&self) -> usize {
        self.inputs.iter().map(|i| i.mfs.len()).sum()
    }

    /// Whether this is a Mamdani system.
    pub fn is_mamdani(&self) -> bool {
        matches!(self.inference, Inference::Mamdani { .. })
    }
}

/// The reference evaluation (the core's f64 evaluator): every output at an input vector,
/// written into the slice (one per output).
pub type Reference<'a> = &'a mut dyn FnMut(&[f64], &mut [f64]);
