//! PX4 ULog, as PX4's "ULog File Format" page defines it: a 16-byte header (magic
//! `ULog` 0x01 0x12 0x35, version, start time), then messages of a 3-byte header (u16
//! payload size, u8 type) — definitions (`F` formats "name:type field;…", `I` info,
//! `P` parameters) and data (`A` subscriptions binding a message id to a format, `D`
//! data). Unknown message types are skipped, as the format asks readers to. Every
//! numeric field becomes a column (arrays as `name[i]`, nested types as
//! `outer.inner`); `char` arrays and `_padding` fields are skipped.
//!
//! Written here rather than taken from a crate: the readers' contract (a byte offset in
//! every refusal, nothing sized by the file beyond what it holds, no panic on any
//! input, fuzzed) is this project's, and the two Rust ULog crates we looked at
//! (`px4-ulog`, `yule_log`) do not state it.

use std::collections::BTreeMap;
use std::path::Path;
use std::rc::Rc;

use super::{at, Autopilot, FlightLog, Topic};
use anfis::error::Result;

/// The first seven bytes of every ULog file.
pub const MAGIC: &[u8] = b"ULog\x01\x12\x35";

/// Deepest nesting of message types a format may use.
const MAX_DEPTH: usize = 16;

/// What a log may make this reader hold, beyond the file itself: 64 MiB plus 16 bytes
/// per byte of the file. A real log holds far less (a value is 8 bytes, and every value
/// comes from at least one byte of a data message, most from 4 or 8); a crafted one —
/// a 60,000-element format subscribed hundreds of times, with no data — is refused at the
/// subscription that would pass it, instead of taking gigabytes.
fn budget_for(len: usize) -> usize {
    (64usize << 20).saturating_add(len.saturating_mul(16))
}

/// Bytes held so far against [`budget_for`]'s bound, estimated per column name
/// (its text and a `String`), per column (a `Vec`) and per value.
struct Budget {
    left: usize,
}

impl Budget {
    /// Takes `bytes` from the budget; `false` (and nothing taken) when it would run out.
    fn take(&mut self, bytes: usize) -> bool {
        match self.left.checked_sub(bytes) {
            Some(l) => {
                self.left = l;
                true
            }
            None => false,
        }
    }

    /// What a layout's column names and columns cost.
    fn of_names(lay: &Layout) -> usize {
        lay.iter().map(|(_, _, c)| c.len() + 48).sum()
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Prim {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    I64,
    U64,
    F32,
    F64,
    Bool,
    Char,
}

impl Prim {
    fn parse(t: &str) -> Option<Prim> {
        Some(match t {
            "int8_t" => Prim::I8,
            "uint8_t" => Prim::U8,
            "int16_t" => Prim::I16,
            "uint16_t" => Prim::U16,
            "int32_t" => Prim::I32,
            "uint32_t" => Prim::U32,
            "int64_t" => Prim::I64,
            "uint64_t" => Prim::U64,
            "float" => Prim::F32,
            "double" => Prim::F64,
            "bool" => Prim::Bool,
            "char" => Prim::Char,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Prim::I8 | Prim::U8 | Prim::Bool | Prim::Char => 1,
            Prim::I16 | Prim::U16 => 2,
            Prim::I32 | Prim::U32 | Prim::F32 => 4,
            Prim::I64 | Prim::U64 | Prim::F64 => 8,
        }
    }

    /// The value at the start of `b` (which holds at least `size()` bytes).
    fn read(self, b: &[u8]) -> f64 {
        let a = |n: usize| -> [u8; 8] {
            let mut x = [0u8; 8];
            x[..n].copy_from_slice(&b[..n]);
            x
        };
        match self {
            Prim::I8 => b[0] as i8 as f64,
            Prim::U8 | Prim::Bool | Prim::Char => b[0] as f64,
            Prim::I16 => i16::from_le_bytes([b[0], b[1]]) as f64,
            Prim::U16 => u16::from_le_bytes([b[0], b[1]]) as f64,
            Prim::I32 => i32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            Prim::U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            Prim::F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64,
            Prim::I64 => i64::from_le_bytes(a(8)) as f64,
            Prim::U64 => u64::from_le_bytes(a(8)) as f64,
            Prim::F64 => f64::from_le_bytes(a(8)),
        }
    }
}

/// One `type[n] name` of a format.
#[derive(Debug, Clone)]
struct Field {
    kind: String,
    count: Option<usize>,
    name: String,
}

/// Where each numeric value of a message lies: (byte offset, type, column name).
type Layout = Vec<(usize, Prim, String)>;

fn parse_format(text: &str) -> Option<(String, Vec<Field>)> {
    let (name, rest) = text.split_once(':')?;
    let mut fields = Vec::new();
    for f in rest.split(';').filter(|f| !f.trim().is_empty()) {
        let (ty, fname) = f.trim().split_once(' ')?;
        let (kind, count) = match ty.split_once('[') {
            Some((k, n)) => (k, Some(n.strip_suffix(']')?.parse::<usize>().ok()?)),
            None => (ty, None),
        };
        fields.push(Field {
            kind: kind.to_string(),
            count,
            name: fname.trim().to_string(),
        });
    }
    Some((name.to_string(), fields))
}

/// The numeric values of format `name` from byte `base` on, and its size; `None` when
/// it names an unknown type, nests too deep or is larger than any message can be.
fn layout(
    formats: &BTreeMap<String, Vec<Field>>,
    name: &str,
    base: usize,
    prefix: &str,
    depth: usize,
    out: &mut Layout,
    steps: &mut usize,
) -> Option<usize> {
    if depth > MAX_DEPTH {
        return None;
    }
    let mut off = base;
    for f in formats.get(name)? {
        let n = f.count.unwrap_or(1);
        for i in 0..n {
            // Empty nested types add no bytes: bound the elements visited, not only the size.
            *steps = steps.checked_sub(1)?;
            let col = match f.count {
                Some(_) => format!("{prefix}{}[{i}]", f.name),
                None => format!("{prefix}{}", f.name),
            };
            match Prim::parse(&f.kind) {
                Some(p) => {
                    if p != Prim::Char && !f.name.starts_with("_padding") {
                        out.push((off, p, col));
                    }
                    off += p.size();
                }
                None => {
                    let end = layout(
                        formats,
                        &f.kind,
                        off,
                        &format!("{col}."),
                        depth + 1,
                        out,
                        steps,
                    )?;
                    off = end;
                }
            }
            // No message holds more than u16::MAX bytes: a larger format is a lie.
            if off - base > u16::MAX as usize {
                return None;
            }
        }
    }
    Some(off)
}

/// `type name` keys of `I`/`P` messages, with the value's bytes.
fn key_value(payload: &[u8], skip: usize) -> Option<(String, String, &[u8])> {
    let len = *payload.get(skip)? as usize;
    let key = payload.get(skip + 1..skip + 1 + len)?;
    let key = std::str::from_utf8(key).ok()?;
    let (ty, name) = key.split_once(' ')?;
    Some((ty.to_string(), name.to_string(), &payload[skip + 1 + len..]))
}

fn value_text(ty: &str, v: &[u8]) -> Option<String> {
    if ty.starts_with("char[") {
        return Some(
            String::from_utf8_lossy(v)
                .trim_end_matches('\0')
                .to_string(),
        );
    }
    let p = Prim::parse(ty)?;
    (v.len() >= p.size()).then(|| anfis::io::float_text(p.read(v)))
}

/// Parses a whole ULog file held in `bytes`.
pub fn parse(path: &Path, bytes: &[u8]) -> Result<FlightLog> {
    if bytes.len() < 16 || !bytes.starts_with(MAGIC) {
        return Err(at(
            path,
            0,
            "not a ULog file (16-byte header with magic `ULog`)",
        ));
    }
    let mut formats: BTreeMap<String, Vec<Field>> = BTreeMap::new();
    // One layout per format name, shared by every subscription to it (rebuilt after a
    // format is (re)defined); each counted once against the budget.
    let mut layouts: BTreeMap<String, Rc<(Layout, usize)>> = BTreeMap::new();
    let mut subs: BTreeMap<u16, (String, Rc<(Layout, usize)>)> = BTreeMap::new();
    let mut budget = Budget {
        left: budget_for(bytes.len()),
    };
    let over = |pos: usize| {
        at(
            path,
            pos,
            format!(
                "the log would make this reader hold more than {} MiB (64 MiB + 16 bytes per byte of the file): refused",
                budget_for(bytes.len()) >> 20
            ),
        )
    };
    let mut topics: BTreeMap<String, Topic> = BTreeMap::new();
    let mut params = BTreeMap::new();
    let mut info = BTreeMap::new();
    let mut pos = 16;
    while pos < bytes.len() {
        let Some(head) = bytes.get(pos..pos + 3) else {
            return Err(at(path, pos, "truncated message header"));
        };
        let size = u16::from_le_bytes([head[0], head[1]]) as usize;
        let kind = head[2];
        let Some(payload) = bytes.get(pos + 3..pos + 3 + size) else {
            return Err(at(
                path,
                pos,
                format!(
                    "a `{}` message of {size} bytes runs past the end of the file (truncated)",
                    kind as char
                ),
            ));
        };
        let bad = |why: &str| at(path, pos, format!("`{}` message: {why}", kind as char));
        match kind {
            b'F' => {
                let text = std::str::from_utf8(payload).map_err(|_| bad("format is not UTF-8"))?;
                let (name, fields) = parse_format(text).ok_or_else(|| bad("malformed format"))?;
                formats.insert(name, fields);
                layouts.clear();
            }
            b'I' => {
                let (ty, name, v) = key_value(payload, 0).ok_or_else(|| bad("malformed info"))?;
                if let Some(t) = value_text(&ty, v) {
                    info.insert(name, t);
                }
            }
            b'P' => {
                let (ty, name, v) =
                    key_value(payload, 0).ok_or_else(|| bad("malformed parameter"))?;
                let p = Prim::parse(&ty).filter(|p| v.len() >= p.size());
                let p = p.ok_or_else(|| bad("parameter value does not match its type"))?;
                // The first value is the one the flight started with.
                params.entry(name).or_insert(p.read(v));
            }
            b'A' => {
                if payload.len() < 3 {
                    return Err(bad("shorter than its 3-byte header"));
                }
                let multi = payload[0];
                let id = u16::from_le_bytes([payload[1], payload[2]]);
                let name =
                    std::str::from_utf8(&payload[3..]).map_err(|_| bad("name is not UTF-8"))?;
                let shared = match layouts.get(name) {
                    Some(l) => Rc::clone(l),
                    None => {
                        let mut lay = Layout::new();
                        let size =
                            layout(&formats, name, 0, "", 0, &mut lay, &mut (u16::MAX as usize))
                                .ok_or_else(|| {
                                    bad(&format!(
                                        "format `{}` is unknown, nests too deep or is too large",
                                        anfis::error::clip(name)
                                    ))
                                })?;
                        if !budget.take(Budget::of_names(&lay)) {
                            return Err(over(pos));
                        }
                        let l = Rc::new((lay, size));
                        layouts.insert(name.to_string(), Rc::clone(&l));
                        l
                    }
                };
                let key = if multi == 0 {
                    name.to_string()
                } else {
                    format!("{name}.{multi}")
                };
                let t = topics.entry(key.clone()).or_default();
                if t.fields.is_empty() && !shared.0.is_empty() {
                    if !budget.take(Budget::of_names(&shared.0)) {
                        return Err(over(pos));
                    }
                    t.fields = shared.0.iter().map(|(_, _, c)| c.clone()).collect();
                    t.columns = vec![Vec::new(); shared.0.len()];
                }
                subs.insert(id, (key, shared));
            }
            b'D' => {
                if payload.len() < 2 {
                    return Err(bad("shorter than its message id"));
                }
                let id = u16::from_le_bytes([payload[0], payload[1]]);
                let data = &payload[2..];
                let (key, shared) = subs
                    .get(&id)
                    .ok_or_else(|| bad(&format!("message id {id} was never subscribed (`A`)")))?;
                let lay = &shared.0;
                if !budget.take(lay.len() * 8) {
                    return Err(over(pos));
                }
                let t = topics.get_mut(key).ok_or_else(|| bad("unknown topic"))?;
                if t.columns.len() != lay.len() {
                    return Err(bad("topic re-subscribed with another format"));
                }
                for (k, (off, p, _)) in lay.iter().enumerate() {
                    // Only trailing padding may be left out of a data message.
                    let v = data.get(*off..off + p.size()).ok_or_else(|| {
                        bad(&format!(
                            "{} bytes, shorter than `{key}`'s format",
                            data.len()
                        ))
                    })?;
                    t.columns[k].push(p.read(v));
                }
            }
            _ => {} // B, M, Q, R, L, C, S, O and future types carry nothing read here.
        }
        pos += 3 + size;
    }
    Ok(FlightLog {
        autopilot: Autopilot::Px4,
        topics,
        params,
        info,
    })
}
