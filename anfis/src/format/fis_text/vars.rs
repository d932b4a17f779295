//! `[InputI]` and `[OutputJ]` sections: name, range, `NumMFs` and the `MFj` lines in order.

use super::sections::{mf_parts, numbers, Section, Sections};
use crate::error::{Error, Result};
use crate::fis::{FisType, Input, InputMf, Output, OutputMf};
use crate::format::terms::{make_consequent, make_mf};

/// A variable section's name, range and section (its MF lines checked for count and order).
fn variable<'s>(s: &'s Sections, sname: &str) -> Result<(String, [f64; 2], &'s Section)> {
    let path = s.path;
    let sec = s.get(sname)?;
    let vname = s.text(sec, "Name")?.unwrap_or_else(|| sname.to_lowercase());
    let (rl, rv) = s.value(sec, sname, "Range")?;
    let r = numbers(path, rl, &rv)?;
    if r.len() != 2 || r[0] > r[1] {
        return Err(Error::file(
            path,
            Some(rl),
            "Range must be [lo hi] with lo <= hi",
        ));
    }
    let nmf = s.count(sec, sname, "NumMFs")?;
    if sec.mfs.len() != nmf {
        return Err(Error::file(
            path,
            Some(sec.line),
            format!(
                "[{sname}] says NumMFs={nmf} but lists {} MF lines",
                sec.mfs.len()
            ),
        ));
    }
    for (k, (line, j, _)) in sec.mfs.iter().enumerate() {
        if *j != k + 1 {
            return Err(Error::file(
                path,
                Some(*line),
                format!("expected MF{}, found MF{j}", k + 1),
            ));
        }
    }
    Ok((vname, [r[0], r[1]], sec))
}

/// `'name':'type',[params]` of an MF line.
fn mf_line(s: &Sections, line: usize, v: &str) -> Result<(String, String, Vec<f64>)> {
    let (n, t, params) = mf_parts(s.path, line, v)?;
    Ok((n, t, numbers(s.path, line, &params)?))
}

/// `[Input1]` … `[Input<n>]`.
pub(super) fn inputs(s: &Sections, n: usize) -> Result<Vec<Input>> {
    let mut inputs = Vec::with_capacity(n);
    for i in 1..=n {
        let (name, range, sec) = variable(s, &format!("Input{i}"))?;
        let mut mfs = Vec::with_capacity(sec.mfs.len());
        for (line, _, v) in &sec.mfs {
            let (mname, ty, params) = mf_line(s, *line, v)?;
            let mf = make_mf(&ty, &params).map_err(|m| Error::file(s.path, Some(*line), m))?;
            mfs.push(InputMf { name: mname, mf });
        }
        inputs.push(Input { name, range, mfs });
    }
    Ok(inputs)
}

/// `[Output1]` … `[Output<n>]` of a system of `kind` with `n_in` inputs.
pub(super) fn outputs(s: &Sections, n: usize, kind: FisType, n_in: usize) -> Result<Vec<Output>> {
    let mut outputs = Vec::with_capacity(n);
    for o in 1..=n {
        let (name, range, sec) = variable(s, &format!("Output{o}"))?;
        let mut mfs = Vec::with_capacity(sec.mfs.len());
        for (line, _, v) in &sec.mfs {
            let (mname, ty, params) = mf_line(s, *line, v)?;
            let consequent = make_consequent(kind, &ty, &params, n_in)
                .map_err(|m| Error::file(s.path, Some(*line), m))?;
            mfs.push(OutputMf {
                name: mname,
                consequent,
            });
        }
        outputs.push(Output { name, range, mfs });
    }
    Ok(outputs)
}
