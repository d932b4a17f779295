//! File formats and safe writing: every file is written to a temporary sibling and
//! renamed into place, so a failure never leaves a half-written output.

pub mod atomic;
pub mod csvfmt;
pub mod fcl;
pub mod fis_text;
pub mod fll;
pub mod json;
pub mod model;
pub mod terms;

pub use atomic::{write_atomic, write_atomic_with};

use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result};
use crate::fis::Fis;

/// Largest input file read, in bytes (1 GiB): the whole file is held in memory, so the
/// size is bounded before it is allocated — `/dev/zero` or a runaway file is refused, not
/// read until memory runs out.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// Reads a whole input file as bytes, at most [`MAX_FILE_BYTES`].
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        // An I/O error, so that a config naming a directory reports the field that names it.
        return Err(Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "is a directory, not a file",
            ),
        ));
    }
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(Error::file(
            path,
            None,
            format!(
                "is larger than {} MiB, the most anfis reads",
                MAX_FILE_BYTES >> 20
            ),
        ));
    }
    Ok(bytes)
}

/// Reads a whole input file as UTF-8 text, at most [`MAX_FILE_BYTES`]; invalid UTF-8 is
/// reported with the line it is on.
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = read_bytes(path)?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        Error::file(path, Some(line), "is not UTF-8 text")
    })
}

/// Reads a model from JSON (`.json`), MATLAB .fis (`.fis`), IEC 61131-7 FCL (`.fcl`) or
/// fuzzylite FLL (`.fll`) — by extension, else by content.
pub fn read_model(path: &Path) -> Result<model::Model> {
    let ext = |x: &str| path.extension().is_some_and(|e| e.eq_ignore_ascii_case(x));
    let is_fis = ext("fis");
    let text = read_text(path)?;
    let start = text.trim_start();
    let other = if ext("fcl") || start.starts_with("FUNCTION_BLOCK") {
        Some(fcl::parse(path, &text)?)
    } else if ext("fll") || start.starts_with("Engine:") {
        Some(fll::parse(path, &text)?)
    } else {
        None
    };
    if let Some((fis, warnings)) = other {
        return Ok(model::Model {
            fis,
            provenance: None,
            warnings,
        });
    }
    if is_fis || text.trim_start().starts_with('[') {
        let (fis, warnings) = fis_text::parse_with_warnings(path, &text)?;
        return Ok(model::Model {
            fis,
            provenance: None,
            warnings,
        });
    }
    model::parse(path, &text)
}

/// Convenience: just the system.
pub fn read_fis(path: &Path) -> Result<Fis> {
    Ok(read_model(path)?.fis)
}
