//! The study's errors: the core's input errors and code-generation refusals, and — a
//! different kind — a verification that ran and found a claim or a fidelity bound not
//! met. (Generated code that could not be built or loaded is not an error of the study:
//! a verification records it as a failure, [`crate::firmware::FirmwareError`], and goes
//! on.)

use std::path::PathBuf;

/// Errors of the study.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input or a failure of the core.
    #[error(transparent)]
    Core(#[from] anfis::Error),
    /// The code generator refused a model or a request.
    // `why` is not a `#[source]`: the message already holds it, and a source would make
    // an error chain print it twice.
    #[error("{}: {why}", path.display())]
    Codegen {
        /// The model file.
        path: PathBuf,
        /// Why.
        why: anfis_codegen::CodegenError,
    },
    /// A figure could not be drawn.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
}

/// Shorthand result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// The generator's refusal of the model at `path`.
    pub fn codegen(path: &std::path::Path, why: anfis_codegen::CodegenError) -> Error {
        Error::Codegen {
            path: path.to_path_buf(),
            why,
        }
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
