//! Integration tests of the core: one binary, a module per area.
#![allow(clippy::needless_range_loop)]

mod fis;
mod mamdani;
