//! Integration tests of the code generator: one binary, a module per area.

mod package;
mod runtime;

use std::path::{Path, PathBuf};

/// The workspace's golden directory.
pub fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/golden")
}

/// Compares `fresh` with the committed golden file `name` byte for byte; with
/// `UPDATE_GOLDEN=1` rewrites it instead.
pub fn golden(name: &str, fresh: &str) {
    let path = golden_dir().join(name);
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, fresh).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != fresh {
        let line = committed
            .lines()
            .zip(fresh.lines())
            .position(|(a, b)| a != b)
            .map(|l| l + 1);
        panic!(
            "tests/golden/{name} differs (first different line {line:?}): committed {:?}, generated {:?}; rerun with UPDATE_GOLDEN=1 if intended",
            line.and_then(|l| committed.lines().nth(l - 1)),
            line.and_then(|l| fresh.lines().nth(l - 1)),
        );
    }
}
