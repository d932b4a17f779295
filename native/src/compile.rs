//! Building generated sets into shared libraries with the host ABI: C with the C compiler
//! the cc crate finds, Rust with cargo (offline; the generated code has no dependencies).

use std::path::{Path, PathBuf};
use std::process::Command;

use anfis_firmware::{set_path, Lang};

use crate::error::NativeError;

/// The shared library file name for `stem` on this platform (`lib<stem>.so`, …).
pub fn dll_name(stem: &str) -> String {
    format!(
        "{}{stem}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

fn check_sources(
    generated: &Path,
    lang: Lang,
    sets: &[String],
) -> Result<Vec<PathBuf>, NativeError> {
    sets.iter()
        .map(|s| {
            let p = set_path(generated, lang, s);
            if p.is_file() {
                Ok(p)
            } else {
                Err(NativeError::Missing(p))
            }
        })
        .collect()
}

/// Compiles `generated/c/<set>.c` for every set, with the host shim, into a shared
/// library in `scratch`.
pub fn build_c(generated: &Path, sets: &[String], scratch: &Path) -> Result<PathBuf, NativeError> {
    let sources = check_sources(generated, Lang::C, sets)?;
    let cdir = generated.join("c");
    std::fs::create_dir_all(scratch).map_err(|e| NativeError::io(scratch, e))?;
    let shim =
        anfis_codegen::package::c_ffi_shim(sets).map_err(|e| NativeError::Tool(e.to_string()))?;
    let shim_path = scratch.join("anfis_host_shim.c");
    std::fs::write(&shim_path, shim).map_err(|e| NativeError::io(&shim_path, e))?;
    let out = scratch.join(dll_name("anfis_generated_c"));
    let tool = cc::Build::new()
        .target(env!("ANFIS_BUILD_TARGET"))
        .host(env!("ANFIS_BUILD_HOST"))
        .opt_level(2)
        .cargo_metadata(false)
        .cargo_warnings(false)
        .try_get_compiler()
        .map_err(|e| {
            NativeError::Tool(format!("no C compiler found to build the generated C: {e}"))
        })?;
    let mut cmd = tool.to_command();
    cmd.args(["-std=c99", "-shared", "-fPIC", "-O2"])
        .arg(format!("-I{}", cdir.display()))
        .args(&sources)
        .arg(&shim_path)
        .arg("-lm")
        .arg("-o")
        .arg(&out);
    let o = cmd
        .output()
        .map_err(|e| NativeError::Tool(format!("running the C compiler: {e}")))?;
    if !o.status.success() {
        return Err(NativeError::Tool(format!(
            "the generated C in {} failed to build:\n{}",
            cdir.display(),
            String::from_utf8_lossy(&o.stderr)
        )));
    }
    Ok(out)
}

/// Wraps `generated/rust/src/<set>.rs` for every set in a cdylib with the host entry
/// points and builds it with cargo in `scratch`.
pub fn build_rust(
    generated: &Path,
    sets: &[String],
    scratch: &Path,
) -> Result<PathBuf, NativeError> {
    let sources = check_sources(generated, Lang::Rust, sets)?;
    let dir = scratch.join("rust-host");
    let mut modules = Vec::new();
    for (s, p) in sets.iter().zip(&sources) {
        let abs = p.canonicalize().map_err(|e| NativeError::io(p, e))?;
        modules.push((s.clone(), abs.to_string_lossy().into_owned()));
    }
    let files = anfis_codegen::package::rust_ffi_crate("anfis_generated_rs", &modules)
        .map_err(|e| NativeError::Tool(e.to_string()))?;
    std::fs::create_dir_all(dir.join("src")).map_err(|e| NativeError::io(&dir, e))?;
    for (name, text) in files {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| NativeError::io(&p, e))?;
    }
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let o = Command::new(cargo)
        .args([
            "build",
            "--release",
            "--quiet",
            "--offline",
            "--manifest-path",
        ])
        .arg(dir.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(dir.join("target"))
        .output()
        .map_err(|e| {
            NativeError::Tool(format!("running cargo to build the generated Rust: {e}"))
        })?;
    if !o.status.success() {
        return Err(NativeError::Tool(format!(
            "the generated Rust in {} failed to build:\n{}",
            generated.join("rust/src").display(),
            String::from_utf8_lossy(&o.stderr)
        )));
    }
    Ok(dir
        .join("target/release")
        .join(dll_name("anfis_generated_rs")))
}
