//! File formats and safe writing: every file is written to a temporary sibling and
//! renamed into place, so a failure never leaves a half-written output.

pub mod atomic;
pub mod csvfmt;

pub use atomic::{write_atomic, write_atomic_with};
