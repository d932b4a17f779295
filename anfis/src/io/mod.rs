//! File formats and safe writing: every file is written to a temporary sibling and
//! renamed into place, so a failure never leaves a half-written output.

pub mod atomic;
pub mod csvfmt;
pub mod fis_text;
pub mod json;
pub mod model;

pub use atomic::{write_atomic, write_atomic_with};

use std::path::Path;

use crate::error::Result;
use crate::fis::Fis;

/// Reads a model from JSON (`.json`) or MATLAB .fis (`.fis`) — by extension, else by content.
pub fn read_model(path: &Path) -> Result<model::Model> {
    let is_fis = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fis"));
    if is_fis {
        return Ok(model::Model {
            fis: fis_text::read(path)?,
            provenance: None,
        });
    }
    let text = std::fs::read_to_string(path).map_err(|e| crate::Error::io(path, e))?;
    if text.trim_start().starts_with('[') {
        return Ok(model::Model {
            fis: fis_text::parse(path, &text)?,
            provenance: None,
        });
    }
    model::parse(path, &text)
}

/// Convenience: just the system.
pub fn read_fis(path: &Path) -> Result<Fis> {
    Ok(read_model(path)?.fis)
}
