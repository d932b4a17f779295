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
    /// Rule consequent (1-based, 0 none).
    pub rule_cons: Vec<u16>,
    /// Rule weights.
    pub rule_weight: Vec<f32>,
    /// 1 for OR rules.
    pub rule_or: Vec<u8>,
    /// Consequent coefficients, n + 1 per output MF.
    pub cons: Vec<f32>,
    /// AND is min (else prod).
    pub and_min: bool,
    /// OR is max (else probor).
    pub or_max: bool,
    /// Weighted sum (else weighted average).
    pub wtsum: bool,
    /// No-rule-fires output.
    pub default_output: f32,
}

/// A lookup table.
#[derive(Debug, Clone, PartialEq)]
pub struct LutTable {
    /// Points per input.
    pub size: Vec<u16>,
    /// Values, first input slowest.
    pub values: Vec<f32>,
}
