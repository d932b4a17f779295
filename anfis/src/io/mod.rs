//! Files in and out, knowing nothing of what they hold: bounded reads ([`read_bytes`],
//! [`read_text`]), the strict JSON reader ([`json`]), numeric CSV ([`csvfmt`]) and safe
//! writing ([`atomic`]: every file is written to a temporary sibling and renamed into
//! place, so a failure never leaves a half-written output). The leaf every other module
//! reads and writes through; the fuzzy-system formats built on it are in
//! [`crate::format`].

pub mod atomic;
pub mod csvfmt;
pub mod json;
pub mod kv;

pub use atomic::{check_output_dir, output_dir, write_atomic, write_atomic_with};

use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result};

/// Largest input file read, in bytes (1 GiB): the whole file is held in memory, so the
/// size is bounded before it is allocated — `/dev/zero` or a runaway file is refused, not
/// read until memory runs out.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// Reads a whole input file as bytes, at most [`MAX_FILE_BYTES`].
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    let file = open_input(path)?;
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

/// Opens an input file for reading; anything but a regular file is refused before it is
/// opened — opening a FIFO nobody writes would wait forever.
pub fn open_input(path: &Path) -> Result<std::fs::File> {
    match std::fs::metadata(path) {
        // An I/O error, so that a config naming a directory reports the field that names it.
        Ok(m) if m.is_dir() => Err(Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "is a directory, not a file",
            ),
        )),
        Ok(m) if !m.is_file() => Err(Error::file(
            path,
            None,
            "is not a regular file (a FIFO, socket or device); anfis reads its inputs from files",
        )),
        Err(e) => Err(Error::io(path, e)),
        Ok(_) => std::fs::File::open(path).map_err(|e| Error::io(path, e)),
    }
}

/// The SHA-256 of `bytes` as lowercase hex: what manifests, provenance records and
/// generated headers state of the files they describe.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    format!("{:x}", sha2::Sha256::digest(bytes))
}

/// A float as every text file this tool writes holds it: Rust's shortest form that
/// parses back to the same f64 (`0.1`, `1e-7`, `-0.0`).
pub fn float_text(v: f64) -> String {
    format!("{v:?}")
}
