//! MATLAB's `.fis` text format (Sugeno and Mamdani, any number of outputs): import and
//! export.
//!
//! Sections `[System]` (Name, Type, Version, NumInputs, NumOutputs, NumRules, AndMethod,
//! OrMethod, ImpMethod, AggMethod, DefuzzMethod), `[Input1]…` and `[Output1]…` (Name,
//! Range, NumMFs, `MFj='name':'type',[params]`), and `[Rules]` with lines
//! `i1 i2 …, o1 o2 … (w) : c` (antecedent indices, one consequent index per output,
//! weight, 1 = AND / 2 = OR).
//! Export writes every number in shortest round-trip form, so import → export → import
//! gives the same system.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use super::terms::{
    agg_name, and_name, defuzz_name, fis_type, imp_name, make_consequent, make_mf, or_name,
    parse_methods, type_name,
};
use crate::error::{clip, Error, Result};
use crate::fis::{
    Connective, Fis, FisType, Input, InputMf, Output, OutputMf, Rule, DEFAULT_SAMPLE_POINTS,
};

struct Section {
    line: usize,
    keys: BTreeMap<String, (usize, String)>,
    mfs: Vec<(usize, usize, String)>,
    body: Vec<(usize, String)>,
}

/// A `'quoted'` value (or a bare word, as older files write methods): the text between
/// the quotes, which may not itself hold a quote (the format has no escape for one).
fn quoted(path: &Path, line: usize, v: &str) -> Result<String> {
    let v = v.trim();
    let Some(rest) = v.strip_prefix('\'') else {
        if v.contains('\'') {
            return Err(Error::file(path, Some(line), "a quote inside an unquoted value (a name cannot hold a quote: the .fis format has no escape for one)"));
        }
        return Ok(v.to_string());
    };
    match rest.find('\'') {
        Some(end) if end + 1 == rest.len() => Ok(rest[..end].to_string()),
        Some(_) => Err(Error::file(path, Some(line), "text after the closing quote (a name cannot hold a quote: the .fis format has no escape for one)")),
        None => Err(Error::file(path, Some(line), "unterminated quote")),
    }
}

/// Splits `'name':'type',[params]` (quotes may hold `:` and `,`).
fn mf_parts(path: &Path, line: usize, v: &str) -> Result<(String, String, String)> {
    let bad = || {
        Error::file(
            path,
            Some(line),
            format!("expected 'name':'type',[params], got `{}`", clip(v)),
        )
    };
    let take = |s: &str| -> Result<(String, usize)> {
        let s = s.trim_start();
        let lead = s.len();
        let r = s.strip_prefix('\'').ok_or_else(bad)?;
        let end = r
            .find('\'')
            .ok_or_else(|| Error::file(path, Some(line), "unterminated quote"))?;
        Ok((r[..end].to_string(), lead - (r.len() - end - 1)))
    };
    let (name, used) = take(v)?;
    let rest = v.trim_start()[used..]
        .trim_start()
        .strip_prefix(':')
        .ok_or_else(bad)?;
    let (ty, used) = take(rest)?;
    let rest = rest.trim_start()[used..]
        .trim_start()
        .strip_prefix(',')
        .ok_or_else(bad)?;
    Ok((name, ty, rest.to_string()))
}

fn numbers(path: &Path, line: usize, text: &str) -> Result<Vec<f64>> {
    let t = text.trim();
    let inner = t
        .strip_prefix('[')
        .and_then(|s| s.strip_suffix(']'))
        .ok_or_else(|| {
            Error::file(
                path,
                Some(line),
                format!("expected [numbers], got `{}`", clip(t)),
            )
        })?;
    inner
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .map(|s| {
            let v: f64 = s.parse().map_err(|_| {
                Error::file(path, Some(line), format!("`{}` is not a number", clip(s)))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(Error::file(
                    path,
                    Some(line),
                    format!("`{}` is not finite", clip(s)),
                ))
            }
        })
        .collect()
}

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
/// system's `ImpMethod`/`AggMethod` other than prod/sum, which MATLAB ignores too).
pub fn parse_with_warnings(path: &Path, text: &str) -> Result<(Fis, Vec<String>)> {
    let mut sections: BTreeMap<String, Section> = BTreeMap::new();
    let mut current: Option<String> = None;
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let l = raw.trim();
        if l.is_empty() || l.starts_with('%') || l.starts_with('#') {
            continue;
        }
        if l.starts_with('[') && l.ends_with(']') && !l.contains('=') {
            let name = l[1..l.len() - 1].trim().to_string();
            if sections.contains_key(&name) {
                return Err(Error::file(
                    path,
                    Some(line),
                    format!("section [{name}] appears twice"),
                ));
            }
            sections.insert(
                name.clone(),
                Section {
                    line,
                    keys: BTreeMap::new(),
                    mfs: Vec::new(),
                    body: Vec::new(),
                },
            );
            current = Some(name);
            continue;
        }
        let Some(name) = &current else {
            return Err(Error::file(
                path,
                Some(line),
                "text before the first [section]",
            ));
        };
        let sec = sections.get_mut(name).expect("current section exists");
        if name == "Rules" {
            sec.body.push((line, l.to_string()));
            continue;
        }
        let (key, value) = l.split_once('=').ok_or_else(|| {
            Error::file(
                path,
                Some(line),
                format!("expected Key=Value, got `{}`", clip(l)),
            )
        })?;
        let key = key.trim();
        if let Some(j) = key.strip_prefix("MF").and_then(|n| n.parse::<usize>().ok()) {
            sec.mfs.push((line, j, value.trim().to_string()));
        } else if let Some((first, _)) = sec.keys.get(key) {
            return Err(Error::file(
                path,
                Some(line),
                format!(
                    "[{name}] {} appears twice (first on line {first})",
                    clip(key)
                ),
            ));
        } else {
            sec.keys
                .insert(key.to_string(), (line, value.trim().to_string()));
        }
    }
    let section = |name: &str| {
        sections
            .get(name)
            .ok_or_else(|| Error::file(path, None, format!("missing section [{name}]")))
    };
    let sys = section("System")?;
    let get = |s: &Section, sname: &str, key: &str| -> Result<(usize, String)> {
        s.keys
            .get(key)
            .cloned()
            .ok_or_else(|| Error::file(path, Some(s.line), format!("[{sname}] has no {key}")))
    };
    let count = |s: &Section, sname: &str, key: &str| -> Result<usize> {
        let (line, v) = get(s, sname, key)?;
        v.trim().parse::<usize>().map_err(|_| {
            Error::file(
                path,
                Some(line),
                format!("{key}=`{}` is not a count", clip(&v)),
            )
        })
    };
    let text_of = |s: &Section, key: &str| -> Result<Option<String>> {
        s.keys
            .get(key)
            .map(|(l, v)| quoted(path, *l, v))
            .transpose()
    };
    let (tline, ty) = get(sys, "System", "Type")?;
    let ty = quoted(path, tline, &ty)?;
    let kind = fis_type(&ty).ok_or_else(|| {
        Error::file(
            path,
            Some(tline),
            format!(
                "Type='{}': not a MATLAB system type (sugeno or mamdani)",
                clip(&ty)
            ),
        )
    })?;
    let name = text_of(sys, "Name")?.unwrap_or_else(|| "fis".into());
    let n_in = count(sys, "System", "NumInputs")?;
    // Counts are checked against what the file holds before anything is sized by them.
    let present = (1..)
        .take_while(|i| sections.contains_key(&format!("Input{i}")))
        .count();
    if n_in == 0 || n_in > present {
        let line = sys.keys.get("NumInputs").map(|(l, _)| *l);
        return Err(Error::file(
            path,
            line,
            format!("NumInputs={n_in} but the file has sections [Input1]..[Input{present}]"),
        ));
    }
    let n_out = count(sys, "System", "NumOutputs")?;
    let present = (1..)
        .take_while(|i| sections.contains_key(&format!("Output{i}")))
        .count();
    if n_out == 0 || n_out > present {
        let line = sys.keys.get("NumOutputs").map(|(l, _)| *l);
        return Err(Error::file(
            path,
            line,
            format!("NumOutputs={n_out} but the file has sections [Output1]..[Output{present}]"),
        ));
    }
    let n_rules = count(sys, "System", "NumRules")?;
    let keys = [
        "AndMethod",
        "OrMethod",
        "ImpMethod",
        "AggMethod",
        "DefuzzMethod",
    ];
    let mut given: [Option<String>; 5] = Default::default();
    for (g, key) in given.iter_mut().zip(keys) {
        *g = text_of(sys, key)?;
    }
    let mut warnings = Vec::new();
    if kind == FisType::Sugeno {
        for (v, key, applied) in [(&given[2], keys[2], "prod"), (&given[3], keys[3], "sum")] {
            if let Some(v) = v.as_deref().filter(|v| *v != applied) {
                let line = sys.keys.get(key).map_or(0, |(l, _)| *l);
                warnings.push(format!(
                    "{}:{line}: {key}='{}' is not applied: MATLAB evaluates Sugeno systems with {applied} whatever it says, and so does anfis",
                    path.display(),
                    clip(v)
                ));
            }
        }
    }
    let methods =
        parse_methods(kind, given.each_ref().map(|g| g.as_deref())).map_err(|(key, msg)| {
            Error::file(
                path,
                sys.keys.get(&key).map(|(l, _)| *l),
                format!("{key}: {msg}"),
            )
        })?;

    let var = |sname: &str| -> Result<(String, [f64; 2], &Section)> {
        let s = section(sname)?;
        let vname = text_of(s, "Name")?.unwrap_or_else(|| sname.to_lowercase());
        let (rl, rv) = get(s, sname, "Range")?;
        let r = numbers(path, rl, &rv)?;
        if r.len() != 2 || r[0] > r[1] {
            return Err(Error::file(
                path,
                Some(rl),
                "Range must be [lo hi] with lo <= hi",
            ));
        }
        let nmf = count(s, sname, "NumMFs")?;
        if s.mfs.len() != nmf {
            return Err(Error::file(
                path,
                Some(s.line),
                format!(
                    "[{sname}] says NumMFs={nmf} but lists {} MF lines",
                    s.mfs.len()
                ),
            ));
        }
        for (k, (line, j, _)) in s.mfs.iter().enumerate() {
            if *j != k + 1 {
                return Err(Error::file(
                    path,
                    Some(*line),
                    format!("expected MF{}, found MF{j}", k + 1),
                ));
            }
        }
        Ok((vname, [r[0], r[1]], s))
    };
    // 'name':'type',[params]
    let split_mf = |line: usize, v: &str| -> Result<(String, String, Vec<f64>)> {
        let (n, t, params) = mf_parts(path, line, v)?;
        Ok((n, t, numbers(path, line, &params)?))
    };

    let mut inputs = Vec::with_capacity(n_in);
    for i in 1..=n_in {
        let sname = format!("Input{i}");
        let (vname, range, s) = var(&sname)?;
        let mut mfs = Vec::with_capacity(s.mfs.len());
        for (line, _, v) in &s.mfs {
            let (mname, ty, params) = split_mf(*line, v)?;
            let mf = make_mf(&ty, &params).map_err(|m| Error::file(path, Some(*line), m))?;
            mfs.push(InputMf { name: mname, mf });
        }
        inputs.push(Input {
            name: vname,
            range,
            mfs,
        });
    }
    let mut outputs = Vec::with_capacity(n_out);
    for o in 1..=n_out {
        let (oname, orange, os) = var(&format!("Output{o}"))?;
        let mut omfs = Vec::with_capacity(os.mfs.len());
        for (line, _, v) in &os.mfs {
            let (mname, ty, params) = split_mf(*line, v)?;
            let c = make_consequent(kind, &ty, &params, n_in)
                .map_err(|m| Error::file(path, Some(*line), m))?;
            omfs.push(OutputMf {
                name: mname,
                consequent: c,
            });
        }
        outputs.push(Output {
            name: oname,
            range: orange,
            mfs: omfs,
        });
    }

    let rs = section("Rules")?;
    if rs.body.len() != n_rules {
        return Err(Error::file(
            path,
            Some(rs.line),
            format!("NumRules={n_rules} but [Rules] has {} lines", rs.body.len()),
        ));
    }
    let mut rules = Vec::with_capacity(n_rules);
    for (line, l) in &rs.body {
        let bad = |m: &str| Error::file(path, Some(*line), format!("rule `{}`: {m}", clip(l)));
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
        rules.push(Rule {
            antecedent,
            consequents,
            weight,
            connective,
        });
    }
    let fis = Fis {
        name,
        kind,
        inputs,
        outputs,
        rules,
        and_method: methods.and,
        or_method: methods.or,
        imp_method: methods.imp,
        agg_method: methods.agg,
        defuzz: methods.defuzz,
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
    Ok((fis, warnings))
}

fn num(v: f64) -> String {
    format!("{v:?}")
}

fn list(v: &[f64]) -> String {
    v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ")
}

/// Writes a system as .fis text that MATLAB's `readfis` (and Octave's fuzzy-logic-toolkit)
/// load unchanged. A name the format cannot hold (a `'`: `.fis` has no escape for one) is
/// refused, naming it, rather than written into a file that reads back differently.
pub fn to_text(fis: &Fis) -> Result<String> {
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
