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

/// A consequent: [p₁ … pₙ r] for linear, [c] for constant.
#[derive(Debug, Clone, PartialEq)]
pub enum ConsequentSpec {
    /// Linear.
    Linear(Vec<f64>),
    /// Constant.
    Constant(f64),
}

/// A rule in MATLAB's encoding.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleSpec {
    /// Per input: 1-based MF index, 0 don't care, negative NOT.
    pub antecedent: Vec<i32>,
    /// 1-based consequent, 0 none.
    pub consequent: usize,
    /// Weight.
    pub weight: f64,
    /// OR rule (else AND).
    pub or: bool,
}

/// A Sugeno system to generate code for.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemSpec {
    /// Model name (for the header).
    pub name: String,
    /// Inputs.
    pub inputs: Vec<InputSpec>,
    /// Output name.
    pub output_name: String,
    /// Output range; its midpoint is the no-rule-fires output.
    pub output_range: [f64; 2],
    /// Consequents.
    pub consequents: Vec<ConsequentSpec>,
    /// Rules.
    pub rules: Vec<RuleSpec>,
    /// AND is min (else prod).
    pub and_min: bool,
    /// OR is max (else probor).
    pub or_max: bool,
    /// Weighted sum (else weighted average).
    pub wtsum: bool,
}

impl SystemSpec {
    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.inputs.len()
    }

    /// Total input MFs.
    pub fn n_input_mfs(&self) -> usize {
        self.inputs.iter().map(|i| i.mfs.len()).sum()
    }

    /// Midpoint of the output range.
    pub fn default_output(&self) -> f64 {
        0.5 * (self.output_range[0] + self.output_range[1])
    }
}

/// The reference evaluation (the core's f64 evaluator): output at an input vector.
pub type Reference<'a> = &'a mut dyn FnMut(&[f64]) -> f64;
