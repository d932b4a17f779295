//! The tables a generated file holds, in single precision: the leaf every other module
//! (the runtimes, the measurements, the emit model) builds on.

/// Tables for direct evaluation (see the runtime in `runtime/fis.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct EvalTables {
    /// MF family codes.
    pub mf_kind: Vec<u8>,
    /// Input index of each MF.
    pub mf_input: Vec<u8>,
    /// MF parameters.
    pub mf_params: Vec<[f32; 4]>,
    /// Rules × inputs: signed 1-based flat MF index.
    pub rule_ante: Vec<i16>,
    /// Rules × outputs: signed 1-based index into the output terms flattened over the
    /// outputs (0 none, negative NOT).
    pub rule_cons: Vec<i16>,
    /// Rule weights.
    pub rule_weight: Vec<f32>,
    /// 1 for OR rules.
    pub rule_or: Vec<u8>,
    /// Number of outputs.
    pub n_outputs: usize,
    /// Sugeno: consequent coefficients, n + 1 per output term (constants: zeros, then
    /// the constant). Empty for Mamdani.
    pub cons: Vec<f32>,
    /// Mamdani: the output sets sampled, `points` values per output term. Empty for
    /// Sugeno.
    pub samples: Vec<f32>,
    /// Mamdani methods (`None` for Sugeno).
    pub mamdani: Option<MamdaniTables>,
    /// AND is min (else prod).
    pub and_min: bool,
    /// OR is max (else probor).
    pub or_max: bool,
    /// Weighted sum (else weighted average); Sugeno only.
    pub wtsum: bool,
    /// Per output: the no-rule-fires output (the range midpoint).
    pub default_output: Vec<f32>,
    /// Per output: range lower bound.
    pub out_lo: Vec<f32>,
    /// Per output: range upper bound.
    pub out_hi: Vec<f32>,
}

impl EvalTables {
    /// Number of rules.
    pub fn n_rules(&self) -> usize {
        self.rule_weight.len()
    }
}

/// A Mamdani system's methods, as the runtime's codes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MamdaniTables {
    /// Implication is prod (else min).
    pub imp_prod: bool,
    /// [`crate::spec::Aggregation`] code.
    pub agg: u8,
    /// [`crate::spec::Defuzzification`] code.
    pub defuzz: u8,
    /// Sample points per output range.
    pub points: usize,
}

/// A lookup table: one per output over the same grid.
#[derive(Debug, Clone, PartialEq)]
pub struct LutTable {
    /// Points per input.
    pub size: Vec<u16>,
    /// Number of outputs.
    pub n_outputs: usize,
    /// Values, output by output, each the first input slowest.
    pub values: Vec<f32>,
}

impl LutTable {
    /// Entries per output.
    pub fn entries(&self) -> usize {
        self.values.len() / self.n_outputs.max(1)
    }

    /// The table of output `j`.
    pub fn output(&self, j: usize) -> &[f32] {
        let e = self.entries();
        &self.values[j * e..(j + 1) * e]
    }
}

/// Grid coordinate k of input i (exact at both ends).
pub fn grid_point(lo: f64, hi: f64, size: usize, k: usize) -> f64 {
    if k + 1 == size {
        hi
    } else {
        lo + (hi - lo) * k as f64 / (size - 1) as f64
    }
}
