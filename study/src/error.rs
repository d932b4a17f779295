//! The study's errors: the core's input errors and code-generation refusals, and — a
//! different kind — a verification that ran and found a claim or a fidelity bound not
//! met. (Generated code that could not be built or loaded is not an error of the study:
//! a verification records it as a failure, [`anfis_firmware::FirmwareError`], and goes
//! on.)

/// Errors of the study.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input or a failure of the core.
    #[error(transparent)]
    Core(#[from] anfis::Error),
    /// The firmware bridge: a core error on its way, or the generator's refusal.
    #[error(transparent)]
    Firmware(anfis_firmware::Error),
    /// A figure could not be drawn.
    #[error(transparent)]
    Plot(#[from] anfis_plot::PlotError),
}

/// Shorthand result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl From<anfis_firmware::Error> for Error {
    fn from(e: anfis_firmware::Error) -> Error {
        match e {
            anfis_firmware::Error::Core(e) => Error::Core(e),
            other => Error::Firmware(other),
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
