//! Reading a plant file: the thesis quadcopter's fields (JSON, or TOML when the extension
//! is `.toml`), or a multirotor airframe (`"format": "anfis-multirotor"`) read as its
//! rigid-body twin with the airframe attached, so that every command taking `--plant`
//! flies the airframe's physics ([`super::aero`]).

use std::path::Path;

use anfis::error::{Error, Result};

use super::params::{Plant, PlantParams};
use super::twin::rigid_twin;
use crate::multirotor::AirframeParams;

impl PlantParams {
    /// Reads a plant file (JSON, or TOML when the extension is `.toml`); unknown keys are errors.
    pub fn from_file(path: &Path) -> Result<Plant> {
        let text = anfis::io::read_text(path)?;
        let format = crate::multirotor::airframe::format_of(&text);
        if format.as_deref() == Some(crate::multirotor::airframe::FORMAT) {
            // An airframe file: its rigid-body twin, with the airframe attached to fly.
            let af = AirframeParams::from_text(path, &text)?;
            let twin = rigid_twin(&af).map_err(|e| e.in_file(path))?;
            let params = PlantParams {
                airframe: Some(af.params().clone()),
                ..twin
            };
            return params.check().map_err(|e| e.in_file(path));
        }
        if format.as_deref() == Some(crate::ratemodel::identify::FORMAT) {
            return Err(Error::file(
                path,
                None,
                "this is an identified vehicle's rate plant (format \"anfis-rate-plant\"): it models the rate loop alone, so only the rate loop is tuned or replayed on it",
            ));
        }
        let params: PlantParams = if path.extension().is_some_and(|e| e == "toml") {
            toml::from_str(&text).map_err(|e| {
                let line = e
                    .span()
                    .map(|s| text[..s.start.min(text.len())].lines().count().max(1));
                Error::file(path, line, e.message().to_string())
            })?
        } else {
            anfis::io::json::from_str(path, &text)?
        };
        params.check().map_err(|e| e.in_file(path))
    }
}
