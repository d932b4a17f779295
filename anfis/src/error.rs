//! The library's error type.
//!
//! Every error that a user's input can cause is an [`Error::Input`]: it names where the
//! problem is — a file with its line or field, a field of a value not yet tied to a file,
//! or a command-line flag — and the binary maps it to exit code 2. Library code names
//! fields (`train.mfs`); only the command-line layer turns them into flags (`--mfs`).
//! Nothing in the library panics on user input.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where in the user's input a problem was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// A file, optionally with a line (1-based) or a field path.
    File {
        /// The file's path as the user gave it.
        path: PathBuf,
        /// Line number (1-based), when known.
        line: Option<usize>,
        /// Field path such as `loops.z.kp`, when known.
        field: Option<String>,
    },
    /// A field of a value that is not (yet) tied to a file, such as `step_size`.
    Field(String),
    /// A command-line flag such as `--init`.
    Flag(String),
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Origin::File { path, line, field } => {
                write!(f, "{}", path.display())?;
                if let Some(l) = line {
                    write!(f, ":{l}")?;
                }
                if let Some(k) = field {
                    write!(f, ": field `{k}`")?;
                }
                Ok(())
            }
            Origin::Field(field) => write!(f, "field `{field}`"),
            Origin::Flag(flag) => write!(f, "{flag}"),
        }
    }
}

/// Errors of the anfis library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The user's input is malformed or out of range.
    #[error("{origin}: {message}")]
    Input {
        /// Where the problem is.
        origin: Origin,
        /// What is wrong, in one sentence.
        message: String,
    },
    /// Reading or writing a file failed.
    // Not a `#[source]`: the message already holds the OS error, and a source would make
    // an error chain print it twice.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file involved.
        path: PathBuf,
        /// The operating-system error.
        error: std::io::Error,
    },
    /// A simulated flight was lost (`anfis_flight::quad::loss`): when and why, as text —
    /// the flight itself carries the typed `Loss`.
    #[error("flight {0}")]
    Lost(String),
    /// A numerical routine failed where it should not (a bug or a degenerate problem).
    #[error("numerical failure: {0}")]
    Numeric(String),
}

/// Shorthand result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Whether `c` may appear as itself in a message or a name: not a control character,
/// a bidirectional override or isolate, a line or paragraph separator, or a zero-width
/// character (each can make printed text say something it does not).
pub fn is_shown(c: char) -> bool {
    !(c.is_control()
        || matches!(c, '\u{2028}' | '\u{2029}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}' | '\u{200b}'..='\u{200f}' | '\u{061c}' | '\u{feff}'))
}

/// `s` with every character that is not [`is_shown`] (but `keep`) written `\u{XXXX}`,
/// cut at `max_bytes` with `…`.
fn escaped(s: &str, max_bytes: usize, keep: &[char]) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if out.len() >= max_bytes {
            out.push('…');
            break;
        }
        if is_shown(c) || keep.contains(&c) {
            out.push(c);
        } else {
            out.push_str(&format!("\\u{{{:04x}}}", c as u32));
        }
    }
    out
}

/// A number as a message quotes it: its shortest round-trip form when that is at most
/// 16 characters, else in scientific notation with seven significant digits (a `1e300`
/// read from a file is not printed as 301 digits).
pub fn num(v: f64) -> String {
    let s = format!("{v}");
    if s.len() <= 16 {
        s
    } else {
        format!("{v:.6e}")
    }
}

/// At most 60 characters of `s`, unprintable ones escaped, for quoting user text in a
/// message (a 100 MB cell is not echoed whole, a newline or a bidi override not shown).
pub fn clip(s: &str) -> String {
    const N: usize = 60;
    match s.char_indices().nth(N) {
        None => escaped(s, usize::MAX, &[]),
        Some((i, _)) => format!("{}…", escaped(&s[..i], usize::MAX, &[])),
    }
}

/// A message or field cut to about 400 bytes with unprintable characters (but line
/// breaks) escaped: the backstop behind [`clip`] for any site that quotes user text whole.
pub(crate) fn bounded(s: String) -> String {
    if s.len() <= 400 && s.chars().all(|c| is_shown(c) || c == '\n') {
        s
    } else {
        escaped(&s, 400, &['\n'])
    }
}

impl Error {
    /// An input error in a file, with an optional line.
    pub fn file(path: &Path, line: Option<usize>, message: impl Into<String>) -> Self {
        Error::Input {
            origin: Origin::File {
                path: path.to_path_buf(),
                line,
                field: None,
            },
            message: bounded(message.into()),
        }
    }

    /// An input error in a named field of a file.
    pub fn field(path: &Path, field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Input {
            origin: Origin::File {
                path: path.to_path_buf(),
                line: None,
                field: Some(bounded(field.into())),
            },
            message: bounded(message.into()),
        }
    }

    /// An input error in a field of a value (anchored to a file later with
    /// [`Error::in_file`], or to a flag with [`Error::as_flag`]).
    pub fn at(field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Input {
            origin: Origin::Field(bounded(field.into())),
            message: bounded(message.into()),
        }
    }

    /// An input error in a command-line flag.
    pub fn flag(flag: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Input {
            origin: Origin::Flag(bounded(flag.into())),
            message: bounded(message.into()),
        }
    }

    /// An I/O error on a path.
    pub fn io(path: &Path, error: std::io::Error) -> Self {
        Error::Io {
            path: path.to_path_buf(),
            error,
        }
    }

    /// Re-anchors an error found in a field of a value to the file it came from.
    pub fn in_file(self, path: &Path) -> Self {
        match self {
            Error::Input {
                origin: Origin::Field(field),
                message,
            } => Error::field(path, field, message),
            other => other,
        }
    }

    /// Puts `prefix.` in front of the field an error names (`mfs` → `train.mfs`).
    pub fn within(self, prefix: &str) -> Self {
        match self {
            Error::Input {
                origin: Origin::Field(field),
                message,
            } => Error::at(format!("{prefix}.{field}"), message),
            Error::Input {
                origin:
                    Origin::File {
                        path,
                        line,
                        field: Some(field),
                    },
                message,
            } => Error::Input {
                origin: Origin::File {
                    path,
                    line,
                    field: Some(format!("{prefix}.{field}")),
                },
                message,
            },
            other => other,
        }
    }

    /// The field prefixed by `prefix` and a space (`attitude wn`), for errors of a flag's
    /// value that has parts; an empty field becomes `prefix` itself.
    pub fn within_flag(self, prefix: &str) -> Self {
        match self {
            Error::Input {
                origin: Origin::Field(field),
                message,
            } => Error::at(
                if field.is_empty() {
                    prefix.to_string()
                } else {
                    format!("{prefix} {field}")
                },
                message,
            ),
            other => other,
        }
    }

    /// Turns an error in a field into one in the flag `flag(field)` names; fields with
    /// no flag keep their name.
    pub fn as_flag(self, flag: impl Fn(&str) -> Option<String>) -> Self {
        match self {
            Error::Input {
                origin: Origin::Field(field),
                message,
            } => match flag(&field) {
                Some(f) => Error::flag(f, message),
                None => Error::at(field, message),
            },
            other => other,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_anchored_prefixed_and_mapped() {
        let e = Error::at("mfs", "bad")
            .within("train")
            .in_file(Path::new("p.json"));
        assert_eq!(e.to_string(), "p.json: field `train.mfs`: bad");
        let e =
            Error::at("step_size", "bad").as_flag(|f| Some(format!("--{}", f.replace('_', "-"))));
        assert_eq!(e.to_string(), "--step-size: bad");
        assert_eq!(Error::at("x", "bad").to_string(), "field `x`: bad");
    }
}
