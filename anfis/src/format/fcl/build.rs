//! FCL's blocks as MATLAB's parts: point lists as MATLAB shapes, each declared variable
//! from its block, one defuzzification and FCL's operator names as MATLAB's methods.

use std::path::Path;

use super::blocks::{Decls, Setting, Shape, Var};
use crate::error::{clip, Error, Result};
use crate::fis::{Consequent, Defuzz, FisType, Input, InputMf, Mf, MfKind, Output, OutputMf};
use crate::format::terms::{parse_methods, unique_terms, Methods};

/// A point list as a MATLAB shape on the variable's range.
fn shape_of(path: &Path, line: usize, pts: &[(f64, f64)], r: [f64; 2]) -> Result<Mf> {
    let ys: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
    if xs.windows(2).any(|w| w[0] > w[1]) {
        return Err(Error::file(
            path,
            Some(line),
            "the points' x must not decrease",
        ));
    }
    let (lo, hi) = (r[0].min(xs[0]), r[1].max(xs[xs.len() - 1]));
    let mf = |k, p: &[f64]| Ok(Mf::new(k, p));
    match ys.as_slice() {
        [0.0, 1.0, 0.0] => mf(MfKind::Tri, &xs),
        [0.0, 1.0, 1.0, 0.0] => mf(MfKind::Trap, &xs),
        [1.0, 0.0] => mf(MfKind::Trap, &[lo, lo, xs[0], xs[1]]),
        [1.0, 1.0, 0.0] => mf(MfKind::Trap, &[lo, lo, xs[1], xs[2]]),
        [0.0, 1.0] => mf(MfKind::Trap, &[xs[0], xs[1], hi, hi]),
        [0.0, 1.0, 1.0] => mf(MfKind::Trap, &[xs[0], xs[1], hi, hi]),
        _ => Err(Error::file(
            path,
            Some(line),
            "this point list is not a MATLAB shape (a triangle, a trapezoid or a shoulder with heights 0 and 1); MATLAB has no piecewise-linear membership function",
        )),
    }
}

fn points_span(v: &Var) -> Option<[f64; 2]> {
    let xs: Vec<f64> = v
        .terms
        .iter()
        .flat_map(|(_, _, s)| match s {
            Shape::Points(p) => p.iter().map(|q| q.0).collect(),
            Shape::Singleton(x) => vec![*x],
            Shape::Named(..) => vec![],
        })
        .collect();
    let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo <= hi).then_some([lo, hi])
}

/// A variable's range: its `RANGE`, or else the span of its terms' points.
fn var_range(path: &Path, v: &Var) -> Result<[f64; 2]> {
    v.range.or_else(|| points_span(v)).ok_or_else(|| {
        Error::file(
            path,
            Some(v.line),
            format!(
                "`{}` needs RANGE := (lo .. hi); (its terms have no points to take it from)",
                clip(&v.name)
            ),
        )
    })
}

/// Takes the block of the declared variable `n` out of `blocks`.
fn take(path: &Path, blocks: &mut Vec<Var>, n: &str, l: usize, what: &str) -> Result<Var> {
    let k = blocks
        .iter()
        .position(|b| b.name == n)
        .ok_or_else(|| Error::file(path, Some(l), format!("`{}` has no {what} block", clip(n))))?;
    Ok(blocks.remove(k))
}

/// Every declared input, from its `FUZZIFY` block.
pub(super) fn inputs(path: &Path, d: &mut Decls) -> Result<Vec<Input>> {
    let mut inputs = Vec::new();
    for (l, n) in &d.inputs {
        let v = take(path, &mut d.fuzzify, n, *l, "FUZZIFY")?;
        unique_terms(
            path,
            n,
            v.terms.iter().map(|(tl, tn, _)| (*tl, tn.as_str())),
        )?;
        let r = var_range(path, &v)?;
        let mut mfs = Vec::new();
        for (tl, tn, s) in &v.terms {
            let mf = match s {
                Shape::Points(pts) => shape_of(path, *tl, pts, r)?,
                Shape::Named(k, q) => Mf::new(*k, q),
                Shape::Singleton(_) => {
                    return Err(Error::file(
                        path,
                        Some(*tl),
                        "a singleton input term has no MATLAB membership function",
                    ))
                }
            };
            mfs.push(InputMf {
                name: tn.clone(),
                mf,
            });
        }
        inputs.push(Input {
            name: n.clone(),
            range: r,
            mfs,
        });
    }
    Ok(inputs)
}

/// The outputs, from their `DEFUZZIFY` blocks.
pub(super) struct Outputs {
    pub(super) outputs: Vec<Output>,
    /// Each output's `METHOD` with its line.
    pub(super) methods: Vec<(usize, String)>,
    /// What was read and not applied.
    pub(super) warnings: Vec<String>,
}

/// Every declared output, from its `DEFUZZIFY` block: singletons make a Sugeno system
/// (`COGS`), point lists and shapes a Mamdani one.
pub(super) fn outputs(path: &Path, d: &mut Decls) -> Result<Outputs> {
    let mut o = Outputs {
        outputs: Vec::new(),
        methods: Vec::new(),
        warnings: Vec::new(),
    };
    let mut singletons = None;
    for (l, n) in &d.outputs {
        let v = take(path, &mut d.defuzzify, n, *l, "DEFUZZIFY")?;
        unique_terms(
            path,
            n,
            v.terms.iter().map(|(tl, tn, _)| (*tl, tn.as_str())),
        )?;
        let r = var_range(path, &v)?;
        let m = v.method.clone().ok_or_else(|| {
            Error::file(path, Some(v.line), format!("`{}` has no METHOD", clip(n)))
        })?;
        let cogs = m.1 == "COGS";
        if *singletons.get_or_insert(cogs) != cogs {
            return Err(Error::file(path, Some(m.0), "COGS (singletons, Sugeno) on some outputs and not others: a MATLAB system is one type"));
        }
        if let Some((dl, Some(dv))) = v.default {
            if dv != 0.5 * (r[0] + r[1]) {
                o.warnings.push(format!(
                    "{}:{dl}: DEFAULT := {dv} is not applied: where no rule fires, anfis (as MATLAB) gives the middle of the range, {}",
                    path.display(),
                    0.5 * (r[0] + r[1])
                ));
            }
        }
        o.methods.push(m);
        let mut mfs = Vec::new();
        for (tl, tn, s) in &v.terms {
            mfs.push(OutputMf {
                name: tn.clone(),
                consequent: consequent(path, *tl, s, cogs, r)?,
            });
        }
        o.outputs.push(Output {
            name: n.clone(),
            range: r,
            mfs,
        });
    }
    if let Some(v) = d.fuzzify.first().or(d.defuzzify.first()) {
        return Err(Error::file(
            path,
            Some(v.line),
            format!(
                "`{}` is not declared in VAR_INPUT or VAR_OUTPUT",
                clip(&v.name)
            ),
        ));
    }
    Ok(o)
}

fn consequent(path: &Path, l: usize, s: &Shape, cogs: bool, r: [f64; 2]) -> Result<Consequent> {
    Ok(match (s, cogs) {
        (Shape::Singleton(x), true) => Consequent::Constant(*x),
        (_, true) => {
            return Err(Error::file(
                path,
                Some(l),
                "COGS defuzzifies singletons: this term is not one",
            ))
        }
        (Shape::Points(pts), false) => Consequent::Set(shape_of(path, l, pts, r)?),
        (Shape::Named(k, q), false) => Consequent::Set(Mf::new(*k, q)),
        (Shape::Singleton(_), false) => {
            return Err(Error::file(
                path,
                Some(l),
                "a singleton output term needs METHOD : COGS (a Sugeno system)",
            ))
        }
    })
}

/// The system's type and defuzzification from its outputs' one `METHOD`.
pub(super) fn defuzz(path: &Path, o: &Outputs) -> Result<(FisType, Defuzz)> {
    let Some(first) = o.methods.first().cloned() else {
        return Err(Error::file(path, None, "no output variable"));
    };
    if let Some(m) = o.methods.iter().find(|m| m.1 != first.1) {
        return Err(Error::file(
            path,
            Some(m.0),
            format!(
                "METHOD {} differs from {} on line {}: a MATLAB system has one defuzzification",
                m.1, first.1, first.0
            ),
        ));
    }
    let kind = if first.1 == "COGS" {
        FisType::Sugeno
    } else {
        FisType::Mamdani
    };
    let outputs = &o.outputs;
    let crosses = outputs.iter().any(|o| o.range[0] < 0.0 && o.range[1] > 0.0);
    let non_negative = outputs.iter().all(|o| o.range[0] >= 0.0);
    let one_side = non_negative || outputs.iter().all(|o| o.range[1] <= 0.0);
    let defuzz = match first.1.as_str() {
        "COGS" => Defuzz::WtAver,
        "COG" => Defuzz::Centroid,
        "COA" => Defuzz::Bisector,
        "MM" => Defuzz::Mom,
        "LM" | "RM" if crosses || outputs.len() > 1 && !one_side => {
            return Err(Error::file(path, Some(first.0), format!("METHOD {}: the left/right-most maximum is MATLAB's som/lom (by magnitude) only on a range that does not cross 0", first.1)))
        }
        "LM" if non_negative => Defuzz::Som,
        "LM" => Defuzz::Lom,
        "RM" if non_negative => Defuzz::Lom,
        "RM" => Defuzz::Som,
        other => return Err(Error::file(path, Some(first.0), format!("METHOD {}: not supported (COG, COGS, COA, MM, LM, RM)", clip(other)))),
    };
    Ok((kind, defuzz))
}

/// FCL's name of a MATLAB method, or an error naming the line.
fn matlab(
    path: &Path,
    v: &Setting,
    what: &str,
    table: &[(&str, &'static str)],
) -> Result<Option<&'static str>> {
    let Some((l, s)) = v else {
        return Ok(None);
    };
    table
        .iter()
        .find(|(n, _)| n == s)
        .map(|(_, m)| Some(*m))
        .ok_or_else(|| {
            Error::file(
                path,
                Some(*l),
                format!(
                    "{what} : {}: no MATLAB equivalent ({})",
                    clip(s),
                    table.iter().map(|t| t.0).collect::<Vec<_>>().join(", ")
                ),
            )
        })
}

/// The `RULEBLOCK` settings AND, OR, ACT, ACCU as MATLAB's methods; the rest is MATLAB's
/// own parsing and defaults ([`parse_methods`]).
pub(super) fn methods(path: &Path, kind: FisType, s: &[Setting; 4]) -> Result<Methods> {
    let given = [
        matlab(path, &s[0], "AND", &[("MIN", "min"), ("PROD", "prod")])?,
        matlab(
            path,
            &s[1],
            "OR",
            &[("MAX", "max"), ("ASUM", "probor"), ("PROBOR", "probor")],
        )?,
        matlab(path, &s[2], "ACT", &[("MIN", "min"), ("PROD", "prod")])?,
        matlab(
            path,
            &s[3],
            "ACCU",
            &[("MAX", "max"), ("PROBOR", "probor"), ("SUM", "sum")],
        )?,
        None,
    ];
    parse_methods(kind, given)
        .map_err(|(key, msg)| Error::file(path, None, format!("{key}: {msg}")))
}
