//! Flight logs of real vehicles, read into one shape: named topics (one column per
//! numeric field, `timestamp` in µs among them) with the vehicle's parameters and
//! identity. [`ulog`] reads PX4 ULog, [`dataflash`] ArduPilot DataFlash `.bin`; both are
//! bounded (a file is read whole, at most 1 GiB, and no count in it sizes an allocation
//! beyond what the file holds) and refuse a malformed file naming the byte offset.
//! [`rate`] takes the rate loops' inputs and outputs out of them. Knows nothing of
//! training or of the simulator.

pub mod dataflash;
pub mod rate;
pub mod ulog;

use std::collections::BTreeMap;
use std::path::Path;

use anfis::error::{num, Error, Result};

/// One logged message type (a uORB topic instance, a DataFlash message).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Topic {
    /// Field names, flattened (`xyz[0]`, `nested.field`).
    pub fields: Vec<String>,
    /// One column per field, rows in log order.
    pub columns: Vec<Vec<f64>>,
}

impl Topic {
    /// The column of `field`.
    pub fn column(&self, field: &str) -> Option<&[f64]> {
        self.fields
            .iter()
            .position(|f| f == field)
            .map(|k| self.columns[k].as_slice())
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }
}

/// Which autopilot wrote a log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Autopilot {
    /// PX4 (ULog).
    Px4,
    /// ArduPilot (DataFlash).
    ArduPilot,
}

impl Autopilot {
    /// `px4` or `ardupilot`.
    pub fn name(self) -> &'static str {
        match self {
            Autopilot::Px4 => "px4",
            Autopilot::ArduPilot => "ardupilot",
        }
    }
}

/// A flight log: topics by name, parameters (their values at the log's start), and what
/// the log says about the vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightLog {
    /// Who wrote it.
    pub autopilot: Autopilot,
    /// Topics by name (PX4: `name` for instance 0, `name.N` for instance N).
    pub topics: BTreeMap<String, Topic>,
    /// Parameters by name.
    pub params: BTreeMap<String, f64>,
    /// Vehicle and firmware as the log names them (`ver_sw_release`, `sys_name`, …).
    pub info: BTreeMap<String, String>,
}

impl FlightLog {
    /// A topic, or an error naming the log and what is missing.
    pub fn topic(&self, path: &Path, name: &str) -> Result<&Topic> {
        self.topics
            .get(name)
            .ok_or_else(|| Error::file(path, None, format!("the log has no `{name}` messages")))
    }

    /// A column of a topic, or an error naming both.
    pub fn column(&self, path: &Path, topic: &str, field: &str) -> Result<&[f64]> {
        self.topic(path, topic)?
            .column(field)
            .ok_or_else(|| Error::file(path, None, format!("`{topic}` has no field `{field}`")))
    }

    /// A parameter, or an error naming it.
    pub fn param(&self, path: &Path, name: &str) -> Result<f64> {
        let v =
            self.params.get(name).copied().ok_or_else(|| {
                Error::file(path, None, format!("the log has no parameter {name}"))
            })?;
        if !v.is_finite() {
            return Err(Error::file(
                path,
                None,
                format!("parameter {name} is {}: it must be a finite number", num(v)),
            ));
        }
        Ok(v)
    }

    /// [`FlightLog::param`] that must also be ≥ 0 — a limit (an integrator's bound) or a
    /// cut-off frequency: a negative one means nothing the autopilot would run.
    pub fn param_nonnegative(&self, path: &Path, name: &str) -> Result<f64> {
        let v = self.param(path, name)?;
        if v < 0.0 {
            return Err(Error::file(
                path,
                None,
                format!(
                    "parameter {name} is {}: it must be a finite number >= 0",
                    num(v)
                ),
            ));
        }
        Ok(v)
    }
}

/// Reads a ULog (`ULog` magic) or DataFlash (`0xA3 0x95` message headers) file.
pub fn read(path: &Path) -> Result<FlightLog> {
    parse(path, &anfis::io::read_bytes(path)?)
}

/// [`read`] of a file's bytes already in memory (`path` names it in messages).
pub fn parse(path: &Path, bytes: &[u8]) -> Result<FlightLog> {
    if bytes.starts_with(ulog::MAGIC) {
        ulog::parse(path, bytes)
    } else if bytes.starts_with(&dataflash::HEAD) {
        dataflash::parse(path, bytes)
    } else {
        Err(Error::file(
            path,
            None,
            "at offset 0: neither a PX4 ULog (magic `ULog`) nor an ArduPilot DataFlash log (0xA3 0x95)",
        ))
    }
}

/// An error at byte `offset` of `path`.
pub(crate) fn at(path: &Path, offset: usize, message: impl std::fmt::Display) -> Error {
    Error::file(path, None, format!("at offset {offset}: {message}"))
}
