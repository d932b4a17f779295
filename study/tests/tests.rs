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

/// Compares `fresh` with the committed golden file `name` byte for byte; with
/// `UPDATE_GOLDEN=1` rewrites it instead.
pub fn golden(name: &str, fresh: &str) {
    let path = root().join("tests/golden").join(name);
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
            "tests/golden/{name} differs (first different line {line:?}): committed {:?}, rendered {:?}; rerun with UPDATE_GOLDEN=1 if intended",
            line.and_then(|l| committed.lines().nth(l - 1)),
            line.and_then(|l| fresh.lines().nth(l - 1)),
        );
    }
}
