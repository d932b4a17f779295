//! Integration tests of the code generator: one binary, a module per area.

mod package;
mod runtime;

use std::path::{Path, PathBuf};

/// The workspace's golden directory.
pub fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/golden")
}

#[path = "../../tests/support/golden.rs"]
mod golden_file;

/// Compares `fresh` with the committed golden file `name` (see `golden_file::check`).
pub fn golden(name: &str, fresh: &str) {
    golden_file::check(
        &golden_dir().join(name),
        &format!("tests/golden/{name}"),
        fresh,
    );
}
