//! What a verification flies: the models, the sweep (its plant, its seed, its gain
//! variants), the generated code, the sets' sizes; the settings every flight shares.

use std::path::Path;

use anfis_flight::control::{Filtering, PdSet};
use anfis_flight::quad::{SimConfig, THESIS_DURATION};
use anfis_flight::sweep::Sweep;
use serde::Serialize;

use crate::cases::RandomSet;
use crate::models::ControllerModels;
use crate::sets::SetSpec;
use anfis_firmware::FirmwareRun;

/// What to verify.
pub struct VerifyConfig<'a> {
    /// The controller models.
    pub models: &'a ControllerModels,
    /// The sweep: its plant, its seed (the random set is held out from it) and its gain
    /// variants (which compete as fixed-gain PD controllers).
    pub sweep: &'a Sweep,
    /// The generated sets, laid out as `generated/`.
    pub generated: &'a Path,
    /// The random set.
    pub random: RandomSet,
    /// The generated runs to fly.
    pub firmware: Vec<FirmwareRun>,
    /// How the thesis PD computes ė ([`Filtering::THESIS`] for the thesis's Simulink
    /// model); its sample time is the models'.
    pub thesis_pd: Filtering,
    /// The ANFIS models before tuning, when the shipped ones are tuned.
    pub imitation: Option<&'a ControllerModels>,
    /// The tuned PID (it computes ė as the models do).
    pub tuned_pd: Option<PdSet>,
    /// The robustness set: its size and what it is drawn from.
    pub robust: RobustSpec,
}

/// The robustness set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustSpec {
    /// Flights.
    pub n: usize,
    /// What they are drawn from.
    pub spec: SetSpec,
}

impl Default for RobustSpec {
    /// 100 flights: a third of them setpoint steps, every one on its own airframe.
    fn default() -> Self {
        RobustSpec {
            n: 100,
            spec: SetSpec::default(),
        }
    }
}

/// How the PDs compute ė: the thesis PD as the thesis simulated it (trapezoidal filter,
/// the thesis preset), the sweep's variants as they flew for the training data; both at
/// the flights' sample time.
pub(super) fn filterings(cfg: &VerifyConfig, sim: &SimConfig) -> (Filtering, Filtering) {
    let thesis = Filtering {
        sample_time: sim.sample_time,
        ..cfg.thesis_pd
    };
    let variants = Filtering {
        sample_time: sim.sample_time,
        ..cfg.sweep.filtering
    };
    (thesis, variants)
}

pub(super) fn sim_config(models: &ControllerModels) -> SimConfig {
    SimConfig {
        sample_time: models.filter.sample_time,
        duration: THESIS_DURATION,
        ..SimConfig::default()
    }
}
