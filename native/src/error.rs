//! What can go wrong building, loading, hosting or emulating generated code.

use std::path::PathBuf;

use anfis_firmware::FirmwareError;

/// An error of this crate; [`From`] maps it to the study's [`FirmwareError`] at the
/// loader's door.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NativeError {
    /// A generated source to build is not there.
    #[error("generated source {} is missing", .0.display())]
    Missing(PathBuf),
    /// A file or directory could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// Where.
        path: PathBuf,
        /// The system's message.
        message: String,
    },
    /// A tool (C compiler, cargo, QEMU, the cross-compiler) could not be run or failed;
    /// the message holds what it printed.
    #[error("{0}")]
    Tool(String),
    /// The library does not load or lacks an entry point.
    #[error("{0}")]
    Library(String),
    /// The host process or a harness spoke something else than the protocol.
    #[error("{0}")]
    Protocol(String),
}

impl NativeError {
    /// An I/O error at `path`.
    pub fn io(path: &std::path::Path, e: impl std::fmt::Display) -> NativeError {
        NativeError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }
}

impl From<NativeError> for FirmwareError {
    fn from(e: NativeError) -> FirmwareError {
        match e {
            NativeError::Missing(_) | NativeError::Io { .. } | NativeError::Tool(_) => {
                FirmwareError::Build(e.to_string())
            }
            NativeError::Library(m) => FirmwareError::Load(m),
            NativeError::Protocol(m) => FirmwareError::Host(m),
        }
    }
}
