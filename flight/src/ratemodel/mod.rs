//! A vehicle's rate dynamics identified from its own PX4 log, and flown in closed loop:
//! [`series`] takes the rate loop's signals and the vehicle's configuration out of a log,
//! [`closedloop`] flies a rate controller on an identified axis at the gyro's rate,
//! [`fit`] identifies an axis by closed-loop simulation error, [`refs`] computes what the
//! data allow (the delayed setpoint, the best linear predictor), [`replay`] judges a model
//! by its closed-loop replay, [`identify`] puts it together into a plant file, [`validate`] flies a plant file on a log.

pub mod closedloop;
pub mod fit;
pub mod identify;
pub mod refs;
pub mod replay;
pub mod series;
pub mod validate;
