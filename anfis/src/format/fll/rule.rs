//! One FLL rule, `if a is [not] x and|or … then c is [not] z [and …] [with w]`, as
//! MATLAB's indices: one flat AND or OR of its antecedents, `not` as the only hedge.

use std::path::Path;

use crate::error::{clip, Error, Result};
use crate::fis::{Connective, Input, Output, Rule};
use crate::format::terms::Vars;

/// `var is [not] term` → (variable, term, NOT).
fn clause<'a>(words: &[&'a str]) -> std::result::Result<(&'a str, &'a str, bool), String> {
    match words {
        [v, "is", t] => Ok((v, t, false)),
        [v, "is", "not", t] => Ok((v, t, true)),
        [_, "is", hedge, _] => Err(format!(
            "hedge `{}` has no MATLAB equivalent (only `not`)",
            clip(hedge)
        )),
        _ => Err(format!(
            "expected `variable is [not] term`, got `{}`",
            clip(&words.join(" "))
        )),
    }
}

pub(super) fn rule(
    path: &Path,
    line: usize,
    text: &str,
    inputs: &[Input],
    outputs: &[Output],
) -> Result<Rule> {
    let bad = |m: String| Error::file(path, Some(line), format!("rule `{}`: {m}", clip(text)));
    if text.contains('(') || text.contains(')') {
        return Err(bad(
            "parentheses: a MATLAB rule is one flat AND or OR of its antecedents".into(),
        ));
    }
    let words: Vec<&str> = text.split_whitespace().collect();
    let (Some(&"if"), Some(then)) = (words.first(), words.iter().position(|w| *w == "then")) else {
        return Err(bad("expected `if … then …`".into()));
    };
    let (mut cons_words, mut weight) = (&words[then + 1..], 1.0);
    if let Some(w) = cons_words.iter().position(|w| *w == "with") {
        if w + 2 != cons_words.len() {
            return Err(bad(
                "`with` must end the rule (a weight per consequent has no MATLAB equivalent)"
                    .into(),
            ));
        }
        weight = cons_words[w + 1].parse::<f64>().map_err(|_| {
            bad(format!(
                "weight `{}` is not a number",
                clip(cons_words[w + 1])
            ))
        })?;
        cons_words = &cons_words[..w];
    }
    let ante = &words[1..then];
    let has_and = ante.contains(&"and");
    let has_or = ante.contains(&"or");
    if has_and && has_or {
        return Err(bad(
            "it mixes `and` and `or`: a MATLAB rule joins all its antecedents by one".into(),
        ));
    }
    let connective = if has_or {
        Connective::Or
    } else {
        Connective::And
    };
    let side = |vars: Vars, parts: &mut dyn Iterator<Item = &[&str]>| {
        let clauses = parts
            .map(clause)
            .collect::<std::result::Result<Vec<_>, _>>();
        clauses.and_then(|c| vars.indices(c)).map_err(bad)
    };
    let antecedent = side(
        Vars::inputs(inputs),
        &mut ante.split(|w| *w == "and" || *w == "or"),
    )?;
    let consequents = side(
        Vars::outputs(outputs),
        &mut cons_words.split(|w| *w == "and"),
    )?;
    Ok(Rule {
        antecedent,
        consequents,
        weight,
        connective,
    })
}
