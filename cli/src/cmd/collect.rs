//! `anfis collect`.

use anfis_flight::flightlog::rate::{RateAxis, Segment};
use anfis_flight::logdata::{collect_log, LogCollect};
use anfis_flight::sweep::{collect, write_outputs, SweepConfig};

use crate::args::CollectArgs;
use crate::progress;

/// `collect --from-log`: the rate loop's rows per axis.
fn from_log(a: &CollectArgs, log: &std::path::Path) -> anyhow::Result<()> {
    let flags = |e: anfis::Error| e.as_flag(crate::parse::flag_of);
    let job = LogCollect {
        log,
        axes: RateAxis::parse_list(a.axis.as_deref()).map_err(flags)?,
        segment: Segment::parse(a.segment.as_deref()).map_err(flags)?,
        split: a.split,
        out_dir: &a.out_dir,
    };
    let (m, files) = collect_log(&job).map_err(flags)?;
    if a.json {
        crate::out::outln!("{}", serde_json::to_string_pretty(&m)?);
    } else if !a.quiet {
        let rows: Vec<String> = m
            .axes
            .iter()
            .map(|(k, v)| format!("{k} {}", v.rows))
            .collect();
        let dropped = match m.nonfinite_rows {
            0 => String::new(),
            n => format!(" ({n} samples with NaN or infinite values dropped)"),
        };
        crate::out::noteln!(
            "collect: {} ({}, {}), rate loop at {:.0} Hz, rows per axis: {}{dropped}; {} files in {}",
            m.log,
            m.autopilot,
            m.firmware.as_deref().unwrap_or("firmware unknown"),
            m.rate_hz,
            rows.join(", "),
            files.len(),
            a.out_dir.display()
        );
    }
    Ok(())
}

pub fn run(a: CollectArgs) -> anyhow::Result<()> {
    let config = match (&a.config, &a.from_log) {
        (_, Some(log)) => return from_log(&a, log),
        (Some(c), None) => c,
        (None, None) => {
            return Err(
                anfis::Error::flag("--config", "give a sweep configuration or --from-log").into(),
            )
        }
    };
    let sweep = SweepConfig::load(config)?;
    anfis::io::check_output_dir(&a.out_dir)?;
    let threads = a
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pb = progress::bar(sweep.flights as u64, a.quiet, "collect");
    let result = collect(&sweep, threads, &|| pb.inc(1))?;
    pb.finish_and_clear();
    write_outputs(&a.out_dir, &sweep, &result)?;
    let s = &result.summary;
    if a.json {
        crate::out::outln!("{}", serde_json::to_string_pretty(s)?);
    } else if !a.quiet {
        crate::out::noteln!(
            "collect: {} flights simulated, {} kept, {} rejected; altitude.csv {} rows, attitude.csv {} rows in {}",
            s.simulated,
            s.kept,
            s.rejected,
            s.altitude_rows,
            s.attitude_rows,
            a.out_dir.display()
        );
    }
    Ok(())
}
