//! Firmware: the bridge from the core's systems to the code generator ([`bridge`]),
//! writing generated sets, and the door through which generated code reaches a flight
//! ([`FirmwareLoader`], [`AxisSteps`]). The study never builds or loads code itself.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod autopilot;
pub mod bridge;
pub mod error;
pub mod rate_module;
pub mod request;
pub mod write;

use std::path::Path;

pub use anfis_codegen::Lang;
pub use bridge::{generate, spec};
pub use error::{Error, Result};
pub use request::{
    controller_with, default_name, variant_of, CodegenSummary, ControllerOverrides, CortexM4f,
    TargetSummary,
};
pub use write::{
    axis_model, controller_spec, controller_spec_for, derivative_form, export, generate_fis_to,
    generate_to, generate_with_source, source_of,
};

/// Why generated code could not fly.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FirmwareError {
    /// The generated sources are missing or do not build.
    #[error("does not build: {0}")]
    Build(String),
    /// The built library does not load or lacks an entry point.
    #[error("does not load: {0}")]
    Load(String),
    /// The code's host process crashed or stopped answering (a fault in generated code).
    #[error("{0}")]
    Host(String),
    /// This build has no way to load generated code.
    #[error("{0}: no firmware loader in this build")]
    Unavailable(&'static str),
}

/// Per-axis step functions with their own state, e.g. the generated `<name>_step`
/// running in another process: U(z, φ, θ, ψ) from the setpoints and measurements.
pub trait AxisSteps {
    /// Restarts every axis's state.
    fn reset(&mut self) -> Result<(), FirmwareError>;
    /// One control tick.
    fn step(
        &mut self,
        setpoint: [f32; 4],
        measurement: [f32; 4],
    ) -> Result<[f32; 4], FirmwareError>;
}

/// The variant of a generated set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// Direct evaluation.
    Eval,
    /// Lookup table.
    Lut,
}

/// One generated controller set that can fly: one set per loop of one language and
/// variant, e.g. `c-eval` = `generated/c/altitude_eval.c` (z), `attitude_phi_eval.c`,
/// `attitude_theta_eval.c`, `attitude_psi_eval.c` (each angle's copy of the attitude
/// model, scaled by its tuned gains).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FirmwareRun {
    /// Language.
    pub lang: Lang,
    /// Variant.
    pub kind: Kind,
}

impl FirmwareRun {
    /// The four runs `anfis verify` flies, in report order.
    pub const ALL: [FirmwareRun; 4] = [
        FirmwareRun::new(Lang::C, Kind::Eval),
        FirmwareRun::new(Lang::C, Kind::Lut),
        FirmwareRun::new(Lang::Rust, Kind::Eval),
        FirmwareRun::new(Lang::Rust, Kind::Lut),
    ];

    /// The four runs with their names (`verify --firmware`).
    pub const NAMED: [(FirmwareRun, &'static str); 4] = [
        (FirmwareRun::ALL[0], "c-eval"),
        (FirmwareRun::ALL[1], "c-lut"),
        (FirmwareRun::ALL[2], "rust-eval"),
        (FirmwareRun::ALL[3], "rust-lut"),
    ];

    /// A run.
    pub const fn new(lang: Lang, kind: Kind) -> Self {
        FirmwareRun { lang, kind }
    }

    /// Its name in reports (`c-eval`, `rust-lut`, …).
    pub fn name(self) -> &'static str {
        Self::NAMED
            .iter()
            .find(|(r, _)| *r == self)
            .map_or("", |(_, n)| n)
    }

    /// The variant's suffix (`eval`, `lut`).
    pub fn suffix(self) -> &'static str {
        match self.kind {
            Kind::Eval => "eval",
            Kind::Lut => "lut",
        }
    }

    /// The generated set names it flies, for z, φ, θ, ψ.
    pub fn sets(self) -> [String; 4] {
        LOOP_SETS.map(|m| format!("{m}_{}", self.suffix()))
    }
}

/// The generated controller of each loop (z, φ, θ, ψ), before the variant suffix.
pub const LOOP_SETS: [&str; 4] = ["altitude", "attitude_phi", "attitude_theta", "attitude_psi"];

/// Where the generated sets of a directory laid out as `generated/` live: `c/<set>.c`
/// (with its header) and `rust/src/<set>.rs`.
pub fn set_path(generated: &Path, lang: Lang, set: &str) -> std::path::PathBuf {
    match lang {
        Lang::C => generated.join("c").join(format!("{set}.c")),
        Lang::Rust => generated.join("rust/src").join(format!("{set}.rs")),
    }
}

/// Builds and loads generated controllers. Implemented outside the study (the native
/// crate builds them and runs them out of process, so a crash in generated code is
/// reported, not fatal).
pub trait FirmwareLoader {
    /// The controllers of `run` from the sets in `generated` (laid out as [`set_path`]),
    /// ready to fly; an error says why they cannot.
    fn load(
        &mut self,
        generated: &Path,
        run: FirmwareRun,
    ) -> Result<Box<dyn AxisSteps>, FirmwareError>;
}

/// A loader that loads nothing (for callers that fly no generated code).
pub struct NoFirmware;

impl FirmwareLoader for NoFirmware {
    fn load(
        &mut self,
        _generated: &Path,
        run: FirmwareRun,
    ) -> Result<Box<dyn AxisSteps>, FirmwareError> {
        Err(FirmwareError::Unavailable(run.name()))
    }
}
