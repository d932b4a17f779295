//! ArduPilot DataFlash (`.bin`), as ArduPilot's "Downloading and Analyzing Data Logs"
//! and `LogStructure.h` describe it: messages of a 3-byte header (0xA3 0x95, type id) and
//! a fixed-length body; `FMT` messages (type 128: type, length, 4-character name,
//! 16-character format, 64-character comma-separated column names) define every other
//! type before it appears. Format characters: b B h H i I f d n N Z c C e E L M q Q a,
//! with `c C e E` scaled by 0.01 and `L` by 1e-7 (degrees). Every numeric column becomes
//! a column; `timestamp` (µs) is added from `TimeUS`, or `TimeMS` × 1000 in older logs.
//! `PARM` rows become the parameters (first value kept), the first `MSG` naming the
//! firmware becomes `info["firmware"]`. A body that is not followed by a header, a `FMT`
//! whose length disagrees with its format, an undefined type or a message cut by the
//! end of the file is refused with its byte offset.

use std::collections::BTreeMap;
use std::path::Path;

use super::{at, Autopilot, FlightLog, Topic};
use anfis::error::Result;

/// The two bytes that start every message.
pub const HEAD: [u8; 2] = [0xA3, 0x95];

/// The type id of `FMT`, whose layout is fixed.
const FMT_TYPE: u8 = 128;
const FMT_LEN: usize = 89;

/// Size and scale of a format character; `None` for a string (no column).
fn code(c: u8) -> Option<(usize, Option<f64>)> {
    Some(match c {
        b'b' | b'B' | b'M' => (1, Some(1.0)),
        b'h' | b'H' => (2, Some(1.0)),
        b'c' | b'C' => (2, Some(0.01)),
        b'i' | b'I' | b'f' => (4, Some(1.0)),
        b'e' | b'E' => (4, Some(0.01)),
        b'L' => (4, Some(1e-7)),
        b'd' | b'q' | b'Q' => (8, Some(1.0)),
        b'n' => (4, None),
        b'N' => (16, None),
        b'Z' => (64, None),
        b'a' => (64, None),
        _ => return None,
    })
}

fn value(c: u8, b: &[u8]) -> f64 {
    let u16v = || u16::from_le_bytes([b[0], b[1]]);
    let u32v = || u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    let u64v = || u64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]);
    match c {
        b'b' => b[0] as i8 as f64,
        b'B' | b'M' => b[0] as f64,
        b'h' | b'c' => u16v() as i16 as f64,
        b'H' | b'C' => u16v() as f64,
        b'i' | b'e' | b'L' => u32v() as i32 as f64,
        b'I' | b'E' => u32v() as f64,
        b'f' => f32::from_bits(u32v()) as f64,
        b'd' => f64::from_bits(u64v()),
        b'q' => u64v() as i64 as f64,
        _ => u64v() as f64,
    }
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b)
        .trim_end_matches('\0')
        .to_string()
}

/// A defined message type: name, body length (header included), format, columns.
struct Def {
    name: String,
    len: usize,
    format: Vec<u8>,
    columns: Vec<String>,
}

fn define(body: &[u8]) -> std::result::Result<(u8, Def), String> {
    let ty = body[0];
    let len = body[1] as usize;
    let name = text(&body[2..6]);
    let format = text(&body[6..22]).into_bytes();
    let names = text(&body[22..86]);
    let columns: Vec<String> = if names.is_empty() {
        Vec::new()
    } else {
        names.split(',').map(str::to_string).collect()
    };
    let mut size = 3;
    for &c in &format {
        size += code(c)
            .ok_or_else(|| format!("FMT of `{name}`: unknown format character `{}`", c as char))?
            .0;
    }
    if size != len {
        return Err(format!(
            "FMT of `{name}` says {len} bytes, its format `{}` makes {size}",
            text(&format)
        ));
    }
    if columns.len() != format.len() {
        return Err(format!(
            "FMT of `{name}` names {} columns for {} format characters",
            columns.len(),
            format.len()
        ));
    }
    Ok((
        ty,
        Def {
            name,
            len,
            format,
            columns,
        },
    ))
}

/// Parses a whole DataFlash log held in `bytes`.
pub fn parse(path: &Path, bytes: &[u8]) -> Result<FlightLog> {
    let mut defs: BTreeMap<u8, Def> = BTreeMap::new();
    let mut topics: BTreeMap<String, Topic> = BTreeMap::new();
    let mut params = BTreeMap::new();
    let mut info = BTreeMap::new();
    let mut pos = 0;
    while pos < bytes.len() {
        if bytes.get(pos..pos + 2) != Some(&HEAD[..]) {
            return Err(at(path, pos, "expected a message header (0xA3 0x95)"));
        }
        let Some(&ty) = bytes.get(pos + 2) else {
            return Err(at(path, pos, "truncated message header"));
        };
        let len = if ty == FMT_TYPE {
            FMT_LEN
        } else {
            defs.get(&ty)
                .map(|d| d.len)
                .ok_or_else(|| at(path, pos, format!("message type {ty} has no FMT before it")))?
        };
        let Some(body) = bytes.get(pos + 3..pos + len) else {
            return Err(at(
                path,
                pos,
                format!("a {len}-byte message runs past the end of the file (truncated)"),
            ));
        };
        if ty == FMT_TYPE {
            let (t, d) = define(body).map_err(|why| at(path, pos, why))?;
            if t == FMT_TYPE && d.len != FMT_LEN {
                return Err(at(path, pos, "FMT redefines itself with another length"));
            }
            if defs
                .get(&t)
                .is_some_and(|old| old.format != d.format || old.name != d.name)
            {
                return Err(at(
                    path,
                    pos,
                    format!("FMT redefines type {t} (`{}`) with another format", d.name),
                ));
            }
            // Topics are kept by name: a second type of the same name must have the same
            // layout, or its rows would land in another layout's columns.
            if let Some((other, _)) = defs.iter().find(|(id, old)| {
                **id != t
                    && old.name == d.name
                    && (old.format != d.format || old.columns != d.columns)
            }) {
                return Err(at(
                    path,
                    pos,
                    format!(
                        "FMT defines `{}` again (type {t}, type {other} before) with another layout",
                        d.name
                    ),
                ));
            }
            defs.insert(t, d);
        } else {
            record(&defs[&ty], body, &mut topics, &mut params, &mut info);
        }
        pos += len;
    }
    for t in topics.values_mut() {
        let time = t.column("TimeUS").map(<[f64]>::to_vec).or_else(|| {
            t.column("TimeMS")
                .map(|ms| ms.iter().map(|v| v * 1000.0).collect())
        });
        if let Some(time) = time {
            t.fields.push("timestamp".into());
            t.columns.push(time);
        }
    }
    Ok(FlightLog {
        autopilot: Autopilot::ArduPilot,
        topics,
        params,
        info,
    })
}

/// One message's values into its topic (and PARM/MSG into parameters and info).
fn record(
    d: &Def,
    body: &[u8],
    topics: &mut BTreeMap<String, Topic>,
    params: &mut BTreeMap<String, f64>,
    info: &mut BTreeMap<String, String>,
) {
    let mut off = 0;
    let mut strings = Vec::new();
    let t = topics.entry(d.name.clone()).or_default();
    let fresh = t.fields.is_empty();
    let mut k = 0;
    for (c, name) in d.format.iter().zip(&d.columns) {
        let (size, scale) = code(*c).unwrap_or((0, None));
        let b = &body[off..off + size];
        match scale {
            Some(s) => {
                if fresh {
                    t.fields.push(name.clone());
                    t.columns.push(Vec::new());
                }
                t.columns[k].push(value(*c, b) * s);
                k += 1;
            }
            None => strings.push((name.as_str(), text(b))),
        }
        off += size;
    }
    let field = |n: &str| {
        strings
            .iter()
            .find(|(k, _)| *k == n)
            .map(|(_, v)| v.clone())
    };
    match d.name.as_str() {
        "PARM" => {
            if let (Some(n), Some(v)) = (field("Name"), t.column("Value").and_then(|c| c.last())) {
                params.entry(n).or_insert(*v);
            }
        }
        "MSG" => {
            if let Some(m) = field("Message") {
                if !info.contains_key("firmware")
                    && (m.contains("Copter")
                        || m.contains("Plane")
                        || m.contains("Rover")
                        || m.contains("ArduPilot"))
                {
                    info.insert("firmware".into(), m);
                }
            }
        }
        _ => {}
    }
}
