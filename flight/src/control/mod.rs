//! Controllers for the simulator: the derivative filter every controller shares and the
//! thesis's PD loops. Knows nothing about fuzzy logic beyond the `Controller` trait.

pub mod filter;
pub mod integral;
pub mod pd;

pub use filter::{
    Derivative, DerivativeFilter, ErrorSignals, FilterInit, FilterSettings, Filtering, LoopInits,
    THESIS_N,
};
pub use integral::{Integral, IntegralState};
pub use pd::{ContinuousPd, PdController, PdGains, PdSet};
