//! The committed defaults are exactly what the committed configs produce.
//! `UPDATE_GOLDEN=1 cargo test --test defaults` rewrites them.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn datasets_match_their_sweep_config() {
    let out = std::env::temp_dir().join(format!("anfis-defaults-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let cfg = root().join("datasets/sweep.json");
    let o = Command::new(env!("CARGO_BIN_EXE_anfis"))
        .args([
            "collect",
            "--config",
            cfg.to_str().unwrap(),
            "--out-dir",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    for f in ["altitude.csv", "attitude.csv", "manifest.json"] {
        let fresh = std::fs::read(out.join(f)).unwrap();
        let golden = root().join("datasets").join(f);
        if update {
            std::fs::write(&golden, &fresh).unwrap();
            continue;
        }
        let committed = std::fs::read(&golden).unwrap_or_default();
        if fresh != committed {
            let (a, b) = (
                String::from_utf8_lossy(&committed),
                String::from_utf8_lossy(&fresh),
            );
            let first = a.lines().zip(b.lines()).position(|(x, y)| x != y);
            panic!(
                "datasets/{f} differs from what datasets/sweep.json produces (first differing line {:?}); rerun with UPDATE_GOLDEN=1 if the change is intended",
                first.map(|l| l + 1)
            );
        }
    }
}
