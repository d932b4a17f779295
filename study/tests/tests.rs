//! Integration tests of the study library: one binary, a module per area.

mod families;
mod report;

use std::path::{Path, PathBuf};

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A fresh temporary directory for one test.
pub fn tmpdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("anfis-study-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[path = "../../tests/support/golden.rs"]
mod golden_file;

/// Compares `fresh` with the committed golden file `name` (see `golden_file::check`).
pub fn golden(name: &str, fresh: &str) {
    let path = root().join("tests/golden").join(name);
    golden_file::check(&path, &format!("tests/golden/{name}"), fresh);
}
