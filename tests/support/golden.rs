//! The one golden-file check of every test crate (included by `#[path]` from
//! `tests/support`, `codegen/tests` and `study/tests`): a fresh text against the committed
//! copy byte for byte, the first differing line quoted; `UPDATE_GOLDEN=1` rewrites the
//! committed copy instead.

use std::path::Path;

/// Whether this run rewrites golden files instead of checking them.
pub fn updating() -> bool {
    std::env::var_os("UPDATE_GOLDEN").is_some()
}

/// The first line (1-based) where `a` and `b` differ, and the two lines.
pub fn first_difference(a: &str, b: &str) -> Option<(usize, String, String)> {
    let (mut x, mut y) = (a.lines(), b.lines());
    for n in 1.. {
        match (x.next(), y.next()) {
            (None, None) => return (a != b).then(|| (n, String::new(), String::new())),
            (l, r) if l != r => {
                return Some((n, l.unwrap_or("").to_string(), r.unwrap_or("").to_string()))
            }
            _ => {}
        }
    }
    None
}

/// Checks `fresh` against the committed file at `path` (named `shown` in the message),
/// or rewrites it under `UPDATE_GOLDEN=1`.
pub fn check(path: &Path, shown: &str, fresh: &str) {
    if updating() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, fresh).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    if let Some((line, c, f)) = first_difference(&committed, fresh) {
        panic!(
            "{shown} differs (first different line {line}):\n  committed: {c:?}\n  fresh:     {f:?}\nrerun with UPDATE_GOLDEN=1 if intended"
        );
    }
}
