//! The flight-log readers under mutation. Seeds are the first few kilobytes (cut at a
//! message boundary) of the real logs in `../shared/data/logs`, built at run time: the
//! logs stay outside the project. A refusal names the file and a byte offset; nothing
//! panics; an accepted log's topics are rectangular.

use std::path::Path;

use anfis_flight::flightlog::{dataflash, ulog, FlightLog};

use super::{check_short, iterations, run_seeds};
use crate::support::root;

fn shared(rel: &str) -> Vec<u8> {
    let p = root().join("../shared/data/logs").join(rel);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The ULog header and whole messages up to about `size` bytes.
fn ulog_prefix(bytes: &[u8], size: usize) -> Vec<u8> {
    let mut pos = 16;
    while pos + 3 <= bytes.len() && pos < size {
        let len = u16::from_le_bytes([bytes[pos], bytes[pos + 1]]) as usize;
        pos += 3 + len;
    }
    bytes[..pos.min(bytes.len())].to_vec()
}

/// Whole DataFlash messages up to about `size` bytes (lengths from the FMTs seen).
fn dataflash_prefix(bytes: &[u8], size: usize) -> Vec<u8> {
    let mut lens = [0usize; 256];
    lens[128] = 89;
    let mut pos = 0;
    while pos + 3 <= bytes.len() && pos < size {
        let ty = bytes[pos + 2] as usize;
        if ty == 128 {
            lens[bytes[pos + 3] as usize] = bytes[pos + 4] as usize;
        }
        if lens[ty] == 0 {
            break;
        }
        pos += lens[ty];
    }
    bytes[..pos.min(bytes.len())].to_vec()
}

fn check_log(path: &Path, r: anfis::Result<FlightLog>) -> Result<(), String> {
    match r {
        Err(e) => {
            let msg = e.to_string();
            if !msg.contains("offset") {
                return Err(format!("refusal names no offset: {msg}"));
            }
            if !msg.contains(&*path.file_name().unwrap().to_string_lossy()) {
                return Err(format!("refusal does not name the file: {msg}"));
            }
            check_short(&msg)
        }
        Ok(l) => {
            for (name, t) in &l.topics {
                if t.columns.len() != t.fields.len()
                    || t.columns.iter().any(|c| c.len() != t.rows())
                {
                    return Err(format!("topic `{name}` is ragged"));
                }
            }
            Ok(())
        }
    }
}

#[test]
fn fuzz_ulog_reader() {
    let seeds: Vec<Vec<u8>> = ["px4/sitl_px4_events.ulg", "px4/battery_brownout.ulg"]
        .iter()
        .map(|f| ulog_prefix(&shared(f), 12_000))
        .collect();
    let path = Path::new("fuzz.ulg");
    run_seeds(
        "ulog",
        &seeds,
        0x0106,
        iterations(150_000),
        false,
        |input| check_log(path, ulog::parse(path, input)),
    );
}

#[test]
fn fuzz_dataflash_reader() {
    let seeds = vec![dataflash_prefix(&shared("ardupilot/log171.bin"), 12_000)];
    let path = Path::new("fuzz.bin");
    run_seeds(
        "dataflash",
        &seeds,
        0xDF,
        iterations(150_000),
        false,
        |input| check_log(path, dataflash::parse(path, input)),
    );
}
