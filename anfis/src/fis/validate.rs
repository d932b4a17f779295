//! The invariants of a [`Fis`], checked once where a system is built or read: sizes within
//! [`super::limits`], names printable and unique where they are looked up by name, every
//! range and parameter finite, consequents of the kind the type needs, rule indices in
//! range. Errors name the offending part (`input 2 MF 3`, `rule 7`).

use super::limits::{MAX_INPUTS, MAX_MFS, MAX_OUTPUTS, MAX_RULES, MAX_SAMPLE_POINTS};
use super::types::{Consequent, Fis, FisType, Input, Output, Rule};
use crate::error::{clip, Error, Result};
use crate::label::check_label;

impl Fis {
    /// Re-checks every invariant (used after training steps and by [`Fis::check`]).
    pub fn validate(&self) -> Result<()> {
        check_sizes(self)?;
        check_methods(self)?;
        for (at, name) in self.labels() {
            check_label(&at, name)?;
        }
        check_names(self)?;
        for (i, inp) in self.inputs.iter().enumerate() {
            check_input(i, inp)?;
        }
        for (o, out) in self.outputs.iter().enumerate() {
            check_output(o, out, self.kind, self.inputs.len())?;
        }
        for (r, rule) in self.rules.iter().enumerate() {
            check_rule(self, r, rule)?;
        }
        Ok(())
    }
}

fn at_most(at: String, what: &str, n: usize, hi: usize) -> Result<()> {
    if n > hi {
        return Err(Error::at(
            at,
            format!("{n} {what}: at most {hi} are supported"),
        ));
    }
    Ok(())
}

fn check_sizes(f: &Fis) -> Result<()> {
    if f.inputs.is_empty() {
        return Err(Error::at("inputs", "a system needs at least one input"));
    }
    at_most("inputs".into(), "inputs", f.inputs.len(), MAX_INPUTS)?;
    if f.outputs.is_empty() {
        return Err(Error::at("outputs", "a system needs at least one output"));
    }
    at_most("outputs".into(), "outputs", f.outputs.len(), MAX_OUTPUTS)?;
    if f.rules.is_empty() {
        return Err(Error::at(
            "rules",
            "a system needs at least one rule (with none it outputs a constant)",
        ));
    }
    at_most("rules".into(), "rules", f.rules.len(), MAX_RULES)?;
    for (i, inp) in f.inputs.iter().enumerate() {
        let at = format!("input {}", i + 1);
        at_most(at, "MFs per input", inp.mfs.len(), MAX_MFS)?;
    }
    for (o, out) in f.outputs.iter().enumerate() {
        at_most(format!("output {}", o + 1), "MFs", out.mfs.len(), MAX_MFS)?;
    }
    Ok(())
}

fn check_methods(f: &Fis) -> Result<()> {
    let sugeno = f.kind == FisType::Sugeno;
    if sugeno != f.defuzz.is_sugeno() {
        return Err(Error::at(
            "defuzz_method",
            if sugeno {
                "a Sugeno system is defuzzified by wtaver or wtsum"
            } else {
                "a Mamdani system is defuzzified by centroid, bisector, mom, som or lom"
            },
        ));
    }
    if !(2..=MAX_SAMPLE_POINTS).contains(&f.num_sample_points) {
        return Err(Error::at(
            "num_sample_points",
            format!(
                "{} must be between 2 and {MAX_SAMPLE_POINTS}",
                f.num_sample_points
            ),
        ));
    }
    Ok(())
}

/// The first repeated name of `names`, as (index, index of its first use).
fn repeated<'a>(names: impl Iterator<Item = &'a str>) -> Option<(usize, usize, &'a str)> {
    let mut seen = std::collections::HashMap::new();
    for (j, n) in names.enumerate() {
        if let Some(&k) = seen.get(n) {
            return Some((j, k, n));
        }
        seen.insert(n, j);
    }
    None
}

/// `Err` naming the later of two equal names in `names` (`at` gives its place).
fn unique(what: &str, at: &dyn Fn(usize) -> String, names: Vec<&str>) -> Result<()> {
    match repeated(names.into_iter()) {
        Some((j, k, n)) => Err(Error::at(
            at(j),
            format!(
                "`{}` is also the name of {what} {}: names must be unique",
                clip(n),
                k + 1
            ),
        )),
        None => Ok(()),
    }
}

/// Data columns are matched to inputs, and eval's columns named after outputs, by name:
/// a repeated variable name would resolve silently to one of them. (MF names: see
/// [`Fis::check_unique_mf_names`].)
fn check_names(f: &Fis) -> Result<()> {
    let input_at = |j: usize| format!("input {} name", j + 1);
    unique(
        "input",
        &input_at,
        f.inputs.iter().map(|i| i.name.as_str()).collect(),
    )?;
    let output_at = |j: usize| format!("output {} name", j + 1);
    unique(
        "output",
        &output_at,
        f.outputs.iter().map(|o| o.name.as_str()).collect(),
    )?;
    Ok(())
}

impl Fis {
    /// Checks that no variable has two MFs of one name. Not an invariant of a system:
    /// `.fis` and model JSON rules refer to MFs by index, so MATLAB ships files with
    /// repeated MF names (`juggler.fis`); but FLL and FCL rules name MFs, so their readers
    /// and writers require this.
    pub fn check_unique_mf_names(&self) -> Result<()> {
        let f = self;
        for (i, inp) in f.inputs.iter().enumerate() {
            let at = |j: usize| format!("input {} MF {} name", i + 1, j + 1);
            let what = format!("input {} MF", i + 1);
            unique(
                &what,
                &at,
                inp.mfs.iter().map(|m| m.name.as_str()).collect(),
            )?;
        }
        for (o, out) in f.outputs.iter().enumerate() {
            let at = |j: usize| format!("output {} MF {} name", o + 1, j + 1);
            let what = format!("output {} MF", o + 1);
            unique(
                &what,
                &at,
                out.mfs.iter().map(|m| m.name.as_str()).collect(),
            )?;
        }
        Ok(())
    }
}

fn finite_range(at: &str, r: [f64; 2]) -> Result<()> {
    if !(r[0].is_finite() && r[1].is_finite() && r[0] <= r[1]) {
        return Err(Error::at(at, "range must be finite with lo <= hi"));
    }
    Ok(())
}

fn check_input(i: usize, inp: &Input) -> Result<()> {
    let at = format!("input {} (`{}`)", i + 1, clip(&inp.name));
    finite_range(&at, inp.range)?;
    for (j, m) in inp.mfs.iter().enumerate() {
        if let Some(why) = m.mf.invalid() {
            return Err(Error::at(
                format!("{at} MF {} (`{}`)", j + 1, clip(&m.name)),
                why,
            ));
        }
    }
    Ok(())
}

fn check_output(o: usize, out: &Output, kind: FisType, n_inputs: usize) -> Result<()> {
    let oat = format!("output {} (`{}`)", o + 1, clip(&out.name));
    finite_range(&oat, out.range)?;
    for (j, mf) in out.mfs.iter().enumerate() {
        let at = format!("{oat} MF {} (`{}`)", j + 1, clip(&mf.name));
        check_consequent(&mf.consequent, kind, n_inputs).map_err(|why| Error::at(at, why))?;
    }
    Ok(())
}

fn check_consequent(c: &Consequent, kind: FisType, n: usize) -> std::result::Result<(), String> {
    match (c, kind) {
        (Consequent::Linear(p), FisType::Sugeno) if p.len() != n + 1 => Err(format!(
            "linear consequent needs {} parameters (one per input and a constant), got {}",
            n + 1,
            p.len()
        )),
        (Consequent::Linear(p), FisType::Sugeno) if p.iter().any(|v| !v.is_finite()) => {
            Err("parameters must be finite".into())
        }
        (Consequent::Constant(c), FisType::Sugeno) if !c.is_finite() => {
            Err("parameter must be finite".into())
        }
        (Consequent::Linear(_) | Consequent::Constant(_), FisType::Sugeno) => Ok(()),
        (Consequent::Set(m), FisType::Mamdani) => m.invalid().map_or(Ok(()), Err),
        (Consequent::Set(m), FisType::Sugeno) => Err(format!(
            "a Sugeno output MF is linear or constant, not {}",
            m.kind.name()
        )),
        (c, FisType::Mamdani) => Err(format!(
            "a Mamdani output MF is a membership function (trimf, gaussmf, …), not {}",
            c.type_name()
        )),
    }
}

fn check_rule(f: &Fis, r: usize, rule: &Rule) -> Result<()> {
    let at = || format!("rule {}", r + 1);
    let (n, m) = (f.inputs.len(), f.outputs.len());
    if rule.antecedent.len() != n {
        return Err(Error::at(
            at(),
            format!(
                "needs {n} antecedent indices, got {}",
                rule.antecedent.len()
            ),
        ));
    }
    for (i, &a) in rule.antecedent.iter().enumerate() {
        let k = f.inputs[i].mfs.len();
        if a.unsigned_abs() as usize > k {
            return Err(Error::at(
                at(),
                format!("input {} MF index {a} out of range 0..={k}", i + 1),
            ));
        }
    }
    if rule.consequents.len() != m {
        return Err(Error::at(
            at(),
            format!(
                "needs {m} consequent indices (one per output), got {}",
                rule.consequents.len()
            ),
        ));
    }
    for (o, &c) in rule.consequents.iter().enumerate() {
        let k = f.outputs[o].mfs.len();
        if c.unsigned_abs() as usize > k {
            return Err(Error::at(
                at(),
                format!("output {} MF index {c} out of range 0..={k}", o + 1),
            ));
        }
        if c < 0 && f.kind == FisType::Sugeno {
            return Err(Error::at(
                at(),
                format!("output {} MF index {c}: a Sugeno consequent cannot be negated (NOT applies to Mamdani sets)", o + 1),
            ));
        }
    }
    if !(0.0..=1.0).contains(&rule.weight) {
        return Err(Error::at(
            at(),
            format!("weight {} must be in [0, 1]", rule.weight),
        ));
    }
    Ok(())
}
