//! The file formats of fuzzy systems, each read into the one checked [`crate::fis::Fis`]
//! and written from it: model JSON ([`model`], versions 1 and 2, with the typed
//! provenance), MATLAB `.fis` ([`fis_text`]), fuzzylite FLL ([`fll`]) and IEC 61131-7 FCL
//! ([`fcl`], read). [`terms`] owns, for all of them, MATLAB's spellings of types, methods
//! and MF families and the mapping of text rules to MATLAB's indices.

pub mod controller;
pub mod fcl;
pub mod fis_text;
pub mod fll;
pub mod model;
pub mod provenance;
pub mod terms;

use std::path::Path;

use crate::error::Result;
use crate::fis::Fis;
use crate::io::read_text;

/// A format a system is written in (`anfis export --format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// MATLAB `.fis` text.
    Fis,
    /// anfis model JSON (with the provenance).
    Json,
    /// fuzzylite FLL text.
    Fll,
}

impl Format {
    /// Every format, with its name.
    pub const ALL: [(Format, &'static str); 3] = [
        (Format::Fis, "fis"),
        (Format::Json, "json"),
        (Format::Fll, "fll"),
    ];

    /// `fis` as this format's text (`provenance` is kept by JSON only); a system the
    /// format cannot hold is refused, naming what it cannot.
    pub fn write(self, fis: &Fis, provenance: Option<&model::Provenance>) -> Result<String> {
        match self {
            Format::Json => Ok(model::to_json(fis, provenance)),
            Format::Fis => fis_text::to_text(fis),
            Format::Fll => fll::to_text(fis),
        }
    }
}

/// Reads a model from JSON (`.json`), MATLAB .fis (`.fis`), IEC 61131-7 FCL (`.fcl`) or
/// fuzzylite FLL (`.fll`) — by extension, else by content.
pub fn read_model(path: &Path) -> Result<model::Model> {
    parse_model(path, &read_text(path)?)
}

/// [`read_model`] of a file's text already read (`path` chooses the format by its
/// extension, as there, and names the file in errors).
pub fn parse_model(path: &Path, text: &str) -> Result<model::Model> {
    let ext = |x: &str| path.extension().is_some_and(|e| e.eq_ignore_ascii_case(x));
    let is_fis = ext("fis");
    let start = text.trim_start();
    let other = if ext("fcl") || start.starts_with("FUNCTION_BLOCK") {
        Some(fcl::parse(path, text)?)
    } else if ext("fll") || start.starts_with("Engine:") {
        Some(fll::parse(path, text)?)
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
        let (fis, warnings) = fis_text::parse_with_warnings(path, text)?;
        return Ok(model::Model {
            fis,
            provenance: None,
            warnings,
        });
    }
    model::parse(path, text)
}

/// Convenience: just the system.
pub fn read_fis(path: &Path) -> Result<Fis> {
    Ok(read_model(path)?.fis)
}
