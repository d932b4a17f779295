//! One FCL rule, `RULE n : IF a IS [NOT] x AND|OR … THEN c IS [NOT] z [, d IS w …]
//! [WITH w];`, as MATLAB's indices: one flat AND or OR of its antecedents, `NOT` as the
//! only hedge.

use std::path::Path;

use super::lex::Tok;
use crate::error::{clip, Error, Result};
use crate::fis::{Connective, Input, Output, Rule};
use crate::format::terms::Vars;

/// `n : IF a IS [NOT] x AND|OR … THEN c IS [NOT] z [, d IS w …] [WITH w]`, tokens after RULE.
pub(super) fn rule(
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
