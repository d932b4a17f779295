//! Tuning a rate loop on a vehicle identified from its own log
//! (`anfis_flight::ratemodel`): [`flights`] makes the tuning and judging sets (logged
//! setpoint sequences and steps, plants drawn within the identified uncertainty, the
//! identified disturbance), [`laws`] the PID and ANFIS rate controllers and their
//! coordinates, [`search`] flies and prices them with the thesis tuning's optimizer and
//! set cost, [`job`] runs it all for `tune --plant --loop rate`.

pub mod flights;
pub mod job;
pub mod laws;
pub mod search;
