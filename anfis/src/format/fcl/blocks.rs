//! FCL's blocks as written: the variable declarations, each `FUZZIFY`/`DEFUZZIFY` block
//! with its terms and properties, and the one `RULEBLOCK` with its settings and rules
//! (kept as tokens). A property given twice in one block is refused with both lines, as
//! `.fis` refuses a repeated key: the last would otherwise silently win.

use super::lex::{show, Tok, P};
use crate::error::{clip, Error, Result};
use crate::fis::MfKind;

/// A term as written.
pub(super) enum Shape {
    /// `(x, μ) …`.
    Points(Vec<(f64, f64)>),
    /// A number (a singleton, for COGS).
    Singleton(f64),
    /// jFuzzyLogic's named shapes, parameters in MATLAB's order.
    Named(MfKind, Vec<f64>),
}

/// A `FUZZIFY` or `DEFUZZIFY` block.
pub(super) struct Var {
    pub(super) line: usize,
    pub(super) name: String,
    pub(super) terms: Vec<(usize, String, Shape)>,
    pub(super) range: Option<[f64; 2]>,
    pub(super) method: Option<(usize, String)>,
    pub(super) default: Option<(usize, Option<f64>)>,
}

/// A `RULEBLOCK` setting (`AND : MIN;`): its line and value.
pub(super) type Setting = Option<(usize, String)>;

/// Everything a function block declares, in the order written.
#[derive(Default)]
pub(super) struct Decls {
    pub(super) name: String,
    pub(super) inputs: Vec<(usize, String)>,
    pub(super) outputs: Vec<(usize, String)>,
    pub(super) fuzzify: Vec<Var>,
    pub(super) defuzzify: Vec<Var>,
    /// AND, OR, ACT, ACCU.
    pub(super) settings: [Setting; 4],
    pub(super) rules: Vec<(usize, Vec<Tok>)>,
}

/// `FUNCTION_BLOCK name … END_FUNCTION_BLOCK`.
pub(super) fn function_block(p: &mut P) -> Result<Decls> {
    p.keyword("FUNCTION_BLOCK")?;
    let mut d = Decls {
        name: p.word()?,
        ..Decls::default()
    };
    let mut blocks = 0;
    loop {
        if p.is_word("END_FUNCTION_BLOCK") {
            return Ok(d);
        } else if p.is_word("VAR_INPUT") {
            declarations(p, &mut d.inputs)?;
        } else if p.is_word("VAR_OUTPUT") {
            declarations(p, &mut d.outputs)?;
        } else if p.is_word("FUZZIFY") {
            d.fuzzify.push(var_block(p, "END_FUZZIFY")?);
        } else if p.is_word("DEFUZZIFY") {
            d.defuzzify.push(var_block(p, "END_DEFUZZIFY")?);
        } else if p.is_word("RULEBLOCK") {
            blocks += 1;
            if blocks > 1 {
                return Err(p.err("a second RULEBLOCK: a MATLAB system has one rule set"));
            }
            rule_block(p, &mut d)?;
        } else {
            let found = p.peek().map_or("the end of the file".to_string(), show);
            return Err(p.err(format!("unexpected {found} (expected VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK)")));
        }
    }
}

/// `VAR_INPUT|VAR_OUTPUT name : REAL; … END_VAR`.
fn declarations(p: &mut P, into: &mut Vec<(usize, String)>) -> Result<()> {
    p.at += 1;
    while !p.is_word("END_VAR") {
        let l = p.line();
        let n = p.word()?;
        p.sym(":")?;
        let ty = p.word()?;
        if !ty.eq_ignore_ascii_case("REAL") {
            return Err(p.err(format!("`{}` is {ty}: fuzzy variables are REAL", clip(&n))));
        }
        p.sym(";")?;
        into.push((l, n));
    }
    p.at += 1;
    Ok(())
}

/// Refuses a property given a second time (on `line`) in one block.
fn once<T>(p: &P, line: usize, slot: &Option<(usize, T)>, what: &str) -> Result<()> {
    match slot {
        Some((first, _)) => Err(Error::file(
            p.path,
            Some(line),
            format!("{what} given a second time (first on line {first}): a property is given once"),
        )),
        None => Ok(()),
    }
}

/// `RULEBLOCK name` settings and rules `END_RULEBLOCK`.
fn rule_block(p: &mut P, d: &mut Decls) -> Result<()> {
    p.at += 1;
    p.word()?;
    while !p.is_word("END_RULEBLOCK") {
        let l = p.line();
        let key = p.word()?.to_ascii_uppercase();
        if key == "RULE" {
            // RULE n : IF … ;
            let mut words = Vec::new();
            loop {
                match p.next()? {
                    Tok::Sym(";") => break,
                    t => words.push(t),
                }
            }
            d.rules.push((l, words));
            continue;
        }
        let Some(k) = ["AND", "OR", "ACT", "ACCU"].iter().position(|s| *s == key) else {
            return Err(Error::file(
                p.path,
                Some(l),
                format!("unknown RULEBLOCK setting `{}`", clip(&key)),
            ));
        };
        once(p, l, &d.settings[k], &key)?;
        p.sym(":")?;
        let v = p.word()?.to_ascii_uppercase();
        p.sym(";")?;
        d.settings[k] = Some((l, v));
    }
    p.at += 1;
    Ok(())
}

/// `TERM name := (x, μ) … | number | shape params…;`.
fn term(p: &mut P) -> Result<(usize, String, Shape)> {
    let line = p.line();
    p.keyword("TERM")?;
    let name = p.word()?;
    p.sym(":=")?;
    let shape = if p.is_sym("(") {
        let mut pts = Vec::new();
        while p.is_sym("(") {
            p.sym("(")?;
            let x = p.num()?;
            p.sym(",")?;
            let y = p.num()?;
            p.sym(")")?;
            pts.push((x, y));
        }
        Shape::Points(pts)
    } else if let Some(Tok::Num(_)) = p.peek() {
        Shape::Singleton(p.num()?)
    } else {
        named_shape(p)?
    };
    p.sym(";")?;
    Ok((line, name, shape))
}

/// jFuzzyLogic's `trian`, `trape`, `gauss mean σ`, `gbell a b c`, `sigm gain centre`.
fn named_shape(p: &mut P) -> Result<Shape> {
    let f = p.word()?;
    let (kind, n, order): (MfKind, usize, &[usize]) = match f.to_ascii_lowercase().as_str() {
        "trian" => (MfKind::Tri, 3, &[0, 1, 2]),
        "trape" => (MfKind::Trap, 4, &[0, 1, 2, 3]),
        // gauss mean σ → gaussmf [σ mean]; sigm gain centre → sigmf [gain centre].
        "gauss" => (MfKind::Gauss, 2, &[1, 0]),
        "gbell" => (MfKind::GBell, 3, &[0, 1, 2]),
        "sigm" => (MfKind::Sig, 2, &[0, 1]),
        _ => {
            return Err(p.err(format!(
                "membership function `{}` has no MATLAB equivalent (point lists, trian, trape, gauss, gbell, sigm)",
                clip(&f)
            )))
        }
    };
    let mut v = Vec::with_capacity(n);
    for _ in 0..n {
        v.push(p.num()?);
    }
    Ok(Shape::Named(kind, order.iter().map(|&k| v[k]).collect()))
}

/// `RANGE := (lo .. hi);`.
fn range(p: &mut P) -> Result<[f64; 2]> {
    p.keyword("RANGE")?;
    p.sym(":=")?;
    p.sym("(")?;
    let lo = p.num()?;
    p.sym("..")?;
    let hi = p.num()?;
    p.sym(")")?;
    p.sym(";")?;
    if lo > hi {
        return Err(p.err("RANGE must be (lo .. hi) with lo <= hi"));
    }
    Ok([lo, hi])
}

/// `FUZZIFY|DEFUZZIFY name` terms and properties `end`.
fn var_block(p: &mut P, end: &str) -> Result<Var> {
    let line = p.line();
    p.at += 1;
    let name = p.word()?;
    let mut v = Var {
        line,
        name,
        terms: Vec::new(),
        range: None,
        method: None,
        default: None,
    };
    let mut range_line: Option<(usize, ())> = None;
    let outputs = end == "END_DEFUZZIFY";
    loop {
        let l = p.line();
        if p.is_word(end) {
            p.at += 1;
            return Ok(v);
        } else if p.is_word("TERM") {
            v.terms.push(term(p)?);
        } else if p.is_word("RANGE") {
            once(p, l, &range_line, "RANGE")?;
            range_line = Some((l, ()));
            v.range = Some(range(p)?);
        } else if outputs && p.is_word("METHOD") {
            once(p, l, &v.method, "METHOD")?;
            p.at += 1;
            p.sym(":")?;
            v.method = Some((l, p.word()?.to_ascii_uppercase()));
            p.sym(";")?;
        } else if outputs && p.is_word("DEFAULT") {
            once(p, l, &v.default, "DEFAULT")?;
            p.at += 1;
            p.sym(":=")?;
            let d = if p.is_word("NC") {
                p.at += 1;
                None
            } else {
                Some(p.num()?)
            };
            v.default = Some((l, d));
            p.sym(";")?;
        } else {
            let found = p.peek().map_or("the end of the file".to_string(), show);
            return Err(p.err(format!(
                "unexpected {found} in the block of `{}`",
                clip(&v.name)
            )));
        }
    }
}
