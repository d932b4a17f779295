//! What a sweep records in its dataset's manifest (the schema and writer are the core's
//! `anfis::dataset`): what was flown, with what plant and gains, and what was kept.
//!
//! ```text
//! {…the dataset manifest's fields, "source": "sweep", "controller": {…},
//!  "seed", "config": {…sweep.json…}, "variants": [{"name", "gains"}], "plant": {…},
//!  "summary": {…}, "runs": [{…}]}
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::config::{SweepConfig, Variant};
use super::run::{Collected, RunRecord, Summary};
use super::Sweep;
use crate::control::FilterSettings;
use crate::quad::PlantParams;
use anfis::dataset::{DataFile, Source};
use anfis::error::Result;

/// The datasets a sweep writes: the altitude loop's rows, then the attitude loops' rows
/// pooled.
pub const DATASETS: [&str; 2] = ["altitude.csv", "attitude.csv"];

/// A sweep's own fields of its dataset's manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepDetails {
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
    /// Every flight's fate.
    pub runs: Vec<RunRecord>,
}

impl SweepDetails {
    /// The details of a finished sweep.
    pub fn new(sweep: &Sweep, c: &Collected) -> SweepDetails {
        SweepDetails {
            seed: sweep.raw.seed,
            config: sweep.raw.clone(),
            variants: sweep.variants.clone(),
            plant: sweep.plant.params().clone(),
            summary: c.summary.clone(),
            runs: c.runs.clone(),
        }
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

/// Writes DIR/altitude.csv, DIR/attitude.csv and their manifest, as one set (the core's
/// [`anfis::dataset::write`]: the manifest last, with each dataset's SHA-256).
pub fn write_outputs(dir: &Path, sweep: &Sweep, c: &Collected) -> Result<()> {
    let details = SweepDetails::new(sweep, c);
    let cols = || vec!["e".to_string(), "de".into(), "u".into()];
    let files = [
        DataFile {
            name: DATASETS[0].into(),
            bytes: &c.altitude,
            rows: c.summary.altitude_rows,
            columns: cols(),
            u: "U1 [N], including m*g".into(),
            loops: vec!["z".into()],
        },
        DataFile {
            name: DATASETS[1].into(),
            bytes: &c.attitude,
            rows: c.summary.attitude_rows,
            columns: cols(),
            u: "U2..U4 [N*m], phi, theta and psi pooled".into(),
            loops: vec!["phi".into(), "theta".into(), "psi".into()],
        },
    ];
    let controller = details.filter_settings();
    anfis::dataset::write(dir, Source::Sweep, controller, &files, &details).map(|_| ())
}
