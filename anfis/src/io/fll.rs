//! fuzzylite's FLL text format: import and export of the systems MATLAB semantics can
//! hold, with an error naming the line for what they cannot.
//!
//! ```text
//! Engine: tipper
//! InputVariable: service
//!   enabled: true
//!   range: 0.0 10.0
//!   lock-range: false
//!   term: poor Gaussian 0.0 1.5
//! OutputVariable: tip
//!   enabled: true
//!   range: 0.0 30.0
//!   lock-range: false
//!   aggregation: Maximum
//!   defuzzifier: Centroid 101
//!   default: nan
//!   lock-previous: false
//!   term: cheap Triangle 0.0 5.0 10.0
//! RuleBlock: rules
//!   enabled: true
//!   conjunction: Minimum
//!   disjunction: Maximum
//!   implication: Minimum
//!   activation: General
//!   rule: if service is poor and food is not rancid then tip is cheap with 0.5
//! ```
//!
//! Terms map to MATLAB's families with fuzzylite's parameter order (Gaussian mean σ →
//! gaussmf [σ mean]; Bell centre width slope → gbellmf [width slope centre];
//! Sigmoid inflection slope → sigmf [slope inflection]; GaussianProduct, SigmoidDifference,
//! SigmoidProduct, PiShape, SShape, ZShape, Triangle, Trapezoid; Constant and Linear for
//! Sugeno). Operators: Minimum/AlgebraicProduct, Maximum/AlgebraicSum (probor) and
//! UnboundedSum (sum) for aggregation. A rule is one antecedent joined by `and` or by `or`
//! (MATLAB rules cannot mix them or nest), `not` as the only hedge, and an optional weight.
//!
//! What does not carry over, by design: fuzzylite integrates a defuzzifier over its
//! resolution's cell midpoints while MATLAB sums the range sampled at its ends too (the
//! resolution becomes `num_sample_points`, so a round trip keeps it); `default` and
//! `lock-previous` are read and not applied (MATLAB, and anfis, give the range's midpoint
//! where no rule fires), with a warning; fuzzylite's smallest/largest of maximum are the
//! smallest/largest value, MATLAB's those of smallest/largest magnitude, so they are
//! accepted only on an output range that does not cross 0.

use std::fmt::Write as _;
use std::path::Path;

use super::terms::Vars;
use crate::error::{clip, Error, Result};
use crate::fis::{
    AggMethod, AndMethod, Connective, Consequent, Defuzz, Fis, FisType, ImpMethod, Input, InputMf,
    Mf, MfKind, OrMethod, Output, OutputMf, Rule,
};

/// One `key: value` line.
struct Prop {
    line: usize,
    key: String,
    value: String,
}

/// A top-level block (`InputVariable: name` and its properties).
struct Block {
    line: usize,
    kind: String,
    name: String,
    props: Vec<Prop>,
}

fn blocks(path: &Path, text: &str) -> Result<Vec<Block>> {
    let mut out: Vec<Block> = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let l = raw.split('#').next().unwrap_or("");
        if l.trim().is_empty() {
            continue;
        }
        let (key, value) = l.split_once(':').ok_or_else(|| {
            Error::file(
                path,
                Some(line),
                format!("expected `key: value`, got `{}`", clip(l.trim())),
            )
        })?;
        let (key, value) = (key.trim().to_string(), value.trim().to_string());
        let top = !raw.starts_with(char::is_whitespace);
        if top {
            match key.as_str() {
                "Engine" | "InputVariable" | "OutputVariable" | "RuleBlock" => out.push(Block {
                    line,
                    kind: key,
                    name: value,
                    props: Vec::new(),
                }),
                _ => {
                    return Err(Error::file(
                        path,
                        Some(line),
                        format!(
                            "`{}` is not an FLL block (Engine, InputVariable, OutputVariable, RuleBlock)",
                            clip(&key)
                        ),
                    ))
                }
            }
        } else {
            let b = out.last_mut().ok_or_else(|| {
                Error::file(path, Some(line), "a property before the first block")
            })?;
            b.props.push(Prop { line, key, value });
        }
    }
    Ok(out)
}

fn numbers(path: &Path, line: usize, words: &[&str]) -> Result<Vec<f64>> {
    words
        .iter()
        .map(|w| {
            w.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    Error::file(
                        path,
                        Some(line),
                        format!("`{}` is not a finite number", clip(w)),
                    )
                })
        })
        .collect()
}

/// An FLL term as a MATLAB output MF or input MF: (name, consequent).
fn term(path: &Path, line: usize, value: &str, n_inputs: usize) -> Result<(String, Consequent)> {
    let words: Vec<&str> = value.split_whitespace().collect();
    let bad = |m: String| Error::file(path, Some(line), m);
    if words.len() < 2 {
        return Err(bad(format!(
            "expected `term: name Type parameters`, got `{}`",
            clip(value)
        )));
    }
    let (name, ty, rest) = (words[0], words[1], &words[2..]);
    let p = numbers(path, line, rest)?;
    let want = |n: usize| -> Result<&[f64]> {
        match p.len() {
            k if k == n => Ok(&p[..]),
            // fuzzylite's optional last parameter is the term's height.
            k if k == n + 1 && p[n] == 1.0 => Ok(&p[..n]),
            k if k == n + 1 => Err(bad(format!(
                "term `{}` has height {}: MATLAB's membership functions reach 1",
                clip(name),
                p[n]
            ))),
            _ => Err(bad(format!("{ty} takes {n} parameters, got {}", p.len()))),
        }
    };
    let mf = |kind: MfKind, q: &[f64]| Consequent::Set(Mf::new(kind, q));
    let c = match ty {
        "Triangle" => mf(MfKind::Tri, want(3)?),
        "Trapezoid" => mf(MfKind::Trap, want(4)?),
        "Gaussian" => {
            let q = want(2)?;
            mf(MfKind::Gauss, &[q[1], q[0]])
        }
        "GaussianProduct" => {
            let q = want(4)?;
            mf(MfKind::Gauss2, &[q[1], q[0], q[3], q[2]])
        }
        "Bell" => {
            let q = want(3)?;
            mf(MfKind::GBell, &[q[1], q[2], q[0]])
        }
        "Sigmoid" => {
            let q = want(2)?;
            mf(MfKind::Sig, &[q[1], q[0]])
        }
        "SigmoidDifference" => {
            let q = want(4)?;
            mf(MfKind::DSig, &[q[1], q[0], q[2], q[3]])
        }
        "SigmoidProduct" => {
            let q = want(4)?;
            mf(MfKind::PSig, &[q[1], q[0], q[2], q[3]])
        }
        "PiShape" => mf(MfKind::Pi, want(4)?),
        "SShape" => mf(MfKind::S, want(2)?),
        "ZShape" => mf(MfKind::Z, want(2)?),
        "Constant" => Consequent::Constant(want(1)?[0]),
        "Linear" => {
            if p.len() != n_inputs + 1 {
                return Err(bad(format!(
                    "Linear takes {} coefficients (one per input and a constant), got {}",
                    n_inputs + 1,
                    p.len()
                )));
            }
            Consequent::Linear(p.clone())
        }
        other => {
            return Err(bad(format!(
                "term type `{}` has no MATLAB membership function (Triangle, Trapezoid, Gaussian, GaussianProduct, Bell, Sigmoid, SigmoidDifference, SigmoidProduct, PiShape, SShape, ZShape, Constant, Linear)",
                clip(other)
            )))
        }
    };
    Ok((name.to_string(), c))
}

fn range(path: &Path, p: &Prop) -> Result<[f64; 2]> {
    let w: Vec<&str> = p.value.split_whitespace().collect();
    let v = numbers(path, p.line, &w)?;
    if v.len() != 2 || v[0] > v[1] {
        return Err(Error::file(
            path,
            Some(p.line),
            "range must be `lo hi` with lo <= hi",
        ));
    }
    Ok([v[0], v[1]])
}

fn require(path: &Path, p: &Prop, ok: &[&str], why: &str) -> Result<()> {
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

/// Reads an FLL file.
pub fn read(path: &Path) -> Result<(Fis, Vec<String>)> {
    let text = crate::io::read_text(path)?;
    parse(path, &text)
}

/// Parses FLL text into a system, with a warning for each setting read but not applied.
pub fn parse(path: &Path, text: &str) -> Result<(Fis, Vec<String>)> {
    let blocks = blocks(path, text)?;
    let mut warnings = Vec::new();
    let mut name = "fis".to_string();
    let n_inputs = blocks.iter().filter(|b| b.kind == "InputVariable").count();
    let mut inputs = Vec::new();
    let mut outputs: Vec<Output> = Vec::new();
    let mut out_defuzz: Vec<(usize, String)> = Vec::new();
    let mut out_agg: Vec<(usize, String)> = Vec::new();
    let mut rule_blocks = Vec::new();
    for b in &blocks {
        match b.kind.as_str() {
            "Engine" => name = b.name.clone(),
            "InputVariable" | "OutputVariable" => {
                let is_in = b.kind == "InputVariable";
                let mut r = None;
                let mut terms = Vec::new();
                for p in &b.props {
                    match p.key.as_str() {
                        "description" => {}
                        "enabled" => require(path, p, &["true"], "(a disabled variable has no MATLAB equivalent)")?,
                        "range" => r = Some(range(path, p)?),
                        "lock-range" => require(path, p, &["false"], "(locking clamps values to the range, which a MATLAB system does not do)")?,
                        "term" => terms.push((p.line, term(path, p.line, &p.value, n_inputs)?)),
                        "aggregation" if !is_in => out_agg.push((p.line, p.value.clone())),
                        "defuzzifier" if !is_in => out_defuzz.push((p.line, p.value.clone())),
                        "default" | "lock-previous" | "lock-valid" if !is_in => {
                            if !(p.value == "nan" || p.value == "false") {
                                warnings.push(format!(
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
                let r = r.ok_or_else(|| {
                    Error::file(
                        path,
                        Some(b.line),
                        format!("{} `{}` has no range", b.kind, clip(&b.name)),
                    )
                })?;
                if is_in {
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
                    inputs.push(Input {
                        name: b.name.clone(),
                        range: r,
                        mfs,
                    });
                } else {
                    outputs.push(Output {
                        name: b.name.clone(),
                        range: r,
                        mfs: terms
                            .into_iter()
                            .map(|(_, (n, c))| OutputMf {
                                name: n,
                                consequent: c,
                            })
                            .collect(),
                    });
                }
            }
            _ => rule_blocks.push(b),
        }
    }
    if outputs.is_empty() {
        return Err(Error::file(path, None, "no OutputVariable"));
    }
    let sets = outputs
        .iter()
        .flat_map(|o| &o.mfs)
        .filter(|m| matches!(m.consequent, Consequent::Set(_)))
        .count();
    let total: usize = outputs.iter().map(|o| o.mfs.len()).sum();
    let kind = if sets == 0 {
        FisType::Sugeno
    } else {
        FisType::Mamdani
    };
    if sets != 0 && sets != total {
        return Err(Error::file(path, None, "output terms mix membership functions (Mamdani) with Constant/Linear (Sugeno); a MATLAB system is one or the other"));
    }
    // One defuzzifier and one aggregation for the system, as MATLAB has.
    let one = |v: &[(usize, String)], what: &str| -> Result<Option<(usize, String)>> {
        match v {
            [] => Ok(None),
            [first, rest @ ..] => {
                if let Some(d) = rest.iter().find(|d| d.1 != first.1) {
                    return Err(Error::file(path, Some(d.0), format!("{what} `{}` differs from `{}` on line {}: a MATLAB system has one for all outputs", clip(&d.1), clip(&first.1), first.0)));
                }
                Ok(Some(first.clone()))
            }
        }
    };
    let mut points = crate::fis::DEFAULT_SAMPLE_POINTS;
    let defuzz = match one(&out_defuzz, "defuzzifier")? {
        None => return Err(Error::file(path, None, "no defuzzifier")),
        Some((line, d)) => {
            let w: Vec<&str> = d.split_whitespace().collect();
            let bad =
                |m: &str| Error::file(path, Some(line), format!("defuzzifier `{}`: {m}", clip(&d)));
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
            if kind == FisType::Mamdani {
                if let Some(r) = w.get(1) {
                    points = r
                        .parse::<usize>()
                        .ok()
                        .filter(|v| *v >= 2)
                        .ok_or_else(|| bad("the resolution must be an integer >= 2"))?;
                }
                if matches!(method, Defuzz::Som | Defuzz::Lom)
                    && outputs.iter().any(|o| o.range[0] < 0.0 && o.range[1] > 0.0)
                {
                    return Err(bad("fuzzylite takes the smallest/largest value of the maximum, MATLAB that of smallest/largest magnitude; they differ on a range that crosses 0"));
                }
            } else if w
                .get(1)
                .is_some_and(|t| !matches!(*t, "TakagiSugeno" | "Automatic"))
            {
                return Err(bad("only the Takagi-Sugeno form has a MATLAB equivalent"));
            }
            method
        }
    };
    let agg = match one(&out_agg, "aggregation")? {
        None => AggMethod::Max,
        Some((line, a)) => match (kind, a.as_str()) {
            (FisType::Mamdani, "Maximum") => AggMethod::Max,
            (FisType::Mamdani, "AlgebraicSum") => AggMethod::ProbOr,
            (FisType::Mamdani, "UnboundedSum") => AggMethod::Sum,
            (FisType::Sugeno, _) => AggMethod::Sum,
            _ => return Err(Error::file(path, Some(line), format!("aggregation `{}` has no MATLAB equivalent (Maximum, AlgebraicSum, UnboundedSum)", clip(&a)))),
        },
    };
    let [rb] = rule_blocks.as_slice() else {
        return Err(Error::file(
            path,
            None,
            format!(
                "{} rule blocks: a MATLAB system has exactly one",
                rule_blocks.len()
            ),
        ));
    };
    let d = super::terms::defaults(kind);
    let (mut and, mut or, mut imp) = (d.and, d.or, d.imp);
    let mut rules = Vec::new();
    for p in &rb.props {
        let nope = |what: &str| {
            Error::file(
                path,
                Some(p.line),
                format!("{}: `{}` {what}", p.key, clip(&p.value)),
            )
        };
        match (p.key.as_str(), p.value.as_str()) {
            ("description", _) => {}
            ("enabled", "true") => {}
            ("conjunction", "Minimum") => and = AndMethod::Min,
            ("conjunction", "AlgebraicProduct") => and = AndMethod::Prod,
            ("conjunction", "none") => {}
            ("disjunction", "Maximum") => or = OrMethod::Max,
            ("disjunction", "AlgebraicSum") => or = OrMethod::ProbOr,
            ("disjunction", "none") => {}
            // MATLAB does not apply an implication to a Sugeno system, and neither does anfis.
            ("implication", "none") => {}
            ("implication", "Minimum" | "AlgebraicProduct") if kind == FisType::Sugeno => {
                warnings.push(format!(
                    "{}:{}: implication: {} is not applied: MATLAB evaluates Sugeno systems without one, and so does anfis",
                    path.display(),
                    p.line,
                    p.value
                ))
            }
            ("implication", "Minimum") => imp = ImpMethod::Min,
            ("implication", "AlgebraicProduct") => imp = ImpMethod::Prod,
            ("activation", "General" | "none") => {}
            ("rule", r) => rules.push(rule(path, p.line, r, &inputs, &outputs)?),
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
    let fis = Fis {
        name,
        kind,
        inputs,
        outputs,
        rules,
        and_method: and,
        or_method: or,
        imp_method: imp,
        agg_method: agg,
        defuzz,
        num_sample_points: points,
    }
    .check()
    .map_err(|e| e.in_file(path))?;
    Ok((fis, warnings))
}

/// `var is [not] term` → (variable index, signed 1-based term index).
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

fn rule(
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

/// Whether a name is an FLL identifier (fuzzylite reads names as single words).
fn identifier(n: &str) -> bool {
    !n.is_empty()
        && !matches!(n, "if" | "then" | "is" | "and" | "or" | "not" | "with")
        && n.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
        && !n.starts_with(|c: char| c.is_ascii_digit())
}

fn num(v: f64) -> String {
    format!("{v:?}")
}

fn term_text(c: &Consequent) -> String {
    let l = |v: &[f64]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ");
    match c {
        Consequent::Constant(v) => format!("Constant {}", num(*v)),
        Consequent::Linear(p) => format!("Linear {}", l(p)),
        Consequent::Set(m) => {
            let p = m.params();
            match m.kind {
                MfKind::Tri => format!("Triangle {}", l(p)),
                MfKind::Trap => format!("Trapezoid {}", l(p)),
                MfKind::Gauss => format!("Gaussian {}", l(&[p[1], p[0]])),
                MfKind::Gauss2 => format!("GaussianProduct {}", l(&[p[1], p[0], p[3], p[2]])),
                MfKind::GBell => format!("Bell {}", l(&[p[2], p[0], p[1]])),
                MfKind::Sig => format!("Sigmoid {}", l(&[p[1], p[0]])),
                MfKind::DSig => format!("SigmoidDifference {}", l(&[p[1], p[0], p[2], p[3]])),
                MfKind::PSig => format!("SigmoidProduct {}", l(&[p[1], p[0], p[2], p[3]])),
                MfKind::Pi => format!("PiShape {}", l(p)),
                MfKind::S => format!("SShape {}", l(p)),
                MfKind::Z => format!("ZShape {}", l(p)),
            }
        }
    }
}

/// Writes a system as FLL; a name that is not one word fuzzylite can read, or a setting
/// FLL cannot hold as MATLAB means it, is refused naming it.
pub fn to_text(fis: &Fis) -> Result<String> {
    fis.validate()?;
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
