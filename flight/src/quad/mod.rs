//! The thesis's nonlinear quadcopter: parameters, rigid-body dynamics, mixer, actuators
//! and the fixed-step simulator. It knows nothing about fuzzy logic or training.

pub mod aero;
pub mod dynamics;
pub mod init;
pub mod interface;
pub mod loss;
pub mod openloop;
pub mod params;
pub mod perturb;
pub mod plantfile;
pub mod sim;
pub mod twin;

pub use dynamics::{idx, NX};
pub use init::{check_setpoint, parse_setpoint, InitialCondition};
pub use loss::{Loss, LossReason};
pub use params::{NoiseParams, Plant, PlantParams};
pub use perturb::{Perturbation, PerturbationRanges};
pub use sim::{
    simulate, Actuation, Command, Controller, Flight, Measurement, Row, SimConfig, THESIS_DURATION,
};
