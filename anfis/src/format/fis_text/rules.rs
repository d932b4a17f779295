//! `[Rules]` lines, `i1 i2 …, o1 o2 … (w) : c`, as rules.

use std::path::Path;

use crate::error::{clip, Error, Result};
use crate::fis::{Connective, Rule};

/// A rule's index list: integers (MATLAB's encoding). A fractional part is what GNU
/// Octave's toolkit reads as a hedge (`1.3` = "very"), which MATLAB does not have.
fn indices(text: &str) -> std::result::Result<Vec<i32>, String> {
    text.split_whitespace()
        .map(|s| {
            let v: f64 = s.parse().map_err(|_| format!("`{}` is not an index", clip(s)))?;
            if v.fract() != 0.0 {
                return Err(format!("index `{}` has a fractional part: hedges (Octave's `very`/`somewhat` encoding) are not MATLAB's and are not supported", clip(s)));
            }
            if v.abs() > i32::MAX as f64 {
                return Err(format!("index `{}` is out of range", clip(s)));
            }
            Ok(v as i32)
        })
        .collect()
}

/// Rule line `l` (on `line`) of a system of `n_in` inputs and `n_out` outputs.
pub(super) fn rule(path: &Path, line: usize, l: &str, n_in: usize, n_out: usize) -> Result<Rule> {
    let bad = |m: &str| Error::file(path, Some(line), format!("rule `{}`: {m}", clip(l)));
    let (ante, rest) = l
        .split_once(',')
        .ok_or_else(|| bad("expected `i1 i2 …, o (w) : c`"))?;
    let antecedent = indices(ante).map_err(|m| bad(&format!("antecedent {m}")))?;
    if antecedent.len() != n_in {
        return Err(bad(&format!(
            "{} antecedent indices for {n_in} inputs",
            antecedent.len()
        )));
    }
    let (cons, rest) = rest
        .split_once('(')
        .ok_or_else(|| bad("missing (weight)"))?;
    let (w, conn) = rest
        .split_once(')')
        .ok_or_else(|| bad("missing ) after the weight"))?;
    let consequents = indices(cons).map_err(|m| bad(&format!("consequent {m}")))?;
    if consequents.len() != n_out {
        return Err(bad(&format!(
            "{} consequent indices for {n_out} outputs",
            consequents.len()
        )));
    }
    let weight: f64 = w
        .trim()
        .parse()
        .map_err(|_| bad("weight is not a number"))?;
    let conn = conn
        .trim()
        .strip_prefix(':')
        .ok_or_else(|| bad("missing `: connective`"))?
        .trim();
    let connective = match conn {
        "1" => Connective::And,
        "2" => Connective::Or,
        _ => return Err(bad("connective must be 1 (AND) or 2 (OR)")),
    };
    Ok(Rule {
        antecedent,
        consequents,
        weight,
        connective,
    })
}
