//! A system as FLL text, for the systems FLL can hold as MATLAB means them.

use std::fmt::Write as _;

use super::term::{num, term_text};
use crate::error::{clip, Error, Result};
use crate::fis::{
    AggMethod, AndMethod, Connective, Consequent, Defuzz, Fis, FisType, ImpMethod, OrMethod,
};
use crate::format::terms::Vars;

/// Whether a name is an FLL identifier (fuzzylite reads names as single words).
fn identifier(n: &str) -> bool {
    !n.is_empty()
        && !matches!(n, "if" | "then" | "is" | "and" | "or" | "not" | "with")
        && n.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
        && !n.starts_with(|c: char| c.is_ascii_digit())
}

/// Writes a system as FLL; a name that is not one word fuzzylite can read, or a setting
/// FLL cannot hold as MATLAB means it, is refused naming it.
pub(super) fn to_text(fis: &Fis) -> Result<String> {
    fis.validate()?;
    // FLL rules name MFs (a .fis file's rules use indices, so it may repeat a name).
    fis.check_unique_mf_names().map_err(|e| match e {
        Error::Input { origin, message } => Error::Input {
            origin,
            message: format!("{message} in FLL, whose rules name MFs"),
        },
        other => other,
    })?;
    for (at, n) in fis.labels() {
        if !identifier(n) {
            return Err(Error::at(at, format!("`{}` is not a name FLL can hold (letters, digits, `_` and `.`, not starting with a digit, not a rule keyword)", clip(n))));
        }
    }
    let mamdani = fis.kind == FisType::Mamdani;
    if mamdani
        && matches!(fis.defuzz, Defuzz::Som | Defuzz::Lom)
        && fis
            .outputs
            .iter()
            .any(|o| o.range[0] < 0.0 && o.range[1] > 0.0)
    {
        return Err(Error::at("defuzz_method", "som/lom on a range that crosses 0: fuzzylite's smallest/largest of maximum are by value, MATLAB's by magnitude"));
    }
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(w, "Engine: {}", fis.name);
    for v in &fis.inputs {
        let _ = writeln!(w, "InputVariable: {}", v.name);
        let _ = writeln!(w, "  enabled: true");
        let _ = writeln!(w, "  range: {} {}", num(v.range[0]), num(v.range[1]));
        let _ = writeln!(w, "  lock-range: false");
        for m in &v.mfs {
            let _ = writeln!(
                w,
                "  term: {} {}",
                m.name,
                term_text(&Consequent::Set(m.mf))
            );
        }
    }
    let defuzz = match fis.defuzz {
        Defuzz::WtAver => "WeightedAverage TakagiSugeno".to_string(),
        Defuzz::WtSum => "WeightedSum TakagiSugeno".to_string(),
        d => format!(
            "{} {}",
            match d {
                Defuzz::Centroid => "Centroid",
                Defuzz::Bisector => "Bisector",
                Defuzz::Mom => "MeanOfMaximum",
                Defuzz::Som => "SmallestOfMaximum",
                _ => "LargestOfMaximum",
            },
            fis.num_sample_points
        ),
    };
    let agg = match (mamdani, fis.agg_method) {
        (false, _) => "none",
        (true, AggMethod::Max) => "Maximum",
        (true, AggMethod::ProbOr) => "AlgebraicSum",
        (true, AggMethod::Sum) => "UnboundedSum",
    };
    for v in &fis.outputs {
        let _ = writeln!(w, "OutputVariable: {}", v.name);
        let _ = writeln!(w, "  enabled: true");
        let _ = writeln!(w, "  range: {} {}", num(v.range[0]), num(v.range[1]));
        let _ = writeln!(w, "  lock-range: false");
        let _ = writeln!(w, "  aggregation: {agg}");
        let _ = writeln!(w, "  defuzzifier: {defuzz}");
        let _ = writeln!(w, "  default: nan");
        let _ = writeln!(w, "  lock-previous: false");
        for m in &v.mfs {
            let _ = writeln!(w, "  term: {} {}", m.name, term_text(&m.consequent));
        }
    }
    let _ = writeln!(w, "RuleBlock: rules");
    let _ = writeln!(w, "  enabled: true");
    let _ = writeln!(
        w,
        "  conjunction: {}",
        match fis.and_method {
            AndMethod::Min => "Minimum",
            AndMethod::Prod => "AlgebraicProduct",
        }
    );
    let _ = writeln!(
        w,
        "  disjunction: {}",
        match fis.or_method {
            OrMethod::Max => "Maximum",
            OrMethod::ProbOr => "AlgebraicSum",
        }
    );
    let imp = match (mamdani, fis.imp_method) {
        (false, _) => "none",
        (true, ImpMethod::Min) => "Minimum",
        (true, ImpMethod::Prod) => "AlgebraicProduct",
    };
    let _ = writeln!(w, "  implication: {imp}");
    let _ = writeln!(w, "  activation: General");
    let (ins, outs) = (Vars::inputs(&fis.inputs), Vars::outputs(&fis.outputs));
    for r in &fis.rules {
        let side = |vars: &Vars, idx: &[i32]| -> Vec<String> {
            vars.clauses(idx)
                .into_iter()
                .map(|(v, t, not)| {
                    if not {
                        format!("{v} is not {t}")
                    } else {
                        format!("{v} is {t}")
                    }
                })
                .collect()
        };
        let ante = side(&ins, &r.antecedent);
        let cons = side(&outs, &r.consequents);
        if ante.is_empty() || cons.is_empty() {
            return Err(Error::at(
                "rules",
                "a rule with no antecedent or no consequent cannot be written in FLL",
            ));
        }
        let joint = match r.connective {
            Connective::And => " and ",
            Connective::Or => " or ",
        };
        let weight = if r.weight == 1.0 {
            String::new()
        } else {
            format!(" with {}", num(r.weight))
        };
        let _ = writeln!(
            w,
            "  rule: if {} then {}{weight}",
            ante.join(joint),
            cons.join(" and ")
        );
    }
    Ok(s)
}
