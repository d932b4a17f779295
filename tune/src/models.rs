//! The controller models a study flies: `altitude.json` and `attitude.json` of a models
//! directory, checked once to be a pair of (e, ė) → U systems trained on data of one
//! derivative filter.

use std::path::{Path, PathBuf};

use anfis::fis::Fis;
use anfis::format::model::Model;
use anfis::{Axis, Error};
use anfis_flight::control::{FilterSettings, Integral};

/// The shipped models' file names.
pub const SHIPPED: [&str; 2] = ["altitude.json", "attitude.json"];
/// The imitation models' file names, beside tuned ones.
pub const IMITATION: [&str; 2] = ["altitude-imitation.json", "attitude-imitation.json"];
/// The tuned PID's gains file.
pub const TUNED_PD: &str = "pd-tuned.json";
/// The ANFIS tuning run's record.
pub const TUNE_ANFIS_RUN: &str = "tune-anfis.json";
/// The PID tuning run's record.
pub const TUNE_PD_RUN: &str = "tune-pd.json";

/// Which controller a command flies or tunes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerKind {
    /// The PD (or PID) loops.
    Pd,
    /// The ANFIS models.
    Anfis,
}

impl ControllerKind {
    /// Both, with their names (`--controller`).
    pub const ALL: [(ControllerKind, &'static str); 2] =
        [(ControllerKind::Pd, "pd"), (ControllerKind::Anfis, "anfis")];
}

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
    /// Integral action on U₁ that tuning added to the altitude model, if any.
    pub z_integral: Option<Integral>,
    /// The attitude model as each of φ, θ, ψ flies it (its per-axis gains applied, when
    /// tuning gave it some; else three copies).
    pub axes: [Fis; 3],
}

impl ControllerModels {
    /// The ANFIS controller of these models holding `setpoint`, with their tuned structure.
    pub fn controller(&self, setpoint: [f64; 4]) -> crate::controllers::AnfisController<'_> {
        crate::controllers::AnfisController::new(
            [
                &self.altitude.fis,
                &self.axes[0],
                &self.axes[1],
                &self.axes[2],
            ],
            self.filter,
            0.0,
            setpoint,
        )
        .with_z_integral(self.z_integral, self.filter.sample_time)
    }

    /// Reads and checks DIR/altitude.json and DIR/attitude.json.
    pub fn load(dir: &Path) -> anfis::Result<ControllerModels> {
        ControllerModels::load_named(dir, SHIPPED)
    }

    /// The imitation models beside the shipped ones (DIR/altitude-imitation.json and
    /// DIR/attitude-imitation.json), when both are there.
    pub fn load_imitation(dir: &Path) -> anfis::Result<Option<ControllerModels>> {
        if IMITATION.iter().all(|f| dir.join(f).is_file()) {
            ControllerModels::load_named(dir, IMITATION).map(Some)
        } else {
            Ok(None)
        }
    }

    /// Reads and checks DIR/names[0] (altitude) and DIR/names[1] (attitude).
    pub fn load_named(dir: &Path, names: [&str; 2]) -> anfis::Result<ControllerModels> {
        let paths = [dir.join(names[0]), dir.join(names[1])];
        let altitude = anfis::format::read_model(&paths[0])?;
        let attitude = anfis::format::read_model(&paths[1])?;
        ControllerModels::new(altitude, attitude, paths)
    }

    /// The pair from the texts of its two files (`paths` name them and choose the format).
    pub fn parse(paths: [PathBuf; 2], texts: [&str; 2]) -> anfis::Result<ControllerModels> {
        let altitude = anfis::format::parse_model(&paths[0], texts[0])?;
        let attitude = anfis::format::parse_model(&paths[1], texts[1])?;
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
        altitude.check_loops(&paths[0], &[Axis::Z], "the altitude model")?;
        attitude.check_loops(&paths[1], &Axis::ATTITUDE, "the attitude model")?;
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
        let z_integral = altitude.provenance.as_ref().and_then(|p| p.integral);
        if attitude
            .provenance
            .as_ref()
            .is_some_and(|p| p.integral.is_some())
        {
            return Err(Error::field(
                &paths[1],
                "provenance.integral",
                "the attitude loops have no integral action in this structure (only U₁ does)",
            ));
        }
        if altitude
            .provenance
            .as_ref()
            .is_some_and(|p| p.axis_gains.is_some())
        {
            return Err(Error::field(
                &paths[0],
                "provenance.axis_gains",
                "the altitude model controls one loop; per-axis gains belong to the attitude model",
            ));
        }
        let axes = match attitude.provenance.as_ref().and_then(|p| p.axis_gains) {
            Some(g) => g
                .apply(&attitude.fis)
                .map_err(|e| e.within("provenance.axis_gains").in_file(&paths[1]))?,
            None => [
                attitude.fis.clone(),
                attitude.fis.clone(),
                attitude.fis.clone(),
            ],
        };
        Ok(ControllerModels {
            altitude,
            attitude,
            paths,
            filter,
            z_integral,
            axes,
        })
    }
}
