//! Reading JSON into typed values with errors that name the file, the line and the field
//! (`variants[2].design.z.wn`): serde_json reports only the line and column, so the
//! field path comes from serde_path_to_error.

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::{bounded, Error, Origin, Result};

/// Walks any JSON value and fails on an object that names a key twice (serde_json keeps
/// the last silently, and a typed field that appears twice would hide the first).
struct Unique;

impl<'de> serde::Deserialize<'de> for Unique {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(UniqueVisitor)
    }
}

struct UniqueVisitor;

impl<'de> serde::de::Visitor<'de> for UniqueVisitor {
    type Value = Unique;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("any JSON value")
    }
    fn visit_bool<E>(self, _: bool) -> std::result::Result<Unique, E> {
        Ok(Unique)
    }
    fn visit_i64<E>(self, _: i64) -> std::result::Result<Unique, E> {
        Ok(Unique)
    }
    fn visit_u64<E>(self, _: u64) -> std::result::Result<Unique, E> {
        Ok(Unique)
    }
    fn visit_f64<E>(self, _: f64) -> std::result::Result<Unique, E> {
        Ok(Unique)
    }
    fn visit_str<E>(self, _: &str) -> std::result::Result<Unique, E> {
        Ok(Unique)
    }
    fn visit_unit<E>(self) -> std::result::Result<Unique, E> {
        Ok(Unique)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(
        self,
        mut s: A,
    ) -> std::result::Result<Unique, A::Error> {
        while s.next_element::<Unique>()?.is_some() {}
        Ok(Unique)
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(
        self,
        mut m: A,
    ) -> std::result::Result<Unique, A::Error> {
        let mut seen = std::collections::BTreeSet::new();
        while let Some(k) = m.next_key::<String>()? {
            if seen.contains(&k) {
                return Err(serde::de::Error::custom(format!(
                    "key `{}` appears twice in one object",
                    crate::error::clip(&k)
                )));
            }
            m.next_value::<Unique>()?;
            seen.insert(k);
        }
        Ok(Unique)
    }
}

/// Fails, naming the line and the object, when any object of `text` repeats a key.
pub fn check_unique_keys(path: &Path, text: &str) -> Result<()> {
    from_str_lenient::<Unique>(path, text).map(|_| ())
}

/// Parses `text` (the contents of `path`) as a `T`; an object that repeats a key is an
/// error.
pub fn from_str<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T> {
    check_unique_keys(path, text)?;
    from_str_lenient(path, text)
}

fn from_str_lenient<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        let message = strip_position(&inner.to_string());
        Error::Input {
            origin: Origin::File {
                path: path.to_path_buf(),
                line: Some(inner.line()).filter(|l| *l > 0),
                field: (field != "." && !field.is_empty()).then(|| bounded(field)),
            },
            message: bounded(message),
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
    let text = crate::io::read_text(path)?;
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
