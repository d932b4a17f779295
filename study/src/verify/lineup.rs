//! The controllers a verification compares, by name, as it has them (the thesis PD, the
//! tuned PID, the imitation and the shipped ANFIS models; the sweep's best fixed-gain PD
//! joins where the random set has found it).

use anfis_flight::control::{Filtering, PdSet};
use anfis_flight::quad::SimConfig;

use super::config::{filterings, VerifyConfig};
use crate::contenders::Contender;

/// The contenders other than the sweep's variants, by name, as this verification has them.
pub(super) fn contenders<'a>(
    cfg: &'a VerifyConfig,
    sim: &SimConfig,
) -> Vec<(&'static str, Contender<'a>)> {
    let (thesis, _) = filterings(cfg, sim);
    let mut out = vec![(
        "pd",
        Contender::Pd {
            gains: PdSet::THESIS,
            filtering: thesis,
        },
    )];
    if let Some(g) = cfg.tuned_pd {
        out.push((
            "tuned-pd",
            Contender::Pd {
                gains: g,
                filtering: Filtering {
                    sample_time: sim.sample_time,
                    ..Filtering::from(&cfg.models.filter)
                },
            },
        ));
    }
    if let Some(m) = cfg.imitation {
        out.push(("anfis-imitation", Contender::Anfis(m)));
    }
    out.push(("anfis", Contender::Anfis(cfg.models)));
    out
}
