//! The sweep manifest (`manifest.json` beside the datasets): what was flown, with what
//! plant and gains, and what was kept. Written (with the datasets it describes, as one
//! set: [`write_outputs`]) and read only here.
//!
//! ```text
//! {"format": "anfis-sweep-manifest", "version": 1, "tool": "anfis", "tool_version": "0.1.0",
//!  "seed", "config": {…sweep.json…}, "variants": [{"name", "gains"}], "plant": {…},
//!  "summary": {…}, "files": {"altitude.csv": {"rows", "columns", "u"}, …}, "runs": [{…}]}
//! ```

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::config::{SweepConfig, Variant};
use super::run::{Collected, RunRecord, Summary};
use super::Sweep;
use crate::control::FilterSettings;
use crate::error::{Error, Result};
use crate::io::sha256_hex;
use crate::quad::PlantParams;

/// The manifest's file name.
pub const FILE: &str = "manifest.json";
/// The datasets a sweep writes beside it: the altitude loop's rows, then the attitude
/// loops' rows pooled.
pub const DATASETS: [&str; 2] = ["altitude.csv", "attitude.csv"];
/// The format tag.
pub const FORMAT: &str = "anfis-sweep-manifest";
/// The version this build writes and reads.
pub const VERSION: u32 = 1;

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
    /// The loops whose rows it holds (`z`; `phi`, `theta`, `psi`).
    pub loops: Vec<String>,
    /// SHA-256 of the file's bytes. The manifest is written after the files, so a file
    /// that does not match it is from an interrupted or different collect; readers check.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sha256: Option<String>,
}

/// The manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION`].
    pub version: u32,
    /// `anfis`.
    pub tool: String,
    /// The writing tool's version.
    pub tool_version: String,
    /// The sweep's seed.
    pub seed: u64,
    /// The configuration as read.
    pub config: SweepConfig,
    /// Variants with resolved gains.
    pub variants: Vec<Variant>,
    /// The plant flown.
    pub plant: PlantParams,
    /// Counts.
    pub summary: Summary,
    /// Per dataset file.
    pub files: BTreeMap<String, FileInfo>,
    /// Every flight's fate.
    pub runs: Vec<RunRecord>,
}

impl Manifest {
    /// The manifest of a finished sweep.
    pub fn new(sweep: &Sweep, c: &Collected) -> Manifest {
        let cols = || vec!["e".to_string(), "de".into(), "u".into()];
        let mut files = BTreeMap::new();
        files.insert(
            DATASETS[0].to_string(),
            FileInfo {
                rows: c.summary.altitude_rows,
                columns: cols(),
                u: "U1 [N], including m*g".into(),
                loops: vec!["z".into()],
                sha256: Some(sha256_hex(&c.altitude)),
            },
        );
        files.insert(
            DATASETS[1].to_string(),
            FileInfo {
                rows: c.summary.attitude_rows,
                columns: cols(),
                u: "U2..U4 [N*m], phi, theta and psi pooled".into(),
                loops: vec!["phi".into(), "theta".into(), "psi".into()],
                sha256: Some(sha256_hex(&c.attitude)),
            },
        );
        Manifest {
            format: FORMAT.into(),
            version: VERSION,
            tool: "anfis".into(),
            tool_version: crate::VERSION.into(),
            seed: sweep.raw.seed,
            config: sweep.raw.clone(),
            variants: sweep.variants.clone(),
            plant: sweep.plant.params().clone(),
            summary: c.summary.clone(),
            files,
            runs: c.runs.clone(),
        }
    }

    /// Pretty JSON with a final newline.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("a manifest serializes");
        s.push('\n');
        s
    }

    /// Reads a manifest; errors name the file and the field.
    pub fn read(path: &Path) -> Result<Manifest> {
        let text = crate::io::read_text(path)?;
        crate::io::json::check_unique_keys(path, &text)?;
        let v: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| Error::file(path, Some(e.line()), e.to_string()))?;
        if v.get("format").and_then(|f| f.as_str()) != Some(FORMAT) {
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
                format!("this build reads manifest version {VERSION}; re-run `anfis collect`"),
            ));
        }
        crate::io::json::from_str(path, &text)
    }

    /// The manifest beside a dataset file, if there is one of ours: `None` when the
    /// directory has no `manifest.json` or one of another format; an error when it is an
    /// anfis manifest that cannot be read.
    pub fn beside(data: &Path) -> Result<Option<Manifest>> {
        let path = data.parent().unwrap_or(Path::new(".")).join(FILE);
        let Ok(text) = std::fs::read_to_string(&path) else {
            return Ok(None);
        };
        let ours = serde_json::from_str::<serde_json::Value>(&text)
            .ok()
            .is_some_and(|v| v.get("format").and_then(|f| f.as_str()) == Some(FORMAT));
        if !ours {
            return Ok(None);
        }
        Manifest::read(&path).map(Some)
    }

    /// Checks that the dataset file `file` (its bytes `bytes`, at `path`) is the one this
    /// manifest describes, when the manifest lists it with a hash.
    pub fn check_file(&self, path: &Path, file: &str, bytes: &[u8]) -> Result<()> {
        match self.files.get(file).and_then(|f| f.sha256.as_deref()) {
            Some(want) if want != sha256_hex(bytes) => Err(Error::file(
                path,
                None,
                format!("does not match the {FILE} beside it (SHA-256 differs): the datasets are from an interrupted or a different `anfis collect`; run it again"),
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

    /// The derivative-filter settings every flight of the sweep used, so that a model
    /// trained on its data computes ė the same way in the loop and in firmware; `None`
    /// when the variants use different filter coefficients (then no single controller
    /// reproduces the data's ė).
    pub fn filter_settings(&self) -> Option<FilterSettings> {
        let ns: Vec<f64> = self
            .variants
            .iter()
            .flat_map(|v| v.gains.loops().map(|g| g.n))
            .collect();
        let first = *ns.first()?;
        if ns.iter().any(|n| *n != first) {
            return None;
        }
        Some(FilterSettings {
            n: first,
            sample_time: self.config.sample_time,
            derivative: self.config.derivative,
            init: self.config.filter_init,
        })
    }
}

/// Writes DIR/altitude.csv, DIR/attitude.csv and DIR/manifest.json. All three are written
/// to temporaries first and renamed only when every one is complete, the manifest last:
/// it holds each dataset's SHA-256, so an interrupted rename leaves a set that training
/// refuses rather than mixes.
pub fn write_outputs(dir: &Path, sweep: &Sweep, c: &Collected) -> Result<()> {
    crate::io::output_dir(dir)?;
    let json = Manifest::new(sweep, c).to_json();
    crate::io::atomic::write_set(&[
        (dir.join(DATASETS[0]), &c.altitude),
        (dir.join(DATASETS[1]), &c.attitude),
        (dir.join(FILE), json.as_bytes()),
    ])
}
