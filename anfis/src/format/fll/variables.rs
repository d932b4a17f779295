//! FLL's `InputVariable` and `OutputVariable` blocks as MATLAB's inputs and outputs.

use std::path::Path;

use super::lines::{Block, Prop};
use super::term::term;
use crate::error::{clip, Error, Result};
use crate::fis::{Consequent, Input, InputMf, Output, OutputMf};

/// The variables of a file, with the system-wide settings their blocks carry.
#[derive(Default)]
pub(super) struct Variables {
    pub(super) inputs: Vec<Input>,
    pub(super) outputs: Vec<Output>,
    /// Each output's `defuzzifier` with its line.
    pub(super) defuzzifiers: Vec<(usize, String)>,
    /// Each output's `aggregation` with its line.
    pub(super) aggregations: Vec<(usize, String)>,
    /// What was read and not applied.
    pub(super) warnings: Vec<String>,
}

fn range(path: &Path, p: &Prop) -> Result<[f64; 2]> {
    let w: Vec<&str> = p.value.split_whitespace().collect();
    let v = super::lines::numbers(path, p.line, &w)?;
    if v.len() != 2 || v[0] > v[1] {
        return Err(Error::file(
            path,
            Some(p.line),
            "range must be `lo hi` with lo <= hi",
        ));
    }
    Ok([v[0], v[1]])
}

/// Refuses a value of `p` other than those in `ok`, saying `why`.
pub(super) fn require(path: &Path, p: &Prop, ok: &[&str], why: &str) -> Result<()> {
    if ok.contains(&p.value.as_str()) {
        Ok(())
    } else {
        Err(Error::file(
            path,
            Some(p.line),
            format!("{}: `{}` {why}", p.key, clip(&p.value)),
        ))
    }
}

/// Adds the variable of block `b` (an `InputVariable` or `OutputVariable`) to `v`.
pub(super) fn variable(path: &Path, b: &Block, n_inputs: usize, v: &mut Variables) -> Result<()> {
    let is_in = b.kind == "InputVariable";
    let mut r = None;
    let mut terms = Vec::new();
    for p in &b.props {
        match p.key.as_str() {
            "description" => {}
            "enabled" => require(
                path,
                p,
                &["true"],
                "(a disabled variable has no MATLAB equivalent)",
            )?,
            "range" => r = Some(range(path, p)?),
            "lock-range" => require(
                path,
                p,
                &["false"],
                "(locking clamps values to the range, which a MATLAB system does not do)",
            )?,
            "term" => terms.push((p.line, term(path, p.line, &p.value, n_inputs)?)),
            "aggregation" if !is_in => v.aggregations.push((p.line, p.value.clone())),
            "defuzzifier" if !is_in => v.defuzzifiers.push((p.line, p.value.clone())),
            "default" | "lock-previous" | "lock-valid" if !is_in => {
                if !(p.value == "nan" || p.value == "false") {
                    v.warnings.push(format!(
                        "{}:{}: {}: {} is not applied: where no rule fires, anfis (as MATLAB) gives the middle of the output range",
                        path.display(),
                        p.line,
                        p.key,
                        clip(&p.value)
                    ));
                }
            }
            other => {
                return Err(Error::file(
                    path,
                    Some(p.line),
                    format!("unknown {} property `{}`", b.kind, clip(other)),
                ))
            }
        }
    }
    let names = terms.iter().map(|(l, (n, _))| (*l, n.as_str()));
    crate::format::terms::unique_terms(path, &b.name, names)?;
    let range = r.ok_or_else(|| {
        Error::file(
            path,
            Some(b.line),
            format!("{} `{}` has no range", b.kind, clip(&b.name)),
        )
    })?;
    let name = b.name.clone();
    if !is_in {
        let mfs = terms
            .into_iter()
            .map(|(_, (n, c))| OutputMf {
                name: n,
                consequent: c,
            })
            .collect();
        v.outputs.push(Output { name, range, mfs });
        return Ok(());
    }
    let mut mfs = Vec::new();
    for (line, (n, c)) in terms {
        let Consequent::Set(mf) = c else {
            return Err(Error::file(
                path,
                Some(line),
                "an input term is a membership function, not Constant or Linear",
            ));
        };
        mfs.push(InputMf { name: n, mf });
    }
    v.inputs.push(Input { name, range, mfs });
    Ok(())
}
