//! Reading JSON into typed values with errors that name the file, the line and the field
//! (`variants[2].design.z.wn`): serde_json reports only the line and column, so the
//! field path comes from serde_path_to_error.

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::{Error, Origin, Result};

/// Parses `text` (the contents of `path`) as a `T`.
pub fn from_str<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        let message = strip_position(&inner.to_string());
        Error::Input {
            origin: Origin::File {
                path: path.to_path_buf(),
                line: Some(inner.line()).filter(|l| *l > 0),
                field: (field != "." && !field.is_empty()).then_some(field),
            },
            message,
        }
    })?;
    Ok(value)
}

/// Converts `value`, the field `prefix` of `path`, to a `T` (no line: the value is
/// already parsed).
pub fn from_value<T: DeserializeOwned>(
    path: &Path,
    prefix: &str,
    value: serde_json::Value,
) -> Result<T> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let field = e.path().to_string();
        let field = if field == "." || field.is_empty() {
            prefix.to_string()
        } else {
            format!("{prefix}.{field}")
        };
        Error::field(path, field, strip_position(&e.into_inner().to_string()))
    })
}

/// Reads `path` as a `T`.
pub fn read<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    from_str(path, &text)
}

/// serde_json's message without its " at line L column C" (the origin names the line).
fn strip_position(m: &str) -> String {
    match m.rfind(" at line ") {
        Some(i) if m[i..].contains(" column ") => m[..i].to_string(),
        _ => m.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        wn: f64,
    }

    #[derive(serde::Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Outer {
        loops: Vec<Inner>,
    }

    #[test]
    fn errors_name_line_and_field() {
        let e = from_str::<Outer>(
            Path::new("f.json"),
            "{\"loops\": [{\"wn\": 1},\n {\"wn\": \"x\"}]}",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("f.json:2: field `loops[1].wn`: invalid type"),
            "{e}"
        );
        assert!(!e.contains("column"), "{e}");
    }
}
