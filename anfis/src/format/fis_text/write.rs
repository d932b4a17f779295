//! A system as `.fis` text.

use std::fmt::Write as _;

use crate::error::{Error, Result};
use crate::fis::{Connective, Fis, DEFAULT_SAMPLE_POINTS};
use crate::format::terms::{agg_name, and_name, defuzz_name, imp_name, or_name, type_name};

fn num(v: f64) -> String {
    crate::io::float_text(v)
}

fn list(v: &[f64]) -> String {
    v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ")
}

/// Writes a system as .fis text that MATLAB's `readfis` (and Octave's fuzzy-logic-toolkit)
/// load unchanged. A name the format cannot hold (a `'`: `.fis` has no escape for one) is
/// refused, naming it, rather than written into a file that reads back differently.
pub(super) fn to_text(fis: &Fis) -> Result<String> {
    fis.validate()?;
    for (at, n) in fis.labels() {
        if n.contains('\'') {
            return Err(Error::at(
                at,
                format!("{n:?} holds a quote, which a .fis file cannot (the format has no escape for it); rename it or export JSON"),
            ));
        }
    }
    if fis.num_sample_points != DEFAULT_SAMPLE_POINTS {
        return Err(Error::at(
            "num_sample_points",
            format!("{}: a .fis file cannot hold the number of defuzzification points (MATLAB evaluates it at {DEFAULT_SAMPLE_POINTS}, or what evalfisOptions says); export JSON", fis.num_sample_points),
        ));
    }
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(w, "[System]");
    let _ = writeln!(w, "Name='{}'", fis.name);
    let _ = writeln!(w, "Type='{}'", type_name(fis.kind));
    let _ = writeln!(w, "Version=2.0");
    let _ = writeln!(w, "NumInputs={}", fis.inputs.len());
    let _ = writeln!(w, "NumOutputs={}", fis.outputs.len());
    let _ = writeln!(w, "NumRules={}", fis.rules.len());
    let _ = writeln!(w, "AndMethod='{}'", and_name(fis.and_method));
    let _ = writeln!(w, "OrMethod='{}'", or_name(fis.or_method));
    let _ = writeln!(w, "ImpMethod='{}'", imp_name(fis.imp_method));
    let _ = writeln!(w, "AggMethod='{}'", agg_name(fis.agg_method));
    let _ = writeln!(w, "DefuzzMethod='{}'", defuzz_name(fis.defuzz));
    for (i, inp) in fis.inputs.iter().enumerate() {
        let _ = writeln!(w, "\n[Input{}]", i + 1);
        let _ = writeln!(w, "Name='{}'", inp.name);
        let _ = writeln!(w, "Range=[{}]", list(&inp.range));
        let _ = writeln!(w, "NumMFs={}", inp.mfs.len());
        for (j, m) in inp.mfs.iter().enumerate() {
            let _ = writeln!(
                w,
                "MF{}='{}':'{}',[{}]",
                j + 1,
                m.name,
                m.mf.kind.name(),
                list(m.mf.params())
            );
        }
    }
    for (o, out) in fis.outputs.iter().enumerate() {
        let _ = writeln!(w, "\n[Output{}]", o + 1);
        let _ = writeln!(w, "Name='{}'", out.name);
        let _ = writeln!(w, "Range=[{}]", list(&out.range));
        let _ = writeln!(w, "NumMFs={}", out.mfs.len());
        for (j, m) in out.mfs.iter().enumerate() {
            let _ = writeln!(
                w,
                "MF{}='{}':'{}',[{}]",
                j + 1,
                m.name,
                m.consequent.type_name(),
                list(&m.consequent.params())
            );
        }
    }
    let _ = writeln!(w, "\n[Rules]");
    for r in &fis.rules {
        let ante = r
            .antecedent
            .iter()
            .map(|a| a.to_string())
            .collect::<Vec<_>>()
            .join(" ");
        let c = match r.connective {
            Connective::And => 1,
            Connective::Or => 2,
        };
        let cons = r
            .consequents
            .iter()
            .map(|a| a.to_string())
            .collect::<Vec<_>>()
            .join(" ");
        let _ = writeln!(w, "{ante}, {cons} ({}) : {c}", num(r.weight));
    }
    Ok(s)
}
