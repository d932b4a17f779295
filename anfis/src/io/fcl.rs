//! IEC 61131-7 Fuzzy Control Language (FCL) import, for the systems MATLAB semantics can
//! hold, with an error naming the line for what they cannot.
//!
//! ```text
//! FUNCTION_BLOCK tipper
//! VAR_INPUT service : REAL; food : REAL; END_VAR
//! VAR_OUTPUT tip : REAL; END_VAR
//! FUZZIFY service
//!     TERM poor := (0, 1) (4, 0);
//!     TERM good := (1, 0) (4, 1) (6, 1) (9, 0);
//!     RANGE := (0 .. 10);
//! END_FUZZIFY
//! DEFUZZIFY tip
//!     TERM cheap := (0, 0) (5, 1) (10, 0);
//!     METHOD : COG;
//!     DEFAULT := 15;
//!     RANGE := (0 .. 30);
//! END_DEFUZZIFY
//! RULEBLOCK rules
//!     AND : MIN; OR : MAX; ACT : MIN; ACCU : MAX;
//!     RULE 1 : IF service IS poor OR food IS rancid THEN tip IS cheap;
//!     RULE 2 : IF service IS good AND food IS NOT rancid THEN tip IS average WITH 0.5;
//! END_RULEBLOCK
//! END_FUNCTION_BLOCK
//! ```
//!
//! Terms: the standard's point lists that are MATLAB shapes — (a,0)(b,1)(c,0) trimf,
//! (a,0)(b,1)(c,1)(d,0) trapmf, and the shoulders (a,1)(b,0), (a,0)(b,1) (with a flat top
//! point allowed), which FCL holds level beyond their ends and become trapezoids that
//! reach the range's ends; jFuzzyLogic's `trian`, `trape`, `gauss mean σ`, `gbell a b c`
//! and `sigm gain centre`; and singletons (numbers) on outputs defuzzified by `COGS`,
//! which make a Sugeno system. Methods: COG centroid, COA bisector, MM mom, LM/RM the
//! smallest/largest value of the maximum, which are MATLAB's som/lom (by magnitude) only on
//! a range that does not cross 0, COGS wtaver; AND MIN/PROD, OR MAX/ASUM (probor), ACT
//! MIN/PROD, ACCU MAX/PROBOR/SUM. `DEFAULT` is read and, unless it is the range's midpoint
//! (what MATLAB gives where no rule fires), reported as not applied. A variable's range is
//! its `RANGE`, or else the span of its terms' points.

use std::path::Path;

use super::terms::Vars;
use crate::error::{clip, Error, Result};
use crate::fis::{
    Connective, Consequent, Defuzz, Fis, FisType, Input, InputMf, Mf, MfKind, Output, OutputMf,
    Rule, DEFAULT_SAMPLE_POINTS,
};

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Word(String),
    Num(f64),
    Sym(&'static str),
}

fn lex(path: &Path, text: &str) -> Result<Vec<(usize, Tok)>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let (mut i, mut line) = (0usize, 1usize);
    while i < b.len() {
        let c = b[i];
        if c == b'\n' {
            line += 1;
            i += 1;
        } else if c.is_ascii_whitespace() {
            i += 1;
        } else if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"(*") || b[i..].starts_with(b"/*") {
            let close: &[u8] = if b[i + 1] == b'*' && b[i] == b'(' {
                b"*)"
            } else {
                b"*/"
            };
            let start = line;
            i += 2;
            while i < b.len() && !b[i..].starts_with(close) {
                if b[i] == b'\n' {
                    line += 1;
                }
                i += 1;
            }
            if i >= b.len() {
                return Err(Error::file(path, Some(start), "unterminated comment"));
            }
            i += 2;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let s = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push((line, Tok::Word(text[s..i].to_string())));
        } else if c.is_ascii_digit()
            || ((c == b'-' || c == b'+' || c == b'.')
                && i + 1 < b.len()
                && (b[i + 1].is_ascii_digit() || b[i + 1] == b'.'))
                && !b[i..].starts_with(b"..")
        {
            let s = i;
            if c == b'-' || c == b'+' {
                i += 1;
            }
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
            if i + 1 < b.len() && b[i] == b'.' && b[i + 1] != b'.' {
                i += 1;
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let save = i;
                i += 1;
                if i < b.len() && (b[i] == b'-' || b[i] == b'+') {
                    i += 1;
                }
                if i < b.len() && b[i].is_ascii_digit() {
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                } else {
                    i = save;
                }
            }
            let v: f64 = text[s..i].parse().map_err(|_| {
                Error::file(
                    path,
                    Some(line),
                    format!("`{}` is not a number", clip(&text[s..i])),
                )
            })?;
            if !v.is_finite() {
                return Err(Error::file(
                    path,
                    Some(line),
                    format!("`{}` is not finite", clip(&text[s..i])),
                ));
            }
            out.push((line, Tok::Num(v)));
        } else {
            let sym = [":=", "..", ":", ";", "(", ")", ","]
                .into_iter()
                .find(|s| b[i..].starts_with(s.as_bytes()));
            let Some(sym) = sym else {
                let ch = text[i..].chars().next().unwrap_or('?');
                return Err(Error::file(
                    path,
                    Some(line),
                    format!("unexpected `{}`", clip(&ch.to_string())),
                ));
            };
            out.push((line, Tok::Sym(sym)));
            i += sym.len();
        }
    }
    Ok(out)
}

struct P<'a> {
    path: &'a Path,
    toks: Vec<(usize, Tok)>,
    at: usize,
}

impl P<'_> {
    fn line(&self) -> usize {
        self.toks
            .get(self.at)
            .or(self.toks.last())
            .map_or(1, |t| t.0)
    }
    fn err(&self, m: impl Into<String>) -> Error {
        Error::file(self.path, Some(self.line()), m.into())
    }
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.at).map(|t| &t.1)
    }
    fn next(&mut self) -> Result<Tok> {
        let t =
            self.toks.get(self.at).map(|t| t.1.clone()).ok_or_else(|| {
                Error::file(self.path, Some(self.line()), "unexpected end of file")
            })?;
        self.at += 1;
        Ok(t)
    }
    fn is_word(&self, w: &str) -> bool {
        matches!(self.peek(), Some(Tok::Word(x)) if x.eq_ignore_ascii_case(w))
    }
    fn word(&mut self) -> Result<String> {
        match self.next()? {
            Tok::Word(w) => Ok(w),
            t => {
                self.at -= 1;
                Err(self.err(format!("expected a name, found {}", show(&t))))
            }
        }
    }
    fn keyword(&mut self, w: &str) -> Result<()> {
        if self.is_word(w) {
            self.at += 1;
            Ok(())
        } else {
            let found = self.peek().map_or("the end of the file".to_string(), show);
            Err(self.err(format!("expected {w}, found {found}")))
        }
    }
    fn sym(&mut self, s: &str) -> Result<()> {
        match self.peek() {
            Some(Tok::Sym(x)) if *x == s => {
                self.at += 1;
                Ok(())
            }
            other => {
                let found = other.map_or("the end of the file".to_string(), show);
                Err(self.err(format!("expected `{s}`, found {found}")))
            }
        }
    }
    fn is_sym(&self, s: &str) -> bool {
        matches!(self.peek(), Some(Tok::Sym(x)) if *x == s)
    }
    fn num(&mut self) -> Result<f64> {
        match self.next()? {
            Tok::Num(v) => Ok(v),
            t => {
                self.at -= 1;
                Err(self.err(format!("expected a number, found {}", show(&t))))
            }
        }
    }
}

fn show(t: &Tok) -> String {
    match t {
        Tok::Word(w) => format!("`{}`", clip(w)),
        Tok::Num(v) => format!("`{v}`"),
        Tok::Sym(s) => format!("`{s}`"),
    }
}

/// A term as written.
enum Shape {
    Points(Vec<(f64, f64)>),
    Singleton(f64),
    Named(MfKind, Vec<f64>),
}

struct Var {
    line: usize,
    name: String,
    terms: Vec<(usize, String, Shape)>,
    range: Option<[f64; 2]>,
    method: Option<(usize, String)>,
    default: Option<(usize, Option<f64>)>,
}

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
        Shape::Named(kind, order.iter().map(|&k| v[k]).collect())
    };
    p.sym(";")?;
    Ok((line, name, shape))
}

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
    loop {
        if p.is_word(end) {
            p.at += 1;
            return Ok(v);
        } else if p.is_word("TERM") {
            v.terms.push(term(p)?);
        } else if p.is_word("RANGE") {
            v.range = Some(range(p)?);
        } else if end == "END_DEFUZZIFY" && p.is_word("METHOD") {
            p.at += 1;
            p.sym(":")?;
            let l = p.line();
            v.method = Some((l, p.word()?.to_ascii_uppercase()));
            p.sym(";")?;
        } else if end == "END_DEFUZZIFY" && p.is_word("DEFAULT") {
            p.at += 1;
            p.sym(":=")?;
            let l = p.line();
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

/// Reads an FCL file.
pub fn read(path: &Path) -> Result<(Fis, Vec<String>)> {
    let text = crate::io::read_text(path)?;
    parse(path, &text)
}

/// Parses FCL text into a system, with a warning for each setting read but not applied.
pub fn parse(path: &Path, text: &str) -> Result<(Fis, Vec<String>)> {
    let mut p = P {
        path,
        toks: lex(path, text)?,
        at: 0,
    };
    let mut warnings = Vec::new();
    p.keyword("FUNCTION_BLOCK")?;
    let name = p.word()?;
    let (mut in_names, mut out_names) = (Vec::new(), Vec::new());
    let (mut fuzzify, mut defuzzify) = (Vec::new(), Vec::new());
    let mut and = None;
    let mut or = None;
    let mut act = None;
    let mut accu = None;
    let mut raw_rules = Vec::new();
    let mut blocks = 0;
    loop {
        if p.is_word("END_FUNCTION_BLOCK") {
            break;
        } else if p.is_word("VAR_INPUT") || p.is_word("VAR_OUTPUT") {
            let input = p.is_word("VAR_INPUT");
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
                if input { &mut in_names } else { &mut out_names }.push((l, n));
            }
            p.at += 1;
        } else if p.is_word("FUZZIFY") {
            fuzzify.push(var_block(&mut p, "END_FUZZIFY")?);
        } else if p.is_word("DEFUZZIFY") {
            defuzzify.push(var_block(&mut p, "END_DEFUZZIFY")?);
        } else if p.is_word("RULEBLOCK") {
            blocks += 1;
            if blocks > 1 {
                return Err(p.err("a second RULEBLOCK: a MATLAB system has one rule set"));
            }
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
                    raw_rules.push((l, words));
                    continue;
                }
                p.sym(":")?;
                let v = p.word()?.to_ascii_uppercase();
                p.sym(";")?;
                let slot = match key.as_str() {
                    "AND" => &mut and,
                    "OR" => &mut or,
                    "ACT" => &mut act,
                    "ACCU" => &mut accu,
                    _ => {
                        return Err(Error::file(
                            path,
                            Some(l),
                            format!("unknown RULEBLOCK setting `{}`", clip(&key)),
                        ))
                    }
                };
                *slot = Some((l, v));
            }
            p.at += 1;
        } else {
            let found = p.peek().map_or("the end of the file".to_string(), show);
            return Err(p.err(format!("unexpected {found} (expected VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK)")));
        }
    }
    let find = |blocks: &mut Vec<Var>, n: &str, l: usize, what: &str| -> Result<Var> {
        let k = blocks.iter().position(|b| b.name == n).ok_or_else(|| {
            Error::file(path, Some(l), format!("`{}` has no {what} block", clip(n)))
        })?;
        Ok(blocks.remove(k))
    };
    let mut inputs = Vec::new();
    for (l, n) in &in_names {
        let v = find(&mut fuzzify, n, *l, "FUZZIFY")?;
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
    let mut outputs = Vec::new();
    let mut methods: Vec<(usize, String)> = Vec::new();
    let mut singletons = None;
    for (l, n) in &out_names {
        let v = find(&mut defuzzify, n, *l, "DEFUZZIFY")?;
        let r = var_range(path, &v)?;
        let m = v.method.clone().ok_or_else(|| {
            Error::file(path, Some(v.line), format!("`{}` has no METHOD", clip(n)))
        })?;
        let cogs = m.1 == "COGS";
        if *singletons.get_or_insert(cogs) != cogs {
            return Err(Error::file(path, Some(m.0), "COGS (singletons, Sugeno) on some outputs and not others: a MATLAB system is one type"));
        }
        if let Some((dl, Some(d))) = v.default {
            if d != 0.5 * (r[0] + r[1]) {
                warnings.push(format!(
                    "{}:{dl}: DEFAULT := {d} is not applied: where no rule fires, anfis (as MATLAB) gives the middle of the range, {}",
                    path.display(),
                    0.5 * (r[0] + r[1])
                ));
            }
        }
        methods.push(m);
        let mut mfs = Vec::new();
        for (tl, tn, s) in &v.terms {
            let c = match (s, cogs) {
                (Shape::Singleton(x), true) => Consequent::Constant(*x),
                (_, true) => {
                    return Err(Error::file(
                        path,
                        Some(*tl),
                        "COGS defuzzifies singletons: this term is not one",
                    ))
                }
                (Shape::Points(pts), false) => Consequent::Set(shape_of(path, *tl, pts, r)?),
                (Shape::Named(k, q), false) => Consequent::Set(Mf::new(*k, q)),
                (Shape::Singleton(_), false) => {
                    return Err(Error::file(
                        path,
                        Some(*tl),
                        "a singleton output term needs METHOD : COGS (a Sugeno system)",
                    ))
                }
            };
            mfs.push(OutputMf {
                name: tn.clone(),
                consequent: c,
            });
        }
        outputs.push(Output {
            name: n.clone(),
            range: r,
            mfs,
        });
    }
    if let Some(v) = fuzzify.first().or(defuzzify.first()) {
        return Err(Error::file(
            path,
            Some(v.line),
            format!(
                "`{}` is not declared in VAR_INPUT or VAR_OUTPUT",
                clip(&v.name)
            ),
        ));
    }
    let Some(first) = methods.first().cloned() else {
        return Err(Error::file(path, None, "no output variable"));
    };
    if let Some(m) = methods.iter().find(|m| m.1 != first.1) {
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
    let crosses = outputs.iter().any(|o| o.range[0] < 0.0 && o.range[1] > 0.0);
    let non_negative = outputs.iter().all(|o| o.range[0] >= 0.0);
    let defuzz = match first.1.as_str() {
        "COGS" => Defuzz::WtAver,
        "COG" => Defuzz::Centroid,
        "COA" => Defuzz::Bisector,
        "MM" => Defuzz::Mom,
        "LM" | "RM" if crosses || outputs.len() > 1 && !(non_negative || outputs.iter().all(|o| o.range[1] <= 0.0)) => {
            return Err(Error::file(path, Some(first.0), format!("METHOD {}: the left/right-most maximum is MATLAB's som/lom (by magnitude) only on a range that does not cross 0", first.1)))
        }
        "LM" => if non_negative { Defuzz::Som } else { Defuzz::Lom },
        "RM" => if non_negative { Defuzz::Lom } else { Defuzz::Som },
        other => return Err(Error::file(path, Some(first.0), format!("METHOD {}: not supported (COG, COGS, COA, MM, LM, RM)", clip(other)))),
    };
    // FCL's names for MATLAB's methods; the rest is MATLAB's own parsing and defaults.
    let matlab = |v: &Option<(usize, String)>,
                  what: &str,
                  table: &[(&str, &'static str)]|
     -> Result<Option<&'static str>> {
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
    };
    let given = [
        matlab(&and, "AND", &[("MIN", "min"), ("PROD", "prod")])?,
        matlab(
            &or,
            "OR",
            &[("MAX", "max"), ("ASUM", "probor"), ("PROBOR", "probor")],
        )?,
        matlab(&act, "ACT", &[("MIN", "min"), ("PROD", "prod")])?,
        matlab(
            &accu,
            "ACCU",
            &[("MAX", "max"), ("PROBOR", "probor"), ("SUM", "sum")],
        )?,
        None,
    ];
    let methods = super::terms::parse_methods(kind, given)
        .map_err(|(key, msg)| Error::file(path, None, format!("{key}: {msg}")))?;
    let mut rules = Vec::new();
    for (l, toks) in raw_rules {
        rules.push(rule(path, l, &toks, &inputs, &outputs)?);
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
        defuzz,
        num_sample_points: DEFAULT_SAMPLE_POINTS,
    }
    .check()
    .map_err(|e| e.in_file(path))?;
    Ok((fis, warnings))
}

/// `n : IF a IS [NOT] x AND|OR … THEN c IS [NOT] z [, d IS w …] [WITH w]`, tokens after RULE.
fn rule(
    path: &Path,
    line: usize,
    toks: &[Tok],
    inputs: &[Input],
    outputs: &[Output],
) -> Result<Rule> {
    let text: Vec<String> = toks
        .iter()
        .map(|t| match t {
            Tok::Word(w) => w.clone(),
            Tok::Num(v) => v.to_string(),
            Tok::Sym(s) => s.to_string(),
        })
        .collect();
    let bad = |m: &str| {
        Error::file(
            path,
            Some(line),
            format!("RULE {}: {m}", clip(&text.join(" "))),
        )
    };
    let up: Vec<String> = text.iter().map(|w| w.to_ascii_uppercase()).collect();
    if up.iter().any(|w| w == "(" || w == ")") {
        return Err(bad(
            "parentheses: a MATLAB rule is one flat AND or OR of its antecedents",
        ));
    }
    let Some(if_at) = up.iter().position(|w| w == "IF") else {
        return Err(bad("expected `RULE n : IF … THEN …`"));
    };
    let Some(then) = up.iter().position(|w| w == "THEN") else {
        return Err(bad("no THEN"));
    };
    if then < if_at {
        return Err(bad("THEN before IF"));
    }
    let mut cons_end = up.len();
    let mut weight = 1.0;
    if let Some(w) = up.iter().position(|w| w == "WITH") {
        if w < then {
            return Err(bad("WITH before THEN"));
        }
        let Some(Tok::Num(v)) = toks.get(w + 1) else {
            return Err(bad("WITH needs a number"));
        };
        if w + 2 != up.len() {
            return Err(bad("WITH must end the rule"));
        }
        weight = *v;
        cons_end = w;
    }
    let ante: Vec<&str> = text[if_at + 1..then].iter().map(String::as_str).collect();
    let has_and = ante.iter().any(|w| w.eq_ignore_ascii_case("AND"));
    let has_or = ante.iter().any(|w| w.eq_ignore_ascii_case("OR"));
    if has_and && has_or {
        return Err(bad(
            "it mixes AND and OR: a MATLAB rule joins all its antecedents by one",
        ));
    }
    let clause = |words: &[&str]| -> std::result::Result<(String, String, bool), String> {
        match words {
            [v, is, t] if is.eq_ignore_ascii_case("IS") => {
                Ok((v.to_string(), t.to_string(), false))
            }
            [v, is, not, t] if is.eq_ignore_ascii_case("IS") && not.eq_ignore_ascii_case("NOT") => {
                Ok((v.to_string(), t.to_string(), true))
            }
            _ => Err(format!(
                "expected `variable IS [NOT] term`, got `{}`",
                clip(&words.join(" "))
            )),
        }
    };
    let side = |vars: Vars, parts: &mut dyn Iterator<Item = &[&str]>| -> Result<Vec<i32>> {
        let clauses = parts
            .map(clause)
            .collect::<std::result::Result<Vec<_>, _>>()
            .map_err(|m| bad(&m))?;
        vars.indices(clauses.iter().map(|(v, t, n)| (v.as_str(), t.as_str(), *n)))
            .map_err(|m| bad(&m))
    };
    let antecedent = side(
        Vars::inputs(inputs),
        &mut ante.split(|w| w.eq_ignore_ascii_case("AND") || w.eq_ignore_ascii_case("OR")),
    )?;
    let cons: Vec<&str> = text[then + 1..cons_end]
        .iter()
        .map(String::as_str)
        .collect();
    let consequents = side(
        Vars::outputs(outputs),
        &mut cons.split(|w| *w == "," || w.eq_ignore_ascii_case("AND")),
    )?;
    Ok(Rule {
        antecedent,
        consequents,
        weight,
        connective: if has_or {
            Connective::Or
        } else {
            Connective::And
        },
    })
}
