//! `replay --plant`: a plant file flown in closed loop on a log — the one it was
//! identified on (compared on its held-out part) or another flight of the vehicle (all of
//! it unseen).

use super::replay::{compare, rows, Compared, Row};
use crate::flightlog::rate::RateAxis;

/// A closed-loop replay of a plant file on a log.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClosedLoop {
    /// The log replayed.
    pub log: String,
    /// Whether it is the log the plant was identified on (same SHA-256).
    pub same_log: bool,
    /// The fraction of the segment's rows from which on it was compared.
    pub from: f64,
    /// Whether the FIR reference was fitted on the rows before `from` (else, with
    /// `from` = 0, on the compared rows themselves: an in-sample ceiling).
    pub fir_held_out: bool,
    /// The figures per axis.
    pub axes: std::collections::BTreeMap<String, Compared>,
    /// The compared rows per axis, in time order.
    #[serde(skip)]
    pub rows: Vec<(RateAxis, Vec<Row>)>,
}

/// Flies `plant`'s axes (`axes` of them when given; errors name a missing one) on the PX4
/// `log` read from `path` (bytes `bytes`), compared from fraction `from` of its segment
/// (`None`: the plant's split on its own log, 0 on another).
pub fn closed_loop(
    path: &std::path::Path,
    bytes: &[u8],
    log: &crate::flightlog::FlightLog,
    plant: &super::identify::PlantFile,
    axes: Option<&[RateAxis]>,
    from: Option<f64>,
) -> anfis::error::Result<ClosedLoop> {
    use anfis::error::Error;
    let same_log = anfis::io::sha256_hex(bytes) == plant.sha256;
    let from = from.unwrap_or(if same_log { plant.split } else { 0.0 });
    if !(0.0..1.0).contains(&from) {
        return Err(Error::at("from", "must be a fraction in [0, 1)"));
    }
    let all: Vec<RateAxis> = RateAxis::ALL
        .iter()
        .map(|x| x.0)
        .filter(|x| plant.axes.contains_key(x.name()))
        .collect();
    let axes = axes.unwrap_or(&all);
    for ax in axes {
        if !plant.axes.contains_key(ax.name()) {
            return Err(Error::at(
                "axis",
                format!("the plant has no {} axis", ax.name()),
            ));
        }
    }
    let rs = super::series::extract(path, log, axes)?;
    let mut out = ClosedLoop {
        log: path.display().to_string(),
        same_log,
        from,
        fir_held_out: from > 0.0,
        axes: Default::default(),
        rows: Vec::new(),
    };
    for (axis, s) in &rs.axes {
        let m = &plant.axes[axis.name()].model;
        let (seg, before, after) = super::identify::segment(s, from);
        let compared = if from > 0.0 { after } else { vec![seg] };
        let fitted = if from > 0.0 { before } else { vec![seg] };
        if compared.iter().all(|r| r.1 <= r.0) {
            return Err(Error::file(
                path,
                None,
                format!(
                    "{}: nothing airborne to compare after `from` {from}",
                    axis.name()
                ),
            ));
        }
        out.axes.insert(
            axis.name().into(),
            compare(s, &rs.gyro, m, &fitted, &compared),
        );
        out.rows.push((*axis, rows(s, &rs.gyro, m, &compared).0));
    }
    Ok(out)
}

/// [`closed_loop`] of the plant file at `plant` on the log at `log`.
pub fn from_files(
    log: &std::path::Path,
    plant: &std::path::Path,
    axes: Option<&[RateAxis]>,
    from: Option<f64>,
) -> anfis::error::Result<ClosedLoop> {
    let p = super::identify::PlantFile::read(plant)?;
    let bytes = anfis::io::read_bytes(log)?;
    let parsed = crate::flightlog::parse(log, &bytes)?;
    closed_loop(log, &bytes, &parsed, &p, axes, from)
}

impl ClosedLoop {
    /// The compared rows as CSV: `timestamp_us,axis,setpoint,logged,replayed`.
    pub fn csv(&self) -> String {
        let mut csv = String::from("timestamp_us,axis,setpoint,logged,replayed\n");
        for (axis, rows) in &self.rows {
            for r in rows {
                csv.push_str(&format!(
                    "{},{},{},{},{}\n",
                    r.timestamp_us,
                    axis.name(),
                    r.setpoint,
                    r.logged,
                    r.replayed
                ));
            }
        }
        csv
    }
}
