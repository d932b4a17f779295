//! Sugeno fuzzy inference: MATLAB's membership-function families and `evalfis`
//! semantics. The one evaluator that training, code generation and closed-loop
//! verification all go through.

pub mod mf;
mod scale;
pub mod system;

pub use mf::{Mf, MfKind};
pub use system::{check_label, MAX_INPUTS, MAX_MFS, MAX_NAME_CHARS, MAX_RULES};
pub use system::{
    AndMethod, Connective, Consequent, Defuzz, Evaluator, Fis, Input, InputMf, OrMethod, Output,
    OutputMf, Rule,
};
