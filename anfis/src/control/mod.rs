//! Controllers for the simulator: the derivative filter every controller shares and the
//! thesis's PD loops. Knows nothing about fuzzy logic beyond the `Controller` trait.

pub mod filter;
pub mod pd;

pub use filter::{DerivativeFilter, ErrorSignals, FilterInit, FilterSettings, THESIS_N};
pub use pd::{PdController, PdGains, PdSet};
