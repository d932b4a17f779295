//! FCL's tokens: words, numbers, the symbols `:=` `..` `:` `;` `(` `)` `,`; comments
//! `//`, `(* *)` and `/* */` skipped; and the cursor the block parsers read them with.

use std::path::Path;

use crate::error::{clip, Error, Result};

/// A token.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Tok {
    /// A name or keyword.
    Word(String),
    /// A finite number.
    Num(f64),
    /// A symbol.
    Sym(&'static str),
}

const SYMBOLS: [&str; 7] = [":=", "..", ":", ";", "(", ")", ","];

/// The tokens of `text`, each with its line.
pub(super) fn lex(path: &Path, text: &str) -> Result<Vec<(usize, Tok)>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let (mut i, mut line) = (0usize, 1usize);
    while i < b.len() {
        let c = b[i];
        if c == b'\n' {
            line += 1;
            i += 1;
        } else if c.is_ascii_whitespace() {
            i += 1;
        } else if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"(*") || b[i..].starts_with(b"/*") {
            i = comment(path, b, i, &mut line)?;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let s = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push((line, Tok::Word(text[s..i].to_string())));
        } else if starts_number(b, i) {
            let end = number_end(b, i);
            out.push((line, Tok::Num(number(path, line, &text[i..end])?)));
            i = end;
        } else {
            let Some(sym) = SYMBOLS
                .into_iter()
                .find(|s| b[i..].starts_with(s.as_bytes()))
            else {
                let ch = text[i..].chars().next().unwrap_or('?');
                return Err(Error::file(
                    path,
                    Some(line),
                    format!("unexpected `{}`", clip(&ch.to_string())),
                ));
            };
            out.push((line, Tok::Sym(sym)));
            i += sym.len();
        }
    }
    Ok(out)
}

/// Skips the block comment opening at `i` (`(* … *)` or `/* … */`), counting its lines;
/// returns where it ends.
fn comment(path: &Path, b: &[u8], mut i: usize, line: &mut usize) -> Result<usize> {
    let close: &[u8] = if b[i] == b'(' { b"*)" } else { b"*/" };
    let start = *line;
    i += 2;
    while i < b.len() && !b[i..].starts_with(close) {
        if b[i] == b'\n' {
            *line += 1;
        }
        i += 1;
    }
    if i >= b.len() {
        return Err(Error::file(path, Some(start), "unterminated comment"));
    }
    Ok(i + 2)
}

fn starts_number(b: &[u8], i: usize) -> bool {
    let c = b[i];
    c.is_ascii_digit()
        || ((c == b'-' || c == b'+' || c == b'.')
            && i + 1 < b.len()
            && (b[i + 1].is_ascii_digit() || b[i + 1] == b'.'))
            && !b[i..].starts_with(b"..")
}

/// Where the number starting at `i` ends: sign, digits, a fraction (not a `..`), an
/// exponent when digits follow it.
fn number_end(b: &[u8], mut i: usize) -> usize {
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    if b[i] == b'-' || b[i] == b'+' {
        i += 1;
    }
    i = digits(i);
    if i + 1 < b.len() && b[i] == b'.' && b[i + 1] != b'.' {
        i = digits(i + 1);
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'-' || b[j] == b'+') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            i = digits(j);
        }
    }
    i
}

fn number(path: &Path, line: usize, s: &str) -> Result<f64> {
    let v: f64 = s
        .parse()
        .map_err(|_| Error::file(path, Some(line), format!("`{}` is not a number", clip(s))))?;
    if !v.is_finite() {
        return Err(Error::file(
            path,
            Some(line),
            format!("`{}` is not finite", clip(s)),
        ));
    }
    Ok(v)
}

/// A cursor over the tokens, for the block parsers; its errors name the line it is on.
pub(super) struct P<'a> {
    pub(super) path: &'a Path,
    pub(super) toks: Vec<(usize, Tok)>,
    pub(super) at: usize,
}

impl P<'_> {
    pub(super) fn line(&self) -> usize {
        self.toks
            .get(self.at)
            .or(self.toks.last())
            .map_or(1, |t| t.0)
    }
    pub(super) fn err(&self, m: impl Into<String>) -> Error {
        Error::file(self.path, Some(self.line()), m.into())
    }
    pub(super) fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.at).map(|t| &t.1)
    }
    pub(super) fn next(&mut self) -> Result<Tok> {
        let t =
            self.toks.get(self.at).map(|t| t.1.clone()).ok_or_else(|| {
                Error::file(self.path, Some(self.line()), "unexpected end of file")
            })?;
        self.at += 1;
        Ok(t)
    }
    pub(super) fn is_word(&self, w: &str) -> bool {
        matches!(self.peek(), Some(Tok::Word(x)) if x.eq_ignore_ascii_case(w))
    }
    pub(super) fn word(&mut self) -> Result<String> {
        match self.next()? {
            Tok::Word(w) => Ok(w),
            t => {
                self.at -= 1;
                Err(self.err(format!("expected a name, found {}", show(&t))))
            }
        }
    }
    pub(super) fn keyword(&mut self, w: &str) -> Result<()> {
        if self.is_word(w) {
            self.at += 1;
            Ok(())
        } else {
            let found = self.peek().map_or("the end of the file".to_string(), show);
            Err(self.err(format!("expected {w}, found {found}")))
        }
    }
    pub(super) fn sym(&mut self, s: &str) -> Result<()> {
        match self.peek() {
            Some(Tok::Sym(x)) if *x == s => {
                self.at += 1;
                Ok(())
            }
            other => {
                let found = other.map_or("the end of the file".to_string(), show);
                Err(self.err(format!("expected `{s}`, found {found}")))
            }
        }
    }
    pub(super) fn is_sym(&self, s: &str) -> bool {
        matches!(self.peek(), Some(Tok::Sym(x)) if *x == s)
    }
    pub(super) fn num(&mut self) -> Result<f64> {
        match self.next()? {
            Tok::Num(v) => Ok(v),
            t => {
                self.at -= 1;
                Err(self.err(format!("expected a number, found {}", show(&t))))
            }
        }
    }
}

pub(super) fn show(t: &Tok) -> String {
    match t {
        Tok::Word(w) => format!("`{}`", clip(w)),
        Tok::Num(v) => format!("`{v}`"),
        Tok::Sym(s) => format!("`{s}`"),
    }
}
