//! The firmware bridge's errors: the core's input errors, and the code generator's
//! refusal of a model or a request (named by the model's file).

use std::path::{Path, PathBuf};

/// Errors of the firmware bridge.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input or a failure of the core.
    #[error(transparent)]
    Core(#[from] anfis::Error),
    /// The code generator refused a model or a request.
    // `why` is not a `#[source]`: the message already holds it, and a source would make
    // an error chain print it twice.
    #[error("{}", codegen_text(path, why))]
    Codegen {
        /// The model file.
        path: PathBuf,
        /// Why.
        why: anfis_codegen::CodegenError,
    },
}

/// A refusal of an option leads with the option (each front end spells it as its own),
/// any other with the model file.
fn codegen_text(path: &Path, why: &anfis_codegen::CodegenError) -> String {
    match why {
        anfis_codegen::CodegenError::Option { option, message } => {
            format!("`{option}` ({}): {message}", path.display())
        }
        other => format!("{}: {other}", path.display()),
    }
}

/// Shorthand result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// The generator's refusal of the model at `path`.
    pub fn codegen(path: &Path, why: anfis_codegen::CodegenError) -> Error {
        Error::Codegen {
            path: path.to_path_buf(),
            why,
        }
    }
}
