//! Names that reach generated sources, `.fis` files, CSV headers and messages: one
//! line of printable text, bounded. A leaf, so that the CSV reader and the fuzzy
//! systems share one rule.

use crate::error::{Error, Result};

/// Longest name, in characters.
pub const MAX_NAME_CHARS: usize = 256;

/// Checks that a name is one line of printable text: names reach generated sources,
/// `.fis` files and messages, and a newline, a control character or a bidirectional
/// override there could end a comment or make text display as something it is not.
pub fn check_label(at: &str, name: &str) -> Result<()> {
    if name.chars().count() > MAX_NAME_CHARS {
        return Err(Error::at(
            at,
            format!("is longer than {MAX_NAME_CHARS} characters"),
        ));
    }
    let bad = name.chars().find(|&c| !crate::error::is_shown(c));
    if let Some(c) = bad {
        return Err(Error::at(
            at,
            format!(
                "`{}` contains U+{:04X}, which is not printable text: names must be one line of printable characters",
                crate::error::clip(name),
                c as u32
            ),
        ));
    }
    Ok(())
}
