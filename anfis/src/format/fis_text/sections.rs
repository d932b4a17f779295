//! The `.fis` text as sections: `[Name]` headers, `Key=Value` lines (a key given twice
//! in a section is refused, naming both lines), `MFj=` lines in order, the `[Rules]`
//! body as lines; and the value syntaxes (`'quoted'`, `[numbers]`, `'name':'type',[…]`).

use std::collections::BTreeMap;
use std::path::Path;

use crate::error::{clip, Error, Result};

/// One section as written.
pub(super) struct Section {
    pub(super) line: usize,
    pub(super) keys: BTreeMap<String, (usize, String)>,
    pub(super) mfs: Vec<(usize, usize, String)>,
    pub(super) body: Vec<(usize, String)>,
}

/// The sections of a file, by name.
pub(super) struct Sections<'a> {
    pub(super) path: &'a Path,
    pub(super) by_name: BTreeMap<String, Section>,
}

impl<'a> Sections<'a> {
    /// Reads the sections of `text`.
    pub(super) fn read(path: &'a Path, text: &str) -> Result<Sections<'a>> {
        let mut s = Sections {
            path,
            by_name: BTreeMap::new(),
        };
        let mut current: Option<String> = None;
        for (k, raw) in text.lines().enumerate() {
            let line = k + 1;
            let l = raw.trim();
            if l.is_empty() || l.starts_with('%') || l.starts_with('#') {
                continue;
            }
            if l.starts_with('[') && l.ends_with(']') && !l.contains('=') {
                let name = l[1..l.len() - 1].trim().to_string();
                s.open(line, &name)?;
                current = Some(name);
                continue;
            }
            let Some(name) = &current else {
                return Err(Error::file(
                    path,
                    Some(line),
                    "text before the first [section]",
                ));
            };
            s.line(line, name, l)?;
        }
        Ok(s)
    }

    fn open(&mut self, line: usize, name: &str) -> Result<()> {
        if self.by_name.contains_key(name) {
            return Err(Error::file(
                self.path,
                Some(line),
                format!("section [{}] appears twice", clip(name)),
            ));
        }
        let sec = Section {
            line,
            keys: BTreeMap::new(),
            mfs: Vec::new(),
            body: Vec::new(),
        };
        self.by_name.insert(name.to_string(), sec);
        Ok(())
    }

    fn line(&mut self, line: usize, name: &str, l: &str) -> Result<()> {
        let path = self.path;
        let sec = self.by_name.get_mut(name).expect("current section exists");
        if name == "Rules" {
            sec.body.push((line, l.to_string()));
            return Ok(());
        }
        let (key, value) = l.split_once('=').ok_or_else(|| {
            Error::file(
                path,
                Some(line),
                format!("expected Key=Value, got `{}`", clip(l)),
            )
        })?;
        let key = key.trim();
        if let Some(j) = key.strip_prefix("MF").and_then(|n| n.parse::<usize>().ok()) {
            sec.mfs.push((line, j, value.trim().to_string()));
        } else if let Some((first, _)) = sec.keys.get(key) {
            return Err(Error::file(
                path,
                Some(line),
                format!(
                    "[{}] {} appears twice (first on line {first})",
                    clip(name),
                    clip(key)
                ),
            ));
        } else {
            sec.keys
                .insert(key.to_string(), (line, value.trim().to_string()));
        }
        Ok(())
    }

    /// The section `name`.
    pub(super) fn get(&self, name: &str) -> Result<&Section> {
        self.by_name
            .get(name)
            .ok_or_else(|| Error::file(self.path, None, format!("missing section [{name}]")))
    }

    /// How many of `[<prefix>1]`, `[<prefix>2]`, … the file holds in a row.
    pub(super) fn numbered(&self, prefix: &str) -> usize {
        (1..)
            .take_while(|i| self.by_name.contains_key(&format!("{prefix}{i}")))
            .count()
    }

    /// The value of `key` in section `s` (named `sname`), with its line.
    pub(super) fn value(&self, s: &Section, sname: &str, key: &str) -> Result<(usize, String)> {
        s.keys
            .get(key)
            .cloned()
            .ok_or_else(|| Error::file(self.path, Some(s.line), format!("[{sname}] has no {key}")))
    }

    /// The count `key` of section `s`.
    pub(super) fn count(&self, s: &Section, sname: &str, key: &str) -> Result<usize> {
        let (line, v) = self.value(s, sname, key)?;
        v.trim().parse::<usize>().map_err(|_| {
            Error::file(
                self.path,
                Some(line),
                format!("{key}=`{}` is not a count", clip(&v)),
            )
        })
    }

    /// The quoted text of `key` in section `s`, when given.
    pub(super) fn text(&self, s: &Section, key: &str) -> Result<Option<String>> {
        s.keys
            .get(key)
            .map(|(l, v)| quoted(self.path, *l, v))
            .transpose()
    }
}

/// A `'quoted'` value (or a bare word, as older files write methods): the text between
/// the quotes, which may not itself hold a quote (the format has no escape for one).
pub(super) fn quoted(path: &Path, line: usize, v: &str) -> Result<String> {
    let v = v.trim();
    let Some(rest) = v.strip_prefix('\'') else {
        if v.contains('\'') {
            return Err(Error::file(path, Some(line), "a quote inside an unquoted value (a name cannot hold a quote: the .fis format has no escape for one)"));
        }
        return Ok(v.to_string());
    };
    match rest.find('\'') {
        Some(end) if end + 1 == rest.len() => Ok(rest[..end].to_string()),
        Some(_) => Err(Error::file(path, Some(line), "text after the closing quote (a name cannot hold a quote: the .fis format has no escape for one)")),
        None => Err(Error::file(path, Some(line), "unterminated quote")),
    }
}

/// Splits `'name':'type',[params]` (quotes may hold `:` and `,`).
pub(super) fn mf_parts(path: &Path, line: usize, v: &str) -> Result<(String, String, String)> {
    let bad = || {
        Error::file(
            path,
            Some(line),
            format!("expected 'name':'type',[params], got `{}`", clip(v)),
        )
    };
    let take = |s: &str| -> Result<(String, usize)> {
        let s = s.trim_start();
        let lead = s.len();
        let r = s.strip_prefix('\'').ok_or_else(bad)?;
        let end = r
            .find('\'')
            .ok_or_else(|| Error::file(path, Some(line), "unterminated quote"))?;
        Ok((r[..end].to_string(), lead - (r.len() - end - 1)))
    };
    let (name, used) = take(v)?;
    let rest = v.trim_start()[used..]
        .trim_start()
        .strip_prefix(':')
        .ok_or_else(bad)?;
    let (ty, used) = take(rest)?;
    let rest = rest.trim_start()[used..]
        .trim_start()
        .strip_prefix(',')
        .ok_or_else(bad)?;
    Ok((name, ty, rest.to_string()))
}

pub(super) fn numbers(path: &Path, line: usize, text: &str) -> Result<Vec<f64>> {
    let t = text.trim();
    let inner = t
        .strip_prefix('[')
        .and_then(|s| s.strip_suffix(']'))
        .ok_or_else(|| {
            Error::file(
                path,
                Some(line),
                format!("expected [numbers], got `{}`", clip(t)),
            )
        })?;
    inner
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .map(|s| {
            let v: f64 = s.parse().map_err(|_| {
                Error::file(path, Some(line), format!("`{}` is not a number", clip(s)))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(Error::file(
                    path,
                    Some(line),
                    format!("`{}` is not finite", clip(s)),
                ))
            }
        })
        .collect()
}
