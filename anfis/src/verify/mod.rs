//! `anfis verify`: closed-loop flights of the thesis cases and a random set with the
//! thesis PD, the ANFIS models and the generated code, their metrics and fidelity.
//! The generated code reaches this module only as [`StepController`]s: functions from
//! (axis, setpoint, measurement) to U, however they were built.

pub mod anfis_controller;
pub mod cases;
pub mod run;
pub mod step_controller;

pub use anfis_controller::{load_models, AnfisController, FilterSettings};
pub use cases::{random_cases, thesis_cases, Case, Init, THESIS_CASE1};
pub use run::{deviation, fly, total_itae, CaseReport, Run};
pub use step_controller::{AxisSteps, StepController};
