//! Fuzzy inference (Sugeno and Mamdani, any number of outputs): MATLAB's
//! membership-function families ([`mf`]), the system and its parts ([`types`]), its
//! invariants ([`validate`]), what it may hold ([`limits`]) and `evalfis` semantics
//! ([`eval`], [`defuzz`]), and `gensurf`'s grid ([`gensurf`]). The one evaluator that training, code generation and
//! closed-loop verification all go through.

pub mod defuzz;
pub mod eval;
pub mod gensurf;
pub mod limits;
pub mod mf;
mod scale;
pub mod types;
mod validate;

pub use crate::label::{check_label, MAX_NAME_CHARS};
pub use defuzz::{defuzzify, Defuzz};
pub use eval::Evaluator;
pub use gensurf::{gensurf, Surface};
pub use limits::{
    DEFAULT_SAMPLE_POINTS, MAX_INPUTS, MAX_MFS, MAX_OUTPUTS, MAX_RULES, MAX_SAMPLE_POINTS,
};
pub use mf::{Mf, MfKind};
pub use types::{
    AggMethod, AndMethod, Connective, Consequent, Fis, FisType, ImpMethod, Input, InputMf,
    OrMethod, Output, OutputMf, Rule,
};
