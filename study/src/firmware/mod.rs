//! Firmware: the bridge from the core's systems to the code generator ([`bridge`]),
//! writing generated sets, and the door through which generated code reaches a flight
//! ([`FirmwareLoader`], [`AxisSteps`]). The study never builds or loads code itself.

pub mod bridge;
pub mod write;

use std::path::Path;

pub use bridge::{generate, spec};
pub use write::{controller_spec, derivative_form, generate_to, source_of};

/// Per-axis step functions with their own state, e.g. the generated `<name>_step`
/// running in another process: U(z, φ, θ, ψ) from the setpoints and measurements.
pub trait AxisSteps {
    /// Restarts every axis's state.
    fn reset(&mut self) -> Result<(), String>;
    /// One control tick.
    fn step(&mut self, setpoint: [f32; 4], measurement: [f32; 4]) -> Result<[f32; 4], String>;
}

/// The language of a generated set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Lang {
    /// C99.
    C,
    /// `no_std` Rust.
    Rust,
}

/// The variant of a generated set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// Direct evaluation.
    Eval,
    /// Lookup table.
    Lut,
}

/// One generated controller pair that can fly: altitude and attitude of one language and
/// variant, e.g. `c-eval` = `generated/c/altitude_eval.c` + `attitude_eval.c`.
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

    /// A run.
    pub const fn new(lang: Lang, kind: Kind) -> Self {
        FirmwareRun { lang, kind }
    }

    /// Its name in reports (`c-eval`, `rust-lut`, …).
    pub fn name(self) -> &'static str {
        match (self.lang, self.kind) {
            (Lang::C, Kind::Eval) => "c-eval",
            (Lang::C, Kind::Lut) => "c-lut",
            (Lang::Rust, Kind::Eval) => "rust-eval",
            (Lang::Rust, Kind::Lut) => "rust-lut",
        }
    }

    /// The variant's suffix (`eval`, `lut`).
    pub fn suffix(self) -> &'static str {
        match self.kind {
            Kind::Eval => "eval",
            Kind::Lut => "lut",
        }
    }

    /// The generated set names it flies: (`altitude_<suffix>`, `attitude_<suffix>`).
    pub fn sets(self) -> [String; 2] {
        [
            format!("altitude_{}", self.suffix()),
            format!("attitude_{}", self.suffix()),
        ]
    }
}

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
    fn load(&mut self, generated: &Path, run: FirmwareRun) -> Result<Box<dyn AxisSteps>, String>;
}

/// A loader that loads nothing (for callers that fly no generated code).
pub struct NoFirmware;

impl FirmwareLoader for NoFirmware {
    fn load(&mut self, _generated: &Path, run: FirmwareRun) -> Result<Box<dyn AxisSteps>, String> {
        Err(format!("{}: no firmware loader in this build", run.name()))
    }
}
