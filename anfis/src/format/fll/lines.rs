//! FLL as lines: top-level blocks (`Engine:`, `InputVariable:`, `OutputVariable:`,
//! `RuleBlock:`) and their indented `key: value` properties, `#` comments dropped. A
//! property other than `term` and `rule` given twice in one block is refused with both
//! lines, as `.fis` refuses a repeated key: the last would otherwise silently win.

use std::path::Path;

use crate::error::{clip, Error, Result};

/// One `key: value` line.
pub(super) struct Prop {
    pub(super) line: usize,
    pub(super) key: String,
    pub(super) value: String,
}

/// A top-level block (`InputVariable: name` and its properties).
pub(super) struct Block {
    pub(super) line: usize,
    pub(super) kind: String,
    pub(super) name: String,
    pub(super) props: Vec<Prop>,
}

/// The properties that may be repeated in a block: one per term, one per rule.
const LISTS: [&str; 2] = ["term", "rule"];

/// The blocks of `text`, in order.
pub(super) fn blocks(path: &Path, text: &str) -> Result<Vec<Block>> {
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
        if !raw.starts_with(char::is_whitespace) {
            out.push(block(path, line, key, value)?);
            continue;
        }
        let b = out
            .last_mut()
            .ok_or_else(|| Error::file(path, Some(line), "a property before the first block"))?;
        if let Some(first) = b
            .props
            .iter()
            .find(|p| p.key == key && !LISTS.contains(&p.key.as_str()))
        {
            return Err(Error::file(
                path,
                Some(line),
                format!(
                    "`{}` given a second time in {} `{}` (first on line {}): a property is given once",
                    clip(&key),
                    b.kind,
                    clip(&b.name),
                    first.line
                ),
            ));
        }
        b.props.push(Prop { line, key, value });
    }
    Ok(out)
}

fn block(path: &Path, line: usize, kind: String, name: String) -> Result<Block> {
    match kind.as_str() {
        "Engine" | "InputVariable" | "OutputVariable" | "RuleBlock" => Ok(Block {
            line,
            kind,
            name,
            props: Vec::new(),
        }),
        _ => Err(Error::file(
            path,
            Some(line),
            format!(
                "`{}` is not an FLL block (Engine, InputVariable, OutputVariable, RuleBlock)",
                clip(&kind)
            ),
        )),
    }
}

/// The numbers of `words`, each finite, or an error naming the line.
pub(super) fn numbers(path: &Path, line: usize, words: &[&str]) -> Result<Vec<f64>> {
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
