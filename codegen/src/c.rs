//! The C99 backend: C literal syntax (round-trip floats with an `f` suffix, 2-D tables)
//! and the templates `c_header.tmpl` and `c_source.tmpl`.

use askama::Template;

use crate::emit::EmitModel;
use crate::view::{build, Syntax, View};
use crate::CodegenError;

/// A C float literal that parses back to the same f32.
pub fn cfloat(v: f32) -> String {
    // Rust's `{:?}` is the shortest string that round-trips through f32 and always has a
    // '.' or an exponent, so appending `f` gives a valid C float constant.
    format!("{v:?}f")
}

const C: Syntax = Syntax {
    float: cfloat,
    group: ("{", "}"),
    nested_rows: true,
};

#[derive(Template)]
#[template(path = "c_header.tmpl", escape = "none")]
struct Header<'a> {
    m: &'a View,
}

#[derive(Template)]
#[template(path = "c_source.tmpl", escape = "none")]
struct Source<'a> {
    m: &'a View,
}

/// `<name>.h` and `<name>.c`.
pub fn render(e: &EmitModel) -> Result<Vec<(String, String)>, CodegenError> {
    let v = build(e, &C, String::new());
    Ok(vec![
        (format!("{}.h", v.name), Header { m: &v }.render()?),
        (format!("{}.c", v.name), Source { m: &v }.render()?),
    ])
}
