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
//! accepted only on an output range that does not cross 0. A property given twice in
//! a block, and an `Engine` property other than `description`, are refused.
//!
//! [`lines`] reads the blocks, [`variables`] the variables, [`engine`] the system-wide
//! settings and the rule block, [`rule`] each rule, [`term`] each term; [`write`] is
//! the way back.

mod engine;
mod lines;
mod rule;
mod term;
mod variables;
mod write;

use std::path::Path;

use crate::error::{clip, Error, Result};
use crate::fis::Fis;

/// Reads an FLL file.
pub fn read(path: &Path) -> Result<(Fis, Vec<String>)> {
    let text = crate::io::read_text(path)?;
    parse(path, &text)
}

/// Parses FLL text into a system, with a warning for each setting read but not applied.
pub fn parse(path: &Path, text: &str) -> Result<(Fis, Vec<String>)> {
    let blocks = lines::blocks(path, text)?;
    let n_inputs = blocks.iter().filter(|b| b.kind == "InputVariable").count();
    let mut name = "fis".to_string();
    let mut v = variables::Variables::default();
    let mut rule_blocks = Vec::new();
    for b in &blocks {
        match b.kind.as_str() {
            "Engine" => {
                if let Some(p) = b.props.iter().find(|p| p.key != "description") {
                    return Err(Error::file(
                        path,
                        Some(p.line),
                        format!("unknown Engine property `{}` (an Engine block holds only a description)", clip(&p.key)),
                    ));
                }
                name = b.name.clone();
            }
            "InputVariable" | "OutputVariable" => variables::variable(path, b, n_inputs, &mut v)?,
            _ => rule_blocks.push(b),
        }
    }
    let kind = engine::kind(path, &v)?;
    let (defuzz, points) = engine::defuzz(path, kind, &v)?;
    let agg = engine::aggregation(path, kind, &v)?;
    let rs = engine::rule_set(path, kind, &rule_blocks, &mut v)?;
    let fis = Fis {
        name,
        kind,
        inputs: v.inputs,
        outputs: v.outputs,
        rules: rs.rules,
        and_method: rs.and,
        or_method: rs.or,
        imp_method: rs.imp,
        agg_method: agg,
        defuzz,
        num_sample_points: points,
    }
    .check()
    .map_err(|e| e.in_file(path))?;
    // Rules here name MFs: a repeated name would have bound to the first of them.
    fis.check_unique_mf_names().map_err(|e| e.in_file(path))?;
    Ok((fis, v.warnings))
}

/// Writes a system as FLL; a name that is not one word fuzzylite can read, or a setting
/// FLL cannot hold as MATLAB means it, is refused naming it.
pub fn to_text(fis: &Fis) -> Result<String> {
    write::to_text(fis)
}
