//! MATLAB's `.fis` text format (Sugeno and Mamdani, any number of outputs): import and
//! export.
//!
//! Sections `[System]` (Name, Type, Version, NumInputs, NumOutputs, NumRules, AndMethod,
//! OrMethod, ImpMethod, AggMethod, DefuzzMethod), `[Input1]…` and `[Output1]…` (Name,
//! Range, NumMFs, `MFj='name':'type',[params]`), and `[Rules]` with lines
//! `i1 i2 …, o1 o2 … (w) : c` (antecedent indices, one consequent index per output,
//! weight, 1 = AND / 2 = OR).
//! Export writes every number in shortest round-trip form, so import → export → import
//! gives the same system. A key given twice in a section is refused; a `[System]` key
//! MATLAB does not know is ignored with a warning.
//!
//! [`sections`] reads the text as sections, [`system`] the header, [`vars`] the
//! variables, [`rules`] the rule lines; [`write`] is the way back.

mod rules;
mod sections;
mod system;
mod vars;
mod write;

use std::path::Path;

use crate::error::{Error, Result};
use crate::fis::{Fis, DEFAULT_SAMPLE_POINTS};

/// Reads a .fis file.
pub fn read(path: &Path) -> Result<Fis> {
    let text = crate::io::read_text(path)?;
    parse(path, &text)
}

/// Parses .fis text; `path` is for messages.
pub fn parse(path: &Path, text: &str) -> Result<Fis> {
    parse_with_warnings(path, text).map(|(f, _)| f)
}

/// Parses .fis text, with a warning for each setting read but not applied (a Sugeno
/// system's `ImpMethod`/`AggMethod` other than prod/sum, which MATLAB ignores too; a
/// `[System]` key MATLAB does not know).
pub fn parse_with_warnings(path: &Path, text: &str) -> Result<(Fis, Vec<String>)> {
    let s = sections::Sections::read(path, text)?;
    let sys = system::system(&s)?;
    let inputs = vars::inputs(&s, sys.n_inputs)?;
    let outputs = vars::outputs(&s, sys.n_outputs, sys.kind, sys.n_inputs)?;
    let rs = s.get("Rules")?;
    if rs.body.len() != sys.n_rules {
        return Err(Error::file(
            path,
            Some(rs.line),
            format!(
                "NumRules={} but [Rules] has {} lines",
                sys.n_rules,
                rs.body.len()
            ),
        ));
    }
    let rules = rs
        .body
        .iter()
        .map(|(line, l)| rules::rule(path, *line, l, sys.n_inputs, sys.n_outputs))
        .collect::<Result<Vec<_>>>()?;
    let m = sys.methods;
    let fis = Fis {
        name: sys.name,
        kind: sys.kind,
        inputs,
        outputs,
        rules,
        and_method: m.and,
        or_method: m.or,
        imp_method: m.imp,
        agg_method: m.agg,
        defuzz: m.defuzz,
        num_sample_points: DEFAULT_SAMPLE_POINTS,
    }
    .check()
    .map_err(|e| match e {
        Error::Input {
            origin: crate::error::Origin::Field(f),
            message,
        } => Error::file(path, None, format!("{f}: {message}")),
        other => other,
    })?;
    let mut warnings = sys.warnings;
    if let Err(e) = fis.check_unique_mf_names() {
        // Legal here: .fis rules refer to MFs by index (MATLAB ships such files).
        warnings.push(format!(
            "{e}; .fis rules refer to MFs by index, so this reads, but FLL and FCL, whose rules name MFs, cannot hold it"
        ));
    }
    Ok((fis, warnings))
}

/// Writes a system as .fis text that MATLAB's `readfis` (and Octave's fuzzy-logic-toolkit)
/// load unchanged. A name the format cannot hold (a `'`: `.fis` has no escape for one) is
/// refused, naming it, rather than written into a file that reads back differently.
pub fn to_text(fis: &Fis) -> Result<String> {
    write::to_text(fis)
}
