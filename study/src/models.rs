//! The controller models a study flies: `altitude.json` and `attitude.json` of a models
//! directory, checked once to be a pair of (e, ė) → U systems trained on data of one
//! derivative filter.

use std::path::{Path, PathBuf};

use anfis::control::FilterSettings;
use anfis::io::model::Model;
use anfis::Error;

/// The two models and the filter their data was flown with.
#[derive(Debug, Clone)]
pub struct ControllerModels {
    /// The altitude model (U₁ from e_z, ė_z).
    pub altitude: Model,
    /// The attitude model (U₂..U₄ from each angle's e, ė).
    pub attitude: Model,
    /// Where they were read from.
    pub paths: [PathBuf; 2],
    /// The derivative filter both were trained under.
    pub filter: FilterSettings,
}

impl ControllerModels {
    /// Reads and checks DIR/altitude.json and DIR/attitude.json.
    pub fn load(dir: &Path) -> anfis::Result<ControllerModels> {
        let paths = [dir.join("altitude.json"), dir.join("attitude.json")];
        let altitude = anfis::io::read_model(&paths[0])?;
        let attitude = anfis::io::read_model(&paths[1])?;
        ControllerModels::new(altitude, attitude, paths)
    }

    /// Checks a pair: two inputs each, the same input names, the same filter settings.
    pub fn new(
        altitude: Model,
        attitude: Model,
        paths: [PathBuf; 2],
    ) -> anfis::Result<ControllerModels> {
        for (m, p) in [(&altitude, &paths[0]), (&attitude, &paths[1])] {
            if m.fis.n_inputs() != 2 {
                return Err(Error::field(
                    p,
                    "inputs",
                    format!(
                        "`{}` has {} inputs; a controller model has two (e, de)",
                        m.fis.name,
                        m.fis.n_inputs()
                    ),
                ));
            }
        }
        let names = |m: &Model| {
            m.fis
                .inputs
                .iter()
                .map(|i| i.name.clone())
                .collect::<Vec<_>>()
        };
        if names(&altitude) != names(&attitude) {
            return Err(Error::field(
                &paths[1],
                "inputs",
                format!(
                    "inputs {:?} differ from the altitude model's {:?}; both must be (e, de) of the same filter",
                    names(&attitude),
                    names(&altitude)
                ),
            ));
        }
        let filter = altitude.filter_settings(&paths[0])?;
        let att_filter = attitude.filter_settings(&paths[1])?;
        if att_filter != filter {
            return Err(Error::field(
                &paths[1],
                "provenance.controller",
                format!(
                    "{att_filter:?} differs from the altitude model's {filter:?}; the two models must come from flights of the same filter"
                ),
            ));
        }
        Ok(ControllerModels {
            altitude,
            attitude,
            paths,
            filter,
        })
    }
}
