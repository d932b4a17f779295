//! The system-wide settings of an FLL file: its type from the output terms, one
//! defuzzifier and one aggregation for all outputs (as MATLAB has), and the `RuleBlock`'s
//! operators and rules.

use std::path::Path;

use super::lines::Block;
use super::rule::rule;
use super::variables::Variables;
use crate::error::{clip, Error, Result};
use crate::fis::{AggMethod, AndMethod, Consequent, Defuzz, FisType, ImpMethod, OrMethod, Rule};

/// Sugeno when every output term is Constant or Linear, Mamdani when every one is a
/// membership function; a mix is refused.
pub(super) fn kind(path: &Path, v: &Variables) -> Result<FisType> {
    if v.outputs.is_empty() {
        return Err(Error::file(path, None, "no OutputVariable"));
    }
    let terms = || v.outputs.iter().flat_map(|o| &o.mfs);
    let sets = terms()
        .filter(|m| matches!(m.consequent, Consequent::Set(_)))
        .count();
    match (sets, terms().count()) {
        (0, _) => Ok(FisType::Sugeno),
        (s, t) if s == t => Ok(FisType::Mamdani),
        _ => Err(Error::file(path, None, "output terms mix membership functions (Mamdani) with Constant/Linear (Sugeno); a MATLAB system is one or the other")),
    }
}

/// The one value all outputs give for a setting, if any.
fn one(path: &Path, v: &[(usize, String)], what: &str) -> Result<Option<(usize, String)>> {
    match v {
        [] => Ok(None),
        [first, rest @ ..] => {
            if let Some(d) = rest.iter().find(|d| d.1 != first.1) {
                return Err(Error::file(path, Some(d.0), format!("{what} `{}` differs from `{}` on line {}: a MATLAB system has one for all outputs", clip(&d.1), clip(&first.1), first.0)));
            }
            Ok(Some(first.clone()))
        }
    }
}

/// The defuzzification and the number of sample points (a Mamdani defuzzifier's
/// resolution, else MATLAB's default).
pub(super) fn defuzz(path: &Path, kind: FisType, v: &Variables) -> Result<(Defuzz, usize)> {
    let Some((line, d)) = one(path, &v.defuzzifiers, "defuzzifier")? else {
        return Err(Error::file(path, None, "no defuzzifier"));
    };
    let w: Vec<&str> = d.split_whitespace().collect();
    let bad = |m: &str| Error::file(path, Some(line), format!("defuzzifier `{}`: {m}", clip(&d)));
    let method = match (kind, w.first().copied().unwrap_or("")) {
        (FisType::Mamdani, "Centroid") => Defuzz::Centroid,
        (FisType::Mamdani, "Bisector") => Defuzz::Bisector,
        (FisType::Mamdani, "MeanOfMaximum") => Defuzz::Mom,
        (FisType::Mamdani, "SmallestOfMaximum") => Defuzz::Som,
        (FisType::Mamdani, "LargestOfMaximum") => Defuzz::Lom,
        (FisType::Sugeno, "WeightedAverage") => Defuzz::WtAver,
        (FisType::Sugeno, "WeightedSum") => Defuzz::WtSum,
        _ => return Err(bad("not a MATLAB defuzzification of this system's type (Centroid, Bisector, MeanOfMaximum, SmallestOfMaximum, LargestOfMaximum; WeightedAverage, WeightedSum)")),
    };
    let mut points = crate::fis::DEFAULT_SAMPLE_POINTS;
    if kind == FisType::Mamdani {
        if let Some(r) = w.get(1) {
            points = r
                .parse::<usize>()
                .ok()
                .filter(|v| *v >= 2)
                .ok_or_else(|| bad("the resolution must be an integer >= 2"))?;
        }
        if matches!(method, Defuzz::Som | Defuzz::Lom)
            && v.outputs
                .iter()
                .any(|o| o.range[0] < 0.0 && o.range[1] > 0.0)
        {
            return Err(bad("fuzzylite takes the smallest/largest value of the maximum, MATLAB that of smallest/largest magnitude; they differ on a range that crosses 0"));
        }
    } else if w
        .get(1)
        .is_some_and(|t| !matches!(*t, "TakagiSugeno" | "Automatic"))
    {
        return Err(bad("only the Takagi-Sugeno form has a MATLAB equivalent"));
    }
    Ok((method, points))
}

/// The aggregation (a Sugeno system sums, as MATLAB's does).
pub(super) fn aggregation(path: &Path, kind: FisType, v: &Variables) -> Result<AggMethod> {
    Ok(match one(path, &v.aggregations, "aggregation")? {
        None => AggMethod::Max,
        Some((line, a)) => match (kind, a.as_str()) {
            (FisType::Mamdani, "Maximum") => AggMethod::Max,
            (FisType::Mamdani, "AlgebraicSum") => AggMethod::ProbOr,
            (FisType::Mamdani, "UnboundedSum") => AggMethod::Sum,
            (FisType::Sugeno, _) => AggMethod::Sum,
            _ => return Err(Error::file(path, Some(line), format!("aggregation `{}` has no MATLAB equivalent (Maximum, AlgebraicSum, UnboundedSum)", clip(&a)))),
        },
    })
}

/// The rule block's operators and rules.
pub(super) struct RuleSet {
    pub(super) and: AndMethod,
    pub(super) or: OrMethod,
    pub(super) imp: ImpMethod,
    pub(super) rules: Vec<Rule>,
}

/// The one `RuleBlock` of the file.
pub(super) fn rule_set(
    path: &Path,
    kind: FisType,
    blocks: &[&Block],
    v: &mut Variables,
) -> Result<RuleSet> {
    let [rb] = blocks else {
        return Err(Error::file(
            path,
            None,
            format!(
                "{} rule blocks: a MATLAB system has exactly one",
                blocks.len()
            ),
        ));
    };
    let d = crate::format::terms::defaults(kind);
    let mut s = RuleSet {
        and: d.and,
        or: d.or,
        imp: d.imp,
        rules: Vec::new(),
    };
    for p in &rb.props {
        let nope = |what: &str| {
            Error::file(
                path,
                Some(p.line),
                format!("{}: `{}` {what}", p.key, clip(&p.value)),
            )
        };
        match (p.key.as_str(), p.value.as_str()) {
            ("description", _) | ("enabled", "true") => {}
            ("conjunction", "Minimum") => s.and = AndMethod::Min,
            ("conjunction", "AlgebraicProduct") => s.and = AndMethod::Prod,
            ("disjunction", "Maximum") => s.or = OrMethod::Max,
            ("disjunction", "AlgebraicSum") => s.or = OrMethod::ProbOr,
            ("conjunction" | "disjunction" | "implication", "none") => {}
            // MATLAB does not apply an implication to a Sugeno system, and neither does anfis.
            ("implication", "Minimum" | "AlgebraicProduct") if kind == FisType::Sugeno => {
                v.warnings.push(format!(
                    "{}:{}: implication: {} is not applied: MATLAB evaluates Sugeno systems without one, and so does anfis",
                    path.display(),
                    p.line,
                    p.value
                ))
            }
            ("implication", "Minimum") => s.imp = ImpMethod::Min,
            ("implication", "AlgebraicProduct") => s.imp = ImpMethod::Prod,
            ("activation", "General" | "none") => {}
            ("rule", r) => s.rules.push(rule(path, p.line, r, &v.inputs, &v.outputs)?),
            ("conjunction" | "disjunction" | "implication" | "activation" | "enabled", _) => {
                return Err(nope("has no MATLAB equivalent"))
            }
            (other, _) => {
                return Err(Error::file(
                    path,
                    Some(p.line),
                    format!("unknown RuleBlock property `{}`", clip(other)),
                ))
            }
        }
    }
    Ok(s)
}
