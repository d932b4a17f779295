//! A dataset's manifest (`manifest.json` beside its CSVs): what each file holds, its
//! SHA-256, the controller its ė was computed under, and what made it — the one schema
//! and the one writer of every dataset kind (a PD flight sweep, a flight log's rate
//! loops), so training checks every dataset the same way.
//!
//! ```text
//! {"format": "anfis-dataset-manifest", "version": 2, "tool": "anfis", "tool_version",
//!  "source": "sweep" | "log", "controller": {…}?,
//!  "files": {"NAME.csv": {"rows", "columns", "u", "loops", "sha256"}, …},
//!  …the source's own fields (a sweep's seed, config, plant, runs; a log's identity)}
//! ```
//!
//! The source's own fields are typed by whoever writes that source (`anfis-flight`);
//! this module knows only that they are a JSON object beside the common ones.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::format::controller::FilterSettings;
use crate::io::sha256_hex;

/// The manifest's file name.
pub const MANIFEST: &str = "manifest.json";
/// The format tag.
pub const FORMAT: &str = "anfis-dataset-manifest";
/// The version this build writes and reads.
pub const VERSION: u32 = 2;
/// Format tags of manifests earlier builds wrote, refused with a re-collect hint rather
/// than ignored (ignoring one would train without the controller it records).
const EARLIER: [&str; 1] = ["anfis-sweep-manifest"];

/// What made a dataset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Source {
    /// A flight sweep of the simulator under PD variants.
    Sweep,
    /// A real flight log's rate loops.
    Log,
}

/// What one dataset file holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileInfo {
    /// Data rows.
    pub rows: usize,
    /// Column names.
    pub columns: Vec<String>,
    /// What the target column is, with its unit.
    pub u: String,
    /// The simulator's loops whose rows it holds (`z`; `phi`, `theta`, `psi`); empty for
    /// data that no loop of the simulator flew.
    pub loops: Vec<String>,
    /// SHA-256 of the file's bytes. The manifest is written after the files, so a file
    /// that does not match it is from an interrupted or different collection.
    pub sha256: String,
}

/// The manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION`].
    pub version: u32,
    /// `anfis`.
    pub tool: String,
    /// The writing tool's version.
    pub tool_version: String,
    /// What made the data.
    pub source: Source,
    /// The derivative filter every row's ė was computed with, when one filter did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<FilterSettings>,
    /// Per dataset file.
    pub files: BTreeMap<String, FileInfo>,
    /// The source's own fields.
    #[serde(flatten)]
    pub details: serde_json::Map<String, serde_json::Value>,
}

/// One file of a dataset to write.
#[derive(Debug, Clone, PartialEq)]
pub struct DataFile<'a> {
    /// File name inside the dataset's directory.
    pub name: String,
    /// Its bytes.
    pub bytes: &'a [u8],
    /// Its data rows.
    pub rows: usize,
    /// Its column names.
    pub columns: Vec<String>,
    /// What the target column is.
    pub u: String,
    /// The simulator's loops it holds.
    pub loops: Vec<String>,
}

/// Writes every file of `files` into `dir` and `manifest.json` last, as one set (each
/// to a temporary first, renamed only when all are complete): an interrupted rename
/// leaves a set that training refuses rather than mixes. `details` must serialize to a
/// JSON object; its keys sit beside the common ones.
pub fn write(
    dir: &Path,
    source: Source,
    controller: Option<FilterSettings>,
    files: &[DataFile<'_>],
    details: &impl Serialize,
) -> Result<Manifest> {
    let details = match serde_json::to_value(details) {
        Ok(serde_json::Value::Object(m)) => m,
        _ => {
            return Err(Error::Numeric(
                "a dataset's details must be a JSON object".into(),
            ))
        }
    };
    let manifest = Manifest {
        format: FORMAT.into(),
        version: VERSION,
        tool: "anfis".into(),
        tool_version: crate::VERSION.into(),
        source,
        controller,
        files: files
            .iter()
            .map(|f| {
                let info = FileInfo {
                    rows: f.rows,
                    columns: f.columns.clone(),
                    u: f.u.clone(),
                    loops: f.loops.clone(),
                    sha256: sha256_hex(f.bytes),
                };
                (f.name.clone(), info)
            })
            .collect(),
        details,
    };
    let mut json =
        serde_json::to_string_pretty(&manifest).map_err(|e| Error::Numeric(e.to_string()))?;
    json.push('\n');
    crate::io::output_dir(dir)?;
    let mut set: Vec<(PathBuf, &[u8])> =
        files.iter().map(|f| (dir.join(&f.name), f.bytes)).collect();
    set.push((dir.join(MANIFEST), json.as_bytes()));
    crate::io::atomic::write_set(&set)?;
    Ok(manifest)
}

impl Manifest {
    /// Reads a manifest; errors name the file and the field.
    pub fn read(path: &Path) -> Result<Manifest> {
        Manifest::parse(path, &crate::io::read_text(path)?)
    }

    /// A manifest's text (read from `path`).
    fn parse(path: &Path, text: &str) -> Result<Manifest> {
        crate::io::json::check_unique_keys(path, text)?;
        let v: serde_json::Value = serde_json::from_str(text)
            .map_err(|e| Error::file(path, Some(e.line()), e.to_string()))?;
        let format = v.get("format").and_then(|f| f.as_str());
        if format.is_some_and(|f| EARLIER.contains(&f)) {
            return Err(Error::field(
                path,
                "format",
                "written by an earlier anfis; run `anfis collect` again",
            ));
        }
        if format != Some(FORMAT) {
            return Err(Error::field(
                path,
                "format",
                format!("expected \"{FORMAT}\""),
            ));
        }
        if v.get("version").and_then(|f| f.as_u64()) != Some(VERSION as u64) {
            return Err(Error::field(
                path,
                "version",
                format!("this build reads manifest version {VERSION}; run `anfis collect` again"),
            ));
        }
        let m: Manifest = crate::io::json::from_str(path, text)?;
        if let Some(c) = &m.controller {
            c.check()
                .map_err(|e| e.within("controller").in_file(path))?;
        }
        Ok(m)
    }

    /// The manifest beside a dataset file, if there is one of ours: `None` when the
    /// directory has no `manifest.json` or one that is not an anfis manifest; an error
    /// when it is one that cannot be read.
    pub fn beside(data: &Path) -> Result<Option<Manifest>> {
        let path = data.parent().unwrap_or(Path::new(".")).join(MANIFEST);
        if !path.is_file() {
            return Ok(None);
        }
        let text = crate::io::read_text(&path)?;
        let ours = serde_json::from_str::<serde_json::Value>(&text)
            .ok()
            .and_then(|v| v.get("format").and_then(|f| f.as_str()).map(str::to_owned))
            .is_some_and(|f| f == FORMAT || EARLIER.contains(&f.as_str()));
        if !ours {
            return Ok(None);
        }
        Manifest::parse(&path, &text).map(Some)
    }

    /// Checks that the dataset file `file` (its bytes `bytes`, at `path`) is the one this
    /// manifest describes, when the manifest lists it.
    pub fn check_file(&self, path: &Path, file: &str, bytes: &[u8]) -> Result<()> {
        match self.files.get(file) {
            Some(f) if f.sha256 != sha256_hex(bytes) => Err(Error::file(
                path,
                None,
                format!("does not match the {MANIFEST} beside it (SHA-256 differs): the datasets are from an interrupted or a different `anfis collect`; run it again"),
            )),
            _ => Ok(()),
        }
    }

    /// The loops whose rows the dataset file `file` holds (empty for a file it does not
    /// list).
    pub fn loops_of(&self, file: &str) -> Vec<String> {
        self.files
            .get(file)
            .map(|f| f.loops.clone())
            .unwrap_or_default()
    }
}
