//! Fuzzy inference (Sugeno and Mamdani, any number of outputs): MATLAB's
//! membership-function families and `evalfis` semantics. The one evaluator that
//! training, code generation and closed-loop verification all go through.

pub mod mf;
mod scale;
pub mod system;

pub use mf::{Mf, MfKind};
pub use system::{
    check_label, defuzzify, DEFAULT_SAMPLE_POINTS, MAX_INPUTS, MAX_MFS, MAX_NAME_CHARS,
    MAX_OUTPUTS, MAX_RULES, MAX_SAMPLE_POINTS,
};
pub use system::{
    AggMethod, AndMethod, Connective, Consequent, Defuzz, Evaluator, Fis, FisType, ImpMethod,
    Input, InputMf, OrMethod, Output, OutputMf, Rule,
};
