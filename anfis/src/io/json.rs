//! The one strict reader of every JSON input (configs, plants, gains, timings, models):
//! typed values with errors that name the file, the line and the field
//! (`variants[2].design.z.wn`) — serde_json reports only the line and column, so the
//! field path comes from serde_path_to_error. Strict: one JSON value and nothing after
//! it, no object that repeats a key, and named fields where the type has them (serde
//! would also fill a struct from an array by position, so `[1, 2]` would silently be a
//! configuration).

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::Serialize;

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

/// Parses `text` (the contents of `path`) as a `T`: one JSON value and nothing after it;
/// an object that repeats a key, or an array where `T` has named fields, is an error.
pub fn from_str<T: DeserializeOwned + Serialize>(path: &Path, text: &str) -> Result<T> {
    check_unique_keys(path, text)?;
    let given: serde_json::Value =
        serde_json::from_str(text).map_err(|e| Error::file(path, Some(e.line()), e.to_string()))?;
    let value: T = from_str_lenient(path, text).map_err(|e| {
        // Every value read here is an object: an array whose elements did not fit is
        // said as what it is.
        if given.is_array() {
            positional_error(path, "")
        } else {
            e
        }
    })?;
    check_named(path, &given, &value)?;
    Ok(value)
}

fn positional_error(path: &Path, field: &str) -> Error {
    Error::Input {
        origin: Origin::File {
            path: path.to_path_buf(),
            line: None,
            field: (!field.is_empty()).then(|| bounded(field.to_string())),
        },
        message: format!(
            "{} an array where named fields are expected: write it as an object {{\"name\": value, …}}",
            if field.is_empty() { "the file is" } else { "is" }
        ),
    }
}

/// Fails, naming the field, where `given` holds an array and `T`'s value an object:
/// serde fills a struct from an array by position, which no configuration means.
fn check_named<T: Serialize>(path: &Path, given: &serde_json::Value, typed: &T) -> Result<()> {
    let Ok(typed) = serde_json::to_value(typed) else {
        return Ok(());
    };
    match positional(given, &typed, String::new()) {
        Some(field) => Err(positional_error(path, &field)),
        None => Ok(()),
    }
}

/// The path of the first array of `given` that the typed value holds as an object.
fn positional(given: &serde_json::Value, typed: &serde_json::Value, at: String) -> Option<String> {
    use serde_json::Value::{Array, Object};
    match (given, typed) {
        (Array(_), Object(_)) => Some(at),
        (Object(g), Object(t)) => g.iter().find_map(|(k, v)| {
            let sub = if at.is_empty() {
                k.clone()
            } else {
                format!("{at}.{k}")
            };
            t.get(k).and_then(|tv| positional(v, tv, sub))
        }),
        (Array(g), Array(t)) => g
            .iter()
            .zip(t)
            .enumerate()
            .find_map(|(i, (v, tv))| positional(v, tv, format!("{at}[{i}]"))),
        _ => None,
    }
}

fn from_str_lenient<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(&mut *de).map_err(|e| {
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
    // Text after the value (a second object, a stray word) would be ignored silently.
    de.end().map_err(|e| {
        Error::file(
            path,
            Some(e.line()),
            "text after the JSON value: a file holds one value",
        )
    })?;
    Ok(value)
}

/// Converts `value`, the field `prefix` of `path`, to a `T` (no line: the value is
/// already parsed).
pub fn from_value<T: DeserializeOwned + Serialize>(
    path: &Path,
    prefix: &str,
    value: serde_json::Value,
) -> Result<T> {
    let given = value.clone();
    let typed: T = serde_path_to_error::deserialize(value).map_err(|e| {
        let field = e.path().to_string();
        let field = if field == "." || field.is_empty() {
            prefix.to_string()
        } else {
            format!("{prefix}.{field}")
        };
        Error::field(path, field, strip_position(&e.into_inner().to_string()))
    })?;
    if let Ok(t) = serde_json::to_value(&typed) {
        if let Some(field) = positional(&given, &t, prefix.to_string()) {
            return Err(Error::field(
                path,
                field,
                "is an array where named fields are expected: write it as an object",
            ));
        }
    }
    Ok(typed)
}

/// Reads `path` as a `T`.
pub fn read<T: DeserializeOwned + Serialize>(path: &Path) -> Result<T> {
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

    #[derive(serde::Deserialize, serde::Serialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        wn: f64,
    }

    #[derive(serde::Deserialize, serde::Serialize, Debug)]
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

    #[test]
    fn one_value_with_named_fields() {
        let p = Path::new("f.json");
        let ok = r#"{"loops": [{"wn": 1}]}"#;
        assert!(from_str::<Outer>(p, ok).is_ok());
        for (text, want) in [
            (r#"{"loops": []} x"#, "text after the JSON value"),
            (r#"{"loops": []}{"loops": []}"#, "text after the JSON value"),
            (
                r#"[[{"wn": 1}]]"#,
                "the file is an array where named fields",
            ),
            (r#"{"loops": [[2]]}"#, "field `loops[0]`: is an array"),
        ] {
            let e = from_str::<Outer>(p, text).unwrap_err().to_string();
            assert!(e.contains(want), "{text}: {e}");
        }
    }
}
