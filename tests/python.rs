//! The Python package: `pip install ./python` into a fresh virtual environment (built by
//! maturin, as a user installs it), then its pytest suite (`python/tests`: API, parity
//! with this binary bit for bit, MATLAB's published results, scikit-learn's estimator
//! checks, error mapping, threads). Skips with a note when python3, maturin, pytest,
//! numpy or scikit-learn is missing; under CI=true (`.ci/run` installs them) it fails.

use std::path::Path;
use std::process::Command;

use crate::support::{python_has, root};

fn run(cmd: &mut Command, what: &str) {
    let o = cmd.output().unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(
        o.status.success(),
        "{what} failed:\n{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    println!("{}", String::from_utf8_lossy(&o.stdout));
}

#[test]
fn the_python_package_installs_and_passes_its_tests() {
    if !python_has("maturin, pytest, numpy, sklearn, venv") {
        return;
    }
    let root = root();
    let work = Path::new(env!("CARGO_TARGET_TMPDIR")).join("python");
    let venv = work.join("venv");
    let _ = std::fs::remove_dir_all(&venv);
    // The venv sees the interpreter's numpy, pytest, scikit-learn and maturin (installed
    // by .ci/run), so the build needs no network: no build isolation.
    run(
        Command::new("python3")
            .args(["-m", "venv", "--system-site-packages"])
            .arg(&venv),
        "python3 -m venv",
    );
    let py = venv.join("bin").join("python");
    // Its own target directory: this test runs while cargo holds the workspace's.
    run(
        Command::new(&py)
            .args([
                "-m",
                "pip",
                "install",
                "--no-build-isolation",
                "--no-deps",
                "-q",
            ])
            .arg(root.join("python"))
            .env("CARGO_TARGET_DIR", work.join("target"))
            .env_remove("CARGO_BUILD_TARGET"),
        "pip install ./python",
    );
    run(
        Command::new(&py)
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
            .arg(root.join("python").join("tests"))
            .current_dir(&work)
            .env("ANFIS_BIN", env!("CARGO_BIN_EXE_anfis"))
            .env("ANFIS_REPO", &root),
        "pytest python/tests",
    );
}
