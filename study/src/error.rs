//! The study's errors: the core's input errors, code-generation refusals, firmware that
//! could not be built or loaded, and — a different kind — a verification that ran and
//! found a claim or a fidelity bound not met.

use std::path::PathBuf;

/// Errors of the study.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input or a failure of the core.
    #[error(transparent)]
    Core(#[from] anfis::Error),
    /// The code generator refused a model or a request.
    #[error("{}: {source}", path.display())]
    Codegen {
        /// The model file.
        path: PathBuf,
        /// Why.
        source: anfis_codegen::CodegenError,
    },
    /// Generated code could not be built, loaded or run.
    #[error("{0}")]
    Firmware(String),
}

/// Shorthand result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Whether the user's input caused it (exit code 2 either way; kept apart so callers
    /// can tell "fix your input" from "your machine could not run this").
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            Error::Core(anfis::Error::Input { .. }) | Error::Codegen { .. }
        )
    }
}

/// A verification ran to the end and found claims or fidelity bounds not met: the
/// command's output is complete, and its exit code is 1 (not 2, which means bad input or
/// a run that could not be done).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("verification failed: {}", .failed.join("; "))]
pub struct VerificationFailed {
    /// What was not met, one line each.
    pub failed: Vec<String>,
}
