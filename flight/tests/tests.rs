//! Integration tests of the flight side: one binary, a module per area.
#![allow(clippy::needless_range_loop)]

mod aero;
mod flightlog;
mod multirotor;
mod plant;
