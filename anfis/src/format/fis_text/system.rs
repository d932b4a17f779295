//! The `[System]` section: type, name, counts (checked against the sections the file
//! holds before anything is sized by them) and methods, with a warning for each key read
//! but not applied.

use super::sections::Sections;
use crate::error::{clip, Error, Result};
use crate::fis::FisType;
use crate::format::terms::{fis_type, parse_methods, Methods};

/// The keys of MATLAB's `[System]` section.
const KEYS: [&str; 11] = [
    "Name",
    "Type",
    "Version",
    "NumInputs",
    "NumOutputs",
    "NumRules",
    "AndMethod",
    "OrMethod",
    "ImpMethod",
    "AggMethod",
    "DefuzzMethod",
];

/// What `[System]` says.
pub(super) struct System {
    pub(super) name: String,
    pub(super) kind: FisType,
    pub(super) n_inputs: usize,
    pub(super) n_outputs: usize,
    pub(super) n_rules: usize,
    pub(super) methods: Methods,
    pub(super) warnings: Vec<String>,
}

/// `NumInputs`/`NumOutputs` of `[System]`, no more than the numbered sections present.
fn count_of(s: &Sections, key: &str, prefix: &str) -> Result<usize> {
    let sys = s.get("System")?;
    let n = s.count(sys, "System", key)?;
    let present = s.numbered(prefix);
    if n == 0 || n > present {
        let line = sys.keys.get(key).map(|(l, _)| *l);
        return Err(Error::file(
            s.path,
            line,
            format!("{key}={n} but the file has sections [{prefix}1]..[{prefix}{present}]"),
        ));
    }
    Ok(n)
}

/// Reads `[System]`.
pub(super) fn system(s: &Sections) -> Result<System> {
    let path = s.path;
    let sys = s.get("System")?;
    let (tline, ty) = s.value(sys, "System", "Type")?;
    let ty = super::sections::quoted(path, tline, &ty)?;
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
    let mut warnings = Vec::new();
    for (key, (line, _)) in &sys.keys {
        if !KEYS.contains(&key.as_str()) {
            warnings.push(format!(
                "{}:{line}: [System] {} is not a MATLAB key; it is ignored",
                path.display(),
                clip(key)
            ));
        }
    }
    let keys = &KEYS[6..];
    let mut given: [Option<String>; 5] = Default::default();
    for (g, key) in given.iter_mut().zip(keys) {
        *g = s.text(sys, key)?;
    }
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
    Ok(System {
        name: s.text(sys, "Name")?.unwrap_or_else(|| "fis".into()),
        kind,
        n_inputs: count_of(s, "NumInputs", "Input")?,
        n_outputs: count_of(s, "NumOutputs", "Output")?,
        n_rules: s.count(sys, "System", "NumRules")?,
        methods,
        warnings,
    })
}
