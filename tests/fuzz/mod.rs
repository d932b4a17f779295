//! Fuzzing on stable Rust: a seeded mutation fuzzer over every parser and a generator of
//! valid models for codegen. There is no nightly toolchain here for `cargo fuzz`, so the
//! search is not coverage-guided; it is deterministic instead (a run is reproducible from
//! its seed), and what each target asserts is stronger than "did not crash":
//!
//! - no panic, whatever the bytes (caught and reported with the input that caused it);
//! - a refusal is one message that names the file and stays short (no 100 MB echo);
//! - what is accepted round-trips (`.fis` → text → `.fis`, model → JSON → model).
//!
//! The seeds live in `tests/fuzz/corpus/<target>/`; a failing input is written to
//! `target/fuzz-failures/` and belongs in the corpus once fixed. `ANFIS_FUZZ_ITERS`
//! scales every target's iteration count (default 1, about 45 s per target; the
//! README's long run uses 30).

mod codegen;
mod logs;
mod mutate;
mod parsers;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use crate::support::root;

/// The iteration count of a target: its CI budget times `ANFIS_FUZZ_ITERS`.
pub fn iterations(ci_budget: usize) -> usize {
    let scale = std::env::var("ANFIS_FUZZ_ITERS")
        .ok()
        .and_then(|s| s.parse::<usize>().ok())
        .unwrap_or(1);
    ci_budget * scale.max(1)
}

/// The seed files of `target`, sorted by name so that runs are reproducible.
pub fn corpus(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir = root().join("tests/fuzz/corpus").join(target);
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect();
    out.sort();
    assert!(!out.is_empty(), "{}: empty corpus", dir.display());
    out
}

/// Keeps a failing input for the report and the corpus.
pub fn save_failure(target: &str, n: usize, input: &[u8]) -> PathBuf {
    let dir = root().join("target/fuzz-failures");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(format!("{target}-{n}"));
    std::fs::write(&p, input).unwrap();
    p
}

/// Runs `check` on `input`, turning a panic into a failure message.
pub fn guarded(check: impl FnOnce() -> Result<(), String>) -> Result<(), String> {
    match catch_unwind(AssertUnwindSafe(check)) {
        Ok(r) => r,
        Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(format!("panicked: {msg}"))
        }
    }
}

/// Longest refusal a reader may print (a clipped excerpt, the file name and a field).
pub const MAX_MESSAGE: usize = 1_200;

/// The contract of a refusal of the file at `path`: names it, short, says something.
pub fn check_refusal(path: &Path, msg: &str) -> Result<(), String> {
    let name = path.file_name().unwrap().to_string_lossy();
    if !msg.contains(&*name) {
        return Err(format!("refusal does not name the file: {msg}"));
    }
    check_short(msg)
}

/// A refusal is short and says something after its location.
pub fn check_short(msg: &str) -> Result<(), String> {
    if msg.len() > MAX_MESSAGE {
        return Err(format!(
            "refusal is {} bytes long: {}…",
            msg.len(),
            msg.chars().take(200).collect::<String>()
        ));
    }
    if msg.trim_end().ends_with(':') {
        return Err(format!("refusal says nothing after its location: {msg}"));
    }
    Ok(())
}

/// Mutates the corpus of `target` `iters` times with `seed` and applies `check` to each
/// input; fails with every distinct failure (at most a few, each saved to a file).
pub fn run(
    target: &str,
    seed: u64,
    iters: usize,
    json: bool,
    check: impl FnMut(&[u8]) -> Result<(), String>,
) {
    let seeds = corpus(target);
    let bodies: Vec<Vec<u8>> = seeds.iter().map(|(_, b)| b.clone()).collect();
    run_seeds(target, &bodies, seed, iters, json, check);
}

/// [`run`] from seeds given in memory (built from files outside the project).
pub fn run_seeds(
    target: &str,
    bodies: &[Vec<u8>],
    seed: u64,
    iters: usize,
    json: bool,
    mut check: impl FnMut(&[u8]) -> Result<(), String>,
) {
    let bodies = bodies.to_vec();
    let mut m = mutate::Mutator::new(seed);
    let mut failures = Vec::new();
    // The seeds themselves first: they must pass unchanged.
    let inputs = bodies
        .iter()
        .cloned()
        .chain((0..iters).map(|_| m.next(&bodies, json)));
    for (n, input) in inputs.enumerate() {
        if let Err(why) = guarded(|| check(&input)) {
            let p = save_failure(target, n, &input);
            failures.push(format!("{}: {why}", p.display()));
            if failures.len() >= 5 {
                break;
            }
        }
    }
    assert!(
        failures.is_empty(),
        "fuzz target `{target}`: {} failure(s):\n{}",
        failures.len(),
        failures.join("\n")
    );
}
