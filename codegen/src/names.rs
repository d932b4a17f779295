//! Symbol names: a generated name must be a C identifier and not a keyword of C, C++ or Rust.

use crate::CodegenError;

const KEYWORDS: &[&str] = &[
    // C and C++
    "auto",
    "break",
    "case",
    "char",
    "const",
    "continue",
    "default",
    "do",
    "double",
    "else",
    "enum",
    "extern",
    "float",
    "for",
    "goto",
    "if",
    "inline",
    "int",
    "long",
    "register",
    "restrict",
    "return",
    "short",
    "signed",
    "sizeof",
    "static",
    "struct",
    "switch",
    "typedef",
    "union",
    "unsigned",
    "void",
    "volatile",
    "while",
    "bool",
    "class",
    "delete",
    "new",
    "namespace",
    "operator",
    "private",
    "protected",
    "public",
    "template",
    "this",
    "throw",
    "try",
    "catch",
    "virtual",
    "friend",
    "using",
    "typename",
    "explicit",
    "mutable",
    "true",
    "false",
    // Rust
    "as",
    "crate",
    "dyn",
    "fn",
    "impl",
    "in",
    "let",
    "loop",
    "match",
    "mod",
    "move",
    "mut",
    "pub",
    "ref",
    "self",
    "super",
    "trait",
    "type",
    "unsafe",
    "use",
    "where",
    "async",
    "await",
    "abstract",
    "become",
    "box",
    "final",
    "macro",
    "override",
    "priv",
    "typeof",
    "unsized",
    "yield",
    "core",
    "std",
];

/// The C standard library's headers (C89 through C23), without `.h`: a generated
/// `<name>.h` of one of these names would shadow the system header for every file
/// compiled with the output directory on its include path.
const C_HEADERS: &[&str] = &[
    "assert",
    "complex",
    "ctype",
    "errno",
    "fenv",
    "float",
    "inttypes",
    "iso646",
    "limits",
    "locale",
    "math",
    "setjmp",
    "signal",
    "stdalign",
    "stdarg",
    "stdatomic",
    "stdbit",
    "stdbool",
    "stdckdint",
    "stddef",
    "stdint",
    "stdio",
    "stdlib",
    "stdnoreturn",
    "string",
    "tgmath",
    "threads",
    "time",
    "uchar",
    "wchar",
    "wctype",
];

/// Checks that `name` can name files, C symbols and a Rust module: a C identifier, not
/// a keyword of C, C++ or Rust, not one C reserves (a leading `_` makes the header guard
/// `_NAME_H`, reserved as `_` and a capital), and not the name of a C standard header.
pub fn check_name(name: &str) -> Result<(), CodegenError> {
    let bad = |m: &str| {
        Err(CodegenError::Option {
            option: "name".into(),
            message: format!("`{name}` {m}"),
        })
    };
    let mut chars = name.chars();
    match chars.next() {
        None => return bad("is empty"),
        Some(c) if !(c.is_ascii_alphabetic() || c == '_') => {
            return bad("is not a C identifier (must start with a letter or _)")
        }
        _ => {}
    }
    if !chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return bad("is not a C identifier (letters, digits and _ only)");
    }
    if KEYWORDS.contains(&name) {
        return bad("is a C, C++ or Rust keyword");
    }
    if name.starts_with('_') {
        return bad("starts with _: C reserves the header guard it makes (_ and a capital) and names with __");
    }
    if C_HEADERS.contains(&name) {
        return bad(
            "is the name of a C standard header: the generated .h would shadow the system header",
        );
    }
    if name.len() > 48 {
        return bad("is longer than 48 characters");
    }
    Ok(())
}

/// Whether a character is shown as itself in a generated comment. Everything else is
/// written as `\u{XXXX}`: ASCII control characters, the C1 controls, Unicode's line and
/// paragraph separators, the bidirectional-override and zero-width characters (which can
/// make a comment display differently from what compiles — "Trojan Source",
/// CVE-2021-42574), the BOM, specials and tags.
fn shown(c: char) -> bool {
    match c {
        ' '..='~' => c != '\\',
        '\u{0}'..='\u{9f}' | '\u{ad}' | '\u{61c}' | '\u{180e}' => false,
        '\u{2000}'..='\u{206f}' | '\u{feff}' | '\u{fff0}'..='\u{ffff}' => false,
        '\u{e0000}'..='\u{e007f}' => false,
        _ => true,
    }
}

/// `text` made safe inside any comment of a generated file — a C `/* … */` block, a C or
/// Rust `//` line, a Rust `///` doc line, a `#` comment of Cargo.toml: one line whose
/// characters cannot end the comment, start a nested one, splice lines (trigraph `??/`) or
/// display as something else. `\` is written `\\` and unshown characters `\u{XXXX}`, so
/// the original text can be read back from the comment; `*/`, `/*` and `??` are broken
/// by a backslash (`*\/`, `/\*`, `?\?`).
pub fn comment_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut prev = '\0';
    for c in text.chars() {
        if c == '\\' {
            out.push_str("\\\\");
        } else if !shown(c) {
            out.push_str(&format!("\\u{{{:04x}}}", c as u32));
        } else {
            if (prev == '*' && c == '/') || (prev == '/' && c == '*') || (prev == '?' && c == '?') {
                out.push('\\');
            }
            out.push(c);
        }
        prev = if shown(c) { c } else { '\0' };
    }
    out
}

/// `text` made a C identifier: other characters become `_`; a leading digit, a leading
/// `_` or an empty result gets the prefix `anfis_`; a keyword or a C header's name gets
/// the suffix `_`; the result is cut to 48 characters. [`check_name`] accepts every result.
pub fn c_identifier(text: &str) -> String {
    let mut s: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit() || c == '_') {
        s.insert_str(0, "anfis_");
    }
    s.truncate(47);
    if KEYWORDS.contains(&s.as_str()) || C_HEADERS.contains(&s.as_str()) {
        s.push('_');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers_made_from_any_text_are_accepted() {
        for t in [
            "altitude",
            "",
            "1x",
            "_x",
            "x */ int y; /*",
            "fn",
            "a\nb",
            "ünïcode",
            "math",
            "stdint",
            &"z".repeat(80),
        ] {
            let id = c_identifier(t);
            assert!(check_name(&id).is_ok(), "{t:?} → {id:?}");
        }
        assert_eq!(c_identifier("altitude"), "altitude");
        assert_eq!(c_identifier("my model"), "my_model");
        assert_eq!(c_identifier("math"), "math_");
        for bad in [
            "_", "_math", "_stdint", "__x", "_X", "math", "errno", "assert", "stdint",
        ] {
            assert!(check_name(bad).is_err(), "{bad}");
        }
    }
}
