//! The files around generated modules: the `no_std` crate that ships them
//! (`generated/rust`), and the C shim and Rust cdylib that give a host a C ABI over the
//! generated controllers (`<name>_ffi_new`, `_ffi_step`, `_ffi_free`) so it can load and
//! fly them. Templates hold the layout; names are checked here.

use askama::Template;

use crate::names::check_name;
use crate::CodegenError;

#[derive(Template)]
#[template(path = "rust_crate_cargo.tmpl", escape = "none")]
struct CrateCargo<'a> {
    package: &'a str,
}

#[derive(Template)]
#[template(path = "rust_crate_lib.tmpl", escape = "none")]
struct CrateLib<'a> {
    modules: &'a [String],
}

#[derive(Template)]
#[template(path = "c_ffi_shim.tmpl", escape = "none")]
struct CShim<'a> {
    version: &'a str,
    names: &'a [String],
}

#[derive(Template)]
#[template(path = "rust_ffi_cargo.tmpl", escape = "none")]
struct RustFfiCargo<'a> {
    version: &'a str,
    package: &'a str,
}

#[derive(Template)]
#[template(path = "rust_ffi_lib.tmpl", escape = "none")]
struct RustFfiLib<'a> {
    version: &'a str,
    /// (module name, its path as a Rust string literal).
    modules: &'a [(String, String)],
}

/// askama drops a template's final newline; every file ends with exactly one.
fn with_newline(mut s: String) -> String {
    while s.ends_with('\n') {
        s.pop();
    }
    s.push('\n');
    s
}

fn check_all(names: &[String]) -> Result<(), CodegenError> {
    if names.is_empty() {
        return Err(CodegenError::Unsupported("no modules to package".into()));
    }
    names.iter().try_for_each(|n| check_name(n))
}

/// `Cargo.toml` and `src/lib.rs` of a `no_std` crate named `package` over the generated
/// modules `modules` (files `src/<module>.rs`).
pub fn rust_crate(
    package: &str,
    modules: &[String],
) -> Result<Vec<(String, String)>, CodegenError> {
    check_all(modules)?;
    check_package(package)?;
    Ok(vec![
        (
            "Cargo.toml".into(),
            with_newline(CrateCargo { package }.render()?),
        ),
        (
            "src/lib.rs".into(),
            with_newline(CrateLib { modules }.render()?),
        ),
    ])
}

/// A C source with the C-ABI host entry points over the generated C controllers `names`
/// (each generated with `--controller`, its header beside it).
pub fn c_ffi_shim(names: &[String]) -> Result<String, CodegenError> {
    check_all(names)?;
    Ok(with_newline(
        CShim {
            version: crate::VERSION,
            names,
        }
        .render()?,
    ))
}

/// `Cargo.toml` and `src/lib.rs` of a cdylib `package` with the same entry points over
/// the generated Rust modules: (module name, path of its `.rs` file).
pub fn rust_ffi_crate(
    package: &str,
    modules: &[(String, String)],
) -> Result<Vec<(String, String)>, CodegenError> {
    check_package(package)?;
    let names: Vec<String> = modules.iter().map(|(n, _)| n.clone()).collect();
    check_all(&names)?;
    // `{:?}` of a str is a Rust string literal with every special character escaped.
    let literal: Vec<(String, String)> = modules
        .iter()
        .map(|(n, p)| (n.clone(), format!("{p:?}")))
        .collect();
    Ok(vec![
        (
            "Cargo.toml".into(),
            with_newline(
                RustFfiCargo {
                    version: crate::VERSION,
                    package,
                }
                .render()?,
            ),
        ),
        (
            "src/lib.rs".into(),
            with_newline(
                RustFfiLib {
                    version: crate::VERSION,
                    modules: &literal,
                }
                .render()?,
            ),
        ),
    ])
}

/// A Cargo package name: ASCII letters, digits, `-` and `_`, starting with a letter.
fn check_package(name: &str) -> Result<(), CodegenError> {
    let ok = name.starts_with(|c: char| c.is_ascii_alphabetic())
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        && name.len() <= 64;
    if ok {
        Ok(())
    } else {
        Err(CodegenError::Option {
            option: "package".into(),
            message: format!("`{name}` is not a Cargo package name"),
        })
    }
}
