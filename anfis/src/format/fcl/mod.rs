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
//! its `RANGE`, or else the span of its terms' points. A property given twice in one block
//! is refused.
//!
//! [`lex`] makes the tokens, [`blocks`] reads the blocks as written, [`build`] makes
//! MATLAB's parts of them and [`rule`] each rule's indices.

mod blocks;
mod build;
mod lex;
mod rule;

use std::path::Path;

use crate::error::Result;
use crate::fis::{Fis, DEFAULT_SAMPLE_POINTS};

/// Reads an FCL file.
pub fn read(path: &Path) -> Result<(Fis, Vec<String>)> {
    let text = crate::io::read_text(path)?;
    parse(path, &text)
}

/// Parses FCL text into a system, with a warning for each setting read but not applied.
pub fn parse(path: &Path, text: &str) -> Result<(Fis, Vec<String>)> {
    let mut p = lex::P {
        path,
        toks: lex::lex(path, text)?,
        at: 0,
    };
    let mut d = blocks::function_block(&mut p)?;
    let inputs = build::inputs(path, &mut d)?;
    let out = build::outputs(path, &mut d)?;
    let (kind, defuzz) = build::defuzz(path, &out)?;
    let methods = build::methods(path, kind, &d.settings)?;
    let rules = d
        .rules
        .iter()
        .map(|(l, toks)| rule::rule(path, *l, toks, &inputs, &out.outputs))
        .collect::<Result<Vec<_>>>()?;
    let fis = Fis {
        name: d.name,
        kind,
        inputs,
        outputs: out.outputs,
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
    // Rules here name MFs: a repeated name would have bound to the first of them.
    fis.check_unique_mf_names().map_err(|e| e.in_file(path))?;
    Ok((fis, out.warnings))
}
