//! The `no_std` Rust backend: Rust literal syntax (round-trip f32, flat tables) and the
//! template `rust_module.tmpl`, which ships the runtime in `runtime/` verbatim.

use askama::Template;

use crate::emit::{EmitKind, EmitModel};
use crate::rt::{FIS_SRC, LUT_SRC, MATH_SRC};
use crate::view::{build, Syntax, View};
use crate::CodegenError;

/// A Rust f32 literal that parses back to the same value.
pub fn rfloat(v: f32) -> String {
    format!("{v:?}")
}

const RUST: Syntax = Syntax {
    float: rfloat,
    group: ("[", "]"),
    nested_rows: false,
};

#[derive(Template)]
#[template(path = "rust_module.tmpl", escape = "none")]
struct Module<'a> {
    m: &'a View,
}

/// `<name>.rs`.
pub fn render(e: &EmitModel) -> Result<Vec<(String, String)>, CodegenError> {
    let runtime = match e.kind {
        EmitKind::Eval(_) => format!("{}\n{}", MATH_SRC.trim_end(), FIS_SRC.trim_end()),
        EmitKind::Lut(_) => LUT_SRC.trim_end().to_string(),
    };
    let v = build(e, &RUST, runtime);
    Ok(vec![(format!("{}.rs", e.name), Module { m: &v }.render()?)])
}
